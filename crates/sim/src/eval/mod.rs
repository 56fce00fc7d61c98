//! The COLREG benchmark: encounter suites ([`suite`]), their cases run under the
//! controller being evaluated ([`run`]), scored with `aeolus-colreg` and tallied
//! ([`report`]), and drawn as trajectory pictures ([`plot`]).
//!
//! ```no_run
//! use aeolus_sim::eval::{EvalOptions, evaluate, own_controller, suite::SuiteSpec};
//!
//! let suite = SuiteSpec::load("imazu")?;
//! let options = EvalOptions { own: own_controller("autopilot", &suite)?, ..Default::default() };
//! let report = evaluate(&suite, "autopilot", &options, std::path::Path::new("."), |_, _| {})?;
//! println!("{}", report.markdown());
//! # Ok::<(), aeolus_sim::SimError>(())
//! ```

pub mod encounter;
pub mod plot;
pub mod random;
pub mod report;
pub mod run;
pub mod suite;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use aeolus_colav::sbmpc::SbmpcParams;
use aeolus_colreg::ScoreParams;
use rayon::prelude::*;

use crate::error::SimError;
use crate::world::ControllerSpec;
use crate::world::colav_pilot::Sensing;
use report::{CaseReport, SuiteReport, score_case};
use run::{RunOptions, WAYPOINT_RADIUS, run_case};
use suite::SuiteSpec;

/// How a suite is evaluated.
#[derive(Clone, Debug)]
pub struct EvalOptions {
    /// The own ship's controller.
    pub own: ControllerSpec,
    /// Runs of every case; they differ by the sea's seed. Default 1.
    pub repeat: u64,
    /// Added to every case's seed. Default 0.
    pub seed: u64,
    /// The score parameters.
    pub params: ScoreParams,
    /// Checked before each run: once set, the runs not yet begun are left out and the
    /// report says it was interrupted.
    pub stop: Option<&'static AtomicBool>,
}

impl Default for EvalOptions {
    fn default() -> Self {
        Self {
            own: ControllerSpec::External,
            repeat: 1,
            seed: 0,
            params: ScoreParams::default(),
            stop: None,
        }
    }
}

/// The range at which `sbmpc_stand_on` begins to act for a vessel it stands on for, m
/// (on its radar, to the hull): under the benchmark's early range of 200 m between
/// centres ([`ScoreParams::early_range`]), from which a stand-on vessel may act when its
/// give-way vessel has not (Rule 17(a)(ii), [`aeolus_colreg::stand_on_free_range`]), so
/// that its first manoeuvre comes when action is allowed against the benchmark's targets,
/// which never give way. It does not ask whether the give-way vessel acted; one that had
/// would leave it to hold on to the late range (Rule 17(b)), which SB-MPC's d_safe of
/// 90 m does not keep.
pub const SBMPC_STAND_ON_RANGE: f64 = 190.0;

/// The controller the command line names for the own ship of `suite`, cruising at the
/// suite's own-ship speed: `autopilot` (no collision avoidance), `velocity_obstacle` or
/// `sbmpc` (on the radar; `velocity_obstacle:truth`, `sbmpc:truth` on ground truth), or
/// `sbmpc_stand_on` (SB-MPC that stands on for its stand-on targets until they are
/// [`SBMPC_STAND_ON_RANGE`] off), or `policy:PATH` (a file, from the working folder, or `builtin:NAME`; held to the suite's own-ship speed, as the
/// cases' meeting times assume it).
pub fn own_controller(name: &str, suite: &SuiteSpec) -> Result<ControllerSpec, SimError> {
    let (speed, radius) = (suite.own_speed, WAYPOINT_RADIUS);
    let sensing = |rest: Option<&str>| match rest {
        None | Some("radar") => Some(Sensing::Radar),
        Some("truth") => Some(Sensing::Truth),
        Some(_) => None,
    };
    let (head, rest) = match name.split_once(':') {
        Some((h, r)) => (h, Some(r)),
        None => (name, None),
    };
    let spec = match (head, rest) {
        ("autopilot", None) => Some(ControllerSpec::Autopilot { speed, radius }),
        ("velocity_obstacle", r) => sensing(r).map(|sensing| ControllerSpec::VelocityObstacle {
            speed,
            radius,
            sensing,
            params: Default::default(),
        }),
        ("sbmpc", r) => sensing(r).map(|sensing| ControllerSpec::Sbmpc {
            speed,
            radius,
            sensing,
            params: Default::default(),
        }),
        ("sbmpc_stand_on", r) => sensing(r).map(|sensing| ControllerSpec::Sbmpc {
            speed,
            radius,
            sensing,
            params: SbmpcParams {
                stand_on_range: Some(SBMPC_STAND_ON_RANGE),
                ..Default::default()
            },
        }),
        ("policy", Some(path)) if !path.is_empty() => Some(ControllerSpec::Policy {
            path: caller_path(path)?,
            radius,
            speed: Some(speed),
        }),
        _ => None,
    };
    spec.ok_or_else(|| {
        SimError::invalid(
            "own",
            format!(
                "`{name}`: allowed `autopilot`, `velocity_obstacle[:truth]`, `sbmpc[:truth]`, `sbmpc_stand_on[:truth]` or `policy:PATH`"
            ),
        )
    })
}

/// A policy file the caller names (a command line's `--own policy:PATH`, Python's
/// `evaluate`) is a path from the caller's working folder, as any path it gives, and is
/// made absolute here: the files of a scenario and of a suite are read from the folder
/// of their file instead (the `base` of [`evaluate`]). `builtin:NAME` stays as it is.
fn caller_path(path: &str) -> Result<PathBuf, SimError> {
    let p = Path::new(path);
    if path.starts_with(crate::policy::BUILTIN_PREFIX) || p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    std::path::absolute(p).map_err(|e| SimError::invalid("own", format!("`{path}`: {e}")))
}

/// Runs every case of `suite` `options.repeat` times in parallel (files relative to
/// `base`), calling `progress(done, total)` as runs finish, and scores them; `own` names
/// the controller in the report.
pub fn evaluate(
    suite: &SuiteSpec,
    own: &str,
    options: &EvalOptions,
    base: &Path,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<SuiteReport, SimError> {
    options
        .params
        .validate()
        .map_err(|e| SimError::invalid("params", e.to_string()))?;
    if options.repeat == 0 {
        return Err(SimError::invalid("repeat", "0: allowed at least 1"));
    }
    let clock = Instant::now();
    let jobs: Vec<(usize, u64)> = (0..suite.cases.len())
        .flat_map(|c| (0..options.repeat).map(move |r| (c, r)))
        .collect();
    let done = AtomicUsize::new(0);
    let cases = jobs
        .par_iter()
        .with_max_len(1)
        .map(|&(c, repeat)| -> Result<Option<CaseReport>, SimError> {
            if options.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return Ok(None);
            }
            let case = &suite.cases[c];
            let run = run_case(
                suite,
                case,
                &RunOptions {
                    own: options.own.clone(),
                    seed_offset: options.seed.wrapping_add(repeat),
                    params: options.params,
                    ..RunOptions::default()
                },
                base,
            )?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, jobs.len());
            Ok(Some(score_case(case, repeat, &run, &options.params)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let interrupted = cases.iter().any(Option::is_none);
    let mut report = SuiteReport::new(
        &suite.name,
        own,
        options.params,
        cases.into_iter().flatten().collect(),
        clock.elapsed().as_secs_f64(),
    );
    report.interrupted = interrupted;
    Ok(report)
}
