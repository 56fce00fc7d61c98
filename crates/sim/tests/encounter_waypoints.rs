//! Encounter waypoints (`TrainingSpec::encounters`): the meeting point's closed form, and
//! vessels steered straight for their waypoints that do meet.

use std::path::Path;

use aeolus_sim::training::encounters::meeting_point;
use aeolus_sim::training::{TrainingScene, TrainingSpec};
use aeolus_sim::world::SeaSpec;
use glam::{DVec2, DVec3};
use proptest::prelude::*;

#[test]
fn head_on_the_vessels_meet_halfway() {
    let m = meeting_point(
        DVec2::ZERO,
        DVec2::new(200.0, 0.0),
        -DVec2::X,
        0.0,
        10.0,
        500.0,
    );
    assert!(m.unwrap().distance(DVec2::new(100.0, 0.0)) < 1e-12);
    // 40 m behind, it meets the mate 40 m nearer itself: at 80 m from it, 120 m on.
    let m = meeting_point(
        DVec2::ZERO,
        DVec2::new(200.0, 0.0),
        -DVec2::X,
        40.0,
        10.0,
        500.0,
    );
    assert!(m.unwrap().distance(DVec2::new(80.0, 0.0)) < 1e-12);
    // Heading away, or beyond its run: no meeting.
    assert!(
        meeting_point(
            DVec2::ZERO,
            DVec2::new(200.0, 0.0),
            DVec2::X,
            0.0,
            10.0,
            500.0
        )
        .is_none()
    );
    assert!(
        meeting_point(
            DVec2::ZERO,
            DVec2::new(200.0, 0.0),
            -DVec2::X,
            0.0,
            10.0,
            90.0
        )
        .is_none()
    );
}

proptest! {
    #[test]
    fn the_meeting_point_is_as_far_from_both_and_ahead_of_the_mate(
        hx in -300.0f64..300.0, hy in -300.0f64..300.0,
        mx in -300.0f64..300.0, my in -300.0f64..300.0, course in -3.2f64..3.2,
        lag in 0.0f64..100.0,
    ) {
        let (here, mate, d) = (DVec2::new(hx, hy), DVec2::new(mx, my), DVec2::from_angle(course));
        if let Some(m) = meeting_point(here, mate, d, lag, 10.0, 1e4) {
            let s = (m - mate).dot(d);
            prop_assert!(s - lag >= 10.0 - 1e-9 && s <= 1e4 + 1e-9);
            prop_assert!(((m - mate) - d * s).length() < 1e-9 * (1.0 + s), "on the mate's course");
            let (a, b) = (m.distance(here) + lag, m.distance(mate));
            prop_assert!((a - b).abs() < 1e-9 * (1.0 + a), "{a} vs {b}");
        }
    }
}

/// Heading for the waypoint at 10 m/s: a proportional helm on the heading error and on
/// the speed, blind to the other vessel (positive yaw turns counterclockwise).
fn toward_waypoints(scene: &TrainingScene) -> Vec<[f64; 2]> {
    (0..scene.len())
        .map(|i| {
            let s = scene.world.body_state(i);
            let fwd = (s.orientation * DVec3::X).truncate();
            let to = scene.agents[i].waypoint - scene.world.centre_of_gravity(i).truncate();
            let error = fwd.perp_dot(to).atan2(fwd.dot(to));
            let speed = s.linear_velocity.truncate().length();
            [
                (0.3 + 0.5 * (10.0 - speed)).clamp(-1.0, 1.0),
                (2.0 * error).clamp(-1.0, 1.0),
            ]
        })
        .collect()
}

/// The closest approach of the two agents in each episode of either that began as an
/// encounter (every episode with `encounters` = 0), m, over 300 s; and the COLREG shaping
/// they earned (weight 0.5).
fn closest_approaches(encounters: f64) -> (Vec<f64>, f64) {
    let mut spec = TrainingSpec {
        grid: 1,
        agents_per_area: 2,
        islands: false,
        sea: SeaSpec::default(),
        encounters,
        seed: 5,
        ..TrainingSpec::default()
    };
    spec.rewards.colreg.weight = 0.5;
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    let mut closest = [f64::INFINITY; 2];
    let mut counted = [encounters == 0.0; 2];
    let mut approaches = Vec::new();
    for _ in 0..3000 {
        let actions = toward_waypoints(&scene);
        let before: Vec<u64> = scene.agents.iter().map(|a| a.stats.encounters).collect();
        scene.step(&actions, &mut batch).unwrap();
        let p = |i| scene.world.centre_of_gravity(i).truncate();
        let d = p(0).distance(p(1));
        for i in 0..2 {
            closest[i] = closest[i].min(d);
            if batch.outcomes[i].is_done() {
                if counted[i] {
                    approaches.push(closest[i]);
                }
                counted[i] = encounters == 0.0 || scene.agents[i].stats.encounters > before[i];
                closest[i] = f64::INFINITY;
            }
        }
    }
    let shaping = scene.agents.iter().map(|a| a.stats.terms.r_c.abs()).sum();
    (approaches, shaping)
}

#[test]
fn agents_sent_to_meet_do_meet_and_random_waypoints_seldom_do() {
    // Blind to each other, two vessels sent to meet pass within four hull lengths (the
    // motorboat is 8 m long; the benchmark's safe distance is 30 m) in most encounters.
    let (met, shaping) = closest_approaches(1.0);
    let near = |d: &[f64]| d.iter().filter(|&&d| d <= 32.0).count() as f64 / d.len() as f64;
    assert!(met.len() >= 3, "{met:?}");
    assert!(near(&met) >= 0.75, "closest approaches {met:?}");
    let (random, _) = closest_approaches(0.0);
    // Their encounters were shaped (the term's own cases are in aeolus-task's tests).
    assert!(shaping > 0.0);
    assert!(
        near(&random) < 0.5 * near(&met),
        "random waypoints met as often: {random:?} against {met:?}"
    );
}
