//! Criterion bench of whole world steps: the islands scene with 32 motorboats (924
//! triangles each) on the TMA sea — ocean, hull forces, thrusters and rapier together.
//! Throughput is in vessel-steps; `aeolus bench world` reports the same scene by stage.

use std::hint::black_box;
use std::path::Path;

use aeolus_sim::fleet::islands_fleet;
use aeolus_sim::world::World;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

fn world_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("world_step");
    group.sample_size(30);
    for vessels in [1, 32] {
        let spec = islands_fleet(vessels).expect("valid fleet");
        let mut world = World::new(&spec, Path::new(".")).expect("valid scene");
        // Past the release transient; the bench then keeps stepping the same world (the
        // vessels cross open water for minutes).
        for _ in 0..10 {
            world.step();
        }
        group.throughput(Throughput::Elements(vessels as u64));
        group.bench_function(format!("islands, {vessels} motorboats"), |b| {
            b.iter(|| {
                world.step();
                black_box(world.time)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, world_step);
criterion_main!(benches);
