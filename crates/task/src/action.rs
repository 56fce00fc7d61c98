//! What an agent's actions mean. The paper's agent commands its thrust and yaw directly
//! (section 3.A.ii: a_t = [thrust, yaw] ∈ [−1, 1]²); with [`Steering::Course`] (not the
//! paper's) its second action is instead a course offset from the bearing of its waypoint,
//! which a heading loop holds.
//!
//! Why the option: a network without memory steering by yaw is its own heading loop, and
//! every bias of its yaw is a turn. Trained on the paper's scene, the yaw policy began
//! every leg by bearing away to starboard, also where rule 17 asks it to hold its course
//! (issue 17). With a course offset, an action of zero is the course to the waypoint: the
//! course kept is the default and every departure from it is an explicit choice. It is
//! also the action SB-MPC and the velocity obstacles choose (a course to steer, for a
//! heading loop to track), so that their choices are targets a network can imitate
//! directly, where their helm's yaw swings between full rudder and none.

use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};

/// How the second action steers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Steering {
    /// The paper's: the yaw command itself, negative to starboard (clockwise).
    #[default]
    Yaw,
    /// A course offset from the waypoint's bearing, a ∈ [−1, 1] → a · `course_range_deg`,
    /// negative to starboard as the yaw; a heading loop turns it into the yaw command.
    Course,
}

/// The action space's parameters. Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActionSpec {
    /// What the second action commands. Default [`Steering::Yaw`], the paper's.
    pub steering: Steering,
    /// With [`Steering::Course`], the course offset of a whole action, degrees. Default 90
    /// (SB-MPC's widest offset); allowed [1, 180].
    pub course_range_deg: f64,
    /// A cruise speed, m/s: the first action's thrust is capped, every physics step, at
    /// what holds the vessel at this speed ([`speed_cap`]); it may still slow down or go
    /// astern. Default: none, the paper's free thrust; allowed (0, 50].
    ///
    /// Why: the COLREG benchmark holds a policy to its cases' 5 m/s (the policy
    /// controller's `speed`), while a learner of the paper's scene runs at whatever speed
    /// pays, up to its top speed of 20 m/s, and so meets its traffic at closing speeds and
    /// turning circles the benchmark never shows. Capped in training as in the benchmark,
    /// the encounters learned are the ones measured. A policy file records the setting
    /// and the policy controller applies it where the scenario names no speed.
    pub cruise_speed: Option<f64>,
}

impl Default for ActionSpec {
    fn default() -> Self {
        Self {
            steering: Steering::Yaw,
            course_range_deg: 90.0,
            cruise_speed: None,
        }
    }
}

impl ActionSpec {
    /// Checks the course range and the cruise speed; the error's key is
    /// `{prefix}.course_range_deg` or `{prefix}.cruise_speed`.
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        check(
            format!("{prefix}.course_range_deg"),
            self.course_range_deg,
            1.0,
            180.0,
            "°",
        )?;
        match self.cruise_speed {
            Some(v) if !(v.is_finite() && v > 0.0 && v <= 50.0) => Err(ParamError {
                key: format!("{prefix}.cruise_speed"),
                value: format!("{v:?}"),
                allowed: "a finite value in (0, 50] m/s".into(),
            }),
            _ => Ok(()),
        }
    }

    /// The thrust a vessel at `speed` m/s (over ground) is given for the thrust action
    /// `a`: `a` capped at [`speed_cap`] of the cruise speed, where there is one.
    pub fn thrust(&self, a: f64, speed: f64) -> f64 {
        match self.cruise_speed {
            Some(cruise) => a.min(speed_cap(cruise, speed)),
            None => a,
        }
    }

    /// The heading a course action `a` ∈ [−1, 1] asks for, rad counterclockwise from
    /// east, with the waypoint at bearing `bearing` (same convention): `bearing + a·range`.
    pub fn commanded_course(&self, bearing: f64, a: f64) -> f64 {
        bearing + a.clamp(-1.0, 1.0) * self.course_range_deg.to_radians()
    }

    /// The course action that asks for `course`, with the waypoint at `bearing` (both rad
    /// counterclockwise from east): the inverse of [`Self::commanded_course`], the angle
    /// between them wrapped to (−π, π] and clamped to the range.
    pub fn course_action(&self, bearing: f64, course: f64) -> f64 {
        let off = (course - bearing).sin().atan2((course - bearing).cos());
        (off / self.course_range_deg.to_radians()).clamp(-1.0, 1.0)
    }
}

/// The most thrust that holds a vessel at `speed` m/s to `cruise`: a proportional loop
/// around the 0.3 thrust that holds the motorboat at about 5 m/s (the bias of the
/// simulator's heading-and-speed helm), which settles a few tenths of a m/s above the
/// cruise speed. A cap, not a command: the policy may always slow down or go astern.
pub fn speed_cap(cruise: f64, speed: f64) -> f64 {
    (0.3 + 0.5 * (cruise - speed)).clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn zero_action_is_the_waypoint_bearing_and_whole_is_the_range() {
        let spec = ActionSpec::default();
        assert_eq!(spec.commanded_course(0.3, 0.0), 0.3);
        // Negative to starboard (clockwise): a whole −1 is 90° clockwise of the bearing.
        assert!((spec.commanded_course(0.3, -1.0) - (0.3 - FRAC_PI_2)).abs() < 1e-12);
        // Out of the bounds, the controller's clip.
        assert!((spec.commanded_course(0.0, 3.0) - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn course_action_inverts_commanded_course_across_the_wrap() {
        let spec = ActionSpec {
            course_range_deg: 60.0,
            ..ActionSpec::default()
        };
        for bearing in [-3.0, -PI + 0.1, 0.0, 2.9, PI] {
            for a in [-1.0, -0.5, 0.0, 0.25, 1.0] {
                let course = spec.commanded_course(bearing, a);
                // The same direction, whichever turn of 2π it is written in.
                for c in [course, course + 2.0 * PI, course - 2.0 * PI] {
                    let back = spec.course_action(bearing, c);
                    assert!((back - a).abs() < 1e-12, "bearing {bearing}, a {a}: {back}");
                }
            }
        }
        // Beyond the range: clamped, on its own side.
        assert_eq!(spec.course_action(0.0, -FRAC_PI_2 - FRAC_PI_4), -1.0);
        assert_eq!(spec.course_action(0.0, FRAC_PI_2 + FRAC_PI_4), 1.0);
    }

    #[test]
    fn course_range_is_checked_by_name() {
        for bad in [0.0, 0.5, 181.0, f64::NAN] {
            let spec = ActionSpec {
                course_range_deg: bad,
                ..ActionSpec::default()
            };
            let e = spec.validate("action").unwrap_err();
            assert_eq!(e.key, "action.course_range_deg");
        }
        assert!(ActionSpec::default().validate("action").is_ok());
        for bad in [0.0, -1.0, 50.5, f64::NAN, f64::INFINITY] {
            let spec = ActionSpec {
                cruise_speed: Some(bad),
                ..ActionSpec::default()
            };
            let e = spec.validate("action").unwrap_err();
            assert_eq!(e.key, "action.cruise_speed");
        }
        let ok = ActionSpec {
            cruise_speed: Some(5.0),
            ..ActionSpec::default()
        };
        assert!(ok.validate("action").is_ok());
    }

    #[test]
    fn cruise_speed_caps_the_thrust_and_never_raises_it() {
        let free = ActionSpec::default();
        assert_eq!(free.thrust(0.8, 12.0), 0.8);
        let capped = ActionSpec {
            cruise_speed: Some(5.0),
            ..ActionSpec::default()
        };
        // At the cruise speed the cap is the bias; 2 m/s under it, 0.3 + 0.5·2 = 1.3 → 1.
        assert_eq!(capped.thrust(1.0, 5.0), 0.3);
        assert_eq!(capped.thrust(1.0, 3.0), 1.0);
        assert_eq!(capped.thrust(1.0, 5.4), 0.3 + 0.5 * (5.0 - 5.4));
        // Slowing down and going astern are always allowed.
        assert_eq!(capped.thrust(0.1, 5.0), 0.1);
        assert_eq!(capped.thrust(-0.7, 4.0), -0.7);
        // Far above the cruise speed the cap is full astern.
        assert_eq!(capped.thrust(1.0, 9.0), -1.0);
    }

    #[test]
    fn reads_from_toml_keys_and_refuses_unknown_ones() {
        let spec: ActionSpec =
            serde_json::from_str(r#"{"steering": "course", "course_range_deg": 45.0}"#).unwrap();
        assert_eq!(spec.steering, Steering::Course);
        assert_eq!(spec.course_range_deg, 45.0);
        let e = serde_json::from_str::<ActionSpec>(r#"{"steer": "course"}"#).unwrap_err();
        assert!(e.to_string().contains("steer"), "{e}");
        let e = serde_json::from_str::<ActionSpec>(r#"{"steering": "rudder"}"#).unwrap_err();
        assert!(e.to_string().contains("rudder"), "{e}");
    }
}
