//! [`ControllerSpec::Policy`](super::ControllerSpec::Policy): a trained policy steering a
//! scenario's vessel along its waypoints from the paper's observation; a residual policy
//! ([`PolicyBase`]) on top of its base controller's action.

use std::sync::Arc;

use aeolus_hull::Action;
use aeolus_sensors::{RadarState, SonarReturn, radar_step, sonar_scan};
use glam::DVec2;

use super::controller::{Controller, ControllerInput, Helm, Perception};
use super::sbmpc_helm::{SbmpcHelm, Surroundings};
use crate::policy::{Policy, PolicyBase, PolicyError};
use crate::task::{ObservationInput, Steering, observe, speed_cap};

/// A policy pilot: the sensors and waypoint progress of one vessel, and the action the
/// policy chose at the last decision.
#[derive(Debug)]
pub struct PolicyPilot {
    policy: Arc<Policy>,
    waypoints: Vec<[f64; 2]>,
    next: usize,
    radius: f64,
    leg_start: f64,
    max_speed: f64,
    cruise: Option<f64>,
    sonar: Vec<SonarReturn>,
    radar: RadarState,
    obs: Vec<f32>,
    steps: u64,
    action: Action,
    /// The heading loop of a course-steering policy ([`Steering::Course`]).
    helm: Helm,
    /// The SB-MPC decisions of a residual policy's base ([`PolicyBase::Sbmpc`]).
    base: SbmpcHelm,
}

impl PolicyPilot {
    /// Whether `policy` can steer a vessel: it must take the observation of the sensors it
    /// was trained with ([`Policy::sensors`], the defaults for a file that does not say;
    /// any vessel carries them, as the policy observes through its own).
    pub fn check(policy: &Policy) -> Result<(), PolicyError> {
        let len = policy.expected_observation_length();
        if policy.observation_length() == len {
            Ok(())
        } else {
            Err(PolicyError::Invalid {
                path: policy.name.clone(),
                reason: format!(
                    "it takes {} observations; the sensors it was trained with give {len}",
                    policy.observation_length()
                ),
            })
        }
    }

    /// A pilot for `policy` along `waypoints` (switching within `radius` m) of a vessel of
    /// top speed `max_speed` (m/s), observing through the policy's own sensors; with
    /// `cruise` (m/s), its thrust is held to what keeps the vessel at that speed or under
    /// ([`speed_cap`]); without, at the cruise speed the policy was trained to
    /// (`[action] cruise_speed` of its file), if any.
    pub fn new(
        policy: Arc<Policy>,
        waypoints: Vec<[f64; 2]>,
        radius: f64,
        max_speed: f64,
        cruise: Option<f64>,
    ) -> Self {
        let len = policy.expected_observation_length();
        let cruise = cruise.or(policy.sensors.action.cruise_speed);
        Self {
            policy,
            waypoints,
            next: 0,
            radius,
            leg_start: f64::NAN,
            max_speed,
            cruise,
            sonar: Vec::new(),
            radar: RadarState::default(),
            obs: vec![0.0; len],
            steps: 0,
            action: Action::default(),
            helm: Helm::default(),
            base: SbmpcHelm::default(),
        }
    }
}

impl Controller for PolicyPilot {
    fn act(&mut self, input: &ControllerInput) -> Action {
        match self.cruise {
            Some(cruise) if self.next < self.waypoints.len() => {
                let thrust = self.action.thrust().min(speed_cap(cruise, input.speed));
                Action::new(thrust, self.action.yaw()).unwrap_or_default()
            }
            _ => self.action,
        }
    }

    fn waypoints_reached(&self) -> usize {
        self.next
    }

    fn perceives(&self) -> bool {
        true
    }

    fn perceive(&mut self, p: &Perception<'_>) {
        let sensors = &self.policy.sensors;
        let decide = self.steps % sensors.decision_period as u64 == 0;
        self.steps += 1;
        if !decide {
            return;
        }
        while let Some(wp) = self.waypoints.get(self.next) {
            if DVec2::from_array(*wp).distance(p.position) > self.radius {
                break;
            }
            self.next += 1;
            self.leg_start = f64::NAN;
            self.helm = Helm::default();
            self.base = SbmpcHelm::default();
        }
        let Some(&wp) = self.waypoints.get(self.next) else {
            self.action = Action::default(); // done: engine stopped, helm amidships
            return;
        };
        let waypoint = DVec2::from_array(wp);
        if self.leg_start.is_nan() {
            self.leg_start = waypoint.distance(p.position).max(self.radius);
        }
        let me = &p.scene.vessels[p.ego];
        sonar_scan(
            &sensors.sonar,
            p.scene,
            me.position,
            me.heading,
            &mut self.sonar,
        );
        radar_step(
            &sensors.radar,
            &mut self.radar,
            p.scene,
            p.ego,
            p.dt * sensors.decision_period as f64,
        );
        observe(
            &ObservationInput {
                collision: p.collision,
                forward: p.forward,
                position: p.position,
                waypoint,
                initial_distance: self.leg_start,
                sonar: &self.sonar,
                tracks: &self.radar.tracks,
                max_speed: self.max_speed,
                velocity: me.velocity.truncate(),
                yaw_rate: p.yaw_rate,
            },
            &sensors.observation,
            &mut self.obs,
        );
        let input = ControllerInput {
            position: p.position.to_array(),
            heading: p.forward.y.atan2(p.forward.x),
            speed: me.velocity.truncate().length(),
            yaw_rate: p.yaw_rate,
            dt: p.dt * sensors.decision_period as f64,
        };
        // A residual policy sees its base's action behind its sensors' observation, and
        // steers by the sum (as the trainer's `[ppo] base` trains it).
        let params = self.policy.base.as_ref().map(PolicyBase::sbmpc_params);
        let base = params.map(|params| {
            let d = self.base.decide(
                &input,
                me.velocity.truncate(),
                Surroundings {
                    tracks: &self.radar.tracks,
                    chart: p.chart,
                },
                wp,
                self.cruise,
                &params,
            );
            let at = self.obs.len() - crate::policy::BASE_OBSERVATIONS;
            self.obs[at] = d.thrust as f32;
            self.obs[at + 1] = d.yaw as f32;
            [d.thrust, d.yaw]
        });
        let [thrust, second] = self.policy.act(&self.obs);
        let action = &sensors.action;
        let yaw = match action.steering {
            Steering::Yaw => second,
            // As the training scene does: the heading loop run once a decision, its yaw
            // held until the next.
            Steering::Course => self.helm.course_yaw(action, &input, wp, second),
        };
        let (thrust, yaw) = match base {
            Some([t, y]) => ((t + thrust).clamp(-1.0, 1.0), (y + yaw).clamp(-1.0, 1.0)),
            None => (thrust, yaw),
        };
        self.action = Action::new(thrust, yaw).unwrap_or_default();
    }
}
