//! `aeolus run`: a scenario, headless, to its end; a JSON summary on stdout.

use crate::error::{CliError, CliResult};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use aeolus_sim::run::{RunOptions, run_scenario_with};
use aeolus_sim::scenario_file::scenario_or_default;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

/// Options of `aeolus run`.
#[derive(Debug, Default, Args)]
pub struct RunArgs {
    /// Scenario TOML file. [default: the embedded crossing encounter,
    /// assets/scenarios/default.toml]
    scenario: Option<PathBuf>,
    /// Simulated duration, s (overrides the scenario's).
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Seed of the run (overrides the scenario's).
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Worker threads (results are identical for any count). [default: all cores]
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Record the run to this MCAP file (open it in Foxglove). [default: run.mcap]
    #[arg(long, value_name = "RUN.mcap")]
    out: Option<PathBuf>,
    /// Do not record.
    #[arg(long, conflicts_with = "out")]
    no_record: bool,
    /// Leave the sea-surface patch out of the recording (most of its size).
    #[arg(long)]
    no_ocean_patch: bool,
    /// Overwrite the output even if it exists and is not an MCAP recording.
    #[arg(long)]
    force: bool,
}

pub fn run(args: RunArgs) -> CliResult {
    let (mut spec, base) = scenario_or_default(args.scenario.as_deref())?;
    if let Some(d) = args.duration {
        let longest = aeolus_sim::world::model::MAX_DURATION;
        crate::cli::check_flag("--duration", d, 0.0, longest, " s")?;
        spec.duration = d;
    }
    if let Some(seed) = args.seed {
        spec.seed = seed;
    }
    if args.no_ocean_patch {
        spec.recording.ocean = false;
    }
    let pool = crate::cli::thread_pool(args.threads)?;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(0).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} steps, {per_sec}, eta {eta}",
        )?)
    };
    let out = (!args.no_record).then(|| {
        args.out
            .clone()
            .unwrap_or_else(|| PathBuf::from("run.mcap"))
    });
    if let Some(path) = &out {
        let inputs: Vec<&Path> = args.scenario.iter().map(PathBuf::as_path).collect();
        crate::output::check_recording(path, &inputs, args.force)?;
    }
    let options = RunOptions {
        record: out.as_deref(),
        stop: Some(crate::interrupt::stop_flag()),
    };
    let result = pool.install(|| {
        run_scenario_with(&spec, &base, &options, |step, total| {
            if step == 1 {
                bar.set_length(total);
            }
            bar.set_position(step);
        })
    });
    bar.finish_and_clear();
    let (world, summary) = result?;
    for w in &world.model.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(e) = world.sea.gpu_fallback() {
        eprintln!("warning: {e}; the ocean continued on the CPU");
    }
    println!("{}", serde_json::to_string_pretty(&summary)?);
    match &summary.recording {
        Some(r) if r.error.is_some() => Err(CliError::Usage(format!(
            "the run stopped at {:.2} s: {} ({} frames before it are in the file)",
            summary.sim_time_s,
            r.error.as_deref().unwrap_or_default(),
            r.frames
        ))),
        Some(r) => {
            eprintln!(
                "recorded {} frames to {} (open it in Foxglove with assets/foxglove/aeolus.json)",
                r.frames, r.path
            );
            interrupted(&summary)
        }
        None => interrupted(&summary),
    }
}

fn interrupted(summary: &aeolus_sim::run::RunSummary) -> CliResult {
    if summary.interrupted {
        Err(CliError::Interrupted(format!(
            "stopped at {:.2} s of simulated time",
            summary.sim_time_s
        )))
    } else {
        Ok(())
    }
}
