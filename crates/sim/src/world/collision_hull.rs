//! The vessels' collision shapes: the convex hull of the hull mesh, simplified to the fewest
//! vertices that keep every vertex of the full hull within a tolerance.
//!
//! rapier's contacts between a convex polyhedron and terrain cost a support-point search
//! (linear in the vertex count) at every GJK iteration of every terrain triangle the vessel
//! rests on, and its bounding box, computed each step, is linear too. A hull mesh's convex
//! hull has many nearly coplanar vertices along its curved sides (70 for the motorboat),
//! most of which move the shape by millimetres. PhysX, under Unity's convex mesh colliders
//! (the paper's), makes the same trade with a cap of 255 polygons.

use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::{ConvexPolyhedron, Shape};
use rapier3d::parry::transformation::try_convex_hull;
use rapier3d::prelude::Vec3;

/// Default of [`crate::world::ScenarioSpec::collision_tolerance`], m: a tenth of the built-in
/// hulls' vertex spacing near the waterline, far below any terrain cell.
pub const DEFAULT_COLLISION_TOLERANCE: f64 = 0.05;

/// A convex polytope inscribed in the convex hull of `points`, such that
/// no vertex of that hull lies farther than `tolerance` m outside it: greedy refinement
/// from the extreme points along 13 axes, adding the farthest outlier until none is
/// farther than `tolerance`. `None` if the points span no volume.
///
/// The result is a subset of the hull's vertices, so the simplified shape is contained in
/// the full one: it touches terrain at most `tolerance` later, never earlier.
pub fn collision_hull(points: &[Vec3], tolerance: f64) -> Option<ConvexPolyhedron> {
    let (hull, faces) = try_convex_hull(points).ok()?;
    if hull.len() < 4 {
        return None;
    }
    // Extreme points along the axes and the diagonals seed a polytope with volume (the
    // full hull has volume, so some four of them are not coplanar).
    let mut chosen: Vec<Vec3> = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                let d = Vec3::new(x as f32, y as f32, z as f32);
                if d == Vec3::ZERO {
                    continue;
                }
                let extreme = hull
                    .iter()
                    .copied()
                    .max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)))?;
                if !chosen.contains(&extreme) {
                    chosen.push(extreme);
                }
            }
        }
    }
    let full = ConvexPolyhedron::from_convex_mesh(hull.clone(), &faces)?;
    let size = full.local_aabb().extents().max_element();
    if full.mass_properties(1.0).mass() <= 1e-9 * size * size * size {
        return None;
    }
    loop {
        let shape = ConvexPolyhedron::from_convex_hull(&chosen)?;
        let (worst, distance) = hull
            .iter()
            .map(|p| (*p, shape.distance_to_local_point(*p, true)))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        if f64::from(distance) <= tolerance || chosen.contains(&worst) {
            return Some(shape);
        }
        chosen.push(worst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest distance of any of `points` outside the convex hull of `vertices`.
    fn outside(points: &[Vec3], vertices: &[Vec3]) -> f32 {
        let shape = ConvexPolyhedron::from_convex_hull(vertices).unwrap();
        points
            .iter()
            .map(|p| shape.distance_to_local_point(*p, true))
            .fold(0.0, f32::max)
    }

    #[test]
    fn a_sphere_is_covered_within_the_tolerance_and_with_fewer_vertices_for_a_looser_one() {
        // 600 points on a sphere of radius 2 m: the inscribed polytope with n vertices
        // leaves a gap of about r·(1 − cos θ), θ ≈ 2/√n, so 1 cm needs a few hundred.
        let points: Vec<Vec3> = (0..600)
            .map(|i| {
                let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
                let z = 1.0 - 2.0 * (i as f32 + 0.5) / 600.0;
                let r = (1.0 - z * z).sqrt();
                2.0 * Vec3::new(
                    r * (golden * i as f32).cos(),
                    r * (golden * i as f32).sin(),
                    z,
                )
            })
            .collect();
        let mut last = usize::MAX;
        for tolerance in [0.01, 0.05, 0.2] {
            let v = collision_hull(&points, tolerance)
                .unwrap()
                .points()
                .to_vec();
            assert!(
                outside(&points, &v) <= tolerance as f32 + 1e-5,
                "{tolerance}"
            );
            assert!(v.len() < last, "{tolerance}: {} vertices", v.len());
            // Every vertex is one of the input points: the shape is inscribed.
            assert!(v.iter().all(|p| points.contains(p)));
            last = v.len();
        }
    }

    #[test]
    fn a_box_keeps_its_eight_corners_and_drops_the_points_on_its_faces() {
        let mut points = Vec::new();
        for x in 0..5 {
            for y in 0..4 {
                for z in 0..3 {
                    points.push(Vec3::new(x as f32, 0.5 * y as f32, 0.25 * z as f32));
                }
            }
        }
        let v = collision_hull(&points, 1e-4).unwrap().points().to_vec();
        assert_eq!(v.len(), 8);
        assert_eq!(outside(&points, &v), 0.0);
    }

    #[test]
    fn every_built_in_hull_is_covered_within_the_default_tolerance_by_fewer_vertices() {
        for b in aeolus_hull::library::builtin_vessels() {
            let mesh = b.shape.mesh(b.resolution).unwrap();
            let points: Vec<Vec3> = mesh.vertices.iter().map(|v| v.as_vec3()).collect();
            let full = collision_hull(&points, 0.0).unwrap().points().to_vec();
            let simple = collision_hull(&points, DEFAULT_COLLISION_TOLERANCE)
                .unwrap()
                .points()
                .to_vec();
            let gap = outside(&points, &simple);
            assert!(
                gap <= DEFAULT_COLLISION_TOLERANCE as f32 + 1e-5,
                "{}: a vertex {gap} m outside",
                b.spec.name
            );
            assert!(simple.len() <= full.len(), "{}", b.spec.name);
        }
    }

    #[test]
    fn flat_points_have_no_collision_hull() {
        let points: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(i as f32, (i * i % 7) as f32, 0.0))
            .collect();
        assert!(collision_hull(&points, 0.01).is_none());
    }
}
