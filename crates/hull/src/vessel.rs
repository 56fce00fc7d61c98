//! Vessel files: a hull mesh with its mass properties and thrusters, as a small TOML beside
//! the mesh (see `assets/hulls/`).

use std::path::{Path, PathBuf};

use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

use crate::load::{UpAxis, load_mesh};
use crate::mass::{MassDistribution, inertia_tensor};
use crate::propulsion::ThrusterSpec;
use crate::{HullError, HullMesh};

/// The contents of a vessel TOML file. Paths are relative to the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    /// Name of the vessel.
    pub name: String,
    /// Hull mesh file (OBJ or STL), relative to the TOML file.
    pub mesh: PathBuf,
    /// Up axis of the mesh file. Default `z`.
    #[serde(default)]
    pub up_axis: UpAxis,
    /// Scale from file units to metres. Default 1.
    #[serde(default = "one")]
    pub scale: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of gravity, body frame, m.
    pub centre_of_gravity: [f64; 3],
    /// How the mass is spread for the inertia tensor. Default `shell`.
    #[serde(default)]
    pub mass_distribution: MassDistribution,
    /// Axial length L for the Reynolds number (eq. 36), m. Default: the mesh's x extent.
    #[serde(default)]
    pub length: Option<f64>,
    /// Maximum speed U_max, m/s (eq. 32 and the observation scaling).
    pub max_speed: f64,
    /// The thrusters.
    #[serde(default)]
    pub thrusters: Vec<ThrusterSpec>,
}

fn one() -> f64 {
    1.0
}

/// The largest vessel file read, bytes.
pub const MAX_TOML_BYTES: u64 = 1 << 20;

/// A loaded vessel: its spec, mesh and derived mass properties.
#[derive(Clone, Debug, PartialEq)]
pub struct Vessel {
    /// The spec it was loaded from.
    pub spec: VesselSpec,
    /// The validated hull mesh, body frame.
    pub mesh: HullMesh,
    /// Centre of gravity, body frame, m.
    pub cog: DVec3,
    /// Inertia tensor about the centre of gravity, body frame, kg·m².
    pub inertia: DMat3,
    /// Axial length, m.
    pub length: f64,
}

impl Vessel {
    /// Reads a vessel TOML file and its mesh; errors name the file and the key.
    pub fn load(path: &Path) -> Result<Self, HullError> {
        let load = |reason: String| HullError::Load {
            path: path.display().to_string(),
            reason,
        };
        let bytes =
            crate::load::read_limited(path, MAX_TOML_BYTES).map_err(|e| load(e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            load(format!(
                "not a text file: byte {} is not UTF-8",
                e.utf8_error().valid_up_to()
            ))
        })?;
        let spec: VesselSpec = toml::from_str(&text).map_err(|e| HullError::Load {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mesh = load_mesh(&dir.join(&spec.mesh), spec.up_axis, spec.scale)?;
        Self::from_spec(spec, mesh).map_err(|e| match e {
            HullError::InvalidParameter {
                field,
                value,
                allowed,
            } => HullError::InvalidParameter {
                field: format!("{}: {field}", path.display()),
                value,
                allowed,
            },
            other => other,
        })
    }

    /// Builds a vessel from a spec and an already loaded mesh.
    pub fn from_spec(spec: VesselSpec, mesh: HullMesh) -> Result<Self, HullError> {
        if !(spec.mass.is_finite() && spec.mass > 0.0) {
            return Err(HullError::invalid(
                "mass",
                spec.mass,
                "a finite mass > 0 kg",
            ));
        }
        if !spec.centre_of_gravity.iter().all(|v| v.is_finite()) {
            return Err(HullError::invalid(
                "centre_of_gravity",
                format!("{:?}", spec.centre_of_gravity),
                "finite coordinates, m",
            ));
        }
        if !(spec.max_speed.is_finite() && spec.max_speed > 0.0) {
            return Err(HullError::invalid(
                "max_speed",
                spec.max_speed,
                "a finite speed > 0 m/s",
            ));
        }
        for (i, t) in spec.thrusters.iter().enumerate() {
            t.validate(&format!("thrusters[{i}]"))?;
        }
        let report = mesh.validate(Some(&spec.name))?;
        let length = match spec.length {
            Some(l) if l.is_finite() && l > 0.0 => l,
            Some(l) => return Err(HullError::invalid("length", l, "a finite length > 0 m")),
            None => report.extent.x,
        };
        let cog = DVec3::from_array(spec.centre_of_gravity);
        let inertia = inertia_tensor(&mesh, spec.mass, cog, spec.mass_distribution);
        Ok(Self {
            spec,
            mesh,
            cog,
            inertia,
            length,
        })
    }
}
