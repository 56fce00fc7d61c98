//! Linear hydrostatics of a hull floating upright in still water: equilibrium draft,
//! waterplane, metacentric heights and natural periods.

use std::f64::consts::PI;

use aeolus_ocean::FlatWater;
use glam::{DMat3, DVec3};
use serde::Serialize;

use crate::clip::{DepthTriangle, clip};
use crate::forces::{BodyState, HullForceParams, HullForces, Wind};
use crate::{HullError, HullMesh};

/// The submerged part of a hull cut by the plane z = `draft` (body frame, upright).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Waterplane {
    /// Draft: height of the waterline above the body origin, m.
    pub draft: f64,
    /// Submerged volume ∇, m³.
    pub volume: f64,
    /// Centre of buoyancy B (body frame), m.
    pub centre_of_buoyancy: [f64; 3],
    /// Waterplane area A_wp, m².
    pub area: f64,
    /// Centre of flotation (centroid of the waterplane), m.
    pub centre_of_flotation: [f64; 2],
    /// Second moment of the waterplane about its longitudinal axis through the centre
    /// of flotation, ∫(y − y_F)² dA, m⁴ (transverse stability).
    pub inertia_transverse: f64,
    /// Second moment about its transverse axis through the centre of flotation,
    /// ∫(x − x_F)² dA, m⁴ (longitudinal stability).
    pub inertia_longitudinal: f64,
}

/// ∫ f·g dA over a triangle for f, g linear: A/12·(Σ f_i g_i + Σf_i·Σg_i).
fn product_integral(area: f64, f: [f64; 3], g: [f64; 3]) -> f64 {
    let cross: f64 = (0..3).map(|i| f[i] * g[i]).sum();
    area / 12.0 * (cross + f.iter().sum::<f64>() * g.iter().sum::<f64>())
}

/// Cuts `mesh` (upright, body frame) at z = `draft`.
///
/// Volume integrals come from the divergence theorem over the wet surface closed by the
/// waterplane lid, with integrands that vanish on the lid: ∇ = ∮(z − T)·n_z dA,
/// ∇·x_B = ∮ x(z − T)·n_z dA, ∇·(z_B − T) = ∮ ½(z − T)²·n_z dA. The lid's own moments are
/// minus those of the wet surface, because ∮ f(x, y)·n_z dA = 0 over any closed surface.
pub fn waterplane(mesh: &HullMesh, draft: f64) -> Waterplane {
    let (mut vol, mut mx, mut my, mut mz) = (0.0, 0.0, 0.0, 0.0);
    let (mut area, mut ax, mut ay, mut axx, mut ayy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for t in 0..mesh.len() {
        let points = mesh.corners(t);
        let cross = (points[1] - points[0]).cross(points[2] - points[0]);
        let nz = cross.normalize_or_zero().z;
        let tri = DepthTriangle {
            points,
            depths: points.map(|p| p.z - draft),
        };
        for piece in clip(&tri).wet() {
            let a = piece.area();
            let x = piece.points.map(|p| p.x);
            let y = piece.points.map(|p| p.y);
            let d = piece.depths;
            let one = [1.0; 3];
            vol += nz * product_integral(a, d, one);
            mx += nz * product_integral(a, x, d);
            my += nz * product_integral(a, y, d);
            mz += nz * 0.5 * product_integral(a, d, d);
            // Lid moments (sign flipped).
            area -= nz * a;
            ax -= nz * product_integral(a, x, one);
            ay -= nz * product_integral(a, y, one);
            axx -= nz * product_integral(a, x, x);
            ayy -= nz * product_integral(a, y, y);
        }
    }
    let (xf, yf) = if area > 0.0 {
        (ax / area, ay / area)
    } else {
        (0.0, 0.0)
    };
    let b = if vol > 0.0 {
        [mx / vol, my / vol, draft + mz / vol]
    } else {
        [0.0, 0.0, draft]
    };
    Waterplane {
        draft,
        volume: vol,
        centre_of_buoyancy: b,
        area,
        centre_of_flotation: [xf, yf],
        inertia_transverse: ayy - area * yf * yf,
        inertia_longitudinal: axx - area * xf * xf,
    }
}

/// The draft T (m above the body origin) at which the hull force model, in still water,
/// carries `mass` kg: bisection on the vertical force F_z(T) = m·g.
pub fn equilibrium_draft(
    mesh: &HullMesh,
    mass: f64,
    params: &HullForceParams,
) -> Result<f64, HullError> {
    let (lo, hi) = mesh
        .vertices
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v.z), hi.max(v.z))
        });
    let mut forces = HullForces::new();
    let still = FlatWater::default();
    let weight = mass * params.gravity;
    let lift = |draft: f64, forces: &mut HullForces| {
        let state = BodyState {
            position: DVec3::new(0.0, 0.0, -draft),
            ..BodyState::default()
        };
        forces
            .compute(
                mesh,
                DVec3::ZERO,
                1.0,
                &state,
                &still,
                &Wind::default(),
                params,
            )
            .buoyancy
            .force
            .z
    };
    if lift(hi, &mut forces) < weight {
        return Err(HullError::NoSolution(format!(
            "the hull sinks: fully submerged it carries {:.1} kg, less than its mass {mass} kg",
            lift(hi, &mut forces) / params.gravity
        )));
    }
    let (mut a, mut b) = (lo, hi);
    for _ in 0..100 {
        let mid = 0.5 * (a + b);
        if lift(mid, &mut forces) < weight {
            a = mid;
        } else {
            b = mid;
        }
        if b - a < 1e-10 * (hi - lo) {
            break;
        }
    }
    Ok(0.5 * (a + b))
}

/// What `aeolus hull stats` reports: linear hydrostatics at the equilibrium draft.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HydrostaticReport {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Enclosed volume of the whole hull, m³.
    pub volume_m3: f64,
    /// Height of the keel (the mesh's lowest point) in the mesh's frame, m. 0 for the
    /// built-in hulls, whose origin is at the keel.
    pub keel_z_m: f64,
    /// Height of the equilibrium waterline in the mesh's frame, m.
    pub waterline_z_m: f64,
    /// Equilibrium draft T: the waterline's height above the keel, m.
    pub draft_m: f64,
    /// Displacement ρ·∇ at that draft, kg (equals the mass, to the bisection's tolerance).
    pub displacement_kg: f64,
    /// Waterplane area, m².
    pub waterplane_area_m2: f64,
    /// Vertical centre of buoyancy above the keel, KB, m.
    pub kb_m: f64,
    /// Vertical centre of gravity above the keel, KG, m.
    pub kg_m: f64,
    /// Transverse metacentric height GM_T = KB + BM_T − KG, m.
    pub gm_t_m: f64,
    /// Longitudinal metacentric height GM_L = KB + BM_L − KG, m.
    pub gm_l_m: f64,
    /// Natural heave period 2π·√(m/(ρ·g·A_wp)), s (no added mass).
    pub heave_period_s: f64,
    /// Natural roll period 2π·√(I_xx/(m·g·GM_T)), s (no added inertia).
    pub roll_period_s: f64,
    /// Natural pitch period 2π·√(I_yy/(m·g·GM_L)), s (no added inertia).
    pub pitch_period_s: f64,
}

/// Hydrostatics of `mesh` carrying `mass` kg with its centre of gravity at `cog` (body
/// frame) and inertia `inertia` about it (kg·m²). Heights — draft, KB, KG — are measured
/// from the keel, the mesh's lowest point, as naval architecture measures them, wherever
/// the mesh's origin is; metacentric heights are differences and need no datum.
pub fn hydrostatic_report(
    mesh: &HullMesh,
    mass: f64,
    cog: DVec3,
    inertia: DMat3,
    params: &HullForceParams,
) -> Result<HydrostaticReport, HullError> {
    let waterline = equilibrium_draft(mesh, mass, params)?;
    let wp = waterplane(mesh, waterline);
    let keel = mesh
        .vertices
        .iter()
        .map(|v| v.z)
        .fold(f64::INFINITY, f64::min);
    let (rho, g) = (params.water_density, params.gravity);
    let kb = wp.centre_of_buoyancy[2] - keel;
    let kg = cog.z - keel;
    let gm_t = kb + wp.inertia_transverse / wp.volume - kg;
    let gm_l = kb + wp.inertia_longitudinal / wp.volume - kg;
    let period = |inertia: f64, stiffness: f64| {
        if stiffness > 0.0 {
            2.0 * PI * (inertia / stiffness).sqrt()
        } else {
            f64::INFINITY
        }
    };
    Ok(HydrostaticReport {
        mass_kg: mass,
        volume_m3: mesh.signed_volume(),
        keel_z_m: keel,
        waterline_z_m: waterline,
        draft_m: waterline - keel,
        displacement_kg: rho * wp.volume,
        waterplane_area_m2: wp.area,
        kb_m: kb,
        kg_m: kg,
        gm_t_m: gm_t,
        gm_l_m: gm_l,
        heave_period_s: period(mass, rho * g * wp.area),
        roll_period_s: period(inertia.x_axis.x, mass * g * gm_t),
        pitch_period_s: period(inertia.y_axis.y, mass * g * gm_l),
    })
}

/// What is accepted but suspicious in a vessel's hydrostatics, one sentence each: a
/// negative metacentric height (it capsizes), a centre of gravity above the hull's top, a
/// freeboard under 2 % of the hull's depth.
pub fn hydrostatic_warnings(report: &HydrostaticReport, mesh: &HullMesh) -> Vec<String> {
    let top = mesh
        .vertices
        .iter()
        .map(|v| v.z)
        .fold(f64::NEG_INFINITY, f64::max);
    let depth = top - report.keel_z_m;
    let mut warnings = Vec::new();
    if report.gm_t_m < 0.0 {
        warnings.push(format!(
            "unstable in roll: GM_T = {:.3} m < 0 (KG {:.3} m is above the metacentre): it capsizes",
            report.gm_t_m, report.kg_m
        ));
    }
    if report.gm_l_m < 0.0 {
        warnings.push(format!(
            "unstable in pitch: GM_L = {:.3} m < 0: it pitches over",
            report.gm_l_m
        ));
    }
    if report.kg_m > depth {
        warnings.push(format!(
            "the centre of gravity is {:.3} m above the keel, above the hull's top ({depth:.3} m)",
            report.kg_m
        ));
    }
    let freeboard = depth - report.draft_m;
    if freeboard < 0.02 * depth {
        warnings.push(format!(
            "freeboard {freeboard:.3} m, under 2 % of the hull's depth {depth:.3} m: it floats awash"
        ));
    }
    warnings
}
