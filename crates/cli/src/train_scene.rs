//! `aeolus train-scene`: the batched training scene run headless under a scripted policy,
//! with per-agent episode statistics as JSON.

use crate::error::{CliError, CliResult};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use std::sync::atomic::{AtomicBool, Ordering};

use aeolus_sim::recording::{Recorder, RecordingError};
use aeolus_sim::run::RecordingSummary;
use aeolus_sim::training::recording::{detections_json, sensor_update};
use aeolus_sim::training::{TrainingScene, TrainingSpec};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Who acts in the scene.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum Policy {
    /// Uniform random [thrust, yaw] ∈ [−1, 1]², seeded.
    Random,
    /// Steer for the waypoint (yaw ∝ the heading error β), at 70 % thrust.
    #[default]
    Autopilot,
}

/// Options of `aeolus train-scene`.
#[derive(Debug, Args)]
pub struct TrainSceneArgs {
    /// Training-scene TOML file (`TrainingSpec`; every key optional). [default: 4 × 4
    /// areas of 500 m, 2 agents each]
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Decision steps to run (each is `decision_period` physics steps).
    #[arg(long, default_value_t = 1000)]
    pub steps: u64,
    /// Who acts.
    #[arg(long, value_enum, default_value_t = Policy::Autopilot)]
    pub policy: Policy,
    /// Override the scene's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (results are identical for any count). [default: all cores]
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Record the run (every decision) with the sensors to this MCAP file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the output even if it exists and is not an MCAP recording.
    #[arg(long)]
    pub force: bool,
    /// Leave the sea-surface patch out of the recording (most of its size).
    #[arg(long)]
    pub no_ocean_patch: bool,
}

/// A training-scene file: the keys of `TrainingSpec`, and optionally a `[ppo]` table, the
/// trainer's hyperparameters (`python -m aeolus.train`; every shipped recipe has one),
/// which the scene does not read and which is left out here as the trainer leaves it out.
fn load(config: Option<&Path>) -> CliResult<TrainingSpec> {
    use aeolus_sim::scenario_file::{parse_toml, read_config};
    let Some(p) = config else {
        return Ok(TrainingSpec::default());
    };
    let (text, origin) = (read_config(p)?, p.display().to_string());
    let mut table: toml::Table = parse_toml(&text, &origin)?;
    if table.remove("ppo").is_none() {
        // Parsed as the scene itself, so that an error names its line.
        return Ok(parse_toml(&text, &origin)?);
    }
    toml::Value::Table(table).try_into().map_err(|source| {
        aeolus_sim::SimError::Parse {
            origin,
            source: Box::new(source),
        }
        .into()
    })
}

/// What a run of the scene did.
pub struct SceneRun {
    pub scene: TrainingScene,
    /// Wall-clock time of the decisions, s.
    pub wall_s: f64,
    /// Decision steps taken.
    pub decisions: u64,
    /// Stopped early: by a signal, or a failed write of the recording.
    pub interrupted: bool,
    /// The recording written, if any.
    pub recording: Option<RecordingSummary>,
}

/// The scripted policy's actions for the current observations.
fn act(
    policy: Policy,
    scene: &TrainingScene,
    obs: &[f32],
    rng: &mut ChaCha8Rng,
    actions: &mut [[f64; 2]],
) {
    let len = scene.model.layout.len;
    let beta = scene.model.layout.slice("o_wp.beta").map_or(1, |s| s.start);
    for (i, a) in actions.iter_mut().enumerate() {
        *a = match policy {
            Policy::Random => [rng.random_range(-1.0..=1.0), rng.random_range(-1.0..=1.0)],
            Policy::Autopilot => {
                let b = obs[i * len + beta] as f64;
                [0.7, (4.0 * b).clamp(-1.0, 1.0)]
            }
        };
    }
}

/// Records one decision: the world and the sensors.
fn record(r: &mut Recorder, scene: &TrainingScene) -> Result<(), RecordingError> {
    r.record(&scene.world)?;
    r.record_sensors(
        scene.world.time,
        &sensor_update(scene),
        &detections_json(scene),
    )
}

/// The scene's run, timed, stopping early on Ctrl-C or SIGTERM when `stop` is given.
pub fn run_scene(
    args: &TrainSceneArgs,
    show_progress: bool,
    stop: Option<&AtomicBool>,
) -> CliResult<SceneRun> {
    let mut spec = load(args.config.as_deref())?;
    if let Some(seed) = args.seed {
        spec.seed = seed;
    }
    if args.steps == 0 {
        return Err("invalid --steps 0: allowed at least 1".into());
    }
    if let Some(path) = &args.out {
        let inputs: Vec<&Path> = args.config.iter().map(PathBuf::as_path).collect();
        crate::output::check_recording(path, &inputs, args.force)?;
    }
    let pool = crate::cli::thread_pool(args.threads)?;
    let base = args
        .config
        .as_deref()
        .and_then(Path::parent)
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let bar = if !show_progress || args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(args.steps).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} decisions, {per_sec}, eta {eta}",
        )?)
    };
    pool.install(|| {
        let mut scene = TrainingScene::new(&spec, &base)?;
        let mut recorder = match &args.out {
            Some(path) => {
                let mut r =
                    Recorder::create(path, &scene.world)?.with_ocean_patch(!args.no_ocean_patch);
                r.enable_sensors()?;
                Some(r)
            }
            None => None,
        };
        let mut batch = scene.new_batch();
        scene.observe_all(&mut batch);
        let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
        rng.set_stream(u64::MAX - 1);
        let mut actions = vec![[0.0f64; 2]; scene.len()];
        let (mut decisions, mut interrupted, mut error) = (0, false, None);
        let start = Instant::now();
        while decisions < args.steps {
            if stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                interrupted = true;
                break;
            }
            act(
                args.policy,
                &scene,
                &batch.observations,
                &mut rng,
                &mut actions,
            );
            scene.step(&actions, &mut batch)?;
            decisions += 1;
            bar.inc(1);
            if let Some(Err(e)) = recorder.as_mut().map(|r| record(r, &scene)) {
                (interrupted, error) = (true, Some(e.to_string()));
                break;
            }
        }
        let wall_s = start.elapsed().as_secs_f64();
        bar.finish_and_clear();
        let recording = recorder.map(|r| r.close(error)).transpose()?;
        Ok(SceneRun {
            scene,
            wall_s,
            decisions,
            interrupted,
            recording,
        })
    })
}

pub fn run(args: TrainSceneArgs) -> CliResult {
    let SceneRun {
        scene,
        wall_s: wall,
        decisions,
        interrupted,
        recording,
    } = run_scene(&args, true, Some(crate::interrupt::stop_flag()))?;
    let physics_steps = decisions * scene.spec().decision_period as u64;
    let agents: Vec<serde_json::Value> = scene
        .agents
        .iter()
        .map(|a| {
            let s = &a.stats;
            let per_step = |v: f64| v / physics_steps as f64;
            serde_json::json!({
                "area": a.area,
                "episodes": s.episodes,
                "waypoints_reached": s.waypoints_reached,
                "collision_ends": s.collision_ends,
                "truncations": s.truncations,
                "collision_steps": s.collision_steps,
                "mean_episode_length_ratio": (s.episodes > 0).then(|| s.length_ratio_sum / s.episodes as f64),
                "mean_episode_return": (s.episodes > 0).then(|| s.return_sum / s.episodes as f64),
                "mean_reward_per_step": {
                    "reward": per_step(s.terms.reward),
                    "r_n": per_step(s.terms.r_n),
                    "r_s": per_step(s.terms.r_s),
                    "r_d": per_step(s.terms.r_d),
                    "r_x": per_step(s.terms.r_x),
                    "r_col": per_step(s.terms.r_col),
                    "omega": per_step(s.terms.omega),
                },
            })
        })
        .collect();
    let report = serde_json::json!({
        "agents": scene.len(),
        "interrupted": interrupted,
        "recording": recording,
        "decision_steps": decisions,
        "physics_steps": physics_steps,
        "simulated_s": physics_steps as f64 * scene.spec().dt,
        "wall_s": wall,
        "agent_steps_per_s": (physics_steps * scene.len() as u64) as f64 / wall,
        "observation_length": scene.model.layout.len,
        "observation_layout_version": scene.model.layout.version,
        "per_agent": agents,
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    match recording {
        Some(RecordingSummary {
            error: Some(e),
            frames,
            ..
        }) => {
            return Err(CliError::Usage(format!(
                "the run stopped after {decisions} decisions: {e} ({frames} before it are in the file)"
            )));
        }
        Some(r) => eprintln!("recorded {} decisions to {}", r.frames, r.path),
        None => {}
    }
    if interrupted {
        return Err(CliError::Interrupted(format!(
            "stopped after {decisions} of {} decisions",
            args.steps
        )));
    }
    Ok(())
}
