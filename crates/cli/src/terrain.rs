//! `aeolus terrain`: a procedural island (Algorithm 2) as a shaded relief picture.

use crate::error::CliResult;
use std::path::PathBuf;

use aeolus_sim::terrain::{IslandParams, IslandSpec, island_heights};
use clap::Args;

/// Options of `aeolus terrain`.
#[derive(Debug, Args)]
pub struct TerrainArgs {
    /// Seed of the noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write the shaded relief (coastline in black) to this PNG file.
    #[arg(long, value_name = "FILE.png")]
    png: Option<PathBuf>,
    /// Grid points per side, in [8, 2048].
    #[arg(long, default_value_t = 256)]
    grid: usize,
    /// Side of the square patch, m.
    #[arg(long, value_name = "M", default_value_t = 500.0)]
    size: f64,
    /// Depth of the flat seabed, m.
    #[arg(long, value_name = "M", default_value_t = 150.0)]
    depth: f64,
}

pub fn run(args: TerrainArgs) -> CliResult {
    if !(8..=2048).contains(&args.grid) {
        return Err(format!("invalid --grid {}: allowed [8, 2048]", args.grid).into());
    }
    crate::cli::check_flag("--size", args.size, 1.0, 1e5, " m")?;
    // The deepest sea is under 11 km.
    crate::cli::check_flag("--depth", args.depth, 0.1, 11_000.0, " m")?;
    let spec = IslandSpec {
        centre: [0.0, 0.0],
        size: args.size,
        grid: args.grid,
        seed: Some(args.seed),
        params: IslandParams::default(),
    };
    let map = island_heights(&spec, args.seed, args.depth);
    let (lo, hi) = map
        .heights
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h), b.max(h))
        });
    let stats = serde_json::json!({
        "seed": args.seed,
        "grid": args.grid,
        "size_m": args.size,
        "land_fraction": map.land_fraction(),
        "min_height_m": lo,
        "max_height_m": hi,
    });
    if let Some(path) = &args.png {
        crate::png_file::write_png(&map.relief(), path)?;
        eprintln!("wrote {}", path.display());
    }
    println!("{}", serde_json::to_string_pretty(&stats)?);
    Ok(())
}
