//! The built-in vessels: parametric hulls with their mass properties and thrusters, written
//! to `assets/hulls/` by `aeolus hull generate` (a test checks the files are up to date).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::generator::{HullShape, Resolution};
use crate::load::{UpAxis, obj_text};
use crate::mass::MassDistribution;
use crate::propulsion::{HORSEPOWER, ThrusterSpec};
use crate::{HullError, VesselSpec};

/// A built-in vessel: how its hull is generated and its vessel file.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BuiltinVessel {
    /// The generated hull.
    pub shape: HullShape,
    /// Its resolution.
    pub resolution: Resolution,
    /// The vessel file's contents.
    pub spec: VesselSpec,
    /// One line on what it is.
    pub description: &'static str,
}

/// A thruster; `bollard_pull` in N (about 4.4 kgf per HP for the motorboat's high-pitch
/// outboard, 10-15 kgf per kW for the displacement vessels' larger, slower propellers);
/// `foil_area` in m² (see [`rudder_area`]).
fn thruster(
    position: [f64; 3],
    power: f64,
    bollard_pull: f64,
    max_steering_deg: f64,
    foil_area: f64,
) -> ThrusterSpec {
    ThrusterSpec {
        foil_area,
        foil_aspect_ratio: 1.5,
        position,
        power,
        efficiency: 0.75,
        bollard_pull: Some(bollard_pull),
        reverse_fraction: 0.5,
        max_steering_deg,
        thrust_time_constant: 0.5,
        steering_time_constant: 0.3,
    }
}

fn spec(
    name: &str,
    mass: f64,
    cog: [f64; 3],
    max_speed: f64,
    thrusters: Vec<ThrusterSpec>,
) -> VesselSpec {
    VesselSpec {
        name: name.to_owned(),
        mesh: PathBuf::from(format!("{name}.obj")),
        up_axis: UpAxis::Z,
        scale: 1.0,
        mass,
        centre_of_gravity: cog,
        mass_distribution: MassDistribution::Shell,
        length: None,
        max_speed,
        thrusters,
    }
}

/// Rudder area of a displacement ship of length L, beam B and draft T, m²: DNV's minimum
/// A_R = L·T/100·(1 + 25·(B/L)²) (DNV rules for ships, Pt. 3 Ch. 14).
fn rudder_area(l: f64, b: f64, t: f64) -> f64 {
    l * t / 100.0 * (1.0 + 25.0 * (b / l).powi(2))
}

/// Lateral area of the 300 HP outboard's lower unit and skeg below the cavitation plate,
/// m² (about 0.5 m deep and 0.25 m in chord).
const OUTBOARD_LOWER_UNIT_AREA: f64 = 0.12;

/// Mass that floats a Wigley hull at its design draft: ρ·4/9·L·B·T, kg.
fn wigley_mass(l: f64, b: f64, t: f64) -> f64 {
    1025.0 * 4.0 / 9.0 * l * b * t
}

/// The built-in vessels.
pub fn builtin_vessels() -> Vec<BuiltinVessel> {
    vec![
        BuiltinVessel {
            description: "the paper's ego vessel: an 8 m planing motorboat, 3.5 t, 300 HP outboard",
            shape: HullShape::PlaningV {
                length: 8.0,
                beam: 2.6,
                depth: 1.4,
                deadrise_deg: 20.0,
            },
            resolution: Resolution {
                stations: 21,
                section_points: 22,
            },
            spec: spec(
                "motorboat",
                3500.0,
                [-0.6, 0.0, 0.55],
                25.0,
                vec![thruster(
                    [-4.05, 0.0, 0.05],
                    300.0 * HORSEPOWER,
                    13e3,
                    30.0,
                    OUTBOARD_LOWER_UNIT_AREA,
                )],
            ),
        },
        BuiltinVessel {
            description: "a 12 m displacement workboat (Wigley form), 26 t, 400 kW",
            shape: HullShape::Wigley {
                length: 12.0,
                beam: 4.0,
                draft: 1.2,
                depth: 2.5,
            },
            resolution: Resolution {
                stations: 24,
                section_points: 20,
            },
            spec: spec(
                "workboat",
                wigley_mass(12.0, 4.0, 1.2),
                [0.0, 0.0, 1.3],
                6.0,
                vec![thruster(
                    [-6.0, 0.0, 0.4],
                    400e3,
                    50e3,
                    35.0,
                    rudder_area(12.0, 4.0, 1.2),
                )],
            ),
        },
        BuiltinVessel {
            description: "a 40 m ferry (Wigley form), 456 t, 3 MW",
            shape: HullShape::Wigley {
                length: 40.0,
                beam: 10.0,
                draft: 2.5,
                depth: 6.0,
            },
            resolution: Resolution {
                stations: 30,
                section_points: 24,
            },
            spec: spec(
                "ferry",
                wigley_mass(40.0, 10.0, 2.5),
                [0.0, 0.0, 4.0],
                8.0,
                vec![thruster(
                    [-20.0, 0.0, 0.8],
                    3e6,
                    350e3,
                    35.0,
                    rudder_area(40.0, 10.0, 2.5),
                )],
            ),
        },
        BuiltinVessel {
            description: "a 120 m cargo ship (Wigley form), 7650 t, 10 MW",
            shape: HullShape::Wigley {
                length: 120.0,
                beam: 20.0,
                draft: 7.0,
                depth: 12.0,
            },
            resolution: Resolution {
                stations: 40,
                section_points: 28,
            },
            spec: spec(
                "cargo",
                wigley_mass(120.0, 20.0, 7.0),
                [0.0, 0.0, 7.5],
                9.0,
                vec![thruster(
                    [-60.0, 0.0, 2.5],
                    10e6,
                    1.2e6,
                    35.0,
                    rudder_area(120.0, 20.0, 7.0),
                )],
            ),
        },
        BuiltinVessel {
            description: "a 10 m × 4 m × 2 m box barge for validation, 20 t, unpowered",
            shape: HullShape::Box {
                length: 10.0,
                beam: 4.0,
                depth: 2.0,
            },
            resolution: Resolution {
                stations: 11,
                section_points: 24,
            },
            spec: spec("barge", 20_000.0, [0.0, 0.0, 0.8], 3.0, Vec::new()),
        },
    ]
}

/// The OBJ and TOML texts of a built-in vessel.
pub fn vessel_files(v: &BuiltinVessel) -> Result<(String, String), HullError> {
    let mesh = v.shape.mesh(v.resolution)?;
    let obj = obj_text(
        &mesh,
        &format!(
            "Aeolus built-in hull `{}`: {}\ngenerated by `aeolus hull generate`",
            v.spec.name, v.description
        ),
    );
    let toml = format!(
        "# Aeolus built-in vessel: {}\n# generated by `aeolus hull generate`; units SI, body frame x forward, y to port, z up.\n{}",
        v.description,
        toml::to_string(&v.spec).map_err(|e| HullError::Load {
            path: v.spec.name.clone(),
            reason: e.to_string()
        })?
    );
    Ok((obj, toml))
}

/// Writes every built-in vessel (OBJ + TOML) into `dir`; returns the files written.
pub fn write_builtin_vessels(dir: &Path) -> Result<Vec<PathBuf>, HullError> {
    std::fs::create_dir_all(dir).map_err(|e| HullError::Load {
        path: dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut written = Vec::new();
    for v in builtin_vessels() {
        let (obj, toml) = vessel_files(&v)?;
        for (ext, text) in [("obj", obj), ("toml", toml)] {
            let path = dir.join(format!("{}.{ext}", v.spec.name));
            std::fs::write(&path, text).map_err(|e| HullError::Load {
                path: path.display().to_string(),
                reason: e.to_string(),
            })?;
            written.push(path);
        }
    }
    Ok(written)
}
