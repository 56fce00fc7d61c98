//! Running a scenario to its end and summarising what happened.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use glam::DVec3;
use serde::Serialize;

use aeolus_colreg::ScoreParams;

use crate::error::SimError;
use crate::eval::report::judge_targets;
use crate::eval::run::{CaseRun, sample};
use crate::recording::Recorder;
pub use crate::recording::RecordingSummary;
use crate::world::{CollisionFlags, Pilots, ScenarioSpec, World, WorldModel};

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
    /// Smallest distance between body origins to each other vessel, m (to the
    /// [`NEAREST_PAIRS`] nearest in a run of more than [`ALL_PAIRS_UP_TO`] vessels).
    pub min_separation_m: BTreeMap<String, f64>,
    /// The closest point of approach to each other vessel (the same ones): when, s, and
    /// how far between body origins, m.
    pub cpa: BTreeMap<String, Cpa>,
    /// The vessels it touched, in the order of first contact.
    pub collided_with: Vec<String>,
    /// When each waypoint was reached, s (its pilot's count going up).
    pub waypoint_times_s: Vec<f64>,
    /// Final position (east, north, up), m.
    pub final_position_m: [f64; 3],
}

/// Runs of up to this many vessels summarise every pair; larger ones, whose pairs would
/// grow as the square (35 MB of JSON for 1000 vessels), each vessel's nearest few.
pub const ALL_PAIRS_UP_TO: usize = 32;

/// Others summarised per vessel beyond [`ALL_PAIRS_UP_TO`] vessels: the nearest at CPA.
pub const NEAREST_PAIRS: usize = 5;

/// A closest point of approach.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Cpa {
    /// Simulation time, s.
    pub time_s: f64,
    /// Distance between body origins, m.
    pub distance_m: f64,
}

/// The JSON summary `aeolus run` prints.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Seed of the run.
    pub seed: u64,
    /// Whether the run was stopped before its duration: by Ctrl-C, SIGTERM, or a failed
    /// write of its recording.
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
    /// Which other vessels each vessel's `min_separation_m` and `cpa` hold: `all`, or
    /// `nearest 5` in a run of more than [`ALL_PAIRS_UP_TO`] vessels.
    pub pairs: String,
    /// Per vessel, by name.
    pub vessels: BTreeMap<String, VesselSummary>,
    /// The first vessel's encounter with each other vessel, by the other's name, judged
    /// as `aeolus eval` judges a case's (rules 13-17, `aeolus_colreg`'s default
    /// thresholds, tracks sampled every 0.2 s). Empty with one vessel or more than
    /// [`ALL_PAIRS_UP_TO`].
    pub colreg: BTreeMap<String, EncounterVerdict>,
}

/// The verdict on one encounter of the first vessel (see [`RunSummary::colreg`]).
#[derive(Clone, Debug, Serialize)]
pub struct EncounterVerdict {
    /// The situation, classified when the risk of collision arose.
    pub situation: aeolus_colreg::Situation,
    /// The rule judged ("13", "14", "15", or "—" for a safe passing).
    pub rule: String,
    /// Whether every requirement of the rule was met.
    pub passed: bool,
    /// The score in [0, 1].
    pub score: f64,
    /// Closest distance between the centres, m.
    pub min_distance_m: f64,
    /// The requirements that failed, in words.
    pub failures: Vec<String>,
}

/// The first vessel's tracks and contacts, sampled for its verdicts.
struct Judge {
    run: CaseRun,
    touched: Vec<bool>,
    every: u64,
}

impl Judge {
    /// A judge of `world`'s first vessel, or none where there is nothing (or too much) to
    /// judge.
    fn new(world: &World, dt: f64) -> Option<Self> {
        let n = world.vessels.len();
        if !(2..=ALL_PAIRS_UP_TO).contains(&n) {
            return None;
        }
        let mut run = CaseRun::empty(world, glam::DVec2::ZERO);
        let mut touched = vec![false; n - 1];
        sample(world, &mut run, &mut touched);
        Some(Self {
            run,
            touched,
            every: (0.2 / dt).round().max(1.0) as u64,
        })
    }

    fn add_step(&mut self, world: &World, step: u64) {
        for (k, t) in self.touched.iter_mut().enumerate() {
            *t |= world.touching(0, k + 1);
        }
        if step % self.every == 0 {
            sample(world, &mut self.run, &mut self.touched);
        }
    }

    fn verdicts(self) -> BTreeMap<String, EncounterVerdict> {
        let p = ScoreParams::default();
        judge_targets(&self.run, &p)
            .map(|(target, m, v)| {
                let verdict = EncounterVerdict {
                    situation: m.situation,
                    rule: v.rule,
                    passed: v.passed,
                    score: v.score,
                    min_distance_m: m.min_distance,
                    failures: v.failures,
                };
                (target.name.clone(), verdict)
            })
            .collect()
    }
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
) -> Result<(World, RunSummary), SimError> {
    run_scenario_with(spec, base, &RunOptions::default(), progress)
}

/// [`run_scenario`] with a recording and a stop flag.
pub fn run_scenario_with(
    spec: &ScenarioSpec,
    base: &Path,
    options: &RunOptions<'_>,
    mut progress: impl FnMut(u64, u64),
) -> Result<(World, RunSummary), SimError> {
    if spec.recording.every == 0 {
        return Err(SimError::invalid("recording.every", "0: allowed ≥ 1 step"));
    }
    let model = WorldModel::compile(spec, base)?;
    let mut world = World::new(model.clone(), spec.seed)?;
    let mut pilots = Pilots::new(&model);
    let mut recorder = match options.record {
        Some(path) => {
            let mut r = Recorder::create(path, &world)?;
            r.record(&world)?;
            Some(r)
        }
        None => None,
    };
    let mut record_error = None;
    let mut done = 0;
    let total = (spec.duration / spec.dt).round() as u64;
    let mut tally = Tally::new(&world);
    let mut judge = Judge::new(&world, spec.dt);
    let mut interrupted = false;
    let start = Instant::now();
    for step in 1..=total {
        if options
            .stop
            .is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed))
        {
            interrupted = true;
            break;
        }
        pilots.act(&mut world);
        world.step();
        tally.add_step(&world);
        tally.add_events(&world, &pilots);
        if let Some(j) = judge.as_mut() {
            j.add_step(&world, step);
        }
        done = step;
        progress(step, total);
        if let Some(r) = recorder.as_mut() {
            if step % spec.recording.every == 0 {
                if let Err(e) = r.record(&world) {
                    record_error = Some(e.to_string());
                    interrupted = true;
                    break;
                }
            }
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let vessels = tally.finish(&world, &pilots, done);
    let recording = recorder.map(|r| r.close(record_error)).transpose()?;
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
        pairs: if world.vessels.len() > ALL_PAIRS_UP_TO {
            format!("nearest {NEAREST_PAIRS}")
        } else {
            "all".into()
        },
        vessels,
        colreg: judge.map(Judge::verdicts).unwrap_or_default(),
    };
    Ok((world, summary))
}

/// The running totals behind each vessel's [`VesselSummary`]; the pairs in flat n × n
/// arrays (row: the vessel, column: the other).
struct Tally {
    summaries: Vec<VesselSummary>,
    last: Vec<DVec3>,
    was_colliding: Vec<CollisionFlags>,
    speed_sum: Vec<f64>,
    cpa: Vec<Cpa>,
}

impl Tally {
    fn new(world: &World) -> Self {
        let n = world.vessels.len();
        let far = Cpa {
            time_s: world.time,
            distance_m: f64::INFINITY,
        };
        Self {
            summaries: vec![VesselSummary::default(); n],
            last: (0..n).map(|i| world.body_state(i).position).collect(),
            was_colliding: vec![CollisionFlags::default(); n],
            speed_sum: vec![0.0; n],
            cpa: vec![far; n * n],
        }
    }

    /// Adds the step just taken: distance, speeds, attitude, contacts begun, separations.
    fn add_step(&mut self, world: &World) {
        let n = world.vessels.len();
        let states: Vec<_> = (0..n).map(|i| world.body_state(i)).collect();
        for (i, s) in states.iter().enumerate() {
            let sum = &mut self.summaries[i];
            sum.distance_m += (s.position - self.last[i]).truncate().length();
            self.last[i] = s.position;
            let speed = s.linear_velocity.truncate().length();
            self.speed_sum[i] += speed;
            sum.max_speed_m_s = sum.max_speed_m_s.max(speed);
            let (roll, pitch) = roll_pitch(s.orientation);
            sum.max_roll_deg = sum.max_roll_deg.max(roll.abs().to_degrees());
            sum.max_pitch_deg = sum.max_pitch_deg.max(pitch.abs().to_degrees());
            let (flags, was) = (world.vessels[i].collision, self.was_colliding[i]);
            sum.vessel_collisions += usize::from(flags.vessel && !was.vessel);
            sum.terrain_collisions += usize::from(flags.terrain && !was.terrain);
            self.was_colliding[i] = flags;
            for (j, other) in states.iter().enumerate() {
                let gap = (s.position - other.position).length();
                let cpa = &mut self.cpa[i * n + j];
                if j != i && gap < cpa.distance_m {
                    *cpa = Cpa {
                        time_s: world.time,
                        distance_m: gap,
                    };
                }
            }
        }
    }

    /// Adds the step's events: waypoints reached, and contacts with other vessels.
    fn add_events(&mut self, world: &World, pilots: &Pilots) {
        let n = world.vessels.len();
        for i in 0..n {
            let sum = &mut self.summaries[i];
            while sum.waypoint_times_s.len() < pilots.waypoints_reached(i) {
                sum.waypoint_times_s.push(world.time);
            }
            if !world.vessels[i].collision.vessel {
                continue;
            }
            for j in (0..n).filter(|&j| j != i) {
                let name = &world.vessels[j].name;
                if world.touching(i, j) && !sum.collided_with.contains(name) {
                    sum.collided_with.push(name.clone());
                }
            }
        }
    }

    /// The summaries by vessel name, after `steps` steps taken.
    fn finish(self, world: &World, pilots: &Pilots, steps: u64) -> BTreeMap<String, VesselSummary> {
        let mut vessels = BTreeMap::new();
        for (i, mut sum) in self.summaries.into_iter().enumerate() {
            sum.mean_speed_m_s = if steps > 0 {
                self.speed_sum[i] / steps as f64
            } else {
                0.0
            };
            sum.waypoints_reached = pilots.waypoints_reached(i);
            sum.final_position_m = world.body_state(i).position.to_array();
            let n = world.vessels.len();
            // No step, no separation to report.
            let mut others: Vec<usize> = (0..n).filter(|&j| j != i && steps > 0).collect();
            if n > ALL_PAIRS_UP_TO {
                let row = &self.cpa[i * n..(i + 1) * n];
                others.sort_by(|&a, &b| row[a].distance_m.total_cmp(&row[b].distance_m));
                others.truncate(NEAREST_PAIRS);
            }
            for j in others {
                let (name, cpa) = (&world.vessels[j].name, self.cpa[i * n + j]);
                sum.min_separation_m.insert(name.clone(), cpa.distance_m);
                sum.cpa.insert(name.clone(), cpa);
            }
            vessels.insert(world.vessels[i].name.clone(), sum);
        }
        vessels
    }
}
