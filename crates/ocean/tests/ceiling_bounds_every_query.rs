//! `WaterSurface::ceiling`: no query of the sea returns an elevation above it, at any lead
//! a centred update interval gives, and on seas steep enough to fold.

use aeolus_ocean::{Ocean, OceanParams, SpectrumKind, WaterSurface};

mod common;

/// The highest elevation the batched and the single queries of `ocean` return at `pts`
/// with the fields extrapolated `lead` seconds.
fn highest(ocean: &Ocean, lead: f64, pts: &[[f64; 2]]) -> f64 {
    let ahead = ocean.field.ahead(lead);
    let mut lean = Vec::new();
    ahead.surface_points(pts, &mut lean);
    let batched = lean.iter().map(|p| p.elevation).fold(f64::MIN, f64::max);
    let single = pts
        .iter()
        .step_by(7)
        .map(|p| ahead.sample(p[0], p[1]).elevation)
        .fold(f64::MIN, f64::max);
    batched.max(single)
}

#[test]
fn no_query_rises_above_the_ceiling() {
    let seas = [
        ("compact, U10 6", OceanParams::default().compact()),
        ("default 256², U10 6", OceanParams::default()),
        (
            "steep and folding, U10 20, λ 1.5",
            OceanParams {
                spectrum: SpectrumKind::PiersonMoskowitz,
                wind_speed: 20.0,
                choppiness: 1.5,
                grid: 64,
                cascade_sizes: vec![400.0, 100.0],
                ..OceanParams::default()
            },
        ),
    ];
    for (name, params) in seas {
        for seed in 0..3 {
            let mut ocean = Ocean::new(&OceanParams {
                seed,
                ..params.clone()
            })
            .unwrap();
            ocean.synthesize(17.0 + seed as f64);
            let span = params.cascade_sizes[0] * 1.5;
            let pts = common::scattered(span, 6000);
            let half = 0.5 * params.update_interval;
            for lead in [0.0, -half, -0.5 * half, 0.5 * half, half, 2.0 * half] {
                let top = highest(&ocean, lead, &pts);
                let ceiling = ocean.field.ceiling(lead);
                assert!(
                    top <= ceiling,
                    "{name}, seed {seed}, lead {lead}: a query at {top} m above the ceiling {ceiling} m"
                );
            }
            // The same through the ocean itself, which extrapolates to its own time.
            ocean.step_to(17.0 + seed as f64 + 0.3);
            let top = highest(&ocean, ocean.now - ocean.field.time, &pts);
            assert!(
                top <= ocean.ceiling(),
                "{name}: {top} above {}",
                ocean.ceiling()
            );
        }
    }
}

/// The bound is of use: on the compact sea of the single-vessel environments it lies
/// within twice the highest crest at the fields' own time (measured 1.4×: 0.30 m over a
/// 0.22 m crest), which leaves a
/// planing hull's deck and upper topsides above it
/// (`crates/hull/tests/dry_vertices_are_not_sampled.rs`).
#[test]
fn the_ceiling_of_a_moderate_sea_is_near_its_highest_crest() {
    let ocean = Ocean::new(&OceanParams::default().compact()).unwrap();
    let pts = common::scattered(600.0, 20_000);
    let top = highest(&ocean, 0.0, &pts);
    let ceiling = ocean.field.ceiling(0.0);
    let later = ocean.field.ceiling(0.5 * ocean.params().update_interval);
    println!("highest crest {top} m, ceiling {ceiling} m, {later} m half an interval away");
    assert!(
        top < ceiling && ceiling < 2.0 * top,
        "highest crest {top} m, ceiling {ceiling} m"
    );
    // Half an interval away the bound of the extrapolation has grown (measured 0.55 m,
    // 2.5 times the crest): still under the motorboat's deck, 0.9 m above still water.
    assert!(
        later > ceiling && later < 4.0 * top,
        "{later} m, crest {top} m"
    );
}

/// The ceiling is a function of the fields alone: synthesised cascade by cascade on one
/// thread or in parallel on a pool, the bound of the same sea is the same, bit for bit.
#[test]
fn the_ceiling_does_not_depend_on_how_the_fields_were_made() {
    use aeolus_ocean::Engine;
    let params = OceanParams::default().compact();
    let mut serial = Ocean::new(&params).unwrap();
    let mut parallel = Ocean::new(&params).unwrap();
    if let Engine::Cpu(cpu) = &mut parallel.engine {
        cpu.parallel = true;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for t in [0.0, 3.4, 77.0] {
        serial.synthesize(t);
        pool.install(|| parallel.synthesize(t));
        for lead in [0.0, 0.1] {
            assert_eq!(
                serial.field.ceiling(lead).to_bits(),
                parallel.field.ceiling(lead).to_bits(),
                "t {t}, lead {lead}"
            );
        }
    }
}
