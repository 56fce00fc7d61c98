//! What physics asks of the sea: elevation, normal and water velocity at world points.

use rustfft::num_complex::Complex32;

use crate::field::QueryNode;
use crate::field::{LANE_DISPLACEMENT, LANE_HEIGHT, LANE_SLOPE, LANE_VELOCITY};
use crate::prefetch::prefetch;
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

/// The water at one horizontal world point as hull forces need it: a [`SurfaceSample`]
/// without the normal and the Jacobian, which cost a square root and three divisions.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfacePoint {
    /// Surface elevation z above the still-water level, m.
    pub elevation: f64,
    /// Velocity of the water particle at the surface (world frame), m/s.
    pub velocity: [f64; 3],
}

impl From<SurfaceSample> for SurfacePoint {
    fn from(s: SurfaceSample) -> Self {
        Self {
            elevation: s.elevation,
            velocity: s.velocity,
        }
    }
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

    /// An elevation, m, that no query of this surface exceeds, anywhere: what lets a hull
    /// skip the queries under vertices that are certainly dry. Default +∞ (no bound), which
    /// is also what [`FlatWater`] reports: its queries cost less than the skipping.
    fn ceiling(&self) -> f64 {
        f64::INFINITY
    }

    /// Elevation and particle velocity at many points, equal to those of
    /// [`WaterSurface::samples`]; `out` is cleared and receives one value per point.
    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        out.clear();
        out.extend(
            points
                .iter()
                .map(|p| SurfacePoint::from(self.sample(p[0], p[1]))),
        );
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

    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        out.clear();
        out.resize(
            points.len(),
            SurfacePoint {
                elevation: self.level,
                velocity: self.velocity,
            },
        );
    }
}

/// Bilinear interpolation weights on a periodic grid: the four corner indices (x-major) and
/// the fractional offsets.
#[derive(Clone, Copy, Debug, Default)]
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

    /// Adds the bilinear value of every lane of `nodes` to `value`, and the exact gradients
    /// of the bilinear displacement and height (per metre) to `grad` (see [`Gradient`]):
    /// what a Newton step of the inversion needs besides the fields.
    #[inline(always)]
    fn accumulate(&self, nodes: &[QueryNode], value: &mut Lanes, grad: &mut Gradient) {
        // Indexed, not `array::map`, whose closure was left out of line.
        let [i, j, k, l] = self.corners;
        let (a, b, c, d) = (&nodes[i].0, &nodes[j].0, &nodes[k].0, &nodes[l].0);
        let (tx, ty, s) = (self.tx, self.ty, self.scale);
        for k in 0..LANES {
            let bottom = a[k] + (b[k] - a[k]) * tx;
            let top = c[k] + (d[k] - c[k]) * tx;
            value[k] += bottom + (top - bottom) * ty;
        }
        for (g, m) in [LANE_DISPLACEMENT, LANE_DISPLACEMENT + 1, LANE_HEIGHT]
            .into_iter()
            .enumerate()
        {
            let (gx, gy) = (2 * g, 2 * g + 1);
            let (bottom, top) = (b[m] - a[m], d[m] - c[m]);
            grad[gx] += (bottom + (top - bottom) * ty) * s;
            let lower = a[m] + bottom * tx;
            let upper = c[m] + top * tx;
            grad[gy] += (upper - lower) * s;
        }
    }
}

/// Gradients of the bilinear fields along x0 and y0, per metre: ∂(λD_x)/∂x0, ∂(λD_x)/∂y0,
/// ∂(λD_y)/∂x0, ∂(λD_y)/∂y0 (the Jacobian of the displacement, row-major), ∂h/∂x0, ∂h/∂y0.
type Gradient = [f32; 6];

/// Number of lanes of a [`QueryNode`].
const LANES: usize = 8;
type Lanes = [f32; LANES];

/// What one read of the cascades gives: every field summed, and the gradients of the
/// bilinear displacement and height.
#[derive(Clone, Copy, Debug, Default)]
struct Read {
    fields: Lanes,
    grad: Gradient,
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

/// Step below which the displacement inversion stops, m. Newton's method converges
/// quadratically, so the origin after that step is off by about the square of it times the
/// curvature of the map: below 0.8 mm on a steep 12 m/s sea (`surface_queries.rs`). The
/// elevation is moved along the step to first order, so its error is second order too
/// (below 0.4 mm there); the particle velocity and the normal are the fields' at most
/// 3 cm from the origin, a tenth of a hull's vertex spacing and half a cell of the finest
/// 16 m cascade (N = 256).
pub const INVERSION_TOLERANCE: f64 = 3e-2;

impl OceanField {
    /// Every field summed over the cascades at the undisplaced point x0, and the gradients
    /// of the displacement and height: one stencil per cascade.
    #[inline]
    fn read(&self, x0: [f64; 2]) -> Read {
        self.read_stencils(self.loud().map(|c| Stencil::new(c, x0[0], x0[1])))
    }

    /// The cascades the queries read: all but the quiet ones ([`CascadeField::quiet`]).
    #[inline(always)]
    fn loud(&self) -> impl Iterator<Item = &CascadeField> {
        self.cascades.iter().filter(|c| !c.quiet)
    }

    /// [`OceanField::read`] through `stencils`, one per cascade in order (made already, or
    /// as they are drawn).
    #[inline(always)]
    fn read_stencils(&self, stencils: impl Iterator<Item = Stencil>) -> Read {
        let (mut value, mut grad) = ([0.0; LANES], [0.0; 6]);
        for (c, st) in self.loud().zip(stencils) {
            st.accumulate(&c.nodes, &mut value, &mut grad);
        }
        Read {
            fields: value,
            grad,
        }
    }

    /// Total horizontal displacement λ·D at the undisplaced (Lagrangian) point x0, m (of the
    /// cascades the queries read).
    pub fn displacement_at(&self, x0: f64, y0: f64) -> [f64; 2] {
        let mut d = [0.0f64; 2];
        for c in self.loud() {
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

    /// The Lagrangian origin x0 of (x, y) and every field there.
    fn invert(&self, x: f64, y: f64) -> ([f64; 2], Read) {
        self.invert_from([x, y], [x, y])
    }

    /// [`OceanField::invert`] of the world point `p` from the first guess `x0`.
    ///
    /// Each Newton step reads every field at its iterate (they share the corners' cache
    /// lines). Once the step falls below [`INVERSION_TOLERANCE`] the fields of that last
    /// read are kept, the elevation moved by the step along its gradient, h + ∇h·Δ: with a
    /// warm start that is one read per point. The error left is second order in the step
    /// for the elevation and first order for the other fields (see [`INVERSION_TOLERANCE`]).
    #[inline]
    fn invert_from(&self, p: [f64; 2], mut x0: [f64; 2]) -> ([f64; 2], Read) {
        for iteration in 0..MAX_INVERSION_ITERATIONS {
            let last = iteration + 1 == MAX_INVERSION_ITERATIONS;
            let read = self.read(x0);
            if let Some((read, _)) = newton_iteration(p, &mut x0, last, read) {
                return (x0, read);
            }
        }
        unreachable!("the last iteration returns")
    }
}

/// One Newton step of the inversion of the world point `p` from the `read` at the iterate
/// `x0`, moving `x0`: the read, settled at the new iterate, and the inverse Jacobian once
/// the step is below [`INVERSION_TOLERANCE`] or this is the `last` one; `None` while it
/// goes on.
#[inline(always)]
fn newton_iteration(
    p: [f64; 2],
    x0: &mut [f64; 2],
    last: bool,
    mut read: Read,
) -> Option<(Read, [f64; 4])> {
    let (step, inverse) = newton_step(p, *x0, &read);
    *x0 = [x0[0] + step[0], x0[1] + step[1]];
    (converged(step) || last).then(|| {
        settle(&mut read, step);
        (read, inverse)
    })
}

/// The Newton step Δ toward the origin of the world point `p` from the iterate `x0`, with
/// the fields and the displacement Jacobian read there: (I + ∇D)·Δ = −(x0 + D − p). Also
/// returns the inverse (I + ∇D)⁻¹ it used (row-major), for the next point's guess.
#[inline(always)]
fn newton_step(p: [f64; 2], x0: [f64; 2], read: &Read) -> ([f64; 2], [f64; 4]) {
    let (fields, grad) = (&read.fields, &read.grad);
    let d = [
        f64::from(fields[LANE_DISPLACEMENT]),
        f64::from(fields[LANE_DISPLACEMENT + 1]),
    ];
    let r = [x0[0] + d[0] - p[0], x0[1] + d[1] - p[1]];
    let (a, b) = (1.0 + f64::from(grad[0]), f64::from(grad[1]));
    let (c, e) = (f64::from(grad[2]), 1.0 + f64::from(grad[3]));
    let det = a * e - b * c;
    let inverse = if det > 0.05 {
        let k = det.recip();
        [e * k, -b * k, -c * k, a * k]
    } else {
        // Folded or nearly folded surface: fall back to the fixed-point step.
        [1.0, 0.0, 0.0, 1.0]
    };
    let step = [
        -(inverse[0] * r[0] + inverse[1] * r[1]),
        -(inverse[2] * r[0] + inverse[3] * r[1]),
    ];
    (step, inverse)
}

/// Where an inversion ended, to start the next point's from: the origin x0 of the world
/// point p and the inverse Jacobian (I + ∇D)⁻¹ there. The origin of a nearby point q is
/// x0 + (I + ∇D)⁻¹·(q − p) to second order in |q − p| — mostly within the tolerance for the
/// neighbouring vertices of a hull, so that most of them take a single read.
#[derive(Clone, Copy, Debug)]
struct Guess {
    p: [f64; 2],
    x0: [f64; 2],
    inverse: [f64; 4],
}

impl Guess {
    /// The guess that q is its own origin.
    fn new() -> Self {
        Self {
            p: [0.0; 2],
            x0: [0.0; 2],
            inverse: [1.0, 0.0, 0.0, 1.0],
        }
    }

    /// The guess from the origin `x0` of `p` with the inverse Jacobian there. Near a fold
    /// the inverse is large and the linear prediction unreliable over a vertex spacing:
    /// there the guess keeps only the shift x0 − p.
    #[inline(always)]
    fn at(p: [f64; 2], x0: [f64; 2], inverse: [f64; 4]) -> Self {
        let tame = inverse.iter().all(|v| v.abs() <= 2.0);
        Self {
            p,
            x0,
            inverse: if tame { inverse } else { [1.0, 0.0, 0.0, 1.0] },
        }
    }

    /// The predicted origin of the world point q.
    #[inline(always)]
    fn origin(&self, q: [f64; 2]) -> [f64; 2] {
        let dq = [q[0] - self.p[0], q[1] - self.p[1]];
        [
            self.x0[0] + self.inverse[0] * dq[0] + self.inverse[1] * dq[1],
            self.x0[1] + self.inverse[2] * dq[0] + self.inverse[3] * dq[1],
        ]
    }
}

/// Whether a Newton step is below [`INVERSION_TOLERANCE`].
#[inline(always)]
fn converged(step: [f64; 2]) -> bool {
    step[0] * step[0] + step[1] * step[1] < INVERSION_TOLERANCE * INVERSION_TOLERANCE
}

/// Moves the elevation of fields read one last `step` short of the origin to the origin,
/// along the gradient of the bilinear height: h + ∂h/∂x0·Δx + ∂h/∂y0·Δy, which is the
/// bilinear height at the origin but for the cross term ∂²h/∂x0∂y0·Δx·Δy and a change of
/// cell (second order in the step).
///
/// A step is followed at most [`INVERSION_TOLERANCE`] far: only the last of
/// [`MAX_INVERSION_ITERATIONS`], on a folded surface that never converged, is longer, and
/// a first-order move along it would be no better than none (and would break the bound of
/// [`OceanField::ceiling`]).
#[inline(always)]
fn settle(read: &mut Read, step: [f64; 2]) {
    let g = &read.grad;
    let length2 = step[0] * step[0] + step[1] * step[1];
    let shrink = if length2 > INVERSION_TOLERANCE * INVERSION_TOLERANCE {
        INVERSION_TOLERANCE / length2.sqrt()
    } else {
        1.0
    };
    let (dx, dy) = ((step[0] * shrink) as f32, (step[1] * shrink) as f32);
    read.fields[LANE_HEIGHT] += g[4] * dx + g[5] * dy;
}

impl WaterSurface for OceanField {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.sample_ahead(x, y, 0.0)
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        self.samples_ahead(points, 0.0, out);
    }

    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        self.surface_points_ahead(points, 0.0, out);
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        self.invert(x, y).1.fields[LANE_HEIGHT] as f64
    }

    fn ceiling(&self) -> f64 {
        OceanField::ceiling(self, 0.0)
    }
}

impl OceanField {
    /// An elevation, m, above every elevation the queries of this field extrapolated `lead`
    /// seconds ahead return (see [`WaterSurface::ceiling`]), from the extremes of each
    /// cascade's nodes, made with them ([`crate::CascadeField::interleave`]).
    ///
    /// Each term bounds one part of what a query adds up:
    /// - the bilinear height Σ h_c, by Σ max h_c (an interpolation stays inside its
    ///   corners' range);
    /// - the settling move along the height gradient, at most [`INVERSION_TOLERANCE`] long,
    ///   by that times Σ |∇h_c| of the bilinear cells;
    /// - the extrapolation τ·(v_z − w·∇h), with w = (I + E)⁻¹·v_h and E the bilinear
    ///   displacement gradient: |w| ≤ [`MAX_SHIFT_GAIN`]·|v_h| as the extrapolation holds
    ///   it, and ≤ |v_h|/(1 − δ) where ‖E‖ ≤ δ < 1, δ the cascades' cell differences
    ///   summed.
    ///
    /// The quiet cascades, which the queries do not read, are left out. On the compact sea
    /// of U10 = 6 m/s (`OceanParams::compact`) it is 0.30 m above still water at the fields'
    /// time (1.4 times the highest crest) and 0.55 m half an interval (0.1 s) away.
    pub fn ceiling(&self, lead: f64) -> f64 {
        let (mut height, mut settle, mut vz, mut vh, mut slope) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut e = [0.0f64; 4];
        for c in self.loud() {
            let (b, s) = (&c.bound, c.cells_per_metre);
            height += f64::from(b.height);
            settle += s * f64::from(b.steps[4]).hypot(f64::from(b.steps[5]));
            vz += f64::from(b.vertical_speed);
            let norm = |v: [f32; 2]| f64::from(v[0]).hypot(f64::from(v[1]));
            vh += norm(b.horizontal_velocity);
            slope += norm(b.slope);
            for (e, step) in e.iter_mut().zip(&b.steps) {
                *e += s * f64::from(*step);
            }
        }
        let delta = e.iter().map(|v| v * v).sum::<f64>().sqrt();
        let gain = if delta < 1.0 {
            (1.0 - delta).recip().min(MAX_SHIFT_GAIN)
        } else {
            MAX_SHIFT_GAIN
        };
        let w = gain * vh;
        let bound = height + INVERSION_TOLERANCE * settle + lead.abs() * (vz + w * slope);
        // The queries sum in f32: a few ulps of each term, and a millimetre to spare.
        bound + 1e-5 * bound.abs() + 1e-3
    }
}

impl OceanField {
    /// The surface sample above the world point (x, y), its elevation extrapolated `lead`
    /// seconds past the field's time (see [`OceanField::ahead`]).
    pub(crate) fn sample_ahead(&self, x: f64, y: f64, lead: f64) -> SurfaceSample {
        surface_sample(&self.invert(x, y).1, lead)
    }

    /// [`OceanField::sample_ahead`] at many points (see [`OceanField::query_batch`]).
    pub(crate) fn samples_ahead(
        &self,
        points: &[[f64; 2]],
        lead: f64,
        out: &mut Vec<SurfaceSample>,
    ) {
        self.query_batch(points, out, |read| surface_sample(read, lead));
    }

    /// [`OceanField::samples_ahead`] without normals and Jacobians.
    pub(crate) fn surface_points_ahead(
        &self,
        points: &[[f64; 2]],
        lead: f64,
        out: &mut Vec<SurfacePoint>,
    ) {
        self.query_batch(points, out, |read| {
            let (f, g) = widen(read);
            SurfacePoint {
                elevation: elevation_ahead(&f, &g, lead),
                velocity: [f[LANE_VELOCITY], f[LANE_VELOCITY + 1], f[LANE_VELOCITY + 2]],
            }
        });
    }

    /// Inverts the displacement at every point of `points` and writes `sample` of the
    /// fields there into `out` (resized to match).
    ///
    /// The points are cut into [`BATCH`] runs that are inverted side by side, each point
    /// started from its predecessor's origin in its run, moved to first order (see
    /// [`Guess`]): the points of a hull come in mesh order, neighbours a fraction of a
    /// wavelength apart, so the guess is close and Newton's method saves a step or two.
    /// The result is the same to within [`INVERSION_TOLERANCE`] whatever the guess.
    #[inline]
    fn query_batch<T: Copy + Default>(
        &self,
        points: &[[f64; 2]],
        out: &mut Vec<T>,
        sample: impl Fn(&Read) -> T,
    ) {
        out.clear();
        out.resize(points.len(), T::default());
        let run = points.len().div_ceil(BATCH);
        let mut guesses = [Guess::new(); BATCH];
        for r in 0..run {
            // Lane j takes point j·run + r; lanes past the end repeat the last point.
            let index = |j: usize| (j * run + r).min(points.len() - 1);
            let batch: [[f64; 2]; BATCH] = std::array::from_fn(|j| points[index(j)]);
            let reads = self.invert_batch(&batch, &mut guesses);
            for (j, read) in reads.iter().enumerate() {
                if j * run + r < points.len() {
                    out[j * run + r] = sample(read);
                }
            }
        }
    }

    /// [`OceanField::invert_from`] on [`BATCH`] points in lockstep, each started from the
    /// [`Guess`] of an earlier, nearby point, which receive the new guesses.
    ///
    /// One inversion is a chain of dependent reads (each Newton step reads where the last
    /// one pointed); chains of independent points side by side let the core overlap their
    /// cache misses and divisions, where one chain at a time leaves it waiting.
    #[inline]
    fn invert_batch(
        &self,
        points: &[[f64; 2]; BATCH],
        guesses: &mut [Guess; BATCH],
    ) -> [Read; BATCH] {
        let mut x0 = [[0.0f64; 2]; BATCH];
        for j in 0..BATCH {
            x0[j] = guesses[j].origin(points[j]);
        }
        // Every lane's first stencils, asked for at once: each Newton step is a chain of
        // dependent reads, and the core's window holds only two or three lanes' worth of
        // them, so without the hints most of the batch's cache misses would wait in turn.
        // The stencils are kept for the first reads (up to STENCIL_CASCADES cascades).
        let kept = self.loud().count() <= STENCIL_CASCADES;
        let mut first = [[Stencil::default(); STENCIL_CASCADES]; BATCH];
        for (x0, first) in x0.iter().zip(&mut first) {
            for (k, c) in self.loud().enumerate() {
                let stencil = Stencil::new(c, x0[0], x0[1]);
                for corner in stencil.corners {
                    prefetch(&c.nodes[corner]);
                }
                if let Some(slot) = first.get_mut(k) {
                    *slot = stencil;
                }
            }
        }
        let mut reads = [Read::default(); BATCH];
        let mut active = [true; BATCH];
        for iteration in 0..MAX_INVERSION_ITERATIONS {
            let last = iteration + 1 == MAX_INVERSION_ITERATIONS;
            let mut any = false;
            for j in 0..BATCH {
                if !active[j] {
                    continue;
                }
                let read = if iteration == 0 && kept {
                    self.read_stencils(first[j].iter().copied())
                } else {
                    self.read(x0[j])
                };
                match newton_iteration(points[j], &mut x0[j], last, read) {
                    Some((read, inverse)) => {
                        reads[j] = read;
                        active[j] = false;
                        guesses[j] = Guess::at(points[j], x0[j], inverse);
                    }
                    None => any = true,
                }
            }
            if !any {
                break;
            }
        }
        reads
    }
}

/// Points inverted side by side in [`OceanField::invert_batch`].
const BATCH: usize = 8;

/// Most cascades whose first stencils [`OceanField::invert_batch`] keeps (more are made
/// again for the first read).
const STENCIL_CASCADES: usize = 4;

/// The lanes and gradients of a read in f64.
#[inline(always)]
fn widen(read: &Read) -> ([f64; LANES], [f64; 6]) {
    let mut f = [0.0f64; LANES];
    for (f, &v) in f.iter_mut().zip(&read.fields) {
        *f = f64::from(v);
    }
    let mut g = [0.0f64; 6];
    for (g, &v) in g.iter_mut().zip(&read.grad) {
        *g = f64::from(v);
    }
    (f, g)
}

/// The surface sample from a read at the Lagrangian origin, the elevation extrapolated
/// `lead` seconds ahead.
#[inline]
fn surface_sample(read: &Read, lead: f64) -> SurfaceSample {
    let (f, g) = widen(read);
    let (hx, hy) = (f[LANE_SLOPE], f[LANE_SLOPE + 1]);
    let [a, b, c, d] = [g[0], g[1], g[2], g[3]];
    // The surface is P(x0) = (x0 + λD(x0), h(x0)); its normal is ∂P/∂x0 × ∂P/∂y0 with
    // tangents (1 + ∂D_x/∂x0, ∂D_y/∂x0, h_x) and (∂D_x/∂y0, 1 + ∂D_y/∂y0, h_y). The
    // vertical component of that product is the Jacobian.
    let jacobian = jacobian(&g);
    let normal = [c * hy - hx * (1.0 + d), b * hx - hy * (1.0 + a), jacobian];
    let len = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
    // A folded surface (J ≤ 0) still gets an upward normal: its orientation, not its sign.
    let sign = if normal[2] < 0.0 { -1.0 } else { 1.0 };
    let normal = if len > 0.0 {
        normal.map(|v| sign * v / len)
    } else {
        [0.0, 0.0, 1.0]
    };
    SurfaceSample {
        elevation: elevation_ahead(&f, &g, lead),
        normal,
        velocity: [f[LANE_VELOCITY], f[LANE_VELOCITY + 1], f[LANE_VELOCITY + 2]],
        jacobian,
    }
}

/// The Jacobian of the horizontal map x0 ↦ x0 + λD(x0), from the gradient of the bilinear
/// displacement (the same the inversion's Newton steps use).
#[inline(always)]
fn jacobian(g: &[f64; 6]) -> f64 {
    (1.0 + g[0]) * (1.0 + g[3]) - g[1] * g[2]
}

/// The elevation from the lanes and gradients at the Lagrangian origin, extrapolated
/// `lead` seconds ahead.
///
/// Each surface particle moves on at its velocity V for `lead` seconds:
/// P(x0, t + τ) = P(x0, t) + τ·V(x0). The particle that arrives over the query point
/// started at x0 + δ with (I + ∇D)·δ = −τ·v_h, so the elevation there is
/// h + τ·(v_z − ∇h·(I + ∇D)⁻¹·v_h) to first order in τ — the kinematic free-surface
/// condition ∂η/∂t = v_z − v_h·∇η in Lagrangian coordinates. Where the surface
/// nearly folds (J → 0) the inverse is unbounded; there the shift (I + ∇D)⁻¹·v_h is held
/// to [`MAX_SHIFT_GAIN`] times v_h, which also bounds the extrapolation for
/// [`OceanField::ceiling`].
#[inline(always)]
fn elevation_ahead(f: &[f64; LANES], g: &[f64; 6], lead: f64) -> f64 {
    let h = f[LANE_HEIGHT];
    if lead == 0.0 {
        return h;
    }
    let (hx, hy) = (f[LANE_SLOPE], f[LANE_SLOPE + 1]);
    let [a, b, c, d] = [g[0], g[1], g[2], g[3]];
    let [vx, vy, vz] = [f[LANE_VELOCITY], f[LANE_VELOCITY + 1], f[LANE_VELOCITY + 2]];
    let jacobian = jacobian(g);
    let (wx, wy) = if jacobian > 0.0 {
        let k = jacobian.recip();
        let w = (((1.0 + d) * vx - b * vy) * k, ((1.0 + a) * vy - c * vx) * k);
        let (w2, v2) = (w.0 * w.0 + w.1 * w.1, vx * vx + vy * vy);
        let most = MAX_SHIFT_GAIN * MAX_SHIFT_GAIN * v2;
        if w2 > most {
            let shrink = (most / w2).sqrt();
            (w.0 * shrink, w.1 * shrink)
        } else {
            w
        }
    } else {
        (vx, vy)
    };
    h + lead * (vz - wx * hx - wy * hy)
}

/// Most |(I + ∇D)⁻¹·v_h| / |v_h| the extrapolation of [`elevation_ahead`] uses: the gain
/// of a surface whose horizontal map shrinks lengths by half (J ≈ ¼ for an even squeeze);
/// only the flanks of nearly folding crests reach it.
pub(crate) const MAX_SHIFT_GAIN: f64 = 2.0;
