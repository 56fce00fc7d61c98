//! `aeolus bench world`: the islands scenario with many vessels, timed by stage.

use std::path::Path;
use std::time::Instant;

use aeolus_sim::fleet::islands_fleet;
use aeolus_sim::world::World;
use clap::{Args, Subcommand};

/// Subcommands of `aeolus bench`.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// The islands scenario (TMA sea, two islands) with N motorboats on autopilot.
    World(WorldBench),
}

/// Options of `aeolus bench world`.
#[derive(Debug, Args)]
pub struct WorldBench {
    /// Vessels.
    #[arg(long, default_value_t = 32)]
    vessels: usize,
    /// Physics steps to time (after 10 warm-up steps).
    #[arg(long, default_value_t = 200)]
    steps: u64,
}

/// Peak resident memory of this process, bytes (Linux), if known.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

pub fn run(cmd: BenchCommand) -> Result<(), String> {
    let BenchCommand::World(args) = cmd;
    if args.steps == 0 {
        return Err("invalid bench: --steps must be at least 1".into());
    }
    let spec = islands_fleet(args.vessels)?;
    let mut world = World::new(&spec, Path::new(".")).map_err(|e| e.to_string())?;
    for _ in 0..10 {
        world.step();
    }
    world.timings = Default::default();
    let start = Instant::now();
    for _ in 0..args.steps {
        world.step();
    }
    let wall = start.elapsed().as_secs_f64();
    let steps_per_s = args.steps as f64 / wall;
    let report = serde_json::json!({
        "vessels": args.vessels,
        "triangles_per_hull": world.vessels[0].vessel.mesh.len(),
        "steps": args.steps,
        "wall_s": wall,
        "steps_per_s": steps_per_s,
        "vessel_steps_per_s": steps_per_s * args.vessels as f64,
        "real_time_factor": steps_per_s * spec.dt,
        "stage_ms_per_step": {
            "sea": 1e3 * world.timings.sea_s / args.steps as f64,
            "vessels": 1e3 * world.timings.vessels_s / args.steps as f64,
            "physics": 1e3 * world.timings.physics_s / args.steps as f64,
        },
        "peak_rss_mb": peak_rss().map(|b| b as f64 / 1048576.0),
    });
    println!(
        "{}",
        serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?
    );
    Ok(())
}
