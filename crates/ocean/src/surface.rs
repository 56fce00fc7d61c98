//! What physics asks of the sea: elevation, normal and water velocity at world points.

use rustfft::num_complex::Complex32;

use crate::{CascadeField, FieldPair, OceanField};

/// The water surface at one horizontal world point.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfaceSample {
    /// Surface elevation z above the still-water level, m.
    pub elevation: f64,
    /// Upward unit normal of the surface (world frame).
    pub normal: [f64; 3],
    /// Velocity of the water particle at the surface (world frame), m/s.
    pub velocity: [f64; 3],
    /// Jacobian of the horizontal displacement at the point: 1 on a flat or height-field sea,
    /// < 1 under sharpened crests, < 0 where the surface folds (whitecaps).
    pub jacobian: f64,
}

/// A queryable water surface, in the world frame (x east, y north, z up).
///
/// One required method, [`WaterSurface::sample`]; the others have default implementations
/// that implementors override when they can do better (elevation alone is cheaper than a
/// full sample).
pub trait WaterSurface {
    /// Everything about the surface above the world point (x, y), m.
    fn sample(&self, x: f64, y: f64) -> SurfaceSample;

    /// Elevation of the surface above the world point (x, y), m.
    fn elevation(&self, x: f64, y: f64) -> f64 {
        self.sample(x, y).elevation
    }

    /// Elevations at many points; `out` is cleared and receives one value per point.
    fn elevations(&self, points: &[[f64; 2]], out: &mut Vec<f64>) {
        out.clear();
        out.extend(points.iter().map(|p| self.elevation(p[0], p[1])));
    }

    /// Samples at many points; `out` is cleared and receives one sample per point.
    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        out.clear();
        out.extend(points.iter().map(|p| self.sample(p[0], p[1])));
    }
}

/// Flat, still or uniformly flowing water at a fixed level: for calm-water tests and
/// hydrostatics.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct FlatWater {
    /// Elevation of the surface, m. Default 0.
    pub level: f64,
    /// Uniform water velocity (a current), m/s. Default zero.
    pub velocity: [f64; 3],
}

impl WaterSurface for FlatWater {
    fn sample(&self, _x: f64, _y: f64) -> SurfaceSample {
        SurfaceSample {
            elevation: self.level,
            normal: [0.0, 0.0, 1.0],
            velocity: self.velocity,
            jacobian: 1.0,
        }
    }

    fn elevation(&self, _x: f64, _y: f64) -> f64 {
        self.level
    }
}

/// Bilinear interpolation weights on a periodic grid: the four corner indices (x-major) and
/// the fractional offsets.
#[derive(Clone, Copy, Debug)]
struct Stencil {
    corners: [usize; 4],
    tx: f32,
    ty: f32,
}

impl Stencil {
    #[inline]
    fn new(cascade: &CascadeField, x: f64, y: f64) -> Self {
        let n = cascade.n;
        let mask = n - 1;
        let scale = n as f64 / cascade.patch_size;
        let (u, v) = (x * scale, y * scale);
        let (fu, fv) = (u.floor(), v.floor());
        // Two's-complement wrap of a negative index is correct under a power-of-two mask.
        let ix = (fu as i64 as usize) & mask;
        let iy = (fv as i64 as usize) & mask;
        let ix1 = (ix + 1) & mask;
        let iy1 = (iy + 1) & mask;
        Self {
            corners: [ix * n + iy, ix1 * n + iy, ix * n + iy1, ix1 * n + iy1],
            tx: (u - fu) as f32,
            ty: (v - fv) as f32,
        }
    }

    #[inline]
    fn sample(&self, buffer: &[Complex32]) -> Complex32 {
        let [a, b, c, d] = self.corners.map(|i| buffer[i]);
        let bottom = a + (b - a) * self.tx;
        let top = c + (d - c) * self.tx;
        bottom + (top - bottom) * self.ty
    }
}

/// Fixed-point iterations that invert the horizontal displacement.
///
/// x0 ← p − D(x0) contracts with factor |λ·∇D| < 1 wherever the surface does not fold; the
/// loop stops once a step moves x0 by less than 0.1 mm, or after this many steps.
pub const MAX_INVERSION_ITERATIONS: usize = 8;

impl OceanField {
    /// Total horizontal displacement λ·D at the undisplaced (Lagrangian) point x0, m.
    pub fn displacement_at(&self, x0: f64, y0: f64) -> [f64; 2] {
        let mut d = [0.0f64; 2];
        for c in &self.cascades {
            let s = Stencil::new(c, x0, y0).sample(c.pair(FieldPair::Displacement));
            d[0] += s.re as f64;
            d[1] += s.im as f64;
        }
        d
    }

    /// The undisplaced point x0 whose displaced position x0 + λ·D(x0) is the world point
    /// (x, y).
    pub fn lagrangian_origin(&self, x: f64, y: f64) -> [f64; 2] {
        let mut x0 = [x, y];
        for _ in 0..MAX_INVERSION_ITERATIONS {
            let d = self.displacement_at(x0[0], x0[1]);
            let next = [x - d[0], y - d[1]];
            let step = (next[0] - x0[0]).powi(2) + (next[1] - x0[1]).powi(2);
            x0 = next;
            if step < 1e-8 {
                break;
            }
        }
        x0
    }

    fn height_at(&self, x0: f64, y0: f64) -> f64 {
        self.cascades
            .iter()
            .map(|c| {
                Stencil::new(c, x0, y0)
                    .sample(c.pair(FieldPair::HeightShear))
                    .re as f64
            })
            .sum()
    }
}

impl WaterSurface for OceanField {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        let [x0, y0] = self.lagrangian_origin(x, y);
        let (mut h, mut shear, mut hx, mut hy, mut dxx, mut dyy) =
            (0.0f64, 0.0, 0.0, 0.0, 0.0, 0.0);
        let mut velocity = [0.0f64; 3];
        for c in &self.cascades {
            let st = Stencil::new(c, x0, y0);
            let hs = st.sample(c.pair(FieldPair::HeightShear));
            let slope = st.sample(c.pair(FieldPair::Slope));
            let stretch = st.sample(c.pair(FieldPair::Stretch));
            h += hs.re as f64;
            shear += hs.im as f64;
            hx += slope.re as f64;
            hy += slope.im as f64;
            dxx += stretch.re as f64;
            dyy += stretch.im as f64;
            if self.has_velocity {
                let vxy = st.sample(c.pair(FieldPair::VelocityXy));
                let vz = st.sample(c.pair(FieldPair::VelocityZ));
                velocity[0] += vxy.re as f64;
                velocity[1] += vxy.im as f64;
                velocity[2] += vz.re as f64;
            }
        }
        // The surface is P(x0) = (x0 + λD(x0), h(x0)); its normal is ∂P/∂x0 × ∂P/∂y0 with
        // tangents (1 + D_xx, D_xy, h_x) and (D_xy, 1 + D_yy, h_y). The vertical component
        // of that product is the Jacobian.
        let jacobian = (1.0 + dxx) * (1.0 + dyy) - shear * shear;
        let normal = [
            shear * hy - hx * (1.0 + dyy),
            shear * hx - hy * (1.0 + dxx),
            jacobian,
        ];
        let len = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
        // A folded surface (J ≤ 0) still gets an upward normal: its orientation, not its sign.
        let sign = if normal[2] < 0.0 { -1.0 } else { 1.0 };
        let normal = if len > 0.0 {
            normal.map(|v| sign * v / len)
        } else {
            [0.0, 0.0, 1.0]
        };
        SurfaceSample {
            elevation: h,
            normal,
            velocity,
            jacobian,
        }
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        let [x0, y0] = self.lagrangian_origin(x, y);
        self.height_at(x0, y0)
    }
}
