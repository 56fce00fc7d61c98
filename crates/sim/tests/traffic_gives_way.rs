//! `TrainingScene::sbmpc_actions`: traffic steered by the SB-MPC baseline keeps clear of
//! a vessel that does not, where traffic on a plain waypoint helm meets it; in a scene of
//! either steering (`[action] steering`), its advice in that scene's action space.

use std::path::Path;

use aeolus_sim::task::{ActionSpec, Steering};
use aeolus_sim::training::{TrainingScene, TrainingSpec};
use aeolus_sim::world::SeaSpec;
use glam::DVec3;

/// Agent `i` steered straight for its waypoint at about 5 m/s, blind to everyone: by its
/// yaw, or with course steering by the course offset 0 (the scene's heading loop then
/// steers).
fn straight(scene: &TrainingScene, i: usize) -> [f64; 2] {
    let s = scene.world.body_state(i);
    if scene.model.spec.action.steering == Steering::Course {
        let speed = s.linear_velocity.truncate().length();
        return [(0.1 + 0.5 * (5.0 - speed)).clamp(-1.0, 1.0), 0.0];
    }
    let fwd = (s.orientation * DVec3::X).truncate();
    let to = scene.agents[i].waypoint - scene.world.centre_of_gravity(i).truncate();
    let error = fwd.perp_dot(to).atan2(fwd.dot(to));
    let speed = s.linear_velocity.truncate().length();
    [
        (0.1 + 0.5 * (5.0 - speed)).clamp(-1.0, 1.0),
        (2.0 * error).clamp(-1.0, 1.0),
    ]
}

/// The closest approach of the two vessels of an area in each episode of its first that
/// began as a meeting (its waypoint drawn to meet the other's way, `encounters` = 1), m,
/// over 600 s in each of four areas: the first straight for its waypoints, the second on
/// SB-MPC at 5 m/s (`sbmpc`) or straight too, every action by `steering`.
fn closest_approaches(sbmpc: bool, steering: Steering) -> Vec<f64> {
    let spec = TrainingSpec {
        action: ActionSpec {
            steering,
            ..ActionSpec::default()
        },
        grid: 2,
        agents_per_area: 2,
        islands: false,
        sea: SeaSpec::default(),
        encounters: 1.0,
        encounter_run: 150.0,
        min_waypoint_distance: 200.0,
        seed: 11,
        ..TrainingSpec::default()
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    let (first, second): (Vec<usize>, Vec<usize>) =
        ((0..8).step_by(2).collect(), (1..8).step_by(2).collect());
    let mut closest = [f64::INFINITY; 4];
    let mut counted = [false; 4];
    let mut approaches = Vec::new();
    for _ in 0..6000 {
        let traffic = if sbmpc {
            scene.sbmpc_actions(&second, Some(5.0), None, 0.0).unwrap()
        } else {
            second.iter().map(|&i| straight(&scene, i)).collect()
        };
        let mut actions = vec![[0.0; 2]; 8];
        for (k, (&a, &b)) in first.iter().zip(&second).enumerate() {
            actions[a] = straight(&scene, a);
            actions[b] = traffic[k];
        }
        let before: Vec<u64> = first
            .iter()
            .map(|&a| scene.agents[a].stats.encounters)
            .collect();
        scene.step(&actions, &mut batch).unwrap();
        let p = |i| scene.world.centre_of_gravity(i).truncate();
        for (k, (&a, &b)) in first.iter().zip(&second).enumerate() {
            closest[k] = closest[k].min(p(a).distance(p(b)));
            if batch.outcomes[a].is_done() {
                if counted[k] {
                    approaches.push(closest[k]);
                }
                counted[k] = scene.agents[a].stats.encounters > before[k];
                closest[k] = f64::INFINITY;
            }
        }
    }
    approaches
}

#[test]
fn sbmpc_traffic_keeps_clear_where_blind_traffic_meets() {
    let near = |d: &[f64]| d.iter().filter(|&&d| d < 30.0).count();
    // With course steering the blind vessels' action is the offset 0 and SB-MPC's its
    // chosen course offset: the same meetings, held by the scene's heading loop.
    for steering in [Steering::Yaw, Steering::Course] {
        let blind = closest_approaches(false, steering);
        let kept = closest_approaches(true, steering);
        assert!(blind.len() >= 3 && kept.len() >= 3, "{blind:?} {kept:?}");
        // Blind, most meetings come inside the benchmark's safe distance (30 m); with
        // SB-MPC (its safety distance is 50 m) few do, and none collides.
        assert!(
            2 * near(&blind) > blind.len(),
            "{steering:?} blind: {blind:?}"
        );
        assert!(
            4 * near(&kept) <= kept.len(),
            "{steering:?} kept: {kept:?}, blind: {blind:?}"
        );
        assert!(
            kept.iter().all(|&d| d > 10.0),
            "{steering:?} kept: {kept:?}"
        );
    }
}

#[test]
fn bad_traffic_requests_name_what_is_wrong() {
    let spec = TrainingSpec {
        grid: 1,
        agents_per_area: 2,
        islands: false,
        sea: SeaSpec::default(),
        ..TrainingSpec::default()
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let e = scene
        .sbmpc_actions(&[2], Some(5.0), None, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("agents") && e.contains("index 2"), "{e}");
    for speed in [0.0, -1.0, f64::NAN, 60.0] {
        let e = scene
            .sbmpc_actions(&[0], Some(speed), None, 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("speed"), "{e}");
    }
    for range in [-1.0, f64::NAN, f64::INFINITY] {
        let e = scene
            .sbmpc_actions(&[0], Some(5.0), Some(range), 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("stand_on_range"), "{e}");
        let e = scene
            .sbmpc_actions(&[0], Some(5.0), None, range)
            .unwrap_err()
            .to_string();
        assert!(e.contains("land_distance"), "{e}");
    }
    let e = scene.nearest_land(&[0, 5]).unwrap_err().to_string();
    assert!(e.contains("agents") && e.contains("index 5"), "{e}");
    // Both agents at once, one action each, inside the bounds.
    let a = scene.sbmpc_actions(&[0, 1], None, Some(80.0), 0.0).unwrap();
    assert_eq!(a.len(), 2);
    assert!(a.iter().flatten().all(|x| x.abs() <= 1.0));
}

/// The distance from `p` to the nearest enclosure wall of a one-area scene of `size` m
/// centred on the origin (the walls are its edges), m.
fn to_walls(p: glam::DVec2, size: f64) -> f64 {
    let half = 0.5 * size;
    (half - p.x.abs()).min(half - p.y.abs())
}

#[test]
fn the_nearest_land_is_no_nearer_than_the_nearest_wall_and_absent_where_unseen() {
    for see in [false, true] {
        let spec = TrainingSpec {
            grid: 1,
            agents_per_area: 4,
            islands: false,
            sea: SeaSpec::default(),
            sensors_see_walls: see,
            seed: 5,
            ..TrainingSpec::default()
        };
        let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
        let mut batch = scene.new_batch();
        let all: Vec<usize> = (0..4).collect();
        let (mut seen, mut near_walls) = (0, 0);
        for step in 0..3000 {
            // Full ahead on a slow turn: the vessels sweep the area and meet its walls.
            let actions = vec![[1.0, if step % 1000 < 500 { 0.2 } else { -0.2 }]; 4];
            scene.step(&actions, &mut batch).unwrap();
            let land = scene.nearest_land(&all).unwrap();
            for (i, &d) in land.iter().enumerate() {
                let wall = to_walls(scene.world.centre_of_gravity(i).truncate(), spec.area_size);
                if wall < 0.5 * spec.sonar.range {
                    near_walls += 1;
                }
                if !see {
                    assert!(d.is_infinite(), "walls unseen, yet land at {d} m");
                } else if d.is_finite() {
                    seen += 1;
                    // No ray can meet a wall nearer than the wall is (less half its
                    // thickness and the sensor's offset from the centre of gravity).
                    assert!(d >= wall - 5.0, "land at {d} m, the nearest wall {wall} m");
                    assert!(d <= spec.sonar.range + 1e-9, "{d}");
                }
            }
        }
        assert!(near_walls > 100, "the vessels never came near a wall");
        if see {
            assert!(seen > 100, "the sonar never saw a wall ({near_walls} near)");
        }
    }
}
