//! Scenario-based model predictive control (Johansen, Perez and Cristofaro, 2016: "Ship
//! collision avoidance and COLREGS compliance using simulation-based control behavior
//! selection with predictive hazard assessment").
//!
//! A fixed set of control behaviours — course offsets from the guidance's course, times
//! speed factors — is each simulated over the horizon as a straight run, against every
//! target's straight-line prediction at its current velocity. The cost of a behaviour is
//! the worst over targets and time of the collision risk (growing as the predicted
//! distance falls under the safe distance, sooner weighing more, scaled by the relative
//! speed squared) plus a COLREG-violation cost, plus the grounding risk where a chart is
//! given, plus the behaviour's own costs: leaving the nominal speed and course, and changing
//! from the last behaviour (to port dearer than to starboard). The least costly behaviour is
//! applied until the next decision.
//!
//! **The grounding risk.** Johansen et al. weigh grounding hazards beside the other vessels
//! and leave their form open; NTNU's PSB-MPC adds a grounding cost to the worst target's.
//! Here the land is weighed as a target that does not move: along the behaviour's straight
//! run, the own ship's predicted distance c(t) to the chart's nearest hazard
//! ([`crate::Chart::clearance`]) gives the risk K_g |u|² (d_land / c)^Q / t^P once c falls
//! under d_land ([`SbmpcParams::land_distance`]), the form and the weights of the collision
//! risk with the speed over ground for the relative speed. A behaviour that stops has no
//! grounding risk (its run stays where it is), so a vessel hemmed in between a target and the
//! shore slows rather than turning onto the land. With land within reach of the nominal run
//! SB-MPC acts even when no vessel is close.
//!
//! **The COLREG cost, as implemented.** Johansen's predicate flags a close target that is
//! on the own ship's starboard side while they meet head-on, or cross without the own ship
//! being overtaken, at every predicted time with the scenario's velocity. Read literally, a
//! vessel crossing from the starboard bow flags every scenario at the first predicted step
//! — it is on the starboard bow whatever the own ship does next — except those that turn
//! toward it by enough to stop "crossing" or that stop: the cost then rewards the port
//! turns that Rule 15 forbids (NTNU's implementation shows it too). Implemented is the
//! intent: for a close target the own ship must give way to (head-on or crossing from
//! starboard, classified from the current states by `aeolus_colreg::classify`), a scenario
//! violates when its motion relative to the target passes it on the wrong side — with the
//! target on the own ship's starboard side, crossing ahead of it or passing starboard to
//! starboard — the half-plane Kuwata's velocity obstacles use.
//!
//! The parameter structure and the ship-scale values are those of NTNU's colav-simulator
//! implementation (P = 1, Q = 4, K_coll = 0.5, κ = 10, K_P = 2.5, K_χ = 1.5, K_ΔP = 2,
//! K_Δχ = 1 to starboard and 1.4 to port; offsets −90° to 90° by 15°, speed factors 0,
//! ½, 1); the distances and the horizon are scaled to the 8 m motorboat.
//!
//! **Standing on (an option, not Johansen's).** SB-MPC acts for every close target whose
//! predicted distance falls under d_safe, the vessels it should stand on for included, so
//! it fails Rule 17 wherever it is the stand-on vessel. With
//! [`SbmpcParams::stand_on_range`] a stand-on target counts only once this close: the
//! own ship holds its course and speed until the give-way vessel has failed to keep out
//! of the way, then acts by the same cost (which charges port turns more).

use aeolus_colreg::Situation;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{Chart, Vessel};

/// Parameters of SB-MPC (SI; `_deg` in degrees).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SbmpcParams {
    /// Prediction horizon, s. Default 60 (the ship-scale 150 s over 2.5: the suites' boats
    /// meet 60-120 s after the start).
    pub horizon: f64,
    /// Prediction step, s. Default 1.
    pub step: f64,
    /// Course offsets, degrees, positive to starboard. Default −90 to 90 by 15.
    pub course_offsets_deg: Vec<f64>,
    /// Speed factors of the nominal speed. Default [0, 0.5, 1].
    pub speed_factors: Vec<f64>,
    /// Safe distance between centres, m (d_safe). Default 90: three times the benchmark's
    /// 30 m. The risk only begins inside d_safe, and with straight-line predictions a
    /// target in a multi-vessel case came to 20-29 m of the own ship at d_safe = 40-75 m
    /// (on `imazu`: 68 % success at 40 m, 86 % at 60 m, 91 % at 75 m, 100 % at 90 m).
    pub safe_distance: f64,
    /// Targets within this distance count as close for the COLREG cost, and SB-MPC acts
    /// only with a target this near, m (d_close). Default 300.
    pub close_distance: f64,
    /// Exponent of the time weighting of the risk, P. Default 1.
    pub time_exponent: f64,
    /// Exponent of the distance weighting of the risk, Q. Default 4.
    pub distance_exponent: f64,
    /// Collision cost scale, K_coll, s²/m². Default 0.5.
    pub collision_cost: f64,
    /// COLREG-violation cost, κ. Default 10.
    pub colreg_cost: f64,
    /// Cost of leaving the nominal speed, K_P. Default 2.5.
    pub speed_cost: f64,
    /// Cost of a course offset, K_χ, per rad². Default 1.5.
    pub course_cost: f64,
    /// Cost of changing the speed factor, K_ΔP. Default 2.
    pub speed_change_cost: f64,
    /// Cost of changing the course offset to starboard, per rad². Default 1.
    pub course_change_cost_starboard: f64,
    /// Cost of changing the course offset to port, per rad². Default 1.4.
    pub course_change_cost_port: f64,
    /// Rule 17, m: a target the own ship stands on for (crossing from its port side, or
    /// overtaking it, classified by `aeolus_colreg::classify`) is left out of the hazard
    /// while farther than this, so that the own ship keeps its course and speed (17(a)(i))
    /// until the give-way vessel's action, or its lack, leaves it this close (17(a)(ii),
    /// (b)). Default `None`: every close target counts, as Johansen's SB-MPC, which acts
    /// for a stand-on target as soon as its predicted distance falls under d_safe (the
    /// benchmark's rule 17 fails in every stand-on encounter for it). The benchmark's
    /// `sbmpc_stand_on` sets 190 (on the radar, to the hull): its first manoeuvre then
    /// comes inside the early range of 200 m between centres, from which Rule 17(a)(ii)
    /// lets a stand-on vessel act when the give-way vessel has not.
    pub stand_on_range: Option<f64>,
    /// Clearance from the chart's hazards under which the grounding risk begins, m
    /// (d_land, between the own ship's centre and the safety contour). Default 40: the
    /// benchmark's 30 m safe distance plus the 8 m boat's half-length, with 5 m to spare.
    /// 0: the land is not weighed (SB-MPC as it was before it had a chart).
    pub land_distance: f64,
    /// Grounding cost scale, K_g, s²/m². Default 0.5 (K_coll's: the land weighs as a
    /// stationary target).
    pub grounding_cost: f64,
    /// How far ahead the grounding risk looks, s (T_land, at most the horizon). Default
    /// 30. A behaviour is a straight run held for the whole horizon, but the vessel
    /// re-plans every decision: at 60 s every starboard turn of more than 10-35° from a
    /// route with an island 50-170 m beside it (the `random` suite's) runs aground, and the
    /// baselines turned to port in a crossing instead. On `random --islands` (200 cases),
    /// `sbmpc_stand_on` succeeded in 92 / 93 / 93 / 92 / 90.5 % at 10 / 15 / 20 / 30 /
    /// 60 s, `sbmpc` in 94 / 94.5 / 95.5 / 95.5 % at 15 / 20 / 30 / 60 s, with no terrain
    /// contact from 15 s on (1 at 10 s).
    pub land_horizon: f64,
}

impl Default for SbmpcParams {
    fn default() -> Self {
        Self {
            horizon: 60.0,
            step: 1.0,
            course_offsets_deg: (-6..=6).map(|k| 15.0 * k as f64).collect(),
            speed_factors: vec![0.0, 0.5, 1.0],
            safe_distance: 90.0,
            close_distance: 300.0,
            time_exponent: 1.0,
            distance_exponent: 4.0,
            collision_cost: 0.5,
            colreg_cost: 10.0,
            speed_cost: 2.5,
            course_cost: 1.5,
            speed_change_cost: 2.0,
            course_change_cost_starboard: 1.0,
            course_change_cost_port: 1.4,
            stand_on_range: None,
            land_distance: 40.0,
            grounding_cost: 0.5,
            land_horizon: 30.0,
        }
    }
}

impl SbmpcParams {
    /// Checks the fields a scenario may set out of range: a positive, finite horizon and
    /// step, at least one course offset and speed factor, finite non-negative distances;
    /// the error names the field and what is allowed.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [("horizon", self.horizon), ("step", self.step)];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: allowed a finite number > 0"));
            }
        }
        if !(self.land_horizon.is_finite() && self.land_horizon >= 0.0) {
            return Err(format!(
                "land_horizon = {}: allowed a finite time ≥ 0 s",
                self.land_horizon
            ));
        }
        if self.course_offsets_deg.is_empty() || self.speed_factors.is_empty() {
            return Err(
                "course_offsets_deg, speed_factors: allowed at least one value each".into(),
            );
        }
        let distances = [
            ("safe_distance", self.safe_distance),
            ("close_distance", self.close_distance),
            ("stand_on_range", self.stand_on_range.unwrap_or(0.0)),
            ("land_distance", self.land_distance),
            ("grounding_cost", self.grounding_cost),
        ];
        for (name, v) in distances {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: allowed a finite distance ≥ 0 m"));
            }
        }
        Ok(())
    }
}

/// A control behaviour: a speed factor and a course offset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Behaviour {
    /// Factor of the nominal speed.
    pub speed_factor: f64,
    /// Offset from the nominal course, degrees, positive to starboard.
    pub course_offset_deg: f64,
}

impl Default for Behaviour {
    fn default() -> Self {
        Self {
            speed_factor: 1.0,
            course_offset_deg: 0.0,
        }
    }
}

impl Behaviour {
    /// The velocity it steers for from nominal course `course` (rad counterclockwise from
    /// east) and speed `speed` (m/s).
    pub fn velocity(&self, course: f64, speed: f64) -> DVec2 {
        DVec2::from_angle(course - self.course_offset_deg.to_radians()) * speed * self.speed_factor
    }
}

/// The targets SB-MPC weighs, each with whether the own ship must give way to it (head-on
/// or crossing from starboard): those within the close distance, less the vessels it
/// stands on for beyond [`SbmpcParams::stand_on_range`]. Empty: it steers the nominal
/// behaviour, for its waypoint.
pub fn counted<'a>(
    own: &Vessel,
    targets: &'a [Vessel],
    p: &SbmpcParams,
) -> Vec<(&'a Vessel, bool)> {
    let score = aeolus_colreg::ScoreParams::default();
    targets
        .iter()
        .filter_map(|t| {
            let range = t.position.distance(own.position);
            if range > p.close_distance {
                return None;
            }
            let situation = aeolus_colreg::classify(&own.sample(), &t.sample(), &score);
            let stands_on = matches!(situation, Situation::CrossingStandOn | Situation::Overtaken);
            if stands_on && p.stand_on_range.is_some_and(|r| range > r) {
                return None;
            }
            let gives_way = matches!(situation, Situation::HeadOn | Situation::CrossingGiveWay);
            Some((t, gives_way))
        })
        .collect()
}

/// The behaviour of least cost for the own ship, whose guidance asks for course `course`
/// (rad counterclockwise from east) at `speed` (m/s), among `targets` and the hazards of
/// `chart` (none: the sea is open), after `last`. With no target [`counted`] and no land
/// within reach of the nominal run, the nominal behaviour.
pub fn choose(
    own: &Vessel,
    targets: &[Vessel],
    chart: Option<&dyn Chart>,
    course: f64,
    speed: f64,
    last: Behaviour,
    p: &SbmpcParams,
) -> Behaviour {
    let near = counted(own, targets, p);
    choose_among(own, &near, chart, course, speed, last, p).0
}

/// [`choose`] among targets already [`counted`], with whether it weighed anything: a
/// target, or land within reach of the nominal run (false: the nominal behaviour).
pub fn choose_among(
    own: &Vessel,
    near: &[(&Vessel, bool)],
    chart: Option<&dyn Chart>,
    course: f64,
    speed: f64,
    last: Behaviour,
    p: &SbmpcParams,
) -> (Behaviour, bool) {
    // Land farther than any run can reach is not weighed: one query instead of one per
    // behaviour and step.
    let chart =
        chart.filter(|c| p.land_distance > 0.0 && c.clearance(own.position) < land_reach(speed, p));
    let nominal = Behaviour::default().velocity(course, speed);
    let land_near = chart.is_some_and(|c| grounding(own, nominal, c, p) > 0.0);
    if near.is_empty() && !land_near {
        return (Behaviour::default(), false);
    }
    let mut best = (f64::INFINITY, Behaviour::default());
    for &speed_factor in &p.speed_factors {
        for &course_offset_deg in &p.course_offsets_deg {
            let b = Behaviour {
                speed_factor,
                course_offset_deg,
            };
            let u = b.velocity(course, speed);
            let hazard = near
                .iter()
                .map(|&(t, gives_way)| hazard(own, u, t, gives_way, p))
                .fold(0.0, f64::max);
            let land = chart.map_or(0.0, |c| grounding(own, u, c, p));
            let cost = hazard + land + behaviour_cost(b, last, p);
            if cost < best.0 {
                best = (cost, b);
            }
        }
    }
    (best.1, true)
}

/// How far from the own ship, m, land can weigh in a decision at nominal speed `speed`
/// (m/s): the longest run over the grounding horizon, plus d_land. A chart may leave out
/// whatever lies farther.
pub fn land_reach(speed: f64, p: &SbmpcParams) -> f64 {
    let fastest = p.speed_factors.iter().fold(0.0, |m: f64, f| m.max(f.abs()));
    p.land_horizon.min(p.horizon) * speed * fastest + p.land_distance
}

/// The worst, over the horizon, of the grounding risk of the own ship holding velocity `u`
/// among the hazards of `chart` (see the module doc): 0 while its predicted clearance stays
/// at or beyond d_land.
pub fn grounding(own: &Vessel, u: DVec2, chart: &dyn Chart, p: &SbmpcParams) -> f64 {
    let speed2 = u.length_squared();
    if speed2 == 0.0 || p.land_distance <= 0.0 {
        return 0.0;
    }
    let steps = (p.land_horizon.min(p.horizon) / p.step).round() as usize;
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        let time = k as f64 * p.step;
        let clearance = chart.clearance(own.position + u * time);
        if clearance < p.land_distance {
            let risk = (p.land_distance / clearance.max(1e-3)).powf(p.distance_exponent)
                / time.powf(p.time_exponent);
            worst = worst.max(p.grounding_cost * speed2 * risk);
        }
    }
    worst
}

/// The worst, over the horizon, of the collision risk and COLREG cost of target `t` with
/// the own ship holding velocity `u`; `gives_way` when the own ship must give way to it.
fn hazard(own: &Vessel, u: DVec2, t: &Vessel, gives_way: bool, p: &SbmpcParams) -> f64 {
    let steps = (p.horizon / p.step).round() as usize;
    let w = u - t.velocity;
    let d0 = t.position - own.position;
    // Passing it on the wrong side: while closing, moving counterclockwise of the line of
    // sight relative to it, which leaves it on the own ship's starboard side.
    let wrong_side = gives_way && d0.perp_dot(w) > 0.0 && d0.dot(w) > 0.0;
    let relative_speed2 = w.length_squared();
    let mut worst: f64 = 0.0;
    for k in 1..=steps {
        let time = k as f64 * p.step;
        let dist = (d0 - w * time).length();
        let risk = if dist <= p.safe_distance {
            (p.safe_distance / dist.max(1e-3)).powf(p.distance_exponent)
                / time.powf(p.time_exponent)
        } else {
            0.0
        };
        let mu = f64::from(u8::from(dist <= p.close_distance && wrong_side));
        worst = worst.max(p.collision_cost * relative_speed2 * risk + p.colreg_cost * mu);
    }
    worst
}

/// The behaviour's own cost: leaving the nominal speed and course, and changing from the
/// last behaviour.
fn behaviour_cost(b: Behaviour, last: Behaviour, p: &SbmpcParams) -> f64 {
    let chi = b.course_offset_deg.to_radians();
    let dchi = chi - last.course_offset_deg.to_radians();
    let change = if dchi >= 0.0 {
        p.course_change_cost_starboard
    } else {
        p.course_change_cost_port
    };
    p.speed_cost * (1.0 - b.speed_factor)
        + p.course_cost * chi * chi
        + p.speed_change_cost * (b.speed_factor - last.speed_factor).abs()
        + change * dchi * dchi
}
