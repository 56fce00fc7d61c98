//! Physics regions: the world's rigid-body simulation cut into independent rapier worlds
//! that step in parallel.
//!
//! rapier steps one world on one thread (its own parallel paths start at hundreds of
//! contact pairs), so a world of many vessels that cannot reach each other — the training
//! scene's walled areas — waits on one core for its contacts while the others idle. Each
//! region is a rapier world of its own, holding the vessels whose body origin lies in its
//! rectangle and a copy of every static collider near it; region 0, the open sea, holds
//! the vessels outside every rectangle and every static collider. A vessel that goes more
//! than a hull's radius past its region's edge moves to the world of the region it is in at
//! the end of the step; each region holds a copy of every static collider within reach of
//! the vessels it can hold.
//!
//! Vessels in different regions never touch: regions are meant to be walled off from each
//! other, as the training areas are. Without regions the world is one rapier world, as
//! before.

use glam::DVec2;
use rapier3d::prelude::*;

/// One rapier world and the part of the plane whose vessels it simulates.
pub struct PhysicsRegion {
    /// South-west and north-east corners (east, north), m, of the half-open rectangle
    /// [min, max) whose vessels it holds; `None` for the open sea, where every vessel
    /// outside the other regions is.
    pub bounds: Option<[DVec2; 2]>,
    /// rapier's sets and pipelines, all public.
    pub physics: PhysicsWorld,
}

impl std::fmt::Debug for PhysicsRegion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsRegion")
            .field("bounds", &self.bounds)
            .field("bodies", &self.physics.bodies.len())
            .field("colliders", &self.physics.colliders.len())
            .finish()
    }
}

impl PhysicsRegion {
    /// An empty region over `bounds` with gravity −`gravity`·z, m/s², and time step `dt`, s.
    pub fn new(bounds: Option<[DVec2; 2]>, gravity: f64, dt: f64) -> Self {
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vec3::new(0.0, 0.0, -gravity as f32);
        physics.integration_parameters.dt = dt as f32;
        Self { bounds, physics }
    }

    /// Whether (east, north) `p` lies in this region's rectangle (never, for the open sea).
    pub fn contains(&self, p: DVec2) -> bool {
        self.bounds
            .is_some_and(|[lo, hi]| p.cmpge(lo).all() && p.cmplt(hi).all())
    }

    /// Whether a vessel of this region whose body origin is at (east, north) `p` stays in
    /// it: within `margin` m of its rectangle (never, for the open sea: its vessels leave
    /// it as soon as they enter another region). The margin keeps a vessel pressed against
    /// a wall on a region's border from crossing back and forth between rapier worlds.
    pub fn keeps(&self, p: DVec2, margin: f64) -> bool {
        self.bounds.is_some_and(|[lo, hi]| {
            (p - lo).min_element() > -margin && (hi - p).min_element() > -margin
        })
    }

    /// Whether the horizontal extent of `aabb` comes within `margin` m of this region's
    /// rectangle (always, for the open sea).
    pub fn near(&self, aabb: &Aabb, margin: f64) -> bool {
        let Some([lo, hi]) = self.bounds else {
            return true;
        };
        let (amin, amax) = (
            aabb.mins.truncate().as_dvec2(),
            aabb.maxs.truncate().as_dvec2(),
        );
        (amin - hi).max_element() < margin && (lo - amax).max_element() < margin
    }
}

/// The index of the region holding a vessel whose body origin is at (east, north) `p`:
/// the first rectangle that contains it, else the open sea, 0.
pub fn region_of(regions: &[PhysicsRegion], p: DVec2) -> usize {
    regions.iter().position(|r| r.contains(p)).unwrap_or(0)
}

/// Moves a body and its one collider out of `from` into `to`, velocities, forces and mass
/// properties kept; returns their handles in `to`. Contacts and their warm-start impulses
/// are not carried over (the new world finds them again at its next step).
pub fn transfer(
    from: &mut PhysicsWorld,
    to: &mut PhysicsWorld,
    body: RigidBodyHandle,
    collider: ColliderHandle,
) -> (RigidBodyHandle, ColliderHandle) {
    // Detached from its body the collider becomes a standalone one posed in the world; its
    // pose relative to the body is what its new parent needs.
    let local = from.colliders[collider]
        .position_wrt_parent()
        .copied()
        .unwrap_or(Pose::IDENTITY);
    let moved = from
        .remove_body_with_colliders(body, false)
        .expect("a vessel's body is in its region");
    let mut shape = from
        .remove_collider(collider)
        .expect("a vessel's collider is in its region");
    shape.set_position(local);
    let body = to.insert_body(moved);
    let collider = to.insert_collider(shape, Some(body));
    to.bodies[body].recompute_mass_properties_from_colliders(&to.colliders);
    (body, collider)
}
