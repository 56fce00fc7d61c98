//! The `aeolus` command line: the parser and its dispatch, one module per subcommand.

use crate::error::{CliError, CliResult};
use clap::{Parser, Subcommand};

use crate::{bench, eval, hull, ocean, run, suite, terrain, train_scene};

/// Aeolus: a simulator for teaching unmanned surface vessels to navigate safely.
///
/// All quantities are SI (m, s, m/s, kg) unless an option's name says otherwise (`_deg`).
/// The world frame is x east, y north, z up.
#[derive(Debug, Parser)]
#[command(name = "aeolus", version)]
pub struct Cli {
    /// What to do. Without a subcommand, `aeolus` runs the embedded default scenario.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario headless and print a JSON summary (the embedded default with no file).
    Run(run::RunArgs),
    /// Synthesise the spectral ocean: print its statistics as JSON, or draw it.
    Ocean(ocean::OceanArgs),
    /// Benchmarks of the simulator (JSON).
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    /// A procedural island (the paper's Algorithm 2): statistics and a relief picture.
    Terrain(terrain::TerrainArgs),
    /// Hull hydrostatics and the built-in vessel library.
    #[command(subcommand)]
    Hull(hull::HullCommand),
    /// A COLREG encounter suite (`paper`, `imazu` or a file) under a controller: scores,
    /// `report.json`, `report.md` and trajectory pictures.
    Eval(eval::EvalArgs),
    /// A scenario's camera frames (PNG) with COCO labels of the vessels in view, and a
    /// video where ffmpeg is installed.
    #[cfg(feature = "render")]
    Render(crate::render::RenderArgs),
    /// Synthetic detection images with COCO labels on the paper's curriculum (Fig. 5),
    /// split 0.8 / 0.1 / 0.1 into train, val and test.
    #[cfg(feature = "render")]
    Dataset(crate::dataset::DatasetArgs),
    /// Encounter suites: a seeded random one, written as a suite file.
    #[command(subcommand)]
    Suite(suite::SuiteCommand),
    /// The batched 32-agent training scene under a scripted policy: episode statistics
    /// per agent as JSON.
    TrainScene(train_scene::TrainSceneArgs),
}

/// A floating-point option `flag` must be finite and within [lo, hi] (`unit` after it).
pub(crate) fn check_flag(flag: &str, value: f64, lo: f64, hi: f64, unit: &str) -> CliResult {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "invalid {flag} {value:?}: allowed a finite value in [{lo:e}, {hi:e}]{unit}"
        )))
    }
}

/// A rayon pool of `threads` workers (all cores when None); results never depend on it.
pub(crate) fn thread_pool(threads: Option<usize>) -> CliResult<rayon::ThreadPool> {
    let threads =
        threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if !(1..=1024).contains(&threads) {
        return Err(format!("invalid --threads {threads}: allowed 1 to 1024").into());
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError::Usage(e.to_string()))
}

/// Runs the parsed command line.
pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        None => run::run(run::RunArgs::default()),
        Some(Command::Run(args)) => run::run(args),
        Some(Command::Ocean(args)) => ocean::run(args),
        Some(Command::Hull(cmd)) => hull::run(cmd),
        Some(Command::Terrain(args)) => terrain::run(args),
        Some(Command::Bench(cmd)) => bench::run(cmd),
        Some(Command::TrainScene(args)) => train_scene::run(args),
        Some(Command::Eval(args)) => eval::run(args),
        #[cfg(feature = "render")]
        Some(Command::Render(args)) => crate::render::run(args),
        #[cfg(feature = "render")]
        Some(Command::Dataset(args)) => crate::dataset::run(args),
        Some(Command::Suite(cmd)) => suite::run(cmd),
    }
}
