//! The world: scenario (model), sea, vessels as rapier bodies, controllers, and the step.

pub mod collision_hull;
pub mod controller;
pub mod policy_pilot;
pub mod region;
pub mod sea;
pub mod spec;
#[allow(clippy::module_inception)]
pub mod world;

pub use controller::{Controller, ControllerInput, ControllerSpec, Perception};
pub use policy_pilot::PolicyPilot;
pub use region::PhysicsRegion;
pub use sea::Sea;
pub use spec::{
    RecordingSpec, RegionSpec, ScenarioSpec, SeaSpec, StartPose, VesselEntry, WallSpec,
};
pub use world::{CollisionFlags, StepTimings, VesselBody, World, WorldError};
