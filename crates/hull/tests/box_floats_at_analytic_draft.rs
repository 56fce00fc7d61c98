//! A box barge against Archimedes and the wall-sided stability formula.

use aeolus_hull::hydrostatics::{equilibrium_draft, hydrostatic_report, waterplane};
use aeolus_hull::mass::{MassDistribution, inertia_tensor};
use aeolus_hull::{BodyState, HullForceParams, HullForces, HullMesh, HullShape, Resolution, Wind};
use aeolus_ocean::FlatWater;
use glam::{DQuat, DVec3};

const RHO: f64 = 1025.0;
const G: f64 = 9.81;
const L: f64 = 10.0;
const B: f64 = 4.0;
const H: f64 = 2.0;

fn barge() -> HullMesh {
    HullShape::Box {
        length: L,
        beam: B,
        depth: H,
    }
    .mesh(Resolution {
        stations: 11,
        section_points: 24,
    })
    .unwrap()
}

fn forces(mesh: &HullMesh, state: &BodyState, cog: DVec3) -> aeolus_hull::HullWrench {
    HullForces::new().compute(
        mesh,
        cog,
        L,
        state,
        &FlatWater::default(),
        &Wind::default(),
        &HullForceParams::default(),
    )
}

#[test]
fn buoyancy_at_a_given_draft_is_rho_g_v() {
    let mesh = barge();
    for draft in [0.2, 0.77, 1.5] {
        let state = BodyState {
            position: DVec3::new(3.0, -7.0, -draft),
            ..Default::default()
        };
        let w = forces(&mesh, &state, DVec3::new(0.0, 0.0, 1.0));
        let archimedes = RHO * G * L * B * draft;
        assert!(
            (w.buoyancy.force.z - archimedes).abs() < 0.005 * archimedes,
            "T = {draft}: {}",
            w.buoyancy.force.z
        );
        assert!(
            w.buoyancy.force.x.abs() < 1e-6 * archimedes
                && w.buoyancy.force.y.abs() < 1e-6 * archimedes
        );
        // Upright and symmetric: no moment about a centre of gravity on the centreline.
        assert!(w.buoyancy.torque.length() < 1e-6 * archimedes);
    }
}

#[test]
fn the_equilibrium_draft_is_m_over_rho_l_b() {
    let mesh = barge();
    for mass in [5_000.0, 20_000.0, 60_000.0] {
        let draft = equilibrium_draft(&mesh, mass, &HullForceParams::default()).unwrap();
        let analytic = mass / (RHO * L * B);
        assert!(
            (draft - analytic).abs() < 0.01 * analytic,
            "m = {mass}: {draft} vs {analytic}"
        );
    }
    // Too heavy to float: a clear error, not a draft.
    let err =
        equilibrium_draft(&mesh, 2.0 * RHO * L * B * H, &HullForceParams::default()).unwrap_err();
    assert!(err.to_string().contains("sinks"), "{err}");
}

#[test]
fn the_righting_moment_follows_gm_at_small_angles_and_the_wall_sided_formula() {
    let mesh = barge();
    let mass = 20_000.0;
    let draft = mass / (RHO * L * B);
    let kg = 0.8;
    let volume = L * B * draft;
    let bm = B * B / (12.0 * draft);
    let gm = draft / 2.0 + bm - kg;
    assert!(gm > 0.0);
    let cog = DVec3::new(0.0, 0.0, kg);
    // Up to 10°: beyond tan φ = 2T/B (13.7° here) the bilge leaves the water and the
    // wall-sided formula no longer applies.
    for deg in [1.0f64, 2.0, 5.0, 8.0, 10.0] {
        let phi = deg.to_radians();
        // Heel about the waterline centre (0, 0, T): a wall-sided box keeps its volume.
        let q = DQuat::from_rotation_x(phi);
        let state = BodyState {
            position: -(q * DVec3::new(0.0, 0.0, draft)),
            orientation: q,
            ..Default::default()
        };
        let w = forces(&mesh, &state, cog);
        let righting = -w.buoyancy.torque.x;
        let small_angle = RHO * G * volume * gm * phi.sin();
        let wall_sided = RHO * G * volume * (gm + 0.5 * bm * phi.tan().powi(2)) * phi.sin();
        assert!(
            (righting - wall_sided).abs() < 0.005 * wall_sided,
            "{deg}°: {righting} vs {wall_sided}"
        );
        if deg <= 5.0 {
            assert!(
                (righting - small_angle).abs() < 0.05 * small_angle,
                "{deg}°: {righting} vs {small_angle}"
            );
        }
    }
}

#[test]
fn hydrostatics_report_matches_the_box_formulas() {
    let mesh = barge();
    let (mass, kg) = (20_000.0, 0.8);
    let cog = DVec3::new(0.0, 0.0, kg);
    let inertia = inertia_tensor(&mesh, mass, cog, MassDistribution::Solid);
    let r = hydrostatic_report(&mesh, mass, cog, inertia, &HullForceParams::default()).unwrap();
    let t = mass / (RHO * L * B);
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(r.volume_m3, L * B * H) < 1e-12);
    assert!(rel(r.waterplane_area_m2, L * B) < 1e-9);
    assert!(rel(r.kb_m, t / 2.0) < 1e-3);
    assert!(rel(r.gm_t_m, t / 2.0 + B * B / (12.0 * t) - kg) < 1e-3);
    assert!(rel(r.gm_l_m, t / 2.0 + L * L / (12.0 * t) - kg) < 1e-3);
    let heave = 2.0 * std::f64::consts::PI * (mass / (RHO * G * L * B)).sqrt();
    assert!(rel(r.heave_period_s, heave) < 1e-3);
    // Solid box about G (on the centreline, height kg): I_xx = m/12·(B² + H²) + m·(H/2 − kg)².
    let ixx = mass / 12.0 * (B * B + H * H) + mass * (H / 2.0 - kg).powi(2);
    assert!(rel(inertia.x_axis.x, ixx) < 1e-9);
    let wp = waterplane(&mesh, t);
    assert!(rel(wp.inertia_transverse, L * B.powi(3) / 12.0) < 1e-9);
    assert!(rel(wp.volume * RHO, mass) < 1e-3);
}

#[test]
fn a_dry_hull_feels_no_water_and_yaw_does_not_change_the_lift() {
    let mesh = barge();
    let above = BodyState {
        position: DVec3::new(0.0, 0.0, 0.5),
        ..Default::default()
    };
    let w = forces(&mesh, &above, DVec3::ZERO);
    assert_eq!(w.buoyancy.force, DVec3::ZERO);
    assert_eq!(w.wetted_area, 0.0);
    let reference = forces(
        &mesh,
        &BodyState {
            position: DVec3::new(0.0, 0.0, -0.6),
            ..Default::default()
        },
        DVec3::ZERO,
    );
    for yaw in [0.3, 1.1, 2.0, 4.4] {
        let q = DQuat::from_rotation_z(yaw);
        let state = BodyState {
            position: DVec3::new(5.0, 2.0, -0.6),
            orientation: q,
            ..Default::default()
        };
        let w = forces(&mesh, &state, DVec3::ZERO);
        let rel =
            (w.buoyancy.force.z - reference.buoyancy.force.z).abs() / reference.buoyancy.force.z;
        assert!(rel < 1e-9, "yaw {yaw}: {rel:e}");
    }
}
