//! `aeolus`: the headless Aeolus simulator.
//!
//! The command line is the one place that prints, draws progress bars, handles Ctrl-C
//! and writes PNG files; the library crates it drives do none of these.

mod bench;
mod cli;
#[cfg(feature = "render")]
mod dataset;
mod error;
mod eval;
mod hull;
mod interrupt;
mod ocean;
mod output;
mod png_file;
#[cfg(feature = "render")]
mod render;
mod run;
mod suite;
mod terrain;
mod train_scene;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            match err {
                error::CliError::Interrupted(_) => eprintln!("{err}"),
                _ => eprintln!("error: {err}"),
            }
            std::process::ExitCode::from(err.exit_code())
        }
    }
}
