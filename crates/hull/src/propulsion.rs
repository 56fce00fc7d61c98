//! Thrusters, eq. (41): the action A = [thrust, yaw] ∈ [−1, 1]² to a force at a body point.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::HullError;

/// One horsepower (mechanical), W.
pub const HORSEPOWER: f64 = 745.699_872;

/// A validated action of eq. (41): thrust and yaw commands, each in [−1, 1].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Action {
    thrust: f64,
    yaw: f64,
}

impl Action {
    /// An action, or an error naming the component that is NaN or outside [−1, 1].
    pub fn new(thrust: f64, yaw: f64) -> Result<Self, HullError> {
        for (field, v) in [("thrust", thrust), ("yaw", yaw)] {
            if !(-1.0..=1.0).contains(&v) {
                return Err(HullError::invalid(field, v, "a command in [-1, 1]"));
            }
        }
        Ok(Self { thrust, yaw })
    }

    /// Thrust command ∈ [−1, 1]: fraction of the available thrust; negative is astern.
    pub fn thrust(&self) -> f64 {
        self.thrust
    }

    /// Yaw command ∈ [−1, 1]: fraction of the maximum steering angle; positive turns the
    /// bow to port (counterclockwise, positive yaw rate) for a thruster aft of the CoG.
    pub fn yaw(&self) -> f64 {
        self.yaw
    }
}

/// A thruster (outboard, sterndrive or azimuth propeller): the model, immutable.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThrusterSpec {
    /// Point P where the thrust acts, body frame, m.
    pub position: [f64; 3],
    /// Propulsive engine power Q, W. The paper's motorboat: 300 HP = 223.7 kW.
    pub power: f64,
    /// Total propulsive efficiency η_p. Default 0.75 (the paper's).
    #[serde(default = "default_efficiency")]
    pub efficiency: f64,
    /// Bollard pull, N: the thrust limit at low speed, where η_p·Q/|U| diverges. Default:
    /// the thrust η_p·Q/|U| gives at 4 m/s.
    #[serde(default)]
    pub bollard_pull: Option<f64>,
    /// Fraction of the forward thrust available astern. Default 0.5.
    #[serde(default = "default_reverse")]
    pub reverse_fraction: f64,
    /// Largest steering angle, degrees. Default 30.
    #[serde(default = "default_steering")]
    pub max_steering_deg: f64,
    /// First-order time constant of the thrust response, s (0: instant). Default 0.
    #[serde(default)]
    pub thrust_time_constant: f64,
    /// First-order time constant of the steering response, s (0: instant). Default 0.
    #[serde(default)]
    pub steering_time_constant: f64,
    /// Lateral area A of the foil that turns with the thrust, m²: an outboard's or a
    /// sterndrive's lower unit and skeg, or the rudder behind a propeller. It gives the
    /// side force that holds the stern in a turn (see [`ThrusterSpec::foil_force`]); the
    /// hull's facet forces alone leave a planing hull nearly without directional stability.
    /// Default 0 (no foil).
    #[serde(default)]
    pub foil_area: f64,
    /// Geometric aspect ratio Λ (span²/area) of the foil. Default 1.5.
    #[serde(default = "default_foil_aspect_ratio")]
    pub foil_aspect_ratio: f64,
}

fn default_efficiency() -> f64 {
    0.75
}
fn default_reverse() -> f64 {
    0.5
}
fn default_steering() -> f64 {
    30.0
}
fn default_foil_aspect_ratio() -> f64 {
    1.5
}

/// Normal-force coefficient of a flat plate broadside to the flow (low aspect ratio), the
/// post-stall limit of [`ThrusterSpec::foil_force`] (Hoerner, *Fluid-Dynamic Drag*, 3-16).
pub const FOIL_CROSSFLOW_DRAG: f64 = 1.2;

/// The thruster's actual command after its actuator lag: the data, mutable.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ThrusterState {
    /// Thrust command in effect ∈ [−1, 1].
    pub thrust: f64,
    /// Steering command in effect ∈ [−1, 1].
    pub yaw: f64,
}

impl ThrusterSpec {
    /// Checks the fields; the error names the one out of range.
    pub fn validate(&self, name: &str) -> Result<(), HullError> {
        let f = |k: &str| format!("{name}.{k}");
        if !self.position.iter().all(|v| v.is_finite()) {
            return Err(HullError::invalid(
                f("position"),
                format!("{:?}", self.position),
                "finite coordinates, m",
            ));
        }
        let checks = [
            ("power", self.power, 0.0, 1e9),
            ("efficiency", self.efficiency, 0.0, 1.0),
            ("reverse_fraction", self.reverse_fraction, 0.0, 1.0),
            ("max_steering_deg", self.max_steering_deg, 0.0, 90.0),
            ("thrust_time_constant", self.thrust_time_constant, 0.0, 60.0),
            (
                "steering_time_constant",
                self.steering_time_constant,
                0.0,
                60.0,
            ),
            ("bollard_pull", self.bollard_pull.unwrap_or(1.0), 0.0, 1e8),
            ("foil_area", self.foil_area, 0.0, 1e4),
            ("foil_aspect_ratio", self.foil_aspect_ratio, 0.1, 20.0),
        ];
        for (k, v, lo, hi) in checks {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(HullError::invalid(
                    f(k),
                    v,
                    format!("a finite value in [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }

    /// Bollard pull in effect, N.
    pub fn bollard(&self) -> f64 {
        self.bollard_pull
            .unwrap_or(self.efficiency * self.power / 4.0)
    }

    /// Eq. (41): the available forward thrust at vessel speed `speed` (m/s),
    /// |T| ≈ η_p·Q/|U|, limited by the bollard pull, N.
    pub fn available_thrust(&self, speed: f64) -> f64 {
        let bollard = self.bollard();
        if speed <= 0.0 {
            return bollard;
        }
        (self.efficiency * self.power / speed).min(bollard)
    }

    /// Advances the actuator state toward `action` over `dt` seconds (exact first-order lag).
    pub fn step(&self, state: &mut ThrusterState, action: Action, dt: f64) {
        let follow = |current: f64, target: f64, tau: f64| {
            if tau <= 0.0 {
                target
            } else {
                target + (current - target) * (-dt / tau).exp()
            }
        };
        state.thrust = follow(state.thrust, action.thrust(), self.thrust_time_constant);
        state.yaw = follow(state.yaw, action.yaw(), self.steering_time_constant);
    }

    /// Thrust force in the body frame and its point of application, for the commands in
    /// `state` at vessel speed `speed` (m/s).
    ///
    /// Steering angle δ = yaw·δ_max; the thrust vector is |T|·(cos δ, −sin δ, 0), so that a
    /// positive yaw command on a thruster aft of the centre of gravity gives a positive
    /// (counterclockwise) yaw moment.
    pub fn body_force(&self, state: &ThrusterState, speed: f64) -> (DVec3, DVec3) {
        let magnitude = if state.thrust >= 0.0 {
            state.thrust * self.available_thrust(speed)
        } else {
            state.thrust * self.reverse_fraction * self.available_thrust(speed)
        };
        let delta = self.steering_angle(state);
        let dir = DVec3::new(delta.cos(), -delta.sin(), 0.0);
        (dir * magnitude, DVec3::from_array(self.position))
    }

    /// Steering angle in effect, rad: δ = yaw·δ_max.
    pub fn steering_angle(&self, state: &ThrusterState) -> f64 {
        state.yaw * self.max_steering_deg.to_radians()
    }

    /// Side force of the steering foil, body frame, N, for the foil moving through the water
    /// at `velocity` (body frame, m/s) in water of density `rho`.
    ///
    /// The foil's chord lies along the thrust, t̂ = (cos δ, −sin δ, 0); its normal is
    /// ŝ = (sin δ, cos δ, 0). With the horizontal inflow at angle of attack α
    /// (sin α = V·ŝ/|V|), the normal force is
    /// F = −½·ρ·A·|V|²·(f_α·sin α·cos α + C_D90·sin α·|sin α|)·ŝ:
    /// the lift of a low-aspect-ratio foil with Fujii's slope f_α = 6.13·Λ/(Λ + 2.25), as
    /// the MMG standard model uses for rudders (Yasukawa and Yoshimura, J. Mar. Sci.
    /// Technol. 20, 2015), and the cross-flow drag that takes over past the stall
    /// ([`FOIL_CROSSFLOW_DRAG`]). Acting aft of the centre of gravity, it damps yaw and sway;
    /// with the foil turned, it adds the rudder's turning force.
    pub fn foil_force(&self, state: &ThrusterState, velocity: DVec3, rho: f64) -> DVec3 {
        if self.foil_area == 0.0 {
            return DVec3::ZERO;
        }
        let delta = self.steering_angle(state);
        let (sin_d, cos_d) = delta.sin_cos();
        let chord = DVec3::new(cos_d, -sin_d, 0.0);
        let normal = DVec3::new(sin_d, cos_d, 0.0);
        let (along, across) = (velocity.dot(chord), velocity.dot(normal));
        let speed_sq = along * along + across * across;
        if speed_sq == 0.0 {
            return DVec3::ZERO;
        }
        let speed = speed_sq.sqrt();
        let (sin_a, cos_a) = (across / speed, along.abs() / speed);
        let slope = 6.13 * self.foil_aspect_ratio / (self.foil_aspect_ratio + 2.25);
        let c_n = slope * sin_a * cos_a + FOIL_CROSSFLOW_DRAG * sin_a * sin_a.abs();
        normal * (-0.5 * rho * self.foil_area * speed_sq * c_n)
    }
}
