//! # aeolus-sim
//!
//! The simulator around the physics crates: a scenario ([`world::ScenarioSpec`], TOML) is
//! compiled once into a [`world::WorldModel`] (vessels, collision hulls, islands, walls,
//! regions); a [`world::World`] is the mutable state made from it (the sea, rapier bodies in
//! physics regions, actions); [`world::Pilots`] write the vessels' actions before each
//! [`world::World::step`], whose stages are the sea, the hull wrenches and the regions'
//! rigid-body integration. On top: [`run`] (a scenario to its end, with a JSON summary and
//! an MCAP [`recording`]), [`training`] (the paper's batched 32-agent scene, whose
//! observations, rewards and episode outcomes are [`task`]'s pure functions) and
//! [`terrain`] (the procedural islands of Algorithm 2).
//!
//! ```no_run
//! use std::path::Path;
//! use aeolus_sim::run::run_scenario;
//! use aeolus_sim::scenario_file::{DEFAULT_SCENARIO, parse_scenario};
//!
//! let spec = parse_scenario(DEFAULT_SCENARIO, "default scenario")?;
//! let (_world, summary) = run_scenario(&spec, Path::new("."), |_, _| {})?;
//! println!("{}", serde_json::to_string_pretty(&summary).unwrap());
//! # Ok::<(), aeolus_sim::SimError>(())
//! ```
//!
//! Errors are one type, [`SimError`], naming the configuration key and what is allowed;
//! the library never prints. The `aeolus` command line is the `aeolus-cli` crate.

#![warn(missing_docs)]

pub mod chart;
#[cfg(feature = "render")]
pub mod dataset;
pub mod error;
pub mod eval;
pub mod fleet;
#[cfg(feature = "render")]
pub mod frames;
#[cfg(feature = "render")]
pub mod navigation_lights;
pub mod ocean_report;
pub mod picture;
pub mod policy;
pub mod recording;
pub mod run;
pub mod scenario_file;
#[cfg(feature = "render")]
pub use aeolus_render as render;
pub use aeolus_sensors as sensors;
pub use aeolus_task as task;
pub mod terrain;
pub mod training;
pub mod world;

pub use error::{ErrorKind, SimError};
