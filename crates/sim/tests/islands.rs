//! Procedural islands (Algorithm 2): seeding, the falloff's bounds, and the heightfield
//! stopping a vessel driven ashore.

use std::path::Path;

use aeolus_sim::terrain::{IslandParams, IslandSpec, island_heights};
use aeolus_sim::world::{ControllerSpec, ScenarioSpec, SeaSpec, StartPose, VesselEntry};

fn island(seed: u64) -> IslandSpec {
    IslandSpec {
        centre: [0.0, 0.0],
        size: 500.0,
        grid: 128,
        seed: Some(seed),
        params: IslandParams::default(),
    }
}

#[test]
fn the_same_seed_makes_the_same_island() {
    let a = island_heights(&island(5), 5, 150.0);
    assert_eq!(a, island_heights(&island(5), 5, 150.0));
    let b = island_heights(&island(6), 6, 150.0);
    let differ = a
        .heights
        .iter()
        .zip(&b.heights)
        .filter(|(x, y)| x != y)
        .count();
    assert!(differ > a.heights.len() / 2);
}

#[test]
fn heights_respect_the_bounds_of_the_octaves_and_the_falloff() {
    // Octave amplitudes 1 + 0.5 + 0.25 + 0.125 = 1.875 (noise in [−1, 1]), times η_m = 15:
    // nowhere above 28.1 m; on the border the falloff is 1, so at most (1.875 − 5)·15 m.
    let top = 1.875 * 15.0;
    let border = (1.875 - 5.0) * 15.0;
    let mut land = 0;
    for seed in 0..8 {
        let map = island_heights(&island(seed), seed, 150.0);
        let n = map.n;
        for j in 0..n {
            for i in 0..n {
                let h = map.heights[j * n + i];
                assert!(h <= top + 1e-9 && h >= -150.0);
                if i == 0 || j == 0 {
                    assert!(h <= border + 1e-9, "border height {h} at ({i}, {j})");
                }
            }
        }
        if map.land_fraction() > 0.0 {
            land += 1;
        }
    }
    // The paper's parameters make islands: most seeds raise land above the sea.
    assert!(land >= 6, "only {land} of 8 seeds have land");
}

#[test]
fn a_vessel_driven_ashore_collides_and_does_not_tunnel() {
    let spec_island = IslandSpec {
        grid: 256,
        ..island(2)
    };
    let map = island_heights(&spec_island, 2, 150.0);
    // The track through the highest point, from the west; the coast is where it first
    // rises above the sea.
    let peak = (0..map.heights.len())
        .max_by(|&a, &b| map.heights[a].total_cmp(&map.heights[b]))
        .unwrap();
    let y = map.position(0, peak / map.n)[1];
    let coast_x = (0..map.n)
        .map(|i| map.position(i, peak / map.n)[0])
        .find(|&x| map.height_at(x, y).unwrap() > 0.0)
        .unwrap();
    let spec = ScenarioSpec {
        seed: 2,
        dt: 0.02,
        duration: 45.0,
        sea: SeaSpec::default(),
        hull_forces: Default::default(),
        walls: Vec::new(),
        weather: Default::default(),
        islands: vec![spec_island],
        recording: Default::default(),
        collision_tolerance: aeolus_sim::world::collision_hull::DEFAULT_COLLISION_TOLERANCE,
        regions: Vec::new(),
        ccd: None,
        cameras: Vec::new(),
        vessels: vec![VesselEntry {
            name: "ego".into(),
            vessel: "motorboat".into(),
            start: StartPose {
                x: -240.0,
                y,
                z: -0.45,
                heading_deg: 0.0,
                speed: 12.0,
            },
            controller: ControllerSpec::Constant {
                thrust: 1.0,
                yaw: 0.0,
            },
            waypoints: vec![],
        }],
    };
    // Step by hand to watch the keel (the body origin of the built-in hull) against the
    // ground under it: a hull that tunnelled would end up below the terrain surface.
    let mut world = aeolus_sim::world::World::from_spec(&spec, Path::new(".")).unwrap();
    let (mut touched, mut deepest, mut furthest): (bool, f64, f64) =
        (false, f64::NEG_INFINITY, -240.0);
    for _ in 0..(45.0 / 0.02) as usize {
        world.step();
        let s = world.body_state(0);
        touched |= world.vessels[0].collision.terrain;
        furthest = furthest.max(s.position.x);
        if let Some(ground) = map.height_at(s.position.x, s.position.y) {
            deepest = deepest.max(ground - s.position.z);
        }
    }
    assert!(touched, "no terrain contact");
    assert!(
        furthest > coast_x - 20.0,
        "never reached the coast at {coast_x} m: {furthest}"
    );
    // The contact solver lets a hull sink into the ground by centimetres; a tunnelled hull
    // would be metres under it.
    assert!(deepest < 1.0, "the keel went {deepest} m below the ground");
}

#[test]
fn waypoints_on_land_are_rejected() {
    let map = island_heights(&island(2), 2, 150.0);
    let peak = (0..map.heights.len())
        .max_by(|&a, &b| map.heights[a].total_cmp(&map.heights[b]))
        .unwrap();
    let p = map.position(peak % map.n, peak / map.n);
    let spec = ScenarioSpec {
        seed: 2,
        dt: 0.02,
        duration: 1.0,
        sea: SeaSpec::default(),
        hull_forces: Default::default(),
        walls: Vec::new(),
        weather: Default::default(),
        islands: vec![island(2)],
        recording: Default::default(),
        collision_tolerance: aeolus_sim::world::collision_hull::DEFAULT_COLLISION_TOLERANCE,
        regions: Vec::new(),
        ccd: None,
        cameras: Vec::new(),
        vessels: vec![VesselEntry {
            name: "ego".into(),
            vessel: "motorboat".into(),
            start: StartPose {
                x: -240.0,
                y: 0.0,
                z: -0.45,
                ..Default::default()
            },
            controller: ControllerSpec::Autopilot {
                speed: 5.0,
                radius: 15.0,
            },
            waypoints: vec![[-200.0, 0.0], p],
        }],
    };
    let err = aeolus_sim::world::World::from_spec(&spec, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("vessels[0].waypoints[1]") && err.contains("island"),
        "{err}"
    );
}
