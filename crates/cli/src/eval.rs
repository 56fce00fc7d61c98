//! `aeolus eval`: a COLREG encounter suite run under a controller, scored, and written as
//! `report.json`, `report.md`, a trajectory picture per run and an overview sheet.

use std::io::IsTerminal;
use std::path::PathBuf;

use aeolus_sim::eval::plot::{case_picture, overview_sheet};
use aeolus_sim::eval::suite::SuiteSpec;
use aeolus_sim::eval::{EvalOptions, evaluate, own_controller};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use crate::error::{CliError, CliResult};

/// Options of `aeolus eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// The suite: `paper`, `imazu`, or a suite TOML file.
    pub suite: String,
    /// The own ship's controller: `autopilot` (no collision avoidance), `velocity_obstacle`
    /// or `sbmpc` (on its radar; add `:truth` for ground truth), `sbmpc_stand_on` (SB-MPC
    /// that holds course for a vessel it stands on for until 190 m, inside the early range
    /// from which Rule 17(a)(ii) lets it act when the give-way vessel has not), or
    /// `policy:PATH` (an exported policy, from the working folder, or `builtin:NAME`).
    #[arg(long, default_value = "autopilot")]
    pub own: String,
    /// Runs of every case (they differ by the sea's seed).
    #[arg(long, default_value_t = 1)]
    pub repeat: u64,
    /// Added to every case's seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output folder. [default: eval/SUITE]
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Side of each trajectory picture, pixels (0: no pictures).
    #[arg(long, default_value_t = 800)]
    pub pixels: usize,
    /// Worker threads (results are identical for any count). [default: all cores]
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: EvalArgs) -> CliResult {
    let suite = SuiteSpec::load(&args.suite)?;
    let own = own_controller(&args.own, &suite)?;
    if args.pixels != 0 && !(64..=4096).contains(&args.pixels) {
        return Err(format!("invalid --pixels {}: allowed 0 or 64 to 4096", args.pixels).into());
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("eval").join(&suite.name));
    std::fs::create_dir_all(&out)
        .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", out.display())))?;
    let pool = crate::cli::thread_pool(args.threads)?;
    let runs = suite.cases.len() as u64 * args.repeat;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(runs).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}",
        )?)
    };
    let options = EvalOptions {
        own,
        repeat: args.repeat,
        seed: args.seed,
        stop: Some(crate::interrupt::stop_flag()),
        ..EvalOptions::default()
    };
    let base = SuiteSpec::base_dir(&args.suite);
    let report = pool.install(|| {
        evaluate(&suite, &args.own, &options, base, |done, _| {
            bar.set_position(done as u64)
        })
    })?;
    bar.finish_and_clear();
    write(
        &out.join("report.json"),
        serde_json::to_string_pretty(&report)?,
    )?;
    let markdown = report.markdown();
    write(&out.join("report.md"), markdown.clone())?;
    if args.pixels > 0 {
        let pictures = out.join("pictures");
        std::fs::create_dir_all(&pictures)
            .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", pictures.display())))?;
        let drawn: Vec<_> = pool.install(|| {
            use rayon::prelude::*;
            report
                .cases
                .par_iter()
                .map(|c| case_picture(c, args.pixels))
                .collect()
        });
        for (c, picture) in report.cases.iter().zip(&drawn) {
            let name = format!("{}-{}.png", c.case, c.repeat);
            crate::png_file::write_png(picture, &pictures.join(name))?;
        }
        let columns = (drawn.len() as f64).sqrt().ceil() as usize;
        let sheet = overview_sheet(&drawn, columns, 320);
        crate::png_file::write_png(&sheet, &out.join("overview.png"))?;
    }
    if report.interrupted {
        eprintln!(
            "interrupted: {} of {runs} runs in the report",
            report.cases.len()
        );
    }
    eprintln!("wrote {}", out.display());
    let summary = markdown
        .split("\n\n")
        .take(3)
        .collect::<Vec<_>>()
        .join("\n\n");
    println!("{summary}");
    if report.interrupted {
        return Err(CliError::Interrupted(format!(
            "{} of {runs} runs in the report",
            report.cases.len()
        )));
    }
    Ok(())
}

fn write(path: &std::path::Path, text: String) -> CliResult {
    std::fs::write(path, text)
        .map_err(|e| CliError::Usage(format!("cannot write `{}`: {e}", path.display())))
}
