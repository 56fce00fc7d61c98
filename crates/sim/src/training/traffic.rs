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
//! The same decisions are a residual policy's base (the trainer's `[ppo] base = "sbmpc"`):
//! a learner's SB-MPC decided and kept as a traffic vessel's, the network's correction
//! added to it.
//!
//! The trainer keeps the mask of which agents are traffic; the scene keeps each one's
//! helm and last behaviour ([`SbmpcHelm`], scratch reset with every episode).

use super::scene::TrainingScene;
use crate::error::SimError;
use crate::task::Steering;
use crate::world::sbmpc_helm::{SbmpcHelm, Surroundings};
use aeolus_colav::sbmpc::SbmpcParams;
use aeolus_sensors::nearest_hit;

/// SB-MPC's advice for one vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SbmpcAdvice {
    /// Its action in the scene's action space: (thrust, yaw), or with course steering
    /// (thrust, course offset from the waypoint's bearing over the course range).
    pub action: [f64; 2],
    /// Whether it weighed any target ([`aeolus_colav::sbmpc::counted`]) or land; false: the action is
    /// the waypoint helm's.
    pub acting: bool,
}

impl TrainingScene {
    /// The SB-MPC baseline's action (thrust, yaw) for each of `agents`, steering for its
    /// waypoint at `speed` (m/s; `None`: at its own speed over ground, at least
    /// [`MIN_PLANNING_SPEED`](crate::world::sbmpc_helm::MIN_PLANNING_SPEED), so that its
    /// predictions are of the motion the vessel has)
    /// and keeping clear, by the rules, of the vessels its radar
    /// tracks, with the baseline's default parameters, `stand_on_range`
    /// ([`SbmpcParams::stand_on_range`]: `None` acts for every target, as the baseline)
    /// and `land_distance` (m, [`SbmpcParams::land_distance`] on the scene's chart; 0 the
    /// land not weighed); one decision, held for the scene's decision period as any
    /// agent's action is. An index out of range, a speed outside (0, 50] m/s or a negative
    /// or non-finite distance is an error naming it.
    pub fn sbmpc_actions(
        &mut self,
        agents: &[usize],
        speed: Option<f64>,
        stand_on_range: Option<f64>,
        land_distance: f64,
    ) -> Result<Vec<[f64; 2]>, SimError> {
        let advice = self.sbmpc_decide(agents, speed, stand_on_range, land_distance, true)?;
        Ok(advice.into_iter().map(|a| a.action).collect())
    }

    /// What SB-MPC would do for each of `agents` now, as [`Self::sbmpc_actions`] (the
    /// same arguments and errors), with whether it weighed any target
    /// ([`aeolus_colav::sbmpc::counted`]; where it weighed none its action is the waypoint helm's,
    /// keeping course: the trainer's `expert_scope = "course_keeping"`): the trainer's
    /// imitation target for a learner, which does not execute it.
    ///
    /// A function of the present state alone: SB-MPC's last behaviour is taken as the
    /// nominal one and its helm's integrals as zero, where the traffic, which executes its
    /// decisions, keeps both. A learner without memory can only be taught what follows
    /// from what it observes, and a remembered last behaviour would be that of advice
    /// the learner never took (DAgger's labels are the expert's at the learner's state).
    pub fn sbmpc_advice(
        &mut self,
        agents: &[usize],
        speed: Option<f64>,
        stand_on_range: Option<f64>,
        land_distance: f64,
    ) -> Result<Vec<SbmpcAdvice>, SimError> {
        self.sbmpc_decide(agents, speed, stand_on_range, land_distance, false)
    }

    /// SB-MPC's decisions for `agents`; `executed`: the traffic's, whose last behaviour
    /// and helm are kept for its next decision.
    fn sbmpc_decide(
        &mut self,
        agents: &[usize],
        speed: Option<f64>,
        stand_on_range: Option<f64>,
        land_distance: f64,
        executed: bool,
    ) -> Result<Vec<SbmpcAdvice>, SimError> {
        if let Some(speed) = speed.filter(|s| !(s.is_finite() && *s > 0.0 && *s <= 50.0)) {
            return Err(SimError::invalid(
                "speed",
                format!("{speed}: allowed (0, 50] m/s"),
            ));
        }
        self.check_agents(agents)?;
        let params = SbmpcParams {
            stand_on_range,
            land_distance,
            ..SbmpcParams::default()
        };
        params.validate().map_err(|e| {
            let key = if e.starts_with("land_distance") {
                "land_distance"
            } else {
                "stand_on_range"
            };
            SimError::invalid(key, e)
        })?;
        let chart = &self.model.world.chart;
        let steering = self.model.spec.action;
        let mut actions = Vec::with_capacity(agents.len());
        for &i in agents {
            let input = self.controller_input(i);
            let velocity = self.world.body_state(i).linear_velocity.truncate();
            let agent = &mut self.agents[i];
            let mut pilot = if executed {
                agent.traffic
            } else {
                SbmpcHelm::default()
            };
            let d = pilot.decide(
                &input,
                velocity,
                Surroundings {
                    tracks: &agent.radar.tracks,
                    chart,
                },
                agent.waypoint.to_array(),
                speed,
                &params,
            );
            if executed {
                agent.traffic = pilot;
            }
            // In the scene's own action space: with course steering, the course of the
            // behaviour SB-MPC chose (course − offset, also when its speed factor is 0) as
            // an offset from the waypoint's bearing.
            let second = match steering.steering {
                Steering::Yaw => d.yaw,
                Steering::Course => steering.course_action(d.waypoint_course, d.course),
            };
            actions.push(SbmpcAdvice {
                action: [d.thrust, second],
                acting: d.acting,
            });
        }
        Ok(actions)
    }

    /// The distance to the nearest return of each of `agents`' last sonar ping, m: land
    /// (and the enclosure walls, with `sensors_see_walls`), which the baselines do not
    /// see; infinite where every ray is clear: where SB-MPC's advice is no guide (the
    /// trainer's `expert_land_range`). An index out of range is an error naming it.
    pub fn nearest_land(&self, agents: &[usize]) -> Result<Vec<f64>, SimError> {
        self.check_agents(agents)?;
        let range = self.model.spec.sonar.range;
        Ok(agents
            .iter()
            .map(|&i| nearest_hit(&self.agents[i].sonar, range))
            .collect())
    }

    /// An error naming the first of `agents` that is not an agent's index.
    fn check_agents(&self, agents: &[usize]) -> Result<(), SimError> {
        let n = self.len();
        match agents.iter().find(|&&i| i >= n) {
            Some(&bad) => Err(SimError::invalid(
                "agents",
                format!("index {bad}: allowed 0 to {}", n - 1),
            )),
            None => Ok(()),
        }
    }
}
