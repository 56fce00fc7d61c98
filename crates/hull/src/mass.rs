//! Mass properties from a closed mesh: volume, centroid, and the inertia tensor of a given
//! mass distributed over the solid or over the shell.

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::HullMesh;

/// How the vessel's mass is spread when its inertia is derived from the mesh.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MassDistribution {
    /// Uniform density over the enclosed volume.
    Solid,
    /// Uniform area density over the hull surface (a thin-walled hull: closer to a real
    /// boat, whose mass sits in its skin, deck and machinery, than a solid block). Default.
    #[default]
    Shell,
}

/// Volume integrals of a closed mesh about the body origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeIntegrals {
    /// Enclosed volume, m³.
    pub volume: f64,
    /// Centroid of the volume (centre of buoyancy when fully submerged), m.
    pub centroid: DVec3,
    /// ∫ r·rᵀ dV about the origin, m⁵.
    pub second_moment: DMat3,
}

/// Surface integrals of a mesh about the body origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceIntegrals {
    /// Surface area, m².
    pub area: f64,
    /// Centroid of the surface, m.
    pub centroid: DVec3,
    /// ∫ r·rᵀ dA about the origin, m⁴.
    pub second_moment: DMat3,
}

fn outer(a: DVec3) -> DMat3 {
    DMat3::from_cols(a * a.x, a * a.y, a * a.z)
}

/// Volume, centroid and second moment by signed tetrahedra from the origin:
/// V_t = a·(b×c)/6, centroid (a+b+c)/4, ∫ r rᵀ = V_t/20·(aaᵀ + bbᵀ + ccᵀ + ssᵀ), s = a+b+c.
pub fn volume_integrals(mesh: &HullMesh) -> VolumeIntegrals {
    let mut volume = 0.0;
    let mut first = DVec3::ZERO;
    let mut second = DMat3::ZERO;
    for t in 0..mesh.len() {
        let [a, b, c] = mesh.corners(t);
        let v = a.dot(b.cross(c)) / 6.0;
        let s = a + b + c;
        volume += v;
        first += v * s / 4.0;
        second += (outer(a) + outer(b) + outer(c) + outer(s)) * (v / 20.0);
    }
    VolumeIntegrals {
        volume,
        centroid: first / volume,
        second_moment: second,
    }
}

/// Area, centroid and second moment of the surface:
/// ∫_T r rᵀ dA = A/12·(aaᵀ + bbᵀ + ccᵀ + ssᵀ), s = a+b+c.
pub fn surface_integrals(mesh: &HullMesh) -> SurfaceIntegrals {
    let mut area = 0.0;
    let mut first = DVec3::ZERO;
    let mut second = DMat3::ZERO;
    for t in 0..mesh.len() {
        let [a, b, c] = mesh.corners(t);
        let ar = 0.5 * (b - a).cross(c - a).length();
        let s = a + b + c;
        area += ar;
        first += ar * s / 3.0;
        second += (outer(a) + outer(b) + outer(c) + outer(s)) * (ar / 12.0);
    }
    SurfaceIntegrals {
        area,
        centroid: first / area,
        second_moment: second,
    }
}

/// Inertia tensor (body frame, about `cog`, kg·m²) of `mass` kg spread over the mesh.
///
/// The distribution's own centroid need not be the centre of gravity (ballast, engines):
/// the tensor about its centroid is moved to `cog` by the parallel-axis theorem,
/// I_G = I_c + m·(|d|²·1 − d·dᵀ) with d = G − c.
pub fn inertia_tensor(
    mesh: &HullMesh,
    mass: f64,
    cog: DVec3,
    distribution: MassDistribution,
) -> DMat3 {
    let (measure, centroid, second) = match distribution {
        MassDistribution::Solid => {
            let v = volume_integrals(mesh);
            (v.volume, v.centroid, v.second_moment)
        }
        MassDistribution::Shell => {
            let s = surface_integrals(mesh);
            (s.area, s.centroid, s.second_moment)
        }
    };
    let density = mass / measure;
    // Second moment about the centroid, then I = ρ·(tr(C)·1 − C).
    let c = (second - outer(centroid) * measure) * density;
    let about_centroid =
        DMat3::from_diagonal(DVec3::splat(c.x_axis.x + c.y_axis.y + c.z_axis.z)) - c;
    let d = cog - centroid;
    about_centroid + (DMat3::from_diagonal(DVec3::splat(d.length_squared())) - outer(d)) * mass
}
