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
use rapier3d::prelude::Vec3;

/// Default of [`crate::world::ScenarioSpec::collision_tolerance`], m: a tenth of the built-in
/// hulls' vertex spacing near the waterline, far below any terrain cell.
pub const DEFAULT_COLLISION_TOLERANCE: f64 = 0.05;

/// Why a mesh has no collision hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoHull {
    /// Its points span no volume: they lie in a plane, on a line or at one point.
    Flat,
}

impl std::fmt::Display for NoHull {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Flat => f.write_str("its points span no volume (a flat or degenerate mesh)"),
        }
    }
}

/// A convex polytope inscribed in the convex hull of `points`, such that no point lies
/// farther than `tolerance` m outside it: greedy refinement from the extreme points along
/// 26 directions, adding the farthest outlier until none is farther than `tolerance`.
///
/// The result's vertices are some of the points, so the simplified shape is contained in
/// the full hull: it touches terrain at most `tolerance` later, never earlier. The full
/// hull is never built: a point inside the polytope stays inside as it grows, so each
/// round measures only the points still outside, and a mesh of a million triangles (whose
/// exact hull has hundreds of thousands of vertices, beyond f32's robust reach) costs a
/// few passes over its points.
pub fn collision_hull(points: &[Vec3], tolerance: f64) -> Result<ConvexPolyhedron, NoHull> {
    let mut chosen: Vec<Vec3> = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                let d = Vec3::new(x as f32, y as f32, z as f32);
                if d == Vec3::ZERO {
                    continue;
                }
                let extreme = points
                    .iter()
                    .copied()
                    .max_by(|a, b| a.dot(d).total_cmp(&b.dot(d)))
                    .ok_or(NoHull::Flat)?;
                if !chosen.contains(&extreme) {
                    chosen.push(extreme);
                }
            }
        }
    }
    let directions: Vec<Vec3> = chosen.iter().map(|p| *p - centre(&chosen)).collect();
    let mut outside: Vec<Vec3> = points.to_vec();
    loop {
        let shape = ConvexPolyhedron::from_convex_hull(&chosen).ok_or(NoHull::Flat)?;
        let size = shape.local_aabb().extents().max_element();
        if shape.mass_properties(1.0).mass() <= 1e-9 * size * size * size {
            return Err(NoHull::Flat);
        }
        // The worst outlier, and while many points are out, the worst in each of the 26
        // directions from the centre too: far-apart outliers, each needing a vertex, are
        // added in one round.
        let many = outside.len() > MANY;
        let mut worst =
            vec![(Vec3::ZERO, f32::NEG_INFINITY); if many { directions.len() } else { 1 }];
        let c = centre(&chosen);
        outside.retain(|p| {
            let d = shape.distance_to_local_point(*p, true);
            let bin = if many { sector(&directions, *p - c) } else { 0 };
            if d > worst[bin].1 {
                worst[bin] = (*p, d);
            }
            f64::from(d) > tolerance
        });
        let before = chosen.len();
        for (p, d) in worst {
            if f64::from(d) > tolerance && !chosen.contains(&p) {
                chosen.push(p);
            }
        }
        if outside.is_empty() || chosen.len() == before {
            return Ok(shape);
        }
    }
}

/// Above this many points outside, a round adds an outlier per direction.
const MANY: usize = 10_000;

fn centre(points: &[Vec3]) -> Vec3 {
    points.iter().copied().sum::<Vec3>() / points.len().max(1) as f32
}

/// The index of the direction `v` is most along.
fn sector(directions: &[Vec3], v: Vec3) -> usize {
    let mut best = (0, f32::NEG_INFINITY);
    for (k, d) in directions.iter().enumerate() {
        let along = d.dot(v);
        if along > best.1 {
            best = (k, along);
        }
    }
    best.0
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
    fn a_finely_tessellated_ellipsoid_is_covered_without_its_exact_hull() {
        // 300 000 points, every one a vertex of the exact convex hull (the case where
        // building that hull in f32 fails): the polytope still covers them within 5 cm.
        let (nu, nv) = (600, 500);
        let mut points = Vec::with_capacity(nu * nv);
        for j in 0..nv {
            let theta = std::f32::consts::PI * (j as f32 + 0.5) / nv as f32;
            for i in 0..nu {
                let phi = std::f32::consts::TAU * i as f32 / nu as f32;
                points.push(Vec3::new(
                    5.0 * theta.sin() * phi.cos(),
                    2.0 * theta.sin() * phi.sin(),
                    theta.cos(),
                ));
            }
        }
        let v = collision_hull(&points, 0.05).unwrap().points().to_vec();
        assert!(v.len() < 1000, "{} vertices", v.len());
        let sample: Vec<Vec3> = points.iter().step_by(97).copied().collect();
        assert!(outside(&sample, &v) <= 0.05 + 1e-5);
        assert!(v.iter().all(|p| points.contains(p)));
    }

    #[test]
    fn flat_points_have_no_collision_hull() {
        let points: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(i as f32, (i * i % 7) as f32, 0.0))
            .collect();
        assert_eq!(collision_hull(&points, 0.01).err(), Some(NoHull::Flat));
    }
}
