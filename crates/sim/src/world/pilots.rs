//! The pilots of a world's vessels: the controllers that run before each step and write
//! the vessels' actions (MuJoCo's `ctrl`), outside the world they read.
//!
//! A scenario's `controller` of each vessel becomes one pilot here — a constant command,
//! the waypoint autopilot, a trained policy on the vessel's own sensors — or none for an
//! `external` vessel, whose action the caller writes with
//! [`World::set_action`](super::World::set_action). The world's step only applies actions;
//! who chose them is this module's business, so a new controller (the COLREG baselines) is
//! a new [`Controller`] and nothing in the world changes.

use glam::DVec2;

use super::colav_pilot::ColavPilot;
use super::controller::{Autopilot, Constant, Controller, ControllerInput, Perception};
use super::model::{PilotModel, WorldModel};
use super::policy_pilot::PolicyPilot;
use super::world::World;

/// One pilot per vessel (`None` for an external one), in the world's vessel order.
pub struct Pilots {
    pilots: Vec<Option<Box<dyn Controller>>>,
}

impl std::fmt::Debug for Pilots {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pilots")
            .field(
                "steered",
                &self.pilots.iter().filter(|p| p.is_some()).count(),
            )
            .finish()
    }
}

impl Pilots {
    /// The pilots the model's vessels name, each at the start of its route.
    pub fn new(model: &WorldModel) -> Self {
        let pilots = model
            .vessels
            .iter()
            .map(|v| -> Option<Box<dyn Controller>> {
                match &v.pilot {
                    // Kinematic: the world moves it; nobody steers.
                    PilotModel::External | PilotModel::ConstantVelocity { .. } => None,
                    PilotModel::Constant(a) => Some(Box::new(Constant(*a))),
                    PilotModel::Autopilot { speed, radius } => Some(Box::new(Autopilot::new(
                        v.waypoints.clone(),
                        *speed,
                        *radius,
                    ))),
                    PilotModel::Colav {
                        planner,
                        sensing,
                        speed,
                        radius,
                    } => Some(Box::new(ColavPilot::new(
                        planner.clone(),
                        *sensing,
                        v.waypoints.clone(),
                        *radius,
                        *speed,
                    ))),
                    PilotModel::Policy {
                        policy,
                        radius,
                        speed,
                    } => Some(Box::new(PolicyPilot::new(
                        policy.clone(),
                        v.waypoints.clone(),
                        *radius,
                        v.vessel.spec.max_speed,
                        *speed,
                    ))),
                }
            })
            .collect();
        Self { pilots }
    }

    /// Whether vessel `i` has a pilot (its actions are not the caller's).
    pub fn steers(&self, i: usize) -> bool {
        self.pilots.get(i).is_some_and(Option::is_some)
    }

    /// Waypoints vessel `i`'s pilot has reached so far (0 for an external vessel).
    pub fn waypoints_reached(&self, i: usize) -> usize {
        self.pilots
            .get(i)
            .and_then(Option::as_ref)
            .map_or(0, |p| p.waypoints_reached())
    }

    /// Every pilot sees the world as it is now — the perceiving ones through the sensors'
    /// view — and writes its vessel's action for the next step.
    pub fn act(&mut self, world: &mut World) {
        let dt = world.model.spec.dt;
        self.perceive(world, dt);
        for (i, pilot) in self.pilots.iter_mut().enumerate() {
            let Some(pilot) = pilot else { continue };
            let state = world.body_state(i);
            let forward = state.orientation * glam::DVec3::X;
            let action = pilot.act(&ControllerInput {
                position: [state.position.x, state.position.y],
                heading: forward.y.atan2(forward.x),
                speed: state.linear_velocity.truncate().length(),
                yaw_rate: state.angular_velocity.z,
                dt,
            });
            world.set_action(i, action);
        }
    }

    /// Shows the sensors' view to every pilot that perceives (policy pilots).
    fn perceive(&mut self, world: &World, dt: f64) {
        let perceives = |p: &Option<Box<dyn Controller>>| p.as_ref().is_some_and(|p| p.perceives());
        if !self.pilots.iter().any(perceives) {
            return;
        }
        let scene = world.sensor_scene(true);
        for (i, pilot) in self.pilots.iter_mut().enumerate() {
            let Some(pilot) = pilot.as_mut().filter(|p| p.perceives()) else {
                continue;
            };
            let me = &scene.vessels[i];
            pilot.perceive(&Perception {
                scene: &scene,
                ego: i,
                chart: &world.model.chart,
                forward: DVec2::from_angle(me.heading),
                position: me.position.truncate(),
                collision: world.vessels[i].collision.any(),
                yaw_rate: world.body_state(i).angular_velocity.z,
                dt,
            });
        }
    }
}
