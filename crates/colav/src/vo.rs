//! COLREG-constrained velocity obstacles (Kuwata, Wolf, Zarzhitsky and Huntsberger, 2014:
//! "Safe maritime autonomous navigation with COLREGS, using velocity obstacles").
//!
//! The velocity obstacle of a target is the set of own velocities whose motion relative to
//! it enters the safety radius around it within the horizon. Kuwata adds, for a target the
//! own ship must give way to (head-on, crossing from starboard), the half-plane of
//! velocities that would pass it on the wrong side — with it on the own ship's starboard
//! side, that is crossing ahead of it or passing starboard to starboard. A stand-on own
//! ship (a target crossing from port, or overtaking it) keeps its velocity until the
//! collision is close in time, and then avoids without turning to port (Rule 17).
//! Candidate velocities — headings every [`VoParams::heading_step_deg`] within
//! [`VoParams::max_turn_deg`] of the current course, at fractions of the preferred speed —
//! are checked against every target; the admissible one nearest to the preferred velocity
//! wins, with a penalty on changing from the last choice so that the choice does not
//! chatter. With none admissible, the candidate whose first entry into a safety radius
//! comes latest is taken.

use aeolus_colreg::{Role, ScoreParams, Situation, classify};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Vessel, time_to_enter};

/// Parameters of the velocity-obstacle planner (SI; `_deg` in degrees). Kuwata's values
/// are for 12 m boats at 5-15 m/s; these are scaled to the 8 m motorboat.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VoParams {
    /// Distance between centres kept from every target, m. Default 40: the benchmark's
    /// safe distance (30 m) with a margin for the boat's lag in following a new course.
    pub safety_radius: f64,
    /// Collisions farther ahead in time than this are ignored, s. Default 60.
    pub horizon: f64,
    /// Targets farther than this are ignored, m. Default 500 (the radar's range).
    pub range: f64,
    /// A stand-on own ship acts only once it would enter the safety radius this soon, s.
    /// Default 6: at the 7 m/s at which two 5 m/s boats close crossing at right angles,
    /// that is 80 m between centres — the late range of the scores, where Rule 17(b)
    /// obliges a stand-on vessel to act (the scores allow it from 200 m where the
    /// give-way vessel has not acted, `aeolus_colreg::stand_on_free_range`).
    pub stand_on_time: f64,
    /// Spacing of the candidate headings, degrees. Default 5.
    pub heading_step_deg: f64,
    /// Largest course change considered, degrees either side. Default 90.
    pub max_turn_deg: f64,
    /// Candidate speeds, as fractions of the preferred speed. Default [0, 0.25, 0.5,
    /// 0.75, 1].
    pub speed_factors: [f64; 5],
    /// Weight of the change from the last chosen velocity against the distance from the
    /// preferred one. Default 0.5.
    pub change_weight: f64,
    /// Extra cost of a speed reduction per unit of speed fraction lost, relative to a
    /// course change of the same velocity difference (Rule 8: a course alteration is
    /// preferred). Default 0.5.
    pub slowdown_weight: f64,
}

impl Default for VoParams {
    fn default() -> Self {
        Self {
            safety_radius: 40.0,
            horizon: 60.0,
            range: 500.0,
            stand_on_time: 6.0,
            heading_step_deg: 5.0,
            max_turn_deg: 90.0,
            speed_factors: [0.0, 0.25, 0.5, 0.75, 1.0],
            change_weight: 0.5,
            slowdown_weight: 0.5,
        }
    }
}

impl VoParams {
    /// Checks every field: positive, finite distances and times (the stand-on time may be
    /// 0), a heading step in (0, 180]°, a largest turn in [0, 180]°, speed factors in
    /// [0, 1] and finite non-negative weights; the error names the field and what is
    /// allowed. (A heading step of 0 would ask for infinitely many candidates.)
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("safety_radius", self.safety_radius),
            ("horizon", self.horizon),
            ("range", self.range),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: allowed a finite number > 0"));
            }
        }
        let non_negative = [
            ("stand_on_time", self.stand_on_time),
            ("change_weight", self.change_weight),
            ("slowdown_weight", self.slowdown_weight),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: allowed a finite number ≥ 0"));
            }
        }
        if !(self.heading_step_deg > 0.0 && self.heading_step_deg <= 180.0) {
            let v = self.heading_step_deg;
            return Err(format!("heading_step_deg = {v}: allowed (0, 180] degrees"));
        }
        if !(0.0..=180.0).contains(&self.max_turn_deg) {
            let v = self.max_turn_deg;
            return Err(format!("max_turn_deg = {v}: allowed [0, 180] degrees"));
        }
        if let Some(v) = self
            .speed_factors
            .iter()
            .find(|f| !(0.0..=1.0).contains(*f))
        {
            return Err(format!("speed_factors: {v} allowed in [0, 1]"));
        }
        Ok(())
    }
}

/// What a candidate velocity meets: the first time it enters a safety radius or breaks a
/// COLREG side constraint (counted as entering at once), if it does, and a penalty added
/// to its cost.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Check {
    enters: Option<f64>,
    penalty: f64,
}

/// Weight of a stand-on vessel's departure from its route before action is required,
/// against the distance from the preferred velocity (m²/s²): large, so that it holds on
/// unless another target forces it off.
const STAND_ON_PENALTY: f64 = 20.0;

/// The velocity the own ship should steer for: the admissible candidate nearest to
/// `preferred` (its guidance's velocity), given `targets` and the velocity chosen last
/// (`last`, for the change penalty).
pub fn choose(
    own: &Vessel,
    targets: &[Vessel],
    preferred: DVec2,
    last: DVec2,
    p: &VoParams,
) -> DVec2 {
    let score = ScoreParams::default();
    let near: Vec<(&Vessel, Situation)> = targets
        .iter()
        .filter(|t| t.position.distance(own.position) <= p.range)
        .map(|t| (t, classify(&own.sample(), &t.sample(), &score)))
        .collect();
    if near.is_empty() {
        return preferred;
    }
    let speed = preferred.length();
    let mut best: Option<(f64, DVec2)> = None;
    let mut latest: (f64, DVec2) = (f64::NEG_INFINITY, preferred);
    for u in candidates(own, preferred, p) {
        let check = judge(own, &near, u, preferred, p);
        match check.enters {
            None => {
                let slow = (1.0 - u.length() / speed.max(1e-9)).max(0.0);
                let cost = (u - preferred).length_squared()
                    + p.change_weight * (u - last).length_squared()
                    + p.slowdown_weight * (slow * speed).powi(2)
                    + check.penalty;
                if best.is_none_or(|(c, _)| cost < c) {
                    best = Some((cost, u));
                }
            }
            Some(t) => {
                if t > latest.0 {
                    latest = (t, u);
                }
            }
        }
    }
    best.map_or(latest.1, |(_, u)| u)
}

/// The preferred velocity, and every heading within the turn limit of the current course
/// at every speed factor.
fn candidates(own: &Vessel, preferred: DVec2, p: &VoParams) -> Vec<DVec2> {
    let speed = preferred.length();
    let course = own.course();
    let steps = (p.max_turn_deg / p.heading_step_deg).floor() as i32;
    let mut out = vec![preferred];
    for k in -steps..=steps {
        let heading = course + (k as f64 * p.heading_step_deg).to_radians();
        for f in p.speed_factors {
            out.push(DVec2::from_angle(heading) * speed * f);
        }
    }
    out
}

/// What velocity `u` of the own ship meets among the nearby targets.
fn judge(
    own: &Vessel,
    near: &[(&Vessel, Situation)],
    u: DVec2,
    preferred: DVec2,
    p: &VoParams,
) -> Check {
    let mut first: Option<f64> = None;
    let mut enter = |t: f64| first = Some(first.map_or(t, |f| f.min(t)));
    let mut penalty = 0.0;
    for &(t, situation) in near {
        let d = t.position - own.position;
        let w = u - t.velocity;
        // Already inside the radius, any velocity that opens the range is allowed.
        if d.length() <= p.safety_radius && d.dot(w) <= 0.0 {
            continue;
        }
        let enters = time_to_enter(d, -w, p.safety_radius, p.horizon);
        match situation.role() {
            Role::GiveWay => {
                // Kuwata's COLREG half-plane: while closing, keep the target on the own
                // ship's port side (pass astern of a crossing vessel, port to port when
                // meeting). An overtaking vessel may pass either side.
                let wrong_side = d.perp_dot(w) > 0.0 && d.dot(w) > 0.0;
                if wrong_side && situation != Situation::Overtaking {
                    enter(0.0);
                }
                enters.map(&mut enter);
            }
            Role::StandOn => {
                // Stand on until the collision, holding the route, is close in time; then
                // avoid, but never by turning to port (Rule 17(c)).
                let holding = time_to_enter(d, t.velocity - preferred, p.safety_radius, p.horizon);
                if holding.is_some_and(|tc| tc <= p.stand_on_time) {
                    enters.map(&mut enter);
                    let port_turn = preferred.perp_dot(u) > 1e-9;
                    if port_turn && situation == Situation::CrossingStandOn {
                        enter(0.0);
                    }
                } else {
                    penalty += STAND_ON_PENALTY * (u - preferred).length_squared();
                }
            }
            Role::None => {
                enters.map(&mut enter);
            }
        }
    }
    Check {
        enters: first,
        penalty,
    }
}
