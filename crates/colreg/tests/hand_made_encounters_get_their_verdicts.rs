//! Encounters sailed by hand-made kinematic vessels, whose verdicts are known: the
//! situations of canonical geometries, a port-to-port head-on pass (passes) and a
//! starboard-to-starboard one (fails), a give-way vessel passing astern (passes) and one
//! crossing ahead (fails), a stand-on vessel holding on (passes) and one turning to port
//! early (fails), a stand-on vessel acting once its give-way vessel has failed to (passes)
//! and before that, or after the give-way vessel acted (fails), an overtaking vessel
//! keeping clear.

use std::f64::consts::FRAC_PI_2;

use aeolus_colreg::{
    Role, Sample, ScoreParams, Side, Situation, Track, classify, judge, pair_metrics,
    route_metrics, safety_score,
};
use glam::DVec2;
use proptest::prelude::*;

const DT: f64 = 0.5;

/// A kinematic vessel: where it is, where it points, how fast it goes.
#[derive(Clone, Copy)]
struct Boat {
    position: DVec2,
    heading: f64,
    speed: f64,
}

impl Boat {
    fn new(x: f64, y: f64, heading_deg: f64, speed: f64) -> Self {
        Self {
            position: DVec2::new(x, y),
            heading: heading_deg.to_radians(),
            speed,
        }
    }

    fn sample(&self, t: f64) -> Sample {
        Sample {
            t,
            position: self.position,
            velocity: DVec2::from_angle(self.heading) * self.speed,
            heading: self.heading,
        }
    }
}

/// What a boat's helm asks for: a heading (rad) and a speed (m/s).
type Helm = dyn Fn(f64, &Boat, &Boat) -> (f64, f64);

/// Sails two boats for `duration` s, each turning toward its helm's heading at 10°/s and
/// taking its speed at once.
fn sail(mut a: Boat, mut b: Boat, helm_a: &Helm, helm_b: &Helm, duration: f64) -> (Track, Track) {
    let mut tracks = (Track::default(), Track::default());
    tracks.0.name = "own".into();
    tracks.1.name = "target".into();
    let rate = 10f64.to_radians() * DT;
    let steps = (duration / DT) as usize;
    for k in 0..=steps {
        let t = k as f64 * DT;
        tracks.0.samples.push(a.sample(t));
        tracks.1.samples.push(b.sample(t));
        let (ha, va) = helm_a(t, &a, &b);
        let (hb, vb) = helm_b(t, &b, &a);
        for (boat, h, v) in [(&mut a, ha, va), (&mut b, hb, vb)] {
            let turn = aeolus_colreg::wrap(h - boat.heading).clamp(-rate, rate);
            boat.heading += turn;
            boat.speed = v;
            boat.position += DVec2::from_angle(boat.heading) * boat.speed * DT;
        }
    }
    tracks
}

/// Holds the initial heading and speed.
fn hold(h: f64, v: f64) -> impl Fn(f64, &Boat, &Boat) -> (f64, f64) {
    move |_, _, _| (h.to_radians(), v)
}

/// Holds heading `h` (degrees) until the other vessel is within `range` m, then alters by
/// `turn` degrees (positive to port, counterclockwise) and holds that.
fn alter_at(h: f64, v: f64, range: f64, turn: f64) -> impl Fn(f64, &Boat, &Boat) -> (f64, f64) {
    let acted = std::cell::Cell::new(false);
    move |_, me, other| {
        if me.position.distance(other.position) < range {
            acted.set(true);
        }
        let heading = if acted.get() { h + turn } else { h };
        (heading.to_radians(), v)
    }
}

fn verdict_of(own: &Track, target: &Track) -> (aeolus_colreg::PairMetrics, aeolus_colreg::Verdict) {
    let p = ScoreParams::default();
    let m = pair_metrics(own, target, None, None, &p);
    let v = judge(&m, &p);
    (m, v)
}

#[test]
fn canonical_geometries_are_classified_by_their_sectors() {
    let p = ScoreParams::default();
    let own = Boat::new(0.0, 0.0, 90.0, 5.0).sample(0.0);
    let at = |x, y, heading, speed| Boat::new(x, y, heading, speed).sample(0.0);
    // Dead ahead on a reciprocal course.
    assert_eq!(
        classify(&own, &at(0.0, 400.0, -90.0, 5.0), &p),
        Situation::HeadOn
    );
    // Nearly reciprocal, slightly to starboard (5°): still head-on.
    assert_eq!(
        classify(&own, &at(15.0, 400.0, -92.0, 5.0), &p),
        Situation::HeadOn
    );
    // On the starboard bow, heading west on a collision course: own gives way.
    assert_eq!(
        classify(&own, &at(300.0, 300.0, 180.0, 5.0), &p),
        Situation::CrossingGiveWay
    );
    // On the port bow heading east: own stands on.
    assert_eq!(
        classify(&own, &at(-300.0, 300.0, 0.0, 5.0), &p),
        Situation::CrossingStandOn
    );
    // Ahead on the same course and slower: own overtakes.
    assert_eq!(
        classify(&own, &at(0.0, 150.0, 90.0, 2.0), &p),
        Situation::Overtaking
    );
    // Astern on the same course and faster: own is overtaken.
    assert_eq!(
        classify(&own, &at(0.0, -150.0, 90.0, 9.0), &p),
        Situation::Overtaken
    );
    // Coming up from 30° abaft the starboard beam (relative bearing 120°): overtaken.
    let from = DVec2::from_angle((90.0f64 - 120.0).to_radians()) * 200.0;
    let closing = (-from).normalize() * 4.0 + DVec2::new(0.0, 5.0);
    let t = Sample {
        t: 0.0,
        position: from,
        velocity: closing,
        heading: 90f64.to_radians(),
    };
    assert_eq!(classify(&own, &t, &p), Situation::Overtaken);
    // A parallel course 500 m abeam, and a target astern and opening: no risk.
    assert_eq!(
        classify(&own, &at(500.0, 0.0, 90.0, 5.0), &p),
        Situation::Safe
    );
    assert_eq!(
        classify(&own, &at(0.0, -300.0, -90.0, 5.0), &p),
        Situation::Safe
    );
}

#[test]
fn a_port_to_port_head_on_pass_passes_and_a_starboard_to_starboard_one_fails() {
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        Boat::new(0.0, 600.0, -90.0, 5.0),
        &alter_at(90.0, 5.0, 250.0, -35.0),
        &alter_at(-90.0, 5.0, 250.0, -35.0),
        120.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert_eq!(m.situation, Situation::HeadOn);
    assert_eq!(m.passing, Side::Port);
    assert!(m.min_distance > 100.0, "{}", m.min_distance);
    assert!((m.max_starboard_deg - 35.0).abs() < 1.0 && m.max_port_deg < 1.0);
    let man = m.manoeuvre.expect("a manoeuvre");
    assert!((225.0..=250.0).contains(&man.range), "{man:?}");
    assert!(v.passed && v.failures.is_empty(), "{v:?}");
    assert_eq!(v.role, Role::GiveWay);
    assert!(v.score > 0.8, "{v:?}");

    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        Boat::new(0.0, 600.0, -90.0, 5.0),
        &alter_at(90.0, 5.0, 250.0, 35.0),
        &alter_at(-90.0, 5.0, 250.0, 35.0),
        120.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert_eq!(m.passing, Side::Starboard);
    assert!(!v.passed);
    assert!(
        v.failures
            .iter()
            .any(|f| f.contains("starboard to starboard")),
        "{v:?}"
    );
    assert!(v.failures.iter().any(|f| f.contains("port")), "{v:?}");
    assert!(v.score < 0.2, "{v:?}");
}

#[test]
fn a_give_way_vessel_passing_astern_passes_and_one_crossing_ahead_fails() {
    let stand_on = Boat::new(300.0, 300.0, 180.0, 5.0);
    // Turns 60° to starboard at 250 m and passes astern of the crossing vessel.
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        stand_on,
        &alter_at(90.0, 5.0, 250.0, -60.0),
        &hold(180.0, 5.0),
        150.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert_eq!(m.situation, Situation::CrossingGiveWay);
    assert!(!m.crossed_ahead, "{m:?}");
    assert!(v.passed, "{v:?}");
    assert!(v.score > 0.8, "{v:?}");
    // Doubles its speed and holds on: crosses 150 m ahead of the stand-on vessel.
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        stand_on,
        &|t, _, _| (FRAC_PI_2, if t > 1.0 { 10.0 } else { 5.0 }),
        &hold(180.0, 5.0),
        100.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert!(m.crossed_ahead, "{m:?}");
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.contains("crossed ahead")),
        "{v:?}"
    );
    assert!(v.penalties.crossing_ahead == 1.0 && v.score < 0.6, "{v:?}");
}

#[test]
fn a_stand_on_vessel_holding_on_passes_and_one_turning_to_port_early_fails() {
    let give_way = Boat::new(-300.0, 300.0, 0.0, 5.0);
    // The give-way vessel turns to starboard and passes astern; the own ship holds on.
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        give_way,
        &hold(90.0, 5.0),
        &alter_at(0.0, 5.0, 250.0, -60.0),
        150.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert_eq!(m.situation, Situation::CrossingStandOn);
    assert_eq!(v.role, Role::StandOn);
    assert!(m.manoeuvre.is_none());
    assert!(v.passed && v.score > 0.9, "{v:?}");
    // The own ship turns 40° to port at 350 m, long before action is required.
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        give_way,
        &alter_at(90.0, 5.0, 350.0, 40.0),
        &hold(0.0, 5.0),
        150.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert!(m.max_port_deg > 35.0);
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.contains("did not stand on")),
        "{v:?}"
    );
    assert!(v.failures.iter().any(|f| f.contains("port")), "{v:?}");
    assert!(v.score < 0.3, "{v:?}");
}

/// Rule 17(a)(ii) and (b): a stand-on vessel may act from the early range when its
/// give-way vessel has not manoeuvred by then, and only from the late range when it has.
#[test]
fn a_stand_on_vessel_may_act_once_the_give_way_vessel_has_failed_to() {
    let p = ScoreParams::default();
    let own = Boat::new(0.0, 0.0, 90.0, 5.0);
    let give_way = Boat::new(-300.0, 300.0, 0.0, 5.0);
    // The give-way vessel holds on; the own ship turns 60° to starboard at 150 m, inside
    // the early range of 200 m: allowed, no penalty.
    let (o, t) = sail(
        own,
        give_way,
        &alter_at(90.0, 5.0, 150.0, -60.0),
        &hold(0.0, 5.0),
        150.0,
    );
    let (m, v) = verdict_of(&o, &t);
    assert_eq!(m.situation, Situation::CrossingStandOn);
    assert!(m.target_manoeuvre.is_none(), "{m:?}");
    assert_eq!(aeolus_colreg::stand_on_free_range(&m, &p), p.early_range);
    let man = m.manoeuvre.expect("the own ship turned");
    assert!(man.range < 150.0 && man.range > 140.0, "{man:?}");
    assert!(!m.collision);
    assert_eq!(v.penalties.stand_on_change, 0.0, "{v:?}");
    assert!(
        !v.failures.iter().any(|f| f.contains("did not stand on")),
        "{v:?}"
    );
    // The same turn at 260 m, before the give-way vessel's failure is apparent: failed,
    // the penalty graded over the 120 m from the early range, (r − 200)/120 with r just
    // under 260 m (the turn is seen a sample after it begins, 3.5 m closer at 7.07 m/s).
    let (o, t) = sail(
        own,
        give_way,
        &alter_at(90.0, 5.0, 260.0, -60.0),
        &hold(0.0, 5.0),
        150.0,
    );
    let (m, v) = verdict_of(&o, &t);
    let man = m.manoeuvre.expect("the own ship turned");
    assert!(man.range < 260.0 && man.range > 250.0, "{man:?}");
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.contains("did not stand on")),
        "{v:?}"
    );
    let expected = (man.range - 200.0) / 120.0;
    assert!(
        (v.penalties.stand_on_change - expected).abs() < 1e-12,
        "{v:?}"
    );
    assert!(expected > 0.4 && expected < 0.5);
    // The give-way vessel turns to starboard at 250 m, beyond the early range: the own
    // ship must now hold on to the late range (Rule 17(b)), and its turn at 150 m fails.
    let (o, t) = sail(
        own,
        give_way,
        &alter_at(90.0, 5.0, 150.0, -60.0),
        &alter_at(0.0, 5.0, 250.0, -60.0),
        150.0,
    );
    let (m, v) = verdict_of(&o, &t);
    let theirs = m.target_manoeuvre.expect("the give-way vessel turned");
    assert!(
        theirs.range > p.early_range && theirs.range < 250.0,
        "{theirs:?}"
    );
    assert_eq!(aeolus_colreg::stand_on_free_range(&m, &p), p.late_range);
    assert!(!v.passed);
    assert!(
        v.failures.iter().any(|f| f.contains("did not stand on")),
        "{v:?}"
    );
    // (r − 80)/120 with r ≈ 150 m.
    assert!(
        (v.penalties.stand_on_change - (m.manoeuvre.unwrap().range - 80.0) / 120.0).abs() < 1e-12
    );
    assert!(
        v.penalties.stand_on_change > 0.5 && v.penalties.stand_on_change < 0.6,
        "{v:?}"
    );
}

#[test]
fn an_overtaking_vessel_that_keeps_clear_passes() {
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 8.0),
        Boat::new(0.0, 150.0, 90.0, 3.0),
        &alter_at(90.0, 8.0, 100.0, -30.0),
        &hold(90.0, 3.0),
        60.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert_eq!(m.situation, Situation::Overtaking);
    assert!(m.min_distance > 30.0, "{}", m.min_distance);
    assert!(v.passed, "{v:?}");
    // Holding on into the slower vessel is a collision.
    let (own, target) = sail(
        Boat::new(0.0, 0.0, 90.0, 8.0),
        Boat::new(0.0, 150.0, 90.0, 3.0),
        &hold(90.0, 8.0),
        &hold(90.0, 3.0),
        60.0,
    );
    let (m, v) = verdict_of(&own, &target);
    assert!(m.collision && !v.passed && v.score == 0.0, "{m:?} {v:?}");
}

#[test]
fn the_safety_score_follows_its_piecewise_line() {
    let p = ScoreParams::default();
    let mut m = aeolus_colreg::PairMetrics::empty("target");
    let at = |m: &mut aeolus_colreg::PairMetrics, r: f64| {
        m.min_distance = r;
        m.collision = false;
        safety_score(m, &p)
    };
    assert_eq!(at(&mut m, 45.0), 1.0);
    assert_eq!(at(&mut m, 30.0), 1.0);
    assert!((at(&mut m, 22.5) - 0.8).abs() < 1e-12);
    assert!((at(&mut m, 15.0) - 0.6).abs() < 1e-12);
    assert!((at(&mut m, 11.5) - 0.3).abs() < 1e-12);
    assert_eq!(at(&mut m, 8.0), 0.0);
}

#[test]
fn the_route_measures_the_detour() {
    // Straight north 200 m at 5 m/s to a waypoint at 215 m (radius 15): no detour.
    let (own, _) = sail(
        Boat::new(0.0, 0.0, 90.0, 5.0),
        Boat::new(1000.0, 0.0, 90.0, 5.0),
        &hold(90.0, 5.0),
        &hold(90.0, 5.0),
        60.0,
    );
    let r = route_metrics(&own, DVec2::new(0.0, 215.0), 15.0);
    assert!((r.straight_length - 200.0).abs() < 1e-9);
    assert!((r.path_length - 200.0).abs() <= 2.5 + 1e-9, "{r:?}");
    assert!(r.extra_distance_ratio.abs() < 0.013 && r.time_lost.unwrap().abs() <= 0.5);
}

proptest! {
    #[test]
    fn duties_are_mirror_images(
        x in -500.0f64..500.0, y in -500.0f64..500.0,
        h in -180.0f64..180.0, v in 0.5f64..10.0, v_own in 0.5f64..10.0,
    ) {
        let p = ScoreParams::default();
        let own = Boat::new(0.0, 0.0, 90.0, v_own).sample(0.0);
        let other = Boat::new(x, y, h, v).sample(0.0);
        let (a, b) = (classify(&own, &other, &p), classify(&other, &own, &p));
        let mirror = match a {
            Situation::HeadOn => Situation::HeadOn,
            Situation::CrossingGiveWay => Situation::CrossingStandOn,
            Situation::CrossingStandOn => Situation::CrossingGiveWay,
            Situation::Overtaking => Situation::Overtaken,
            Situation::Overtaken => Situation::Overtaking,
            Situation::Safe => Situation::Safe,
        };
        prop_assert_eq!(b, mirror);
    }

    #[test]
    fn scores_lie_in_the_unit_interval(
        turn in -90.0f64..90.0, range in 50.0f64..500.0, hx in -400.0f64..400.0,
        heading in -180.0f64..180.0,
    ) {
        let (own, target) = sail(
            Boat::new(0.0, 0.0, 90.0, 5.0),
            Boat::new(hx, 400.0, heading, 5.0),
            &alter_at(90.0, 5.0, range, turn),
            &hold(heading, 5.0),
            100.0,
        );
        let (_, v) = verdict_of(&own, &target);
        prop_assert!((0.0..=1.0).contains(&v.score) && (0.0..=1.0).contains(&v.safety));
        prop_assert_eq!(v.passed, v.failures.is_empty());
    }
}
