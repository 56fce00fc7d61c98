//! The COLREG shaping reward r_C against hand-worked encounters: the own vessel heads north
//! at 5 m/s, the targets at 5 m/s on a collision course unless said.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

use aeolus_colreg::Situation;
use aeolus_sensors::{SonarReturn, Track};
use aeolus_task::{
    ColregShaping, EncounterMemory, OwnMotion, RewardInput, RewardParams, StandOnReference,
    apparent_term, classify_track, clearance_term, colreg_shaping, keep_course_term, land_term,
    shaping_term, stand_on_change, step_reward, update_situations,
};
use glam::DVec2;

/// The own vessel on `heading` (rad counterclockwise from east) at `speed`.
fn own(heading: f64, speed: f64) -> OwnMotion {
    OwnMotion {
        velocity: DVec2::from_angle(heading) * speed,
        heading,
        waypoint: None,
        land: f64::INFINITY,
    }
}

/// An encounter in `situation` begun on a northerly heading.
fn memory(situation: Situation) -> EncounterMemory {
    EncounterMemory {
        target: 7,
        situation,
        heading: FRAC_PI_2,
    }
}

/// The track of a target at world position `at` (own vessel at the origin on `heading`)
/// moving at `velocity`.
fn track(own: &OwnMotion, at: DVec2, velocity: DVec2) -> Track {
    let bearing = at.y.atan2(at.x) - own.heading;
    Track {
        target: 7,
        distance: at.length(),
        bearing: (bearing + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI,
        incoming: 0.0,
        orbital: 0.0,
        velocity: velocity.extend(0.0),
        age: 0.0,
    }
}

fn on() -> ColregShaping {
    ColregShaping {
        weight: 0.1,
        ..ColregShaping::default()
    }
}

#[test]
fn head_on_a_turn_to_starboard_pays_and_a_turn_to_port_costs() {
    let p = on();
    let north = own(FRAC_PI_2, 5.0);
    let ahead = DVec2::new(0.0, 200.0);
    let south = DVec2::new(0.0, -5.0);
    let t = track(&north, ahead, south);
    assert_eq!(classify_track(&north, &t, &p), Some(Situation::HeadOn));
    assert!(
        shaping_term(&north, &t, &memory(Situation::HeadOn), &p).abs() < 1e-12,
        "collision course"
    );
    // 20° to starboard: the relative velocity crosses the line of sight anticlockwise at
    // 5·sin 20° m/s, out of a relative speed |(0, −5) − 5·(sin 20°, cos 20°)|.
    let turn = 20f64.to_radians();
    let starboard = own(FRAC_PI_2 - turn, 5.0);
    let t = track(&starboard, ahead, south);
    let relative = (DVec2::new(0.0, -5.0) - starboard.velocity).length();
    let expected = 5.0 * turn.sin() / relative;
    assert!(
        (shaping_term(&starboard, &t, &memory(Situation::HeadOn), &p) - expected).abs() < 1e-12
    );
    let port = own(FRAC_PI_2 + turn, 5.0);
    let t = track(&port, ahead, south);
    assert!((shaping_term(&port, &t, &memory(Situation::HeadOn), &p) + expected).abs() < 1e-12);
}

#[test]
fn an_encounter_keeps_the_situation_it_began_in() {
    let p = on();
    let north = own(FRAC_PI_2, 5.0);
    let (ahead, south) = (DVec2::new(0.0, 200.0), DVec2::new(0.0, -5.0));
    let mut situations = Vec::new();
    update_situations(&north, &[track(&north, ahead, south)], &p, &mut situations);
    assert_eq!(situations, vec![memory(Situation::HeadOn)]);
    // After 20° to starboard the target lies on the port bow, where a fresh look would
    // stand on; the encounter stays head-on.
    let turned = own(FRAC_PI_2 - 20f64.to_radians(), 5.0);
    let t = track(&turned, ahead, south);
    assert_eq!(
        classify_track(&turned, &t, &p),
        Some(Situation::CrossingStandOn)
    );
    update_situations(&turned, &[t], &p, &mut situations);
    assert_eq!(situations, vec![memory(Situation::HeadOn)]);
    // Past and clear (astern and opening), the encounter ends.
    let past = track(&turned, DVec2::new(-30.0, -40.0), south);
    update_situations(&turned, &[past], &p, &mut situations);
    assert!(situations.is_empty());
    // Out of range, or untracked, it ends too.
    update_situations(&north, &[track(&north, ahead, south)], &p, &mut situations);
    update_situations(&north, &[], &p, &mut situations);
    assert!(situations.is_empty());
}

#[test]
fn crossing_the_give_way_vessel_is_paid_for_passing_astern_and_charged_for_crossing_ahead() {
    let p = on();
    // From 150 m east and north, heading west: both at the point (0, 150) after 30 s.
    let at = DVec2::new(150.0, 150.0);
    let west = DVec2::new(-5.0, 0.0);
    let north = own(FRAC_PI_2, 5.0);
    let t = track(&north, at, west);
    assert_eq!(
        classify_track(&north, &t, &p),
        Some(Situation::CrossingGiveWay)
    );
    // At speed v northward:
    for v in [2.5, 5.0, 10.0] {
        let o = own(FRAC_PI_2, v);
        let term = shaping_term(
            &o,
            &track(&o, at, west),
            &memory(Situation::CrossingGiveWay),
            &p,
        );
        // The relative velocity (−5, −v) crosses the line of sight anticlockwise at
        // (5 − v)/√2 m/s out of √(25 + v²).
        let expected = (5.0 - v) / 2f64.sqrt() / (25.0 + v * v).sqrt();
        assert!(
            (term - expected).abs() < 1e-12,
            "v = {v}: {term} against {expected}"
        );
    }
}

#[test]
fn the_stand_on_vessel_is_charged_for_changing_course_until_the_late_range() {
    let p = on();
    // Mirrored: from the west, heading east, the target gives way to the own vessel.
    let north = own(FRAC_PI_2, 5.0);
    let east = DVec2::new(5.0, 0.0);
    let far = track(&north, DVec2::new(-150.0, 150.0), east);
    assert_eq!(
        classify_track(&north, &far, &p),
        Some(Situation::CrossingStandOn)
    );
    let stand_on = memory(Situation::CrossingStandOn);
    let term = |o: &OwnMotion, at: DVec2| shaping_term(o, &track(o, at, east), &stand_on, &p);
    assert_eq!(term(&north, DVec2::new(-150.0, 150.0)), 0.0, "course held");
    // 10° to port costs a third (of the 30° reference), to starboard as much; 45°, all.
    let port = own(FRAC_PI_2 + 10f64.to_radians(), 5.0);
    assert!((term(&port, DVec2::new(-150.0, 150.0)) + 1.0 / 3.0).abs() < 1e-12);
    let starboard = own(FRAC_PI_2 - 10f64.to_radians(), 5.0);
    assert!((term(&starboard, DVec2::new(-150.0, 150.0)) + 1.0 / 3.0).abs() < 1e-12);
    let hard = own(FRAC_PI_2 - 45f64.to_radians(), 5.0);
    assert_eq!(term(&hard, DVec2::new(-150.0, 150.0)), -1.0, "at most −1");
    // Inside the late range rule 17 lets it act.
    assert_eq!(term(&hard, DVec2::new(-50.0, 50.0)), 0.0);
}

#[test]
fn the_stand_on_options_reach_farther_charge_sooner_and_allow_the_waypoint_course() {
    let p = ColregShaping {
        stand_on_range: Some(600.0),
        stand_on_deg: Some(10.0),
        ..on()
    };
    let north = own(FRAC_PI_2, 5.0);
    // At 450 m (beyond the 300 m range, inside the stand-on range): a vessel giving way
    // to the own one from 45° on the port bow begins an encounter, a head-on one not yet.
    let s = 450.0 / 2f64.sqrt();
    let (east, south) = (DVec2::new(5.0, 0.0), DVec2::new(0.0, -5.0));
    let stand_on_far = track(&north, DVec2::new(-s, s), east);
    let head_on_far = track(&north, DVec2::new(0.0, 450.0), south);
    assert_eq!(
        classify_track(&north, &stand_on_far, &p),
        Some(Situation::CrossingStandOn)
    );
    assert_eq!(classify_track(&north, &head_on_far, &p), None);
    assert_eq!(
        classify_track(&north, &stand_on_far, &on()),
        None,
        "default"
    );
    let mut situations = Vec::new();
    update_situations(&north, &[stand_on_far, head_on_far], &p, &mut situations);
    assert_eq!(situations, vec![memory(Situation::CrossingStandOn)]);
    // A head-on encounter begun inside 300 m ends when it is 450 m off; the stand-on one
    // is kept there.
    let mut head_on = vec![EncounterMemory {
        target: 8,
        ..memory(Situation::HeadOn)
    }];
    let mut far_8 = head_on_far;
    far_8.target = 8;
    update_situations(&north, &[far_8], &p, &mut head_on);
    assert!(head_on.is_empty());
    update_situations(&north, &[stand_on_far], &p, &mut situations);
    assert_eq!(situations.len(), 1);

    // Whole at 10°: 5° costs half.
    let stand_on = memory(Situation::CrossingStandOn);
    let at = DVec2::new(-150.0, 150.0);
    let term =
        |o: &OwnMotion, p: &ColregShaping| shaping_term(o, &track(o, at, east), &stand_on, p);
    let five = own(FRAC_PI_2 - 5f64.to_radians(), 5.0);
    assert!((term(&five, &p) + 0.5).abs() < 1e-12);

    // The encounter began heading north; the waypoint bears north-east (45°, π/4 from
    // east). Settled on the waypoint's bearing, 45° from the north: charged wholly from
    // the encounter's heading, not at all from either or the waypoint's.
    let from = |stand_on_reference| ColregShaping {
        stand_on_reference,
        ..p
    };
    let (either, waypoint) = (
        from(StandOnReference::Either),
        from(StandOnReference::Waypoint),
    );
    let toward = |heading: f64| OwnMotion {
        waypoint: Some(FRAC_PI_4),
        ..own(heading, 5.0)
    };
    assert_eq!(term(&toward(FRAC_PI_4), &p), -1.0);
    assert_eq!(term(&toward(FRAC_PI_4), &either), 0.0);
    assert_eq!(term(&toward(FRAC_PI_4), &waypoint), 0.0);
    // 5° off the north (40° off the waypoint): the lesser, 5°, counts with either; the
    // waypoint's 40° alone, the whole, with the waypoint.
    let off = toward(FRAC_PI_2 - 5f64.to_radians());
    assert!((stand_on_change(&off, &stand_on, &either) - 5f64.to_radians()).abs() < 1e-12);
    assert!((term(&off, &either) + 0.5).abs() < 1e-12);
    assert!((stand_on_change(&off, &stand_on, &waypoint) - 40f64.to_radians()).abs() < 1e-12);
    assert_eq!(term(&off, &waypoint), -1.0);
    // 20° past the waypoint's bearing (65° off the north): 20° counts with either.
    let past = toward(FRAC_PI_4 - 20f64.to_radians());
    assert!((stand_on_change(&past, &stand_on, &either) - 20f64.to_radians()).abs() < 1e-12);
    // Across the ±180° cut: heading 175°, waypoint bearing −175°, 10° apart.
    let cut = OwnMotion {
        waypoint: Some(-175f64.to_radians()),
        ..own(175f64.to_radians(), 5.0)
    };
    assert!((stand_on_change(&cut, &stand_on, &waypoint) - 10f64.to_radians()).abs() < 1e-12);
    // Without a waypoint both read the encounter's heading alone.
    let lost = OwnMotion {
        waypoint: None,
        ..toward(FRAC_PI_4)
    };
    assert_eq!(term(&lost, &either), -1.0);
    assert_eq!(term(&lost, &waypoint), -1.0);
    // A weight of its own: the stand-on term under w_so, a give-way one under w_C.
    let weighted = ColregShaping {
        stand_on_weight: Some(2.0),
        ..p
    };
    let target = |o: &OwnMotion, at: DVec2, v: DVec2, situation| {
        let t = track(o, at, v);
        let e = memory(situation);
        (
            colreg_shaping(o, &[t], &[e], &weighted),
            shaping_term(o, &t, &e, &weighted),
        )
    };
    let (r_c, term) = target(&five, at, east, Situation::CrossingStandOn);
    assert!(term < 0.0 && (r_c - 2.0 * term).abs() < 1e-12);
    let (r_c, term) = target(
        &five,
        DVec2::new(150.0, 150.0),
        -east,
        Situation::CrossingGiveWay,
    );
    assert!(term != 0.0 && (r_c - 0.1 * term).abs() < 1e-12);
    // The give-way terms do not read it.
    assert_eq!(
        apparent_term(
            &toward(FRAC_PI_4),
            &memory(Situation::CrossingGiveWay),
            &waypoint
        ),
        1.0
    );
}

#[test]
fn overtaking_safe_slow_and_distant_targets_get_no_term() {
    let p = on();
    let north = own(FRAC_PI_2, 5.0);
    // Overtaking a slower vessel on the same course: the distance penalties cover it.
    let slower = track(&north, DVec2::new(0.0, 100.0), DVec2::new(0.0, 2.0));
    assert_eq!(
        classify_track(&north, &slower, &p),
        Some(Situation::Overtaking)
    );
    assert_eq!(
        shaping_term(&north, &slower, &memory(Situation::Overtaking), &p),
        0.0
    );
    // Passing 100 m clear (beyond the risk distance), adrift, or beyond the range.
    let clear = track(&north, DVec2::new(100.0, 200.0), DVec2::new(0.0, -5.0));
    let adrift = track(&north, DVec2::new(0.0, 200.0), DVec2::new(0.0, -0.1));
    let far = track(&north, DVec2::new(0.0, 400.0), DVec2::new(0.0, -5.0));
    for t in [clear, adrift, far] {
        assert_eq!(classify_track(&north, &t, &p), None, "{t:?}");
    }
}

#[test]
fn the_shaping_adds_to_the_papers_total_and_is_off_by_default() {
    let north = own(FRAC_PI_2 - 20f64.to_radians(), 5.0);
    let tracks = [track(&north, DVec2::new(0.0, 200.0), DVec2::new(0.0, -5.0))];
    let situations = [memory(Situation::HeadOn)];
    let input = RewardInput {
        velocity: north.velocity,
        forward: DVec2::from_angle(north.heading),
        to_waypoint: DVec2::Y,
        collision: false,
        sonar: &[],
        sonar_range: 150.0,
        tracks: &tracks,
        max_speed: 25.0,
        max_steps: 10_000.0,
        encounters: &situations,
    };
    let paper = step_reward(&input, &RewardParams::default());
    assert_eq!(paper.r_c, 0.0);
    let shaped_params = RewardParams {
        colreg: on(),
        ..RewardParams::default()
    };
    let shaped = step_reward(&input, &shaped_params);
    let term = shaping_term(&north, &tracks[0], &situations[0], &on());
    assert!(term > 0.0);
    assert!((shaped.r_c - 0.1 * term).abs() < 1e-15);
    assert!((shaped.r_c - colreg_shaping(&north, &tracks, &situations, &on())).abs() < 1e-15);
    assert!((shaped.r_total - (paper.r_total + shaped.r_c)).abs() < 1e-12);
    assert_eq!(shaped.reward, shaped.r_total);

    // The waypoint reaches the stand-on term through the reward's input: a stand-on
    // vessel 20° to starboard of the heading its encounter began on, on its waypoint's
    // bearing, is charged the whole 10° with the encounter's heading alone, nothing with
    // the waypoint's.
    let port_target = [track(
        &north,
        DVec2::new(-150.0, 150.0),
        DVec2::new(5.0, 0.0),
    )];
    let stand_on = [memory(Situation::CrossingStandOn)];
    let params = |stand_on_reference| RewardParams {
        colreg: ColregShaping {
            stand_on_deg: Some(10.0),
            stand_on_reference,
            ..on()
        },
        ..RewardParams::default()
    };
    let input = RewardInput {
        to_waypoint: input.forward,
        tracks: &port_target,
        encounters: &stand_on,
        ..input
    };
    let r_c = |reference| step_reward(&input, &params(reference)).r_c;
    assert!((r_c(StandOnReference::Encounter) + 0.1).abs() < 1e-12);
    assert_eq!(r_c(StandOnReference::Waypoint), 0.0);
}

#[test]
fn the_clearance_term_charges_every_target_inside_the_safe_distance_linearly() {
    let north = own(FRAC_PI_2, 5.0);
    let params = ColregShaping {
        clearance_weight: 0.2,
        safe_distance: 30.0,
        ..ColregShaping::default()
    };
    // A target 12 m off the starboard beam, one 45 m ahead and one at exactly d_safe.
    let near = track(&north, DVec2::new(12.0, 0.0), DVec2::new(0.0, 5.0));
    let far = track(&north, DVec2::new(0.0, 45.0), DVec2::new(0.0, -5.0));
    let edge = track(&north, DVec2::new(-30.0, 0.0), DVec2::ZERO);
    assert!((clearance_term(&near, &params) - -(1.0 - 12.0 / 30.0)).abs() < 1e-15);
    assert_eq!(clearance_term(&far, &params), 0.0);
    assert_eq!(clearance_term(&edge, &params), 0.0);
    // Whatever the situation and without any encounter under way: w_clear · Σ terms.
    let tracks = [near, far, edge];
    let r_c = colreg_shaping(&north, &tracks, &[], &params);
    assert!((r_c - 0.2 * -0.6).abs() < 1e-15);
    // Off by default, and it adds to the situation terms when both are on.
    assert_eq!(
        colreg_shaping(&north, &tracks, &[], &ColregShaping::default()),
        0.0
    );
    let head_on = [track(
        &own(FRAC_PI_2 - 0.3, 5.0),
        DVec2::new(0.0, 20.0),
        DVec2::new(0.0, -5.0),
    )];
    let turned = own(FRAC_PI_2 - 0.3, 5.0);
    let both = ColregShaping {
        weight: 0.1,
        ..params
    };
    let situations = [memory(Situation::HeadOn)];
    let expected = 0.1 * shaping_term(&turned, &head_on[0], &situations[0], &both)
        + 0.2 * -(1.0 - 20.0 / 30.0);
    assert!((colreg_shaping(&turned, &head_on, &situations, &both) - expected).abs() < 1e-15);
}

#[test]
fn the_give_way_vessel_is_paid_for_a_held_turn_to_starboard_up_to_the_apparent_angle() {
    let p = ColregShaping {
        apparent_weight: 0.3,
        course_deg: 30.0,
        ..ColregShaping::default()
    };
    let deg = f64::to_radians;
    // Begun heading north: 15° to starboard is half the apparent angle, 45° all of it
    // (capped), and a turn to port or no turn earns nothing.
    for situation in [Situation::HeadOn, Situation::CrossingGiveWay] {
        let m = memory(situation);
        let turned = |by_deg: f64| apparent_term(&own(FRAC_PI_2 - deg(by_deg), 5.0), &m, &p);
        assert!((turned(15.0) - 0.5).abs() < 1e-12, "{situation:?}");
        assert!((turned(45.0) - 1.0).abs() < 1e-12, "{situation:?}");
        assert_eq!(turned(0.0), 0.0);
        assert_eq!(turned(-20.0), 0.0);
    }
    // The duty is the give-way vessel's: standing on, overtaking or being overtaken, none.
    for situation in [
        Situation::CrossingStandOn,
        Situation::Overtaking,
        Situation::Overtaken,
    ] {
        let turned = own(FRAC_PI_2 - deg(30.0), 5.0);
        assert_eq!(apparent_term(&turned, &memory(situation), &p), 0.0);
    }
    // Across the ±180° cut: begun on −170°, now on 175°, is 15° to starboard.
    let west = EncounterMemory {
        heading: deg(-170.0),
        ..memory(Situation::CrossingGiveWay)
    };
    assert!((apparent_term(&own(deg(175.0), 5.0), &west, &p) - 0.5).abs() < 1e-12);
    // In r_C: w_app times the term while the target is tracked, nothing once it is not,
    // and off by default.
    let turned = own(FRAC_PI_2 - deg(15.0), 5.0);
    let stand_on_vessel = track(&turned, DVec2::new(150.0, 150.0), DVec2::new(-5.0, 0.0));
    let encounter = [memory(Situation::CrossingGiveWay)];
    let r_c = colreg_shaping(&turned, &[stand_on_vessel], &encounter, &p);
    assert!((r_c - 0.3 * 0.5).abs() < 1e-12);
    assert_eq!(colreg_shaping(&turned, &[], &encounter, &p), 0.0);
    // Two give-way encounters begun on different headings: the sum of their terms (begun
    // 10° further to port, this turn is 25° from the second's heading: 5/6).
    let second = EncounterMemory {
        target: 8,
        heading: FRAC_PI_2 + deg(10.0),
        ..memory(Situation::HeadOn)
    };
    let head_on_vessel = Track {
        target: 8,
        ..track(&turned, DVec2::new(0.0, 300.0), DVec2::new(0.0, -5.0))
    };
    assert!((apparent_term(&turned, &second, &p) - 25.0 / 30.0).abs() < 1e-12);
    let r_c = colreg_shaping(
        &turned,
        &[stand_on_vessel, head_on_vessel],
        &[encounter[0], second],
        &p,
    );
    assert!((r_c - 0.3 * (0.5 + 25.0 / 30.0)).abs() < 1e-12);
    let off = ColregShaping::default();
    assert_eq!(
        colreg_shaping(&turned, &[stand_on_vessel], &encounter, &off),
        0.0
    );
}

#[test]
fn the_course_keeping_term_charges_the_angle_off_the_waypoint_where_no_duty_is_under_way() {
    let deg = f64::to_radians;
    let p = ColregShaping {
        keep_weight: 0.4,
        keep_deg: 10.0,
        late_range: 80.0,
        keep_land_range: 100.0,
        ..ColregShaping::default()
    };
    // Waypoint due north; heading 5° to starboard of it is half the whole charge, 30°
    // all of it (capped), on the waypoint nothing; to port as to starboard.
    let heading = |off_deg: f64| OwnMotion {
        waypoint: Some(FRAC_PI_2),
        ..own(FRAC_PI_2 - deg(off_deg), 5.0)
    };
    let keep =
        |o: &OwnMotion, tracks: &[Track], e: &[EncounterMemory]| keep_course_term(o, tracks, e, &p);
    assert!((keep(&heading(5.0), &[], &[]) + 0.5).abs() < 1e-12);
    assert_eq!(keep(&heading(30.0), &[], &[]), -1.0);
    assert_eq!(keep(&heading(0.0), &[], &[]), 0.0);
    assert!((keep(&heading(-5.0), &[], &[]) + 0.5).abs() < 1e-12);
    // Across the ±180° cut: heading 175°, waypoint bearing −175°, 10° apart: whole.
    let cut = OwnMotion {
        waypoint: Some(deg(-175.0)),
        ..own(deg(175.0), 5.0)
    };
    assert!((keep(&cut, &[], &[]) + 1.0).abs() < 1e-12);
    // No waypoint, no term.
    assert_eq!(keep(&own(FRAC_PI_2, 5.0), &[], &[]), 0.0);
    // A give-way encounter under way with a tracked target lifts it (the turn is owed);
    // a stand-on one does not (rule 17(a)(i): keep the course); a give-way memory whose
    // target is no longer tracked does not either.
    let off = heading(20.0);
    let far = track(&off, DVec2::new(150.0, 150.0), DVec2::new(-5.0, 0.0));
    let give_way = [memory(Situation::CrossingGiveWay)];
    let stand_on = [memory(Situation::CrossingStandOn)];
    assert_eq!(keep(&off, &[far], &give_way), 0.0);
    assert_eq!(keep(&off, &[far], &stand_on), -1.0);
    assert_eq!(keep(&off, &[], &give_way), -1.0);
    // Any target inside the late range lifts it (rule 17(a)(ii)), one at it too.
    let near = track(&off, DVec2::new(-60.0, 20.0), DVec2::new(5.0, 0.0));
    let at = track(&off, DVec2::new(80.0, 0.0), DVec2::new(0.0, 5.0));
    assert_eq!(keep(&off, &[near], &stand_on), 0.0);
    assert_eq!(keep(&off, &[at], &[]), 0.0);
    // Land nearer than keep_land_range lifts it; at the range it is charged.
    let by_land = |land: f64| OwnMotion { land, ..off };
    assert_eq!(keep(&by_land(99.0), &[], &[]), 0.0);
    assert_eq!(keep(&by_land(100.0), &[], &[]), -1.0);
    // In r_C: w_keep times the term, added to the stand-on term it stands beside.
    let with_stand_on = ColregShaping {
        weight: 0.1,
        stand_on_deg: Some(10.0),
        ..p
    };
    let r_c = colreg_shaping(&off, &[far], &stand_on, &with_stand_on);
    let stand_on_part = 0.1 * shaping_term(&off, &far, &stand_on[0], &with_stand_on);
    assert!((r_c - (stand_on_part - 0.4)).abs() < 1e-12);
    assert_eq!(
        colreg_shaping(&off, &[], &[], &ColregShaping::default()),
        0.0
    );
    // Through the reward's input: the sonar's nearest hit is the land's distance
    // (fraction × range), and a hit nearer than keep_land_range lifts the term.
    let ray = |fraction: f64| SonarReturn {
        direction: glam::DVec3::X,
        bearing: 0.0,
        hit: fraction < 1.0,
        fraction,
    };
    let params = RewardParams {
        colreg: p,
        ..RewardParams::default()
    };
    let sonar_far = [ray(1.0), ray(0.9)];
    let sonar_near = [ray(1.0), ray(0.9), ray(0.5)];
    let input = |sonar| RewardInput {
        velocity: off.velocity,
        forward: DVec2::from_angle(off.heading),
        to_waypoint: DVec2::Y,
        collision: false,
        sonar,
        sonar_range: 150.0,
        tracks: &[],
        max_speed: 25.0,
        max_steps: 10_000.0,
        encounters: &[],
    };
    // 0.9 × 150 = 135 m: charged; 0.5 × 150 = 75 m: lifted.
    assert!((step_reward(&input(&sonar_far), &params).r_c + 0.4).abs() < 1e-12);
    assert_eq!(step_reward(&input(&sonar_near), &params).r_c, 0.0);
}

#[test]
fn bad_shaping_constants_name_their_key() {
    let mut params = RewardParams::default();
    params.colreg.weight = -1.0;
    let e = params.validate("rewards").unwrap_err();
    assert_eq!(e.key, "rewards.colreg.weight");
    params.colreg = ColregShaping {
        late_range: 500.0,
        ..ColregShaping::default()
    };
    let e = params.validate("rewards").unwrap_err();
    assert_eq!(e.key, "rewards.colreg.late_range");
    params.colreg = ColregShaping {
        safe_distance: 0.0,
        ..ColregShaping::default()
    };
    let e = params.validate("rewards").unwrap_err();
    assert_eq!(e.key, "rewards.colreg.safe_distance");
    params.colreg = ColregShaping {
        apparent_weight: f64::NAN,
        ..ColregShaping::default()
    };
    let e = params.validate("rewards").unwrap_err();
    assert_eq!(e.key, "rewards.colreg.apparent_weight");
    // A stand-on range inside the late range would charge nothing.
    for (bad, key) in [
        (
            ColregShaping {
                stand_on_range: Some(50.0),
                ..ColregShaping::default()
            },
            "rewards.colreg.stand_on_range",
        ),
        (
            ColregShaping {
                stand_on_weight: Some(-1.0),
                ..ColregShaping::default()
            },
            "rewards.colreg.stand_on_weight",
        ),
        (
            ColregShaping {
                stand_on_deg: Some(f64::NAN),
                ..ColregShaping::default()
            },
            "rewards.colreg.stand_on_deg",
        ),
        (
            ColregShaping {
                keep_weight: -0.5,
                ..ColregShaping::default()
            },
            "rewards.colreg.keep_weight",
        ),
        (
            ColregShaping {
                keep_deg: 0.0,
                ..ColregShaping::default()
            },
            "rewards.colreg.keep_deg",
        ),
        (
            ColregShaping {
                keep_land_range: f64::INFINITY,
                ..ColregShaping::default()
            },
            "rewards.colreg.keep_land_range",
        ),
        (
            ColregShaping {
                land_weight: -0.1,
                ..ColregShaping::default()
            },
            "rewards.colreg.land_weight",
        ),
        (
            ColregShaping {
                land_distance: 0.0,
                ..ColregShaping::default()
            },
            "rewards.colreg.land_distance",
        ),
    ] {
        params.colreg = bad;
        assert_eq!(params.validate("rewards").unwrap_err().key, key);
    }
}

#[test]
fn the_land_clearance_term_charges_the_nearest_return_whatever_the_speed() {
    let p = ColregShaping {
        land_weight: 0.6,
        land_distance: 50.0,
        ..ColregShaping::default()
    };
    // −(1 − d/d_land) inside d_land, 0 at and beyond it and without a return.
    assert_eq!(land_term(0.0, &p), -1.0);
    assert!((land_term(20.0, &p) + 0.6).abs() < 1e-12);
    assert_eq!(land_term(50.0, &p), 0.0);
    assert_eq!(land_term(f64::INFINITY, &p), 0.0);
    // Through the reward: a return dead ahead at 0.1 × 150 m = 15 m, at 1 and at 5 m/s.
    let ray = SonarReturn {
        direction: glam::DVec3::X,
        bearing: 0.0,
        hit: true,
        fraction: 0.1,
    };
    let at = |speed: f64, colreg: ColregShaping| {
        let input = RewardInput {
            velocity: DVec2::Y * speed,
            forward: DVec2::Y,
            to_waypoint: DVec2::Y,
            collision: false,
            sonar: &[ray],
            sonar_range: 150.0,
            tracks: &[],
            max_speed: 25.0,
            max_steps: 10_000.0,
            encounters: &[],
        };
        let params = RewardParams {
            colreg,
            ..RewardParams::default()
        };
        step_reward(&input, &params)
    };
    let (slow, fast) = (at(1.0, p), at(5.0, p));
    // r_C is w_land·(1 − 15/50) at either speed ...
    for terms in [slow, fast] {
        assert!((terms.r_c + 0.6 * 0.7).abs() < 1e-12, "{}", terms.r_c);
    }
    // ... where the paper's r_S, p_r·U·e^{−ζ/U²}, all but vanishes at 1 m/s (e^{−15}).
    assert!(
        slow.r_s.abs() < 1e-7 && fast.r_s < -0.01,
        "{} {}",
        slow.r_s,
        fast.r_s
    );
    // Off by default: the paper's reward.
    assert_eq!(at(1.0, ColregShaping::default()).r_c, 0.0);
}
