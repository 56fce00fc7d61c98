//! Directional spreading D(ω, θ): Hasselmann's function with swell elongation, eq. (10)-(13).

use std::f64::consts::PI;

/// Eq. (11): Ramanujan's approximation of Γ(s+1) = √π·(s/e)^s·(8s³ + 4s² + s + 1/30)^{1/6}.
pub fn ramanujan_gamma(s: f64) -> f64 {
    PI.sqrt() * (s / std::f64::consts::E).powf(s) * ramanujan_poly(s).powf(1.0 / 6.0)
}

fn ramanujan_poly(s: f64) -> f64 {
    8.0 * s * s * s + 4.0 * s * s + s + 1.0 / 30.0
}

/// The normalisation of eq. (10), 2^{2s−1}/π · Γ²(s+1)/Γ(2s+1), with both Γ from eq. (11).
///
/// Substituting eq. (11) the powers (s/e)^{2s} and (2s/e)^{2s} cancel against 2^{2s}
/// exactly, leaving P(s)^{1/3} / (2√π·P(2s)^{1/6}) with P the polynomial of eq. (11). This is
/// the same number as eq. (10) with eq. (11), but it neither overflows nor underflows for
/// large s (where (s/e)^s alone would exceed f64 near s = 140).
pub fn hasselmann_normalisation(s: f64) -> f64 {
    ramanujan_poly(s).cbrt() / (2.0 * PI.sqrt() * ramanujan_poly(2.0 * s).powf(1.0 / 6.0))
}

/// Eq. (12): Hasselmann's spreading exponent s(ω), dimensionless.
///
/// s = 6.97·(ω/ω_p)^4.06 at and below the peak, 9.77·(ω/ω_p)^μ above it, with
/// μ = −2.33 − 1.45·(U10·ω_p/g − 1.17).
pub fn hasselmann_exponent(omega: f64, omega_p: f64, wind_speed: f64, gravity: f64) -> f64 {
    let r = omega / omega_p;
    if omega <= omega_p {
        6.97 * r.powf(4.06)
    } else {
        let mu = -2.33 - 1.45 * (wind_speed * omega_p / gravity - 1.17);
        9.77 * r.powf(mu)
    }
}

/// Eq. (13): the swell elongation s_ξ = 16·tanh(ω/ω_p)·ξ², added to s.
pub fn swell_elongation(omega: f64, omega_p: f64, swell: f64) -> f64 {
    16.0 * (omega / omega_p).tanh() * swell * swell
}

/// Eq. (10): D(θ; s) = N(s)·|cos((θ − θ_p)/2)|^{2s}, 1/rad, normalised over θ ∈ [−π, π].
pub fn hasselmann(theta: f64, theta_p: f64, s: f64) -> f64 {
    hasselmann_normalisation(s) * ((theta - theta_p) * 0.5).cos().abs().powf(2.0 * s)
}

/// The spreading of a sea: D(ω, θ) with the exponent of eq. (12) plus the swell term (13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spreading {
    /// Peak angular frequency ω_p, rad/s.
    pub omega_p: f64,
    /// Wind speed U10, m/s.
    pub wind_speed: f64,
    /// Wind direction θ_p, rad from +x.
    pub wind_direction: f64,
    /// Swell factor ξ ∈ [0, 1].
    pub swell: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
}

impl Spreading {
    /// The total exponent s(ω) + s_ξ(ω).
    pub fn exponent(&self, omega: f64) -> f64 {
        hasselmann_exponent(omega, self.omega_p, self.wind_speed, self.gravity)
            + swell_elongation(omega, self.omega_p, self.swell)
    }

    /// D(ω, θ), 1/rad, for a wave of frequency `omega` travelling toward `theta` (rad from +x).
    pub fn density(&self, omega: f64, theta: f64) -> f64 {
        hasselmann(theta, self.wind_direction, self.exponent(omega))
    }
}
