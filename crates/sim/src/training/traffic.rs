//! Traffic that gives way by the rules: the training scene's traffic vessels steered by
//! the SB-MPC baseline (`aeolus_colav::sbmpc`, the benchmark's best-scoring one) on their
//! own radar, for the trainer's `[ppo] traffic_helm = "sbmpc"`.
//!
//! Why: a learner meets the trainer's waypoint-helm traffic (`traffic_actions` in
//! `aeolus.train`) as the benchmark's targets, holding course whatever it does. As the
//! stand-on vessel it then never sees the give-way vessel keep clear, so holding its
//! course beyond the late range (rule 17(a)(i)) has always led, in training, to the close
//! quarters that the collision penalties charge for, and turning away early has paid
//! (issue 17). Traffic that keeps out of the way when it is the give-way vessel (rules
//! 15, 16) makes standing on pay.
//!
//! The trainer keeps the mask of which agents are traffic; the scene keeps each one's
//! helm and last behaviour ([`TrafficPilot`], scratch reset with every episode).

use super::scene::TrainingScene;
use crate::error::SimError;
use crate::world::ControllerInput;
use crate::world::colav_pilot::tracked_vessels;
use crate::world::controller::{Helm, bearing};
use aeolus_colav::Vessel;
use aeolus_colav::sbmpc::{self, Behaviour, SbmpcParams};

/// The SB-MPC pilot's scratch for one traffic vessel.
#[derive(Clone, Copy, Debug, Default)]
pub struct TrafficPilot {
    helm: Helm,
    last: Behaviour,
}

impl TrainingScene {
    /// The SB-MPC baseline's action (thrust, yaw) for each of `agents`, steering for its
    /// waypoint at `speed` (m/s) and keeping clear, by the rules, of the vessels its radar
    /// tracks (with the baseline's default parameters); one decision, held for the
    /// scene's decision period as any agent's action is. An index out of range or a speed
    /// outside (0, 50] m/s is an error naming it.
    pub fn sbmpc_actions(
        &mut self,
        agents: &[usize],
        speed: f64,
    ) -> Result<Vec<[f64; 2]>, SimError> {
        if !(speed.is_finite() && speed > 0.0 && speed <= 50.0) {
            return Err(SimError::invalid(
                "traffic_speed",
                format!("{speed}: allowed (0, 50] m/s"),
            ));
        }
        let n = self.len();
        if let Some(&bad) = agents.iter().find(|&&i| i >= n) {
            return Err(SimError::invalid(
                "agents",
                format!("index {bad}: allowed 0 to {}", n - 1),
            ));
        }
        let dt = self.model.spec.dt * self.model.spec.decision_period as f64;
        let params = SbmpcParams::default();
        let mut actions = Vec::with_capacity(agents.len());
        for &i in agents {
            let s = self.world.body_state(i);
            let position = self.world.centre_of_gravity(i).truncate();
            let heading = self.world.heading(i);
            let velocity = s.linear_velocity.truncate();
            let own = Vessel {
                position,
                velocity,
                heading,
            };
            let agent = &mut self.agents[i];
            let others = tracked_vessels(&own, &agent.radar.tracks);
            let course = bearing(position.to_array(), agent.waypoint.to_array());
            let pilot = &mut agent.traffic;
            let b = sbmpc::choose(&own, &others, course, speed, pilot.last, &params);
            pilot.last = b;
            let v = b.velocity(course, speed);
            let input = ControllerInput {
                position: position.to_array(),
                heading,
                speed: velocity.length(),
                yaw_rate: s.angular_velocity.z,
                dt,
            };
            let action = pilot.helm.steer(&input, v.y.atan2(v.x), v.length());
            actions.push([action.thrust(), action.yaw()]);
        }
        Ok(actions)
    }
}
