//! Non-directional wave spectra S(ω): Pierson-Moskowitz, JONSWAP and TMA, eq. (6)-(9).

use crate::{OceanParams, SpectrumKind};

/// Phillips' constant of the Pierson-Moskowitz spectrum, eq. (6).
pub const PM_ALPHA: f64 = 8.1e-3;
/// JONSWAP peak enhancement factor γ, eq. (7).
pub const JONSWAP_GAMMA: f64 = 3.3;

/// Eq. (6): S_PM(ω) = α·g²/ω⁵ · exp(−5/4·(ω_p/ω)⁴), m²·s/rad.
pub fn pierson_moskowitz(omega: f64, alpha: f64, omega_p: f64, gravity: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let r = omega_p / omega;
    alpha * gravity * gravity / omega.powi(5) * (-1.25 * r * r * r * r).exp()
}

/// Eq. (7): S_J(ω) = S_PM(ω; α, ω_p) · γ^r, with r = exp(−(ω−ω_p)²/(2σ²ω_p²)) and
/// σ = 0.07 below the peak, 0.09 above it.
pub fn jonswap(omega: f64, alpha: f64, omega_p: f64, gravity: f64) -> f64 {
    let sigma = if omega <= omega_p { 0.07 } else { 0.09 };
    let d = omega - omega_p;
    let r = (-d * d / (2.0 * sigma * sigma * omega_p * omega_p)).exp();
    pierson_moskowitz(omega, alpha, omega_p, gravity) * JONSWAP_GAMMA.powf(r)
}

/// Eq. (8): the Kitaigorodskii depth attenuation Φ(ω, D), with ω_h = ω·√(D/g).
///
/// As printed, eq. (8) has two branches, ω_h²/2 for ω_h ≤ 1 and 1 − ½(2 − ω_h)² above, so
/// that Φ would fall again beyond ω_h = 2 and turn negative beyond 2 + √2. Kitaigorodskii's
/// function (and every TMA implementation) has a third branch, Φ = 1 for ω_h > 2: deep water
/// is not attenuated. That is what is implemented here.
pub fn kitaigorodskii(omega: f64, depth: f64, gravity: f64) -> f64 {
    let wh = omega * (depth / gravity).sqrt();
    if wh <= 1.0 {
        0.5 * wh * wh
    } else if wh <= 2.0 {
        1.0 - 0.5 * (2.0 - wh) * (2.0 - wh)
    } else {
        1.0
    }
}

/// A non-directional spectrum with its parameters derived from the sea state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spectrum {
    /// Which spectrum.
    pub kind: SpectrumKind,
    /// Energy scale α (dimensionless): 8.1e-3 for PM, 0.076·χ^−0.22 for JONSWAP/TMA.
    pub alpha: f64,
    /// Peak angular frequency ω_p, rad/s.
    pub omega_p: f64,
    /// Depth D, m (TMA only).
    pub depth: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
}

impl Spectrum {
    /// Derives α and ω_p from wind speed, fetch and depth as eq. (6)-(7) define them.
    ///
    /// PM: ω_p = 0.855·g/U10. JONSWAP and TMA: χ = g·F/U10², α = 0.076·χ^−0.22,
    /// ν = 3.5·χ^−0.33, ω_p = 2π·g·ν/U10.
    pub fn from_params(params: &OceanParams) -> Self {
        let g = params.gravity;
        let u = params.wind_speed;
        let (alpha, omega_p) = match params.spectrum {
            SpectrumKind::PiersonMoskowitz => (PM_ALPHA, 0.855 * g / u),
            SpectrumKind::Jonswap | SpectrumKind::Tma => {
                let chi = g * params.fetch / (u * u);
                let nu = 3.5 * chi.powf(-0.33);
                (
                    0.076 * chi.powf(-0.22),
                    2.0 * std::f64::consts::PI * g * nu / u,
                )
            }
        };
        Self {
            kind: params.spectrum,
            alpha,
            omega_p,
            depth: params.depth,
            gravity: g,
        }
    }

    /// Spectral density S(ω), m²·s/rad.
    pub fn density(&self, omega: f64) -> f64 {
        let g = self.gravity;
        match self.kind {
            SpectrumKind::PiersonMoskowitz => pierson_moskowitz(omega, self.alpha, self.omega_p, g),
            SpectrumKind::Jonswap => jonswap(omega, self.alpha, self.omega_p, g),
            SpectrumKind::Tma => {
                jonswap(omega, self.alpha, self.omega_p, g) * kitaigorodskii(omega, self.depth, g)
            }
        }
    }

    /// Peak period T_p = 2π/ω_p, s.
    pub fn peak_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega_p
    }

    /// Zeroth moment m0 = ∫ S(ω) dω, m².
    ///
    /// Simpson's rule in u = ln(ω/ω_p) over [ω_p/10, 100·ω_p] (below, the exponential factor
    /// is < e^−12000), plus the ω⁻⁵ tail above in closed form, α·g²/(4·Ω⁴), where γ^r and Φ
    /// are 1 to double precision (for TMA, whenever 100·ω_p·√(D/g) > 2).
    pub fn m0(&self) -> f64 {
        let (lo, hi) = (0.1f64.ln(), 100f64.ln());
        let n = 4000;
        let h = (hi - lo) / n as f64;
        let f = |u: f64| {
            let w = self.omega_p * u.exp();
            self.density(w) * w
        };
        let mut sum = f(lo) + f(hi);
        for i in 1..n {
            let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += weight * f(lo + i as f64 * h);
        }
        let top = 100.0 * self.omega_p;
        let tail = self.alpha * self.gravity * self.gravity / (4.0 * top.powi(4));
        sum * h / 3.0 + tail
    }

    /// Significant wave height H_s = 4·√m0, m.
    pub fn significant_wave_height(&self) -> f64 {
        4.0 * self.m0().sqrt()
    }
}
