//! Criterion benches of the ocean: a full update and surface queries.

use std::hint::black_box;

use aeolus_ocean::{CpuSynthesis, Ocean, OceanParams, OceanSpectrum, WaterSurface};
use criterion::{Criterion, criterion_group, criterion_main};

fn ocean_update(c: &mut Criterion) {
    let mut group = c.benchmark_group("ocean_update");
    for (name, velocity) in [("geometry", false), ("geometry+velocity", true)] {
        let params = OceanParams {
            particle_velocity: velocity,
            ..OceanParams::default()
        };
        let spectrum = OceanSpectrum::new(&params).expect("default parameters are valid");
        let mut engine = CpuSynthesis::new(&spectrum);
        let mut field = CpuSynthesis::new_field(&spectrum);
        let mut t = 0.0;
        group.bench_function(format!("3x256 {name}"), |b| {
            b.iter(|| {
                t += 0.02;
                engine.synthesize(&spectrum, black_box(t), &mut field);
            })
        });
    }
    group.finish();
}

fn ocean_query(c: &mut Criterion) {
    let mut ocean = Ocean::new(&OceanParams::default()).expect("default parameters are valid");
    ocean.update(3.0);
    // A fixed pseudo-random cloud of points over 1 km².
    let points: Vec<[f64; 2]> = (0..1024u64)
        .map(|i| {
            let a = (i.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11) as f64 / (1u64 << 53) as f64;
            let b = (i.wrapping_mul(0xC2B2_AE3D_27D4_EB4F) >> 11) as f64 / (1u64 << 53) as f64;
            [1000.0 * a - 500.0, 1000.0 * b - 500.0]
        })
        .collect();
    let mut group = c.benchmark_group("ocean_query");
    group.throughput(criterion::Throughput::Elements(points.len() as u64));
    group.bench_function("elevation", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for p in &points {
                sum += ocean.elevation(p[0], p[1]);
            }
            black_box(sum)
        })
    });
    group.bench_function("sample", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for p in &points {
                sum += ocean.sample(p[0], p[1]).normal[2];
            }
            black_box(sum)
        })
    });
    group.finish();
}

criterion_group!(benches, ocean_update, ocean_query);
criterion_main!(benches);
