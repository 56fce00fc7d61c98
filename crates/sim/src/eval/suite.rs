//! Encounter suites as data: each case an own ship on a straight run to its waypoint and
//! targets placed so that, with nobody acting, each meets the own ship (DCPA = 0), with
//! the situation each is expected to be. A case becomes a [`ScenarioSpec`] whose vessel 0
//! is the own ship, under the controller being evaluated.

use std::path::Path;

use aeolus_colreg::Situation;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::scenario_file::{load_toml, parse_toml};
use crate::terrain::IslandSpec;
use crate::world::{ControllerSpec, ScenarioSpec, SeaSpec, StartPose, VesselEntry};

/// The built-in suites, by name: their TOML is embedded in the binary.
pub const BUILTIN_SUITES: [(&str, &str); 2] = [
    (
        "paper",
        include_str!("../../../../assets/suites/paper.toml"),
    ),
    (
        "imazu",
        include_str!("../../../../assets/suites/imazu.toml"),
    ),
];

/// A suite: its cases and what they share. Every field but `name` and `cases` has a
/// default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuiteSpec {
    /// The suite's name (`paper`, `imazu`, `random`).
    pub name: String,
    /// What it tests, in words.
    #[serde(default)]
    pub description: String,
    /// The vessel of the own ship and the targets (built-in name or file). Default
    /// `motorboat`.
    #[serde(default = "default_vessel")]
    pub vessel: String,
    /// The own ship's speed, m/s; it heads north (course 000). Default 5.
    #[serde(default = "default_own_speed")]
    pub own_speed: f64,
    /// The targets' speed unless a target gives its own, m/s. Default: the own ship's.
    #[serde(default)]
    pub target_speed: Option<f64>,
    /// When the vessels would meet with nobody acting, s; clamped for each target so that
    /// it starts within `start_range`. Default 60.
    #[serde(default = "default_meet_after")]
    pub meet_after: f64,
    /// Range between the own ship and each target at the start, m: [closest, farthest].
    /// Default [300, 600].
    #[serde(default = "default_start_range")]
    pub start_range: [f64; 2],
    /// How far past the last meeting point the own ship's waypoint lies, m. Default 300.
    #[serde(default = "default_run_on")]
    pub run_on: f64,
    /// The sea of every case unless the case gives its own. Default still water.
    #[serde(default)]
    pub sea: SeaSpec,
    /// Physics time step, s. Default 0.02.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// The cases.
    pub cases: Vec<CaseSpec>,
}

/// One case of a suite.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Its name (unique in the suite).
    pub name: String,
    /// The family it is tallied under in reports (`head_on`, `crossing`, `multi`, …).
    /// Default: the situation of its only target, or `multi`.
    #[serde(default)]
    pub family: Option<String>,
    /// The targets.
    pub targets: Vec<TargetSpec>,
    /// Its sea, in place of the suite's.
    #[serde(default)]
    pub sea: Option<SeaSpec>,
    /// Islands near the route. Default none.
    #[serde(default)]
    pub islands: Vec<IslandSpec>,
    /// Seed of the sea and the islands. Default 0.
    #[serde(default)]
    pub seed: u64,
}

/// A target of a case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Its course, degrees clockwise from north (the own ship's is 000).
    pub course_deg: f64,
    /// Its speed, m/s. Default: the suite's target speed.
    #[serde(default)]
    pub speed: Option<f64>,
    /// The situation the own ship is in toward it at the start.
    pub expect: Situation,
    /// Who steers it. Default `constant_velocity` (it holds course and speed, as the
    /// targets of Imazu's problems do).
    #[serde(default = "default_target_controller")]
    pub controller: ControllerSpec,
}

fn default_vessel() -> String {
    "motorboat".into()
}
fn default_own_speed() -> f64 {
    5.0
}
fn default_meet_after() -> f64 {
    60.0
}
fn default_start_range() -> [f64; 2] {
    [300.0, 600.0]
}
fn default_run_on() -> f64 {
    300.0
}
fn default_dt() -> f64 {
    0.02
}
fn default_target_controller() -> ControllerSpec {
    ControllerSpec::ConstantVelocity { speed: None }
}

/// Height of the motorboat's keel below the still-water level at rest, m (its start `z`).
const REST_Z: f64 = -0.45;

/// A course in degrees clockwise from north as a heading in radians counterclockwise
/// from east (the project's convention).
pub fn heading_of_course(course_deg: f64) -> f64 {
    (90.0 - course_deg).to_radians()
}

/// A case laid out: where each vessel starts and where the own ship goes.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The own ship's start (east, north), m; it heads north.
    pub own_start: DVec2,
    /// The own ship's waypoint, m.
    pub waypoint: DVec2,
    /// Each target's start, m, heading (rad counterclockwise from east) and speed (m/s).
    pub targets: Vec<(DVec2, f64, f64)>,
    /// When each target would meet the own ship with nobody acting, s.
    pub meet_at: Vec<f64>,
}

impl SuiteSpec {
    /// A built-in suite by name, or a suite file.
    pub fn load(name_or_path: &str) -> Result<Self, SimError> {
        let suite: Self = match BUILTIN_SUITES.iter().find(|(n, _)| *n == name_or_path) {
            Some((name, text)) => parse_toml(text, &format!("built-in suite `{name}`"))?,
            None => load_toml(Path::new(name_or_path))?,
        };
        suite.validate()?;
        Ok(suite)
    }

    /// The folder a suite's vessel files are relative to: the suite file's own for a file,
    /// the working directory for a built-in suite (which names built-in vessels only).
    pub fn base_dir(name_or_path: &str) -> &Path {
        Path::new(name_or_path)
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
    }

    /// Checks the suite's values; the error names the key.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = |key: &str, v: f64, unit: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimError::invalid(key, format!("{v} {unit}: allowed > 0")))
            }
        };
        positive("own_speed", self.own_speed, "m/s")?;
        positive("meet_after", self.meet_after, "s")?;
        positive("run_on", self.run_on, "m")?;
        if let Some(v) = self.target_speed {
            positive("target_speed", v, "m/s")?;
        }
        let [lo, hi] = self.start_range;
        if !(lo.is_finite() && hi.is_finite() && 0.0 < lo && lo <= hi) {
            return Err(SimError::invalid(
                "start_range",
                format!("{:?}: allowed 0 < closest ≤ farthest, m", self.start_range),
            ));
        }
        if self.cases.is_empty() {
            return Err(SimError::invalid("cases", "none given: at least one case"));
        }
        for (i, case) in self.cases.iter().enumerate() {
            if let Some(j) = self.cases[..i].iter().position(|c| c.name == case.name) {
                return Err(SimError::invalid(
                    format!("cases[{i}].name"),
                    format!("`{}` is also the name of cases[{j}]", case.name),
                ));
            }
            for (k, t) in case.targets.iter().enumerate() {
                if !t.course_deg.is_finite() {
                    return Err(SimError::invalid(
                        format!("cases[{i}].targets[{k}].course_deg"),
                        "allowed a finite angle, degrees",
                    ));
                }
                if let Some(v) = t.speed {
                    positive(&format!("cases[{i}].targets[{k}].speed"), v, "m/s")?;
                }
            }
        }
        Ok(())
    }

    /// Where the vessels of `case` start: the own ship at the origin heading north, each
    /// target where holding course and speed brings it onto the own ship after
    /// `meet_after` s, or after the time that puts its start inside `start_range`.
    pub fn layout(&self, case: &CaseSpec) -> Layout {
        let own_v = DVec2::Y * self.own_speed;
        let mut targets = Vec::new();
        let mut meet_at = Vec::new();
        for t in &case.targets {
            let heading = heading_of_course(t.course_deg);
            let speed = t.speed.or(self.target_speed).unwrap_or(self.own_speed);
            let v = DVec2::from_angle(heading) * speed;
            let closing = (own_v - v).length().max(1e-9);
            let [lo, hi] = self.start_range;
            let meet = self.meet_after.clamp(lo / closing, hi / closing);
            targets.push((own_v * meet - v * meet, heading, speed));
            meet_at.push(meet);
        }
        let last = meet_at.iter().copied().fold(0.0, f64::max);
        Layout {
            own_start: DVec2::ZERO,
            waypoint: DVec2::new(0.0, self.own_speed * last + self.run_on),
            targets,
            meet_at,
        }
    }

    /// The scenario of `case` with the own ship (vessel 0, `own`) under `controller`,
    /// lasting long enough for the straight run twice over.
    pub fn scenario(&self, case: &CaseSpec, controller: ControllerSpec) -> ScenarioSpec {
        let layout = self.layout(case);
        let straight = layout.own_start.distance(layout.waypoint) / self.own_speed;
        let entry = |name: String, at: DVec2, heading: f64, speed: f64, controller, waypoints| {
            VesselEntry {
                name,
                vessel: self.vessel.clone().into(),
                start: StartPose {
                    x: at.x,
                    y: at.y,
                    z: REST_Z,
                    heading_deg: heading.to_degrees(),
                    speed,
                },
                controller,
                waypoints,
            }
        };
        let mut vessels = vec![entry(
            "own".into(),
            layout.own_start,
            std::f64::consts::FRAC_PI_2,
            self.own_speed,
            controller,
            vec![layout.waypoint.to_array()],
        )];
        for (k, (&(at, heading, speed), t)) in layout.targets.iter().zip(&case.targets).enumerate()
        {
            let ahead = at + DVec2::from_angle(heading) * speed * 4.0 * straight;
            vessels.push(entry(
                format!("target{}", k + 1),
                at,
                heading,
                speed,
                t.controller.clone(),
                vec![ahead.to_array()],
            ));
        }
        ScenarioSpec {
            seed: case.seed,
            dt: self.dt,
            duration: 2.0 * straight + 60.0,
            sea: case.sea.clone().unwrap_or_else(|| self.sea.clone()),
            hull_forces: Default::default(),
            recording: Default::default(),
            islands: case.islands.clone(),
            walls: Vec::new(),
            weather: Default::default(),
            collision_tolerance: crate::world::collision_hull::DEFAULT_COLLISION_TOLERANCE,
            regions: Vec::new(),
            ccd: None,
            cameras: Vec::new(),
            vessels,
        }
    }
}

impl CaseSpec {
    /// The family the case is tallied under.
    pub fn family(&self) -> String {
        match (&self.family, self.targets.as_slice()) {
            (Some(f), _) => f.clone(),
            (None, [one]) => one.expect.name().to_owned(),
            _ => "multi".into(),
        }
    }
}
