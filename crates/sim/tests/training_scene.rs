//! The batched training scene: determinism, episode ends and restarts, bad actions.

use std::path::Path;

use aeolus_sim::training::{StepBatch, TrainingScene, TrainingSpec};
use aeolus_sim::world::SeaSpec;
use glam::DVec2;

fn small(seed: u64) -> TrainingSpec {
    TrainingSpec {
        seed,
        grid: 2,
        agents_per_area: 2,
        ..TrainingSpec::default()
    }
}

/// Steps `scene` `steps` times with a fixed policy (turn gently, 70 % thrust, a different
/// helm per agent) and returns every observation and reward, concatenated.
fn rollout(scene: &mut TrainingScene, steps: usize) -> (Vec<f32>, Vec<f32>) {
    let mut batch = scene.new_batch();
    let (mut obs, mut rewards) = (Vec::new(), Vec::new());
    let actions: Vec<[f64; 2]> = (0..scene.len())
        .map(|i| [0.7, 0.1 * i as f64 - 0.3])
        .collect();
    for _ in 0..steps {
        scene.step(&actions, &mut batch).unwrap();
        obs.extend_from_slice(&batch.observations);
        rewards.extend_from_slice(&batch.rewards);
    }
    (obs, rewards)
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn the_same_seed_gives_the_same_scene_whatever_the_thread_count() {
    let run = |seed: u64, threads: usize| {
        in_pool(threads, || {
            let mut scene = TrainingScene::new(&small(seed), Path::new(".")).unwrap();
            rollout(&mut scene, 40)
        })
    };
    let a = run(3, 1);
    let b = run(3, 2);
    assert!(a.0 == b.0 && a.1 == b.1, "1 and 2 threads differ");
    let c = run(4, 2);
    assert!(a.0 != c.0, "another seed gave the same observations");
}

#[test]
fn observations_stay_inside_the_layout_bounds() {
    let spec = small(1);
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let (low, high) = scene.model.layout.bounds(&spec.observation);
    let len = scene.model.layout.len;
    let (obs, rewards) = rollout(&mut scene, 30);
    for (k, v) in obs.iter().enumerate() {
        assert!(
            v.is_finite() && *v >= low[k % len] && *v <= high[k % len],
            "index {}: {v}",
            k % len
        );
    }
    assert!(rewards.iter().all(|r| r.is_finite()));
}

/// A calm single-agent scene of a 5 km area with `action`, its waypoint `north` m due
/// north of the vessel and episodes long enough not to end on their own.
fn far_waypoint_scene(action: aeolus_sim::task::ActionSpec, north: f64) -> TrainingScene {
    let spec = TrainingSpec {
        area_size: 5000.0,
        max_steps: Some(100_000),
        action,
        ..calm_single()
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let here = scene.world.centre_of_gravity(0).truncate();
    scene.agents[0].waypoint = here + DVec2::new(0.0, north);
    scene
}

fn calm_single() -> TrainingSpec {
    TrainingSpec {
        grid: 1,
        agents_per_area: 1,
        islands: false,
        sea: SeaSpec::default(),
        ..TrainingSpec::default()
    }
}

#[test]
fn reaching_the_waypoint_ends_the_episode_with_its_reward_and_draws_a_new_one() {
    let mut scene = TrainingScene::new(&calm_single(), Path::new(".")).unwrap();
    let here = scene.world.centre_of_gravity(0).truncate();
    scene.agents[0].waypoint = here + DVec2::new(3.0, 0.0);
    let mut batch: StepBatch = scene.new_batch();
    scene.step(&[[0.0, 0.0]], &mut batch).unwrap();
    assert!(batch.terminated[0] && !batch.truncated[0]);
    // r_WP = 3 on top of the step's small shaping rewards.
    assert!((batch.rewards[0] - 3.0).abs() < 0.1, "{}", batch.rewards[0]);
    assert_eq!(scene.agents[0].stats.waypoints_reached, 1);
    // A new waypoint at least 60 m away, and the final observation of the old episode
    // (distance ratio 3 m / 15 m, as the initial distance is at least the radius).
    let a = &scene.agents[0];
    assert!(a.waypoint.distance(here) >= 60.0 - 1.0);
    let d = scene.model.layout.slice("o_wp.distance").unwrap().start;
    assert!(batch.final_observations[d] < 0.3);
    assert!(batch.observations[d] > 0.9);
}

#[test]
fn an_episode_is_truncated_at_its_step_limit() {
    let spec = TrainingSpec {
        max_steps: Some(10),
        ..calm_single()
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    scene.step(&[[0.0, 0.0]], &mut batch).unwrap();
    assert!(!batch.truncated[0] && !batch.terminated[0]);
    scene.step(&[[0.0, 0.0]], &mut batch).unwrap();
    assert!(batch.truncated[0] && !batch.terminated[0]);
    assert_eq!(scene.agents[0].stats.truncations, 1);
    assert_eq!(scene.agents[0].steps, 0, "a new episode began");
}

#[test]
fn too_long_in_collision_ends_the_episode_and_restarts_at_the_previous_waypoint() {
    let spec = TrainingSpec {
        collision_steps: 3,
        ..calm_single()
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    // Into the west wall (x = −250 m).
    let z = scene.world.body_state(0).position.z;
    scene.world.place_vessel(0, -250.0, 0.0, z, 0.0, 0.0);
    let restart = scene.agents[0].previous_waypoint;
    let mut batch = scene.new_batch();
    scene.step(&[[0.0, 0.0]], &mut batch).unwrap();
    assert!(batch.collision[0], "no contact with the wall");
    assert!(batch.terminated[0]);
    // Every step in collision pays r_Col = −0.25, and the end r_Col,τ = −3.
    assert!(
        (batch.rewards[0] - (5.0 * -0.25 - 3.0)).abs() < 1e-4,
        "{}",
        batch.rewards[0]
    );
    assert_eq!(scene.agents[0].stats.collision_ends, 1);
    let now = scene.world.centre_of_gravity(0).truncate();
    assert!(
        now.distance(restart) < 3.0,
        "restarted at {now}, not {restart}"
    );
}

#[test]
fn bad_actions_are_refused_with_the_agent_named() {
    let mut scene = TrainingScene::new(&calm_single(), Path::new(".")).unwrap();
    let mut batch = scene.new_batch();
    let err = scene
        .step(&[[f64::NAN, 0.0]], &mut batch)
        .unwrap_err()
        .to_string();
    assert!(err.contains("agent 0") && err.contains("thrust"), "{err}");
    let err = scene
        .step(&[[0.0, 1.5]], &mut batch)
        .unwrap_err()
        .to_string();
    assert!(err.contains("yaw"), "{err}");
    let err = scene.step(&[], &mut batch).unwrap_err().to_string();
    assert!(err.contains("0 actions for 1 agents"), "{err}");
    assert_eq!(scene.world.steps, 0, "nothing was stepped");
}

#[test]
fn bad_scene_parameters_name_their_field() {
    let bad = TrainingSpec {
        grid: 0,
        ..TrainingSpec::default()
    };
    assert!(
        TrainingScene::new(&bad, Path::new("."))
            .unwrap_err()
            .to_string()
            .contains("`grid`")
    );
    // A grid wider than the world's 100 km extent names the area size.
    let wide = TrainingSpec {
        grid: 32,
        area_size: 5000.0,
        ..TrainingSpec::default()
    };
    let err = TrainingScene::new(&wide, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(err.contains("`area_size`") && err.contains("3125"), "{err}");
    let bad: Result<TrainingSpec, _> = toml::from_str("grid = 2\nagents = 3");
    assert!(bad.unwrap_err().to_string().contains("agents"));
    // Every table's numbers are checked: NaN, infinities and out-of-range values name
    // their key and what is allowed, before anything is built.
    for (table, key, value) in [
        ("rewards", "reward_scale", "nan"),
        ("rewards", "collision", "1.0"),
        ("rewards", "speed_margin", "inf"),
        ("observation", "max_speed_ratio", "nan"),
        ("observation", "max_distance_ratio", "0.0"),
        ("detector", "rain_loss", "nan"),
        ("detector", "max_confidence", "2.0"),
        ("weather", "rain", "nan"),
        ("hull_forces", "drag_scale", "nan"),
    ] {
        let text = format!("grid = 1\n[{table}]\n{key} = {value}\n");
        let spec: TrainingSpec = toml::from_str(&text).unwrap();
        let err = TrainingScene::new(&spec, Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(key) && err.contains("allowed"),
            "{table}.{key} = {value}: {err}"
        );
    }
}

#[test]
fn a_camera_fuses_detections_into_the_tracks_where_the_radar_sees_nothing() {
    use aeolus_sensors::{CameraSpec, RadarSpec};
    let run = |camera: Option<CameraSpec>| {
        let spec = TrainingSpec {
            grid: 1,
            agents_per_area: 2,
            islands: false,
            sea: SeaSpec::default(),
            // A radar that reaches 1 m sees no one.
            radar: RadarSpec {
                range: 1.0,
                ..RadarSpec::default()
            },
            camera,
            ..TrainingSpec::default()
        };
        let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
        // Agent 1 broadside 40 m ahead of agent 0 (its 1.4 m hull 22 px tall in the image;
        // at 80 m it would be 11 px, below the detector's half-confidence size).
        let z = scene.world.body_state(0).position.z;
        scene.world.place_vessel(0, -50.0, 0.0, z, 0.0, 0.0);
        scene
            .world
            .place_vessel(1, -10.0, 0.0, z, std::f64::consts::FRAC_PI_2, 0.0);
        let mut batch = scene.new_batch();
        scene.step(&[[0.0, 0.0], [0.0, 0.0]], &mut batch).unwrap();
        (
            scene.agents[0].radar.tracks.clone(),
            scene.agents[0].detections.clone(),
        )
    };
    let (tracks, detections) = run(None);
    assert!(tracks.is_empty() && detections.is_empty());
    let (tracks, detections) = run(Some(CameraSpec::default()));
    assert_eq!(detections.len(), 1);
    assert_eq!(detections[0].target, 1);
    assert_eq!(tracks.len(), 1);
    // The ray through the box centre meets agent 1's near side, about 40 m minus half its
    // beam from agent 0's centre of gravity.
    assert!(
        (tracks[0].distance - 38.7).abs() < 1.5,
        "{}",
        tracks[0].distance
    );
    assert!(tracks[0].bearing.abs() < 0.02);
    // Seeded: the same detections again.
    assert_eq!(run(Some(CameraSpec::default())).1, detections);
}

/// `NextStep` autoreset restarts an episode one step after the step that ended it: that
/// step returns the last observation (the one `SameStep` puts in `final_observations`); the
/// next ignores the action, earns nothing, ends nothing and returns the first observation
/// of the new episode, which starts where and as `SameStep`'s did (same pose, same
/// waypoint), one decision later.
#[test]
fn next_step_autoreset_restarts_one_step_after_the_end() {
    use aeolus_sim::training::Autoreset;
    let spec = |autoreset| TrainingSpec {
        max_steps: Some(20),
        autoreset,
        ..calm_single()
    };
    let mut same = TrainingScene::new(&spec(Autoreset::SameStep), Path::new(".")).unwrap();
    let mut next = TrainingScene::new(&spec(Autoreset::NextStep), Path::new(".")).unwrap();
    let (mut a, mut b) = (same.new_batch(), next.new_batch());
    let go = [[0.8, 0.3]];
    for k in 0..4 {
        same.step(&go, &mut a).unwrap();
        next.step(&go, &mut b).unwrap();
        assert_eq!(a.rewards, b.rewards, "step {k}");
        assert_eq!(a.truncated, b.truncated, "step {k}");
        if k < 3 {
            assert_eq!(a.observations, b.observations, "step {k}");
        }
    }
    // The fourth step (20 physics steps) ended the episode in both.
    assert!(a.truncated[0] && b.truncated[0]);
    assert_eq!(b.observations, a.final_observations, "the last observation");
    assert!(b.final_observations.iter().all(|&v| v == 0.0));
    assert!(next.agents[0].pending_reset);
    let restart = same.world.body_state(0);
    let first = a.observations.clone();
    let waypoint = same.agents[0].waypoint;
    // The step after: the action is ignored (full thrust would move the vessel), nothing
    // is earned, and the new episode begins at its end.
    next.step(&[[1.0, 1.0]], &mut b).unwrap();
    assert_eq!(next.world.vessels[0].action, aeolus_hull::Action::default());
    assert_eq!(b.rewards[0], 0.0);
    assert!(!b.truncated[0] && !b.terminated[0]);
    assert_eq!(b.outcomes[0], aeolus_sim::task::Outcome::Running);
    assert!(!next.agents[0].pending_reset);
    assert_eq!(next.agents[0].steps, 0);
    assert_eq!(next.agents[0].waypoint, waypoint, "the same new waypoint");
    let pose = next.world.body_state(0);
    assert!(pose.position.distance(restart.position) < 1e-9);
    assert_eq!(b.observations, first, "the same first observation");
    assert_eq!(next.agents[0].stats.episodes, 1);
    assert_eq!(next.agents[0].stats.truncations, 1);
}

/// `areas` fills part of the grid: three independent areas of a 2 × 2 grid, one island and
/// one agent each, and a count beyond the grid is refused naming the key.
#[test]
fn areas_fill_part_of_the_grid() {
    let spec = TrainingSpec {
        grid: 2,
        areas: Some(3),
        agents_per_area: 1,
        ..TrainingSpec::default()
    };
    let scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    assert_eq!(scene.len(), 3);
    assert_eq!(scene.model.world.islands.len(), 3);
    let areas: Vec<usize> = scene.agents.iter().map(|a| a.area).collect();
    assert_eq!(areas, [0, 1, 2]);
    // Area 3 (north-east) is empty water: no island and no vessel in it.
    for agent in 0..3 {
        let p = scene.world.centre_of_gravity(agent);
        assert!(!(p.x > 0.0 && p.y > 0.0), "agent {agent} at {p}");
    }
    assert_eq!(scene.world.ground(250.0, 250.0), f64::NEG_INFINITY);
    let err = TrainingScene::new(
        &TrainingSpec {
            areas: Some(5),
            ..spec
        },
        Path::new("."),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("`areas`") && err.contains("1 to 4"), "{err}");
}

#[test]
fn agents_track_only_the_vessels_of_their_own_area_unless_asked() {
    // Areas of 200 m under a 500 m radar: every vessel is in range of every other.
    let spec = |see: bool| TrainingSpec {
        area_size: 200.0,
        spawn_margin: 20.0,
        islands: false,
        sensors_see_other_areas: see,
        ..small(2)
    };
    let tracked_areas = |see: bool| {
        let mut scene = TrainingScene::new(&spec(see), Path::new(".")).unwrap();
        rollout(&mut scene, 20);
        let mut pairs = Vec::new();
        for a in &scene.agents {
            for t in &a.radar.tracks {
                pairs.push((a.area, scene.agents[t.target].area));
            }
        }
        pairs
    };
    let own = tracked_areas(false);
    assert!(
        !own.is_empty() && own.iter().all(|(a, b)| a == b),
        "{own:?}"
    );
    let all = tracked_areas(true);
    assert!(all.iter().any(|(a, b)| a != b), "{all:?}");
}

/// A reset to the scene's own seed restarts its sea in place (parallel synthesis on the
/// pool); a reset to another seed and back builds the sea afresh. Both must replay the
/// same episode bit for bit, as the scene the constructor built does.
#[test]
fn a_sea_restarted_in_place_replays_the_sea_built_afresh() {
    let spec = TrainingSpec {
        agents_per_area: 1,
        ..small(4)
    };
    let mut scene = TrainingScene::new(&spec, Path::new(".")).unwrap();
    let fresh = rollout(&mut scene, 8);
    scene.reset(4).unwrap();
    let restarted = rollout(&mut scene, 8);
    scene.reset(11).unwrap();
    scene.reset(4).unwrap();
    let rebuilt = rollout(&mut scene, 8);
    assert!(
        fresh == restarted,
        "the restarted sea differs from the constructor's"
    );
    assert!(
        fresh == rebuilt,
        "the rebuilt sea differs from the constructor's"
    );
}

#[test]
fn a_course_action_holds_its_offset_from_the_waypoints_bearing() {
    use aeolus_sim::task::{ActionSpec, Steering};
    // Course steering: the second action a is a course a·60° off the waypoint's bearing
    // (negative to starboard), held by the scene's heading loop. With the waypoint far
    // off, after 30 s each vessel's heading sits at that offset from the bearing, within
    // the loop's few degrees; under yaw steering the same action is a steady turn.
    let heading_off = |steering, a: f64| {
        let action = ActionSpec {
            steering,
            course_range_deg: 60.0,
            ..ActionSpec::default()
        };
        let mut scene = far_waypoint_scene(action, 2000.0);
        let mut batch = scene.new_batch();
        let mut offs = Vec::new();
        for _ in 0..300 {
            scene.step(&[[0.4, a]], &mut batch).unwrap();
            let p = scene.world.centre_of_gravity(0).truncate();
            let to = scene.agents[0].waypoint - p;
            let h = scene.world.heading(0);
            let off = (h - to.y.atan2(to.x))
                .sin()
                .atan2((h - to.y.atan2(to.x)).cos());
            offs.push(off.to_degrees());
        }
        offs
    };
    for a in [-0.75, 0.0, 0.5] {
        let offs = heading_off(Steering::Course, a);
        let last = &offs[250..];
        assert!(
            last.iter().all(|o| (o - 60.0 * a).abs() < 3.0),
            "a = {a}: {:?}",
            &last[..5]
        );
    }
    // By yaw, 0.5 keeps turning: its heading goes all the way round the bearing.
    let turning = heading_off(Steering::Yaw, 0.5);
    let spread = turning.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - turning.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread > 300.0, "{spread}");
}

#[test]
fn a_cruise_speed_holds_full_thrust_to_it() {
    use aeolus_sim::task::{ActionSpec, Steering};
    // Full thrust on the waypoint's course for 40 s: capped at 5 m/s, the speed over the
    // last 10 s settles just above it (the cap's proportional loop, as the benchmark's
    // policy controller); free, the motorboat runs past 10 m/s (its top speed is 20).
    let speeds = |cruise_speed| {
        let action = ActionSpec {
            steering: Steering::Course,
            cruise_speed,
            ..ActionSpec::default()
        };
        let mut scene = far_waypoint_scene(action, 2400.0);
        let mut batch = scene.new_batch();
        (0..400)
            .map(|_| {
                scene.step(&[[1.0, 0.0]], &mut batch).unwrap();
                scene
                    .world
                    .body_state(0)
                    .linear_velocity
                    .truncate()
                    .length()
            })
            .collect::<Vec<_>>()
    };
    let capped = speeds(Some(5.0));
    let last = &capped[300..];
    assert!(
        last.iter().all(|&v| (4.9..5.8).contains(&v)),
        "capped: {:?}",
        &last[..5]
    );
    let free = speeds(None);
    assert!(free[399] > 10.0, "free: {}", free[399]);
}

#[test]
fn a_cruise_speed_out_of_bounds_is_named() {
    use aeolus_sim::task::ActionSpec;
    let spec = TrainingSpec {
        action: ActionSpec {
            cruise_speed: Some(0.0),
            ..ActionSpec::default()
        },
        ..calm_single()
    };
    let e = TrainingScene::new(&spec, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(e.contains("action.cruise_speed"), "{e}");
}

#[test]
fn a_course_range_out_of_bounds_is_named() {
    use aeolus_sim::task::ActionSpec;
    let spec = TrainingSpec {
        action: ActionSpec {
            course_range_deg: 0.0,
            ..ActionSpec::default()
        },
        ..calm_single()
    };
    let e = TrainingScene::new(&spec, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(e.contains("action.course_range_deg"), "{e}");
}
