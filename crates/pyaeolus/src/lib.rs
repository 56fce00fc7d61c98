//! # aeolus (Python package)
//!
//! The pyo3 bindings that make the `aeolus` Python package: the training scene of
//! `aeolus-sim`, stepped with the GIL released, its results handed to NumPy. The Rust core
//! crates know nothing of Python; this crate only converts and delegates. It is not a
//! default workspace member, so `cargo test` never needs Python.
//!
//! The Python side (`python/aeolus`) builds Gymnasium and PettingZoo environments on
//! [`Scene`].

#![warn(missing_docs)]
// pyo3's macros expand to code that these lints flag.
#![allow(clippy::useless_conversion, unsafe_op_in_unsafe_fn)]

mod pool;

use std::path::{Path, PathBuf};

use aeolus_sim::task::{Outcome, RewardTerms};
use aeolus_sim::training::{StepBatch, TrainingScene, TrainingSpec};
use aeolus_sim::{ErrorKind, SimError};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    _aeolus,
    ConfigError,
    PyValueError,
    "A configuration value, key or file is invalid; the message names the key and what is allowed, and `key` holds the key path (None where there is none)."
);
pyo3::create_exception!(
    _aeolus,
    AssetError,
    PyValueError,
    "A vessel mesh or a policy file is missing, unreadable or unusable; `key` names where the configuration refers to it."
);

/// A batched training scene: every agent of a grid of training areas (see
/// `aeolus_sim::training`).
#[pyclass(name = "Scene", module = "aeolus._aeolus")]
#[derive(Debug)]
pub struct Scene {
    scene: TrainingScene,
    batch: StepBatch,
    /// The camera renderer, made by the first `camera_frame` (a step never waits on it).
    frames: Option<aeolus_sim::frames::FrameMaker>,
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The configuration key a [`SimError`] names, if it names one.
fn key_of(e: &SimError) -> Option<String> {
    match e {
        SimError::Invalid { key, .. }
        | SimError::Sea { key, .. }
        | SimError::Hull { key, .. }
        | SimError::Vessel { key, .. }
        | SimError::Policy { key, .. } => Some(key.clone()),
        SimError::Sensor { source } => Some(source.field.clone()),
        _ => None,
    }
}

/// A [`SimError`] as the Python exception of its kind: `ConfigError` or `AssetError`
/// (both `ValueError`s) with a `key` attribute, `ValueError` for actions, `OSError` for
/// output.
fn sim_error(py: Python<'_>, e: SimError) -> PyErr {
    let err = match e.kind() {
        ErrorKind::Config => ConfigError::new_err(e.to_string()),
        ErrorKind::Asset => AssetError::new_err(e.to_string()),
        ErrorKind::Action => return PyValueError::new_err(e.to_string()),
        _ => return pyo3::exceptions::PyOSError::new_err(e.to_string()),
    };
    // The key is a convenience; an exception without it still says everything.
    let _ = err.value(py).setattr("key", key_of(&e));
    err
}

/// A `TrainingSpec` from JSON; a malformed document or an unknown key is a `ConfigError`.
fn parse_config(py: Python<'_>, config_json: &str) -> PyResult<TrainingSpec> {
    serde_json::from_str(config_json).map_err(|e| {
        let err = ConfigError::new_err(format!("invalid configuration: {e}"));
        let _ = err.value(py).setattr("key", None::<String>);
        err
    })
}

fn build(spec: &TrainingSpec, base: &Path) -> Result<(TrainingScene, StepBatch), SimError> {
    let scene = TrainingScene::new(spec, base)?;
    let mut batch = scene.new_batch();
    scene.observe_all(&mut batch);
    Ok((scene, batch))
}

/// SB-MPC's advice as numpy arrays: actions (n, 2) and whether it acted (n,).
type Advice<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

impl Scene {
    /// Agent indices from Python's int64s; a negative one is out of range like any other
    /// (the scene names it).
    fn indices(&self, agents: &PyReadonlyArray1<'_, i64>) -> PyResult<Vec<usize>> {
        let n = self.scene.len();
        Ok(agents
            .as_array()
            .iter()
            .map(|&i| usize::try_from(i).unwrap_or(n))
            .collect())
    }
}

#[pymethods]
impl Scene {
    /// A scene from a JSON object of `TrainingSpec` fields (every key optional; unknown
    /// keys are errors); vessel files are looked up relative to `base`.
    #[new]
    #[pyo3(signature = (config_json = "{}", base = "."))]
    fn new(py: Python<'_>, config_json: &str, base: &str) -> PyResult<Self> {
        let spec = parse_config(py, config_json)?;
        let base = PathBuf::from(base);
        let (scene, batch) =
            pool::run(py, || build(&spec, &base))?.map_err(|e| sim_error(py, e))?;
        Ok(Self {
            scene,
            batch,
            frames: None,
        })
    }

    /// Number of agents.
    #[getter]
    fn num_agents(&self) -> usize {
        self.scene.len()
    }

    /// Length of one observation.
    #[getter]
    fn observation_length(&self) -> usize {
        self.scene.model.layout.len
    }

    /// The observation layout (version, slices with names, offsets and bounds) as JSON.
    fn layout_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.scene.model.layout).map_err(value_error)
    }

    /// The scene's whole configuration, defaults filled in, as JSON.
    fn config_json(&self) -> PyResult<String> {
        serde_json::to_string(self.scene.spec()).map_err(value_error)
    }

    /// Elementwise observation bounds (low, high), float32 arrays of the observation's
    /// length.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        let model = &self.scene.model;
        let (low, high) = model.layout.bounds(&model.spec.observation);
        (PyArray1::from_vec(py, low), PyArray1::from_vec(py, high))
    }

    /// Names of the reward terms reported by `step`.
    #[staticmethod]
    fn reward_terms() -> Vec<&'static str> {
        RewardTerms::NAMES.to_vec()
    }

    /// Starts every agent's episode afresh with `seed` (the configuration's own when None)
    /// and returns the first observations, float32 (agents, observation length). The
    /// compiled scene is reused: the islands (laid out by the configuration's seed),
    /// hulls and colliders are not rebuilt; the seed draws the sea, the spawns, the
    /// waypoints and the sensor noise.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let seed = seed.unwrap_or(self.scene.spec().seed);
        let (scene, batch) = (&mut self.scene, &mut self.batch);
        pool::run(py, || {
            scene.reset(seed)?;
            *batch = scene.new_batch();
            scene.observe_all(batch);
            Ok::<(), SimError>(())
        })?
        .map_err(|e| sim_error(py, e))?;
        self.observations(py)
    }

    /// The current observations, float32 (agents, observation length).
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let (n, len) = (self.scene.len(), self.scene.model.layout.len);
        PyArray1::from_slice(py, &self.batch.observations)
            .reshape([n, len])
            .map_err(value_error)
    }

    /// One decision of every agent. `actions`: float64 (agents, 2), [thrust, yaw] in
    /// [−1, 1]. Returns a dict: `observations` float32 (agents, length) — of the new episode
    /// where one ended —, `rewards` float32 (agents,), `terminated` and `truncated` bool
    /// (agents,), `final_observations` float32 (agents, length) (zeros where no episode
    /// ended), `outcome` uint8 (agents,) — an index into `OUTCOMES` (`running`, `reached`,
    /// `collided`, `time_limit`) —, `collision` bool, `nearest_target_m` float64 (∞
    /// without tracks), and
    /// `terms`: a dict of float64 (agents,) arrays, one per reward term, summed over the
    /// decision. The GIL is released while the scene steps.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.scene.len();
        let a = actions.as_array();
        if a.shape() != [n, 2] {
            return Err(value_error(format!(
                "actions of shape {:?}: expected ({n}, 2), one [thrust, yaw] per agent",
                a.shape()
            )));
        }
        let parsed: Vec<[f64; 2]> = a.outer_iter().map(|row| [row[0], row[1]]).collect();
        let (scene, batch) = (&mut self.scene, &mut self.batch);
        pool::run(py, || scene.step(&parsed, batch))?.map_err(|e| sim_error(py, e))?;
        let len = self.scene.model.layout.len;
        let b = &self.batch;
        let out = PyDict::new(py);
        out.set_item(
            "observations",
            PyArray1::from_slice(py, &b.observations).reshape([n, len])?,
        )?;
        out.set_item("rewards", PyArray1::from_slice(py, &b.rewards))?;
        out.set_item("terminated", PyArray1::from_slice(py, &b.terminated))?;
        out.set_item("truncated", PyArray1::from_slice(py, &b.truncated))?;
        out.set_item(
            "final_observations",
            PyArray1::from_slice(py, &b.final_observations).reshape([n, len])?,
        )?;
        let outcomes: Vec<u8> = b.outcomes.iter().map(|o| o.index()).collect();
        out.set_item("outcome", PyArray1::from_vec(py, outcomes))?;
        out.set_item("collision", PyArray1::from_slice(py, &b.collision))?;
        out.set_item(
            "nearest_target_m",
            PyArray1::from_slice(py, &b.nearest_target),
        )?;
        let terms = PyDict::new(py);
        let rows: Vec<[f64; RewardTerms::NAMES.len()]> =
            b.terms.iter().map(RewardTerms::values).collect();
        for (k, name) in RewardTerms::NAMES.iter().enumerate() {
            let column: Vec<f64> = rows.iter().map(|r| r[k]).collect();
            terms.set_item(*name, PyArray1::from_vec(py, column))?;
        }
        out.set_item("terms", terms)?;
        Ok(out)
    }

    /// The SB-MPC baseline's actions for the agents `agents` (int64 indices), float64
    /// (len(agents), 2): each steering for its waypoint at `speed` m/s (None: at its own
    /// speed over ground) and keeping clear,
    /// by the rules, of what its radar tracks (`TrainingScene::sbmpc_actions`; with
    /// `stand_on_range` m, holding course for a vessel it stands on for until it is that
    /// close; with `land_distance` m, keeping that far off the land of the scene's chart,
    /// 0 not weighing it): traffic that gives way, for the trainer's `traffic_helm =
    /// "sbmpc"`, the base of its `base`, and the expert of its `expert_coef`. A bad index,
    /// speed or distance is a `ConfigError` naming it.
    #[pyo3(signature = (agents, speed, stand_on_range = None, land_distance = 0.0))]
    fn sbmpc_actions<'py>(
        &mut self,
        py: Python<'py>,
        agents: PyReadonlyArray1<'py, i64>,
        speed: Option<f64>,
        stand_on_range: Option<f64>,
        land_distance: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let indices = self.indices(&agents)?;
        let actions = self
            .scene
            .sbmpc_actions(&indices, speed, stand_on_range, land_distance)
            .map_err(|e| sim_error(py, e))?;
        let flat: Vec<f64> = actions.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat).reshape([actions.len(), 2])
    }

    /// What `sbmpc_actions` would do now, from the present state alone (SB-MPC's last
    /// behaviour taken as the nominal one, its helm's integrals as zero: the trainer's
    /// imitation target, which the learner does not execute), with, for each agent,
    /// whether SB-MPC weighed any target: (actions float64 (len(agents), 2), acting bool
    /// (len(agents),)); where it weighed none, its action is the waypoint helm's
    /// (`TrainingScene::sbmpc_advice`).
    #[pyo3(signature = (agents, speed, stand_on_range = None, land_distance = 0.0))]
    fn sbmpc_advice<'py>(
        &mut self,
        py: Python<'py>,
        agents: PyReadonlyArray1<'py, i64>,
        speed: Option<f64>,
        stand_on_range: Option<f64>,
        land_distance: f64,
    ) -> PyResult<Advice<'py>> {
        let indices = self.indices(&agents)?;
        let advice = self
            .scene
            .sbmpc_advice(&indices, speed, stand_on_range, land_distance)
            .map_err(|e| sim_error(py, e))?;
        let flat: Vec<f64> = advice.iter().flat_map(|a| a.action).collect();
        let acting: Vec<bool> = advice.iter().map(|a| a.acting).collect();
        Ok((
            PyArray1::from_vec(py, flat).reshape([advice.len(), 2])?,
            PyArray1::from_vec(py, acting),
        ))
    }

    /// The distance to the nearest return of each of `agents`' last sonar ping (int64
    /// indices), float64 (len(agents),), m; inf where every ray is clear
    /// (`TrainingScene::nearest_land`). A bad index is a `ConfigError` naming it.
    fn nearest_land<'py>(
        &self,
        py: Python<'py>,
        agents: PyReadonlyArray1<'py, i64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let indices = self.indices(&agents)?;
        let land = self
            .scene
            .nearest_land(&indices)
            .map_err(|e| sim_error(py, e))?;
        Ok(PyArray1::from_vec(py, land))
    }

    /// A top view of the scene as it stands, uint8 (pixels, pixels, 3) RGB, north up: the
    /// islands, the enclosures, each agent's waypoint and its hull at its pose
    /// (`aeolus_sim::training::scene_picture`). `area`: one training area (row-major in the
    /// grid), or None for the whole grid.
    #[pyo3(signature = (pixels = 400, area = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        pixels: usize,
        area: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        if !(16..=4096).contains(&pixels) {
            return Err(value_error(format!("pixels {pixels}: allowed 16 to 4096")));
        }
        let areas = self.scene.spec().grid * self.scene.spec().grid;
        if let Some(a) = area.filter(|&a| a >= areas) {
            return Err(value_error(format!(
                "area {a}: allowed 0 to {} (the grid's areas, row-major)",
                areas - 1
            )));
        }
        let scene = &self.scene;
        let picture = pool::run(py, || {
            aeolus_sim::training::scene_picture(scene, area, pixels)
        })?;
        PyArray1::from_vec(py, picture.rgb)
            .reshape([picture.height, picture.width, 3])
            .map_err(value_error)
    }

    /// What agent `agent`'s camera sees now: its forward camera, or with `chase` one 30 m
    /// astern and 10 m up. Returns (rgb uint8 (height, width, 3), labels): one dict per
    /// vessel in view with `vessel` (its agent index), `bbox` [x, y, width, height]
    /// (pixels), `truncated`,
    /// `visible_pixels`, `distance_m` and `contrast` (the fog's). Drawn on wgpu (Mesa's
    /// software Vulkan where there is no GPU); the renderer is made by the first call.
    #[pyo3(signature = (agent = 0, width = 640, height = 480, fov_deg = 90.0, chase = false))]
    fn camera_frame<'py>(
        &mut self,
        py: Python<'py>,
        agent: usize,
        width: u32,
        height: u32,
        fov_deg: f64,
        chase: bool,
    ) -> PyResult<PyFrame<'py>> {
        use aeolus_sim::frames::{CHASE_ABOVE, CHASE_BEHIND, CameraMount, FrameMaker, WorldCamera};
        if agent >= self.scene.len() {
            return Err(value_error(format!(
                "agent {agent}: allowed 0 to {}",
                self.scene.len() - 1
            )));
        }
        let spec = aeolus_sim::sensors::CameraSpec {
            width,
            height,
            fov_deg,
            ..Default::default()
        };
        spec.validate("camera").map_err(value_error)?;
        let camera = WorldCamera {
            spec,
            mount: if chase {
                CameraMount::Chase {
                    vessel: agent,
                    behind: CHASE_BEHIND,
                    above: CHASE_ABOVE,
                }
            } else {
                CameraMount::Onboard { vessel: agent }
            },
        };
        let (scene, frames) = (&self.scene, &mut self.frames);
        let shot = pool::run(py, || -> Result<_, SimError> {
            let stale = frames.as_ref().is_none_or(|f| f.spec() != &spec);
            if stale {
                *frames = Some(FrameMaker::new(&scene.world.model, &spec)?);
            }
            let maker = frames.as_mut().expect("made above");
            maker.render(&scene.world, &camera, scene.world.steps)
        })?
        .map_err(|e| sim_error(py, e))?;
        frame_to_py(py, &shot, None)
    }

    /// Per-agent totals (episodes, waypoints reached, collision ends, truncations, ...) as
    /// JSON.
    fn stats_json(&self) -> PyResult<String> {
        let stats: Vec<_> = self.scene.agents.iter().map(|a| &a.stats).collect();
        serde_json::to_string(&stats).map_err(value_error)
    }

    /// T_max of eq. (32): physics steps after which an episode is truncated.
    #[getter]
    fn max_steps(&self) -> u64 {
        self.scene.model.max_steps
    }

    /// Physics steps per decision.
    #[getter]
    fn decision_period(&self) -> usize {
        self.scene.spec().decision_period
    }

    /// Simulation time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.scene.world.time
    }
}

/// A COLREG suite's encounters as single-agent episodes (see
/// `aeolus_sim::eval::encounter`): vessel 0 is the agent, the targets move as each case
/// says.
#[pyclass(name = "Encounter", module = "aeolus._aeolus")]
#[derive(Debug)]
pub struct PyEncounter {
    env: aeolus_sim::eval::encounter::EncounterEnv,
    obs: Vec<f32>,
    /// The runs scored with `record`, for `suite_report_json`.
    reports: Vec<aeolus_sim::eval::report::CaseReport>,
    suite: String,
}

#[pymethods]
impl PyEncounter {
    /// The encounters of `suite` (`paper`, `imazu` or a suite file) with the sensors,
    /// observation and rewards of a training configuration (JSON of `TrainingSpec` keys).
    #[new]
    #[pyo3(signature = (suite = "imazu", config_json = "{}"))]
    fn new(py: Python<'_>, suite: &str, config_json: &str) -> PyResult<Self> {
        let config = parse_config(py, config_json)?;
        let build = || -> Result<_, SimError> {
            let spec = aeolus_sim::eval::suite::SuiteSpec::load(suite)?;
            let base = aeolus_sim::eval::suite::SuiteSpec::base_dir(suite);
            aeolus_sim::eval::encounter::EncounterEnv::new(spec, config, base)
        };
        let env = pool::run(py, build)?.map_err(|e| sim_error(py, e))?;
        let obs = vec![0.0; env.layout.len];
        Ok(Self {
            env,
            obs,
            reports: Vec::new(),
            suite: suite.to_owned(),
        })
    }

    /// Whether the case is decided as `aeolus eval` decides it: the own ship at its
    /// waypoint with every target past and clear, or 5 s after a collision.
    fn finished(&self) -> bool {
        self.env.finished()
    }

    /// Scores the case sailed so far (as run `repeat`), keeps the score for
    /// `suite_report_json`, and returns it as JSON.
    #[pyo3(signature = (repeat = 0))]
    fn record(&mut self, repeat: u64) -> PyResult<String> {
        let report = self.env.report(repeat);
        let json = serde_json::to_string(&report).map_err(value_error)?;
        self.reports.push(report);
        Ok(json)
    }

    /// Every recorded run tallied as `aeolus eval` reports a suite, as JSON; `own` names
    /// the controller and `wall_time_s` the time taken.
    #[pyo3(signature = (own, wall_time_s = 0.0))]
    fn suite_report_json(&self, own: &str, wall_time_s: f64) -> PyResult<String> {
        let report = aeolus_sim::eval::report::SuiteReport::new(
            &self.suite,
            own,
            aeolus_sim::eval::EvalOptions::default().params,
            self.reports.clone(),
            wall_time_s,
        );
        serde_json::to_string(&report).map_err(value_error)
    }

    /// Names of the cases, in order.
    fn case_names(&self) -> Vec<String> {
        self.env.case_names()
    }

    /// Length of one observation.
    #[getter]
    fn observation_length(&self) -> usize {
        self.env.layout.len
    }

    /// Elementwise observation bounds (low, high), float32.
    fn observation_bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f32>>, Bound<'py, PyArray1<f32>>) {
        let (low, high) = self.env.layout.bounds(&self.env.config.observation);
        (PyArray1::from_vec(py, low), PyArray1::from_vec(py, high))
    }

    /// Starts case `case` (its sea seed offset by `seed`); the first observation.
    #[pyo3(signature = (case, seed = 0))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        case: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let env = &mut self.env;
        pool::run(py, || env.reset(case, seed))?.map_err(|e| sim_error(py, e))?;
        self.env.observe(&mut self.obs);
        Ok(PyArray1::from_slice(py, &self.obs))
    }

    /// One decision with `action` = (thrust, yaw) in [−1, 1]. Returns a dict:
    /// `observation` float32, `reward`, `outcome` (a name of `OUTCOMES`), `collision`,
    /// `terms` (each reward term summed over the decision).
    fn step<'py>(&mut self, py: Python<'py>, action: (f64, f64)) -> PyResult<Bound<'py, PyDict>> {
        let env = &mut self.env;
        let step =
            pool::run(py, || env.step([action.0, action.1]))?.map_err(|e| sim_error(py, e))?;
        self.env.observe(&mut self.obs);
        let out = PyDict::new(py);
        out.set_item("observation", PyArray1::from_slice(py, &self.obs))?;
        out.set_item("reward", step.reward)?;
        out.set_item("outcome", step.outcome.name())?;
        out.set_item("collision", step.collision)?;
        let terms = PyDict::new(py);
        for (name, value) in RewardTerms::NAMES.iter().zip(step.terms.values()) {
            terms.set_item(*name, value)?;
        }
        out.set_item("terms", terms)?;
        Ok(out)
    }
}

/// An exported policy run by the Rust MLP (what the `policy` controller of `aeolus run`
/// uses).
#[pyclass(name = "Policy", module = "aeolus._aeolus")]
#[derive(Debug)]
pub struct PyPolicy {
    policy: aeolus_sim::policy::Policy,
}

#[pymethods]
impl PyPolicy {
    /// Loads an `aeolus-mlp-v1` safetensors file, or a shipped policy (`builtin:colav`).
    #[new]
    fn new(path: &str) -> PyResult<Self> {
        let policy = aeolus_sim::policy::Policy::open(path, Path::new("."))
            .map_err(|e| AssetError::new_err(e.to_string()))?;
        Ok(Self { policy })
    }

    /// Length of the observation it takes.
    #[getter]
    fn observation_length(&self) -> usize {
        self.policy.observation_length()
    }

    /// The training scene's configuration it records (JSON), or None.
    #[getter]
    fn scene_json(&self) -> Option<String> {
        self.policy.scene.clone()
    }

    /// The controller a residual policy's actions are added to (JSON, its file's `base`
    /// metadata), or None for a policy that steers alone.
    #[getter]
    fn base_json(&self) -> Option<String> {
        self.policy
            .base
            .map(|b| serde_json::to_string(&b).expect("a base serialises"))
    }

    /// Its source: the file or the built-in name it was loaded from.
    #[getter]
    fn name(&self) -> String {
        self.policy.name.clone()
    }

    /// Actions float64 (n, 2) for observations float32 (n, observation length).
    fn act<'py>(
        &self,
        py: Python<'py>,
        observations: numpy::PyReadonlyArray2<'py, f32>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let o = observations.as_array();
        let len = self.policy.observation_length();
        if o.shape()[1] != len {
            return Err(value_error(format!(
                "observations of shape {:?}: expected (n, {len})",
                o.shape()
            )));
        }
        let mut out = Vec::with_capacity(o.shape()[0] * 2);
        for row in o.outer_iter() {
            let row: Vec<f32> = row.iter().copied().collect();
            out.extend(self.policy.act(&row));
        }
        PyArray1::from_vec(py, out).reshape([o.shape()[0], 2])
    }
}

/// Runs a COLREG encounter suite (`paper`, `imazu`, or a suite TOML file) under `own`
/// (`autopilot`, `velocity_obstacle[:truth]`, `sbmpc[:truth]`, `policy:PATH`) `repeat`
/// times, every case's seed offset by `seed`, and returns the report as JSON (what
/// `aeolus eval` writes to `report.json`). The GIL is released while the cases run.
#[pyfunction]
#[pyo3(signature = (suite, own = "autopilot", repeat = 1, seed = 0))]
fn evaluate_json(
    py: Python<'_>,
    suite: &str,
    own: &str,
    repeat: u64,
    seed: u64,
) -> PyResult<String> {
    use aeolus_sim::eval::{EvalOptions, evaluate, own_controller, suite::SuiteSpec};
    let run = || -> Result<String, SimError> {
        let spec = SuiteSpec::load(suite)?;
        let options = EvalOptions {
            own: own_controller(own, &spec)?,
            repeat,
            seed,
            ..EvalOptions::default()
        };
        let base = SuiteSpec::base_dir(suite);
        let report = evaluate(&spec, own, &options, base, |_, _| {})?;
        Ok(serde_json::to_string(&report).expect("a report serialises"))
    };
    pool::run(py, run)?.map_err(|e| sim_error(py, e))
}

/// Sets the number of worker threads (0: one per core; results are the same for any
/// count). Each process, a forked one included, has its own pool.
/// A camera frame as Python sees it: (rgb uint8 (height, width, 3), labels), one dict per
/// vessel in view (`vessel` its index, `name` where `names` are given, `bbox` [x, y,
/// width, height] in pixels, `truncated`, `visible_pixels`, `distance_m`, `contrast`).
type PyFrame<'py> = (Bound<'py, PyArray3<u8>>, Bound<'py, pyo3::types::PyList>);

fn frame_to_py<'py>(
    py: Python<'py>,
    shot: &aeolus_sim::frames::CameraFrame,
    names: Option<&[String]>,
) -> PyResult<PyFrame<'py>> {
    let labels = pyo3::types::PyList::empty(py);
    for (vessel, label) in &shot.labels {
        let d = PyDict::new(py);
        let b = label.bbox;
        d.set_item("vessel", vessel)?;
        if let Some(names) = names {
            d.set_item("name", &names[*vessel])?;
        }
        d.set_item(
            "bbox",
            [b.min.x, b.min.y, b.max.x - b.min.x, b.max.y - b.min.y],
        )?;
        d.set_item("truncated", b.truncated)?;
        d.set_item("visible_pixels", label.visible_pixels)?;
        d.set_item("distance_m", label.distance)?;
        d.set_item("contrast", label.contrast)?;
        labels.append(d)?;
    }
    let (w, h) = (shot.frame.width as usize, shot.frame.height as usize);
    let image = PyArray1::from_vec(py, shot.frame.rgb())
        .reshape([h, w, 3])
        .map_err(value_error)?;
    Ok((image, labels))
}

/// `render_scenario`'s `camera`: one camera's name, or several.
#[derive(FromPyObject)]
enum CameraChoice {
    One(String),
    Several(Vec<String>),
}

/// The frames of a scenario's cameras (`aeolus render`'s, in memory): `scenario` a TOML
/// file (None: the embedded default); `camera` a camera as `aeolus render --camera` names
/// it (a vessel's name, `chase:NAME`, `overview[:HEADING_DEG,TILT_DEG]`,
/// `fixed:X,Y,Z,HEADING_DEG,TILT_DEG`; None: the scenario's `cameras`, as a list, or where it
/// lists none the first vessel's forward camera) or a list of them; a frame at t = 0 and
/// every `every` physics steps, `frames` of them at most. One camera: a list of frames; a
/// list: a dict of them by camera, drawn in one run.
#[pyfunction]
#[pyo3(signature = (scenario = None, camera = None, frames = 1, every = 50, width = 640, height = 480, fov_deg = 90.0))]
#[allow(clippy::too_many_arguments)]
fn render_scenario<'py>(
    py: Python<'py>,
    scenario: Option<&str>,
    camera: Option<CameraChoice>,
    frames: usize,
    every: u64,
    width: u32,
    height: u32,
    fov_deg: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = aeolus_sim::sensors::CameraSpec {
        width,
        height,
        fov_deg,
        ..Default::default()
    };
    let (names, several) = match camera {
        None => (Vec::new(), false),
        Some(CameraChoice::One(c)) => (vec![c], false),
        Some(CameraChoice::Several(c)) if c.is_empty() => {
            return Err(value_error(
                "camera: an empty list; name at least one camera",
            ));
        }
        Some(CameraChoice::Several(c)) => {
            if let Some((i, name)) = c.iter().enumerate().find(|(i, n)| c[..*i].contains(n)) {
                return Err(value_error(format!(
                    "camera[{i}]: `{name}` is named twice; name each camera once"
                )));
            }
            (c, true)
        }
    };
    let run = || -> Result<_, SimError> {
        let (scenario_spec, base) =
            aeolus_sim::scenario_file::scenario_or_default(scenario.map(Path::new))?;
        // None: the scenario's own cameras where it lists any, as a dict of them.
        let chosen = aeolus_sim::frames::chosen_cameras(&names, &scenario_spec);
        let several = several || names.is_empty() && !chosen.is_empty();
        let chosen: Vec<String> = chosen.iter().map(|&c| c.to_owned()).collect();
        // The cameras named, or none: then the scenario's own, each with its intrinsics.
        let cameras: Vec<&str> = names.iter().map(String::as_str).collect();
        let vessels: Vec<String> = scenario_spec
            .vessels
            .iter()
            .map(|v| v.name.clone())
            .collect();
        let mut shots: Vec<Vec<_>> = (0..chosen.len().max(1)).map(|_| Vec::new()).collect();
        let options = aeolus_sim::frames::FramesOptions {
            cameras: &cameras,
            spec,
            frames,
            every,
            stop: None,
        };
        aeolus_sim::frames::scenario_frames(&scenario_spec, &base, &options, |_, c, shot| {
            shots[c].push(shot);
            Ok(())
        })?;
        Ok((chosen, several, vessels, shots))
    };
    let (names, several, vessels, shots) = pool::run(py, run)?.map_err(|e| sim_error(py, e))?;
    let lists = shots
        .iter()
        .map(|frames| {
            let out = pyo3::types::PyList::empty(py);
            for shot in frames {
                out.append(frame_to_py(py, shot, Some(&vessels))?)?;
            }
            Ok(out)
        })
        .collect::<PyResult<Vec<_>>>()?;
    if !several {
        return Ok(lists.into_iter().next().expect("one camera").into_any());
    }
    let out = PyDict::new(py);
    for (name, list) in names.iter().zip(lists) {
        out.set_item(name, list)?;
    }
    Ok(out.into_any())
}

#[pyfunction]
fn set_threads(threads: usize) -> PyResult<()> {
    if threads > 1024 {
        return Err(value_error(format!("threads {threads}: allowed 0 to 1024")));
    }
    pool::set_threads(threads);
    Ok(())
}

/// The `[sea.waves]` keys of the compact sea (`OceanParams::compact`: 64² grids over four
/// cascades, synthesised every 0.2 s), as JSON: what the single-vessel environments use
/// unless told otherwise.
#[pyfunction]
fn compact_sea_json() -> PyResult<String> {
    let p = aeolus_ocean::OceanParams::default().compact();
    serde_json::to_string(&serde_json::json!({
        "grid": p.grid,
        "cascade_sizes": p.cascade_sizes,
        "update_interval": p.update_interval,
    }))
    .map_err(value_error)
}

/// The names of the shipped policies (`builtin:NAME`).
#[pyfunction]
fn builtin_policies() -> Vec<&'static str> {
    aeolus_sim::policy::builtin_policies()
}

/// The safetensors bytes of the shipped policy `name`; `AssetError` for another name.
#[pyfunction]
fn builtin_policy<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
    aeolus_sim::policy::builtin_policy(name)
        .map(|b| pyo3::types::PyBytes::new(py, b))
        .ok_or_else(|| {
            AssetError::new_err(format!(
                "no such built-in policy `{name}`: allowed {:?}",
                aeolus_sim::policy::builtin_policies()
            ))
        })
}

/// The extension module `aeolus._aeolus`.
#[pymodule]
fn _aeolus(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scene>()?;
    m.add_class::<PyPolicy>()?;
    m.add_class::<PyEncounter>()?;
    m.add_function(wrap_pyfunction!(set_threads, m)?)?;
    m.add_function(wrap_pyfunction!(render_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate_json, m)?)?;
    m.add_function(wrap_pyfunction!(compact_sea_json, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_policies, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_policy, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("LAYOUT_VERSION", aeolus_sim::task::LAYOUT_VERSION)?;
    m.add("OUTCOMES", Outcome::ALL.map(Outcome::name).to_vec())?;
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("AssetError", m.py().get_type::<AssetError>())?;
    Ok(())
}
