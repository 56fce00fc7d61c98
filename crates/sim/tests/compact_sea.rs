//! The compact sea of the single-vessel environments ([`OceanParams::compact`]: 64² grids
//! over three cascades of 300, 75 and 18.75 m in place of 256² over 500, 85 and 16 m, synthesised every 0.2 s in place of
//! 0.1 s) against the default sea of the same spectrum: the error it adds, in the
//! surface's variance and in a vessel's motion.

use std::path::Path;

use aeolus_ocean::{Dispersion, OceanParams, OceanSpectrum, Spectrum, cascade_bands};
use aeolus_sim::training::{TrainingScene, TrainingSpec};
use aeolus_sim::world::SeaSpec;
use glam::EulerRot;

fn one_vessel(sea: OceanParams, seed: u64) -> TrainingSpec {
    TrainingSpec {
        seed,
        grid: 1,
        agents_per_area: 1,
        islands: false,
        sea: SeaSpec::Waves(sea),
        ..TrainingSpec::default()
    }
}

/// RMS heave (m), roll and pitch (rad) of the motorboat at half thrust, its heading held
/// at the spawn's by a proportional helm (so that both seas meet it at the same angle),
/// over `seconds` after a 10 s start, in the sea of `params` with `seed`.
fn motion_rms(params: &OceanParams, seed: u64, seconds: f64) -> [f64; 3] {
    let mut scene = TrainingScene::new(&one_vessel(params.clone(), seed), Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    let decision = scene.spec().dt * scene.spec().decision_period as f64;
    let settle = (10.0 / decision) as usize;
    let steps = (seconds / decision) as usize;
    let mut samples = Vec::with_capacity(steps);
    let heading = |scene: &TrainingScene| {
        scene
            .world
            .body_state(0)
            .orientation
            .to_euler(EulerRot::ZYX)
            .0
    };
    let course = heading(&scene);
    for k in 0..settle + steps {
        let heading = heading(&scene);
        let error = (course - heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        scene
            .step(&[[0.5, (2.0 * error).clamp(-1.0, 1.0)]], &mut batch)
            .unwrap();
        if k >= settle {
            let s = scene.world.body_state(0);
            let (_, pitch, roll) = s.orientation.to_euler(EulerRot::ZYX);
            samples.push([s.position.z, roll, pitch]);
        }
    }
    let n = samples.len() as f64;
    let mut out = [0.0; 3];
    for (c, o) in out.iter_mut().enumerate() {
        let mean = samples.iter().map(|s| s[c]).sum::<f64>() / n;
        *o = (samples.iter().map(|s| (s[c] - mean).powi(2)).sum::<f64>() / n).sqrt();
    }
    out
}

/// ∫ S(ω) dω of `spectrum` below `omega_c`, m²: Simpson's rule in u = ln(ω/ω_p) from
/// ω_p/10 (below, the spectrum's exponential factor is < e^−12000), independent of the
/// crate's discretisation.
fn m0_below(spectrum: &Spectrum, omega_c: f64) -> f64 {
    let (lo, hi) = (0.1f64.ln(), (omega_c / spectrum.omega_p).ln());
    let n = 4000;
    let h = (hi - lo) / n as f64;
    let f = |u: f64| {
        let w = spectrum.omega_p * u.exp();
        spectrum.density(w) * w
    };
    let mut sum = f(lo) + f(hi);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(lo + i as f64 * h);
    }
    sum * h / 3.0
}

/// The compact sea holds the spectrum's variance over the band of wave numbers it holds as
/// the default one does over its own: both discretisations are within 2 % of the
/// continuous spectrum's ∫ S dω up to their last band's k_max, from a light breeze to a
/// gale, at short and long fetch (measured: default −0.14 to +0.20 %, compact −0.22 to
/// +1.60 %). The waves the compact sea leaves out, shorter than 1.17 m, hold under 7 % of
/// the variance of the lightest sea (U10 = 4 m/s, F = 5 km, a peak of 4.5 m waves;
/// measured 6.0 %), under 4 % of the default sea's (3.5 %) and under 1.5 % from U10 =
/// 12 m/s (1.4 % and less): what `OceanParams::compact` documents.
#[test]
fn the_compact_sea_holds_the_spectrum_variance_of_its_band() {
    for (wind_speed, fetch) in [
        (4.0, 5e3),
        (6.0, 5e3),
        (12.0, 5e3),
        (20.0, 5e3),
        (4.0, 5e4),
        (12.0, 5e4),
        (20.0, 5e4),
    ] {
        let full = OceanParams {
            wind_speed,
            fetch,
            ..OceanParams::default()
        };
        let compact = full.clone().compact();
        compact.validate().unwrap();
        let spectrum = Spectrum::from_params(&full);
        let dispersion = Dispersion::new(
            full.gravity,
            full.depth,
            full.surface_tension,
            full.water_density,
        );
        let whole = spectrum.m0();
        let mut held = [0.0; 2];
        for (params, held) in [&full, &compact].into_iter().zip(&mut held) {
            let k_max = cascade_bands(params).last().unwrap().k_max;
            let band = m0_below(&spectrum, dispersion.omega(k_max));
            let m0 = OceanSpectrum::new(params).unwrap().m0_discrete();
            println!(
                "U10 {wind_speed}, F {fetch}, N {}: discrete {:+.2} % of the band below \
                 k = {k_max:.2} rad/m, which holds {:.2} % of the variance",
                params.grid,
                100.0 * (m0 / band - 1.0),
                100.0 * band / whole
            );
            assert!(
                (m0 / band - 1.0).abs() < 0.02,
                "U10 {wind_speed}, F {fetch}, grid {}: m0 {m0} against {band} below k {k_max}",
                params.grid
            );
            *held = band / whole;
        }
        let left_out = 1.0 - held[1];
        let bound = if wind_speed < 6.0 && fetch < 1e4 {
            0.07
        } else if wind_speed < 12.0 {
            0.04
        } else {
            0.015
        };
        assert!(
            left_out < bound,
            "U10 {wind_speed}, F {fetch}: the compact sea leaves out {left_out} of the variance"
        );
    }
}

/// A vessel moves in the compact sea as in the default one: over eight seas (seeds) of
/// 40 s each, its RMS heave, pitch and roll agree within 6 %, 6 % and 15 % (measured:
/// −2.6 %, −1.7 %, −1.4 %; with a fourth cascade of 4.69 m, −2.1 %, −3.0 %, +0.4 %, and
/// −1.9 %, +2.2 %, +0.3 % when its syntheses were 0.1 s apart as the default's; roll, near the
/// hull's own period, differs most from seed to seed, single seeds by up to 40 %, hence
/// its wider bound).
#[test]
fn a_vessel_moves_in_the_compact_sea_as_in_the_default_sea() {
    let full = OceanParams::default();
    let compact = OceanParams::default().compact();
    let seeds = 8;
    let mut mean_square = [[0.0; 3]; 2];
    for seed in 0..seeds {
        for (k, params) in [&full, &compact].into_iter().enumerate() {
            let rms = motion_rms(params, seed, 40.0);
            for c in 0..3 {
                mean_square[k][c] += rms[c] * rms[c] / seeds as f64;
            }
        }
    }
    let names = ["heave", "roll", "pitch"];
    let tolerance = [0.06, 0.15, 0.06];
    for c in 0..3 {
        let (a, b) = (mean_square[0][c].sqrt(), mean_square[1][c].sqrt());
        println!(
            "{}: default {a:.4}, compact {b:.4} ({:+.1} %)",
            names[c],
            100.0 * (b / a - 1.0)
        );
        assert!(
            (b / a - 1.0).abs() < tolerance[c],
            "RMS {}: default sea {a}, compact sea {b}",
            names[c]
        );
    }
}
