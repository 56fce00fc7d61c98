//! The time-invariant part of the sea: initial amplitudes h0(k) of every cascade.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rustfft::num_complex::Complex32;

use crate::{CascadeBand, Dispersion, OceanError, OceanParams, Spectrum, Spreading, cascade_bands};

/// One regular (monochromatic) wave, h = A·cos(k·x − ω·t + φ), on a cascade's grid.
///
/// Used for seakeeping-style validation (a single known wave) and for tests of the
/// synthesis itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaveMode {
    /// Index of the cascade that holds the wave.
    pub cascade: usize,
    /// Wave-number index along x: k_x = 2π·mx/L. Any sign.
    pub mx: i32,
    /// Wave-number index along y: k_y = 2π·my/L. Any sign.
    pub my: i32,
    /// Amplitude A, m.
    pub amplitude: f64,
    /// Phase φ, rad.
    pub phase: f64,
}

/// Initial spectrum of one cascade, stored for the rows that can hold energy.
///
/// The band of a cascade lies inside |m_x|, |m_y| ≤ N/4 (see [`crate::cascade`]), so only the
/// rows m_y ∈ [0, N/4] ∪ [3N/4, N) (FFT order) and, in them, the same columns are stored and
/// evolved; the other rows are known zeros that the first FFT pass skips.
#[derive(Clone, Debug)]
pub struct CascadeSpectrum {
    /// The wave-number band.
    pub band: CascadeBand,
    /// Grid size N.
    pub n: usize,
    /// N/4: rows and columns with |m| ≤ quarter are stored.
    pub(crate) quarter: usize,
    /// h0(k), compact layout (row r, column m_x), `rows() × n` entries.
    pub(crate) h0: Vec<Complex32>,
    /// conj(h0(−k)) at the same positions.
    pub(crate) h0_minus_conj: Vec<Complex32>,
    /// ω(k), rad/s, eq. (2).
    pub(crate) omega: Vec<f64>,
    /// k_x, rad/m.
    pub(crate) kx: Vec<f32>,
    /// k_y, rad/m.
    pub(crate) ky: Vec<f32>,
    /// 1/|k|, m/rad (0 at k = 0).
    pub(crate) inv_k: Vec<f32>,
    /// Σ S(k)·Δk² over the band: the variance this cascade is built to carry, m².
    pub m0: f64,
}

/// How far one cascade's waves can move the surface ([`CascadeSpectrum::reach`]): every
/// field is a filtered sum of the same modes, so each is bounded by the height bound times
/// its filter's largest gain over the modes that carry energy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeReach {
    /// Bound on |h|, m: the sum of the modes' amplitudes.
    pub height: f64,
    /// Largest ω of a mode with energy, rad/s (the velocities' gain).
    pub omega: f64,
    /// Largest |k| of a mode with energy, rad/m (the slopes' gain).
    pub wave_number: f64,
}

impl CascadeReach {
    /// Whether a cascade of this reach, at choppiness λ, is too faint for the surface
    /// queries to read: it can never add more than [`QUIET_HEIGHT`] of height or horizontal
    /// displacement, [`QUIET_SPEED`] of particle velocity, or [`QUIET_SLOPE`] of slope,
    /// anywhere. The queries already err by about as much (see
    /// [`crate::INVERSION_TOLERANCE`]), and such a cascade would cost a quarter of a
    /// four-cascade query: the 300 m cascade of the compact sea at U10 = 6 m/s and 5 km of
    /// fetch, for example, whose waves are longer than that fetch raises (0.65 mm at most).
    pub fn is_quiet(&self, choppiness: f64) -> bool {
        let gain = choppiness.abs().max(1.0);
        self.height * gain <= QUIET_HEIGHT
            && self.height * gain * self.omega <= QUIET_SPEED
            && self.height * self.wave_number <= QUIET_SLOPE
    }
}

/// Most height or horizontal displacement a quiet cascade can add, m ([`CascadeReach::is_quiet`]).
pub const QUIET_HEIGHT: f64 = 1e-3;
/// Most particle velocity a quiet cascade can add, m/s: about what the queries' origin
/// tolerance already allows on the peak waves of a moderate sea.
pub const QUIET_SPEED: f64 = 2e-3;
/// Most slope a quiet cascade can add (0.06°).
pub const QUIET_SLOPE: f64 = 1e-3;

/// Signed wave-number index of FFT position `m` on an `n` grid.
fn signed(m: usize, n: usize) -> i64 {
    if m < n / 2 {
        m as i64
    } else {
        m as i64 - n as i64
    }
}

impl CascadeSpectrum {
    fn empty(band: CascadeBand, n: usize) -> Self {
        let quarter = n / 4;
        let rows = 2 * quarter + 1;
        let len = rows * n;
        let dk = band.dk();
        let mut s = Self {
            band,
            n,
            quarter,
            h0: vec![Complex32::ZERO; len],
            h0_minus_conj: vec![Complex32::ZERO; len],
            omega: vec![0.0; len],
            kx: vec![0.0; len],
            ky: vec![0.0; len],
            inv_k: vec![0.0; len],
            m0: 0.0,
        };
        for r in 0..rows {
            let my = s.row_index(r);
            for mx in 0..n {
                let i = r * n + mx;
                let kx = dk * signed(mx, n) as f64;
                let ky = dk * signed(my, n) as f64;
                let k = kx.hypot(ky);
                s.kx[i] = kx as f32;
                s.ky[i] = ky as f32;
                s.inv_k[i] = if k > 0.0 { (1.0 / k) as f32 } else { 0.0 };
            }
        }
        s
    }

    /// The most this cascade's waves can add to the surface anywhere, at any time: its
    /// height, |h| ≤ Σ_k |h̃(k, t)| ≤ Σ_k |h0(k)| + |h0(−k)| (time-invariant), and the
    /// other fields from it by their filters' largest gains (see [`CascadeReach`]).
    pub fn reach(&self) -> CascadeReach {
        let (mut height, mut omega, mut k) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..self.h0.len() {
            let a = f64::from(self.h0[i].norm()) + f64::from(self.h0_minus_conj[i].norm());
            if a > 0.0 {
                height += a;
                omega = omega.max(self.omega[i]);
                k = k.max(f64::from(self.kx[i]).hypot(f64::from(self.ky[i])));
            }
        }
        CascadeReach {
            height,
            omega,
            wave_number: k,
        }
    }

    /// Number of stored rows, N/2 + 1.
    pub fn rows(&self) -> usize {
        2 * self.quarter + 1
    }

    /// FFT row index m_y of compact row `r`.
    pub(crate) fn row_index(&self, r: usize) -> usize {
        if r <= self.quarter {
            r
        } else {
            self.n - (self.rows() - r)
        }
    }

    /// Compact row of FFT row `my`, if it is stored.
    fn compact_row(&self, my: usize) -> Option<usize> {
        if my <= self.quarter {
            Some(my)
        } else if my >= self.n - self.quarter {
            Some(self.rows() - (self.n - my))
        } else {
            None
        }
    }

    /// Fills conj(h0(−k)) from h0.
    fn fill_partners(&mut self) {
        let n = self.n;
        for r in 0..self.rows() {
            let my = self.row_index(r);
            let rm = self
                .compact_row((n - my) % n)
                .expect("the stored rows are symmetric about 0");
            for mx in 0..n {
                let partner = self.h0[rm * n + (n - mx) % n];
                self.h0_minus_conj[r * n + mx] = partner.conj();
            }
        }
    }

    /// Whether column `mx` can hold energy.
    pub(crate) fn column_stored(&self, mx: usize) -> bool {
        mx <= self.quarter || mx >= self.n - self.quarter
    }

    /// The full N×N height spectrum h̃(k, t) = h0(k)·e^{−iωt} + conj(h0(−k))·e^{iωt}, row-major
    /// in FFT order (index m_y·N + m_x), written into `out` (resized).
    ///
    /// Its inverse FFT is the (real) height field of this cascade at time `t`: it is Hermitian,
    /// h̃(−k) = conj(h̃(k)), by construction. The synthesis uses a faster packed path; this is
    /// the plain definition, for diagnostics and tests.
    pub fn height_spectrum(&self, t: f64, out: &mut Vec<Complex32>) {
        let n = self.n;
        out.clear();
        out.resize(n * n, Complex32::ZERO);
        for r in 0..self.rows() {
            let my = self.row_index(r);
            for mx in 0..n {
                let i = r * n + mx;
                let (s, c) = (self.omega[i] * t).sin_cos();
                let forward = Complex32::new(c as f32, -s as f32);
                out[my * n + mx] = self.h0[i] * forward + self.h0_minus_conj[i] * forward.conj();
            }
        }
    }
}

/// The initial spectrum of every cascade: the ocean's model, built once from its parameters.
#[derive(Clone, Debug)]
pub struct OceanSpectrum {
    /// The parameters it was built from (validated).
    pub params: OceanParams,
    /// The non-directional spectrum with its derived α and ω_p.
    pub spectrum: Spectrum,
    /// One initial spectrum per cascade, coarsest first.
    pub cascades: Vec<CascadeSpectrum>,
}

impl OceanSpectrum {
    /// Builds the random sea of `params`: eq. (2), (5), (10)-(16) evaluated on every cascade.
    ///
    /// The directional wave-number spectrum is eq. (14), S(k) = S(ω)·D(ω, θ)·(dω/dk)/k, and the
    /// amplitudes follow eq. (16) with complex Gaussian R: h0(k) = ½·(ξ_r + i·ξ_i)·√(S(k)·Δk²).
    /// The ½ splits the amplitude of eq. (16) between h0(k) and its Hermitian partner so
    /// that, as eq. (4) requires, each wave vector contributes S(k)·Δk² to the variance.
    /// The Gaussians come from one ChaCha8 stream per cascade (stream = cascade index, key =
    /// seed), drawn in row-major grid order: the same seed gives the same sea on any machine.
    pub fn new(params: &OceanParams) -> Result<Self, OceanError> {
        params.validate()?;
        let spectrum = Spectrum::from_params(params);
        let spreading = Spreading {
            omega_p: spectrum.omega_p,
            wind_speed: params.wind_speed,
            wind_direction: params.wind_direction(),
            swell: params.swell,
            gravity: params.gravity,
        };
        let dispersion = dispersion_of(params);
        let n = params.grid;
        let mut cascades = Vec::with_capacity(params.cascade_sizes.len());
        for (c, band) in cascade_bands(params).into_iter().enumerate() {
            let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
            rng.set_stream(c as u64);
            let mut cs = CascadeSpectrum::empty(band, n);
            let dk2 = band.dk() * band.dk();
            let mut m0 = 0.0;
            for my in 0..n {
                let Some(r) = cs.compact_row(my) else {
                    continue;
                };
                for mx in 0..n {
                    if !cs.column_stored(mx) {
                        continue;
                    }
                    let i = r * n + mx;
                    let (kx, ky) = (cs.kx[i] as f64, cs.ky[i] as f64);
                    let k = kx.hypot(ky);
                    if !band.contains(k) {
                        continue;
                    }
                    let omega = dispersion.omega(k);
                    let s_k = spectrum.density(omega)
                        * spreading.density(omega, ky.atan2(kx))
                        * dispersion.d_omega_dk(k)
                        / k;
                    let xr: f64 = StandardNormal.sample(&mut rng);
                    let xi: f64 = StandardNormal.sample(&mut rng);
                    let amp = 0.5 * (s_k * dk2).sqrt();
                    cs.h0[i] = Complex32::new((xr * amp) as f32, (xi * amp) as f32);
                    cs.omega[i] = omega;
                    m0 += s_k * dk2;
                }
            }
            cs.m0 = m0;
            cs.fill_partners();
            cascades.push(cs);
        }
        Ok(Self {
            params: params.clone(),
            spectrum,
            cascades,
        })
    }

    /// A sea of regular waves only (no random spectrum): each [`WaveMode`] is one wave
    /// A·cos(k·x − ω(k)·t + φ) with ω from eq. (2).
    pub fn from_modes(params: &OceanParams, modes: &[WaveMode]) -> Result<Self, OceanError> {
        params.validate()?;
        let dispersion = dispersion_of(params);
        let n = params.grid;
        let mut cascades: Vec<CascadeSpectrum> = cascade_bands(params)
            .into_iter()
            .map(|band| CascadeSpectrum::empty(band, n))
            .collect();
        for (j, mode) in modes.iter().enumerate() {
            let Some(cs) = cascades.get_mut(mode.cascade) else {
                return Err(OceanError::invalid(
                    format!("modes[{j}].cascade"),
                    mode.cascade,
                    format!("a cascade index below {}", params.cascade_sizes.len()),
                ));
            };
            let q = (n / 4) as i32;
            if mode.mx.abs() > q || mode.my.abs() > q || (mode.mx == 0 && mode.my == 0) {
                return Err(OceanError::invalid(
                    format!("modes[{j}]"),
                    format!("(mx, my) = ({}, {})", mode.mx, mode.my),
                    format!("non-zero wave-number indices with |m| ≤ N/4 = {q}"),
                ));
            }
            if !mode.amplitude.is_finite() || !mode.phase.is_finite() {
                return Err(OceanError::invalid(
                    format!("modes[{j}].amplitude"),
                    mode.amplitude,
                    "a finite amplitude and phase",
                ));
            }
            let my = mode.my.rem_euclid(n as i32) as usize;
            let mx = mode.mx.rem_euclid(n as i32) as usize;
            let r = cs.compact_row(my).expect("|my| ≤ N/4 is stored");
            let i = r * n + mx;
            let k = (cs.kx[i] as f64).hypot(cs.ky[i] as f64);
            let (s, c) = mode.phase.sin_cos();
            cs.h0[i] += Complex32::new(
                (0.5 * mode.amplitude * c) as f32,
                (0.5 * mode.amplitude * s) as f32,
            );
            cs.omega[i] = dispersion.omega(k);
            cs.m0 += 0.5 * mode.amplitude * mode.amplitude;
        }
        for cs in &mut cascades {
            // The partner −k of a mode needs ω too, for its own evolution.
            let n = cs.n;
            for r in 0..cs.rows() {
                for mx in 0..n {
                    let i = r * n + mx;
                    let k = (cs.kx[i] as f64).hypot(cs.ky[i] as f64);
                    if k > 0.0 {
                        cs.omega[i] = dispersion.omega(k);
                    }
                }
            }
            cs.fill_partners();
        }
        Ok(Self {
            params: params.clone(),
            spectrum: Spectrum::from_params(params),
            cascades,
        })
    }

    /// Σ over cascades of the discretised spectrum's variance, m² (see [`CascadeSpectrum::m0`]).
    pub fn m0_discrete(&self) -> f64 {
        self.cascades.iter().map(|c| c.m0).sum()
    }
}

fn dispersion_of(params: &OceanParams) -> Dispersion {
    Dispersion::new(
        params.gravity,
        params.depth,
        params.surface_tension,
        params.water_density,
    )
}
