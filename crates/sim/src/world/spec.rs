//! The scenario: an immutable, serde (de)serialisable description of a world (the model).

use std::path::PathBuf;

use aeolus_hull::HullForceParams;
use aeolus_ocean::OceanParams;
use serde::{Deserialize, Serialize};

use super::controller::ControllerSpec;
use crate::terrain::IslandSpec;

/// The sea of a scenario: a `[sea.calm]` or a `[sea.waves]` table. (Externally tagged, so
/// that a wrong value is reported with its key.)
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaSpec {
    /// Still water at z = 0 with a steady wind (for calm-water trials and hydrostatics).
    Calm {
        /// U10, m/s. Default 0.
        #[serde(default)]
        wind_speed: f64,
        /// Direction the wind blows toward, degrees counterclockwise from east. Default 0.
        #[serde(default)]
        wind_direction_deg: f64,
    },
    /// The spectral ocean; its wind (U10 and direction) also drives the aerodynamic forces.
    Waves(OceanParams),
}

impl Default for SeaSpec {
    fn default() -> Self {
        Self::Calm {
            wind_speed: 0.0,
            wind_direction_deg: 0.0,
        }
    }
}

/// Where a vessel starts.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPose {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Height of the body origin (the keel of the built-in hulls), m. Default 0: the
    /// vessel is released with its keel at the still-water level.
    #[serde(default)]
    pub z: f64,
    /// Heading, degrees counterclockwise from east.
    #[serde(default)]
    pub heading_deg: f64,
    /// Initial forward speed, m/s.
    #[serde(default)]
    pub speed: f64,
}

/// One vessel of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselEntry {
    /// Name in the summary and recording.
    pub name: String,
    /// Vessel TOML file, or the name of a built-in vessel (`motorboat`, `workboat`, `ferry`,
    /// `cargo`, `barge`).
    pub vessel: PathBuf,
    /// Start pose and speed.
    pub start: StartPose,
    /// Who steers it.
    #[serde(default)]
    pub controller: ControllerSpec,
    /// Waypoints (east, north), m, for the autopilot.
    #[serde(default)]
    #[serde(deserialize_with = "points")]
    pub waypoints: Vec<[f64; 2]>,
}

/// A whole scenario. Every field has a default except the vessels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Seed of every random draw (the sea). Default 0.
    #[serde(default)]
    pub seed: u64,
    /// Physics time step Δt, s. Default 0.02 (the paper's).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Duration, s. Default 60.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// The sea.
    #[serde(default)]
    pub sea: SeaSpec,
    /// Hull force model parameters.
    #[serde(default)]
    pub hull_forces: HullForceParams,
    /// Recording options.
    #[serde(default)]
    pub recording: RecordingSpec,
    /// Procedural islands and reefs (Algorithm 2). Default none.
    #[serde(default)]
    pub islands: Vec<IslandSpec>,
    /// Straight walls (the enclosures of the training areas, breakwaters). Default none.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Fog, precipitation, clouds and time of day, for cameras (and rendering). Default a
    /// clear noon.
    #[serde(default)]
    pub weather: aeolus_sensors::Weather,
    /// How far, m, a vessel's collision shape may fall inside the convex hull of its hull
    /// mesh (see [`crate::world::collision_hull`]). Default 0.02; allowed [0, 1] m (0 keeps
    /// the full convex hull).
    #[serde(default = "default_collision_tolerance")]
    pub collision_tolerance: f64,
    /// Physics regions: rectangles whose vessels are simulated in rapier worlds of their
    /// own, stepped in parallel (see [`crate::world::region`]). Vessels in different
    /// regions never collide, so each should be walled off. Default none: one world.
    #[serde(default)]
    pub regions: Vec<RegionSpec>,
    /// rapier's continuous collision detection (sweeps of fast hulls against everything).
    /// Default automatic: on where the fastest vessel at its top speed would cross half the
    /// thinnest wall, or 0.5 m, in one step (see [`crate::world::auto_ccd`]), off
    /// otherwise (off for every built-in vessel at the default Δt = 0.02 s).
    #[serde(default)]
    pub ccd: Option<bool>,
    /// The cameras `aeolus render` and `aeolus.render` draw when none is named, each as
    /// `--camera` takes it: a vessel's name (its forward camera), `chase:NAME`,
    /// `overview[:HEADING_DEG,TILT_DEG]` or `fixed:X,Y,Z,HEADING_DEG,TILT_DEG` (see
    /// `aeolus_sim::frames::WorldCamera::named`), or a table that also gives it intrinsics
    /// of its own ([`ScenarioCamera`]). Default none: the first vessel's forward camera.
    /// Checked when the scenario is rendered.
    #[serde(default)]
    pub cameras: Vec<ScenarioCamera>,
    /// The vessels.
    pub vessels: Vec<VesselEntry>,
}

/// One of a scenario's `cameras`: the camera, and where the entry is a table
/// (`{ camera = "overview", width = 1280, height = 720, fov_deg = 70.0 }`), intrinsics of
/// its own; what it leaves out comes from the render (`--width`, `--height`, `--fov`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ScenarioCamera {
    /// The camera, as `--camera` names it.
    pub camera: String,
    /// Image width, pixels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width: Option<u32>,
    /// Image height, pixels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<u32>,
    /// Horizontal field of view, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fov_deg: Option<f64>,
}

impl ScenarioCamera {
    /// A camera named as `--camera` takes it, with the render's intrinsics.
    pub fn named(camera: impl Into<String>) -> Self {
        Self {
            camera: camera.into(),
            ..Self::default()
        }
    }
}

/// The table form of a [`ScenarioCamera`], keys checked.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraTable {
    camera: String,
    width: Option<u32>,
    height: Option<u32>,
    fov_deg: Option<f64>,
}

impl<'de> Deserialize<'de> for ScenarioCamera {
    /// A string or a table. Written out, not `#[serde(untagged)]`, so that a bad table
    /// is told by its key ("unknown field `fov`, expected one of …") rather than as
    /// matching no variant.
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Entry;
        impl<'de> serde::de::Visitor<'de> for Entry {
            type Value = ScenarioCamera;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a camera as --camera names it, or a table with `camera` and any of `width`, `height`, `fov_deg`")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(ScenarioCamera::named(v))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<Self::Value, A::Error> {
                let t =
                    CameraTable::deserialize(serde::de::value::MapAccessDeserializer::new(map))?;
                Ok(ScenarioCamera {
                    camera: t.camera,
                    width: t.width,
                    height: t.height,
                    fov_deg: t.fov_deg,
                })
            }
        }
        deserializer.deserialize_any(Entry)
    }
}

impl ScenarioSpec {
    /// One vessel, by built-in name or file, alone on still water with no wind: the
    /// scenario of calm-water trials (speed, turning circle, hydrostatics). Seed 0, Δt 0.02 s.
    pub fn calm_trial(
        vessel: &str,
        start: StartPose,
        controller: ControllerSpec,
        duration: f64,
    ) -> Self {
        Self {
            seed: 0,
            dt: default_dt(),
            duration,
            sea: SeaSpec::default(),
            hull_forces: HullForceParams::default(),
            recording: RecordingSpec::default(),
            islands: Vec::new(),
            walls: Vec::new(),
            weather: Default::default(),
            collision_tolerance: default_collision_tolerance(),
            regions: Vec::new(),
            ccd: None,
            cameras: Vec::new(),
            vessels: vec![VesselEntry {
                name: vessel.to_owned(),
                vessel: vessel.into(),
                start,
                controller,
                waypoints: Vec::new(),
            }],
        }
    }
}

fn default_dt() -> f64 {
    0.02
}
fn default_duration() -> f64 {
    60.0
}
fn default_collision_tolerance() -> f64 {
    super::collision_hull::DEFAULT_COLLISION_TOLERANCE
}

/// A physics region: the half-open rectangle [min, max) of the horizontal plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// South-west corner (east, north), m.
    #[serde(deserialize_with = "point")]
    pub min: [f64; 2],
    /// North-east corner (east, north), m.
    #[serde(deserialize_with = "point")]
    pub max: [f64; 2],
}

/// A straight vertical wall from the seabed to `height` above the still-water level.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// One end (east, north), m.
    #[serde(deserialize_with = "point")]
    pub from: [f64; 2],
    /// The other end (east, north), m.
    #[serde(deserialize_with = "point")]
    pub to: [f64; 2],
    /// Height of its top above the still-water level, m. Default 3.
    #[serde(default = "default_wall_height")]
    pub height: f64,
    /// Thickness, m. Default 1.
    #[serde(default = "default_wall_thickness")]
    pub thickness: f64,
}

fn default_wall_height() -> f64 {
    3.0
}
fn default_wall_thickness() -> f64 {
    1.0
}

/// How a run is recorded (the file is named on the command line).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordingSpec {
    /// Record every Nth physics step. Default 5 (10 Hz at Δt = 0.02 s); allowed ≥ 1.
    pub every: u64,
    /// Record a 64 m patch of the sea surface around the first vessel once a second (most
    /// of a file's size). Default true.
    pub ocean: bool,
}

impl Default for RecordingSpec {
    fn default() -> Self {
        Self {
            every: 5,
            ocean: true,
        }
    }
}

/// A point (east, north) of exactly two coordinates: TOML's arrays are read into a
/// two-element array whatever their length, so that `[x, y, z]` would pass silently.
pub(crate) fn point<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let raw = Vec::<f64>::deserialize(d)?;
    <[f64; 2]>::try_from(raw.as_slice()).map_err(|_| {
        serde::de::Error::custom(format!(
            "{} coordinates: allowed 2 (east, north, m)",
            raw.len()
        ))
    })
}

/// A list of [`point`]s; the error names the point's index.
pub(crate) fn points<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    let raw = Vec::<Vec<f64>>::deserialize(d)?;
    raw.iter()
        .enumerate()
        .map(|(k, p)| {
            <[f64; 2]>::try_from(p.as_slice()).map_err(|_| {
                serde::de::Error::custom(format!(
                    "point {k} has {} coordinates: allowed 2 (east, north, m)",
                    p.len()
                ))
            })
        })
        .collect()
}
