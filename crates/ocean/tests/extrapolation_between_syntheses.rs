//! Between two syntheses a simulator queries the last fields extrapolated to its time
//! (`OceanField::ahead`): the error must be second order in the lead, and far below that of
//! holding the fields.

use std::f64::consts::PI;

use aeolus_ocean::{Ocean, OceanParams, OceanSpectrum, WaterSurface, WaveMode};

fn points(n: usize, half_width: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = (i as f64 * 0.618_033_988_75).fract();
            let b = (i as f64 * 0.754_877_666_2).fract();
            [
                2.0 * half_width * a - half_width,
                2.0 * half_width * b - half_width,
            ]
        })
        .collect()
}

/// Worst elevation error of `at(t0).ahead(lead)` against the sea synthesised at t0 + lead,
/// and the same for the fields held (lead ignored).
fn errors(spectrum: &OceanSpectrum, t0: f64, lead: f64, pts: &[[f64; 2]]) -> (f64, f64) {
    let mut before = Ocean::from_spectrum(spectrum.clone());
    before.synthesize(t0);
    let mut exact = Ocean::from_spectrum(spectrum.clone());
    exact.synthesize(t0 + lead);
    let ahead = before.field.ahead(lead);
    let (mut extrapolated, mut held): (f64, f64) = (0.0, 0.0);
    for p in pts {
        let truth = exact.elevation(p[0], p[1]);
        extrapolated = extrapolated.max((ahead.elevation(p[0], p[1]) - truth).abs());
        held = held.max((before.elevation(p[0], p[1]) - truth).abs());
    }
    (extrapolated, held)
}

#[test]
fn a_regular_wave_is_extrapolated_to_second_order() {
    // A fine grid (0.8 m cells, 43 per wavelength), so that the bilinear interpolation's own
    // error, which moves with the wave, stays below the extrapolation's.
    let params = OceanParams {
        grid: 256,
        cascade_sizes: vec![200.0],
        choppiness: 1.0,
        ..OceanParams::default()
    };
    let (mx, my, amplitude) = (5, -3, 0.7);
    let spectrum = OceanSpectrum::from_modes(
        &params,
        &[WaveMode {
            cascade: 0,
            mx,
            my,
            amplitude,
            phase: 0.4,
        }],
    )
    .unwrap();
    let k = 2.0 * PI * ((mx * mx + my * my) as f64).sqrt() / 200.0;
    let omega = (9.81 * k).sqrt();
    let pts = points(300, 100.0);
    let (e1, held1) = errors(&spectrum, 7.3, 0.05, &pts);
    let (e2, _) = errors(&spectrum, 7.3, 0.1, &pts);
    // Second order: ½·(ωτ)²·a for the particle's curved path, doubled for the trochoid's
    // second-order terms in its steepness (k·a = 0.13) and the interpolation.
    for (e, lead) in [(e1, 0.05), (e2, 0.1)] {
        let bound = 0.5 * (omega * lead).powi(2) * amplitude * 2.0;
        assert!(e < bound, "lead {lead} s: error {e:e} m above {bound:e} m");
    }
    let ratio = e2 / e1;
    assert!(
        (3.0..5.0).contains(&ratio),
        "doubling the lead multiplied the error by {ratio}, not about 4"
    );
    // Holding the fields errs to first order, a·ω·τ.
    assert!(
        held1 > 10.0 * e1,
        "held {held1:e} m vs extrapolated {e1:e} m"
    );
}

#[test]
fn the_default_sea_is_extrapolated_to_second_order_over_the_default_interval() {
    let params = OceanParams {
        seed: 5,
        ..OceanParams::default()
    };
    let spectrum = OceanSpectrum::new(&params).unwrap();
    let hs = 4.0 * spectrum.cascades.iter().map(|c| c.m0).sum::<f64>().sqrt();
    let pts = points(400, 250.0);
    let lead = params.update_interval;
    let (full, held) = errors(&spectrum, 30.0, lead, &pts);
    let (half, _) = errors(&spectrum, 30.0, 0.5 * lead, &pts);
    // The worst point over the whole lead sits on the shortest, fastest waves of the 16 m
    // cascade (ω up to 16 rad/s); measured 0.14·Hs at 0.1 s, against 0.44·Hs held.
    assert!(
        full < 0.2 * hs,
        "worst error {full:e} m against Hs = {hs} m"
    );
    assert!(
        full < 0.4 * held,
        "extrapolated {full:e} m, held {held:e} m"
    );
    // Halving the lead quarters the error (measured 0.28 with this sea).
    assert!(
        half < 0.35 * full,
        "half lead {half:e} m, full lead {full:e} m"
    );
}

#[test]
fn syntheses_are_made_at_the_multiples_of_the_interval_and_serve_either_side() {
    let params = OceanParams {
        grid: 32,
        cascade_sizes: vec![100.0],
        update_interval: 0.1,
        ..OceanParams::default()
    };
    let mut ocean = Ocean::new(&params).unwrap();
    let dt = 0.02;
    let mut synthesised = Vec::new();
    for i in 1..=10 {
        let t = i as f64 * dt;
        synthesised.push(ocean.step_to(t));
        // Every query is within half an interval of its fields, before or after them.
        let lead = ocean.now - ocean.field.time;
        assert!(lead.abs() <= 0.05 + 1e-9, "step {i}: lead {lead}");
        assert!((ocean.now - t).abs() < 1e-15);
    }
    // The sea made at t = 0 serves [−0.05, 0.05) s; the next ones are made at the steps of
    // t = 0.06 s and 0.16 s (accumulated in floating point), for 0.1 s and 0.2 s.
    let expected: Vec<bool> = (1..=10).map(|i| i == 3 || i == 8).collect();
    assert_eq!(synthesised, expected);
    assert!(
        (ocean.field.time - 0.2).abs() < 1e-12,
        "{}",
        ocean.field.time
    );
    // Going back in time synthesises the sea of that time, as it was on the way there:
    // the same fields, bit for bit.
    let mut replay = Ocean::new(&params).unwrap();
    for i in 1..=4 {
        replay.step_to(i as f64 * dt);
    }
    assert!(ocean.step_to(0.08));
    assert_eq!(ocean.field.time, replay.field.time);
    for (a, b) in ocean.field.cascades.iter().zip(&replay.field.cascades) {
        assert_eq!(a.pairs, b.pairs);
    }
}

/// Serving the half interval either side of its time, the extrapolation errs less than half
/// as much at the far ends as fields made at an interval's start would at its end: on the
/// compact sea's 0.2 s, measured 2.1 cm and 2.2 cm (0.09·Hs) half an interval after and
/// before, against 7.8 cm a whole interval ahead. The worst points sit on the shortest
/// waves (1.17 m, ω ≈ 7.3 rad/s), where ω·τ nears the end of the Taylor regime and the
/// ratio falls short of the quarter of second order.
#[test]
fn centred_syntheses_halve_the_worst_extrapolation_error() {
    let params = OceanParams {
        seed: 2,
        ..OceanParams::default().compact()
    };
    let spectrum = OceanSpectrum::new(&params).unwrap();
    let hs = 4.0 * spectrum.cascades.iter().map(|c| c.m0).sum::<f64>().sqrt();
    let pts = points(400, 150.0);
    let interval = params.update_interval;
    let (start, _) = errors(&spectrum, 12.0, interval, &pts);
    let (after, _) = errors(&spectrum, 12.0, 0.5 * interval, &pts);
    let (before, _) = errors(&spectrum, 12.0, -0.5 * interval, &pts);
    let worst = after.max(before);
    println!(
        "worst error {start} m a whole interval ahead, {after} m and {before} m half an interval after and before (Hs {hs} m)"
    );
    assert!(
        worst < 0.5 * start && worst < 0.2 * hs,
        "worst error {start:e} m a whole interval ahead, {after:e} m and {before:e} m half \
         an interval after and before (Hs {hs} m)"
    );
}
