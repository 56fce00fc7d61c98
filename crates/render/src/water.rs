//! The sea surface a camera sees: a grid around the camera, dense near it and sparse far
//! off, out to the horizon distance of eq. (31), its vertices where the physics' own
//! water surface puts them ([`WaterSurface`]: the same displacement fields the hulls
//! float on).
//!
//! The paper draws concentric square meshes of 256² points each, denser near the camera.
//! This grid is polar instead: rings at geometrically growing radii, over the bearings the
//! camera can see. Its spacing grows with the distance as the camera's pixels do (about
//! constant in the image), and one grid has no seams between levels of detail to stitch.
//!
//! The Earth's curvature drops the surface by r²/2R at range r: with it the water's edge,
//! d_H = √(2Rh) (eq. 31, 3570·√h for R = 6 371 km), is where the line of sight grazes the
//! sea, and the horizon appears √(2h/R) below the level line, as it does at sea (a flat
//! plane out to d_H would put it at h/d_H, half as far).

use aeolus_ocean::{SurfaceSample, WaterSurface};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::DVec3;

/// Mean radius of the Earth, m: eq. (31)'s 3570 is √(2R) in m^½.
pub const EARTH_RADIUS: f64 = 6.371e6;

/// Eq. (31): the horizon distance d_H = √(2R·h) ≈ 3570·√h, m, of an eye `height` m above
/// the sea.
pub fn horizon_distance(height: f64) -> f64 {
    (2.0 * EARTH_RADIUS * height.max(0.0)).sqrt()
}

/// How far below the level line the horizon appears from `height` m, rad: √(2h/R) (the
/// dip of the horizon, to first order in h/R).
pub fn horizon_dip(height: f64) -> f64 {
    (2.0 * height.max(0.0) / EARTH_RADIUS).sqrt()
}

/// The drop of the sea surface below the camera's tangent plane at horizontal range `r`
/// m: r²/2R.
pub fn curvature_drop(r: f64) -> f64 {
    r * r / (2.0 * EARTH_RADIUS)
}

/// How the grid is laid out. Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterGrid {
    /// Rings from the nearest to the farthest. Default 256, the paper's points a side.
    pub rings: usize,
    /// Bearings across the field of view and its margins. Default 320.
    pub bearings: usize,
    /// Margin beyond each side of the horizontal field of view, degrees: the waves' slopes
    /// and a rolling camera see a little more. Default 8.
    pub margin_deg: f64,
    /// Length over which the far sea's normals are smoothed, m: where the grid's spacing
    /// grows past it, the slope is faded toward level (the grid cannot resolve the waves
    /// there, and their unfiltered normals would flicker). Default 4.
    pub filter_length: f64,
}

impl Default for WaterGrid {
    fn default() -> Self {
        Self {
            rings: 256,
            bearings: 320,
            margin_deg: 8.0,
            filter_length: 4.0,
        }
    }
}

/// One vertex of the sea surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaterVertex {
    /// Position, world frame, m (the curvature drop included).
    pub position: DVec3,
    /// Upward unit normal, world frame, smoothed at range (see [`WaterGrid::filter_length`]).
    pub normal: DVec3,
    /// The Jacobian of the horizontal displacement there (< 1 under sharp crests, < 0
    /// where the surface folds: foam).
    pub jacobian: f64,
}

/// The surface of one frame: vertices and triangles.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WaterMesh {
    /// Ring-major: vertex `ring · bearings + bearing`.
    pub vertices: Vec<WaterVertex>,
    /// Triangles, indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl WaterGrid {
    /// The sea `surface` as the camera `spec` at `pose` sees it, around the still-water
    /// `level` (m) the surface's elevations are measured from.
    pub fn mesh(
        &self,
        spec: &CameraSpec,
        pose: &CameraPose,
        surface: &dyn WaterSurface,
        level: f64,
    ) -> WaterMesh {
        let (rings, bearings) = (self.rings.max(2), self.bearings.max(2));
        let height = (pose.position.z - level).max(0.1);
        let far = horizon_distance(height);
        // The nearest water in view: where the image's bottom edge meets the sea, halved
        // for the waves and the margin (the whole disc under a camera tilted to see it).
        let f = spec.focal_px();
        let half_v = (0.5 * spec.height as f64 / f).atan();
        let lowest = half_v + pose.tilt;
        let near = if lowest < 0.5 * std::f64::consts::PI {
            (0.5 * height / lowest.tan()).clamp(0.2, 0.5 * far)
        } else {
            0.2
        };
        // The bearings in view: those of the image's corners, wider at the bottom of a
        // tilted image (up to straight sideways when it looks down past its half-field).
        let (x, y) = (0.5 * spec.width as f64 / f, 0.5 * spec.height as f64 / f);
        let (st, ct) = pose.tilt.sin_cos();
        let widest = [-y, y]
            .iter()
            .map(|&down| {
                let ahead = ct - down * st;
                if ahead > 1e-6 {
                    (x / ahead).atan()
                } else {
                    std::f64::consts::FRAC_PI_2
                }
            })
            .fold(0.0, f64::max);
        let half_h = (widest + self.margin_deg.to_radians()).min(std::f64::consts::PI);
        let ratio = (far / near).powf(1.0 / (rings - 1) as f64);
        let step = 2.0 * half_h / (bearings - 1) as f64;
        let mut points = Vec::with_capacity(rings * bearings);
        let mut radii = Vec::with_capacity(rings);
        for i in 0..rings {
            let r = near * ratio.powi(i as i32);
            radii.push(r);
            for j in 0..bearings {
                let a = pose.heading - half_h + step * j as f64;
                points.push([pose.position.x + r * a.cos(), pose.position.y + r * a.sin()]);
            }
        }
        let mut samples: Vec<SurfaceSample> = Vec::new();
        surface.samples(&points, &mut samples);
        let vertices = points
            .iter()
            .zip(&samples)
            .enumerate()
            .map(|(k, (p, s))| {
                let r = radii[k / bearings];
                // The grid's spacing there: the larger of the ring step and the bearing step.
                let spacing = r * (ratio - 1.0).max(step);
                let keep = 1.0 / (1.0 + (spacing / self.filter_length).powi(2));
                let n = DVec3::from(s.normal);
                let normal = DVec3::new(n.x * keep, n.y * keep, n.z).normalize();
                WaterVertex {
                    position: DVec3::new(p[0], p[1], level + s.elevation - curvature_drop(r)),
                    normal,
                    jacobian: s.jacobian,
                }
            })
            .collect();
        let mut triangles = Vec::with_capacity(2 * (rings - 1) * (bearings - 1));
        for i in 0..rings - 1 {
            for j in 0..bearings - 1 {
                let a = (i * bearings + j) as u32;
                let b = a + 1;
                let c = a + bearings as u32;
                let d = c + 1;
                triangles.push([a, b, d]);
                triangles.push([a, d, c]);
            }
        }
        WaterMesh {
            vertices,
            triangles,
        }
    }
}
