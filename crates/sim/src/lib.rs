//! # aeolus-sim
//!
//! The simulator around the physics crates: the `aeolus` command line, and — as the roadmap
//! proceeds — the world (rapier rigid bodies moved by `aeolus-hull` forces on the
//! `aeolus-ocean` sea), procedural terrain, scenarios, episodes, rewards and MCAP recording.
//!
//! For now it holds what the `aeolus ocean` command needs: [`ocean_report`] (the statistics it
//! prints) and [`picture`] (shaded pictures of a water surface).

#![warn(missing_docs)]

pub mod fleet;
pub mod ocean_report;
pub mod picture;
pub mod policy;
pub mod recording;
pub mod run;
pub mod scenario_file;
pub mod task;
pub mod terrain;
pub mod training;
pub mod world;
