//! The navigation and collision-avoidance task of the paper's sections 3.A.ii, 3.D and 3.E:
//! what an agent observes (eq. 42-47) and how it is rewarded (eq. 48-63), as pure functions.

pub mod observation;
pub mod reward;

pub use observation::{
    LAYOUT_VERSION, ObservationInput, ObservationLayout, ObservationSpec, Slice, observe,
    signed_angle,
};
pub use reward::{RewardInput, RewardParams, RewardTerms, step_reward};
