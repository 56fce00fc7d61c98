//! # aeolus-ocean
//!
//! A spectral ocean after Tessendorf and Horvath, as section 2.I of the Aeolus Ocean paper
//! describes it (equations 1-16, Table 1): a directional wave spectrum — Pierson-Moskowitz,
//! JONSWAP or TMA times Hasselmann spreading with swell — is sampled with seeded Gaussian
//! amplitudes on several cascades of periodic patches, evolved with the finite-depth
//! gravity-capillary dispersion relation and transformed to the spatial domain with inverse
//! FFTs (rustfft). The result is a surface that physics can query: elevation, normal, particle
//! velocity and the Jacobian (foam) at any world point.
//!
//! ```
//! use aeolus_ocean::{Ocean, OceanParams, WaterSurface};
//!
//! let params = OceanParams { wind_speed: 8.0, ..OceanParams::default() };
//! let mut ocean = Ocean::new(&params)?;
//! ocean.synthesize(12.5); // simulation time, s
//! let here = ocean.sample(10.0, -3.0);
//! assert!(here.elevation.abs() < 5.0 && here.normal[2] > 0.0);
//! # Ok::<(), aeolus_ocean::OceanError>(())
//! ```
//!
//! ## Coordinate convention (the whole project's)
//!
//! World frame: right-handed, **x east, y north, z up** (ENU, as ROS REP-103 and Foxglove use),
//! origin at the still-water level; angles counterclockwise from +x, seen from above. Body
//! frames are x forward, y to port, z up. The paper's Unity frame is left-handed and Y-up:
//! its (X, Y, Z) is our (x, z, y), and its "y-axis up" vectors are our +z.
//!
//! ## Structure
//!
//! - [`OceanParams`]: the sea state, serde (de)serialisable, validated with named errors.
//! - [`Spectrum`], [`Spreading`], [`Dispersion`]: eq. (2), (6)-(13) as plain functions.
//! - [`OceanSpectrum`]: the model — h0(k) of every cascade, built once from the parameters.
//! - [`CpuSynthesis`]: the engine — FFT plans and scratch; `synthesize(spectrum, t, field)`.
//! - [`OceanField`]: the data — every field of every cascade at one time, queryable through
//!   [`WaterSurface`].
//! - [`Ocean`]: the three bundled for convenience.

#![warn(missing_docs)]

mod ahead;
pub mod cascade;
mod dispersion;
mod error;
mod field;
#[cfg(feature = "gpu")]
pub mod gpu;
mod ocean;
mod ocean_spectrum;
mod params;
mod prefetch;
pub mod spectrum;
pub mod spreading;
mod surface;
mod synthesis;

pub use ahead::Ahead;
pub use cascade::{CascadeBand, cascade_bands};
pub use dispersion::Dispersion;
pub use error::OceanError;
pub use field::{CascadeField, FieldPair, OceanField};
pub use ocean::{Engine, Ocean};
pub use ocean_spectrum::{
    CascadeReach, CascadeSpectrum, OceanSpectrum, QUIET_HEIGHT, QUIET_SLOPE, QUIET_SPEED, WaveMode,
};
pub use params::{Backend, COMPACT_UPDATE_INTERVAL, OceanParams, SpectrumKind};
pub use spectrum::Spectrum;
pub use spreading::Spreading;
pub use surface::{
    FlatWater, INVERSION_TOLERANCE, MAX_INVERSION_ITERATIONS, SurfacePoint, SurfaceSample,
    WaterSurface,
};
pub use synthesis::CpuSynthesis;
