//! # aeolus-sensors
//!
//! What an agent perceives, as section 3.D of the Aeolus Ocean paper defines it: a sonar-like
//! ray fan for static obstacles, a rotating radar-like beam with a track cache for other
//! vessels, and phenomenological camera detection fused into those tracks, all cast against
//! parry shapes (the terrain heightfield and the vessels' colliders) through borrowed query
//! views. It sees no rigid-body engine and no Python.
//!
//! This crate is laid down with the workspace; its contents arrive with the sensors issue.

#![warn(missing_docs)]
