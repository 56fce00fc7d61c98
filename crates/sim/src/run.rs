//! Running a scenario to its end and summarising what happened.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use glam::DVec3;
use serde::Serialize;

use crate::recording::{Recorder, RecordingError};
use crate::world::{ScenarioSpec, World, WorldError};

/// What one vessel did during a run.
#[derive(Clone, Debug, Default, Serialize)]
pub struct VesselSummary {
    /// Distance travelled over ground, m.
    pub distance_m: f64,
    /// Mean speed over ground, m/s.
    pub mean_speed_m_s: f64,
    /// Largest speed over ground, m/s.
    pub max_speed_m_s: f64,
    /// Largest roll angle, degrees.
    pub max_roll_deg: f64,
    /// Largest pitch angle, degrees.
    pub max_pitch_deg: f64,
    /// Waypoints reached (autopilot).
    pub waypoints_reached: usize,
    /// Collisions with other vessels (contacts begun).
    pub vessel_collisions: usize,
    /// Collisions with terrain (contacts begun).
    pub terrain_collisions: usize,
    /// Smallest distance between centres of gravity to each other vessel, m.
    pub min_separation_m: BTreeMap<String, f64>,
    /// Final position (east, north, up), m.
    pub final_position_m: [f64; 3],
}

/// The JSON summary `aeolus run` prints.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Seed of the run.
    pub seed: u64,
    /// Whether the run was stopped before its duration (Ctrl-C).
    pub interrupted: bool,
    /// The recording written, if any, and its frames.
    pub recording: Option<RecordingSummary>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Physics steps.
    pub steps: u64,
    /// Wall-clock time, s.
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
    /// Per vessel, by name.
    pub vessels: BTreeMap<String, VesselSummary>,
}

/// The recording of a run.
#[derive(Clone, Debug, Serialize)]
pub struct RecordingSummary {
    /// The MCAP file.
    pub path: String,
    /// Frames recorded.
    pub frames: u64,
}

/// Options of [`run_scenario`] beyond the scenario itself.
#[derive(Debug, Default)]
pub struct RunOptions<'a> {
    /// Record to this MCAP file.
    pub record: Option<&'a Path>,
    /// Checked every step: when set, the run stops early (and the recording is finished).
    pub stop: Option<&'a std::sync::atomic::AtomicBool>,
}

/// Roll and pitch (rad) of a body orientation: the angles of its forward and port axes
/// out of the horizontal plane.
fn roll_pitch(q: glam::DQuat) -> (f64, f64) {
    let forward = q * DVec3::X;
    let port = q * DVec3::Y;
    (
        port.z.clamp(-1.0, 1.0).asin(),
        forward.z.clamp(-1.0, 1.0).asin(),
    )
}

/// Builds the world of `spec` (files relative to `base`) and runs it for its duration,
/// calling `progress(step, total)` after every step.
pub fn run_scenario(
    spec: &ScenarioSpec,
    base: &Path,
    progress: impl FnMut(u64, u64),
) -> Result<(World, RunSummary), WorldError> {
    run_scenario_with(spec, base, &RunOptions::default(), progress).map_err(|e| match e {
        RunError::World(w) => w,
        RunError::Recording(_) => unreachable!("no recording was asked for"),
    })
}

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scenario could not be built.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The recording failed.
    #[error(transparent)]
    Recording(#[from] RecordingError),
}

/// [`run_scenario`] with a recording and a stop flag.
pub fn run_scenario_with(
    spec: &ScenarioSpec,
    base: &Path,
    options: &RunOptions<'_>,
    mut progress: impl FnMut(u64, u64),
) -> Result<(World, RunSummary), RunError> {
    if spec.recording.every == 0 {
        return Err(WorldError::Invalid {
            key: "recording.every".into(),
            message: "0: allowed ≥ 1 step".into(),
        }
        .into());
    }
    let mut world = World::new(spec, base)?;
    let mut recorder = match options.record {
        Some(path) => {
            let mut r = Recorder::create(path, &world)?;
            r.record(&world);
            Some(r)
        }
        None => None,
    };
    let mut interrupted = false;
    let total = (spec.duration / spec.dt).round() as u64;
    let n = world.vessels.len();
    let mut summaries: Vec<VesselSummary> = vec![VesselSummary::default(); n];
    let mut last: Vec<DVec3> = (0..n).map(|i| world.body_state(i).position).collect();
    let mut was_colliding = vec![(false, false); n];
    let mut speed_sum = vec![0.0; n];
    let start = Instant::now();
    for step in 1..=total {
        if options
            .stop
            .is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed))
        {
            interrupted = true;
            break;
        }
        world.step();
        if let Some(r) = recorder.as_mut() {
            if step % spec.recording.every == 0 {
                r.record(&world);
            }
        }
        let states: Vec<_> = (0..n).map(|i| world.body_state(i)).collect();
        for i in 0..n {
            let s = &states[i];
            let sum = &mut summaries[i];
            sum.distance_m += (s.position - last[i]).truncate().length();
            last[i] = s.position;
            let speed = s.linear_velocity.truncate().length();
            speed_sum[i] += speed;
            sum.max_speed_m_s = sum.max_speed_m_s.max(speed);
            let (roll, pitch) = roll_pitch(s.orientation);
            sum.max_roll_deg = sum.max_roll_deg.max(roll.abs().to_degrees());
            sum.max_pitch_deg = sum.max_pitch_deg.max(pitch.abs().to_degrees());
            let flags = world.vessels[i].collision;
            if flags.vessel && !was_colliding[i].0 {
                sum.vessel_collisions += 1;
            }
            if flags.terrain && !was_colliding[i].1 {
                sum.terrain_collisions += 1;
            }
            was_colliding[i] = (flags.vessel, flags.terrain);
            for (j, other) in states.iter().enumerate() {
                if j != i {
                    let gap = (s.position - other.position).length();
                    let entry = sum
                        .min_separation_m
                        .entry(world.vessels[j].name.clone())
                        .or_insert(f64::INFINITY);
                    *entry = entry.min(gap);
                }
            }
        }
        progress(step, total);
    }
    let wall = start.elapsed().as_secs_f64();
    let mut vessels = BTreeMap::new();
    for (i, mut sum) in summaries.into_iter().enumerate() {
        sum.mean_speed_m_s = if total > 0 {
            speed_sum[i] / total as f64
        } else {
            0.0
        };
        sum.waypoints_reached = world.vessels[i].controller.waypoints_reached();
        sum.final_position_m = world.body_state(i).position.to_array();
        vessels.insert(world.vessels[i].name.clone(), sum);
    }
    let recording = match (recorder, options.record) {
        (Some(r), Some(path)) => {
            let frames = r.frames();
            r.finish()?;
            Some(RecordingSummary {
                path: path.display().to_string(),
                frames,
            })
        }
        _ => None,
    };
    let summary = RunSummary {
        seed: spec.seed,
        interrupted,
        recording,
        sim_time_s: world.time,
        steps: world.steps,
        wall_time_s: wall,
        real_time_factor: if wall > 0.0 {
            world.time / wall
        } else {
            f64::INFINITY
        },
        vessels,
    };
    Ok((world, summary))
}
