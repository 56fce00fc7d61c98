//! The 32-agent training scene of section 3.A.ii: a grid of enclosed training areas, each
//! with an island and its agents, on one ocean, stepped as a batch.

pub mod encounters;
mod picture;
pub mod recording;
mod scene;
mod spec;
mod traffic;

pub use picture::scene_picture;
pub use scene::{Agent, AgentStats, StepBatch, TrainingModel, TrainingScene};
pub use spec::{Autoreset, TrainingSpec};
pub use traffic::SbmpcAdvice;
