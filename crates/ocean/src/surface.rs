//! What physics asks of the sea: elevation, normal and water velocity at world points.

use rustfft::num_complex::Complex32;

use crate::field::{
    LANE_DISPLACEMENT, LANE_HEIGHT, LANE_SHEAR, LANE_SLOPE, LANE_STRETCH, LANE_VELOCITY,
};
use crate::{CascadeField, FieldPair, OceanField, QueryNode};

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
        let [i, j, k, l] = self.corners;
        let (a, b, c, d) = (buffer[i], buffer[j], buffer[k], buffer[l]);
        let bottom = a + (b - a) * self.tx;
        let top = c + (d - c) * self.tx;
        bottom + (top - bottom) * self.ty
    }

    /// Adds the bilinear value of every lane of `nodes` to `value`, and its exact
    /// derivatives along x and y (per metre) to `ddx` and `ddy`.
    #[inline(always)]
    fn accumulate(&self, nodes: &[QueryNode], value: &mut Lanes, ddx: &mut Lanes, ddy: &mut Lanes) {
        // Indexed, not `array::map`, whose closure was left out of line.
        let [i, j, k, l] = self.corners;
        let (a, b, c, d) = (&nodes[i].0, &nodes[j].0, &nodes[k].0, &nodes[l].0);
        let (tx, ty, s) = (self.tx, self.ty, self.scale);
        for k in 0..LANES {
            let bottom = a[k] + (b[k] - a[k]) * tx;
            let top = c[k] + (d[k] - c[k]) * tx;
            value[k] += bottom + (top - bottom) * ty;
            ddx[k] += ((b[k] - a[k]) + ((d[k] - c[k]) - (b[k] - a[k])) * ty) * s;
            ddy[k] += (top - bottom) * s;
        }
    }
}

/// Number of lanes of a [`QueryNode`].
const LANES: usize = 12;
type Lanes = [f32; LANES];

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

/// Step below which the displacement inversion stops, m. The fields are then moved by
/// this last step to first order, so the error left is second order in it (below 1e-6 m
/// on the default sea).
pub const INVERSION_TOLERANCE: f64 = 1e-3;

/// Every field summed over the cascades at one undisplaced point x0 (lanes of
/// [`QueryNode`]), with its derivatives along x0 and y0.
#[derive(Clone, Copy, Debug)]
struct Local {
    value: Lanes,
    ddx: Lanes,
    ddy: Lanes,
}

impl OceanField {
    /// Every field and its gradient at the undisplaced point x0: one stencil per cascade.
    #[inline]
    fn local_at(&self, x0: f64, y0: f64) -> Local {
        let mut l = Local {
            value: [0.0; LANES],
            ddx: [0.0; LANES],
            ddy: [0.0; LANES],
        };
        for c in &self.cascades {
            Stencil::new(c, x0, y0).accumulate(&c.nodes, &mut l.value, &mut l.ddx, &mut l.ddy);
        }
        l
    }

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
    /// (x, y), by Newton's method (see [`MAX_INVERSION_ITERATIONS`]).
    pub fn lagrangian_origin(&self, x: f64, y: f64) -> [f64; 2] {
        self.invert(x, y).0
    }

    /// The Lagrangian origin x0 of (x, y) and every field there. Each Newton step reads all
    /// the fields (they share the corners' cache lines), so the fields at the converged x0
    /// come from the last iterate's values and gradients, moved by the last step (below
    /// [`INVERSION_TOLERANCE`]) to first order: no further read.
    fn invert(&self, x: f64, y: f64) -> ([f64; 2], Lanes) {
        self.invert_from(x, y, [x, y])
    }

    /// [`OceanField::invert`] from the first guess `x0`.
    fn invert_from(&self, x: f64, y: f64, mut x0: [f64; 2]) -> ([f64; 2], Lanes) {
        let (dx, dy) = (LANE_DISPLACEMENT, LANE_DISPLACEMENT + 1);
        for iteration in 0..MAX_INVERSION_ITERATIONS {
            let l = self.local_at(x0[0], x0[1]);
            let d = [l.value[dx] as f64, l.value[dy] as f64];
            // Residual r = x0 + D − p; solve (I + ∇D)·Δ = −r.
            let r = [x0[0] + d[0] - x, x0[1] + d[1] - y];
            let (a, b) = (1.0 + l.ddx[dx] as f64, l.ddy[dx] as f64);
            let (c, e) = (l.ddx[dy] as f64, 1.0 + l.ddy[dy] as f64);
            let det = a * e - b * c;
            let step = if det > 0.05 {
                [-(e * r[0] - b * r[1]) / det, -(a * r[1] - c * r[0]) / det]
            } else {
                // Folded or nearly folded surface: fall back to the fixed-point step.
                [-r[0], -r[1]]
            };
            x0 = [x0[0] + step[0], x0[1] + step[1]];
            let converged =
                step[0] * step[0] + step[1] * step[1] < INVERSION_TOLERANCE * INVERSION_TOLERANCE;
            if converged || iteration + 1 == MAX_INVERSION_ITERATIONS {
                let (sx, sy) = (step[0] as f32, step[1] as f32);
                let mut fields = l.value;
                for ((f, gx), gy) in fields.iter_mut().zip(&l.ddx).zip(&l.ddy) {
                    *f += gx * sx + gy * sy;
                }
                return (x0, fields);
            }
        }
        unreachable!("the last iteration returns")
    }
}

impl WaterSurface for OceanField {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.sample_ahead(x, y, 0.0)
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        self.samples_ahead(points, 0.0, out);
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        self.invert(x, y).1[LANE_HEIGHT] as f64
    }
}

impl OceanField {
    /// The surface sample above the world point (x, y), its elevation extrapolated `lead`
    /// seconds past the field's time (see [`OceanField::ahead`]).
    pub(crate) fn sample_ahead(&self, x: f64, y: f64, lead: f64) -> SurfaceSample {
        surface_sample(self.invert(x, y).1, lead)
    }

    /// [`OceanField::sample_ahead`] at many points. Each inversion starts from the previous
    /// point's displacement: the points of a hull come in mesh order, neighbours a fraction
    /// of a wavelength apart, so the guess is already close and Newton's method saves about
    /// one step. The result is the same to within [`INVERSION_TOLERANCE`] (to second order).
    pub(crate) fn samples_ahead(
        &self,
        points: &[[f64; 2]],
        lead: f64,
        out: &mut Vec<SurfaceSample>,
    ) {
        out.clear();
        out.reserve(points.len());
        let mut shift = [0.0f64; 2];
        for &[x, y] in points {
            let (x0, fields) = self.invert_from(x, y, [x + shift[0], y + shift[1]]);
            shift = [x0[0] - x, x0[1] - y];
            out.push(surface_sample(fields, lead));
        }
    }
}

/// The surface sample from every field at the Lagrangian origin, the elevation extrapolated
/// `lead` seconds ahead.
#[inline]
fn surface_sample(fields: Lanes, lead: f64) -> SurfaceSample {
    let mut f = [0.0f64; LANES];
    for (f, &v) in f.iter_mut().zip(&fields) {
        *f = f64::from(v);
    }
    let (h, dxy) = (f[LANE_HEIGHT], f[LANE_SHEAR]);
    let (hx, hy) = (f[LANE_SLOPE], f[LANE_SLOPE + 1]);
    let (dxx, dyy) = (f[LANE_STRETCH], f[LANE_STRETCH + 1]);
    let velocity = [f[LANE_VELOCITY], f[LANE_VELOCITY + 1], f[LANE_VELOCITY + 2]];
    // The surface is P(x0) = (x0 + λD(x0), h(x0)); its normal is ∂P/∂x0 × ∂P/∂y0 with
    // tangents (1 + D_xx, D_xy, h_x) and (D_xy, 1 + D_yy, h_y). The vertical component
    // of that product is the Jacobian.
    let jacobian = (1.0 + dxx) * (1.0 + dyy) - dxy * dxy;
    let normal = [
        dxy * hy - hx * (1.0 + dyy),
        dxy * hx - hy * (1.0 + dxx),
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
    // Each surface particle moves on at its velocity V for `lead` seconds:
    // P(x0, t + τ) = P(x0, t) + τ·V(x0). The particle that arrives over the query point
    // started at x0 + δ with (I + ∇D)·δ = −τ·v_h, so the elevation there is
    // h + τ·(v_z − ∇h·(I + ∇D)⁻¹·v_h) to first order in τ — the kinematic free-surface
    // condition ∂η/∂t = v_z − v_h·∇η in Lagrangian coordinates. Where the surface
    // nearly folds (J → 0) the inverse is unbounded; there the shift is v_h itself.
    let elevation = if lead == 0.0 {
        h
    } else {
        let [vx, vy, vz] = velocity;
        let (wx, wy) = if jacobian > 0.1 {
            (
                ((1.0 + dyy) * vx - dxy * vy) / jacobian,
                ((1.0 + dxx) * vy - dxy * vx) / jacobian,
            )
        } else {
            (vx, vy)
        };
        h + lead * (vz - wx * hx - wy * hy)
    };
    SurfaceSample {
        elevation,
        normal,
        velocity,
        jacobian,
    }
}
