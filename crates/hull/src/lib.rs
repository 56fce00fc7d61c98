//! # aeolus-hull
//!
//! The vessel-water interaction of the Aeolus Ocean paper, section 3.C (equations 33-41):
//! hull meshes (OBJ/STL loading, validation, mass properties, a parametric hull generator),
//! per-triangle hydrostatic, hydrodynamic and aerodynamic forces against an
//! [`aeolus_ocean::WaterSurface`], and thrusters. Given a mesh, its pose and velocity it
//! returns one wrench about the centre of gravity; it owns no rigid body — the world
//! (`aeolus-sim`) applies the wrench, as rapier's ray-cast vehicle controller does for the
//! body it holds a handle to.
//!
//! ```
//! use aeolus_hull::{BodyState, HullForceParams, HullForces, HullShape, Resolution, Wind};
//! use aeolus_ocean::FlatWater;
//! use glam::DVec3;
//!
//! // A 10 m × 4 m × 2 m box barge, keel 0.5 m under still water.
//! let barge = HullShape::Box { length: 10.0, beam: 4.0, depth: 2.0 };
//! let mesh = barge.mesh(Resolution { stations: 6, section_points: 12 })?;
//! let state = BodyState { position: DVec3::new(0.0, 0.0, -0.5), ..Default::default() };
//! let wrench = HullForces::new().compute(
//!     &mesh, DVec3::new(0.0, 0.0, 1.0), 10.0, &state, &FlatWater::default(),
//!     &Wind::default(), &HullForceParams::default(),
//! );
//! let archimedes = 1025.0 * 9.81 * (10.0 * 4.0 * 0.5);
//! assert!((wrench.total.force.z - archimedes).abs() < 1e-6 * archimedes);
//! # Ok::<(), aeolus_hull::HullError>(())
//! ```
//!
//! The coordinate convention is the project's, stated in `aeolus-ocean`: world x east,
//! y north, z up; body x forward, y to port, z up.

#![warn(missing_docs)]

pub mod clip;
pub mod coefficients;
mod error;
pub mod forces;
pub mod generator;
pub mod hydrostatics;
pub mod library;
pub mod load;
pub mod mass;
mod mesh;
pub mod propulsion;
pub mod vessel;
mod wrench;

pub use error::HullError;
pub use forces::{BodyState, HullForceParams, HullForces, HullWrench, Wind};
pub use generator::{HullShape, Resolution};
pub use mesh::{HullMesh, MeshReport};
pub use propulsion::{Action, ThrusterSpec, ThrusterState};
pub use vessel::{Vessel, VesselSpec};
pub use wrench::Wrench;
