//! The compact sea of the single-vessel environments ([`OceanParams::compact`]: 64² grids
//! over four cascades in place of 256² over three, synthesised every 0.2 s in place of
//! 0.1 s) against the default sea of the same spectrum: the error it adds, in the
//! surface's variance and in a vessel's motion.

use std::path::Path;

use aeolus_ocean::{OceanParams, OceanSpectrum};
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

/// The compact sea holds the spectrum's variance as the default one does: both
/// discretisations are within 2 % of the continuous spectrum's m0 from a light breeze to a
/// gale, at short and long fetch (measured: default −0.5 to +0.2 %, compact −0.4 to +1.6 %).
#[test]
fn the_compact_sea_holds_the_spectrum_variance() {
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
        let continuous = OceanSpectrum::new(&full).unwrap().spectrum.m0();
        for params in [&full, &compact] {
            let m0 = OceanSpectrum::new(params).unwrap().m0_discrete();
            assert!(
                (m0 / continuous - 1.0).abs() < 0.02,
                "U10 {wind_speed}, F {fetch}, grid {}: m0 {m0} against {continuous}",
                params.grid
            );
        }
    }
}

/// A vessel moves in the compact sea as in the default one: over eight seas (seeds) of
/// 40 s each, its RMS heave, pitch and roll agree within 6 %, 6 % and 15 % (measured:
/// −2.1 %, −3.0 %, +0.4 %, with the compact sea's syntheses 0.2 s apart against the
/// default's 0.1 s; −1.9 %, +2.2 %, +0.3 % when both were 0.1 s apart; roll, near the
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
