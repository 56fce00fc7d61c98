//! The shipped policies (`assets/policies/colav.safetensors`, `builtin:colav`, and the
//! residual on SB-MPC, `builtin:colav_residual`): each loads, matches this build's
//! observation layout and the sensors it records, and keeps the own ship clear of the
//! target in the paper's three Fig. 13 encounters (rules 13, 14, 15).

use std::path::Path;

use aeolus_sim::eval::suite::SuiteSpec;
use aeolus_sim::eval::{EvalOptions, evaluate, own_controller};
use aeolus_sim::policy::{Policy, Squash, builtin_policies};
use aeolus_sim::task::LAYOUT_VERSION;
use aeolus_sim::training::TrainingSpec;

#[test]
fn the_shipped_policy_loads_and_records_how_it_was_trained() {
    assert!(
        builtin_policies().contains(&"colav"),
        "{:?}",
        builtin_policies()
    );
    let p = Policy::open("builtin:colav", Path::new(".")).unwrap();
    assert_eq!(p.layout_version, LAYOUT_VERSION);
    assert_eq!(p.observation_length(), p.sensors.layout().len);
    // Trained on the paper's 4 × 4 areas with the encounter waypoints, the COLREG shaping
    // with its clearance, apparent-action and stand-on terms, two traffic vessels an area,
    // the own-motion observation and a tanh-squashed mean
    // (`assets/training/own_motion/stand_on.toml`, from `apparent.toml`'s checkpoint).
    let scene: TrainingSpec = serde_json::from_str(p.scene.as_deref().unwrap()).unwrap();
    assert_eq!((scene.grid, scene.area_size), (4, 500.0));
    assert!(scene.encounters > 0.0 && scene.rewards.colreg.weight > 0.0);
    assert!(scene.rewards.colreg.clearance_weight > 0.0 && scene.agents_per_area == 4);
    assert!(scene.rewards.colreg.apparent_weight > 0.0);
    assert!(
        scene
            .rewards
            .colreg
            .stand_on_weight
            .is_some_and(|w| w > 0.0)
    );
    assert_eq!(p.squash, Squash::Tanh);
    assert!(scene.observation.own_motion && scene.observation.track_range);
    assert!(p.ppo.as_deref().unwrap().contains("learning_rate"));
}

#[test]
fn the_shipped_residual_policy_loads_with_its_base_and_how_it_was_trained() {
    use aeolus_sim::policy::PolicyBase;
    assert!(builtin_policies().contains(&"colav_residual"));
    let p = Policy::open("builtin:colav_residual", Path::new(".")).unwrap();
    assert_eq!(p.layout_version, LAYOUT_VERSION);
    // Its base is the benchmark's `sbmpc_stand_on`, and it observes the base's two actions
    // behind its sensors' observation.
    assert_eq!(
        p.base,
        Some(PolicyBase::Sbmpc {
            stand_on_range: Some(aeolus_sim::eval::SBMPC_STAND_ON_RANGE),
            land_distance: 0.0,
        })
    );
    assert_eq!(p.observation_length(), p.sensors.layout().len + 2);
    // Trained at the benchmark's 5 m/s against traffic on SB-MPC
    // (`assets/training/residual/sbmpc.toml`).
    let scene: TrainingSpec = serde_json::from_str(p.scene.as_deref().unwrap()).unwrap();
    assert_eq!(scene.action.cruise_speed, Some(5.0));
    let ppo: serde_json::Value = serde_json::from_str(p.ppo.as_deref().unwrap()).unwrap();
    assert_eq!(ppo["base"], "sbmpc");
    assert_eq!(ppo["traffic_helm"], "sbmpc");
}

#[test]
fn the_shipped_policies_keep_clear_in_the_papers_three_encounters() {
    for own in ["policy:builtin:colav", "policy:builtin:colav_residual"] {
        keeps_clear_in_the_papers_three_encounters(own);
    }
}

fn keeps_clear_in_the_papers_three_encounters(own: &str) {
    let mut suite = SuiteSpec::load("paper").unwrap();
    suite.cases.retain(|c| {
        [
            "rule13-overtaking",
            "rule14-head-on",
            "rule15-crossing-give-way",
        ]
        .contains(&c.name.as_str())
    });
    assert_eq!(suite.cases.len(), 3);
    let options = EvalOptions {
        own: own_controller(own, &suite).unwrap(),
        ..EvalOptions::default()
    };
    let report = evaluate(&suite, own, &options, Path::new("."), |_, _| {}).unwrap();
    for case in &report.cases {
        assert!(
            case.collided_with.is_empty() && !case.terrain_contact,
            "{own}, {}: {case:?}",
            case.case
        );
        assert!(case.reached, "{own}, {}: waypoint not reached", case.case);
    }
    // All three by the rules: overtaking and head-on with an alteration to starboard, port
    // to port; the crossing with an early, readily apparent one, astern of the stand-on
    // vessel (the sixth stage's apparent-action term).
    for case in &report.cases {
        assert!(
            case.colreg_passed,
            "{own}, {}: {:?}",
            case.case, case.encounters
        );
    }
}
