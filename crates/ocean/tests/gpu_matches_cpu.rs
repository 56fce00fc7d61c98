//! The GPU ocean (feature `gpu`) against the CPU one: every field of every cascade, for
//! several seeds, grid sizes, spectra and times, within a relative L2 error of 1e-5. The
//! host fields are poisoned with NaN before each GPU run, so an element it does not write
//! fails the test. Without any adapter the test says so and passes nothing.
#![cfg(feature = "gpu")]

use aeolus_ocean::gpu::{AdapterChoice, GpuSynthesis};
use aeolus_ocean::{CpuSynthesis, OceanError, OceanParams, OceanSpectrum, SpectrumKind};
use rustfft::num_complex::Complex32;

fn relative_l2(gpu: &[Complex32], cpu: &[Complex32]) -> f64 {
    let (mut err, mut norm) = (0.0f64, 0.0f64);
    for (g, c) in gpu.iter().zip(cpu) {
        err += ((g.re - c.re) as f64).powi(2) + ((g.im - c.im) as f64).powi(2);
        norm += (c.re as f64).powi(2) + (c.im as f64).powi(2);
    }
    (err / norm.max(1e-30)).sqrt()
}

#[test]
fn every_gpu_field_matches_the_cpu_backend() {
    let cases: Vec<(usize, u64, SpectrumKind, Vec<f64>)> = vec![
        (64, 1, SpectrumKind::Tma, vec![0.0, 13.7, 2345.6]),
        (64, 2, SpectrumKind::PiersonMoskowitz, vec![0.5, 987.25]),
        (256, 3, SpectrumKind::Jonswap, vec![4.0, 600.1]),
        (512, 4, SpectrumKind::Tma, vec![77.7]),
    ];
    let mut worst: f64 = 0.0;
    for (grid, seed, spectrum, times) in cases {
        let params = OceanParams {
            grid,
            seed,
            spectrum,
            wind_speed: 9.0,
            // Each finer patch at least 16·L_prev/N.
            cascade_sizes: if grid == 64 {
                vec![400.0, 110.0, 30.0]
            } else {
                vec![400.0, 70.0, 13.0]
            },
            // Every pair, the stretch included, is compared.
            stretch: true,
            ..OceanParams::default()
        };
        let spec = OceanSpectrum::new(&params).unwrap();
        let mut gpu = match GpuSynthesis::new(&spec, AdapterChoice::Any) {
            Ok(g) => g,
            Err(OceanError::NoAdapter { tried }) => {
                println!("skipped: no adapter ({tried})");
                return;
            }
            Err(e) => panic!("{e}"),
        };
        let mut cpu = CpuSynthesis::new(&spec);
        let mut expected = CpuSynthesis::new_field(&spec);
        let mut got = CpuSynthesis::new_field(&spec);
        for &t in &times {
            cpu.synthesize(&spec, t, &mut expected);
            for c in &mut got.cascades {
                for p in c.pairs.iter_mut() {
                    p.fill(Complex32::new(f32::NAN, f32::NAN));
                }
            }
            gpu.synthesize(t, &mut got).unwrap();
            for (k, (g, e)) in got.cascades.iter().zip(&expected.cascades).enumerate() {
                for p in 0..6 {
                    let (gp, ep) = (&g.pairs[p], &e.pairs[p]);
                    assert!(
                        gp.iter().all(|v| v.re.is_finite() && v.im.is_finite()),
                        "NaN left in pair {p}"
                    );
                    // VelocityZ's imaginary half carries nothing: compare its real part.
                    let err = if p == 5 {
                        let re = |v: &[Complex32]| {
                            v.iter()
                                .map(|c| Complex32::new(c.re, 0.0))
                                .collect::<Vec<_>>()
                        };
                        relative_l2(&re(gp), &re(ep))
                    } else {
                        relative_l2(gp, ep)
                    };
                    worst = worst.max(err);
                    assert!(
                        err <= 1e-5,
                        "N = {grid}, seed {seed}, {spectrum:?}, t = {t}: cascade {k} pair {p}: relative L2 {err:e}"
                    );
                }
            }
        }
        println!(
            "N = {grid}: GPU matches on {} ({:?})",
            gpu.adapter().name,
            gpu.adapter().backend
        );
    }
    println!("worst relative L2 error over every case and field: {worst:.2e}");
}

#[test]
fn the_backend_is_chosen_as_the_parameters_ask() {
    use aeolus_ocean::{Backend, Ocean};
    let small = OceanParams {
        grid: 64,
        cascade_sizes: vec![300.0, 80.0],
        ..OceanParams::default()
    };
    let spec = OceanSpectrum::new(&small).unwrap();
    let has_hardware = GpuSynthesis::new(&spec, AdapterChoice::HardwareOnly).is_ok();
    let has_any = GpuSynthesis::new(&spec, AdapterChoice::Any).is_ok();
    let cpu = Ocean::new(&OceanParams {
        backend: Backend::Cpu,
        ..small.clone()
    })
    .unwrap();
    assert!(!cpu.engine.is_gpu());
    // `auto` takes the GPU only when it is a real one.
    let auto = Ocean::new(&OceanParams {
        backend: Backend::Auto,
        ..small.clone()
    })
    .unwrap();
    assert_eq!(auto.engine.is_gpu(), has_hardware);
    match Ocean::new(&OceanParams {
        backend: Backend::Gpu,
        ..small.clone()
    }) {
        Ok(gpu) => {
            assert!(has_any && gpu.engine.is_gpu());
            // Both backends give the same sea (to f32 rounding).
            let (a, b) = (
                &cpu.field.cascades[0].pairs[1],
                &gpu.field.cascades[0].pairs[1],
            );
            assert!(relative_l2(b, a) < 1e-5);
        }
        Err(e) => {
            assert!(!has_any);
            assert!(e.to_string().contains("no GPU adapter"), "{e}");
            println!("skipped: no adapter ({e})");
        }
    }
}

#[test]
fn a_stepped_gpu_ocean_reads_back_updates_launched_an_interval_ahead() {
    use aeolus_ocean::{Backend, Engine, Ocean};
    let params = OceanParams {
        grid: 64,
        cascade_sizes: vec![300.0, 80.0],
        backend: Backend::Gpu,
        update_interval: 0.1,
        ..OceanParams::default()
    };
    let mut ocean = match Ocean::new(&params) {
        Ok(o) => o,
        Err(e) => {
            println!("skipped: no adapter ({e})");
            return;
        }
    };
    let spec = OceanSpectrum::new(&params).unwrap();
    let mut cpu = CpuSynthesis::new(&spec);
    let mut reference = CpuSynthesis::new_field(&spec);
    let dt = 0.02;
    let mut checked = 0;
    for step in 1..=30 {
        let t = step as f64 * dt;
        if ocean.step_to(t) {
            // The update nearest t was collected, and the next one is already in flight.
            let Engine::Gpu(g) = &ocean.engine else {
                panic!("not on the GPU")
            };
            let next = g.launched().expect("the next update launched");
            assert!((next - (ocean.field.time + 0.1)).abs() < 1e-9, "{next}");
            cpu.synthesize(&spec, ocean.field.time, &mut reference);
            for (g, c) in ocean.field.cascades.iter().zip(&reference.cascades) {
                assert!(relative_l2(&g.pairs[1], &c.pairs[1]) < 1e-5);
            }
            checked += 1;
        }
    }
    // Syntheses at 0.1, 0.2, …, 0.6 s, made at the steps half an interval before them.
    assert_eq!(checked, 6);
}
