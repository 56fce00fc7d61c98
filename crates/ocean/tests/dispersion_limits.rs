//! Eq. (2): finite-depth gravity-capillary dispersion and its derivative.

use aeolus_ocean::Dispersion;

const G: f64 = 9.81;

#[test]
fn deep_water_limit_is_omega_squared_equals_g_k() {
    let d = Dispersion::new(G, 5000.0, 0.0, 1025.0);
    for k in [0.01, 0.1, 1.0, 10.0] {
        let w = d.omega(k);
        assert!((w * w - G * k).abs() / (G * k) < 1e-12, "k = {k}");
        // Group velocity is half the phase velocity in deep water.
        assert!(
            (d.d_omega_dk(k) - 0.5 * w / k).abs() / (w / k) < 1e-9,
            "k = {k}"
        );
    }
}

#[test]
fn shallow_water_limit_is_non_dispersive() {
    let depth = 2.0;
    let d = Dispersion::new(G, depth, 0.0, 1025.0);
    for k in [1e-4, 1e-3, 5e-3] {
        let c = (G * depth).sqrt();
        // tanh x = x − x³/3 + …: the relative error of ω ≈ k√(gD) is (kD)²/6.
        let bound = (k * depth).powi(2) / 6.0 * 1.01 + 1e-14;
        assert!((d.omega(k) / k - c).abs() / c < bound, "k = {k}");
        assert!(
            (d.d_omega_dk(k) - c).abs() / c < 3.0 * bound + 1e-12,
            "k = {k}"
        );
    }
}

#[test]
fn capillary_term_sets_the_minimum_phase_speed() {
    let (sigma, rho) = (0.074, 1025.0);
    let d = Dispersion::new(G, 150.0, sigma, rho);
    // Deep water: c² = g/k + (σ/ρ)k, minimal at k_m = √(ρg/σ), where c_min = (4gσ/ρ)^{1/4}
    // (≈ 0.23 m/s, at λ ≈ 1.7 cm) and gravity and tension contribute equally: ω² = 2gk.
    let k_m = (rho * G / sigma).sqrt();
    let c_min = (4.0 * G * sigma / rho).powf(0.25);
    assert!((d.omega(k_m) / k_m - c_min).abs() / c_min < 1e-12);
    assert!((d.omega(k_m).powi(2) - 2.0 * G * k_m).abs() / (2.0 * G * k_m) < 1e-12);
    for f in [0.8, 0.95, 1.05, 1.25] {
        assert!(d.omega(f * k_m) / (f * k_m) > c_min);
    }
    // Where it does not matter (λ = 10 m) tension changes ω by less than 1e-5.
    let plain = Dispersion::new(G, 150.0, 0.0, rho);
    let k = 2.0 * std::f64::consts::PI / 10.0;
    assert!((d.omega(k) - plain.omega(k)).abs() / plain.omega(k) < 1e-5);
}

#[test]
fn derivative_matches_central_differences() {
    let d = Dispersion::new(G, 20.0, 0.074, 1025.0);
    let mut k = 1e-4;
    while k < 2e3 {
        let h = 1e-5 * k;
        let fd = (d.omega(k + h) - d.omega(k - h)) / (2.0 * h);
        let rel = (d.d_omega_dk(k) - fd).abs() / fd;
        assert!(rel < 1e-7, "k = {k}: {} vs {fd}", d.d_omega_dk(k));
        k *= 1.3;
    }
}
