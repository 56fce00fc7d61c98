//! # aeolus-colreg
//!
//! COLREG compliance as numbers: which rule governs an encounter ([`classify`]: head-on,
//! crossing, overtaking, by the usual sector thresholds), what happened in it
//! ([`pair_metrics`]: the closest point of approach, the passing side, whether the own ship
//! crossed ahead, when and how much it manoeuvred), and a verdict with a score in [0, 1]
//! ([`judge`], after Woerner et al. 2019 and Minne 2017 as in Hagen's evaluator; every
//! threshold and its source is on [`ScoreParams`]). Pure functions of trajectories: the
//! simulator's `aeolus eval` feeds them recorded tracks, and tests feed them hand-made
//! ones.
//!
//! ```
//! use aeolus_colreg::{Sample, ScoreParams, Situation, classify};
//! use glam::DVec2;
//!
//! // Own ship heading north at 5 m/s; a target 400 m ahead heading south.
//! let own = Sample { t: 0.0, position: DVec2::ZERO, velocity: DVec2::new(0.0, 5.0), heading: std::f64::consts::FRAC_PI_2 };
//! let target = Sample { t: 0.0, position: DVec2::new(0.0, 400.0), velocity: DVec2::new(0.0, -5.0), heading: -std::f64::consts::FRAC_PI_2 };
//! assert_eq!(classify(&own, &target, &ScoreParams::default()), Situation::HeadOn);
//! ```

#![warn(missing_docs)]

pub mod encounter;
pub mod metrics;
pub mod params;
pub mod route;
pub mod score;
pub mod track;

pub use encounter::{Role, Situation, classify};
pub use metrics::{Manoeuvre, PairMetrics, Side, pair_metrics};
pub use params::{ParamError, ScoreParams};
pub use route::{RouteMetrics, route_metrics};
pub use score::{Penalties, Verdict, judge, safety_score, stand_on_free_range};
pub use track::{Sample, Track, cpa, relative_bearing_deg, wrap};
