//! The batched training scene: every agent acts, the world steps, the sensors sweep, the
//! rewards are summed and finished episodes restart — all in preallocated buffers.

use std::path::Path;
use std::sync::Arc;

use aeolus_hull::Action;
use aeolus_sensors::{
    CameraPose, Detection, Detector, RadarState, SonarReturn, VisibleVessel, fuse_detections,
    radar_step, sonar_scan, visible_vessels,
};
use glam::{DVec2, DVec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::encounters;
use super::spec::{Autoreset, TrainingSpec};
use crate::error::SimError;
use crate::task::Steering;
use crate::task::{
    EncounterMemory, EpisodeStatus, ObservationInput, ObservationLayout, Outcome, OwnMotion,
    RewardInput, RewardTerms, observe, outcome, step_reward, terminal_reward, update_situations,
};
use crate::terrain::IslandSpec;
use crate::world::controller::Helm;
use crate::world::{
    ControllerInput, ControllerSpec, RegionSpec, ScenarioSpec, StartPose, VesselEntry, WallSpec,
    World, WorldModel,
};

/// One agent's episode and sensors (the data; the task's functions are pure).
#[derive(Clone, Debug)]
pub struct Agent {
    /// Its training area (row-major in the grid).
    pub area: usize,
    /// Its own random stream (spawns and waypoints), ChaCha8 with stream = agent index.
    pub rng: ChaCha8Rng,
    /// The current waypoint (east, north), m.
    pub waypoint: DVec2,
    /// The waypoint of the previous episode (where a failed episode restarts), m.
    pub previous_waypoint: DVec2,
    /// Distance to the waypoint when the episode began, d_WP^{τ(t=0)}, m.
    pub initial_distance: f64,
    /// Physics steps in this episode.
    pub steps: u64,
    /// Physics steps in collision in this episode.
    pub collision_steps: u64,
    /// The sonar's last returns.
    pub sonar: Vec<SonarReturn>,
    /// Time since the sonar last pinged, s.
    pub since_ping: f64,
    /// The radar and its tracks.
    pub radar: RadarState,
    /// The camera's last detections (empty without a camera).
    pub detections: Vec<Detection>,
    /// The detector's noise stream (ChaCha8, stream = agents + agent index), apart from
    /// `rng` so that fitting a camera does not change the waypoints.
    pub detector_rng: ChaCha8Rng,
    /// Scratch: the vessels in view.
    visible: Vec<VisibleVessel>,
    /// The encounters under way for the COLREG shaping (see
    /// [`crate::task::update_situations`]; empty unless the shaping is enabled).
    pub encounters: Vec<EncounterMemory>,
    /// Sum of the rewards of this episode.
    pub episode_return: f64,
    /// How its last episode ended ([`Outcome::Running`] before the first end).
    pub outcome: Outcome,
    /// Its episode ended in the last step and restarts at the end of this one
    /// ([`Autoreset::NextStep`]); meanwhile its action is ignored.
    pub pending_reset: bool,
    /// What the agent has done so far.
    pub stats: AgentStats,
    /// Its SB-MPC pilot's scratch, where the trainer steers it as traffic
    /// ([`TrainingScene::sbmpc_actions`]); reset with every episode.
    pub traffic: crate::world::sbmpc_helm::SbmpcHelm,
    /// The heading loop that holds its course action (`[action] steering = "course"`);
    /// reset with every episode.
    pub course_helm: Helm,
    /// The thrust action of its last decision, which a cruise speed (`[action]
    /// cruise_speed`) caps anew every physics step.
    pub thrust: f64,
}

/// Per-agent totals over a run, for logs and the `train-scene` summary.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct AgentStats {
    /// Episodes finished.
    pub episodes: u64,
    /// Episodes ended at the waypoint.
    pub waypoints_reached: u64,
    /// Episodes ended by T_Col steps in collision.
    pub collision_ends: u64,
    /// Episodes truncated at T_max.
    pub truncations: u64,
    /// Physics steps in collision, over all episodes.
    pub collision_steps: u64,
    /// Episodes begun with a waypoint that meets an area-mate (`encounters`).
    pub encounters: u64,
    /// Sum over finished episodes of their length over T_max.
    pub length_ratio_sum: f64,
    /// Sum over finished episodes of their returns.
    pub return_sum: f64,
    /// Every reward term summed over all steps.
    pub terms: RewardTerms,
}

/// What one batched step returns, one row per agent (preallocated, reused).
#[derive(Clone, Debug, Default)]
pub struct StepBatch {
    /// Observations after the step (of the new episode for agents that were reset),
    /// agents × layout length, row-major.
    pub observations: Vec<f32>,
    /// Reward of the step, summed over the decision period (terminal rewards included).
    pub rewards: Vec<f32>,
    /// How each episode stands after the step ([`Outcome::Running`] unless it ended).
    pub outcomes: Vec<Outcome>,
    /// The episode ended by the task (waypoint reached, or too long in collision).
    pub terminated: Vec<bool>,
    /// The episode ended by the time limit T_max.
    pub truncated: Vec<bool>,
    /// The last observation of the episode that ended, for agents that were reset
    /// (zeros elsewhere), agents × layout length.
    pub final_observations: Vec<f32>,
    /// Every reward term, summed over the decision period.
    pub terms: Vec<RewardTerms>,
    /// Whether the vessel was in collision at the end of the step.
    pub collision: Vec<bool>,
    /// Distance to the nearest tracked vessel, m (∞ without tracks).
    pub nearest_target: Vec<f64>,
}

/// The scene: the world with every agent's vessel, and the agents (the data).
#[derive(Debug)]
pub struct TrainingScene {
    /// The compiled scene (shared, immutable).
    pub model: Arc<TrainingModel>,
    /// The seed of this scene's sea, spawns, waypoints and sensor noise.
    pub seed: u64,
    /// The world (all areas, one ocean).
    pub world: World,
    /// The agents, in the world's vessel order.
    pub agents: Vec<Agent>,
    /// Wall-clock seconds spent sensing, summed over decisions: the sonar, radar and camera
    /// of every agent, with the sea's next synthesis running beside them (whose own time is
    /// in the world's [`crate::world::StepTimings::sea_s`]).
    pub sense_s: f64,
}

/// Lower-left corner of area `a` of a `grid`-wide grid of `size` m areas centred on the
/// origin.
pub(crate) fn area_origin(a: usize, grid: usize, size: f64) -> DVec2 {
    let half = 0.5 * grid as f64 * size;
    DVec2::new(
        (a % grid) as f64 * size - half,
        (a / grid) as f64 * size - half,
    )
}

/// A uniform random point of area `a`, `margin` from its walls.
fn random_point(rng: &mut ChaCha8Rng, a: usize, spec: &TrainingSpec) -> DVec2 {
    let o = area_origin(a, spec.grid, spec.area_size);
    let span = spec.area_size - 2.0 * spec.spawn_margin;
    o + DVec2::splat(spec.spawn_margin)
        + DVec2::new(rng.random::<f64>(), rng.random::<f64>()) * span
}

/// Tries for a point in open water before giving up.
const SPAWN_TRIES: usize = 10_000;

/// The compiled training scene: its world model (islands, walls, regions, the agents'
/// vessels) and what follows from the configuration alone. Scenes and their resets are
/// made from it without regenerating any of it.
#[derive(Debug)]
pub struct TrainingModel {
    /// The configuration it was compiled from (its `seed` laid out the islands).
    pub spec: TrainingSpec,
    /// The world model: every area's island and walls, one region per area.
    pub world: Arc<WorldModel>,
    /// The observation layout.
    pub layout: ObservationLayout,
    /// T_max, physics steps.
    pub max_steps: u64,
    /// U_max of the vessel, m/s.
    pub max_speed: f64,
    /// Height of the body origin at the still-water equilibrium, m (for spawns).
    pub rest_z: f64,
}

impl TrainingModel {
    /// Checks `spec` and compiles its scene; a vessel file is looked up relative to
    /// `base`. The islands are laid out by `spec.seed`.
    pub fn compile(spec: &TrainingSpec, base: &Path) -> Result<Arc<Self>, SimError> {
        spec.validate()?;
        // Every agent's vessel is the configuration's `vessel`: name it so in errors.
        let world = WorldModel::compile(&scenario_of(spec), base).map_err(|e| match e {
            SimError::Vessel { vessel, source, .. } => SimError::Vessel {
                key: "vessel".into(),
                vessel,
                source,
            },
            e => e,
        })?;
        let vessel = &world.vessels[0].vessel;
        let max_speed = vessel.spec.max_speed;
        let rest_z = -aeolus_hull::hydrostatics::equilibrium_draft(
            &vessel.mesh,
            vessel.spec.mass,
            &spec.hull_forces,
        )
        .map_err(|source| SimError::Vessel {
            key: "vessel".into(),
            vessel: spec.vessel.display().to_string(),
            source,
        })?;
        Ok(Arc::new(Self {
            spec: spec.clone(),
            layout: ObservationLayout::new(spec.sonar.rays, &spec.observation),
            max_steps: spec.episode_steps(max_speed),
            max_speed,
            rest_z,
            world,
        }))
    }
}

/// Spacing of the parked vessels, m: clear of each other for hulls up to the 120 m cargo
/// ship (whose bounding circles need 2 × 60 m).
const PARK_SPACING: f64 = 150.0;

/// The world of the scene: one island per area at a random point of its area's central
/// half, the enclosures' walls, one physics region per area, and the agents' vessels
/// parked in a square block south of the grid (150 m apart, clear of each other whatever
/// the hull, inside the world's extent for any allowed agent count) until their spawns
/// are drawn.
fn scenario_of(spec: &TrainingSpec) -> ScenarioSpec {
    let n = spec.agents();
    let columns = (n as f64).sqrt().ceil().max(1.0) as usize;
    let areas = spec.grid * spec.grid;
    let half = 0.5 * spec.grid as f64 * spec.area_size;
    ScenarioSpec {
        seed: spec.seed,
        dt: spec.dt,
        duration: 0.0,
        sea: spec.sea.clone(),
        hull_forces: spec.hull_forces,
        recording: Default::default(),
        islands: if spec.islands {
            islands_of(spec)
        } else {
            Vec::new()
        },
        walls: walls_of(spec),
        weather: spec.weather,
        collision_tolerance: spec.collision_tolerance,
        ccd: None,
        cameras: Vec::new(),
        // The walled areas cannot reach each other: each is a rapier world of its own, all
        // stepped in parallel.
        regions: (0..areas)
            .map(|a| {
                let o = area_origin(a, spec.grid, spec.area_size);
                RegionSpec {
                    min: o.to_array(),
                    max: (o + DVec2::splat(spec.area_size)).to_array(),
                }
            })
            .collect(),
        vessels: (0..n)
            .map(|i| VesselEntry {
                name: format!("agent{i}"),
                vessel: spec.vessel.clone(),
                start: StartPose {
                    x: -half + PARK_SPACING * (i % columns) as f64,
                    y: -half - 1e3 - PARK_SPACING * (i / columns) as f64,
                    ..Default::default()
                },
                controller: ControllerSpec::External,
                waypoints: Vec::new(),
            })
            .collect(),
    }
}

/// One island per area, each at a random point of its area's central half, with its own
/// noise seed.
fn islands_of(spec: &TrainingSpec) -> Vec<IslandSpec> {
    let mut layout_rng = ChaCha8Rng::seed_from_u64(spec.seed);
    layout_rng.set_stream(u64::MAX);
    (0..spec.area_count())
        .map(|a| {
            let o = area_origin(a, spec.grid, spec.area_size);
            let c = o
                + DVec2::splat(0.25 * spec.area_size)
                + DVec2::new(layout_rng.random::<f64>(), layout_rng.random::<f64>())
                    * (0.5 * spec.area_size);
            IslandSpec {
                centre: c.to_array(),
                size: 0.6 * spec.area_size,
                grid: spec.island_grid,
                seed: Some(spec.seed.wrapping_mul(1_000_003).wrapping_add(a as u64)),
                params: Default::default(),
            }
        })
        .collect()
}

/// The enclosures: the grid lines, each shared by the areas on either side.
fn walls_of(spec: &TrainingSpec) -> Vec<WallSpec> {
    let half = 0.5 * spec.grid as f64 * spec.area_size;
    let mut walls = Vec::new();
    for k in 0..=spec.grid {
        let at = k as f64 * spec.area_size - half;
        for (from, to) in [([at, -half], [at, half]), ([-half, at], [half, at])] {
            walls.push(WallSpec {
                from,
                to,
                height: 3.0,
                thickness: 1.0,
            });
        }
    }
    walls
}

/// Every agent of `model`, its vessel placed at rest at a random spawn in open water of
/// its area (clear of the agents before it) with a random heading; its streams seeded by
/// `seed` (ChaCha8, stream = agent index; the detector's, agents + index).
fn spawn_agents(
    model: &TrainingModel,
    world: &mut World,
    seed: u64,
) -> Result<Vec<Agent>, SimError> {
    let spec = &model.spec;
    let n = spec.agents();
    let clearance = 2.0 * world.vessels[0].radius + 5.0;
    let mut agents = Vec::with_capacity(n);
    let mut starts: Vec<DVec2> = Vec::with_capacity(n);
    for i in 0..n {
        let area = i / spec.agents_per_area;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(i as u64);
        let open = |p: DVec2, starts: &[DVec2]| {
            world.ground(p.x, p.y) < -2.0 && starts.iter().all(|s| s.distance(p) > clearance)
        };
        let start = (0..SPAWN_TRIES)
            .map(|_| random_point(&mut rng, area, spec))
            .find(|&p| open(p, &starts))
            .ok_or_else(|| {
                SimError::invalid(
                    "islands",
                    format!("no open water for agent {i} in area {area}: the island fills it"),
                )
            })?;
        starts.push(start);
        let heading: f64 = rng.random::<f64>() * std::f64::consts::TAU;
        world.place_vessel(i, start.x, start.y, model.rest_z, heading, 0.0);
        let beam = rng.random::<f64>() * std::f64::consts::TAU;
        let mut detector_rng = ChaCha8Rng::seed_from_u64(seed);
        detector_rng.set_stream((n + i) as u64);
        agents.push(Agent {
            detections: Vec::new(),
            detector_rng,
            visible: Vec::new(),
            encounters: Vec::new(),
            area,
            rng,
            waypoint: start,
            previous_waypoint: start,
            initial_distance: 1.0,
            steps: 0,
            collision_steps: 0,
            sonar: Vec::with_capacity(spec.sonar.rays),
            since_ping: 0.0,
            radar: RadarState::new(beam),
            episode_return: 0.0,
            outcome: Outcome::Running,
            pending_reset: false,
            stats: AgentStats::default(),
            traffic: crate::world::sbmpc_helm::SbmpcHelm::default(),
            course_helm: Helm::default(),
            thrust: 0.0,
        });
    }
    Ok(agents)
}

impl TrainingScene {
    /// Compiles the scene of `spec` and starts it with the configuration's seed; a vessel
    /// file is looked up relative to `base`.
    pub fn new(spec: &TrainingSpec, base: &Path) -> Result<Self, SimError> {
        Self::from_model(TrainingModel::compile(spec, base)?, spec.seed)
    }

    /// A scene of `model` whose sea, spawns, waypoints and sensor noise come from `seed`
    /// (the islands are the model's).
    pub fn from_model(model: Arc<TrainingModel>, seed: u64) -> Result<Self, SimError> {
        let world = World::new(model.world.clone(), seed)?;
        Self::start(model, world, seed)
    }

    /// Starts every agent's first episode afresh with `seed`, reusing the model (no island,
    /// hull or collider is rebuilt, and the sea's spectrum is kept for the same seed): the
    /// scene [`TrainingScene::from_model`] would make.
    pub fn reset(&mut self, seed: u64) -> Result<(), SimError> {
        self.world.reset(seed)?;
        self.agents = spawn_agents(&self.model, &mut self.world, seed)?;
        self.seed = seed;
        self.sense_s = 0.0;
        self.begin_episodes();
        Ok(())
    }

    fn start(model: Arc<TrainingModel>, mut world: World, seed: u64) -> Result<Self, SimError> {
        let agents = spawn_agents(&model, &mut world, seed)?;
        let mut scene = Self {
            model,
            seed,
            world,
            agents,
            sense_s: 0.0,
        };
        scene.begin_episodes();
        Ok(scene)
    }

    /// Every agent's first waypoint, and a first sweep of every sensor.
    fn begin_episodes(&mut self) {
        for i in 0..self.len() {
            self.new_waypoint(i);
            self.maybe_on_course(i);
        }
        self.sense(true, 0.0);
    }

    /// With chance `on_course`, turns agent `i`'s vessel onto the bearing of its waypoint
    /// where it is, at its speed over ground, and forgets its tracks and encounters (their
    /// bearings and headings were the old heading's); returns whether it did, so that the
    /// caller sweeps the sensors again. No draw is made with `on_course` 0, so that a
    /// configuration without it runs the streams it always ran.
    fn maybe_on_course(&mut self, i: usize) -> bool {
        let chance = self.model.spec.on_course;
        if chance == 0.0 || self.agents[i].rng.random::<f64>() >= chance {
            return false;
        }
        let s = self.world.body_state(i);
        // Aimed from the body's origin, about which it turns: the centre of gravity, on
        // the centreline, then lies on the same bearing.
        let to = self.agents[i].waypoint - s.position.truncate();
        if to == DVec2::ZERO {
            return false;
        }
        let speed = s.linear_velocity.truncate().length();
        let z = self.model.rest_z;
        self.world
            .place_vessel(i, s.position.x, s.position.y, z, to.y.atan2(to.x), speed);
        self.agents[i].radar.tracks.clear();
        self.agents[i].encounters.clear();
        true
    }

    /// The configuration.
    pub fn spec(&self) -> &TrainingSpec {
        &self.model.spec
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.agents.len()
    }

    /// Whether the scene has no agents (never: at least one is required).
    pub fn is_empty(&self) -> bool {
        self.agents.is_empty()
    }

    /// A batch with every buffer sized for this scene.
    pub fn new_batch(&self) -> StepBatch {
        let (n, len) = (self.len(), self.model.layout.len);
        StepBatch {
            observations: vec![0.0; n * len],
            rewards: vec![0.0; n],
            outcomes: vec![Outcome::Running; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            final_observations: vec![0.0; n * len],
            terms: vec![RewardTerms::default(); n],
            collision: vec![false; n],
            nearest_target: vec![f64::INFINITY; n],
        }
    }

    /// Draws agent `i` a new waypoint in open water of its area, at least
    /// `min_waypoint_distance` from the vessel — with chance `encounters` one that meets an
    /// area-mate ([`Self::encounter_waypoint`]) — and starts its episode.
    fn new_waypoint(&mut self, i: usize) {
        let here = self.world.centre_of_gravity(i).truncate();
        let spec = &self.model.spec;
        let meet = if spec.encounters > 0.0 {
            let (draw, first) = {
                let rng = &mut self.agents[i].rng;
                (rng.random::<f64>(), rng.random::<u64>())
            };
            (draw < spec.encounters)
                .then(|| self.encounter_waypoint(i, here, first as usize))
                .flatten()
        } else {
            None
        };
        let agent = &mut self.agents[i];
        agent.stats.encounters += u64::from(meet.is_some());
        let mut candidate = here;
        if let Some(w) = meet {
            candidate = w;
        } else {
            for _ in 0..SPAWN_TRIES {
                candidate = random_point(&mut agent.rng, agent.area, spec);
                if self.world.ground(candidate.x, candidate.y) < -2.0
                    && candidate.distance(here) >= spec.min_waypoint_distance
                {
                    break;
                }
            }
        }
        agent.previous_waypoint = agent.waypoint;
        agent.waypoint = candidate;
        agent.initial_distance = candidate.distance(here).max(spec.waypoint_radius);
        agent.steps = 0;
        agent.collision_steps = 0;
        agent.episode_return = 0.0;
        agent.traffic = crate::world::sbmpc_helm::SbmpcHelm::default();
        agent.course_helm = Helm::default();
    }

    /// A waypoint for agent `i` at `here` whose way meets an area-mate's at the moment both
    /// get there ([`encounters::meeting_point`]), the mates tried in turn from the
    /// `first`-th (mod their number): the mate must be under way (over 1 m/s) with at
    /// least `encounter_run` m plus the waypoint radius still to go; the meeting point in
    /// open water; the waypoint on past it ([`encounters::OVERSHOOTS`]) in open water of
    /// the area, `spawn_margin` from its walls and `min_waypoint_distance` from `here`.
    fn encounter_waypoint(&self, i: usize, here: DVec2, first: usize) -> Option<DVec2> {
        let spec = &self.model.spec;
        let area = self.agents[i].area;
        let mates: Vec<usize> = (0..self.len())
            .filter(|&j| j != i && self.agents[j].area == area && !self.agents[j].pending_reset)
            .collect();
        let open = |p: DVec2| self.world.ground(p.x, p.y) < -2.0;
        let o = area_origin(area, spec.grid, spec.area_size) + DVec2::splat(spec.spawn_margin);
        let inside = |p: DVec2| {
            let q = p - o;
            let span = spec.area_size - 2.0 * spec.spawn_margin;
            (0.0..=span).contains(&q.x) && (0.0..=span).contains(&q.y)
        };
        let me = self.world.body_state(i);
        let forward = (me.orientation * DVec3::X).truncate();
        let own_speed = me.linear_velocity.truncate().dot(forward).max(0.0);
        (0..mates.len()).find_map(|k| {
            let j = mates[(first + k) % mates.len()];
            let mate = self.world.centre_of_gravity(j).truncate();
            let to_go = self.agents[j].waypoint - mate;
            // Its speed now, or the speed it has made good toward its waypoint over its
            // episode if more (it may be slow now, just out of a turn).
            let elapsed = self.agents[j].steps as f64 * spec.dt;
            let made_good = if elapsed > 2.0 {
                (self.agents[j].initial_distance - to_go.length()) / elapsed
            } else {
                0.0
            };
            let now = self.world.speed(j);
            let speed = now.max(made_good);
            if speed < 1.0 {
                return None;
            }
            let course = to_go.normalize_or_zero();
            let max_run = to_go.length() - spec.waypoint_radius;
            // The lag depends on the turn toward the meeting point: two passes, the first
            // turning toward where the mate is now.
            let mut m = mate;
            for _ in 0..2 {
                let turn = forward.angle_to(m - here);
                let lag = encounters::lag_distance(own_speed, speed, turn);
                m = encounters::meeting_point(
                    here,
                    mate,
                    course,
                    lag,
                    spec.encounter_run,
                    max_run,
                )?;
            }
            if !open(m) {
                return None;
            }
            let way = (m - here).normalize_or_zero();
            encounters::OVERSHOOTS
                .iter()
                .map(|&d| m + way * d)
                .find(|&w| inside(w) && open(w) && w.distance(here) >= spec.min_waypoint_distance)
        })
    }

    /// Runs the sensors of every agent over `dt` seconds (the sonar when its ping is due,
    /// or for every agent with `force`).
    fn sense(&mut self, force: bool, dt: f64) {
        let clock = std::time::Instant::now();
        let (scene, sea, now) = self
            .world
            .sensor_scene_and_sea(self.model.spec.sensors_see_walls);
        let (sonar, radar) = (&self.model.spec.sonar, &self.model.spec.radar);
        let (camera, detector, weather) = (
            &self.model.spec.camera,
            &self.model.spec.detector,
            &self.model.spec.weather,
        );
        let shaping = &self.model.spec.rewards.colreg;
        let other_areas = self.model.spec.sensors_see_other_areas;
        // Agents are numbered area by area (`spawn_agents`): vessel j is in area j / k.
        let per_area = self.model.spec.agents_per_area;
        let agents = &mut self.agents;
        // The sea's next synthesis, due at the start of the next step whatever the sensors
        // see, fills the gaps the agents' uneven sensing leaves.
        let (sea_s, ()) = rayon::join(
            || {
                let clock = std::time::Instant::now();
                sea.step_to(now);
                clock.elapsed().as_secs_f64()
            },
            || {
                agents.par_iter_mut().enumerate().for_each(|(i, agent)| {
                    agent.since_ping += dt;
                    if force || agent.since_ping >= sonar.ping_interval - 1e-9 {
                        let me = &scene.vessels[i];
                        sonar_scan(sonar, &scene, me.position, me.heading, &mut agent.sonar);
                        agent.since_ping = 0.0;
                    }
                    radar_step(radar, &mut agent.radar, &scene, i, dt);
                    if let Some(camera) = camera {
                        let me = &scene.vessels[i];
                        let pose = CameraPose::mounted(camera, me.position, me.heading);
                        visible_vessels(camera, &pose, &scene, i, &mut agent.visible);
                        detector.detect(
                            camera,
                            weather,
                            &agent.visible,
                            &mut agent.detector_rng,
                            &mut agent.detections,
                        );
                        fuse_detections(
                            camera,
                            &pose,
                            &agent.detections,
                            &scene,
                            i,
                            &mut agent.radar,
                        );
                    }
                    if !other_areas {
                        agent
                            .radar
                            .tracks
                            .retain(|t| t.target / per_area == agent.area);
                    }
                    if shaping.reads_encounters() {
                        let me = &scene.vessels[i];
                        let own = OwnMotion {
                            velocity: me.velocity.truncate(),
                            heading: me.heading,
                            // Classifying reads no waypoint nor land (the terms do).
                            waypoint: None,
                            land: f64::INFINITY,
                        };
                        update_situations(
                            &own,
                            &agent.radar.tracks,
                            shaping,
                            &mut agent.encounters,
                        );
                    }
                })
            },
        );
        self.world.timings.sea_s += sea_s;
        self.sense_s += clock.elapsed().as_secs_f64();
    }

    /// The reward input of agent `i` now.
    fn reward_terms(&self, i: usize) -> RewardTerms {
        let state = self.world.body_state(i);
        let forward = (state.orientation * DVec3::X)
            .truncate()
            .normalize_or_zero();
        let agent = &self.agents[i];
        let here = self.world.centre_of_gravity(i).truncate();
        let to_wp = (agent.waypoint - here).normalize_or_zero();
        step_reward(
            &RewardInput {
                velocity: state.linear_velocity.truncate(),
                forward,
                to_waypoint: to_wp,
                collision: self.world.vessels[i].collision.any(),
                sonar: &agent.sonar,
                sonar_range: self.model.spec.sonar.range,
                tracks: &agent.radar.tracks,
                max_speed: self.model.max_speed,
                max_steps: self.model.max_steps as f64,
                encounters: &agent.encounters,
            },
            &self.model.spec.rewards,
        )
    }

    /// Writes agent `i`'s observation into `out`.
    pub fn observe_agent(&self, i: usize, out: &mut [f32]) {
        let state = self.world.body_state(i);
        let forward = (state.orientation * DVec3::X)
            .truncate()
            .normalize_or_zero();
        let agent = &self.agents[i];
        observe(
            &ObservationInput {
                collision: self.world.vessels[i].collision.any(),
                forward,
                position: (state.position + state.orientation * self.world.vessels[i].vessel.cog)
                    .truncate(),
                waypoint: agent.waypoint,
                initial_distance: agent.initial_distance,
                sonar: &agent.sonar,
                tracks: &agent.radar.tracks,
                max_speed: self.model.max_speed,
                velocity: state.linear_velocity.truncate(),
                yaw_rate: state.angular_velocity.z,
            },
            &self.model.spec.observation,
            out,
        );
    }

    /// Writes every agent's observation into `batch.observations`.
    pub fn observe_all(&self, batch: &mut StepBatch) {
        let len = self.model.layout.len;
        batch
            .observations
            .par_chunks_mut(len)
            .enumerate()
            .for_each(|(i, row)| self.observe_agent(i, row));
    }

    /// One decision step of every agent: `actions[i]` = [thrust, yaw] ∈ [−1, 1]² for
    /// agent i. Runs `decision_period` physics steps, the sensors and the rewards, ends and
    /// restarts finished episodes, and fills `batch`. A NaN or out-of-range action is an
    /// error naming the agent; nothing is stepped then.
    ///
    /// Runs on the current rayon pool; called from outside one, the whole step moves onto
    /// the global pool (one hand-over, not one per parallel stage).
    pub fn step(&mut self, actions: &[[f64; 2]], batch: &mut StepBatch) -> Result<(), SimError> {
        rayon::scope(|_| self.step_on_pool(actions, batch))
    }

    fn step_on_pool(
        &mut self,
        actions: &[[f64; 2]],
        batch: &mut StepBatch,
    ) -> Result<(), SimError> {
        self.apply_actions(actions)?;
        self.integrate_decision(batch);
        self.sense(
            false,
            self.model.spec.dt * self.model.spec.decision_period as f64,
        );
        self.end_episodes(batch);
        self.autoreset(batch);
        self.observe_all(batch);
        Ok(())
    }

    /// Checks every action, then writes them all (none on an error).
    fn apply_actions(&mut self, actions: &[[f64; 2]]) -> Result<(), SimError> {
        let n = self.len();
        if actions.len() != n {
            return Err(SimError::ActionCount {
                got: actions.len(),
                agents: n,
            });
        }
        let parsed = actions
            .iter()
            .enumerate()
            .map(|(agent, a)| {
                Action::new(a[0], a[1]).map_err(|source| SimError::Action { agent, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (i, a) in parsed.into_iter().enumerate() {
            // An agent waiting for its restart drifts with its thrusters idle.
            let a = if self.agents[i].pending_reset {
                Action::default()
            } else if self.model.spec.action.steering == Steering::Course {
                let yaw = self.course_yaw(i, a.yaw());
                Action::new(a.thrust(), yaw).unwrap_or_default()
            } else {
                a
            };
            self.agents[i].thrust = a.thrust();
            self.world.set_action(i, a);
        }
        Ok(())
    }

    /// The yaw command that agent `i`'s heading loop gives for course action `a`: the
    /// course `a`·range off its waypoint's bearing ([`ActionSpec::commanded_course`]), held
    /// for the decision period as the yaw it replaces.
    ///
    /// [`ActionSpec::commanded_course`]: crate::task::ActionSpec::commanded_course
    fn course_yaw(&mut self, i: usize, a: f64) -> f64 {
        let input = self.controller_input(i);
        let agent = &mut self.agents[i];
        let waypoint = agent.waypoint.to_array();
        agent
            .course_helm
            .course_yaw(&self.model.spec.action, &input, waypoint, a)
    }

    /// With a cruise speed (`[action] cruise_speed`), every agent's thrust capped at what
    /// holds its present speed there ([`ActionSpec::thrust`]), as the policy controller
    /// caps it every physics step.
    ///
    /// [`ActionSpec::thrust`]: crate::task::ActionSpec::thrust
    fn cap_thrust(&mut self) {
        let action = &self.model.spec.action;
        if action.cruise_speed.is_none() {
            return;
        }
        for (i, agent) in self.agents.iter().enumerate() {
            if agent.pending_reset {
                continue;
            }
            let a = self.world.vessels[i].action;
            let capped = Action::new(action.thrust(agent.thrust, self.world.speed(i)), a.yaw());
            self.world.set_action(i, capped.unwrap_or_default());
        }
    }

    /// Vessel `i`'s state as a helm reads it, over one decision.
    pub(crate) fn controller_input(&self, i: usize) -> ControllerInput {
        let spec = &self.model.spec;
        self.world
            .controller_input(i, spec.dt * spec.decision_period as f64)
    }

    /// The decision's physics steps, each followed by every agent's reward terms (pure
    /// functions of the state, all agents at once), summed into `batch`.
    fn integrate_decision(&mut self, batch: &mut StepBatch) {
        let n = self.len();
        for t in &mut batch.terms {
            *t = RewardTerms::default();
        }
        batch.rewards.iter_mut().for_each(|r| *r = 0.0);
        let mut step_terms = Vec::with_capacity(n);
        for _ in 0..self.model.spec.decision_period {
            self.cap_thrust();
            self.world.step();
            (0..n)
                .into_par_iter()
                .map(|i| self.reward_terms(i))
                .collect_into_vec(&mut step_terms);
            for (i, &terms) in step_terms.iter().enumerate() {
                if self.agents[i].pending_reset {
                    continue;
                }
                batch.terms[i] += terms;
                batch.rewards[i] += terms.reward as f32;
                let agent = &mut self.agents[i];
                agent.steps += 1;
                if self.world.vessels[i].collision.any() {
                    agent.collision_steps += 1;
                    agent.stats.collision_steps += 1;
                }
            }
        }
    }

    /// Each agent's outcome at the decision boundary ([`outcome`], eq. 32 and 49), its
    /// terminal reward, and its statistics.
    fn end_episodes(&mut self, batch: &mut StepBatch) {
        let spec = &self.model.spec;
        for i in 0..self.len() {
            let here = self.world.centre_of_gravity(i).truncate();
            let colliding = self.world.vessels[i].collision.any();
            let agent = &mut self.agents[i];
            batch.collision[i] = colliding;
            batch.nearest_target[i] = agent
                .radar
                .tracks
                .iter()
                .map(|t| t.distance)
                .fold(f64::INFINITY, f64::min);
            if agent.pending_reset {
                // Between two episodes: nothing to end, nothing earned.
                batch.outcomes[i] = Outcome::Running;
                batch.terminated[i] = false;
                batch.truncated[i] = false;
                continue;
            }
            let end = outcome(&EpisodeStatus {
                waypoint_distance: here.distance(agent.waypoint),
                waypoint_radius: spec.waypoint_radius,
                colliding,
                collision_steps: agent.collision_steps,
                collision_limit: spec.collision_steps,
                steps: agent.steps,
                max_steps: self.model.max_steps,
            });
            batch.rewards[i] += terminal_reward(end, &spec.rewards) as f32;
            batch.outcomes[i] = end;
            batch.terminated[i] = end.terminated();
            batch.truncated[i] = end.truncated();
            agent.episode_return += batch.rewards[i] as f64;
            agent.stats.terms += batch.terms[i];
            if end.is_done() {
                agent.outcome = end;
                let s = &mut agent.stats;
                s.episodes += 1;
                s.waypoints_reached += u64::from(end == Outcome::Reached);
                s.collision_ends += u64::from(end == Outcome::Collided);
                s.truncations += u64::from(end == Outcome::TimeLimit);
                s.length_ratio_sum += agent.steps as f64 / self.model.max_steps as f64;
                s.return_sum += agent.episode_return;
            }
        }
    }

    /// Autoreset ([`Autoreset`]): the episodes that ended restart — from where the vessel
    /// is after reaching its waypoint, else from the previous waypoint, at rest. In
    /// `SameStep` mode that is now, after their final observations are kept; in `NextStep`
    /// mode they are marked, and restart at the end of the next step.
    fn autoreset(&mut self, batch: &mut StepBatch) {
        let len = self.model.layout.len;
        let next_step = self.model.spec.autoreset == Autoreset::NextStep;
        let mut placed_any = false;
        for i in 0..self.len() {
            let row = &mut batch.final_observations[i * len..(i + 1) * len];
            row.fill(0.0);
            let restart = if next_step {
                let due = self.agents[i].pending_reset;
                self.agents[i].pending_reset = batch.outcomes[i].is_done();
                due
            } else {
                let done = batch.outcomes[i].is_done();
                if done {
                    self.observe_agent(i, row);
                }
                done
            };
            if !restart {
                continue;
            }
            if self.agents[i].outcome != Outcome::Reached {
                // The previous waypoint: open water by construction.
                let p = self.agents[i].previous_waypoint;
                let heading = self.agents[i].rng.random::<f64>() * std::f64::consts::TAU;
                let z = self.model.rest_z;
                self.world.place_vessel(i, p.x, p.y, z, heading, 0.0);
                self.agents[i].radar.tracks.clear();
                self.agents[i].encounters.clear();
                placed_any = true;
            }
            self.new_waypoint(i);
            placed_any |= self.maybe_on_course(i);
        }
        if placed_any {
            self.sense(true, 0.0);
        }
    }
}
