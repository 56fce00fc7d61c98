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
    /// Grid cells per metre, to turn per-cell differences into per-metre derivatives.
    scale: f32,
}

impl Stencil {
    #[inline(always)]
    fn new(cascade: &CascadeField, x: f64, y: f64) -> Self {
        let n = cascade.n;
        let mask = n - 1;
        let (u, v) = (x * cascade.cells_per_metre, y * cascade.cells_per_metre);
        let (fu, fv) = (floor_i64(u), floor_i64(v));
        // Two's-complement wrap of a negative index is correct under a power-of-two mask.
        let ix = (fu as usize) & mask;
        let iy = (fv as usize) & mask;
        let ix1 = (ix + 1) & mask;
        let iy1 = (iy + 1) & mask;
        Self {
            corners: [ix * n + iy, ix1 * n + iy, ix * n + iy1, ix1 * n + iy1],
            tx: (u - fu as f64) as f32,
            ty: (v - fv as f64) as f32,
            scale: cascade.cells_per_metre as f32,
        }
    }

    #[inline(always)]
    fn sample(&self, buffer: &[Complex32]) -> Complex32 {
        let [a, b, c, d] = self.corners.map(|i| buffer[i]);
        let bottom = a + (b - a) * self.tx;
        let top = c + (d - c) * self.tx;
        bottom + (top - bottom) * self.ty
    }

    /// The bilinear value and its exact derivatives along x and y (per metre).
    #[inline(always)]
    fn sample_with_gradient(&self, buffer: &[Complex32]) -> [Complex32; 3] {
        let [a, b, c, d] = self.corners.map(|i| buffer[i]);
        let bottom = a + (b - a) * self.tx;
        let top = c + (d - c) * self.tx;
        let value = bottom + (top - bottom) * self.ty;
        let ddx = ((b - a) + ((d - c) - (b - a)) * self.ty) * self.scale;
        let ddy = (top - bottom) * self.scale;
        [value, ddx, ddy]
    }
}

/// ⌊x⌋ by truncation and a correction: `f64::floor` is a libm call on baseline x86-64
/// (no SSE4.1), which would dominate a query.
#[inline]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    t - i64::from((t as f64) > x)
}

/// Most Newton steps the displacement inversion takes.
///
/// Newton's method on x0 + λ·D(x0) = p, with the exact Jacobian I + λ·∇D of the bilinearly
/// interpolated displacement, converges quadratically wherever the surface does not fold
/// (J > 0): two or three steps reach [`INVERSION_TOLERANCE`] on any sea that does not break.
pub const MAX_INVERSION_ITERATIONS: usize = 8;

/// Step below which the displacement inversion stops, m. The horizontal error it leaves is
/// second order in this step; the elevation error, that times the slope.
pub const INVERSION_TOLERANCE: f64 = 1e-4;

/// The surface geometry summed over cascades at one undisplaced point x0.
#[derive(Clone, Copy, Debug, Default)]
struct Local {
    /// ∂(λD_x)/∂x, ∂(λD_y)/∂y, ∂(λD_x)/∂y (spectral).
    dxx: f64,
    dyy: f64,
    dxy: f64,
    /// h, m, and ∂h/∂x, ∂h/∂y (spectral).
    h: f64,
    hx: f64,
    hy: f64,
}

impl Local {
    /// Jacobian of x0 ↦ x0 + λ·D(x0): the vertical component of the normal.
    fn jacobian(&self) -> f64 {
        (1.0 + self.dxx) * (1.0 + self.dyy) - self.dxy * self.dxy
    }
}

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

    /// Displacement and its bilinear Jacobian at x0: (D, [[∂Dx/∂x, ∂Dx/∂y], [∂Dy/∂x, ∂Dy/∂y]]).
    #[inline]
    fn displacement_and_jacobian(&self, x0: f64, y0: f64) -> ([f64; 2], [[f64; 2]; 2]) {
        let (mut d, mut j) = ([0.0f64; 2], [[0.0f64; 2]; 2]);
        for c in &self.cascades {
            let [v, dx, dy] =
                Stencil::new(c, x0, y0).sample_with_gradient(c.pair(FieldPair::Displacement));
            d[0] += v.re as f64;
            d[1] += v.im as f64;
            j[0][0] += dx.re as f64;
            j[0][1] += dy.re as f64;
            j[1][0] += dx.im as f64;
            j[1][1] += dy.im as f64;
        }
        (d, j)
    }

    /// Height, slopes and displacement derivatives at x0 — one stencil per cascade.
    #[inline]
    fn local_at(&self, x0: f64, y0: f64, full: bool) -> Local {
        let mut l = Local::default();
        for c in &self.cascades {
            let st = Stencil::new(c, x0, y0);
            let hs = st.sample(c.pair(FieldPair::HeightShear));
            l.h += hs.re as f64;
            if full {
                let stretch = st.sample(c.pair(FieldPair::Stretch));
                let slope = st.sample(c.pair(FieldPair::Slope));
                l.dxy += hs.im as f64;
                l.dxx += stretch.re as f64;
                l.dyy += stretch.im as f64;
                l.hx += slope.re as f64;
                l.hy += slope.im as f64;
            }
        }
        l
    }

    /// The undisplaced point x0 whose displaced position x0 + λ·D(x0) is the world point
    /// (x, y), by Newton's method (see [`MAX_INVERSION_ITERATIONS`]).
    pub fn lagrangian_origin(&self, x: f64, y: f64) -> [f64; 2] {
        let mut x0 = [x, y];
        for _ in 0..MAX_INVERSION_ITERATIONS {
            let (d, j) = self.displacement_and_jacobian(x0[0], x0[1]);
            // Residual r = x0 + D − p; solve (I + ∇D)·Δ = −r.
            let r = [x0[0] + d[0] - x, x0[1] + d[1] - y];
            let (a, b, c, e) = (1.0 + j[0][0], j[0][1], j[1][0], 1.0 + j[1][1]);
            let det = a * e - b * c;
            let step = if det > 0.05 {
                [-(e * r[0] - b * r[1]) / det, -(a * r[1] - c * r[0]) / det]
            } else {
                // Folded or nearly folded surface: fall back to the fixed-point step.
                [-r[0], -r[1]]
            };
            x0 = [x0[0] + step[0], x0[1] + step[1]];
            if step[0] * step[0] + step[1] * step[1] < INVERSION_TOLERANCE * INVERSION_TOLERANCE {
                break;
            }
        }
        x0
    }
}

impl WaterSurface for OceanField {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.sample_at_origin(self.lagrangian_origin(x, y))
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        let x0 = self.lagrangian_origin(x, y);
        self.local_at(x0[0], x0[1], false).h
    }
}

impl OceanField {
    /// The surface sample above the undisplaced point x0.
    fn sample_at_origin(&self, x0: [f64; 2]) -> SurfaceSample {
        let l = self.local_at(x0[0], x0[1], true);
        let mut velocity = [0.0f64; 3];
        if self.has_velocity {
            for c in &self.cascades {
                let st = Stencil::new(c, x0[0], x0[1]);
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
        let jacobian = l.jacobian();
        let normal = [
            l.dxy * l.hy - l.hx * (1.0 + l.dyy),
            l.dxy * l.hx - l.hy * (1.0 + l.dxx),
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
            elevation: l.h,
            normal,
            velocity,
            jacobian,
        }
    }
}
