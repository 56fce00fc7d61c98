//! The classical baselines in the simulator, on their radar: velocity obstacles and
//! SB-MPC meet Imazu's head-on and crossing-from-starboard problems without collision,
//! passing port to port and astern, where the autopilot collides; both read the same
//! scenario keys as any controller, and an unknown one is refused by name; SB-MPC with a
//! stand-on range holds course for a vessel on its port side until the late range; and on
//! the world's chart SB-MPC keeps off the islands it ran onto without it.

use std::path::Path;

use aeolus_colreg::Side;
use aeolus_sim::eval::suite::SuiteSpec;
use aeolus_sim::eval::{EvalOptions, evaluate, own_controller};

fn imazu(cases: &[&str]) -> SuiteSpec {
    let mut suite = SuiteSpec::load("imazu").unwrap();
    suite.cases.retain(|c| cases.contains(&c.name.as_str()));
    suite
}

#[test]
fn both_baselines_pass_the_head_on_and_crossing_problems_where_the_autopilot_collides() {
    let suite = imazu(&["imazu-01", "imazu-02"]);
    for own in ["velocity_obstacle", "sbmpc", "autopilot"] {
        let options = EvalOptions {
            own: own_controller(own, &suite).unwrap(),
            ..EvalOptions::default()
        };
        let report = evaluate(&suite, own, &options, Path::new("."), |_, _| {}).unwrap();
        for case in &report.cases {
            let e = &case.encounters[0];
            if own == "autopilot" {
                assert!(
                    !case.collided_with.is_empty(),
                    "{own} {}: {case:?}",
                    case.case
                );
                continue;
            }
            assert!(case.success, "{own} {}: {:?}", case.case, e.verdict);
            assert!(case.collided_with.is_empty() && case.min_separation >= 30.0);
            match case.case.as_str() {
                "imazu-01" => {
                    assert_eq!(e.metrics.passing, Side::Port, "{own}");
                    assert!(e.metrics.max_starboard_deg > 5.0, "{own}: {:?}", e.metrics);
                }
                _ => assert!(!e.metrics.crossed_ahead, "{own}: crossed ahead"),
            }
        }
    }
}

#[test]
fn controller_names_are_checked() {
    let suite = imazu(&["imazu-01"]);
    for name in [
        "velocity_obstacle:truth",
        "sbmpc:radar",
        "policy:p.safetensors",
    ] {
        assert!(own_controller(name, &suite).is_ok(), "{name}");
    }
    let err = own_controller("sbmpc:sonar", &suite)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("own") && err.contains("velocity_obstacle"),
        "{err}"
    );
    let text = r#"
        [[vessels]]
        name = "own"
        vessel = "motorboat"
        start = { x = 0.0, y = 0.0, z = -0.45 }
        controller = { kind = "sbmpc", speed = 5.0, params = { horizon = 30.0, nonsense = 1 } }
        waypoints = [[0.0, 500.0]]
    "#;
    let err = aeolus_sim::scenario_file::parse_scenario(text, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("nonsense"), "{err}");
    // A value out of range is refused when the world is compiled, by its field.
    let text = text.replace("horizon = 30.0, nonsense = 1", "stand_on_range = -5.0");
    let spec = aeolus_sim::scenario_file::parse_scenario(&text, "bad.toml").unwrap();
    let err = aeolus_sim::world::WorldModel::compile(&spec, Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("params") && err.contains("stand_on_range"),
        "{err}"
    );
    assert!(own_controller("sbmpc_stand_on:truth", &suite).is_ok());
}

/// The paper's rule-17 case: the own ship crosses with a vessel on its port side that
/// steers for its own waypoint and avoids nobody.
#[test]
fn sbmpc_stand_on_holds_course_until_the_early_range_where_sbmpc_manoeuvres_at_once() {
    let mut suite = SuiteSpec::load("paper").unwrap();
    suite.cases.retain(|c| c.name == "rule15-crossing-stand-on");
    let early = aeolus_colreg::ScoreParams::default().early_range;
    for own in ["sbmpc", "sbmpc_stand_on"] {
        let options = EvalOptions {
            own: own_controller(own, &suite).unwrap(),
            ..EvalOptions::default()
        };
        let report = evaluate(&suite, own, &options, Path::new("."), |_, _| {}).unwrap();
        let case = &report.cases[0];
        let e = &case.encounters[0];
        let first = e.metrics.manoeuvre.expect("both act in the end").range;
        assert!(case.collided_with.is_empty(), "{own}: {case:?}");
        if own == "sbmpc" {
            assert!(first > 1.25 * early, "{own}: first manoeuvre at {first} m");
            assert!(!e.verdict.passed, "{own}: {:?}", e.verdict);
        } else {
            // It holds on until the give-way vessel's failure to act is apparent
            // (Rule 17(a)(ii)), then acts, turning to starboard, not toward the vessel,
            // and keeps the safe distance the run's success asks for.
            assert!(
                first <= early && first > 0.8 * early,
                "{own}: first manoeuvre at {first} m"
            );
            assert!(e.verdict.passed, "{own}: {:?}", e.verdict);
            assert!(case.success, "{own}: {case:?}");
            assert!(e.metrics.max_port_deg < 5.0, "{own}: {:?}", e.metrics);
        }
    }
}

/// Two cases of `random --seed 1 --islands` in which `sbmpc_stand_on` without the chart
/// (its `land_distance` 0, SB-MPC as it was) runs onto the island beside the route while
/// it keeps clear of the targets: with the chart it keeps off the land, clear of every
/// target as before, and reaches its waypoint.
#[test]
fn on_the_chart_sbmpc_keeps_off_the_island_it_ran_onto_without_it() {
    let mut suite =
        aeolus_sim::eval::random::random_suite(&aeolus_sim::eval::random::RandomSuite {
            cases: 114,
            seed: 1,
            islands: true,
            ..Default::default()
        })
        .unwrap();
    suite
        .cases
        .retain(|c| ["random-0050", "random-0113"].contains(&c.name.as_str()));
    assert_eq!(suite.cases.len(), 2);
    let run = |land_distance: f64| {
        let mut own = own_controller("sbmpc_stand_on", &suite).unwrap();
        if let aeolus_sim::world::ControllerSpec::Sbmpc { params, .. } = &mut own {
            params.land_distance = land_distance;
        }
        let options = EvalOptions {
            own,
            ..EvalOptions::default()
        };
        evaluate(
            &suite,
            "sbmpc_stand_on",
            &options,
            Path::new("."),
            |_, _| {},
        )
        .unwrap()
    };
    for case in &run(0.0).cases {
        assert!(case.terrain_contact, "{}: {case:?}", case.case);
    }
    for case in &run(aeolus_colav::sbmpc::SbmpcParams::default().land_distance).cases {
        assert!(!case.terrain_contact, "{}: {case:?}", case.case);
        assert!(
            case.reached && case.collided_with.is_empty(),
            "{}",
            case.case
        );
        assert!(case.min_separation >= 30.0, "{}", case.case);
    }
}
