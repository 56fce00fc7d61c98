//! The non-directional spectra against closed forms, independent quadrature and textbook
//! relations (eq. 6-9).

use aeolus_ocean::spectrum::{jonswap, kitaigorodskii, pierson_moskowitz};
use aeolus_ocean::{OceanParams, Spectrum, SpectrumKind};

const G: f64 = 9.81;

fn spectrum(kind: SpectrumKind, wind_speed: f64, fetch: f64, depth: f64) -> Spectrum {
    Spectrum::from_params(&OceanParams {
        spectrum: kind,
        wind_speed,
        fetch,
        depth,
        ..OceanParams::default()
    })
}

/// Plain trapezoid on a uniform grid in ω over (0, ω_max], plus the ω⁻⁵ tail: independent of
/// the log-grid Simpson rule inside `Spectrum::m0`.
fn trapezoid_m0(s: &Spectrum) -> f64 {
    let top = 60.0 * s.omega_p;
    let n = 2_000_000;
    let h = top / n as f64;
    let mut sum = 0.5 * s.density(top);
    for i in 1..n {
        sum += s.density(i as f64 * h);
    }
    sum * h + s.alpha * G * G / (4.0 * top.powi(4))
}

#[test]
fn pierson_moskowitz_m0_equals_its_closed_form() {
    for u in [3.0, 6.0, 12.0, 25.0] {
        let s = spectrum(SpectrumKind::PiersonMoskowitz, u, 5000.0, 150.0);
        // ∫ α g² ω⁻⁵ exp(−5/4 (ω_p/ω)⁴) dω = α g² / (5 ω_p⁴), with u = (ω_p/ω)⁴.
        let exact = s.alpha * G * G / (5.0 * s.omega_p.powi(4));
        let rel = (s.m0() - exact).abs() / exact;
        assert!(
            rel < 1e-8,
            "U10 = {u}: m0 {} vs {exact} (rel {rel:e})",
            s.m0()
        );
    }
}

#[test]
fn pierson_moskowitz_hs_follows_the_textbook_relation() {
    // H_s ≈ 0.21·U10²/g for a fully developed sea (e.g. Holthuijsen, Waves in Oceanic and
    // Coastal Waters, 2007; the exact PM value is 0.2202).
    for u in [5.0, 10.0, 20.0] {
        let s = spectrum(SpectrumKind::PiersonMoskowitz, u, 5000.0, 150.0);
        let textbook = 0.21 * u * u / G;
        let rel = (s.significant_wave_height() - textbook).abs() / textbook;
        assert!(
            rel < 0.05,
            "U10 = {u}: Hs {} vs {textbook}",
            s.significant_wave_height()
        );
    }
}

#[test]
fn jonswap_and_tma_m0_match_independent_quadrature() {
    for (kind, u, fetch, depth) in [
        (SpectrumKind::Jonswap, 6.0, 5000.0, 150.0),
        (SpectrumKind::Jonswap, 15.0, 100_000.0, 150.0),
        (SpectrumKind::Tma, 4.0, 5000.0, 150.0),
        (SpectrumKind::Tma, 15.0, 100_000.0, 8.0),
    ] {
        let s = spectrum(kind, u, fetch, depth);
        let reference = trapezoid_m0(&s);
        let rel = (s.m0() - reference).abs() / reference;
        assert!(
            rel < 1e-5,
            "{kind:?} U10={u} F={fetch} D={depth}: {} vs {reference}",
            s.m0()
        );
    }
}

#[test]
fn jonswap_and_tma_peak_at_omega_p() {
    for kind in [
        SpectrumKind::PiersonMoskowitz,
        SpectrumKind::Jonswap,
        SpectrumKind::Tma,
    ] {
        let s = spectrum(kind, 8.0, 20_000.0, 150.0);
        let (mut best, mut arg) = (0.0, 0.0);
        for i in 1..200_000 {
            let w = s.omega_p * (0.5 + 1.5 * i as f64 / 200_000.0);
            if s.density(w) > best {
                best = s.density(w);
                arg = w;
            }
        }
        let rel = (arg - s.omega_p).abs() / s.omega_p;
        assert!(rel < 1e-4, "{kind:?}: peak at {arg}, ω_p = {}", s.omega_p);
    }
}

#[test]
fn jonswap_parameters_follow_eq_7() {
    let s = spectrum(SpectrumKind::Jonswap, 10.0, 50_000.0, 150.0);
    let chi: f64 = G * 50_000.0 / 100.0;
    assert!((s.alpha - 0.076 * chi.powf(-0.22)).abs() < 1e-15);
    let omega_p = 2.0 * std::f64::consts::PI * G * 3.5 * chi.powf(-0.33) / 10.0;
    assert!((s.omega_p - omega_p).abs() < 1e-12);
    // The peak enhancement: at ω_p, S_J / S_PM(same α, ω_p) = γ = 3.3.
    let ratio =
        jonswap(omega_p, s.alpha, omega_p, G) / pierson_moskowitz(omega_p, s.alpha, omega_p, G);
    assert!((ratio - 3.3).abs() < 1e-12);
}

#[test]
fn tma_never_exceeds_jonswap_and_equals_it_in_deep_water() {
    for depth in [2.0, 10.0, 40.0, 150.0] {
        let j = spectrum(SpectrumKind::Jonswap, 8.0, 20_000.0, depth);
        let t = spectrum(SpectrumKind::Tma, 8.0, 20_000.0, depth);
        for i in 1..5000 {
            let w = 0.002 * i as f64;
            assert!(t.density(w) <= j.density(w), "D={depth} ω={w}");
            // Deep water for this frequency: ω_h = ω·√(D/g) > 2.
            if w * (depth / G).sqrt() > 2.0 {
                assert_eq!(t.density(w), j.density(w), "D={depth} ω={w}");
            }
        }
    }
    // At the default 150 m the whole energetic range is deep: m0 agrees to 1e-6.
    let j = spectrum(SpectrumKind::Jonswap, 6.0, 5000.0, 150.0);
    let t = spectrum(SpectrumKind::Tma, 6.0, 5000.0, 150.0);
    assert!((t.m0() - j.m0()).abs() / j.m0() < 1e-6);
}

#[test]
fn kitaigorodskii_is_continuous_bounded_and_saturates() {
    let phi = |wh: f64| kitaigorodskii(wh * (10.0 / G).sqrt().recip(), 10.0, G);
    assert!((phi(1.0 - 1e-9) - phi(1.0 + 1e-9)).abs() < 1e-8);
    assert!((phi(2.0 - 1e-9) - phi(2.0 + 1e-9)).abs() < 1e-8);
    assert!((phi(1.0) - 0.5).abs() < 1e-12);
    assert!((phi(0.5) - 0.125).abs() < 1e-12);
    for i in 0..1000 {
        let wh = 0.01 * i as f64;
        assert!((0.0..=1.0).contains(&phi(wh)));
    }
    // As printed, eq. (8) would give 1 − ½(2 − 3)² = 0.5 at ω_h = 3: deep water must be 1.
    assert_eq!(phi(3.0), 1.0);
}
