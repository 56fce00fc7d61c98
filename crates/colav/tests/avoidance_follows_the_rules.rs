//! The planners' choices in canonical encounters: with nobody near they follow the
//! guidance; meeting head-on they turn to starboard; a vessel crossing from starboard they
//! pass astern of (turning to starboard or slowing, never crossing ahead); a vessel
//! crossing from port they stand on for until collision is close (SB-MPC with its
//! `stand_on_range`; Johansen's acts at once); and the velocity
//! obstacle's choice never enters a safety radius within the horizon when it need not.

use aeolus_colav::sbmpc::{self, Behaviour, SbmpcParams};
use aeolus_colav::vo::{self, VoParams};
use aeolus_colav::{Vessel, time_to_enter};
use glam::DVec2;
use proptest::prelude::*;

const NORTH: f64 = std::f64::consts::FRAC_PI_2;

fn boat(x: f64, y: f64, heading: f64, speed: f64) -> Vessel {
    Vessel {
        position: DVec2::new(x, y),
        velocity: DVec2::from_angle(heading) * speed,
        heading,
    }
}

fn own() -> Vessel {
    boat(0.0, 0.0, NORTH, 5.0)
}

/// Whether velocity `u` of the own ship turns to starboard (clockwise) of north.
fn starboard_of_north(u: DVec2) -> bool {
    DVec2::Y.perp_dot(u) < -1e-9
}

#[test]
fn the_time_to_enter_a_circle_is_the_root_of_its_quadratic() {
    // From 100 m east, closing at 10 m/s along x, a 20 m circle is entered after 8 s.
    let t = time_to_enter(DVec2::new(100.0, 0.0), DVec2::new(-10.0, 0.0), 20.0, 60.0);
    assert!((t.unwrap() - 8.0).abs() < 1e-12);
    // Offset 30 m: never within 20 m; within 40 m at (100 − √(40² − 30²))/10 s.
    let d = DVec2::new(100.0, 30.0);
    assert!(time_to_enter(d, DVec2::new(-10.0, 0.0), 20.0, 60.0).is_none());
    let t = time_to_enter(d, DVec2::new(-10.0, 0.0), 40.0, 60.0).unwrap();
    assert!((t - (100.0 - 700f64.sqrt()) / 10.0).abs() < 1e-12);
    // Beyond the horizon, opening, or already inside.
    assert!(time_to_enter(DVec2::new(1000.0, 0.0), DVec2::new(-10.0, 0.0), 20.0, 60.0).is_none());
    assert!(time_to_enter(DVec2::new(100.0, 0.0), DVec2::new(10.0, 0.0), 20.0, 60.0).is_none());
    assert_eq!(
        time_to_enter(DVec2::new(5.0, 0.0), DVec2::ZERO, 20.0, 60.0),
        Some(0.0)
    );
}

#[test]
fn with_nobody_near_both_follow_the_guidance() {
    let preferred = DVec2::new(0.0, 5.0);
    let far = [boat(2000.0, 0.0, 0.0, 5.0)];
    assert_eq!(
        vo::choose(&own(), &far, preferred, preferred, &VoParams::default()),
        preferred
    );
    let b = sbmpc::choose(
        &own(),
        &far,
        None,
        NORTH,
        5.0,
        Behaviour::default(),
        &SbmpcParams::default(),
    );
    assert_eq!(b, Behaviour::default());
}

#[test]
fn meeting_head_on_both_turn_to_starboard() {
    let target = [boat(0.0, 250.0, -NORTH, 5.0)];
    let preferred = DVec2::new(0.0, 5.0);
    let u = vo::choose(&own(), &target, preferred, preferred, &VoParams::default());
    assert!(starboard_of_north(u), "VO chose {u:?}");
    let b = sbmpc::choose(
        &own(),
        &target,
        None,
        NORTH,
        5.0,
        Behaviour::default(),
        &SbmpcParams::default(),
    );
    assert!(b.course_offset_deg > 0.0, "SB-MPC chose {b:?}");
}

#[test]
fn a_vessel_crossing_from_starboard_is_passed_astern() {
    // It heads west from the starboard bow, on a collision course (both at (0, 200) after
    // 40 s).
    let target = [boat(200.0, 200.0, std::f64::consts::PI, 5.0)];
    let preferred = DVec2::new(0.0, 5.0);
    let u = vo::choose(&own(), &target, preferred, preferred, &VoParams::default());
    // Relative to the target, the own ship moves clockwise of the line of sight: astern.
    let d = target[0].position;
    let w = u - target[0].velocity;
    assert!(d.perp_dot(w) < 0.0, "VO chose {u:?}: crosses ahead");
    assert!(
        starboard_of_north(u) || u.length() < 5.0 - 1e-9,
        "VO chose {u:?}"
    );
    let b = sbmpc::choose(
        &own(),
        &target,
        None,
        NORTH,
        5.0,
        Behaviour::default(),
        &SbmpcParams::default(),
    );
    let u = b.velocity(NORTH, 5.0);
    let w = u - target[0].velocity;
    assert!(d.perp_dot(w) <= 0.0, "SB-MPC chose {b:?}: crosses ahead");
}

#[test]
fn a_vessel_crossing_from_port_is_stood_on_for_until_collision_is_close() {
    let preferred = DVec2::new(0.0, 5.0);
    let p = VoParams::default();
    // 40 s from collision: hold course and speed.
    let far = [boat(-200.0, 200.0, 0.0, 5.0)];
    assert_eq!(
        vo::choose(&own(), &far, preferred, preferred, &p),
        preferred
    );
    // 10 s from collision (inside the stand-on time): act, but not to port.
    let close = [boat(-50.0, 50.0, 0.0, 5.0)];
    let u = vo::choose(&own(), &close, preferred, preferred, &p);
    assert_ne!(u, preferred);
    assert!(DVec2::Y.perp_dot(u) <= 1e-9, "turned to port: {u:?}");
}

/// SB-MPC's choice for the own ship heading north at 5 m/s among `targets`, with
/// `stand_on_range`.
fn sbmpc_with(targets: &[Vessel], stand_on_range: Option<f64>) -> Behaviour {
    let p = SbmpcParams {
        stand_on_range,
        ..SbmpcParams::default()
    };
    sbmpc::choose(&own(), targets, None, NORTH, 5.0, Behaviour::default(), &p)
}

#[test]
fn with_a_stand_on_range_sbmpc_holds_course_for_a_vessel_it_stands_on_for_until_that_close() {
    // Crossing from port on a collision course (both at (0, 200) after 40 s), 283 m off:
    // Johansen's SB-MPC manoeuvres at once; with the range it holds course and speed.
    let crossing = [boat(-200.0, 200.0, 0.0, 5.0)];
    assert_ne!(sbmpc_with(&crossing, None), Behaviour::default());
    assert_eq!(sbmpc_with(&crossing, Some(80.0)), Behaviour::default());
    // Overtaken: a vessel astern at 8 m/s, 150 m off, running it down.
    let overtaking = [boat(0.0, -150.0, NORTH, 8.0)];
    assert_ne!(sbmpc_with(&overtaking, None), Behaviour::default());
    assert_eq!(sbmpc_with(&overtaking, Some(80.0)), Behaviour::default());
    // 10 s from collision (71 m): it acts, and not to port (rule 17(c)).
    let close = [boat(-50.0, 50.0, 0.0, 5.0)];
    let b = sbmpc_with(&close, Some(80.0));
    assert_ne!(b, Behaviour::default());
    assert!(b.course_offset_deg >= 0.0, "turned to port: {b:?}");
    // A vessel it must give way to (crossing from starboard) still counts at 283 m: the
    // option is rule 17's, not a delay of every action.
    let give_way = [boat(200.0, 200.0, std::f64::consts::PI, 5.0)];
    assert_eq!(
        sbmpc_with(&give_way, Some(80.0)),
        sbmpc_with(&give_way, None)
    );
    assert_ne!(sbmpc_with(&give_way, Some(80.0)), Behaviour::default());
}

#[test]
fn sbmpc_weighs_the_close_targets_less_those_it_stands_on_for_beyond_its_range() {
    let p = SbmpcParams {
        stand_on_range: Some(80.0),
        ..SbmpcParams::default()
    };
    let give_way = boat(200.0, 200.0, std::f64::consts::PI, 5.0);
    let stand_on = boat(-200.0, 200.0, 0.0, 5.0);
    let far = boat(0.0, 400.0, -NORTH, 5.0);
    // Beyond the close distance (300 m): nothing weighed, the nominal behaviour.
    assert!(sbmpc::counted(&own(), &[far], &p).is_empty());
    let (me, targets) = (own(), [give_way, stand_on, far]);
    let weighed = sbmpc::counted(&me, &targets, &p);
    assert_eq!(weighed.len(), 1);
    assert_eq!(weighed[0].0.position, give_way.position);
    assert!(
        weighed[0].1,
        "the own ship gives way to a vessel on its starboard bow"
    );
    // Without the range the stand-on target counts, and the own ship need not give way.
    let pair = [give_way, stand_on];
    let all = sbmpc::counted(&me, &pair, &SbmpcParams::default());
    assert_eq!(all.len(), 2);
    assert!(!all[1].1);
}

#[test]
fn bad_velocity_obstacle_parameters_name_the_field() {
    assert!(VoParams::default().validate().is_ok());
    let bad = |f: fn(&mut VoParams)| {
        let mut p = VoParams::default();
        f(&mut p);
        p.validate().unwrap_err()
    };
    assert!(bad(|p| p.heading_step_deg = 0.0).contains("heading_step_deg"));
    assert!(bad(|p| p.heading_step_deg = f64::NAN).contains("heading_step_deg"));
    assert!(bad(|p| p.max_turn_deg = -1.0).contains("max_turn_deg"));
    assert!(bad(|p| p.safety_radius = 0.0).contains("safety_radius"));
    assert!(bad(|p| p.horizon = f64::INFINITY).contains("horizon"));
    assert!(bad(|p| p.stand_on_time = -1.0).contains("stand_on_time"));
    assert!(bad(|p| p.slowdown_weight = f64::NAN).contains("slowdown_weight"));
    assert!(bad(|p| p.speed_factors[4] = 1.5).contains("speed_factors"));
    // The edges allowed: no stand-on wait, no turn, a single step.
    let mut edge = VoParams {
        stand_on_time: 0.0,
        max_turn_deg: 0.0,
        heading_step_deg: 180.0,
        ..VoParams::default()
    };
    assert!(edge.validate().is_ok());
    edge.max_turn_deg = 180.0;
    assert!(edge.validate().is_ok());
}

#[test]
fn bad_sbmpc_parameters_name_the_field() {
    assert!(SbmpcParams::default().validate().is_ok());
    for (p, field) in [
        (
            SbmpcParams {
                stand_on_range: Some(-1.0),
                ..SbmpcParams::default()
            },
            "stand_on_range",
        ),
        (
            SbmpcParams {
                stand_on_range: Some(f64::NAN),
                ..SbmpcParams::default()
            },
            "stand_on_range",
        ),
        (
            SbmpcParams {
                horizon: 0.0,
                ..SbmpcParams::default()
            },
            "horizon",
        ),
        (
            SbmpcParams {
                safe_distance: f64::INFINITY,
                ..SbmpcParams::default()
            },
            "safe_distance",
        ),
        (
            SbmpcParams {
                course_offsets_deg: vec![],
                ..SbmpcParams::default()
            },
            "course_offsets_deg",
        ),
        (
            SbmpcParams {
                land_distance: -1.0,
                ..SbmpcParams::default()
            },
            "land_distance",
        ),
        (
            SbmpcParams {
                grounding_cost: f64::NAN,
                ..SbmpcParams::default()
            },
            "grounding_cost",
        ),
        (
            SbmpcParams {
                land_horizon: -1.0,
                ..SbmpcParams::default()
            },
            "land_horizon",
        ),
    ] {
        let e = p.validate().unwrap_err();
        assert!(e.contains(field), "{e}");
    }
}

proptest! {
    #[test]
    fn the_velocity_obstacle_choice_keeps_clear_when_it_can(
        x in -400.0f64..400.0, y in 100.0f64..400.0, heading in -3.1f64..3.1, speed in 0.5f64..6.0,
    ) {
        let p = VoParams::default();
        let target = boat(x, y, heading, speed);
        prop_assume!(target.position.length() > p.safety_radius + 10.0);
        let preferred = DVec2::new(0.0, 5.0);
        let u = vo::choose(&own(), &[target], preferred, preferred, &p);
        prop_assert!(u.length() <= 5.0 + 1e-9);
        // Stopping is always a candidate; a target this far (and slower than 6 m/s) can
        // always be avoided within 60 s by some candidate, so the choice never enters the
        // radius unless standing on.
        let enters = time_to_enter(target.position, target.velocity - u, p.safety_radius, p.horizon);
        let stand_on = matches!(
            aeolus_colreg::classify(&own().sample(), &target.sample(), &aeolus_colreg::ScoreParams::default()).role(),
            aeolus_colreg::Role::StandOn
        );
        prop_assert!(enters.is_none() || stand_on, "chose {u:?}, enters after {enters:?}");
    }
}
