//! An encounter of a suite as a single-agent episode: the own ship (vessel 0) acts every
//! decision period on the paper's observation of its own sonar, radar and waypoint
//! (eq. 42-47), is rewarded by eq. (48)-(63), and its episode ends by the task's outcome —
//! the targets moving as the case says. For training on the benchmark's encounters and for
//! evaluating a policy on them step by step (Python's `aeolus/Encounter-v0`).

use std::path::{Path, PathBuf};

use aeolus_hull::Action;
use aeolus_sensors::{RadarState, SonarReturn, radar_step, sonar_scan};
use glam::{DVec2, DVec3};

use super::report::{CaseReport, score_case};
use super::run::{AFTER_COLLISION, CaseRun, WAYPOINT_RADIUS, all_clear, sample};
use super::suite::SuiteSpec;
use crate::error::SimError;
use crate::task::Steering;
use crate::task::{
    EpisodeStatus, ObservationInput, ObservationLayout, Outcome, RewardInput, RewardTerms, observe,
    outcome, step_reward, terminal_reward,
};
use crate::training::TrainingSpec;
use crate::world::controller::Helm;
use crate::world::{ControllerSpec, Pilots, World, WorldModel};

/// What one decision returns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EncounterStep {
    /// Reward of the decision, terminal reward included.
    pub reward: f64,
    /// Every reward term, summed over the decision.
    pub terms: RewardTerms,
    /// How the episode stands.
    pub outcome: Outcome,
    /// In contact with anything at the end of the decision.
    pub collision: bool,
}

/// The environment: a suite, the case being sailed and its world.
#[derive(Debug)]
pub struct EncounterEnv {
    suite: SuiteSpec,
    base: PathBuf,
    /// The sensors, observation, rewards and episode limits (the training scene's
    /// configuration; its grid and areas are not used).
    pub config: TrainingSpec,
    /// The observation layout.
    pub layout: ObservationLayout,
    world: World,
    pilots: Pilots,
    case: usize,
    waypoint: DVec2,
    initial_distance: f64,
    max_steps: u64,
    steps: u64,
    collision_steps: u64,
    sonar: Vec<SonarReturn>,
    radar: RadarState,
    /// The encounters under way for the COLREG shaping (see `task::update_situations`).
    encounters: Vec<crate::task::EncounterMemory>,
    since_ping: f64,
    /// The tracks for the scores, sampled every 0.2 s.
    run: CaseRun,
    touched: Vec<bool>,
    reached: bool,
    first_contact: Option<f64>,
    /// The heading loop of a course action (`[action] steering = "course"`).
    helm: Helm,
}

/// Physics steps between samples of the tracks (0.2 s at Δt = 0.02 s).
const SAMPLE_EVERY_S: f64 = 0.2;

impl EncounterEnv {
    /// The environment of `suite` (files relative to `base`) with the sensors and rewards
    /// of `config`, at the first case.
    pub fn new(suite: SuiteSpec, config: TrainingSpec, base: &Path) -> Result<Self, SimError> {
        config.validate()?;
        let (world, pilots, waypoint, max_steps) = build(&suite, 0, 0, &config, base)?;
        let layout = ObservationLayout::new(config.sonar.rays, &config.observation);
        let run = CaseRun::empty(&world, waypoint);
        let mut env = Self {
            suite,
            base: base.to_path_buf(),
            config,
            layout,
            world,
            pilots,
            case: 0,
            waypoint,
            initial_distance: 1.0,
            max_steps,
            steps: 0,
            collision_steps: 0,
            sonar: Vec::new(),
            radar: RadarState::default(),
            encounters: Vec::new(),
            since_ping: 0.0,
            run,
            touched: Vec::new(),
            reached: false,
            first_contact: None,
            helm: Helm::default(),
        };
        env.begin();
        Ok(env)
    }

    /// Number of cases.
    pub fn cases(&self) -> usize {
        self.suite.cases.len()
    }

    /// The cases' names.
    pub fn case_names(&self) -> Vec<String> {
        self.suite.cases.iter().map(|c| c.name.clone()).collect()
    }

    /// Starts case `case` with the sea of its seed plus `seed`.
    pub fn reset(&mut self, case: usize, seed: u64) -> Result<(), SimError> {
        if case >= self.cases() {
            return Err(SimError::invalid(
                "case",
                format!("{case}: allowed 0 to {}", self.cases() - 1),
            ));
        }
        let (world, pilots, waypoint, max_steps) =
            build(&self.suite, case, seed, &self.config, &self.base)?;
        (self.world, self.pilots, self.waypoint, self.max_steps) =
            (world, pilots, waypoint, max_steps);
        self.case = case;
        self.begin();
        Ok(())
    }

    fn begin(&mut self) {
        self.run = CaseRun::empty(&self.world, self.waypoint);
        self.touched = vec![false; self.world.vessels.len() - 1];
        self.reached = false;
        self.first_contact = None;
        sample(&self.world, &mut self.run, &mut self.touched);
        self.steps = 0;
        self.collision_steps = 0;
        self.radar = RadarState::default();
        self.encounters.clear();
        self.since_ping = 0.0;
        self.helm = Helm::default();
        let here = self.world.centre_of_gravity(0).truncate();
        self.initial_distance = here.distance(self.waypoint).max(WAYPOINT_RADIUS);
        self.sense(true, 0.0);
    }

    /// The own ship's sonar and radar over `dt` s (the sonar when its ping is due, or
    /// with `force`).
    fn sense(&mut self, force: bool, dt: f64) {
        let scene = self.world.sensor_scene(false);
        self.since_ping += dt;
        if force || self.since_ping >= self.config.sonar.ping_interval - 1e-9 {
            let me = &scene.vessels[0];
            sonar_scan(
                &self.config.sonar,
                &scene,
                me.position,
                me.heading,
                &mut self.sonar,
            );
            self.since_ping = 0.0;
        }
        radar_step(&self.config.radar, &mut self.radar, &scene, 0, dt);
        let shaping = &self.config.rewards.colreg;
        if shaping.reads_encounters() {
            let me = &scene.vessels[0];
            let own = crate::task::OwnMotion {
                velocity: me.velocity.truncate(),
                heading: me.heading,
                // Classifying reads no waypoint nor land (the terms do).
                waypoint: None,
                land: f64::INFINITY,
            };
            crate::task::update_situations(&own, &self.radar.tracks, shaping, &mut self.encounters);
        }
    }

    /// Writes the own ship's observation into `out` (the layout's length).
    pub fn observe(&self, out: &mut [f32]) {
        let s = self.world.body_state(0);
        let forward = (s.orientation * DVec3::X).truncate().normalize_or_zero();
        observe(
            &ObservationInput {
                collision: self.world.vessels[0].collision.any(),
                forward,
                position: self.world.centre_of_gravity(0).truncate(),
                waypoint: self.waypoint,
                initial_distance: self.initial_distance,
                sonar: &self.sonar,
                tracks: &self.radar.tracks,
                max_speed: self.world.vessels[0].vessel.spec.max_speed,
                velocity: s.linear_velocity.truncate(),
                yaw_rate: s.angular_velocity.z,
            },
            &self.config.observation,
            out,
        );
    }

    /// One decision: `action` = [thrust, yaw] ∈ [−1, 1]² (with `[action] steering =
    /// "course"`, [thrust, course offset], the yaw then the heading loop's, as in the
    /// training scene) for `decision_period` physics steps, the targets' pilots acting at
    /// each, the thrust capped at `[action] cruise_speed` where there is one; a bad action
    /// is an error and nothing is stepped.
    pub fn step(&mut self, action: [f64; 2]) -> Result<EncounterStep, SimError> {
        let mut a = Action::new(action[0], action[1])
            .map_err(|source| SimError::Action { agent: 0, source })?;
        if self.config.action.steering == Steering::Course {
            let dt = self.config.dt * self.config.decision_period as f64;
            let input = self.world.controller_input(0, dt);
            let waypoint = self.waypoint.to_array();
            let yaw = self
                .helm
                .course_yaw(&self.config.action, &input, waypoint, a.yaw());
            a = Action::new(a.thrust(), yaw).unwrap_or_default();
        }
        let mut out = EncounterStep::default();
        for _ in 0..self.config.decision_period {
            self.pilots.act(&mut self.world);
            // A cruise speed caps the thrust every physics step, as in the training scene.
            let thrust = self.config.action.thrust(a.thrust(), self.world.speed(0));
            let capped = Action::new(thrust, a.yaw()).unwrap_or_default();
            self.world.set_action(0, capped);
            self.world.step();
            let terms = self.reward_terms();
            out.terms += terms;
            out.reward += terms.reward;
            self.steps += 1;
            self.collision_steps += u64::from(self.world.vessels[0].collision.any());
            self.record_step();
        }
        self.sense(false, self.config.dt * self.config.decision_period as f64);
        out.collision = self.world.vessels[0].collision.any();
        out.outcome = outcome(&EpisodeStatus {
            waypoint_distance: self
                .world
                .centre_of_gravity(0)
                .truncate()
                .distance(self.waypoint),
            waypoint_radius: WAYPOINT_RADIUS,
            colliding: out.collision,
            collision_steps: self.collision_steps,
            collision_limit: self.config.collision_steps,
            steps: self.steps,
            max_steps: self.max_steps,
        });
        out.reward += terminal_reward(out.outcome, &self.config.rewards);
        Ok(out)
    }

    /// Keeps the tracks, contacts and waypoint progress for the scores.
    fn record_step(&mut self) {
        for (k, t) in self.touched.iter_mut().enumerate() {
            *t |= self.world.touching(0, k + 1);
        }
        self.run.terrain_contact |= self.world.vessels[0].collision.terrain;
        if self.first_contact.is_none()
            && (self.touched.iter().any(|&t| t) || self.run.terrain_contact)
        {
            self.first_contact = Some(self.world.time);
        }
        let here = self.world.centre_of_gravity(0).truncate();
        self.reached |= here.distance(self.waypoint) < WAYPOINT_RADIUS;
        let every = (SAMPLE_EVERY_S / self.config.dt).round().max(1.0) as u64;
        if self.steps % every == 0 {
            sample(&self.world, &mut self.run, &mut self.touched);
        }
    }

    /// Whether the case is decided, as `aeolus eval` decides it: the own ship at its
    /// waypoint and every target past and clear, or 5 s after a collision.
    pub fn finished(&self) -> bool {
        let p = aeolus_colreg::ScoreParams::default();
        (self.reached && all_clear(&self.run, &p))
            || self
                .first_contact
                .is_some_and(|t| self.world.time >= t + AFTER_COLLISION)
    }

    /// The scores of the case sailed so far, as `aeolus eval` reports a run (`repeat`
    /// names it).
    pub fn report(&self, repeat: u64) -> CaseReport {
        let mut run = self.run.clone();
        run.sim_time = self.world.time;
        score_case(
            &self.suite.cases[self.case],
            repeat,
            &run,
            &aeolus_colreg::ScoreParams::default(),
        )
    }

    fn reward_terms(&self) -> RewardTerms {
        let s = self.world.body_state(0);
        let forward = (s.orientation * DVec3::X).truncate().normalize_or_zero();
        let here = self.world.centre_of_gravity(0).truncate();
        step_reward(
            &RewardInput {
                velocity: s.linear_velocity.truncate(),
                forward,
                to_waypoint: (self.waypoint - here).normalize_or_zero(),
                collision: self.world.vessels[0].collision.any(),
                sonar: &self.sonar,
                sonar_range: self.config.sonar.range,
                tracks: &self.radar.tracks,
                max_speed: self.world.vessels[0].vessel.spec.max_speed,
                max_steps: self.max_steps as f64,
                encounters: &self.encounters,
            },
            &self.config.rewards,
        )
    }

    /// The world of the case being sailed.
    pub fn world(&self) -> &World {
        &self.world
    }
}

/// Case `case`'s world with the own ship left to the caller, its targets' pilots, the own
/// ship's waypoint and the episode's length in physics steps (the case's duration).
fn build(
    suite: &SuiteSpec,
    case: usize,
    seed: u64,
    config: &TrainingSpec,
    base: &Path,
) -> Result<(World, Pilots, DVec2, u64), SimError> {
    let c = &suite.cases[case];
    let mut spec = suite.scenario(c, ControllerSpec::External);
    spec.seed = c.seed.wrapping_add(seed);
    spec.dt = config.dt;
    let model = WorldModel::compile(&spec, base)?;
    let world = World::new(model.clone(), spec.seed)?;
    let waypoint = DVec2::from_array(spec.vessels[0].waypoints[0]);
    let max_steps = config
        .max_steps
        .unwrap_or((spec.duration / spec.dt).round() as u64);
    Ok((world, Pilots::new(&model), waypoint, max_steps))
}
