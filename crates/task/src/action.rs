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
}

impl Default for ActionSpec {
    fn default() -> Self {
        Self {
            steering: Steering::Yaw,
            course_range_deg: 90.0,
        }
    }
}

impl ActionSpec {
    /// Checks the course range; the error's key is `{prefix}.course_range_deg`.
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        check(
            format!("{prefix}.course_range_deg"),
            self.course_range_deg,
            1.0,
            180.0,
            "°",
        )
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
