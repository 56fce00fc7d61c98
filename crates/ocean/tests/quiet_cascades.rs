//! Quiet cascades (`CascadeReach::is_quiet`): those whose waves can never add a millimetre
//! are left out of the surface queries, which then differ from reading every cascade by
//! no more than that.

use aeolus_ocean::{
    Ocean, OceanParams, OceanSpectrum, QUIET_HEIGHT, QUIET_SPEED, SurfacePoint, WaterSurface,
};

mod common;

/// The reach bounds every node the synthesis makes: |h| of a cascade never exceeds the sum
/// of its modes' amplitudes.
#[test]
fn a_cascade_never_rises_above_its_reach() {
    let params = OceanParams {
        wind_speed: 12.0,
        ..OceanParams::default().compact()
    };
    let mut ocean = Ocean::new(&params).unwrap();
    for t in [0.0, 13.7, 200.1] {
        ocean.synthesize(t);
        for (c, spectrum) in ocean.field.cascades.iter().zip(&ocean.spectrum.cascades) {
            let reach = spectrum.reach();
            let n = c.n;
            let highest = (0..n * n)
                .map(|i| f64::from(c.height(i / n, i % n)).abs())
                .fold(0.0, f64::max);
            assert!(
                highest <= reach.height,
                "{} m cascade at {t} s: |h| {highest} m above its reach {} m",
                c.patch_size,
                reach.height
            );
        }
    }
}

/// Which cascades are quiet: the compact sea's 300 m one under a 6 m/s breeze over 5 km of
/// fetch, whose waves that fetch barely raises (at most 0.65 mm); none in a 12 m/s wind.
#[test]
fn the_long_cascade_of_a_short_fetch_is_quiet() {
    let quiet = |wind_speed: f64| -> Vec<bool> {
        let params = OceanParams {
            wind_speed,
            ..OceanParams::default().compact()
        };
        Ocean::new(&params)
            .unwrap()
            .field
            .cascades
            .iter()
            .map(|c| c.quiet)
            .collect()
    };
    assert_eq!(quiet(6.0), [true, false, false]);
    assert_eq!(quiet(12.0), [false; 3]);
    let spectrum = OceanSpectrum::new(&OceanParams::default().compact()).unwrap();
    let reach = spectrum.cascades[0].reach();
    assert!(
        reach.height <= QUIET_HEIGHT && reach.height > 0.0,
        "{reach:?}"
    );
}

/// The RMS differences in elevation (m) and velocity (m/s) between two sets of answers.
fn spread(a: &[SurfacePoint], b: &[SurfacePoint]) -> (f64, f64) {
    let (mut dh, mut dv) = (0.0, 0.0);
    for (a, b) in a.iter().zip(b) {
        dh += (a.elevation - b.elevation).powi(2);
        for k in 0..3 {
            dv += (a.velocity[k] - b.velocity[k]).powi(2);
        }
    }
    let n = a.len() as f64;
    ((dh / n).sqrt(), (dv / n).sqrt())
}

/// Leaving the quiet cascade out moves the answers no more than the inversion's tolerance
/// already does: a batch query starts each point's inversion from its neighbour's, so the
/// same points asked in the opposite order get answers that differ (RMS over 5,000 points:
/// 0.28 mm of elevation at the fields' time, 1.3 mm 0.1 s away, 17 mm/s of velocity, from
/// the fields at most 3 cm from the origin on the 0.3 m waves of the finest cascade);
/// leaving out the quiet cascade (at most 0.65 mm) differs from reading it by as much
/// (measured 0.25 mm, 1.2 mm and 16 mm/s).
#[test]
fn leaving_quiet_cascades_out_changes_the_queries_less_than_their_tolerance() {
    let mut ocean = Ocean::new(&OceanParams::default().compact()).unwrap();
    ocean.synthesize(42.0);
    assert!(ocean.field.cascades[0].quiet);
    let mut every = ocean.field.clone();
    for c in &mut every.cascades {
        c.quiet = false;
    }
    let pts = common::scattered(400.0, 5000);
    let reversed: Vec<[f64; 2]> = pts.iter().rev().copied().collect();
    let (mut lean, mut full, mut back) = (Vec::new(), Vec::new(), Vec::new());
    for lead in [0.0, -0.1, 0.08] {
        ocean.field.ahead(lead).surface_points(&pts, &mut lean);
        every.ahead(lead).surface_points(&pts, &mut full);
        every.ahead(lead).surface_points(&reversed, &mut back);
        back.reverse();
        let (dh, dv) = spread(&lean, &full);
        let (th, tv) = spread(&back, &full);
        println!("lead {lead}: quiet left out {dh:e} m, {dv:e} m/s; order {th:e} m, {tv:e} m/s");
        assert!(
            dh <= th + QUIET_HEIGHT,
            "lead {lead}: elevation {dh} m, order {th} m"
        );
        assert!(
            dv <= tv + QUIET_SPEED,
            "lead {lead}: velocity {dv} m/s, order {tv} m/s"
        );
    }
}
