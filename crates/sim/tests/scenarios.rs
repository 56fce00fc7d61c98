//! Scenario files: the shipped encounters behave as their geometry says, and bad files fail
//! with the file, the key and what is allowed.

use std::path::{Path, PathBuf};

use aeolus_sim::run::run_scenario;
use aeolus_sim::scenario_file::{DEFAULT_SCENARIO, load_scenario, parse_scenario};
use aeolus_sim::world::{SeaSpec, World};

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/scenarios")
        .join(name)
}

#[test]
fn head_on_autopilots_without_avoidance_collide() {
    let spec = load_scenario(&scenario("head_on.toml")).unwrap();
    let (_, summary) = run_scenario(&spec, Path::new("."), |_, _| {}).unwrap();
    let ego = &summary.vessels["ego"];
    assert!(ego.vessel_collisions >= 1, "{ego:?}");
    assert!(summary.vessels["target"].vessel_collisions >= 1);
    // The summary names the partner and the closest point of approach.
    assert_eq!(ego.collided_with, ["target"]);
    assert_eq!(summary.vessels["target"].collided_with, ["ego"]);
    let cpa = ego.cpa["target"];
    assert_eq!(cpa.distance_m, ego.min_separation_m["target"]);
    assert!(
        cpa.distance_m < 8.0 && (10.0..40.0).contains(&cpa.time_s),
        "{cpa:?}"
    );
    assert_eq!(ego.waypoint_times_s.len(), ego.waypoints_reached);
    // The first vessel's encounter is judged: head-on, failed by the collision.
    let verdict = &summary.colreg["target"];
    assert_eq!(verdict.situation, aeolus_colreg::Situation::HeadOn);
    assert_eq!(verdict.rule, "14");
    assert!(
        !verdict.passed && verdict.failures.iter().any(|f| f == "collision"),
        "{verdict:?}"
    );
    assert!(verdict.min_distance_m < 8.0, "{verdict:?}");
    // They met about 250 m from each start, at the 10 m/s the autopilots hold.
    assert!(
        (ego.mean_speed_m_s - 10.0).abs() < 1.5,
        "{}",
        ego.mean_speed_m_s
    );
}

#[test]
fn offset_tracks_pass_clear() {
    let mut spec = load_scenario(&scenario("head_on.toml")).unwrap();
    // Calm water keeps the test quick; the encounter is the same.
    spec.sea = SeaSpec::default();
    for (v, y) in spec.vessels.iter_mut().zip([25.0, -25.0]) {
        v.start.y = y;
        v.waypoints = vec![[-v.waypoints[0][0].signum() * -300.0, y]];
    }
    let (_, summary) = run_scenario(&spec, Path::new("."), |_, _| {}).unwrap();
    let ego = &summary.vessels["ego"];
    assert_eq!(ego.vessel_collisions, 0, "{ego:?}");
    assert!(ego.collided_with.is_empty());
    assert!(ego.min_separation_m["target"] > 30.0 && ego.min_separation_m["target"] < 60.0);
    assert_eq!(ego.waypoint_times_s.len(), ego.waypoints_reached);
    // 50 m apart (under the 60 m risk distance) on reciprocal courses: head-on, and as
    // neither altered course to starboard, failed, though safely apart.
    let verdict = &summary.colreg["target"];
    assert_eq!(verdict.situation, aeolus_colreg::Situation::HeadOn);
    assert!(!verdict.passed, "{verdict:?}");
    assert!(
        verdict.failures.iter().all(|f| f != "collision"),
        "{verdict:?}"
    );
    assert!(
        verdict.failures.iter().any(|f| f.contains("starboard")),
        "{verdict:?}"
    );
}

#[test]
fn every_shipped_scenario_and_the_default_build_a_world() {
    for name in [
        "head_on.toml",
        "crossing.toml",
        "overtaking.toml",
        "default.toml",
    ] {
        let spec = load_scenario(&scenario(name)).unwrap();
        World::from_spec(&spec, Path::new(".")).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let embedded = parse_scenario(DEFAULT_SCENARIO, "default").unwrap();
    assert_eq!(embedded, load_scenario(&scenario("default.toml")).unwrap());
}

#[test]
fn bad_scenarios_name_the_key() {
    let base = std::fs::read_to_string(scenario("head_on.toml")).unwrap();
    let cases = [
        (
            base.replace("duration = 40.0", "duration = 40.0\ndurration = 3.0"),
            "durration",
        ),
        (
            base.replace("wind_speed = 4.0", "wind_speed = \"fast\""),
            "wind_speed",
        ),
        (
            base.replace(
                "kind = \"autopilot\", speed = 10.0",
                "kind = \"autopilot\", speed = 10.0, sped = 1.0",
            ),
            "sped",
        ),
    ];
    for (text, key) in cases {
        let err = parse_scenario(&text, "bad.toml").unwrap_err().to_string();
        assert!(
            err.contains(key) && err.contains("bad.toml"),
            "{key}: {err}"
        );
    }
    let world_err = |text: &str| {
        World::from_spec(&parse_scenario(text, "bad.toml").unwrap(), Path::new("."))
            .unwrap_err()
            .to_string()
    };
    let overlap = base.replace("x = 250.0, y = 0.0", "x = -247.0, y = 1.0");
    assert!(
        world_err(&overlap).contains("vessels[1].start")
            && world_err(&overlap).contains("overlaps")
    );
    let nan = base.replace("x = 250.0", "x = nan");
    assert!(world_err(&nan).contains("vessels[1].start"));
    let missing = base.replace(
        "vessel = \"motorboat\"\nstart = { x = 250.0",
        "vessel = \"no/such.toml\"\nstart = { x = 250.0",
    );
    assert!(
        world_err(&missing).contains("vessels[1].vessel")
            && world_err(&missing).contains("no/such.toml")
    );
    let fetch = base.replace("fetch = 5000.0", "fetch = -1.0");
    assert!(world_err(&fetch).contains("fetch"));
    let dt = base.replace("dt = 0.02", "dt = 0.5");
    assert!(world_err(&dt).contains("dt"));
    let tolerance = base.replace("dt = 0.02", "dt = 0.02\ncollision_tolerance = 2.0");
    assert!(
        world_err(&tolerance).contains("collision_tolerance")
            && world_err(&tolerance).contains("[0, 1] m")
    );
    let region = base.replace(
        "dt = 0.02",
        "dt = 0.02\nregions = [{ min = [0.0, 0.0], max = [0.0, 0.0] }]",
    );
    assert!(world_err(&region).contains("regions[0]"));
    let unknown = base.replace(
        "dt = 0.02",
        "dt = 0.02\nregions = [{ min = [0.0, 0.0], max = [1.0, 1.0], size = 3 }]",
    );
    let err = parse_scenario(&unknown, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("size"), "{err}");
}

#[test]
fn unphysical_values_are_refused_by_name() {
    use aeolus_sim::world::{ControllerSpec, ScenarioSpec, StartPose};
    let base = || {
        let mut spec = ScenarioSpec::calm_trial(
            "motorboat",
            StartPose {
                z: -0.45,
                ..Default::default()
            },
            ControllerSpec::Autopilot {
                speed: 5.0,
                radius: 15.0,
            },
            10.0,
        );
        spec.vessels[0].waypoints = vec![[500.0, 0.0]];
        spec
    };
    let calm = |speed: f64, direction: f64| SeaSpec::Calm {
        wind_speed: speed,
        wind_direction_deg: direction,
    };
    type Edit = Box<dyn Fn(&mut aeolus_sim::world::ScenarioSpec)>;
    let cases: Vec<(&str, Edit)> = vec![
        (
            "sea.calm.wind_speed",
            Box::new(move |s| s.sea = calm(f64::NAN, 0.0)),
        ),
        (
            "sea.calm.wind_speed",
            Box::new(move |s| s.sea = calm(1e9, 0.0)),
        ),
        (
            "sea.calm.wind_direction_deg",
            Box::new(move |s| s.sea = calm(4.0, f64::NAN)),
        ),
        (
            "vessels[0].start.heading_deg",
            Box::new(|s| s.vessels[0].start.heading_deg = 1e300),
        ),
        (
            "vessels[0].start.speed",
            Box::new(|s| s.vessels[0].start.speed = 3e8),
        ),
        (
            "vessels[0].start.x",
            Box::new(|s| s.vessels[0].start.x = 1e12),
        ),
        (
            "vessels[0].start.y",
            Box::new(|s| s.vessels[0].start.y = f64::INFINITY),
        ),
        ("duration", Box::new(|s| s.duration = 1e300)),
        ("weather.rain", Box::new(|s| s.weather.rain = f64::NAN)),
        (
            "weather.fog_visibility",
            Box::new(|s| s.weather.fog_visibility = 0.0),
        ),
        (
            "vessels[0].waypoints[0]",
            Box::new(|s| s.vessels[0].waypoints[0] = [1e12, 0.0]),
        ),
    ];
    for (key, edit) in cases {
        let mut spec = base();
        edit(&mut spec);
        let err = World::from_spec(&spec, Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(err.contains(key) && err.contains("allowed"), "{key}: {err}");
    }
    // At the bounds, a world builds; a strong calm wind is accepted and steps finitely.
    let mut spec = base();
    spec.sea = calm(100.0, 3600.0);
    spec.vessels[0].start.x = 1e5 - 1.0;
    spec.vessels[0].waypoints = vec![[1e5 - 1.0, 500.0]];
    let (world, summary) = run_scenario(&spec, Path::new("."), |_, _| {}).unwrap();
    assert!(world.body_state(0).position.is_finite());
    assert!(summary.vessels["motorboat"].mean_speed_m_s.is_finite());
}

#[test]
fn points_have_exactly_two_coordinates() {
    let text = std::fs::read_to_string(scenario("default.toml")).unwrap();
    let three = text.replacen(
        "waypoints = [[300.0, 0.0]]",
        "waypoints = [[300.0, 0.0, 7.0]]",
        1,
    );
    assert_ne!(three, text);
    let err = parse_scenario(&three, "bad.toml").unwrap_err().to_string();
    assert!(
        err.contains("waypoints") && err.contains("allowed 2"),
        "{err}"
    );
    let one = text.replacen("waypoints = [[300.0, 0.0]]", "waypoints = [[300.0]]", 1);
    assert!(
        parse_scenario(&one, "bad.toml")
            .unwrap_err()
            .to_string()
            .contains("1 coordinates")
    );
    // The shipped scenarios still read.
    assert!(parse_scenario(&text, "default.toml").is_ok());
}

#[test]
fn a_vessel_too_heavy_to_float_is_refused_and_a_suspicious_one_warned_of() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().join("out");
    aeolus_hull::library::write_builtin_vessels(&dir).unwrap();
    let text = std::fs::read_to_string(dir.join("motorboat.toml")).unwrap();
    let mass_line = text.lines().find(|l| l.starts_with("mass =")).unwrap();
    std::fs::write(
        dir.join("heavy.toml"),
        text.replace(mass_line, "mass = 1e12"),
    )
    .unwrap();
    let scenario = |vessel: &str, speed: f64| {
        format!(
            "duration = 1.0\n[sea.calm]\n[[vessels]]\nname = \"v\"\nvessel = \"{vessel}\"\n\
             start = {{ x = 0.0, y = 0.0, heading_deg = 0.0, speed = {speed} }}\n\
             controller = {{ kind = \"constant\", thrust = 0.0, yaw = 0.0 }}\n"
        )
    };
    let spec = parse_scenario(&scenario("heavy.toml", 0.0), "heavy").unwrap();
    let err = World::from_spec(&spec, &dir).unwrap_err().to_string();
    assert!(
        err.contains("vessels[0].vessel") && err.contains("sinks"),
        "{err}"
    );
    // Its own file floats, with no warning; started at 60 m/s (over twice its 25 m/s
    // top speed) it is accepted with a warning that names the key.
    let spec = parse_scenario(&scenario("motorboat.toml", 0.0), "ok").unwrap();
    assert!(
        World::from_spec(&spec, &dir)
            .unwrap()
            .model
            .warnings
            .is_empty()
    );
    let spec = parse_scenario(&scenario("motorboat.toml", 60.0), "fast").unwrap();
    let warnings = &World::from_spec(&spec, &dir).unwrap().model.warnings;
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0].contains("vessels[0].start.speed"),
        "{warnings:?}"
    );
}

#[test]
fn a_large_fleet_summarises_each_vessels_nearest_pairs_only() {
    // 40 boats on a 60 m grid: more than ALL_PAIRS_UP_TO, so each names its 5 nearest
    // (a boat's neighbours along the row and the column, 60 m away, come first).
    let mut text = String::from("duration = 0.5\n[sea.calm]\n");
    for k in 0..40 {
        let (x, y) = ((k % 8) as f64 * 60.0, (k / 8) as f64 * 60.0);
        text += &format!(
            "[[vessels]]\nname = \"v{k}\"\nvessel = \"motorboat\"\n\
             start = {{ x = {x}, y = {y}, heading_deg = 0.0, speed = 0.0 }}\n\
             controller = {{ kind = \"constant\", thrust = 0.0, yaw = 0.0 }}\n"
        );
    }
    let spec = parse_scenario(&text, "fleet").unwrap();
    let (_, summary) = run_scenario(&spec, Path::new("."), |_, _| {}).unwrap();
    assert_eq!(summary.pairs, "nearest 5");
    for (name, v) in &summary.vessels {
        assert_eq!(v.cpa.len(), aeolus_sim::run::NEAREST_PAIRS, "{name}");
        let gaps: Vec<f64> = v.min_separation_m.values().copied().collect();
        assert!(
            gaps.iter().all(|g| (55.0..130.0).contains(g)),
            "{name}: {gaps:?}"
        );
    }
    let v9 = &summary.vessels["v9"]; // inside the grid: four neighbours at 60 m
    let near = v9
        .min_separation_m
        .values()
        .filter(|g| (**g - 60.0).abs() < 1.0);
    assert_eq!(near.count(), 4, "{:?}", v9.min_separation_m);
    // A run of two vessels names every pair.
    let spec = parse_scenario(DEFAULT_SCENARIO, "default").unwrap();
    let mut spec = spec;
    spec.duration = 0.5;
    let (_, summary) = run_scenario(&spec, Path::new("."), |_, _| {}).unwrap();
    assert_eq!(summary.pairs, "all");
    assert_eq!(summary.vessels["ego"].cpa.len(), 1);
}

#[test]
fn a_scenarios_cameras_are_names_or_tables_with_intrinsics_and_bad_tables_name_the_key() {
    use aeolus_sim::world::ScenarioCamera;
    let base = std::fs::read_to_string(scenario("head_on.toml")).unwrap();
    let with = |cameras: &str| format!("cameras = {cameras}\n{base}");
    let spec = parse_scenario(
        &with(r#"["ego", { camera = "overview", width = 320, fov_deg = 70.0 }]"#),
        "cameras.toml",
    )
    .unwrap();
    assert_eq!(
        spec.cameras,
        vec![
            ScenarioCamera::named("ego"),
            ScenarioCamera {
                camera: "overview".into(),
                width: Some(320),
                height: None,
                fov_deg: Some(70.0),
            },
        ]
    );
    for (cameras, says) in [
        (r#"[{ camera = "ego", fov = 70.0 }]"#, "unknown field `fov`"),
        (r#"[{ width = 320 }]"#, "missing field `camera`"),
        (r#"[{ camera = "ego", width = -5 }]"#, "width"),
        ("[3]", "a camera as --camera names it"),
    ] {
        let err = parse_scenario(&with(cameras), "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(says) && err.contains("bad.toml"),
            "{cameras}: {err}"
        );
    }
}
