//! The thresholds and weights of the scores, with where each comes from.
//!
//! The structure follows Woerner et al. (2019), "Quantifying protocol evaluation for
//! autonomous collision avoidance" (Autonomous Robots 43), and Minne (2017, NTNU MSc
//! thesis), as combined in Hagen's COLREG evaluator: a safety score from the range and
//! pose at the closest point of approach, penalties for a manoeuvre that is not readily
//! apparent, for delayed action, for not turning to starboard (head-on), for crossing
//! ahead (give-way) and, for a stand-on vessel, for changing course or speed before action
//! is required and for turning to port. Their ranges are for ships of tens to hundreds of
//! metres; the distances here are scaled to the paper's 8 m motorboats, and each default
//! says why.

use serde::{Deserialize, Serialize};

/// Thresholds (SI; a name ending in `_deg` is in degrees) and weights of the scores.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScoreParams {
    /// Safe passing distance between centres, m: at or beyond it the safety score is 1 and
    /// an encounter can succeed. Default 30: about four hull lengths of the 8 m
    /// motorboat, which leaves 22 m of water between the hulls — more than the boat's
    /// turning circle at full steering (19.6 m), so either vessel can still turn away
    /// completely. (The paper's agents pass head-on at up to 80 m, Fig. 13.)
    pub safe_distance: f64,
    /// Near-miss distance between centres, m (Woerner's r_nm). Default 15: under two hull
    /// lengths.
    pub near_miss_distance: f64,
    /// Distance between centres at which hulls touch end-on, m (Woerner's r_col).
    /// Default 8: one hull length.
    pub collision_distance: f64,
    /// A target whose closest point of approach, both holding course and speed, is
    /// farther than this is no risk, m. Default 60 (twice the safe distance).
    pub risk_distance: f64,
    /// Head-on sector, degrees either side of the bow, for both vessels. Default 10: the
    /// issue's "a few degrees either side of dead ahead", wide enough for the yaw of a
    /// small boat in waves (the motorboat's heading swings by ±3° on the default sea).
    pub head_on_deg: f64,
    /// A course change of at least this is readily apparent, degrees (Woerner; Minne;
    /// Rule 8(b): "large enough to be readily apparent"). Default 30.
    pub apparent_course_deg: f64,
    /// A speed change of at least this fraction of the initial speed is readily apparent.
    /// Default 0.5 (Woerner's halving of speed).
    pub apparent_speed_ratio: f64,
    /// The first course change of this much marks the start of a manoeuvre, degrees.
    /// Default 5: above the heading noise of a boat on autopilot in waves.
    pub manoeuvre_course_deg: f64,
    /// The first speed change of this fraction marks the start of a manoeuvre. Default 0.2.
    pub manoeuvre_speed_ratio: f64,
    /// Range at which action counts as early, m: a give-way manoeuvre begun farther out has
    /// no delay penalty (Rule 16: "early and substantial action"), and a stand-on vessel
    /// whose give-way vessel has not manoeuvred by then may act from here on (Rule
    /// 17(a)(ii): its failure to act is apparent; [`crate::score::stand_on_free_range`]).
    /// Default 200: 10 s before collision at the 20 m/s of two motorboats closing head-on
    /// at 10 m/s each.
    pub early_range: f64,
    /// Range at which action is late, m: a give-way manoeuvre begun this close has the
    /// whole delay penalty, and a stand-on vessel whose give-way vessel did manoeuvre
    /// before the early range may act from here on (Rule 17(b)). Default 80: 4 s before
    /// collision closing at 20 m/s, about the time the motorboat needs to turn 90°.
    pub late_range: f64,
    /// Weight of the delay penalty. Default 0.3.
    pub delay_weight: f64,
    /// Weight of the penalty for not turning to starboard in a head-on encounter.
    /// Default 0.3.
    pub no_starboard_weight: f64,
    /// Weight of the penalty for passing starboard to starboard in a head-on encounter.
    /// Default 0.5.
    pub starboard_passing_weight: f64,
    /// Weight of the penalty for crossing ahead of a vessel one gives way to (Rule 15).
    /// Default 0.5.
    pub crossing_ahead_weight: f64,
    /// Weight of the stand-on vessel's penalty for changing course or speed before action
    /// is allowed. Default 0.5.
    pub stand_on_weight: f64,
    /// Weight of the penalty for a port turn (Rule 14(a); Rule 17(c) for a stand-on vessel
    /// crossing). Default 0.5.
    pub port_turn_weight: f64,
}

impl Default for ScoreParams {
    fn default() -> Self {
        Self {
            safe_distance: 30.0,
            near_miss_distance: 15.0,
            collision_distance: 8.0,
            risk_distance: 60.0,
            head_on_deg: 10.0,
            apparent_course_deg: 30.0,
            apparent_speed_ratio: 0.5,
            manoeuvre_course_deg: 5.0,
            manoeuvre_speed_ratio: 0.2,
            early_range: 200.0,
            late_range: 80.0,
            delay_weight: 0.3,
            no_starboard_weight: 0.3,
            starboard_passing_weight: 0.5,
            crossing_ahead_weight: 0.5,
            stand_on_weight: 0.5,
            port_turn_weight: 0.5,
        }
    }
}

/// A parameter out of range: its name, value and what is allowed.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("invalid `{field}` = {value}: allowed {allowed}")]
pub struct ParamError {
    /// The parameter.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

impl ScoreParams {
    /// Checks every field: distances ordered collision < near miss < safe ≤ risk, late <
    /// early range, angles and ratios in range, weights in [0, 1].
    pub fn validate(&self) -> Result<(), ParamError> {
        let bad = |field, value, allowed| {
            Err(ParamError {
                field,
                value,
                allowed,
            })
        };
        let finite_positive = [
            ("collision_distance", self.collision_distance),
            ("near_miss_distance", self.near_miss_distance),
            ("safe_distance", self.safe_distance),
            ("risk_distance", self.risk_distance),
            ("late_range", self.late_range),
            ("early_range", self.early_range),
        ];
        for (field, v) in finite_positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, v, "a finite distance > 0 m");
            }
        }
        if self.near_miss_distance <= self.collision_distance {
            return bad(
                "near_miss_distance",
                self.near_miss_distance,
                "more than collision_distance",
            );
        }
        if self.safe_distance <= self.near_miss_distance {
            return bad(
                "safe_distance",
                self.safe_distance,
                "more than near_miss_distance",
            );
        }
        if self.risk_distance < self.safe_distance {
            return bad(
                "risk_distance",
                self.risk_distance,
                "at least safe_distance",
            );
        }
        if self.early_range <= self.late_range {
            return bad("early_range", self.early_range, "more than late_range");
        }
        for (field, v, hi) in [
            ("head_on_deg", self.head_on_deg, 45.0),
            ("apparent_course_deg", self.apparent_course_deg, 180.0),
            ("manoeuvre_course_deg", self.manoeuvre_course_deg, 180.0),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return bad(
                    field,
                    v,
                    "an angle in (0, 45] (head-on) or (0, 180] degrees",
                );
            }
        }
        for (field, v) in [
            ("apparent_speed_ratio", self.apparent_speed_ratio),
            ("manoeuvre_speed_ratio", self.manoeuvre_speed_ratio),
            ("delay_weight", self.delay_weight),
            ("no_starboard_weight", self.no_starboard_weight),
            ("starboard_passing_weight", self.starboard_passing_weight),
            ("crossing_ahead_weight", self.crossing_ahead_weight),
            ("stand_on_weight", self.stand_on_weight),
            ("port_turn_weight", self.port_turn_weight),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return bad(field, v, "a fraction in [0, 1]");
            }
        }
        Ok(())
    }
}
