//! `aeolus hull`: hull hydrostatics and the built-in vessel library.

use crate::error::CliResult;
use std::path::PathBuf;

use aeolus_hull::hydrostatics::{hydrostatic_report, hydrostatic_warnings};
use aeolus_hull::library::write_builtin_vessels;
use aeolus_hull::load::{UpAxis, load_mesh};
use aeolus_hull::mass::{MassDistribution, inertia_tensor, volume_integrals};
use aeolus_hull::{HullForceParams, Vessel};
use clap::{Args, Subcommand};
use glam::DVec3;
use serde::Serialize;

/// Subcommands of `aeolus hull`.
#[derive(Debug, Subcommand)]
pub enum HullCommand {
    /// Linear hydrostatics of a vessel file (.toml) or a bare mesh (.obj/.stl) as JSON:
    /// volume, equilibrium draft, displacement, waterplane area, GM_T, GM_L and natural
    /// heave/roll/pitch periods.
    Stats(StatsArgs),
    /// Write the built-in vessels (OBJ meshes and TOML files) into a directory.
    Generate {
        /// Output directory.
        #[arg(long, default_value = "assets/hulls")]
        out: PathBuf,
    },
}

/// Options of `aeolus hull stats`.
#[derive(Debug, Args)]
pub struct StatsArgs {
    /// A vessel TOML file, or an OBJ/STL mesh in metres, z up.
    path: PathBuf,
    /// Mass, kg (required for a bare mesh; overrides the vessel file's).
    #[arg(long, value_name = "KG")]
    mass: Option<f64>,
    /// Height of the centre of gravity in the body frame, m (a bare mesh defaults to its
    /// volume centroid; overrides the vessel file's).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    cog_z: Option<f64>,
}

#[derive(Serialize)]
struct StatsReport {
    name: String,
    triangles: usize,
    extent_m: [f64; 3],
    warnings: Vec<String>,
    #[serde(flatten)]
    hydrostatics: aeolus_hull::hydrostatics::HydrostaticReport,
}

/// Runs `aeolus hull ...`.
pub fn run(cmd: HullCommand) -> CliResult {
    match cmd {
        HullCommand::Stats(args) => stats(args),
        HullCommand::Generate { out } => {
            let files = write_builtin_vessels(&out)?;
            for f in files {
                eprintln!("wrote {}", f.display());
            }
            Ok(())
        }
    }
}

fn stats(args: StatsArgs) -> CliResult {
    let is_toml = args
        .path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let (name, mesh, mut mass, mut cog, distribution) = if is_toml {
        let v = Vessel::load(&args.path)?;
        (
            v.spec.name.clone(),
            v.mesh,
            v.spec.mass,
            v.cog,
            v.spec.mass_distribution,
        )
    } else {
        let mesh = load_mesh(&args.path, UpAxis::Z, 1.0)?;
        let mass = args.mass.ok_or_else(|| {
            format!(
                "`{}` is a bare mesh: give its mass with --mass KG",
                args.path.display()
            )
        })?;
        let centroid = volume_integrals(&mesh).centroid;
        (
            args.path.display().to_string(),
            mesh,
            mass,
            centroid,
            MassDistribution::Shell,
        )
    };
    if let Some(m) = args.mass {
        mass = m;
    }
    // The largest ships displace under 10⁹ kg.
    crate::cli::check_flag("--mass", mass, 1e-3, 1e10, " kg")?;
    if let Some(z) = args.cog_z {
        crate::cli::check_flag("--cog-z", z, -1e4, 1e4, " m")?;
        cog = DVec3::new(cog.x, cog.y, z);
    }
    let report = mesh.validate(Some(&name))?;
    let inertia = inertia_tensor(&mesh, mass, cog, distribution);
    let hydrostatics = hydrostatic_report(&mesh, mass, cog, inertia, &HullForceParams::default())?;
    let mut warnings = report.warnings;
    warnings.extend(hydrostatic_warnings(&hydrostatics, &mesh));
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let out = StatsReport {
        name,
        triangles: mesh.len(),
        extent_m: report.extent.to_array(),
        warnings,
        hydrostatics,
    };
    println!("{}", serde_json::to_string_pretty(&out)?);
    Ok(())
}
