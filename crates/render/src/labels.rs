//! The box of a hull in an image: the projection of its triangles, clipped where they
//! pass behind the camera and, optionally, under the still water.

use aeolus_sensors::{CameraPose, CameraSpec};
use glam::{DVec2, DVec3};
use serde::{Deserialize, Serialize};

/// Distance in front of the optical centre at which the hull is clipped, m: geometry
/// nearer than this (or behind the camera) is out of the picture.
pub const NEAR_PLANE: f64 = 0.05;

/// A vessel's box in the image, pixels (u right, v down from the top-left corner).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImageBox {
    /// Top-left corner (u_min, v_min).
    pub min: DVec2,
    /// Bottom-right corner (u_max, v_max).
    pub max: DVec2,
    /// Part of the hull lies outside the image (beyond its edges, or behind the camera):
    /// the box is the part in view (KITTI's and COCO datasets' truncation).
    pub truncated: bool,
}

impl ImageBox {
    /// Width and height, pixels.
    pub fn size(&self) -> DVec2 {
        self.max - self.min
    }
}

/// Most corners a triangle keeps after two clipping planes.
const MAX_CORNERS: usize = 5;

/// The box of the hull `triangles` over `vertices` (world frame, m) in the image of the
/// camera `spec` at `pose`: every part in front of the camera's [`NEAR_PLANE`] and, with
/// `water_level` (m), above that still-water level (what is under the water is hidden
/// from a camera above it), projected and bounded, then clipped to the image. `None`
/// when nothing of the hull is in the image.
///
/// Triangles are clipped, not their vertices projected: a hull reaching behind the
/// camera still has the box of its part in front (whose projection runs to the image
/// edge), where dropping the vertices behind would cut it short.
pub fn hull_box(
    spec: &CameraSpec,
    pose: &CameraPose,
    vertices: &[DVec3],
    triangles: &[[u32; 3]],
    water_level: Option<f64>,
) -> Option<ImageBox> {
    let (w, h) = (spec.width as f64, spec.height as f64);
    let f = spec.focal_px();
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    let mut clipped = false;
    for tri in triangles {
        let mut poly = [DVec3::ZERO; MAX_CORNERS];
        let mut n = 3;
        for (slot, &i) in poly.iter_mut().zip(tri) {
            *slot = vertices[i as usize];
        }
        if let Some(level) = water_level {
            n = clip(&mut poly, n, |p| p.z - level);
        }
        // In the camera frame (right, down, forward) from here.
        for p in &mut poly[..n] {
            *p = pose.camera_coordinates(*p);
        }
        clipped |= poly[..n].iter().any(|p| p.z < NEAR_PLANE);
        let kept = clip(&mut poly, n, |p| p.z - NEAR_PLANE);
        for p in &poly[..kept] {
            let px = DVec2::new(0.5 * w + f * p.x / p.z, 0.5 * h + f * p.y / p.z);
            lo = lo.min(px);
            hi = hi.max(px);
        }
    }
    if !(lo.x <= hi.x && lo.y <= hi.y) {
        return None;
    }
    let image = DVec2::new(w, h);
    let (min, max) = (lo.max(DVec2::ZERO), hi.min(image));
    if min.x >= max.x || min.y >= max.y {
        return None;
    }
    Some(ImageBox {
        min,
        max,
        truncated: clipped || lo.x < 0.0 || lo.y < 0.0 || hi.x > w || hi.y > h,
    })
}

/// Clips the convex polygon `poly[..n]` to the half-space `side(p) ≥ 0` in place
/// (Sutherland–Hodgman for one plane); returns the corners kept.
fn clip(poly: &mut [DVec3; MAX_CORNERS], n: usize, side: impl Fn(DVec3) -> f64) -> usize {
    let mut out = [DVec3::ZERO; MAX_CORNERS];
    let mut k = 0;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (sa, sb) = (side(a), side(b));
        if sa >= 0.0 {
            out[k] = a;
            k += 1;
        }
        if (sa >= 0.0) != (sb >= 0.0) {
            out[k] = a + (b - a) * (sa / (sa - sb));
            k += 1;
        }
    }
    *poly = out;
    k
}
