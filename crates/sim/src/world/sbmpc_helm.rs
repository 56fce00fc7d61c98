//! SB-MPC deciding at an agent's decision rate: the planner (`aeolus_colav::sbmpc`) on a
//! vessel's radar tracks and the world's chart choosing a behaviour, and a [`Helm`]
//! turning its velocity into one (thrust, yaw) held until the next decision.
//!
//! One concept with two hosts: the training scene's SB-MPC traffic and advice
//! (`crate::training::traffic`) and the base controller of a residual policy
//! ([`super::PolicyPilot`], a file with `base` metadata), so that a residual network is
//! trained and benchmarked on top of the same decisions.

use aeolus_colav::Vessel;
use aeolus_colav::sbmpc::{self, Behaviour, SbmpcParams};
use aeolus_sensors::Track;
use glam::DVec2;

use super::colav_pilot::tracked_vessels;
use super::controller::{ControllerInput, Helm, bearing};
use crate::chart::Chart;

/// The least speed SB-MPC plans at when asked to plan at the vessel's own speed, m/s: a
/// vessel at rest still has a course to steer for.
pub const MIN_PLANNING_SPEED: f64 = 1.0;

/// What SB-MPC decided for one vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SbmpcDecision {
    /// Thrust command ∈ [−1, 1] of the helm tracking the chosen velocity.
    pub thrust: f64,
    /// Yaw command ∈ [−1, 1] of the helm tracking the chosen velocity.
    pub yaw: f64,
    /// The bearing of the waypoint, rad counterclockwise from east.
    pub waypoint_course: f64,
    /// The course of the chosen behaviour, rad (the waypoint's less its course offset).
    pub course: f64,
    /// Whether it weighed anything: a target ([`sbmpc::counted`]) or land within reach
    /// on the chart; false: it keeps to the waypoint's course.
    pub acting: bool,
}

/// One vessel's SB-MPC scratch: the helm's integrals and the last behaviour chosen (the
/// planner's hysteresis). Reset with every episode or leg.
#[derive(Clone, Copy, Debug, Default)]
pub struct SbmpcHelm {
    helm: Helm,
    last: Behaviour,
}

/// What SB-MPC knows of a vessel's surroundings.
#[derive(Clone, Copy, Debug)]
pub struct Surroundings<'a> {
    /// The other vessels, as its radar tracks them.
    pub tracks: &'a [Track],
    /// The land, on the world's chart.
    pub chart: &'a Chart,
}

impl SbmpcHelm {
    /// The decision for a vessel in `input` (its `dt` the decision period) moving at
    /// `velocity` over ground (m/s, world frame) among `around`, steering for `waypoint`
    /// at `speed` (m/s; `None`: its own speed, at least [`MIN_PLANNING_SPEED`]); the
    /// scratch keeps the behaviour and the helm's integrals for the next decision.
    pub fn decide(
        &mut self,
        input: &ControllerInput,
        velocity: DVec2,
        around: Surroundings<'_>,
        waypoint: [f64; 2],
        speed: Option<f64>,
        params: &SbmpcParams,
    ) -> SbmpcDecision {
        let own = Vessel {
            position: DVec2::from_array(input.position),
            velocity,
            heading: input.heading,
        };
        let others = tracked_vessels(&own, around.tracks);
        let course = bearing(input.position, waypoint);
        let speed = speed.unwrap_or(velocity.length().max(MIN_PLANNING_SPEED));
        let near = sbmpc::counted(&own, &others, params);
        // Only the part of the chart its runs can reach: the same decision, fewer queries.
        let local = around
            .chart
            .near(own.position, sbmpc::land_reach(speed, params));
        let (b, acting) =
            sbmpc::choose_among(&own, &near, Some(&local), course, speed, self.last, params);
        self.last = b;
        let v = b.velocity(course, speed);
        let action = self.helm.steer(input, v.y.atan2(v.x), v.length());
        SbmpcDecision {
            thrust: action.thrust(),
            yaw: action.yaw(),
            waypoint_course: course,
            course: course - b.course_offset_deg.to_radians(),
            acting,
        }
    }
}
