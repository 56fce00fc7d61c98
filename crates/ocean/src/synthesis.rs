//! The CPU synthesis engine: time evolution of the spectrum and batched inverse FFTs.
//!
//! Per cascade and update: evolve h0 to h̃(k, t) on the stored rows, multiply by each field's
//! spectral filter, pack two Hermitian spectra per complex buffer, then a 2-D inverse FFT by
//! rows (stored rows only), a transpose, and columns. The output is x-major, which is the
//! layout [`CascadeField`] keeps, so no pass is spent on reordering.

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};
use std::sync::Arc;

use rayon::prelude::*;
use rustfft::num_complex::Complex32;
use rustfft::{Fft, FftPlanner};

use crate::{CascadeField, CascadeSpectrum, FieldPair, OceanField, OceanSpectrum};

/// (sin x, cos x) in f32 for an f64 phase of any size.
///
/// The phase ω·t grows without bound, so it is reduced in f64 to r ∈ [−π/4, π/4] plus a
/// quadrant, and only r goes through the short Taylor polynomials (errors below 3.2e-7 and
/// 2.5e-8 at |r| = π/4, under f32's half-ulp of 1). Several times faster than `f64::sin_cos`.
#[inline]
pub(crate) fn sin_cos_f32(x: f64) -> (f32, f32) {
    // Round to nearest by the 1.5·2^52 trick: `f64::round` is a libm call on baseline x86-64.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let q = (x * FRAC_2_PI + SHIFT) - SHIFT;
    let r = (x - q * FRAC_PI_2) as f32;
    let r2 = r * r;
    let s = r
        * (1.0
            + r2 * (-1.0 / 6.0
                + r2 * (1.0 / 120.0 + r2 * (-1.0 / 5040.0 + r2 * (1.0 / 362_880.0)))));
    let c = 1.0 + r2 * (-0.5 + r2 * (1.0 / 24.0 + r2 * (-1.0 / 720.0 + r2 * (1.0 / 40_320.0))));
    // Quadrant fix-up without branches (quadrants of neighbouring k are random):
    // odd quadrants swap sin and cos; sin flips sign in quadrants 2, 3, cos in 1, 2.
    let quadrant = q as i64 as u32;
    let (s, c) = if quadrant & 1 == 1 { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 30;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 30;
    (
        f32::from_bits(s.to_bits() ^ sin_sign),
        f32::from_bits(c.to_bits() ^ cos_sign),
    )
}

/// Scratch of one cascade: the evolved spectra.
#[derive(Clone)]
struct CascadeScratch {
    /// h̃(k, t) on the stored rows (`rows × n`, zero in the unstored columns).
    height: Vec<Complex32>,
    /// ∂h̃/∂t on the stored rows (empty without velocity).
    rate: Vec<Complex32>,
}

/// Scratch of one packed pair's inverse FFT: one per thread (see [`PAIR_SCRATCH`]).
#[derive(Default)]
struct PairScratch {
    /// The packed spectrum, `rows × n`; the row FFT works in place on it.
    block: Vec<Complex32>,
    /// Its `n × rows` transpose.
    transposed: Vec<Complex32>,
    /// rustfft's scratch.
    fft: Vec<Complex32>,
}

thread_local! {
    /// The pair scratch of this thread. Pairs of every cascade are transformed in parallel,
    /// so a scratch per pair would leave 18 buffers of 0.5 MB to go cold between updates;
    /// one per thread stays in its L2. Only ever borrowed around one pair's transform,
    /// which calls nothing that could transform another on this thread.
    static PAIR_SCRATCH: std::cell::RefCell<PairScratch> =
        std::cell::RefCell::new(PairScratch::default());
}

impl std::fmt::Debug for CascadeScratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CascadeScratch")
            .field("len", &self.height.len())
            .finish()
    }
}

/// Synthesises [`OceanField`]s from an [`OceanSpectrum`] on the CPU with rustfft.
///
/// Holds only scratch memory and FFT plans: the sea itself is the spectrum (model) and the
/// field (data), both passed in. Cascades are independent, so they run in parallel on the
/// rayon pool when `parallel` is set, with identical results whatever the thread count.
pub struct CpuSynthesis {
    n: usize,
    fft: Arc<dyn Fft<f32>>,
    scratch: Vec<CascadeScratch>,
    /// Run cascades, and the pairs of each, in parallel on the current rayon pool.
    /// Default false.
    pub parallel: bool,
}

impl std::fmt::Debug for CpuSynthesis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CpuSynthesis")
            .field("n", &self.n)
            .field("cascades", &self.scratch.len())
            .field("parallel", &self.parallel)
            .finish()
    }
}

impl CpuSynthesis {
    /// Plans the FFTs and allocates scratch for `spectrum`'s grid and cascades.
    pub fn new(spectrum: &OceanSpectrum) -> Self {
        let n = spectrum.params.grid;
        let fft = FftPlanner::<f32>::new().plan_fft_inverse(n);
        let len = (n / 2 + 1) * n;
        let scratch = CascadeScratch {
            height: vec![Complex32::ZERO; len],
            rate: if spectrum.params.particle_velocity {
                vec![Complex32::ZERO; len]
            } else {
                Vec::new()
            },
        };
        Self {
            n,
            fft,
            scratch: vec![scratch; spectrum.cascades.len()],
            parallel: false,
        }
    }

    /// An empty field shaped for `spectrum`, to pass to [`Self::synthesize`], its quiet
    /// cascades marked ([`crate::CascadeField::quiet`]).
    pub fn new_field(spectrum: &OceanSpectrum) -> OceanField {
        let mut field = OceanField::new(
            &spectrum.params.cascade_sizes,
            spectrum.params.grid,
            spectrum.params.particle_velocity,
            spectrum.params.stretch,
        );
        for (out, cascade) in field.cascades.iter_mut().zip(&spectrum.cascades) {
            out.quiet = cascade.reach().is_quiet(spectrum.params.choppiness);
        }
        field
    }

    /// Writes the fields of `spectrum` at time `t` (s) into `field`.
    ///
    /// # Panics
    /// If `field` was not made by [`Self::new_field`] for this spectrum (a programming error).
    pub fn synthesize(&mut self, spectrum: &OceanSpectrum, t: f64, field: &mut OceanField) {
        assert_eq!(
            field.cascades.len(),
            spectrum.cascades.len(),
            "field and spectrum have different cascades"
        );
        let choppiness = spectrum.params.choppiness as f32;
        let velocity = spectrum.params.particle_velocity && field.has_velocity;
        let fft = &*self.fft;
        let parallel = self.parallel;
        let run =
            |((cs, scratch), out): ((&CascadeSpectrum, &mut CascadeScratch), &mut CascadeField)| {
                synthesize_cascade(cs, t, choppiness, velocity, fft, parallel, scratch, out)
            };
        if parallel {
            spectrum
                .cascades
                .par_iter()
                .zip(self.scratch.par_iter_mut())
                .zip(field.cascades.par_iter_mut())
                .for_each(run);
        } else {
            spectrum
                .cascades
                .iter()
                .zip(self.scratch.iter_mut())
                .zip(field.cascades.iter_mut())
                .for_each(run);
        }
        field.time = t;
    }
}

/// One cascade: evolve h0 to h̃(k, t), then for each packed pair filter, row FFT, transpose
/// and column FFT (the pairs in parallel when `parallel`). Each pair's pipeline touches
/// about 1.3 MB at N = 256, which stays in L2.
#[allow(clippy::too_many_arguments)]
fn synthesize_cascade(
    cs: &CascadeSpectrum,
    t: f64,
    lambda: f32,
    velocity: bool,
    fft: &dyn Fft<f32>,
    parallel: bool,
    scratch: &mut CascadeScratch,
    out: &mut CascadeField,
) {
    evolve(cs, t, velocity, &mut scratch.height, &mut scratch.rate);
    let (height, rate) = (&scratch.height, &scratch.rate);
    let len = height.len();
    // A pair is synthesised where its buffer is allocated (see `CascadeField::new`).
    let transform = |(i, dst): (usize, &mut Vec<Complex32>)| {
        let pair = FieldPair::ALL[i];
        let source = match pair {
            FieldPair::VelocityXy | FieldPair::VelocityZ => rate,
            _ => height,
        };
        PAIR_SCRATCH.with_borrow_mut(|work| {
            // Every entry is written before it is read: no clearing needed.
            work.block.resize(len, Complex32::ZERO);
            work.transposed.resize(len, Complex32::ZERO);
            work.fft
                .resize(fft.get_inplace_scratch_len(), Complex32::ZERO);
            apply_filter(cs, pair, lambda, source, &mut work.block);
            // Rows: along k_x for every stored k_y; the unstored rows are zero and skipped.
            fft.process_with_scratch(&mut work.block, &mut work.fft);
            transpose_into_columns(&work.block, &mut work.transposed, dst, cs.n, cs.quarter);
            // Columns: along k_y for every x, giving the field at (x, y), x-major.
            fft.process_with_scratch(dst, &mut work.fft);
        });
    };
    let wanted = |(i, dst): &(usize, &mut Vec<Complex32>)| {
        !dst.is_empty() && (velocity || !FieldPair::VELOCITY.contains(&FieldPair::ALL[*i]))
    };
    if parallel {
        out.pairs
            .par_iter_mut()
            .enumerate()
            .filter(wanted)
            .for_each(transform);
        out.interleave_parallel();
    } else {
        out.pairs
            .iter_mut()
            .enumerate()
            .filter(wanted)
            .for_each(transform);
        out.interleave();
    }
}

/// h̃ = h0·e^{−iωt} + conj(h0(−k))·e^{iωt} (waves travel toward +k) and
/// ∂h̃/∂t = i·ω·(conj(h0(−k))·e^{iωt} − h0·e^{−iωt}) on the stored entries. The unstored
/// columns of `height` and `rate` are zero from allocation and never written.
fn evolve(
    cs: &CascadeSpectrum,
    t: f64,
    velocity: bool,
    height: &mut [Complex32],
    rate: &mut [Complex32],
) {
    let n = cs.n;
    let q = cs.quarter;
    for r in 0..cs.rows() {
        let row = r * n;
        for mx in (0..=q).chain(n - q..n) {
            let i = row + mx;
            let omega = cs.omega[i];
            let (s, c) = sin_cos_f32(omega * t);
            let backward = Complex32::new(c, -s);
            let a = cs.h0[i] * backward;
            let b = cs.h0_minus_conj[i] * backward.conj();
            height[i] = a + b;
            if velocity {
                let d = b - a;
                let w = omega as f32;
                rate[i] = Complex32::new(-w * d.im, w * d.re);
            }
        }
    }
}

/// Writes the packed spectrum F + i·G of `pair` into `block`, from h̃ (or ∂h̃/∂t) in `source`.
///
/// With D = Σ i·(k/|k|)·h̃·e^{ik·x} — the sign for which x0 + D is the trochoidal orbit of
/// linear theory, crests sharpened and J < 1 under them — the filters are D_x: i·λ·k̂_x,
/// D_y: i·λ·k̂_y, ∂h/∂x: i·k_x, ∂h/∂y: i·k_y, ∂D_x/∂x: −λ·k_x·k̂_x, ∂D_y/∂y: −λ·k_y·k̂_y,
/// ∂D_x/∂y: −λ·k_x·k̂_y; the velocities apply the displacement filters to ∂h̃/∂t.
fn apply_filter(
    cs: &CascadeSpectrum,
    pair: FieldPair,
    lambda: f32,
    source: &[Complex32],
    block: &mut [Complex32],
) {
    let entries = block
        .iter_mut()
        .zip(source)
        .zip(cs.kx.iter().zip(&cs.ky).zip(&cs.inv_k));
    // One monomorphic loop per pair, so that each vectorises.
    macro_rules! filtered {
        (|$kx:ident, $ky:ident, $ik:ident| $filter:expr) => {
            for ((dst, &h), ((&$kx, &$ky), &$ik)) in entries {
                let f: Complex32 = $filter;
                *dst = f * h;
            }
        };
    }
    match pair {
        FieldPair::Displacement | FieldPair::VelocityXy => {
            filtered!(|kx, ky, ik| Complex32::new(-lambda * ky * ik, lambda * kx * ik))
        }
        FieldPair::HeightShear => {
            filtered!(|kx, ky, ik| Complex32::new(1.0, -lambda * kx * ky * ik))
        }
        FieldPair::Slope => filtered!(|kx, ky, ik| {
            let _ = ik;
            Complex32::new(-ky, kx)
        }),
        FieldPair::Stretch => {
            filtered!(|kx, ky, ik| Complex32::new(-lambda * kx * kx * ik, -lambda * ky * ky * ik))
        }
        FieldPair::VelocityZ => {
            for (dst, &h) in block.iter_mut().zip(source) {
                *dst = h;
            }
        }
    }
}

/// Transposes the `rows × n` block (stored rows k_y, columns x) into the `n × n` x-major
/// `dst`, putting compact row r at k_y index r (r ≤ q) or n − rows + r, and zeroing the
/// unstored k_y in between. The transpose crate's cache-oblivious kernel goes through the
/// contiguous `n × rows` `tmp` first: a direct strided scatter into rows of n = 256 complex
/// (2 KiB apart) thrashes a handful of L1 sets.
fn transpose_into_columns(
    block: &[Complex32],
    tmp: &mut [Complex32],
    dst: &mut [Complex32],
    n: usize,
    q: usize,
) {
    let rows = 2 * q + 1;
    transpose::transpose(block, tmp, n, rows);
    for (src, col) in tmp.chunks_exact(rows).zip(dst.chunks_exact_mut(n)) {
        col[..=q].copy_from_slice(&src[..=q]);
        col[q + 1..n - q].fill(Complex32::ZERO);
        col[n - q..].copy_from_slice(&src[q + 1..]);
    }
}
