//! # aeolus-hull
//!
//! The vessel-water interaction of the Aeolus Ocean paper, section 3.C (equations 33-41):
//! hull meshes (OBJ/STL loading, validation, mass properties, a parametric hull generator),
//! per-triangle hydrostatic, hydrodynamic and aerodynamic forces against an
//! `aeolus_ocean::WaterSurface`, and thrusters. Given a mesh, its pose and velocity it
//! returns one wrench about the centre of gravity; it owns no rigid body — the world
//! (`aeolus-sim`) applies the wrench, as rapier's ray-cast vehicle controller does for the
//! body it holds a handle to.
//!
//! The coordinate convention is the project's, stated in `aeolus-ocean`: world x east,
//! y north, z up; body x forward, y to port, z up.
//!
//! This crate is laid down with the workspace; its contents arrive with the hull issue.

#![warn(missing_docs)]
