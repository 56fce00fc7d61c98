//! A suite's encounter as an agent's episode: the observation follows its layout, the
//! radar finds the target, steering straight at the waypoint through a head-on target ends
//! in contact and the collision penalty, and bad input names itself.

use std::path::Path;

use aeolus_sim::eval::encounter::EncounterEnv;
use aeolus_sim::eval::suite::SuiteSpec;
use aeolus_sim::task::Outcome;
use aeolus_sim::training::TrainingSpec;

#[test]
fn a_head_on_encounter_sailed_straight_ends_in_contact() {
    let suite = SuiteSpec::load("imazu").unwrap();
    let mut env = EncounterEnv::new(suite, TrainingSpec::default(), Path::new(".")).unwrap();
    assert_eq!(env.cases(), 22);
    assert_eq!(env.case_names()[0], "imazu-01");
    env.reset(0, 0).unwrap();
    let len = env.layout.len;
    let (low, high) = env.layout.bounds(&env.config.observation);
    let beta = env.layout.slice("o_wp.beta").unwrap().start;
    // The first track's distance ratio: the empty slot's value until the radar finds the
    // target.
    let first_track = env.layout.slice("o_d").unwrap().start;
    let empty = env.config.observation.empty_track()[0];
    let mut obs = vec![0.0f32; len];
    let mut contact = false;
    let mut penalised = false;
    let mut tracked = false;
    for _ in 0..400 {
        env.observe(&mut obs);
        for k in 0..len {
            assert!(low[k] <= obs[k] && obs[k] <= high[k], "o[{k}] = {}", obs[k]);
        }
        tracked |= obs[first_track] < empty;
        let yaw = (4.0 * obs[beta] as f64).clamp(-1.0, 1.0);
        let step = env.step([0.35, yaw]).unwrap();
        contact |= step.collision;
        penalised |= step.terms.r_col < 0.0;
        if step.outcome != Outcome::Running {
            break;
        }
    }
    assert!(tracked);
    assert!(
        contact && penalised,
        "no collision sailing straight into a head-on target"
    );
    // Bad input.
    assert!(env.reset(22, 0).unwrap_err().to_string().contains("case"));
    let err = env.step([f64::NAN, 0.0]).unwrap_err().to_string();
    assert!(err.contains("thrust"), "{err}");
}

#[test]
fn with_course_steering_the_offset_zero_sails_into_the_head_on_target_and_a_turn_holds() {
    use aeolus_sim::task::{ActionSpec, Steering};
    // Course steering: the second action is the course offset from the waypoint's bearing
    // (negative to starboard), held by the heading loop. Offset 0 is the straight run at
    // the head-on target of imazu-01 (contact, as the yaw helm's straight run above);
    // −0.5 holds a course 45° to starboard of the waypoint's bearing and keeps clear.
    let config = TrainingSpec {
        action: ActionSpec {
            steering: Steering::Course,
            ..ActionSpec::default()
        },
        ..TrainingSpec::default()
    };
    let sail = |a: f64| {
        let suite = SuiteSpec::load("imazu").unwrap();
        let mut env = EncounterEnv::new(suite, config.clone(), Path::new(".")).unwrap();
        env.reset(0, 0).unwrap();
        let beta = env.layout.slice("o_wp.beta").unwrap().start;
        let mut obs = vec![0.0f32; env.layout.len];
        let (mut contact, mut offsets) = (false, Vec::new());
        for _ in 0..400 {
            let step = env.step([0.35, a]).unwrap();
            contact |= step.collision;
            env.observe(&mut obs);
            // β, the waypoint's bearing off the heading over π: the heading is −β·π off
            // the bearing.
            offsets.push(-f64::from(obs[beta]) * 180.0);
            if step.outcome != Outcome::Running {
                break;
            }
        }
        (contact, offsets)
    };
    let (contact, _) = sail(0.0);
    assert!(contact, "the offset 0 runs straight at the head-on target");
    let (contact, offsets) = sail(-0.5);
    assert!(!contact);
    let settled = &offsets[300..];
    assert!(
        settled.iter().all(|o| (o + 45.0).abs() < 3.0),
        "{:?}",
        &settled[..5]
    );
}

#[test]
fn a_cruise_speed_holds_full_thrust_to_it_in_an_encounter() {
    use aeolus_sim::task::{ActionSpec, Steering};
    // Full thrust, 45° off the head-on target's line so as to keep clear, for 30 s: with
    // `[action] cruise_speed = 5` the own ship's speed (its track's last sample) settles
    // just above 5 m/s, as in the training scene; free, it runs far past it.
    let speed_after = |cruise_speed| {
        let config = TrainingSpec {
            action: ActionSpec {
                steering: Steering::Course,
                cruise_speed,
                ..ActionSpec::default()
            },
            ..TrainingSpec::default()
        };
        let suite = SuiteSpec::load("imazu").unwrap();
        let mut env = EncounterEnv::new(suite, config, Path::new(".")).unwrap();
        env.reset(0, 0).unwrap();
        for _ in 0..300 {
            env.step([1.0, -0.5]).unwrap();
        }
        let report = env.report(0);
        report.tracks[0].samples.last().unwrap().speed()
    };
    let capped = speed_after(Some(5.0));
    assert!((4.9..5.8).contains(&capped), "{capped} m/s");
    let free = speed_after(None);
    assert!(free > 10.0, "{free} m/s");
}
