//! Parametric hulls, so the project needs no downloaded models: a planing V-hull
//! motorboat, a displacement hull (Wigley-type, from workboats to cargo ships) and a box
//! barge for validation, each lofted through cross-sections at a chosen resolution.
//!
//! Body frame: x forward, y to port, z up; origin on the keel line at midships (z = 0 is the
//! lowest point of the midship section, so drafts and KG are heights above the keel).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{HullError, HullMesh};

/// Resolution of a lofted hull.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Resolution {
    /// Cross-sections from stern to bow (≥ 2).
    pub stations: usize,
    /// Points around each cross-section (≥ 4, even).
    pub section_points: usize,
}

impl Resolution {
    /// Triangles of the lofted mesh: two per quad between sections, plus the two end fans.
    pub fn triangles(&self) -> usize {
        2 * (self.stations - 1) * self.section_points + 2 * self.section_points
    }

    /// About `target` triangles, with sections twice as finely divided as the hull's length
    /// (suits hulls 3-4 times longer than wide).
    pub fn about(target: usize) -> Self {
        let p = (((target as f64) / 2.0).sqrt() * 1.0).round().max(4.0) as usize;
        let p = p + p % 2;
        let s = (target / (2 * p)).max(2);
        Self {
            stations: s,
            section_points: p,
        }
    }
}

/// The kinds of generated hull.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HullShape {
    /// A rectangular box L × B × H.
    Box {
        /// Length, m.
        length: f64,
        /// Beam, m.
        beam: f64,
        /// Depth, m.
        depth: f64,
    },
    /// A planing V-hull: constant deadrise aft, a hard chine, a fine raised bow.
    PlaningV {
        /// Length overall, m.
        length: f64,
        /// Beam at the gunwale, m.
        beam: f64,
        /// Depth from keel to gunwale, m.
        depth: f64,
        /// Deadrise angle of the bottom at the transom, degrees.
        deadrise_deg: f64,
    },
    /// A displacement hull: Wigley's parabolic form y = B/2·(1 − ξ²)(1 − ζ²) below the design
    /// waterline (ξ = 2x/L, ζ = (T − z)/T), wall-sided above it up to the deck. Its
    /// underwater volume at the design draft is 4/9·L·B·T.
    Wigley {
        /// Length, m.
        length: f64,
        /// Beam at the waterline, m.
        beam: f64,
        /// Design draft T, m.
        draft: f64,
        /// Depth from keel to deck, m (> draft).
        depth: f64,
    },
}

impl HullShape {
    fn check(&self) -> Result<(), HullError> {
        let dims: Vec<(&str, f64)> = match *self {
            Self::Box {
                length,
                beam,
                depth,
            } => vec![("length", length), ("beam", beam), ("depth", depth)],
            Self::PlaningV {
                length,
                beam,
                depth,
                deadrise_deg,
            } => vec![
                ("length", length),
                ("beam", beam),
                ("depth", depth),
                ("deadrise_deg", deadrise_deg),
            ],
            Self::Wigley {
                length,
                beam,
                draft,
                depth,
            } => vec![
                ("length", length),
                ("beam", beam),
                ("draft", draft),
                ("depth", depth - draft),
            ],
        };
        for (field, v) in dims {
            let max = if field == "deadrise_deg" { 60.0 } else { 1e4 };
            if !(v.is_finite() && v > 0.0 && v < max) {
                return Err(HullError::invalid(
                    field,
                    v,
                    format!("a finite value in (0, {max}) (depth > draft)"),
                ));
            }
        }
        Ok(())
    }

    /// Half-breadth profile of one cross-section at x (m), as a closed polygon in (y, z)
    /// with `p` points, counterclockwise seen from ahead (+x looking aft).
    fn section(&self, x: f64, p: usize) -> Vec<(f64, f64)> {
        // The starboard half (y ≤ 0) from the keel up to the deck centre, as a polyline;
        // the section is that polyline and its mirror.
        let half: Vec<(f64, f64)> = match *self {
            Self::Box { beam, depth, .. } => vec![
                (0.0, 0.0),
                (-beam / 2.0, 0.0),
                (-beam / 2.0, depth),
                (0.0, depth),
            ],
            Self::PlaningV {
                length,
                beam,
                depth,
                deadrise_deg,
            } => {
                let xi = (x / length + 0.5).clamp(0.0, 1.0); // 0 at the transom, 1 at the bow
                let fore = ((xi - 0.45) / 0.55).max(0.0);
                // Beam narrows over the fore 55 % to a 3 % stem; the keel rises there.
                let width = beam / 2.0 * (1.0 - fore * fore).max(0.0).sqrt().max(0.03);
                let keel = 0.55 * depth * fore.powi(2);
                let deadrise = (deadrise_deg + 25.0 * fore).to_radians();
                let chine_y = 0.88 * width;
                let chine_z = (keel + chine_y * deadrise.tan()).min(0.8 * depth);
                vec![
                    (0.0, keel),
                    (-chine_y, chine_z),
                    (-width, depth),
                    (0.0, depth),
                ]
            }
            Self::Wigley {
                length,
                beam,
                draft,
                depth,
            } => {
                let xi = 2.0 * x / length;
                let along = (1.0 - xi * xi).max(0.02);
                let mut pts = Vec::new();
                let n = 5;
                for i in 0..=n {
                    // ζ from 1 (keel) to 0 (waterline): z = T(1 − ζ).
                    let zeta = 1.0 - i as f64 / n as f64;
                    let y = beam / 2.0 * along * (1.0 - zeta * zeta).max(0.02);
                    pts.push((-y, draft * (1.0 - zeta)));
                }
                pts[0].0 = 0.0;
                pts.push((-beam / 2.0 * along, depth));
                pts.push((0.0, depth));
                pts
            }
        };
        // Resample the starboard polyline (keel → deck centre) at p/2 + 1 points by arc
        // length, then mirror it to port, going back down from the deck to the keel.
        let half_points = resample(&half, p / 2 + 1);
        let mut ring: Vec<(f64, f64)> = half_points.clone();
        for &(y, z) in half_points[1..half_points.len() - 1].iter().rev() {
            ring.push((-y, z));
        }
        ring
    }

    /// Length of the hull, m.
    pub fn length(&self) -> f64 {
        match *self {
            Self::Box { length, .. }
            | Self::PlaningV { length, .. }
            | Self::Wigley { length, .. } => length,
        }
    }

    /// The closed, outward-wound mesh of this hull at resolution `res`.
    pub fn mesh(&self, res: Resolution) -> Result<HullMesh, HullError> {
        self.check()?;
        let min_points = match self {
            Self::Box { .. } | Self::PlaningV { .. } => 6,
            Self::Wigley { .. } => 14,
        };
        if res.stations < 2 || res.section_points < min_points || res.section_points % 2 == 1 {
            return Err(HullError::invalid(
                "resolution",
                format!("{res:?}"),
                format!("at least 2 stations and an even number ≥ {min_points} of section points"),
            ));
        }
        let l = self.length();
        let p = res.section_points;
        let mut vertices = Vec::new();
        for s in 0..res.stations {
            let x = -l / 2.0 + l * s as f64 / (res.stations - 1) as f64;
            vertices.extend(
                self.section(x, p)
                    .into_iter()
                    .map(|(y, z)| DVec3::new(x, y, z)),
            );
        }
        let ring = |s: usize, k: usize| (s * p + k % p) as u32;
        let mut triangles = Vec::new();
        for s in 0..res.stations - 1 {
            for k in 0..p {
                let (a, b) = (ring(s, k), ring(s, k + 1));
                let (c, d) = (ring(s + 1, k + 1), ring(s + 1, k));
                // Split each quad along mirrored diagonals on the two sides of the centre
                // plane, so that the mesh, and every force on it, is port-starboard symmetric.
                if k < p / 2 {
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                } else {
                    triangles.push([a, b, d]);
                    triangles.push([b, c, d]);
                }
            }
        }
        // End caps: a fan around each end section's centroid.
        for (s, reverse) in [(0, true), (res.stations - 1, false)] {
            let centre = (0..p).map(|k| vertices[ring(s, k) as usize]).sum::<DVec3>() / p as f64;
            let c = vertices.len() as u32;
            vertices.push(centre);
            for k in 0..p {
                let (a, b) = (ring(s, k), ring(s, k + 1));
                triangles.push(if reverse { [c, b, a] } else { [c, a, b] });
            }
        }
        let mut mesh = HullMesh {
            vertices,
            triangles,
        };
        if mesh.signed_volume() < 0.0 {
            for t in &mut mesh.triangles {
                t.swap(1, 2);
            }
        }
        mesh.validate(None)?;
        Ok(mesh)
    }
}

/// `n` points along a polyline, keeping its corners: each segment gets a share of the
/// n − 1 intervals in proportion to its length (at least one), evenly spaced within it.
/// Needs n − 1 ≥ the number of segments.
fn resample(poly: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    let seg: Vec<f64> = poly
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .collect();
    let total: f64 = seg.iter().sum();
    let intervals = n - 1;
    let mut share: Vec<usize> = seg
        .iter()
        .map(|&len| ((intervals as f64 * len / total).round() as usize).max(1))
        .collect();
    // Fix the rounding on the longest segments (or the shortest with spare intervals).
    while share.iter().sum::<usize>() > intervals {
        let j = (0..seg.len())
            .filter(|&j| share[j] > 1)
            .max_by(|&a, &b| {
                (seg[a] / share[a] as f64)
                    .total_cmp(&(seg[b] / share[b] as f64))
                    .reverse()
            })
            .expect("n − 1 ≥ segments");
        share[j] -= 1;
    }
    while share.iter().sum::<usize>() < intervals {
        let j = (0..seg.len())
            .max_by(|&a, &b| (seg[a] / share[a] as f64).total_cmp(&(seg[b] / share[b] as f64)))
            .expect("non-empty");
        share[j] += 1;
    }
    let mut out = vec![poly[0]];
    for (j, &k) in share.iter().enumerate() {
        let (a, b) = (poly[j], poly[j + 1]);
        for i in 1..=k {
            let t = i as f64 / k as f64;
            out.push((a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t));
        }
    }
    out
}
