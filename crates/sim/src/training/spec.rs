//! The training scene's model: areas, agents, sensors, task constants (serde, immutable).

use std::path::PathBuf;

use aeolus_hull::HullForceParams;
use aeolus_ocean::OceanParams;
use aeolus_sensors::{CameraSpec, PhenomenologicalDetector, RadarSpec, SonarSpec, Weather};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::task::{ActionSpec, ObservationSpec, RewardParams};
use crate::world::SeaSpec;

/// When an agent whose episode ended starts its next one (Gymnasium's
/// `gymnasium.vector.AutoresetMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Autoreset {
    /// In the step that ends it: the step returns the next episode's first observation,
    /// and the last one of the ended episode beside it (`final_observations`).
    #[default]
    SameStep,
    /// In the step after: the step that ends an episode returns its last observation; in
    /// the next step the agent's action is ignored (its vessel drifts with the thrusters
    /// idle, reward 0, not counted in any episode), and the step returns the new episode's
    /// first observation.
    NextStep,
}

/// The training scene of section 3.A.ii: a grid of square training areas, each enclosed,
/// with its own procedural island and its agents, on one shared ocean. Every field has a
/// default (the paper's 4 × 4 areas of 500 m with 2 agents each).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainingSpec {
    /// Seed of everything random: islands, spawns, waypoints (each agent draws from its own
    /// stream, `seed` + agent index), the sea. Default 0.
    pub seed: u64,
    /// Areas per side of the grid. Default 4; allowed 1 to 32.
    pub grid: usize,
    /// Side of each square area s_e, m. Default 500; allowed [100, 10⁴].
    pub area_size: f64,
    /// Agents per area. Default 2; allowed 1 to 64.
    pub agents_per_area: usize,
    /// Areas in use, filled row-major from the south-west corner of the grid; the rest
    /// are open water without island or vessel (so that any number of independent
    /// environments fits a square grid). Default: all grid² areas; allowed 1 to grid².
    pub areas: Option<usize>,
    /// When an ended episode restarts (Gymnasium's autoreset modes). Default `same_step`.
    pub autoreset: Autoreset,
    /// Vessel of every agent: a built-in name or a vessel TOML file. Default `motorboat`.
    pub vessel: PathBuf,
    /// The sea. Default: the TMA sea of U10 = 6 m/s.
    pub sea: SeaSpec,
    /// Physics time step Δt, s. Default 0.02.
    pub dt: f64,
    /// Physics steps per action (ML-Agents' decision period). Default 5; allowed 1 to 100.
    pub decision_period: usize,
    /// Grid points per side of each area's island heightmap. Default 128.
    pub island_grid: usize,
    /// Whether each area has an island. Default true.
    pub islands: bool,
    /// Distance kept from an area's walls when spawning vessels and waypoints, m.
    /// Default 40.
    pub spawn_margin: f64,
    /// An episode ends when the vessel is closer than this to its waypoint, m. Default 15.
    pub waypoint_radius: f64,
    /// Least distance of a new waypoint from the vessel, m. Default 60.
    pub min_waypoint_distance: f64,
    /// Chance that a new episode's waypoint is drawn to meet an area-mate on its way to
    /// its own (see [`super::encounters`]); when no mate's way allows a meeting the
    /// waypoint is random. Default 0: the paper's random waypoints; allowed [0, 1].
    pub encounters: f64,
    /// Least run of both vessels to such a meeting point, m. Default 100: at 5 m/s each,
    /// 20 s, with the vessels 200 m apart head-on when the episode starts — the range at
    /// which the COLREG benchmark counts give-way action as early. Allowed
    /// [10, area_size].
    pub encounter_run: f64,
    /// Chance that a new episode begins with the vessel turned onto the bearing of its
    /// new waypoint, at its speed over ground, where it is: the state a benchmark case
    /// begins in (`aeolus eval`: the own ship on course for its waypoint). Default 0:
    /// the paper's episodes, begun on whatever heading the last one left (a random one
    /// after a collision or a time limit). Allowed [0, 1].
    pub on_course: f64,
    /// An episode ends after more than this many physics steps in collision, T_Col.
    /// Default 1500 (about 30 s).
    pub collision_steps: u64,
    /// Physics steps after which an episode is truncated, T_max. Default: eq. (32),
    /// 10·s_e/(Δt·U_max).
    pub max_steps: Option<u64>,
    /// Whether the sensors see the enclosure walls. Default false: the paper's sonar
    /// reports terrain, and the enclosures are a training device, not part of the sea an
    /// agent is meant to learn (the vessels still collide with them, and pay r_Col).
    pub sensors_see_walls: bool,
    /// Whether the radar and camera report vessels of other areas. Default false: each
    /// area is an environment of its own (the walls between them are a training device),
    /// and a vessel beyond the wall, which can never be met, would take the track slots
    /// of the observation (with 500 m areas and a 500 m radar, most of them) and the
    /// COLREG shaping's attention from the area-mate that can.
    pub sensors_see_other_areas: bool,
    /// The sonar.
    pub sonar: SonarSpec,
    /// The radar.
    pub radar: RadarSpec,
    /// A forward camera with the phenomenological detector on every agent, its detections
    /// fused into the radar tracks each decision. Default none (the paper fits the camera
    /// to the EGO vessel only, outside training).
    pub camera: Option<CameraSpec>,
    /// The camera's detector.
    pub detector: PhenomenologicalDetector,
    /// Fog, precipitation, clouds and time of day (for the camera).
    pub weather: Weather,
    /// The observation.
    pub observation: ObservationSpec,
    /// What the actions command (`[action]`): the paper's thrust and yaw by default, or
    /// thrust and a course offset from the waypoint's bearing held by a heading loop
    /// ([`crate::task::Steering::Course`]).
    pub action: ActionSpec,
    /// The reward constants.
    pub rewards: RewardParams,
    /// Hull force model parameters.
    pub hull_forces: HullForceParams,
    /// How far, m, a vessel's collision shape may fall inside the convex hull of its hull
    /// mesh (see [`crate::world::collision_hull`]). Default 0.02; allowed [0, 1] m.
    pub collision_tolerance: f64,
}

impl Default for TrainingSpec {
    fn default() -> Self {
        Self {
            seed: 0,
            grid: 4,
            area_size: 500.0,
            agents_per_area: 2,
            areas: None,
            autoreset: Autoreset::SameStep,
            vessel: "motorboat".into(),
            sea: SeaSpec::Waves(OceanParams::default()),
            dt: 0.02,
            decision_period: 5,
            island_grid: 128,
            islands: true,
            spawn_margin: 40.0,
            waypoint_radius: 15.0,
            min_waypoint_distance: 60.0,
            encounters: 0.0,
            encounter_run: 100.0,
            on_course: 0.0,
            collision_steps: 1500,
            max_steps: None,
            sensors_see_walls: false,
            sensors_see_other_areas: false,
            sonar: SonarSpec {
                // One ping per decision (every 0.1 s at the defaults), as the observations
                // are read.
                ping_interval: 0.1,
                ..SonarSpec::default()
            },
            radar: RadarSpec::default(),
            camera: None,
            detector: PhenomenologicalDetector::default(),
            weather: Weather::default(),
            observation: ObservationSpec::default(),
            action: ActionSpec::default(),
            rewards: RewardParams::default(),
            hull_forces: HullForceParams::default(),
            collision_tolerance: crate::world::collision_hull::DEFAULT_COLLISION_TOLERANCE,
        }
    }
}

impl TrainingSpec {
    /// Number of agents: the areas in use × agents per area.
    pub fn agents(&self) -> usize {
        self.area_count() * self.agents_per_area
    }

    /// Areas in use: `areas`, or every area of the grid.
    pub fn area_count(&self) -> usize {
        self.areas.unwrap_or(self.grid * self.grid)
    }

    /// Checks the fields of the scene itself (the world checks the rest); the error names
    /// the field and what is allowed.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |f: &str, v: String, allowed: &str| {
            Err(SimError::invalid(f, format!("{v}: allowed {allowed}")))
        };
        if !(1..=32).contains(&self.grid) {
            return bad("grid", self.grid.to_string(), "1 to 32 areas per side");
        }
        if !(1..=64).contains(&self.agents_per_area) {
            return bad(
                "agents_per_area",
                self.agents_per_area.to_string(),
                "1 to 64",
            );
        }
        if let Some(areas) = self.areas {
            if !(1..=self.grid * self.grid).contains(&areas) {
                return bad(
                    "areas",
                    areas.to_string(),
                    &format!(
                        "1 to {} (grid² with grid = {})",
                        self.grid * self.grid,
                        self.grid
                    ),
                );
            }
        }
        if !(1..=100).contains(&self.decision_period) {
            return bad(
                "decision_period",
                self.decision_period.to_string(),
                "1 to 100 steps",
            );
        }
        if !(8..=1024).contains(&self.island_grid) {
            return bad("island_grid", self.island_grid.to_string(), "8 to 1024");
        }
        for (f, v, lo, hi) in [
            ("area_size", self.area_size, 100.0, 1e4),
            ("dt", self.dt, 1e-4, 0.1),
            ("spawn_margin", self.spawn_margin, 0.0, 0.4 * self.area_size),
            (
                "waypoint_radius",
                self.waypoint_radius,
                0.1,
                0.25 * self.area_size,
            ),
            (
                "min_waypoint_distance",
                self.min_waypoint_distance,
                0.0,
                0.5 * self.area_size,
            ),
            ("encounters", self.encounters, 0.0, 1.0),
            ("encounter_run", self.encounter_run, 10.0, self.area_size),
            ("on_course", self.on_course, 0.0, 1.0),
        ] {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return bad(f, v.to_string(), &format!("a finite value in [{lo}, {hi}]"));
            }
        }
        // The whole grid inside the world's extent (see `world::model::WORLD_EXTENT`).
        let side = self.grid as f64 * self.area_size;
        if side > crate::world::model::WORLD_EXTENT {
            return bad(
                "area_size",
                self.area_size.to_string(),
                &format!(
                    "at most {} m with {} areas a side (the grid within 100 km)",
                    crate::world::model::WORLD_EXTENT / self.grid as f64,
                    self.grid
                ),
            );
        }
        if self.collision_steps == 0 {
            return bad("collision_steps", "0".into(), "at least 1 step");
        }
        if self.max_steps == Some(0) {
            return bad("max_steps", "0".into(), "at least 1 step");
        }
        self.sonar.validate("sonar")?;
        self.radar.validate("radar")?;
        if let Some(c) = &self.camera {
            c.validate("camera")?;
        }
        self.weather.validate("weather")?;
        self.detector.validate("detector")?;
        self.observation.validate("observation")?;
        self.action.validate("action")?;
        self.rewards.validate("rewards")?;
        Ok(())
    }

    /// T_max of eq. (32), physics steps: 10·s_e/(Δt·U_max), unless `max_steps` is set.
    pub fn episode_steps(&self, max_speed: f64) -> u64 {
        self.max_steps
            .unwrap_or_else(|| (10.0 * self.area_size / (self.dt * max_speed)).round() as u64)
    }
}
