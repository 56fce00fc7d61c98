//! The ocean's data at one instant: the synthesised fields of every cascade.

use rustfft::num_complex::Complex32;

/// The packed real fields of a cascade. Each buffer holds two real fields as the real and
/// imaginary parts of one complex inverse FFT (both spectra are Hermitian, so neither leaks
/// into the other).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(usize)]
pub enum FieldPair {
    /// Horizontal displacement, λ·D_x + i·λ·D_y, m.
    Displacement = 0,
    /// Height h (real), m, and ∂(λD_x)/∂y (imaginary).
    HeightShear = 1,
    /// Slopes ∂h/∂x + i·∂h/∂y.
    Slope = 2,
    /// Displacement derivatives ∂(λD_x)/∂x + i·∂(λD_y)/∂y; synthesised only with
    /// [`crate::OceanParams::stretch`].
    Stretch = 3,
    /// Horizontal particle velocity v_x + i·v_y, m/s.
    VelocityXy = 4,
    /// Vertical particle velocity v_z (real), m/s; the imaginary part is unused (zero).
    VelocityZ = 5,
}

impl FieldPair {
    /// Every pair, in buffer order.
    pub const ALL: [FieldPair; 6] = [
        FieldPair::Displacement,
        FieldPair::HeightShear,
        FieldPair::Slope,
        FieldPair::Stretch,
        FieldPair::VelocityXy,
        FieldPair::VelocityZ,
    ];
    /// The two pairs of the particle velocity.
    pub const VELOCITY: [FieldPair; 2] = [FieldPair::VelocityXy, FieldPair::VelocityZ];
}

/// The fields of one cascade at the field's time, on its N×N grid.
///
/// Layout: x-major, grid node (i_x, i_y) at index i_x·N + i_y, at position
/// (i_x·L/N, i_y·L/N) of the periodic patch (Lagrangian: the undisplaced position x0).
#[derive(Clone, Debug)]
pub struct CascadeField {
    /// Side of the periodic patch L, m.
    pub patch_size: f64,
    /// Grid size N.
    pub n: usize,
    /// N/L, grid cells per metre (cached: a division per query would cost more than the
    /// interpolation).
    pub(crate) cells_per_metre: f64,
    /// The packed field buffers, indexed by [`FieldPair`]; velocity buffers are empty when the
    /// ocean does not synthesise velocity.
    pub pairs: [Vec<Complex32>; 6],
    /// The same fields interleaved node by node (same x-major layout), for the surface
    /// queries: one interpolation reads every field of a corner from one or two cache lines,
    /// where the separate buffers would cost two lines per field.
    pub(crate) nodes: Vec<QueryNode>,
    /// Extremes of the nodes, for [`crate::WaterSurface::ceiling`]; rebuilt with them.
    pub(crate) bound: CascadeBound,
    /// Whether the surface queries leave this cascade out: its waves are too faint to
    /// matter ([`crate::CascadeReach::is_quiet`]). Its fields are synthesised all the same.
    /// Set from the spectrum by [`crate::CpuSynthesis::new_field`]; default false.
    pub quiet: bool,
}

/// The extremes of one cascade's query nodes that bound what a surface query can return
/// (see [`crate::OceanField::ceiling`]): a bilinear interpolation is a convex combination of
/// its four corners, so it never leaves their range, and its gradient inside a cell is a
/// combination of the differences between neighbouring nodes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CascadeBound {
    /// Highest node height max h, m.
    pub height: f32,
    /// Largest |v_z| of a node, m/s.
    pub vertical_speed: f32,
    /// Largest |v_x| and |v_y| of a node, m/s.
    pub horizontal_velocity: [f32; 2],
    /// Largest |∂h/∂x| and |∂h/∂y| of a node (the synthesised slope). Components, not
    /// norms, so that the bound of several blocks of nodes is the largest of theirs
    /// whatever the blocks.
    pub slope: [f32; 2],
    /// Largest |Δ| between neighbouring nodes (periodic) along x0 and y0 of λD_x, λD_y and
    /// h, in that order: [Δ_x λD_x, Δ_y λD_x, Δ_x λD_y, Δ_y λD_y, Δ_x h, Δ_y h], m. Times
    /// the cells per metre they bound the bilinear gradients the inversion reads.
    pub steps: [f32; 6],
}

impl CascadeBound {
    /// The bound of two sets of nodes together.
    fn max(self, other: Self) -> Self {
        let mut steps = self.steps;
        for (s, o) in steps.iter_mut().zip(other.steps) {
            *s = s.max(o);
        }
        let pairwise = |a: [f32; 2], b: [f32; 2]| [a[0].max(b[0]), a[1].max(b[1])];
        Self {
            height: self.height.max(other.height),
            vertical_speed: self.vertical_speed.max(other.vertical_speed),
            horizontal_velocity: pairwise(self.horizontal_velocity, other.horizontal_velocity),
            slope: pairwise(self.slope, other.slope),
            steps,
        }
    }

    /// The lowest bound (of no nodes).
    fn empty() -> Self {
        Self {
            height: f32::NEG_INFINITY,
            ..Self::default()
        }
    }
}

/// The fields of one grid node the surface queries read, in 32 bytes: a corner and its
/// neighbour along y share a cache line.
///
/// Lanes: λD_x, λD_y, h, ∂h/∂x, ∂h/∂y, v_x, v_y, v_z (the `LANE_*` constants name them).
/// Velocities are zero when not synthesised. The displacement's own derivatives (stretch
/// and shear, for the Jacobian and the normal) are not stored: the queries take them from
/// the bilinear displacement, whose gradient the inversion needs anyway, so a node costs
/// two thirds of the memory traffic of all twelve fields.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct QueryNode(pub [f32; 8]);

/// Lane of λD_x in a [`QueryNode`] (λD_y follows).
pub(crate) const LANE_DISPLACEMENT: usize = 0;
/// Lane of h.
pub(crate) const LANE_HEIGHT: usize = 2;
/// Lane of ∂h/∂x (∂h/∂y follows).
pub(crate) const LANE_SLOPE: usize = 3;
/// Lane of v_x (v_y, v_z follow).
pub(crate) const LANE_VELOCITY: usize = 5;

impl CascadeField {
    pub(crate) fn new(patch_size: f64, n: usize, velocity: bool, stretch: bool) -> Self {
        let buffer = |on: bool| {
            if on {
                vec![Complex32::ZERO; n * n]
            } else {
                Vec::new()
            }
        };
        Self {
            patch_size,
            n,
            cells_per_metre: n as f64 / patch_size,
            pairs: [
                buffer(true),
                buffer(true),
                buffer(true),
                buffer(stretch),
                buffer(velocity),
                buffer(velocity),
            ],
            nodes: vec![QueryNode::default(); n * n],
            bound: CascadeBound::default(),
            quiet: false,
        }
    }

    /// Rebuilds [`CascadeField::nodes`] and their bound from the pair buffers (after a
    /// synthesis); empty (velocity) buffers leave their lanes zero.
    pub fn interleave(&mut self) {
        self.bound = interleave_into(&mut self.nodes, &self.pairs, 0, self.n);
    }

    /// [`CascadeField::interleave`] in blocks of rows on the current rayon pool (the same
    /// result: the bound is a maximum, which does not depend on the blocks).
    pub fn interleave_parallel(&mut self) {
        use rayon::prelude::*;
        let block = 16 * self.n;
        let (pairs, n) = (&self.pairs, self.n);
        self.bound = self
            .nodes
            .par_chunks_mut(block)
            .enumerate()
            .map(|(i, nodes)| interleave_into(nodes, pairs, i * block, n))
            .reduce(CascadeBound::empty, CascadeBound::max);
    }

    /// The buffer of `pair`.
    pub fn pair(&self, pair: FieldPair) -> &[Complex32] {
        &self.pairs[pair as usize]
    }

    fn at(&self, pair: FieldPair, ix: usize, iy: usize) -> Complex32 {
        let n = self.n;
        self.pairs[pair as usize]
            .get((ix % n) * n + iy % n)
            .copied()
            .unwrap_or(Complex32::ZERO)
    }

    /// Height h at grid node (ix, iy), m.
    pub fn height(&self, ix: usize, iy: usize) -> f32 {
        self.at(FieldPair::HeightShear, ix, iy).re
    }

    /// Horizontal displacement λ·D at grid node (ix, iy), m.
    pub fn displacement(&self, ix: usize, iy: usize) -> [f32; 2] {
        let d = self.at(FieldPair::Displacement, ix, iy);
        [d.re, d.im]
    }

    /// Slopes (∂h/∂x0, ∂h/∂y0) at grid node (ix, iy).
    pub fn slope(&self, ix: usize, iy: usize) -> [f32; 2] {
        let s = self.at(FieldPair::Slope, ix, iy);
        [s.re, s.im]
    }

    /// Jacobian of this cascade's horizontal map x0 ↦ x0 + λ·D(x0) at grid node (ix, iy):
    /// J = (1 + ∂D_x/∂x)(1 + ∂D_y/∂y) − (∂D_x/∂y)². J < 0 where the surface folds over
    /// (breaking crests, whitecaps). `None` unless the stretch is synthesised
    /// ([`crate::OceanParams::stretch`]).
    pub fn jacobian(&self, ix: usize, iy: usize) -> Option<f32> {
        if self.pair(FieldPair::Stretch).is_empty() {
            return None;
        }
        let st = self.at(FieldPair::Stretch, ix, iy);
        let shear = self.at(FieldPair::HeightShear, ix, iy).im;
        Some((1.0 + st.re) * (1.0 + st.im) - shear * shear)
    }

    /// Particle velocity (v_x, v_y, v_z) at grid node (ix, iy), m/s; zero when not synthesised.
    pub fn velocity(&self, ix: usize, iy: usize) -> [f32; 3] {
        let v = self.at(FieldPair::VelocityXy, ix, iy);
        [v.re, v.im, self.at(FieldPair::VelocityZ, ix, iy).re]
    }

    /// Mean of h² over the grid, m² (the mean of h is zero: k = 0 carries no energy).
    pub fn height_variance(&self) -> f64 {
        let h = self.pair(FieldPair::HeightShear);
        h.iter().map(|c| (c.re as f64) * (c.re as f64)).sum::<f64>() / h.len() as f64
    }
}

/// Writes the nodes of the whole x-rows from `start` on (as many as `nodes` holds) from
/// the pair buffers of an `n × n` grid, and returns their bound: in the same pass, which
/// reads every buffer anyway (a second pass over the nodes cost a fifth of a 256² update).
///
/// The bound is taken lane by lane over whole nodes, so that it vectorises; the speeds and
/// slopes are later bounded by the norms of their components' extremes (at most √2 above
/// the extreme of the norm). Differences to the next row and column wrap around the periodic
/// patch (n is a power of two).
fn interleave_into(
    nodes: &mut [QueryNode],
    pairs: &[Vec<Complex32>; 6],
    start: usize,
    n: usize,
) -> CascadeBound {
    // `max` without f32::max's NaN handling, which keeps the loops from vectorising.
    #[inline(always)]
    fn most(a: f32, b: f32) -> f32 {
        if a > b { a } else { b }
    }
    let [d, hs, slope, _, vxy, vz] = pairs;
    let velocity = !(vxy.is_empty() || vz.is_empty());
    let mask = n - 1;
    let (mut high, mut size) = ([f32::NEG_INFINITY; 8], [0.0f32; 8]);
    let (mut step_x, mut step_y) = ([0.0f32; 3], [0.0f32; 3]);
    for (k, row_nodes) in nodes.chunks_exact_mut(n).enumerate() {
        let ix = start / n + k;
        let (here, next) = (ix * n, ((ix + 1) & mask) * n);
        let (d_row, d_next) = (&d[here..here + n], &d[next..next + n]);
        let (h_row, h_next) = (&hs[here..here + n], &hs[next..next + n]);
        let sl_row = &slope[here..here + n];
        for iy in 0..n {
            let (dn, hn) = (d_row[iy], h_row[iy]);
            let sl = sl_row[iy];
            let (v, w) = if velocity {
                (vxy[here + iy], vz[here + iy])
            } else {
                (Complex32::ZERO, Complex32::ZERO)
            };
            let p = [dn.re, dn.im, hn.re, sl.re, sl.im, v.re, v.im, w.re];
            row_nodes[iy].0 = p;
            for k in 0..8 {
                high[k] = most(high[k], p[k]);
                size[k] = most(size[k], p[k].abs());
            }
            let j = (iy + 1) & mask;
            let along_x = [d_next[iy].re, d_next[iy].im, h_next[iy].re];
            let along_y = [d_row[j].re, d_row[j].im, h_row[j].re];
            for k in 0..3 {
                step_x[k] = most(step_x[k], (along_x[k] - p[k]).abs());
                step_y[k] = most(step_y[k], (along_y[k] - p[k]).abs());
            }
        }
    }
    const H: usize = LANE_HEIGHT;
    const V: usize = LANE_VELOCITY;
    const S: usize = LANE_SLOPE;
    // Lanes 0, 1, 2 are λD_x, λD_y, h (`LANE_DISPLACEMENT`, `LANE_HEIGHT`).
    CascadeBound {
        height: high[H],
        vertical_speed: size[V + 2],
        horizontal_velocity: [size[V], size[V + 1]],
        slope: [size[S], size[S + 1]],
        steps: [
            step_x[0], step_y[0], step_x[1], step_y[1], step_x[2], step_y[2],
        ],
    }
}

/// All cascades at one instant: what physics queries through [`crate::WaterSurface`].
#[derive(Clone, Debug)]
pub struct OceanField {
    /// Simulation time of the fields, s.
    pub time: f64,
    /// One field per cascade, coarsest first.
    pub cascades: Vec<CascadeField>,
    /// Whether the velocity buffers are synthesised.
    pub has_velocity: bool,
}

impl OceanField {
    /// Zeroed fields for cascades of the given patch sizes (m) on an `n` grid, with the
    /// velocity and the stretch buffers or without.
    pub fn new(patch_sizes: &[f64], n: usize, velocity: bool, stretch: bool) -> Self {
        Self {
            time: 0.0,
            cascades: patch_sizes
                .iter()
                .map(|&l| CascadeField::new(l, n, velocity, stretch))
                .collect(),
            has_velocity: velocity,
        }
    }

    /// Significant wave height of the synthesised field, 4·√(Σ_c ⟨h_c²⟩), m. The cascades hold
    /// disjoint wave numbers, so their variances add.
    pub fn significant_wave_height(&self) -> f64 {
        4.0 * self
            .cascades
            .iter()
            .map(CascadeField::height_variance)
            .sum::<f64>()
            .sqrt()
    }
}
