//! The `policy` controller: an exported MLP drives a scenario's vessel from the paper's
//! observation. The policy here is built by hand so that its behaviour is known: thrust 0.7
//! and yaw = 4·β (the heading error to the waypoint), exactly, through SiLU units:
//! SiLU(z) − SiLU(−z) = z.

use std::collections::HashMap;
use std::path::Path;

use aeolus_sim::policy::Policy;
use aeolus_sim::run::run_scenario;
use aeolus_sim::task::{LAYOUT_VERSION, ObservationLayout, ObservationSpec};
use aeolus_sim::training::TrainingSpec;
use aeolus_sim::world::{ControllerSpec, ScenarioSpec, StartPose, VesselEntry};
use safetensors::tensor::{Dtype, TensorView};

fn bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// A two-layer MLP: hidden h = SiLU(±a·β), output [0.7, (4/a)·(h₁ − h₂)].
fn steering_policy(version: u32) -> Vec<u8> {
    steering_policy_with(version, 0.7, 50, None)
}

/// [`steering_policy`] at `thrust`, for `rays` sonar rays, with `scene` metadata.
fn steering_policy_with(version: u32, thrust: f32, rays: usize, scene: Option<String>) -> Vec<u8> {
    let extra = scene.map(|s| ("scene".to_string(), s));
    steering_policy_meta(version, thrust, rays, extra.into_iter().collect())
}

/// [`steering_policy_with`], with the metadata `extra` besides the required keys.
fn steering_policy_meta(
    version: u32,
    thrust: f32,
    rays: usize,
    extra: Vec<(String, String)>,
) -> Vec<u8> {
    affine_policy(version, [thrust, 0.0], 4.0, rays, extra)
}

/// The policy [thrust, second + gain·β], exactly.
fn affine_policy(
    version: u32,
    [thrust, second]: [f32; 2],
    gain: f32,
    rays: usize,
    extra: Vec<(String, String)>,
) -> Vec<u8> {
    let len = ObservationLayout::new(rays, &ObservationSpec::default()).len;
    let a = 0.5f32;
    let mut w0 = vec![0.0f32; 2 * len];
    w0[1] = a; // row 0 reads β (index 1)
    w0[len + 1] = -a;
    let b0 = vec![0.0f32; 2];
    let w1 = vec![0.0, 0.0, gain / a, -gain / a];
    let b1 = vec![thrust, second];
    two_layer_policy(version, len, [&w0, &b0, &w1, &b1], extra)
}

/// A two-layer `aeolus-mlp-v1` file of `len` inputs (normalisation the identity) from its
/// weights and biases [w0, b0, w1, b1] (the hidden width from b0), with the metadata
/// `extra` besides the required keys.
fn two_layer_policy(
    version: u32,
    len: usize,
    [w0, b0, w1, b1]: [&[f32]; 4],
    extra: Vec<(String, String)>,
) -> Vec<u8> {
    let hidden = b0.len();
    let mean = vec![0.0f32; len];
    let var = vec![1.0f32; len];
    let data = [
        ("layer.0.weight", bytes(w0), vec![hidden, len]),
        ("layer.0.bias", bytes(b0), vec![hidden]),
        ("layer.1.weight", bytes(w1), vec![2, hidden]),
        ("layer.1.bias", bytes(b1), vec![2]),
        ("obs_mean", bytes(&mean), vec![len]),
        ("obs_var", bytes(&var), vec![len]),
    ];
    let views: Vec<(&str, TensorView<'_>)> = data
        .iter()
        .map(|(n, b, s)| (*n, TensorView::new(Dtype::F32, s.clone(), b).unwrap()))
        .collect();
    let meta: HashMap<String, String> = [
        ("format", "aeolus-mlp-v1".to_string()),
        ("activation", "silu".into()),
        ("layers", "2".into()),
        ("layout_version", version.to_string()),
        ("obs_clip", "5.0".into()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .chain(extra)
    .collect();
    safetensors::tensor::serialize(views, Some(meta)).unwrap()
}

/// A calm-water trial of `duration` s: the motorboat from the origin heading east on the
/// policy in `file`, held to `speed`, along `waypoints`.
fn policy_trial(
    file: &str,
    speed: Option<f64>,
    duration: f64,
    waypoints: Vec<[f64; 2]>,
) -> ScenarioSpec {
    let mut spec = ScenarioSpec::calm_trial(
        "motorboat",
        StartPose::default(),
        ControllerSpec::Policy {
            path: file.into(),
            radius: 15.0,
            speed,
        },
        duration,
    );
    spec.vessels[0].waypoints = waypoints;
    spec
}

#[test]
fn the_hand_built_policy_computes_its_closed_form() {
    let p = Policy::from_bytes(&steering_policy(LAYOUT_VERSION), "steer").unwrap();
    let mut obs = vec![0.0f32; p.observation_length()];
    for beta in [-0.5f32, -0.1, 0.0, 0.05, 0.2] {
        obs[1] = beta;
        let [thrust, yaw] = p.act(&obs);
        assert!((thrust - 0.7).abs() < 1e-6);
        assert!(
            (yaw - f64::from((4.0 * beta).clamp(-1.0, 1.0))).abs() < 1e-5,
            "{beta}: {yaw}"
        );
    }
}

#[test]
fn a_tanh_squashed_policy_takes_the_tanh_of_its_output_and_an_unknown_squash_is_named() {
    let squashed = |how: &str| {
        let extra = vec![("squash".to_string(), how.to_string())];
        Policy::from_bytes(
            &steering_policy_meta(LAYOUT_VERSION, 0.7, 50, extra),
            "steer",
        )
    };
    let p = squashed("tanh").unwrap();
    let mut obs = vec![0.0f32; p.observation_length()];
    for beta in [-0.5f32, -0.1, 0.0, 0.05, 0.2] {
        obs[1] = beta;
        let [thrust, yaw] = p.act(&obs);
        assert!((thrust - 0.7f64.tanh()).abs() < 1e-6);
        // tanh(4β): inside the bounds, where the clip would have cut −2 and 0.8 alike.
        assert!(
            (yaw - f64::from(4.0 * beta).tanh()).abs() < 1e-5,
            "{beta}: {yaw}"
        );
    }
    // `clip` is what a file without the key does.
    let clip = squashed("clip").unwrap();
    let plain = Policy::from_bytes(&steering_policy(LAYOUT_VERSION), "steer").unwrap();
    obs[1] = -0.4;
    assert_eq!(clip.act(&obs), plain.act(&obs));
    let err = squashed("sigmoid").unwrap_err().to_string();
    assert!(err.contains("squash") && err.contains("tanh"), "{err}");
}

#[test]
fn a_policy_steers_a_vessel_through_its_waypoints() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    std::fs::write(
        dir.join("steer.safetensors"),
        steering_policy(LAYOUT_VERSION),
    )
    .unwrap();
    let mut spec = ScenarioSpec::calm_trial(
        "motorboat",
        StartPose {
            heading_deg: 90.0, // north, while the first waypoint lies east
            ..StartPose::default()
        },
        ControllerSpec::Policy {
            path: "steer.safetensors".into(),
            radius: 15.0,
            speed: None,
        },
        90.0,
    );
    spec.vessels[0].waypoints = vec![[200.0, 0.0], [200.0, 250.0]];
    // A second vessel far away, so the radar has something to track.
    spec.vessels.push(VesselEntry {
        name: "other".into(),
        vessel: "motorboat".into(),
        start: StartPose {
            x: -300.0,
            y: -300.0,
            ..StartPose::default()
        },
        controller: ControllerSpec::default(),
        waypoints: Vec::new(),
    });
    let (_, summary) = run_scenario(&spec, &dir, |_, _| {}).unwrap();
    assert_eq!(
        summary.vessels["motorboat"].waypoints_reached, 2,
        "{:?}",
        summary.vessels["motorboat"]
    );
    // The summary has the time of each: in order, within the run.
    let times = &summary.vessels["motorboat"].waypoint_times_s;
    assert!(
        times.len() == 2 && 0.0 < times[0] && times[0] < times[1] && times[1] <= summary.sim_time_s
    );
}

#[test]
fn a_policy_for_another_layout_or_a_missing_file_is_refused_by_name() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    std::fs::write(
        dir.join("old.safetensors"),
        steering_policy(LAYOUT_VERSION + 1),
    )
    .unwrap();
    for (file, expected) in [
        ("old.safetensors", "layout"),
        ("missing.safetensors", "missing.safetensors"),
    ] {
        let spec = policy_trial(file, None, 1.0, vec![[100.0, 0.0]]);
        let err = aeolus_sim::world::World::from_spec(&spec, Path::new(&dir))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("vessels[0].controller.path") && err.contains(expected),
            "{err}"
        );
    }
}

/// The training scene's configuration with `rays` sonar rays, as JSON.
fn scene_with_rays(rays: usize) -> String {
    let mut spec = TrainingSpec::default();
    spec.sonar.rays = rays;
    serde_json::to_string(&spec).unwrap()
}

#[test]
fn a_policy_observes_through_the_sensors_it_was_trained_with() {
    // Trained with 9 sonar rays: its input is shorter than the default sensors give, and
    // it still runs, with its own sonar.
    let bytes = steering_policy_with(LAYOUT_VERSION, 0.7, 9, Some(scene_with_rays(9)));
    let p = Policy::from_bytes(&bytes, "nine").unwrap();
    assert_eq!(p.sensors.sonar.rays, 9);
    assert_eq!(p.observation_length(), p.sensors.layout().len);
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    std::fs::write(dir.join("nine.safetensors"), &bytes).unwrap();
    let spec = policy_trial("nine.safetensors", None, 60.0, vec![[150.0, 100.0]]);
    let (_, summary) = run_scenario(&spec, &dir, |_, _| {}).unwrap();
    assert_eq!(summary.vessels["motorboat"].waypoints_reached, 1);
    // A scene written by a later version, with a key this one does not know: its sensors
    // are read all the same.
    let mut later: serde_json::Value = serde_json::from_str(&scene_with_rays(9)).unwrap();
    later["from_a_later_version"] = serde_json::json!(1);
    let bytes = steering_policy_with(LAYOUT_VERSION, 0.7, 9, Some(later.to_string()));
    assert_eq!(
        Policy::from_bytes(&bytes, "later")
            .unwrap()
            .sensors
            .sonar
            .rays,
        9
    );
    // Weights for 9 rays with a scene of 50: refused, naming what the sensors give.
    let wrong = steering_policy_with(LAYOUT_VERSION, 0.7, 9, Some(scene_with_rays(50)));
    let err = Policy::from_bytes(&wrong, "wrong").unwrap_err().to_string();
    assert!(
        err.contains("the sensors it was trained with give"),
        "{err}"
    );
}

#[test]
fn a_cruise_speed_caps_the_policys_thrust() {
    // Full thrust: about 20 m/s on calm water; held to 5 m/s, it cruises at 5 and a few
    // tenths (the proportional cap's steady error).
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    std::fs::write(
        dir.join("full.safetensors"),
        steering_policy_with(LAYOUT_VERSION, 1.0, 50, None),
    )
    .unwrap();
    let final_speed = |speed: Option<f64>| {
        let spec = policy_trial("full.safetensors", speed, 30.0, vec![[5000.0, 0.0]]);
        let model = aeolus_sim::world::WorldModel::compile(&spec, &dir).unwrap();
        let mut world = aeolus_sim::world::World::new(model.clone(), 0).unwrap();
        let mut pilots = aeolus_sim::world::Pilots::new(&model);
        for _ in 0..1500 {
            pilots.act(&mut world);
            world.step();
        }
        world.body_state(0).linear_velocity.truncate().length()
    };
    let capped = final_speed(Some(5.0));
    assert!((5.0..5.8).contains(&capped), "{capped} m/s");
    assert!(final_speed(None) > 15.0);
    // Trained at a cruise speed (`[action] cruise_speed` in its file's scene): held to it
    // where the scenario names none, and the scenario's speed where it does.
    let mut trained = TrainingSpec::default();
    trained.action.cruise_speed = Some(5.0);
    std::fs::write(
        dir.join("full.safetensors"),
        steering_policy_with(
            LAYOUT_VERSION,
            1.0,
            50,
            Some(serde_json::to_string(&trained).unwrap()),
        ),
    )
    .unwrap();
    let own = final_speed(None);
    assert!((5.0..5.8).contains(&own), "{own} m/s");
    let named = final_speed(Some(8.0));
    assert!((8.0..8.8).contains(&named), "{named} m/s");
    // Out of range: named.
    let spec = policy_trial("full.safetensors", Some(-1.0), 1.0, vec![[100.0, 0.0]]);
    let err = aeolus_sim::world::World::from_spec(&spec, &dir)
        .unwrap_err()
        .to_string();
    assert!(err.contains("vessels[0].controller.speed"), "{err}");
}

#[test]
fn an_unknown_builtin_policy_lists_the_shipped_ones() {
    let err = Policy::open("builtin:nonesuch", Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(err.contains("no such built-in policy"), "{err}");
    for name in aeolus_sim::policy::builtin_policies() {
        assert!(err.contains(&format!("builtin:{name}")), "{err}");
        let p = Policy::open(&format!("builtin:{name}"), Path::new(".")).unwrap();
        // Its sensors' observation, and a residual's base's two actions behind it.
        assert_eq!(p.observation_length(), p.expected_observation_length());
    }
}

#[test]
fn a_course_steering_policy_is_held_on_its_course_by_the_heading_loop() {
    use aeolus_sim::task::{ActionSpec, Steering};
    // A policy trained with `[action] steering = "course"` (its file's scene says so): its
    // constant second action −0.5 is a course 45° to starboard of the waypoint's bearing,
    // which the pilot's heading loop holds; read as a yaw, the same −0.5 is a steady turn.
    let scene = |steering| {
        let spec = TrainingSpec {
            action: ActionSpec {
                steering,
                ..ActionSpec::default()
            },
            ..TrainingSpec::default()
        };
        vec![("scene".to_string(), serde_json::to_string(&spec).unwrap())]
    };
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    for (file, steering) in [("course", Steering::Course), ("yaw", Steering::Yaw)] {
        let bytes = affine_policy(LAYOUT_VERSION, [0.5, -0.5], 0.0, 50, scene(steering));
        assert_eq!(
            Policy::from_bytes(&bytes, file)
                .unwrap()
                .sensors
                .action
                .steering,
            steering
        );
        std::fs::write(dir.join(format!("{file}.safetensors")), bytes).unwrap();
    }
    let headings = |file: &str| {
        let spec = policy_trial(
            &format!("{file}.safetensors"),
            None,
            40.0,
            vec![[5000.0, 0.0]],
        );
        let model = aeolus_sim::world::WorldModel::compile(&spec, &dir).unwrap();
        let mut world = aeolus_sim::world::World::new(model.clone(), 0).unwrap();
        let mut pilots = aeolus_sim::world::Pilots::new(&model);
        let mut out = Vec::new();
        for _ in 0..2000 {
            pilots.act(&mut world);
            world.step();
            let p = world.centre_of_gravity(0).truncate();
            let bearing = (-p.y).atan2(5000.0 - p.x);
            let off = world.heading(0) - bearing;
            out.push(off.sin().atan2(off.cos()).to_degrees());
        }
        out
    };
    let course = headings("course");
    assert!(
        course[1500..].iter().all(|o| (o + 45.0).abs() < 3.0),
        "{:?}",
        &course[1500..1505]
    );
    let yaw = headings("yaw");
    let spread = yaw.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - yaw.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread > 300.0, "{spread}");
    // A file without the key steers by yaw, as every file before the option.
    let plain = Policy::from_bytes(&steering_policy(LAYOUT_VERSION), "plain").unwrap();
    assert_eq!(plain.sensors.action.steering, Steering::Yaw);
}

/// A residual policy on the SB-MPC base (`base` metadata) whose network gives
/// `sign`·(the base's action), exactly: its hidden units read the two inputs behind the
/// sensors' observation, where the pilot writes the base's (thrust, yaw), through the
/// SiLU identity SiLU(a·x) − SiLU(−a·x) = a·x.
fn residual_policy(sign: f32, base: &str) -> Vec<u8> {
    residual_policy_in(sign, base, None)
}

/// [`residual_policy`] with the training scene's JSON `scene` as its metadata.
fn residual_policy_in(sign: f32, base: &str, scene: Option<&str>) -> Vec<u8> {
    let len = ObservationLayout::new(50, &ObservationSpec::default()).len + 2;
    let a = 0.5f32;
    let mut w0 = vec![0.0f32; 4 * len];
    for (row, (input, s)) in [(len - 2, a), (len - 2, -a), (len - 1, a), (len - 1, -a)]
        .into_iter()
        .enumerate()
    {
        w0[row * len + input] = s;
    }
    let w1 = vec![sign / a, -sign / a, 0.0, 0.0, 0.0, 0.0, sign / a, -sign / a];
    let extra = [("base".to_string(), base.to_string())]
        .into_iter()
        .chain(scene.map(|s| ("scene".to_string(), s.to_string())))
        .collect();
    two_layer_policy(LAYOUT_VERSION, len, [&w0, &[0.0; 4], &w1, &[0.0; 2]], extra)
}

#[test]
fn a_residual_policy_sees_its_base_and_steers_by_the_sum() {
    // The network that adds nothing (0 times the base) sails the base, SB-MPC, to the
    // waypoint; the one that adds the base's negative cancels it exactly, and the vessel
    // lies where it started. So the base's action is what the network reads behind its
    // observation, and the vessel is steered by their sum.
    let base = r#"{"kind": "sbmpc", "stand_on_range": 190.0}"#;
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    for (file, sign) in [("adds_nothing", 0.0), ("cancels", -1.0)] {
        let bytes = residual_policy(sign, base);
        let p = Policy::from_bytes(&bytes, file).unwrap();
        assert_eq!(
            p.base,
            Some(aeolus_sim::policy::PolicyBase::Sbmpc {
                stand_on_range: Some(190.0),
                land_distance: 0.0,
            })
        );
        assert_eq!(p.observation_length(), p.expected_observation_length());
        std::fs::write(dir.join(format!("{file}.safetensors")), bytes).unwrap();
    }
    let run = |file: &str| {
        let spec = policy_trial(
            &format!("{file}.safetensors"),
            Some(5.0),
            60.0,
            vec![[150.0, 60.0]],
        );
        let (_, summary) = run_scenario(&spec, &dir, |_, _| {}).unwrap();
        summary.vessels["motorboat"].clone()
    };
    let sails = run("adds_nothing");
    assert_eq!(sails.waypoints_reached, 1, "{sails:?}");
    let still = run("cancels");
    assert_eq!(still.waypoints_reached, 0);
    // Against a policy that steers alone with action zero: the vessel settling into the
    // water from its start pose moves it the same few metres, and no more.
    std::fs::write(
        dir.join("idle.safetensors"),
        affine_policy(LAYOUT_VERSION, [0.0, 0.0], 0.0, 50, Vec::new()),
    )
    .unwrap();
    let idle = run("idle");
    assert!(
        (still.distance_m - idle.distance_m).abs() < 0.05 && idle.distance_m < 10.0,
        "{still:?} against {idle:?}"
    );
    // A file without `base` steers alone; an unknown base, a bad stand-on range or land
    // distance, or a
    // base on a policy steering by course, is refused naming `base`.
    let plain = steering_policy(LAYOUT_VERSION);
    assert!(Policy::from_bytes(&plain, "plain").unwrap().base.is_none());
    let with = |base: &str, scene: Option<&str>| {
        Policy::from_bytes(&residual_policy_in(0.0, base, scene), "residual").map(|_| ())
    };
    let err = with(r#"{"kind": "telepathy"}"#, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("metadata `base`"), "{err}");
    let err = with(r#"{"kind": "sbmpc", "stand_on_range": -5.0}"#, None)
        .unwrap_err()
        .to_string();
    assert!(err.contains("metadata `base`"), "{err}");
    let err = with(r#"{"kind": "sbmpc", "land_distance": -1.0}"#, None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("metadata `base`") && err.contains("land_distance"),
        "{err}"
    );
    let charted = r#"{"kind": "sbmpc", "stand_on_range": null, "land_distance": 40.0}"#;
    let p = Policy::from_bytes(&residual_policy_in(0.0, charted, None), "charted").unwrap();
    assert_eq!(p.base.unwrap().sbmpc_params().land_distance, 40.0);
    let scene = serde_json::to_string(&TrainingSpec::default()).unwrap();
    assert!(with(base, Some(&scene)).is_ok());
    let mut course = TrainingSpec::default();
    course.action.steering = aeolus_sim::task::Steering::Course;
    let err = with(base, Some(&serde_json::to_string(&course).unwrap()))
        .unwrap_err()
        .to_string();
    assert!(err.contains("steering by yaw"), "{err}");
    // The same weights under a scene whose sensors give two inputs fewer than it takes
    // less its base's: refused, naming the lengths.
    let mut fewer = TrainingSpec::default();
    fewer.sonar.rays = 49;
    let err = with(base, Some(&serde_json::to_string(&fewer).unwrap()))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("the sensors it was trained with give"),
        "{err}"
    );
}
