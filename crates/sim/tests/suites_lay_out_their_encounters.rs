//! The built-in encounter suites and the random generator's: every target, with nobody
//! acting, meets the own ship
//! (DCPA ≈ 0) from 300-600 m away, and is in the situation the suite says; and the
//! autopilot, which does not avoid anybody, collides in the paper's head-on case and its
//! report says so.

use std::path::Path;

use aeolus_colreg::{Sample, ScoreParams, Situation, classify, cpa};
use aeolus_sim::eval::random::{RandomSuite, random_suite};
use aeolus_sim::eval::suite::{BUILTIN_SUITES, SuiteSpec};
use aeolus_sim::eval::{EvalOptions, evaluate, own_controller};
use glam::DVec2;

#[test]
fn every_built_in_or_generated_case_meets_the_own_ship_in_the_expected_situation() {
    let p = ScoreParams::default();
    let mut suites: Vec<SuiteSpec> = BUILTIN_SUITES
        .iter()
        .map(|(name, _)| SuiteSpec::load(name).unwrap())
        .collect();
    suites.push(
        random_suite(&RandomSuite {
            cases: 60,
            seed: 3,
            islands: true,
            ..Default::default()
        })
        .unwrap(),
    );
    for suite in &suites {
        assert!(!suite.cases.is_empty());
        for case in &suite.cases {
            let layout = suite.layout(case);
            let own = Sample {
                t: 0.0,
                position: layout.own_start,
                velocity: DVec2::Y * suite.own_speed,
                heading: std::f64::consts::FRAC_PI_2,
            };
            for (k, &(at, heading, speed)) in layout.targets.iter().enumerate() {
                let target = Sample {
                    t: 0.0,
                    position: at,
                    velocity: DVec2::from_angle(heading) * speed,
                    heading,
                };
                let range = at.distance(own.position);
                assert!(
                    (300.0 - 1e-6..=600.0 + 1e-6).contains(&range),
                    "{}/{} target {k}: starts {range:.0} m away",
                    suite.name,
                    case.name
                );
                let (t, d) = cpa(own.position, own.velocity, target.position, target.velocity);
                assert!(d < 1e-6, "{} target {k}: DCPA {d}", case.name);
                assert!((t - layout.meet_at[k]).abs() < 1e-6);
                assert_eq!(
                    classify(&own, &target, &p),
                    case.targets[k].expect,
                    "{}/{} target {k}",
                    suite.name,
                    case.name
                );
            }
            // The scenario compiles: starts and waypoints in open water, no overlaps.
            let spec = suite.scenario(case, own_controller("autopilot", suite).unwrap());
            aeolus_sim::world::WorldModel::compile(&spec, Path::new("."))
                .unwrap_or_else(|e| panic!("{}/{}: {e}", suite.name, case.name));
        }
    }
    let imazu = SuiteSpec::load("imazu").unwrap();
    assert_eq!(imazu.cases.len(), 22);
}

#[test]
fn the_autopilot_collides_in_the_paper_head_on_case_and_the_report_says_so() {
    let mut suite = SuiteSpec::load("paper").unwrap();
    suite.cases.retain(|c| c.name == "rule14-head-on");
    let options = EvalOptions {
        own: own_controller("autopilot", &suite).unwrap(),
        ..EvalOptions::default()
    };
    let report = evaluate(&suite, "autopilot", &options, Path::new("."), |_, _| {}).unwrap();
    let case = &report.cases[0];
    assert_eq!(case.encounters[0].metrics.situation, Situation::HeadOn);
    assert_eq!(case.collided_with, ["target1"]);
    assert!(!case.success && !case.colreg_passed && case.score == 0.0);
    assert!(
        case.encounters[0]
            .verdict
            .failures
            .iter()
            .any(|f| f == "collision")
    );
    let all = report.tallies.last().unwrap();
    assert_eq!(
        (all.family.as_str(), all.runs, all.collisions),
        ("all", 1, 1)
    );
    assert!(report.markdown().contains("target1: collision"));
}
