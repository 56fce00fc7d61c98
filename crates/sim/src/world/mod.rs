//! The world: scenario (model), sea, vessels as rapier bodies, controllers, and the step.

pub mod controller;
pub mod sea;
pub mod spec;
#[allow(clippy::module_inception)]
pub mod world;

pub use controller::{Controller, ControllerInput, ControllerSpec};
pub use sea::Sea;
pub use spec::{RecordingSpec, ScenarioSpec, SeaSpec, StartPose, VesselEntry, WallSpec};
pub use world::{CollisionFlags, StepTimings, VesselBody, World, WorldError};
