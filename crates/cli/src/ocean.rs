//! `aeolus ocean`: the spectral ocean on its own.

use crate::error::CliResult;
use std::path::PathBuf;

use aeolus_ocean::{OceanParams, SpectrumKind};
use aeolus_sim::ocean_report::ocean_report;
use aeolus_sim::picture::shaded_surface;
use clap::{Args, ValueEnum};

#[derive(Clone, Copy, Debug, ValueEnum)]
enum SpectrumArg {
    /// Pierson-Moskowitz (fully developed sea), eq. (6).
    Pm,
    /// JONSWAP (fetch-limited sea), eq. (7).
    Jonswap,
    /// TMA (JONSWAP in finite depth), eq. (8)-(9).
    Tma,
}

impl From<SpectrumArg> for SpectrumKind {
    fn from(s: SpectrumArg) -> Self {
        match s {
            SpectrumArg::Pm => SpectrumKind::PiersonMoskowitz,
            SpectrumArg::Jonswap => SpectrumKind::Jonswap,
            SpectrumArg::Tma => SpectrumKind::Tma,
        }
    }
}

/// Options of `aeolus ocean`. Unset options keep the value of `--config`, or the default.
#[derive(Debug, Args)]
pub struct OceanArgs {
    /// TOML file with ocean parameters (the fields of `OceanParams`; unknown keys are errors).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Wave spectrum. [default: tma]
    #[arg(long, value_enum)]
    spectrum: Option<SpectrumArg>,
    /// Wind speed U10 10 m above the sea, m/s, in (0, 60]. [default: 6]
    #[arg(long, value_name = "M_S")]
    wind_speed: Option<f64>,
    /// Direction the wind blows toward, degrees counterclockwise from east. [default: 0]
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    wind_dir: Option<f64>,
    /// Fetch F, m, in (0, 1e7] (JONSWAP and TMA). [default: 5000]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    fetch: Option<f64>,
    /// Sea depth D, m, in (0, 1e5]. [default: 150]
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    depth: Option<f64>,
    /// Swell factor ξ in [0, 1]. [default: 0]
    #[arg(long, value_name = "XI")]
    swell: Option<f64>,
    /// Choppiness λ in [0, 2] (0: height field only). [default: 1]
    #[arg(long, value_name = "LAMBDA")]
    choppiness: Option<f64>,
    /// Grid points per cascade side, a power of two in [16, 2048]. [default: 256]
    #[arg(long, value_name = "N")]
    grid: Option<usize>,
    /// Cascade patch sizes, m, comma-separated, strictly decreasing. [default: 500,85,16]
    #[arg(long, value_name = "M,M,...", value_delimiter = ',')]
    cascades: Option<Vec<f64>>,
    /// Seed of the random sea. [default: 0]
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Simulation time at which to synthesise the sea, s.
    #[arg(long, value_name = "S", default_value_t = 0.0)]
    time: f64,
    /// Print the statistics as one JSON object (the default when no picture is asked for).
    #[arg(long)]
    stats: bool,
    /// Write a shaded picture of the surface to this PNG file.
    #[arg(long, value_name = "FILE.png")]
    heightmap: Option<PathBuf>,
    /// Side of the square drawn by --heightmap, m. [default: 30 peak wavelengths, at most the
    /// largest cascade's patch]
    #[arg(long, value_name = "M")]
    extent: Option<f64>,
    /// Pixels per side of the --heightmap picture, in [16, 4096].
    #[arg(long, value_name = "N", default_value_t = 512)]
    pixels: usize,
    /// Number of updates timed for `update_ms`.
    #[arg(long, value_name = "N", default_value_t = 20)]
    timing_samples: usize,
}

fn params_of(args: &OceanArgs) -> CliResult<OceanParams> {
    let mut p = match &args.config {
        Some(path) => aeolus_sim::scenario_file::load_toml::<OceanParams>(path)?,
        None => OceanParams::default(),
    };
    if let Some(s) = args.spectrum {
        p.spectrum = s.into();
    }
    macro_rules! set {
        ($($arg:ident => $field:ident),*) => {
            $(if let Some(v) = args.$arg.clone() { p.$field = v; })*
        };
    }
    set!(wind_speed => wind_speed, wind_dir => wind_direction_deg, fetch => fetch,
         depth => depth, swell => swell, choppiness => choppiness, grid => grid,
         cascades => cascade_sizes, seed => seed);
    p.validate()?;
    Ok(p)
}

pub fn run(args: OceanArgs) -> CliResult {
    let params = params_of(&args)?;
    // The simulator's longest run: farther out the phases ω·t lose their precision.
    let longest = aeolus_sim::world::model::MAX_DURATION;
    crate::cli::check_flag("--time", args.time, -longest, longest, " s")?;
    if !(16..=4096).contains(&args.pixels) {
        return Err(format!("invalid --pixels {}: allowed [16, 4096]", args.pixels).into());
    }
    let extent = args.extent.unwrap_or_else(|| {
        // Deep-water peak wavelength 2πg/ω_p²: thirty of them show the wave pattern.
        let omega_p = aeolus_ocean::Spectrum::from_params(&params).omega_p;
        let wavelength = 2.0 * std::f64::consts::PI * params.gravity / (omega_p * omega_p);
        (30.0 * wavelength).clamp(20.0, params.cascade_sizes[0])
    });
    crate::cli::check_flag("--extent", extent, 1.0, 1e5, " m")?;
    let samples = args.timing_samples.clamp(1, 10_000);
    let (ocean, report) = ocean_report(&params, args.time, samples)?;
    if let Some(path) = &args.heightmap {
        let picture = shaded_surface(&ocean, [0.0, 0.0], extent, args.pixels);
        crate::png_file::write_png(&picture, path)?;
        eprintln!(
            "wrote {} ({}×{} px, {extent} m square, Hs {:.2} m)",
            path.display(),
            picture.width,
            picture.height,
            report.hs_field_m
        );
    }
    if args.stats || args.heightmap.is_none() {
        let json = serde_json::to_string_pretty(&report)?;
        println!("{json}");
    }
    Ok(())
}
