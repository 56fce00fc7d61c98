//! `TrainingSpec::on_course`: new episodes begun on the bearing of their waypoint, as the
//! benchmark's cases begin, at the vessel's speed over ground; without it, the heading
//! the last episode left.

use std::f64::consts::PI;
use std::path::Path;

use aeolus_sim::training::{TrainingScene, TrainingSpec};
use aeolus_sim::world::SeaSpec;
use glam::DVec3;

/// Agent `i`'s heading off the bearing of its waypoint, rad in [0, π].
fn off_waypoint(scene: &TrainingScene, i: usize) -> f64 {
    let fwd = (scene.world.body_state(i).orientation * DVec3::X).truncate();
    let to = scene.agents[i].waypoint - scene.world.centre_of_gravity(i).truncate();
    fwd.perp_dot(to).atan2(fwd.dot(to)).abs()
}

fn spec(on_course: f64) -> TrainingSpec {
    TrainingSpec {
        grid: 2,
        agents_per_area: 2,
        islands: false,
        sea: SeaSpec::default(),
        min_waypoint_distance: 60.0,
        waypoint_radius: 30.0,
        on_course,
        seed: 3,
        ..TrainingSpec::default()
    }
}

/// Steps the scene with full thrust and a steady turn (so that a vessel reaching its
/// waypoint does so on whatever heading the circle gives it) until `episodes` episodes
/// have restarted; returns, for each restart, the heading off the new waypoint and the
/// angle between the vessel's velocity and its bow (0 when it moves straight ahead, π
/// when at rest, as the angle of a zero vector reads).
fn restarts(on_course: f64, episodes: usize) -> Vec<(f64, f64)> {
    let mut scene = TrainingScene::new(&spec(on_course), Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    let mut out = Vec::new();
    for step in 0..20_000 {
        let actions: Vec<[f64; 2]> = (0..scene.len())
            .map(|i| [1.0, if (step / 500 + i) % 2 == 0 { 0.3 } else { -0.3 }])
            .collect();
        scene.step(&actions, &mut batch).unwrap();
        for i in 0..scene.len() {
            if batch.outcomes[i].is_done() {
                let s = scene.world.body_state(i);
                let v = s.linear_velocity.truncate();
                let fwd = (s.orientation * DVec3::X).truncate();
                let drift = if v.length() > 0.5 {
                    fwd.perp_dot(v).atan2(fwd.dot(v)).abs()
                } else {
                    PI
                };
                out.push((off_waypoint(&scene, i), drift));
            }
        }
        if out.len() >= episodes {
            break;
        }
    }
    out
}

#[test]
fn every_episode_begins_on_course_with_it_and_few_do_without() {
    // The first episodes: at rest, on course with it, on random headings without.
    let on = TrainingScene::new(&spec(1.0), Path::new(".")).unwrap();
    let off = TrainingScene::new(&spec(0.0), Path::new(".")).unwrap();
    for i in 0..on.len() {
        assert!(
            off_waypoint(&on, i) < 1e-5,
            "agent {i}: {}",
            off_waypoint(&on, i)
        );
        assert!(on.world.body_state(i).linear_velocity.length() < 1e-9);
    }
    let random: Vec<f64> = (0..off.len()).map(|i| off_waypoint(&off, i)).collect();
    assert!(random.iter().any(|&a| a > 0.3), "{random:?}");

    // Restarts: on course and, for the vessels under way (those that reached their
    // waypoint go on from there at speed), moving along the new heading.
    let with = restarts(1.0, 12);
    assert!(with.len() >= 12, "{} restarts", with.len());
    for &(heading, drift) in &with {
        assert!(heading < 1e-5, "{with:?}");
        assert!(drift < 1e-4 || drift == PI, "{with:?}");
    }
    assert!(
        with.iter().any(|&(_, drift)| drift < 1e-4),
        "none under way: {with:?}"
    );
    // Without it, a vessel reaching its waypoint on a circle seldom faces its next one.
    let without = restarts(0.0, 12);
    let on_course = without.iter().filter(|&&(h, _)| h < 0.05).count();
    assert!(on_course * 4 <= without.len(), "{without:?}");
}

#[test]
fn on_course_is_a_chance() {
    for bad in [-0.1, 1.5, f64::NAN] {
        let e = TrainingScene::new(&spec(bad), Path::new("."))
            .expect_err("accepted")
            .to_string();
        assert!(e.contains("on_course"), "{e}");
    }
}

/// Every training configuration shipped in `assets/training` (the scene's keys; the
/// `[ppo]` table is the trainer's) deserializes and validates: a key this crate does not
/// know, or a value out of range, would fail the run it documents.
#[test]
fn the_shipped_training_configs_are_valid_scenes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/training");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("own_motion")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                files.push(path);
            }
        }
    }
    assert!(files.len() >= 10, "{files:?}");
    for path in files {
        let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        table.remove("ppo");
        let spec: TrainingSpec = table
            .try_into()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        spec.validate()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        spec.rewards
            .validate("rewards")
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    // And keep.toml turns on what it is about.
    let keep: toml::Table =
        toml::from_str(&std::fs::read_to_string(root.join("own_motion/keep.toml")).unwrap())
            .unwrap();
    assert_eq!(keep["on_course"].as_float(), Some(0.5));
}
