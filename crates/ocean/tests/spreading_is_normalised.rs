//! Hasselmann directional spreading, eq. (10)-(13), and Ramanujan's Γ, eq. (11).

use std::f64::consts::PI;

use aeolus_ocean::spreading::{
    hasselmann, hasselmann_exponent, hasselmann_normalisation, ramanujan_gamma, swell_elongation,
};

/// Periodic trapezoid over θ ∈ [−π, π): spectrally accurate for smooth periodic integrands.
fn integrate_theta(f: impl Fn(f64) -> f64) -> f64 {
    let n = 20_000;
    let h = 2.0 * PI / n as f64;
    (0..n).map(|i| f(-PI + i as f64 * h)).sum::<f64>() * h
}

#[test]
fn spreading_integrates_to_one_within_the_gamma_approximation_error() {
    // Ramanujan's formula errs most at small s; for s ≥ 1 the normalisation errs by < 1.1e-3
    // (its exact value at s = 1 is 1/π; eq. 11 gives 0.31863).
    let mut worst: f64 = 0.0;
    for i in 0..=99 {
        let s = 1.0 + i as f64;
        for theta_p in [0.0, 1.0, -2.5] {
            let total = integrate_theta(|t| hasselmann(t, theta_p, s));
            worst = worst.max((total - 1.0).abs());
        }
    }
    assert!(worst < 1.1e-3, "worst |∫D dθ − 1| = {worst:e}");
    assert!(
        worst > 0.0,
        "the approximation is not exact; a zero error means a wrong test"
    );
}

#[test]
fn normalisation_equals_eq_10_with_eq_11_substituted() {
    for i in 1..=60 {
        let s = 0.5 * i as f64;
        let direct =
            2f64.powf(2.0 * s - 1.0) / PI * ramanujan_gamma(s).powi(2) / ramanujan_gamma(2.0 * s);
        let rel = (hasselmann_normalisation(s) - direct).abs() / direct;
        assert!(
            rel < 1e-12,
            "s = {s}: {} vs {direct}",
            hasselmann_normalisation(s)
        );
    }
}

#[test]
fn ramanujan_gamma_matches_factorials_and_half_integers() {
    let mut factorial = 1.0;
    for n in 1..=20 {
        factorial *= n as f64;
        let rel = (ramanujan_gamma(n as f64) - factorial).abs() / factorial;
        // Ramanujan's error is 2.8e-4 at Γ(2) and falls roughly as 1/s⁴.
        assert!(
            rel < 3e-4 / (n as f64).powi(3),
            "Γ({}) rel err {rel:e}",
            n + 1
        );
    }
    // Γ(3/2) = √π/2.
    let rel = (ramanujan_gamma(0.5) - PI.sqrt() / 2.0).abs() / (PI.sqrt() / 2.0);
    assert!(rel < 1.6e-3, "Γ(3/2) rel err {rel:e}");
}

#[test]
fn hasselmann_exponent_follows_eq_12() {
    let (wp, u, g) = (1.2, 8.0, 9.81);
    assert!((hasselmann_exponent(wp, wp, u, g) - 6.97).abs() < 1e-12);
    assert!((hasselmann_exponent(0.5 * wp, wp, u, g) - 6.97 * 0.5f64.powf(4.06)).abs() < 1e-12);
    let mu = -2.33 - 1.45 * (u * wp / g - 1.17);
    assert!((hasselmann_exponent(2.0 * wp, wp, u, g) - 9.77 * 2f64.powf(mu)).abs() < 1e-12);
    // Waves are most aligned with the wind near the peak.
    assert!(hasselmann_exponent(3.0 * wp, wp, u, g) < hasselmann_exponent(1.01 * wp, wp, u, g));
}

#[test]
fn swell_narrows_the_spreading() {
    assert_eq!(swell_elongation(1.0, 1.0, 0.0), 0.0);
    assert!((swell_elongation(1.0, 1.0, 1.0) - 16.0 * 1f64.tanh()).abs() < 1e-12);
    // A larger exponent puts more energy within ±30° of the wind.
    let share = |s: f64| {
        integrate_theta(|t| {
            if t.abs() < PI / 6.0 {
                hasselmann(t, 0.0, s)
            } else {
                0.0
            }
        })
    };
    assert!(share(6.97 + 16.0 * 1f64.tanh()) > share(6.97) + 0.1);
}

#[test]
fn spreading_is_symmetric_about_the_wind_and_smallest_against_it() {
    for s in [1.0, 5.0, 20.0] {
        let d = |t: f64| hasselmann(t, 0.7, s);
        assert!((d(0.7 + 0.4) - d(0.7 - 0.4)).abs() < 1e-12);
        assert!(d(0.7 + PI) < 1e-12 && d(0.7) > d(0.7 + 1.0));
    }
}
