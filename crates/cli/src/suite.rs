//! `aeolus suite`: encounter suites — a seeded random one written as a suite file for
//! `aeolus eval`.

use std::path::PathBuf;

use aeolus_sim::eval::random::{RandomSuite, random_suite};
use clap::{Args, Subcommand};

use crate::error::{CliError, CliResult};

/// What `aeolus suite` does.
#[derive(Debug, Subcommand)]
pub enum SuiteCommand {
    /// Writes a seeded suite of random encounters (head-on, crossing give-way and stand-on,
    /// overtaking and overtaken, in turn) to OUT/random.toml.
    Random(RandomArgs),
}

/// Options of `aeolus suite random`.
#[derive(Debug, Args)]
pub struct RandomArgs {
    /// Cases.
    #[arg(long, default_value_t = 200)]
    pub n: usize,
    /// Seed of every draw.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Most targets of a case (each has 1 to this many).
    #[arg(long, default_value_t = 3)]
    pub max_targets: usize,
    /// An island beside each route, clear of every target's track by 30 m; the encounters are
    /// those of the same seed without.
    #[arg(long)]
    pub islands: bool,
    /// Output folder.
    #[arg(long, default_value = "suites")]
    pub out: PathBuf,
}

pub fn run(cmd: SuiteCommand) -> CliResult {
    let SuiteCommand::Random(args) = cmd;
    let suite = random_suite(&RandomSuite {
        cases: args.n,
        seed: args.seed,
        max_targets: args.max_targets,
        islands: args.islands,
    })?;
    let text = toml::to_string(&suite)
        .map_err(|e| CliError::Usage(format!("cannot write the suite as TOML: {e}")))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", args.out.display())))?;
    let path = args.out.join("random.toml");
    std::fs::write(&path, format!("# {}\n{text}", suite.description))
        .map_err(|e| CliError::Usage(format!("cannot write `{}`: {e}", path.display())))?;
    eprintln!("wrote {} ({} cases)", path.display(), suite.cases.len());
    println!("{}", path.display());
    Ok(())
}
