//! Who steers a vessel: a fixed command, the caller, an autopilot toward waypoints, or a
//! trained policy.

use std::path::PathBuf;

use aeolus_hull::Action;
use aeolus_sensors::SensorScene;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::task::ActionSpec;

/// What a controller sees of its vessel, world frame, SI.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControllerInput {
    /// Position (east, north), m.
    pub position: [f64; 2],
    /// Heading, rad counterclockwise from east.
    pub heading: f64,
    /// Speed over ground, m/s.
    pub speed: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Time step, s.
    pub dt: f64,
}

/// The controller of a vessel, as a scenario names it (`controller = { kind = "…", … }`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// A fixed command.
    Constant {
        /// Thrust command ∈ [−1, 1].
        thrust: f64,
        /// Yaw command ∈ [−1, 1].
        yaw: f64,
    },
    /// Actions set through the API each step (for learning agents). Zero until set.
    External,
    /// Holds the start's heading and a speed exactly: the vessel moves as a kinematic body
    /// (no hull forces; it pushes what it meets and is not pushed back), level at its
    /// start height. For targets of an encounter that must keep course and speed whatever
    /// the sea.
    ConstantVelocity {
        /// Speed over ground, m/s. Default: the start's speed.
        #[serde(default)]
        speed: Option<f64>,
    },
    /// Heading PID toward the next waypoint and a PI speed loop at a cruise speed.
    Autopilot {
        /// Cruise speed, m/s.
        speed: f64,
        /// A waypoint counts as reached within this distance, m. Default 15 (the paper's).
        #[serde(default = "default_radius")]
        radius: f64,
    },
    /// COLREG-constrained velocity obstacles (Kuwata et al. 2014) along the waypoints at
    /// a cruise speed: the classical baseline of the COLREG benchmark.
    VelocityObstacle {
        /// Cruise speed, m/s.
        speed: f64,
        /// A waypoint counts as reached within this distance, m. Default 15.
        #[serde(default = "default_radius")]
        radius: f64,
        /// Where it learns of the other vessels: `radar` (default) or `truth`.
        #[serde(default)]
        sensing: super::colav_pilot::Sensing,
        /// The planner's parameters (see `aeolus_colav::vo::VoParams`; every key optional).
        #[serde(default)]
        params: aeolus_colav::vo::VoParams,
    },
    /// Scenario-based MPC (Johansen et al. 2016) along the waypoints at a cruise speed,
    /// keeping off the land on the world's chart (`params.land_distance`, 40 m; 0: it sees
    /// no land).
    Sbmpc {
        /// Cruise speed, m/s.
        speed: f64,
        /// A waypoint counts as reached within this distance, m. Default 15.
        #[serde(default = "default_radius")]
        radius: f64,
        /// Where it learns of the other vessels: `radar` (default) or `truth`.
        #[serde(default)]
        sensing: super::colav_pilot::Sensing,
        /// The planner's parameters (see `aeolus_colav::sbmpc::SbmpcParams`).
        #[serde(default)]
        params: aeolus_colav::sbmpc::SbmpcParams,
    },
    /// A trained policy (`python -m aeolus.train` exports it) acting on the paper's
    /// observation (eq. 42) of this vessel's sonar, radar and next waypoint, with the
    /// sensors and decision period it was trained with (its file records them).
    Policy {
        /// The exported policy (safetensors, `aeolus-mlp-v1`), relative to the scenario,
        /// or a shipped one: `builtin:colav`.
        path: PathBuf,
        /// A waypoint counts as reached within this distance, m. Default 15.
        #[serde(default = "default_radius")]
        radius: f64,
        /// A cruise speed, m/s: the policy's thrust is capped to what holds the vessel at
        /// it (it may still slow down). Default: the cruise speed the policy was trained
        /// to (`[action] cruise_speed` of its file), or none, the policy's own speed.
        #[serde(default)]
        speed: Option<f64>,
    },
}

fn default_radius() -> f64 {
    15.0
}

impl Default for ControllerSpec {
    fn default() -> Self {
        Self::Constant {
            thrust: 0.0,
            yaw: 0.0,
        }
    }
}

/// What a perceiving controller is shown before each step: the sensors' view of the world
/// and its own vessel in it.
#[derive(Debug)]
pub struct Perception<'a> {
    /// The world as the sensors see it.
    pub scene: &'a SensorScene<'a>,
    /// This vessel's index in `scene.vessels`.
    pub ego: usize,
    /// The world's chart of its islands and walls.
    pub chart: &'a crate::chart::Chart,
    /// Unit axial-forward vector (horizontal).
    pub forward: DVec2,
    /// Position of the centre of gravity (horizontal), m.
    pub position: DVec2,
    /// In contact with anything during the last step.
    pub collision: bool,
    /// Yaw rate, rad/s counterclockwise.
    pub yaw_rate: f64,
    /// Physics time step, s.
    pub dt: f64,
}

/// A controller: one action per step from what it sees.
pub trait Controller: Send + Sync {
    /// The action for this step.
    fn act(&mut self, input: &ControllerInput) -> Action;
    /// Waypoints reached so far.
    fn waypoints_reached(&self) -> usize {
        0
    }
    /// Whether it needs [`Controller::perceive`] (the world then builds a sensor view).
    fn perceives(&self) -> bool {
        false
    }
    /// Called before every step with the sensors' view, for controllers that perceive.
    fn perceive(&mut self, _perception: &Perception<'_>) {}
}

/// [`ControllerSpec::Constant`].
#[derive(Clone, Copy, Debug)]
pub struct Constant(pub Action);

impl Controller for Constant {
    fn act(&mut self, _: &ControllerInput) -> Action {
        self.0
    }
}

/// A heading PID and a PI speed loop: the helm every steering controller shares, from a
/// desired heading and speed to an action.
#[derive(Clone, Copy, Debug, Default)]
pub struct Helm {
    /// ∫(heading error) dt, rad·s.
    heading_integral: f64,
    /// ∫(commanded − actual speed) dt, m.
    speed_integral: f64,
}

impl Helm {
    /// The action that steers toward `heading` (rad counterclockwise from east) at `speed`
    /// (m/s) from the vessel's state in `input`.
    pub fn steer(&mut self, input: &ControllerInput, heading: f64, speed: f64) -> Action {
        let yaw = self.yaw(input, heading);
        // PI on speed around a 0.3 bias: the integral takes out the steady error a
        // proportional loop leaves (10 m/s commanded settled at 10.08, 5 at 5.40), and is
        // held within ±10 m·s (±1 of thrust) so that a saturated turn cannot wind it up.
        let speed_error = speed - input.speed;
        self.speed_integral = (self.speed_integral + speed_error * input.dt).clamp(-10.0, 10.0);
        let thrust = (0.3 + 0.5 * speed_error + 0.1 * self.speed_integral).clamp(-1.0, 1.0);
        // A state that is not finite (a vessel thrown out of the world) gives no command
        // rather than a NaN one; the world's inputs are checked so that it should not arise.
        Action::new(thrust, yaw).unwrap_or_default()
    }

    /// The heading loop alone: the yaw command in [−1, 1] that turns toward `heading` (rad
    /// counterclockwise from east) from the state in `input` (a course action's helm,
    /// [`crate::task::Steering::Course`]).
    pub fn yaw(&mut self, input: &ControllerInput, heading: f64) -> f64 {
        let error = wrap_angle(heading - input.heading);
        self.heading_integral = (self.heading_integral + error * input.dt).clamp(-1.0, 1.0);
        // Gains for a yaw response of a few seconds; the rate term damps overshoot.
        (1.5 * error + 0.1 * self.heading_integral - 0.8 * input.yaw_rate).clamp(-1.0, 1.0)
    }

    /// The yaw command for course action `a` of `action` with the waypoint at `waypoint`
    /// (east, north, m): the heading loop toward the course `a`·range off the waypoint's
    /// bearing ([`ActionSpec::commanded_course`]). The training scene, the policy
    /// controller and the encounter env each run it once a decision and hold its yaw.
    pub fn course_yaw(
        &mut self,
        action: &ActionSpec,
        input: &ControllerInput,
        waypoint: [f64; 2],
        a: f64,
    ) -> f64 {
        let course = action.commanded_course(bearing(input.position, waypoint), a);
        self.yaw(input, course)
    }
}

/// Waypoints in turn: the next one until the vessel comes within the radius.
#[derive(Clone, Debug)]
pub struct Route {
    waypoints: Vec<[f64; 2]>,
    next: usize,
    radius: f64,
}

impl Route {
    /// A route over `waypoints` (east, north, m), switching within `radius` m.
    pub fn new(waypoints: Vec<[f64; 2]>, radius: f64) -> Self {
        Self {
            waypoints,
            next: 0,
            radius,
        }
    }

    /// The waypoint to steer for from `position`, after passing those reached; None once
    /// the last is reached.
    pub fn next_from(&mut self, position: [f64; 2]) -> Option<[f64; 2]> {
        while let Some(wp) = self.waypoints.get(self.next) {
            if (wp[0] - position[0]).hypot(wp[1] - position[1]) > self.radius {
                break;
            }
            self.next += 1;
        }
        self.waypoints.get(self.next).copied()
    }

    /// Waypoints reached so far.
    pub fn reached(&self) -> usize {
        self.next
    }
}

/// The bearing from `from` to `to`, rad counterclockwise from east.
pub fn bearing(from: [f64; 2], to: [f64; 2]) -> f64 {
    (to[1] - from[1]).atan2(to[0] - from[0])
}

/// [`ControllerSpec::Autopilot`]: the helm steering for the next waypoint at a cruise
/// speed.
#[derive(Clone, Debug)]
pub struct Autopilot {
    route: Route,
    speed: f64,
    helm: Helm,
}

impl Autopilot {
    /// An autopilot over `waypoints` at `speed` (m/s), switching within `radius` (m).
    pub fn new(waypoints: Vec<[f64; 2]>, speed: f64, radius: f64) -> Self {
        Self {
            route: Route::new(waypoints, radius),
            speed,
            helm: Helm::default(),
        }
    }
}

/// Wraps an angle to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).floor()
}

impl Controller for Autopilot {
    fn act(&mut self, input: &ControllerInput) -> Action {
        let Some(wp) = self.route.next_from(input.position) else {
            // Done: stop the engine and hold the rudder amidships.
            return Action::default();
        };
        self.helm
            .steer(input, bearing(input.position, wp), self.speed)
    }

    fn waypoints_reached(&self) -> usize {
        self.route.reached()
    }
}
