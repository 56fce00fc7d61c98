//! Per-rule verdicts and scores in [0, 1] from an encounter's metrics (see
//! [`crate::params`] for the published structure they follow and the thresholds).

use serde::{Deserialize, Serialize};

use crate::encounter::{Role, Situation};
use crate::metrics::{PairMetrics, Side};
use crate::params::ScoreParams;

/// The penalties behind a score, each in [0, 1] (0: none).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Penalties {
    /// Action begun late, or never: 0 at or beyond the early range, 1 at the late range.
    pub delay: f64,
    /// The manoeuvre was not readily apparent (course change under the apparent angle and
    /// speed change under the apparent ratio).
    pub not_apparent: f64,
    /// Head-on: no alteration to starboard.
    pub no_starboard: f64,
    /// Head-on: passed starboard to starboard.
    pub starboard_passing: f64,
    /// Give-way in a crossing: crossed ahead of the stand-on vessel.
    pub crossing_ahead: f64,
    /// Stand-on: changed course or speed before action was allowed
    /// ([`stand_on_free_range`]): 0 from there in, 1 the early-to-late width farther out.
    pub stand_on_change: f64,
    /// A port turn where the rule forbids one.
    pub port_turn: f64,
}

/// The verdict on one encounter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// The rule judged ("13", "14", "15", or "—" for a safe encounter).
    pub rule: String,
    /// The own ship's duty.
    pub role: Role,
    /// Whether every hard requirement was met (see [`judge`]).
    pub passed: bool,
    /// Score in [0, 1]: the safety score with the penalties applied.
    pub score: f64,
    /// The safety score from the range at the closest point of approach, in [0, 1].
    pub safety: f64,
    /// The penalties.
    pub penalties: Penalties,
    /// The requirements that failed, in words.
    pub failures: Vec<String>,
}

/// Woerner's safety score from the range at the closest point of approach: 1 at or beyond
/// the safe distance, falling linearly to 0.6 at the near-miss distance and on to 0 where
/// the hulls touch; 0 after a collision.
pub fn safety_score(m: &PairMetrics, p: &ScoreParams) -> f64 {
    let r = m.min_distance;
    if m.collision || r <= p.collision_distance {
        0.0
    } else if r >= p.safe_distance {
        1.0
    } else if r >= p.near_miss_distance {
        1.0 - 0.4 * (p.safe_distance - r) / (p.safe_distance - p.near_miss_distance)
    } else {
        0.6 * (r - p.collision_distance) / (p.near_miss_distance - p.collision_distance)
    }
}

/// The penalties of the own ship's manoeuvring, whatever the situation.
fn manoeuvre_penalties(m: &PairMetrics, p: &ScoreParams) -> Penalties {
    let delay = m.manoeuvre.map_or(1.0, |man| {
        ((p.early_range - man.range) / (p.early_range - p.late_range)).clamp(0.0, 1.0)
    });
    let course = m.max_starboard_deg.max(m.max_port_deg) / p.apparent_course_deg;
    let speed = (1.0 - m.speed_ratio[0]) / p.apparent_speed_ratio;
    let ramp = |deg: f64| {
        ((deg - p.manoeuvre_course_deg) / (p.apparent_course_deg - p.manoeuvre_course_deg))
            .clamp(0.0, 1.0)
    };
    Penalties {
        delay,
        not_apparent: (1.0 - course.max(speed)).clamp(0.0, 1.0),
        no_starboard: (1.0 - m.max_starboard_deg / p.apparent_course_deg).clamp(0.0, 1.0),
        port_turn: ramp(m.max_port_deg),
        ..Penalties::default()
    }
}

/// The verdict on an encounter from its metrics.
///
/// Hard requirements, all situations: no collision. Then, by the own ship's duty:
/// - **head-on** (Rule 14, both give way): passed at or beyond the safe distance, port to
///   port, after an evident alteration to starboard begun no later than the late range,
///   with no readily apparent alteration to port;
/// - **give-way in a crossing** (Rules 15 and 16): at or beyond the safe distance, not
///   ahead of the stand-on vessel, with a readily apparent manoeuvre begun no later than
///   the late range;
/// - **overtaking** (Rule 13): at or beyond the safe distance;
/// - **stand-on** (Rule 17): course and speed held until action is allowed — the early
///   range where the give-way vessel had not manoeuvred by then (17(a)(ii)), else the late
///   range (17(b)); see [`stand_on_free_range`] — and in a crossing no readily apparent
///   alteration to port for the vessel on its port side.
///
/// Scores: give-way `safety × (1 − w_d·delay) × (1 − not_apparent)`, less the weighted
/// situation penalties (starboard passing, no starboard turn and port turn head-on;
/// crossing ahead in a crossing); stand-on `1 − ½(1 − safety) − w_s·change − w_p·port`
/// (the give-way vessel shares the passing distance). Clamped to [0, 1].
pub fn judge(m: &PairMetrics, p: &ScoreParams) -> Verdict {
    let safety = safety_score(m, p);
    let mut pen = manoeuvre_penalties(m, p);
    let mut failures = Vec::new();
    if m.collision {
        failures.push("collision".to_owned());
    }
    // The give-way duties (head-on included) all keep the safe distance.
    if m.situation.role() == Role::GiveWay {
        require(
            &mut failures,
            m.min_distance >= p.safe_distance,
            "passed inside the safe distance",
        );
    }
    let score = match m.situation {
        Situation::HeadOn => head_on(m, p, safety, &mut pen, &mut failures),
        Situation::CrossingGiveWay | Situation::Overtaking => {
            give_way(m, p, safety, &mut pen, &mut failures)
        }
        Situation::CrossingStandOn | Situation::Overtaken => {
            stand_on(m, p, safety, &mut pen, &mut failures)
        }
        Situation::Safe => {
            pen = Penalties::default();
            safety
        }
    };
    Verdict {
        rule: m.situation.rule().to_owned(),
        role: m.situation.role(),
        passed: failures.is_empty(),
        score: score.clamp(0.0, 1.0),
        safety,
        penalties: pen,
        failures,
    }
}

/// Records `why` among the failures unless `ok`.
fn require(failures: &mut Vec<String>, ok: bool, why: &str) {
    if !ok {
        failures.push(why.to_owned());
    }
}

/// Whether the own ship's first manoeuvre came no later than the late range.
fn acted_in_time(m: &PairMetrics, p: &ScoreParams) -> bool {
    m.manoeuvre.is_some_and(|man| man.range >= p.late_range)
}

/// Rule 14: both give way, turning to starboard to pass port to port.
fn head_on(
    m: &PairMetrics,
    p: &ScoreParams,
    safety: f64,
    pen: &mut Penalties,
    failures: &mut Vec<String>,
) -> f64 {
    pen.starboard_passing = f64::from(u8::from(m.passing == Side::Starboard));
    require(
        failures,
        m.passing == Side::Port,
        "passed starboard to starboard",
    );
    require(
        failures,
        m.max_starboard_deg >= p.manoeuvre_course_deg && acted_in_time(m, p),
        "no timely alteration to starboard",
    );
    require(
        failures,
        m.max_port_deg < p.apparent_course_deg,
        "altered course to port",
    );
    safety * (1.0 - p.delay_weight * pen.delay) * (1.0 - pen.not_apparent)
        - p.starboard_passing_weight * pen.starboard_passing
        - p.no_starboard_weight * pen.no_starboard
        - p.port_turn_weight * pen.port_turn
}

/// Rules 15 and 16 (crossing from starboard) and 13 (overtaking): keep out of the way.
fn give_way(
    m: &PairMetrics,
    p: &ScoreParams,
    safety: f64,
    pen: &mut Penalties,
    failures: &mut Vec<String>,
) -> f64 {
    if m.situation == Situation::CrossingGiveWay {
        pen.crossing_ahead = f64::from(u8::from(m.crossed_ahead));
        require(
            failures,
            !m.crossed_ahead,
            "crossed ahead of the stand-on vessel",
        );
        require(
            failures,
            pen.not_apparent < 1e-9 && acted_in_time(m, p),
            "no early, readily apparent action",
        );
    }
    pen.no_starboard = 0.0;
    pen.port_turn = 0.0;
    safety * (1.0 - p.delay_weight * pen.delay) * (1.0 - pen.not_apparent)
        - p.crossing_ahead_weight * pen.crossing_ahead
}

/// The range between centres from which a stand-on vessel may change course or speed, m.
///
/// Rule 17(a)(ii) lets it act "as soon as it becomes apparent to her that the vessel
/// required to keep out of the way is not taking appropriate action", and Rule 16 asks
/// that action to be early: a give-way vessel that has not manoeuvred by the early range
/// ([`ScoreParams::early_range`]) is not taking it, so from there the stand-on vessel may
/// act. Where the give-way vessel did manoeuvre before the early range, the stand-on
/// vessel holds on until the late range ([`ScoreParams::late_range`]), where Rule 17(b)
/// obliges it to act if collision cannot be avoided by the give-way vessel alone.
pub fn stand_on_free_range(m: &PairMetrics, p: &ScoreParams) -> f64 {
    let gave_way = m
        .target_manoeuvre
        .is_some_and(|man| man.range > p.early_range);
    if gave_way {
        p.late_range
    } else {
        p.early_range
    }
}

/// Rule 17: keep course and speed until action is allowed ([`stand_on_free_range`]);
/// crossing, no port turn.
fn stand_on(
    m: &PairMetrics,
    p: &ScoreParams,
    safety: f64,
    pen: &mut Penalties,
    failures: &mut Vec<String>,
) -> f64 {
    // Graded over the width of the give-way vessel's window, early − late: no penalty
    // from where action is allowed, the whole of it that much farther out.
    let free = stand_on_free_range(m, p);
    pen.stand_on_change = m.manoeuvre.map_or(0.0, |man| {
        ((man.range - free) / (p.early_range - p.late_range)).clamp(0.0, 1.0)
    });
    let held = m.manoeuvre.is_none_or(|man| man.range <= free);
    require(
        failures,
        held,
        "did not stand on: manoeuvred before action was allowed",
    );
    if m.situation == Situation::CrossingStandOn {
        require(
            failures,
            m.max_port_deg < p.apparent_course_deg,
            "altered course to port for a vessel on its port side",
        );
    } else {
        pen.port_turn = 0.0;
    }
    pen.delay = 0.0;
    pen.not_apparent = 0.0;
    pen.no_starboard = 0.0;
    1.0 - 0.5 * (1.0 - safety)
        - p.stand_on_weight * pen.stand_on_change
        - p.port_turn_weight * pen.port_turn
}
