//! # aeolus-task
//!
//! The navigation and collision-avoidance task of the paper's sections 3.A.ii, 3.D and 3.E,
//! as pure functions of what a vessel senses: what an agent observes (eq. 42-47,
//! [`observe`]), how it is rewarded each step (eq. 48-63, [`step_reward`], every term by
//! name), how its episode ends (eq. 32 and 49, [`outcome`] and [`terminal_reward`]) and
//! what its actions command ([`ActionSpec`]: the paper's thrust and yaw, or a course).
//! Nothing here holds state or knows the world: the training scene and the controllers
//! call these functions with what they read of it.
//!
//! ```
//! use aeolus_task::{EpisodeStatus, Outcome, RewardParams, outcome, terminal_reward};
//!
//! let status = EpisodeStatus {
//!     waypoint_distance: 9.0,
//!     waypoint_radius: 15.0,
//!     colliding: false,
//!     collision_steps: 0,
//!     collision_limit: 100,
//!     steps: 1200,
//!     max_steps: 10_000,
//! };
//! let end = outcome(&status);
//! assert_eq!(end, Outcome::Reached);
//! assert!(end.terminated() && !end.truncated());
//! assert_eq!(terminal_reward(end, &RewardParams::default()), 3.0);
//! ```

#![warn(missing_docs)]

pub mod action;
pub mod error;
pub mod observation;
pub mod outcome;
pub mod reward;
pub mod shaping;

pub use action::{ActionSpec, Steering, speed_cap};
pub use error::ParamError;
pub use observation::{
    LAYOUT_VERSION, ObservationInput, ObservationLayout, ObservationSpec, Slice, YAW_RATE_SCALE,
    observe, signed_angle,
};
pub use outcome::{EpisodeStatus, Outcome, outcome, terminal_reward};
pub use reward::{RewardInput, RewardParams, RewardTerms, step_reward};
pub use shaping::{
    ColregShaping, EncounterMemory, OwnMotion, StandOnReference, apparent_term, classify_track,
    clearance_term, colreg_shaping, keep_course_term, land_term, shaping_term, stand_on_change,
    update_situations,
};
