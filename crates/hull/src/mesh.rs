//! Hull meshes: indexed triangles in the body frame, and their validation.

use std::collections::HashMap;

use glam::DVec3;

use crate::HullError;

/// A closed triangle mesh of a hull in the body frame (x forward, y to port, z up; metres),
/// wound counterclockwise seen from outside, so that (b − a) × (c − a) points outward.
#[derive(Clone, Debug, PartialEq)]
pub struct HullMesh {
    /// Vertex positions, m.
    pub vertices: Vec<DVec3>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

/// What validation measured, and what it found odd but not fatal.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshReport {
    /// Axis-aligned extent (max − min), m.
    pub extent: DVec3,
    /// Enclosed volume, m³ (positive: outward winding).
    pub volume: f64,
    /// Warnings, for example an implausible scale.
    pub warnings: Vec<String>,
}

impl HullMesh {
    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether the mesh has no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The three corners of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// Signed enclosed volume, m³: Σ a·(b × c)/6 over triangles (divergence theorem).
    pub fn signed_volume(&self) -> f64 {
        (0..self.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// Checks that the mesh is usable for hull forces: finite vertices, valid indices,
    /// no degenerate triangles, closed and two-manifold (each edge shared by exactly two
    /// triangles, traversed in opposite directions: consistent winding), outward-facing
    /// (positive volume). Implausible scales are warnings (hulls from 0.5 m to 500 m).
    ///
    /// `name` is used in the error messages.
    pub fn validate(&self, name: Option<&str>) -> Result<MeshReport, HullError> {
        let fail = |reason: String| HullError::InvalidMesh {
            name: name.map(str::to_owned),
            reason,
        };
        if self.triangles.is_empty() {
            return Err(fail("no triangles".into()));
        }
        if let Some(i) = self.vertices.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!(
                "vertex {i} is not finite: {:?}",
                self.vertices[i]
            )));
        }
        let n = self.vertices.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(fail(format!(
                    "triangle {t} refers to vertex {i}, but there are {n}"
                )));
            }
        }
        let (lo, hi) = self.vertices.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        );
        let extent = hi - lo;
        let size = extent.max_element();
        // A triangle is degenerate when its area is negligible next to the mesh's scale.
        let min_area = 1e-12 * size * size;
        for t in 0..self.len() {
            let [a, b, c] = self.corners(t);
            if (b - a).cross(c - a).length() * 0.5 <= min_area {
                return Err(fail(format!("triangle {t} is degenerate (zero area)")));
            }
        }
        // Each directed edge once, and its reverse once.
        let mut edges: HashMap<(u32, u32), usize> = HashMap::with_capacity(3 * self.len());
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                let e = (tri[k], tri[(k + 1) % 3]);
                if let Some(other) = edges.insert(e, t) {
                    return Err(fail(format!(
                        "edge {}–{} is traversed in the same direction by triangles {other} and {t}: \
                         inconsistent winding or a non-manifold edge",
                        e.0, e.1
                    )));
                }
            }
        }
        for (&(a, b), &t) in &edges {
            if !edges.contains_key(&(b, a)) {
                return Err(fail(format!(
                    "edge {a}–{b} of triangle {t} has no neighbour: the mesh is open"
                )));
            }
        }
        let volume = self.signed_volume();
        if volume <= 0.0 {
            return Err(fail(format!(
                "the enclosed volume is {volume:.6} m³: the triangles are wound inward \
                 (normals must point out of the hull)"
            )));
        }
        let mut warnings = Vec::new();
        if !(0.5..=500.0).contains(&size) {
            warnings.push(format!(
                "the hull measures {:.3} × {:.3} × {:.3} m: is the unit metres?",
                extent.x, extent.y, extent.z
            ));
        }
        Ok(MeshReport {
            extent,
            volume,
            warnings,
        })
    }

    /// The mesh with every vertex mapped by `f` (for example scaled or moved).
    pub fn map(&self, f: impl Fn(DVec3) -> DVec3) -> Self {
        Self {
            vertices: self.vertices.iter().map(|&v| f(v)).collect(),
            triangles: self.triangles.clone(),
        }
    }
}
