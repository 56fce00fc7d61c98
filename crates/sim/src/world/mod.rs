//! The world: the scenario (spec), its compiled model, the world's mutable data (sea,
//! vessels as rapier bodies in physics regions), the pilots that write the vessels'
//! actions, and the step.
//!
//! ```no_run
//! use std::path::Path;
//! use aeolus_sim::scenario_file::{DEFAULT_SCENARIO, parse_scenario};
//! use aeolus_sim::world::{Pilots, World, WorldModel};
//!
//! let spec = parse_scenario(DEFAULT_SCENARIO, "default scenario")?;
//! let model = WorldModel::compile(&spec, Path::new("."))?; // once: hulls, islands, regions
//! let mut world = World::new(model.clone(), spec.seed)?; // the data, as often as needed
//! let mut pilots = Pilots::new(&model);
//! for _ in 0..100 {
//!     pilots.act(&mut world); // controllers write actions
//!     world.step(); // sea, hull wrenches, rapier
//! }
//! world.reset(spec.seed + 1)?; // t = 0 again, another sea, nothing recompiled
//! # Ok::<(), aeolus_sim::SimError>(())
//! ```

pub mod colav_pilot;
pub mod collision_hull;
pub mod controller;
pub mod model;
pub mod pilots;
pub mod policy_pilot;
pub mod region;
pub mod sbmpc_helm;
pub mod sea;
pub mod spec;
#[allow(clippy::module_inception)]
pub mod world;

pub use controller::{Controller, ControllerInput, ControllerSpec, Perception};
pub use model::{IslandModel, PilotModel, VesselModel, WorldModel, auto_ccd};
pub use pilots::Pilots;
pub use policy_pilot::PolicyPilot;
pub use region::PhysicsRegion;
pub use sea::Sea;
pub use spec::{
    RecordingSpec, RegionSpec, ScenarioCamera, ScenarioSpec, SeaSpec, StartPose, VesselEntry,
    WallSpec,
};
pub use world::{CollisionFlags, StepTimings, VesselBody, World};
