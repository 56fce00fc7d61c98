//! Recording a world to MCAP with Foxglove's well-known schemas: a transform tree
//! (`world` → one frame per vessel), a scene of hull meshes, terrain and waypoints, a coarse
//! ocean surface patch, and per-vessel JSON time series that Foxglove can plot.
//!
//! Open the file in Foxglove (File → Open local file) and load the layout in
//! `assets/foxglove/aeolus.json` for a 3-D view with plots. Message times are simulation
//! time (nanoseconds from t = 0).

mod mcap_file;

use std::path::Path;

use aeolus_ocean::WaterSurface;
use foxglove::Encode;
use foxglove::messages::{
    Color, FrameTransform, FrameTransforms, LinePrimitive, Point3, Pose, Quaternion, SceneEntity,
    SceneUpdate, Timestamp, TriangleListPrimitive, Vector3,
};
use glam::DVec3;
use serde::Serialize;

pub use mcap_file::McapFile;

use crate::world::World;

/// Errors while recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The file could not be created or written.
    #[error("recording `{path}`: {reason}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong: the operating system's reason where it gave one.
        reason: String,
    },
}

impl RecordingError {
    fn io(path: &str, e: &dyn std::fmt::Display) -> Self {
        Self::Io {
            path: path.to_owned(),
            reason: e.to_string(),
        }
    }
}

/// What a finished (or failed) recording holds.
#[derive(Clone, Debug, Serialize)]
pub struct RecordingSummary {
    /// The MCAP file.
    pub path: String,
    /// Frames in the file.
    pub frames: u64,
    /// Why the recording failed (the run then stopped at that step), if it did.
    pub error: Option<String>,
}

/// Per-vessel state, one JSON message per recorded step on `/vessels/<name>/state`.
#[derive(Clone, Debug, Serialize)]
pub struct VesselRecord {
    /// Simulation time, s.
    pub time_s: f64,
    /// East, north, up of the body origin, m.
    pub position_m: [f64; 3],
    /// Speed over ground, m/s.
    pub speed_m_s: f64,
    /// Course over ground: the direction of the horizontal velocity, degrees
    /// counterclockwise from east (the heading when nearly stopped, below 0.05 m/s).
    pub course_deg: f64,
    /// Heading, degrees counterclockwise from east.
    pub heading_deg: f64,
    /// Roll, degrees (positive: port side up).
    pub roll_deg: f64,
    /// Pitch, degrees (positive: bow down, ENU convention's rotation about +y).
    pub pitch_deg: f64,
    /// Heave of the body origin, m.
    pub heave_m: f64,
    /// Thrust command in effect (first thruster), [−1, 1].
    pub thrust: f64,
    /// Steering command in effect (first thruster), [−1, 1].
    pub steering: f64,
    /// In contact with anything during the step.
    pub collision: bool,
}

const STATE_SCHEMA: &str = r#"{"type":"object","properties":{"time_s":{"type":"number"},"position_m":{"type":"array","items":{"type":"number"}},"speed_m_s":{"type":"number"},"course_deg":{"type":"number"},"heading_deg":{"type":"number"},"roll_deg":{"type":"number"},"pitch_deg":{"type":"number"},"heave_m":{"type":"number"},"thrust":{"type":"number"},"steering":{"type":"number"},"collision":{"type":"boolean"}}}"#;

const DETECTIONS_SCHEMA: &str = r#"{"type":"object","properties":{"time_s":{"type":"number"},"detections":{"type":"array","items":{"type":"object","properties":{"agent":{"type":"integer"},"target":{"type":"integer"},"bbox":{"type":"array","items":{"type":"number"}},"confidence":{"type":"number"}}}}}}"#;

/// An open recording, crash-safe (see [`McapFile`]): a kill leaves a file that standard
/// readers open, holding all but the last second or so. [`Recorder::finish`] completes it.
#[derive(Debug)]
pub struct Recorder {
    mcap: McapFile,
    transforms: u16,
    scene: u16,
    ocean: u16,
    ocean_patch: bool,
    states: Vec<u16>,
    sensors: Option<(u16, u16)>,
    frames: u64,
    saved_frames: u64,
    buffer: Vec<u8>,
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

pub(crate) fn stamp(t: f64) -> Option<Timestamp> {
    let ns = nanos(t);
    Some(Timestamp::new(
        (ns / 1_000_000_000) as u32,
        (ns % 1_000_000_000) as u32,
    ))
}

pub(crate) fn point(v: DVec3) -> Point3 {
    Point3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

pub(crate) fn colour(r: f64, g: f64, b: f64, a: f64) -> Option<Color> {
    Some(Color { r, g, b, a })
}

pub(crate) fn identity() -> Option<Pose> {
    Some(Pose {
        position: Some(Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        }),
        orientation: Some(Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }),
    })
}

/// Triangle indices of an m × m grid of points (row-major), two triangles per cell.
fn grid_indices(m: usize) -> Vec<u32> {
    let mut indices = Vec::with_capacity(6 * (m - 1) * (m - 1));
    for j in 0..m - 1 {
        for i in 0..m - 1 {
            let a = (j * m + i) as u32;
            let (b, c, d) = (a + 1, a + m as u32 + 1, a + m as u32);
            indices.extend([a, b, c, a, c, d]);
        }
    }
    indices
}

/// A channel on `topic` for a Foxglove message type, with its schema.
fn foxglove_channel<T: Encode>(mcap: &mut McapFile, topic: &str) -> Result<u16, RecordingError> {
    let schema = match T::get_schema() {
        Some(s) => mcap.add_schema(&s.name, &s.encoding, &s.data)?,
        None => 0,
    };
    mcap.add_channel(schema, topic, &T::get_message_encoding())
}

/// A channel of JSON messages on `topic` described by a JSON schema.
fn json_channel(
    mcap: &mut McapFile,
    topic: &str,
    name: &str,
    schema: &str,
) -> Result<u16, RecordingError> {
    let schema = mcap.add_schema(name, "jsonschema", schema.as_bytes())?;
    mcap.add_channel(schema, topic, "json")
}

impl Recorder {
    /// Creates (or overwrites) `path` and writes the static scene of `world`. The sea-surface
    /// patch is recorded when the scenario's `recording.ocean` says so.
    pub fn create(path: &Path, world: &World) -> Result<Self, RecordingError> {
        let mut mcap = McapFile::create(path)?;
        let transforms = foxglove_channel::<FrameTransforms>(&mut mcap, "/tf")?;
        let scene = foxglove_channel::<SceneUpdate>(&mut mcap, "/scene")?;
        let ocean = foxglove_channel::<SceneUpdate>(&mut mcap, "/ocean")?;
        let states = world
            .vessels
            .iter()
            .map(|v| {
                let topic = format!("/vessels/{}/state", v.name);
                json_channel(&mut mcap, &topic, "aeolus.VesselState", STATE_SCHEMA)
            })
            .collect::<Result<_, _>>()?;
        let mut rec = Self {
            mcap,
            transforms,
            scene,
            ocean,
            ocean_patch: world.model.spec.recording.ocean,
            states,
            sensors: None,
            frames: 0,
            saved_frames: 0,
            buffer: Vec::new(),
        };
        rec.write_static_scene(world)?;
        // The channels and the static scene are on disk before the first step.
        rec.mcap.checkpoint()?;
        Ok(rec)
    }

    /// Records the sea-surface patch (or not), whatever the scenario says.
    pub fn with_ocean_patch(mut self, on: bool) -> Self {
        self.ocean_patch = on;
        self
    }

    /// Logs a Foxglove message on `channel` at `ns`.
    fn log<T: Encode>(&mut self, channel: u16, message: &T, ns: u64) -> Result<(), RecordingError> {
        self.buffer.clear();
        message
            .encode(&mut self.buffer)
            .map_err(|e| RecordingError::Io {
                path: self.mcap.path().to_owned(),
                reason: format!("encoding a message: {e}"),
            })?;
        self.mcap.write(channel, ns, &self.buffer)
    }

    /// Logs `value` as JSON on `channel` at `ns`.
    fn log_json<T: Serialize>(
        &mut self,
        channel: u16,
        value: &T,
        ns: u64,
    ) -> Result<(), RecordingError> {
        // Into the recorder's one buffer, as `log` does: no allocation per vessel per frame.
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, value).map_err(|e| RecordingError::Io {
            path: self.mcap.path().to_owned(),
            reason: format!("encoding a message: {e}"),
        })?;
        self.mcap.write(channel, ns, &self.buffer)
    }

    /// Hull meshes (in each vessel's frame), terrain and waypoints (in `world`), forever.
    fn write_static_scene(&mut self, world: &World) -> Result<(), RecordingError> {
        let hulls = world
            .vessels
            .iter()
            .map(|v| hull_entity(&v.name, &v.vessel.mesh));
        let routes = world
            .model
            .spec
            .vessels
            .iter()
            .enumerate()
            .filter_map(|(k, entry)| {
                let start = [entry.start.x, entry.start.y];
                (!entry.waypoints.is_empty()).then(|| route_entity(k, start, &entry.waypoints))
            });
        let terrain = world
            .model
            .islands
            .iter()
            .enumerate()
            .map(|(k, island)| terrain_entity(k, &island.heights));
        let update = SceneUpdate {
            deletions: vec![],
            entities: hulls.chain(routes).chain(terrain).collect(),
        };
        self.log(self.scene, &update, nanos(0.0))
    }

    /// Records the state of `world` at its current time: transforms, per-vessel series and,
    /// once a second, a 64 m ocean patch around the first vessel. The first failed write
    /// ends the recording: this and every later call return its error.
    pub fn record(&mut self, world: &World) -> Result<(), RecordingError> {
        let t = world.time;
        let ns = nanos(t);
        let mut transforms = Vec::with_capacity(world.vessels.len());
        for (i, v) in world.vessels.iter().enumerate() {
            let s = world.body_state(i);
            transforms.push(FrameTransform {
                timestamp: stamp(t),
                parent_frame_id: "world".into(),
                child_frame_id: v.name.clone(),
                translation: Some(Vector3 {
                    x: s.position.x,
                    y: s.position.y,
                    z: s.position.z,
                }),
                rotation: Some(Quaternion {
                    x: s.orientation.x,
                    y: s.orientation.y,
                    z: s.orientation.z,
                    w: s.orientation.w,
                }),
            });
            let forward = s.orientation * DVec3::X;
            let port = s.orientation * DVec3::Y;
            let thruster = v.thrusters.first().copied().unwrap_or_default();
            let ground = s.linear_velocity.truncate();
            let heading = forward.y.atan2(forward.x);
            let record = VesselRecord {
                time_s: t,
                position_m: s.position.to_array(),
                speed_m_s: ground.length(),
                course_deg: if ground.length() > 0.05 {
                    ground.y.atan2(ground.x)
                } else {
                    heading
                }
                .to_degrees(),
                heading_deg: heading.to_degrees(),
                roll_deg: port.z.clamp(-1.0, 1.0).asin().to_degrees(),
                pitch_deg: -forward.z.clamp(-1.0, 1.0).asin().to_degrees(),
                heave_m: s.position.z,
                thrust: thruster.thrust,
                steering: thruster.yaw,
                collision: v.collision.any(),
            };
            self.log_json(self.states[i], &record, ns)?;
        }
        self.log(self.transforms, &FrameTransforms { transforms }, ns)?;
        if self.ocean_patch && self.frames % 10 == 0 && !world.vessels.is_empty() {
            let patch = ocean_patch(world);
            self.log(self.ocean, &patch, ns)?;
        }
        self.frames += 1;
        if self.mcap.checkpoint_if_due()? {
            self.saved_frames = self.frames;
        }
        Ok(())
    }
}

/// A 32 × 32 grid of the sea surface, 2 m apart, centred on the first vessel.
fn ocean_patch(world: &World) -> SceneUpdate {
    let c = world.body_state(0).position;
    let m = 32usize;
    let spacing = 2.0;
    let mut points = Vec::with_capacity(m * m);
    for j in 0..m {
        for i in 0..m {
            let x = (c.x / spacing).round() * spacing + (i as f64 - m as f64 / 2.0) * spacing;
            let y = (c.y / spacing).round() * spacing + (j as f64 - m as f64 / 2.0) * spacing;
            points.push(point(DVec3::new(x, y, world.sea.elevation(x, y))));
        }
    }
    let indices = grid_indices(m);
    SceneUpdate {
        deletions: vec![],
        entities: vec![SceneEntity {
            timestamp: stamp(world.time),
            frame_id: "world".into(),
            id: "ocean".into(),
            triangles: vec![TriangleListPrimitive {
                pose: identity(),
                points,
                color: colour(0.1, 0.35, 0.6, 0.8),
                colors: vec![],
                indices,
            }],
            ..Default::default()
        }],
    }
}

impl Recorder {
    /// Adds the sensor topics: `/sensors` (a scene update of sonar rays, radar tracks and
    /// waypoints, built by the caller) and `/detections` (JSON camera detections).
    pub fn enable_sensors(&mut self) -> Result<(), RecordingError> {
        let scene = foxglove_channel::<SceneUpdate>(&mut self.mcap, "/sensors")?;
        let detections = json_channel(
            &mut self.mcap,
            "/detections",
            "aeolus.Detections",
            DETECTIONS_SCHEMA,
        )?;
        self.sensors = Some((scene, detections));
        Ok(())
    }

    /// Logs a sensor scene update and the camera detections (a JSON value) at time `t`, s;
    /// nothing unless [`Recorder::enable_sensors`] was called.
    pub fn record_sensors(
        &mut self,
        t: f64,
        update: &SceneUpdate,
        detections: &serde_json::Value,
    ) -> Result<(), RecordingError> {
        if let Some((scene, channel)) = self.sensors {
            let ns = nanos(t);
            self.log(scene, update, ns)?;
            self.log_json(channel, detections, ns)?;
        }
        Ok(())
    }

    /// Frames recorded so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Frames in the file as it is on disk now (at its last checkpoint): all of them once
    /// finished, those of the last checkpoint after a failed write.
    pub fn saved_frames(&self) -> u64 {
        self.saved_frames
    }

    /// Completes the file with its summary and closes it.
    pub fn finish(self) -> Result<(), RecordingError> {
        self.mcap.finish()
    }

    /// Finishes the file — unless a write failed (`error`): the file then keeps its last
    /// checkpoint, and finishing would fail the same way — and says what it holds.
    pub fn close(self, error: Option<String>) -> Result<RecordingSummary, RecordingError> {
        let path = self.mcap.path().to_owned();
        let frames = if error.is_none() {
            let frames = self.frames;
            self.finish()?;
            frames
        } else {
            self.saved_frames
        };
        Ok(RecordingSummary {
            path,
            frames,
            error,
        })
    }
}

/// A vessel's hull mesh in its own frame, locked to it.
fn hull_entity(name: &str, mesh: &aeolus_hull::HullMesh) -> SceneEntity {
    SceneEntity {
        timestamp: stamp(0.0),
        frame_id: name.to_owned(),
        id: format!("hull/{name}"),
        frame_locked: true,
        triangles: vec![TriangleListPrimitive {
            pose: identity(),
            points: mesh.vertices.iter().map(|&p| point(p)).collect(),
            color: colour(0.9, 0.9, 0.92, 1.0),
            colors: vec![],
            indices: mesh.triangles.iter().flatten().copied().collect(),
        }],
        ..Default::default()
    }
}

/// Vessel `k`'s route: from its start through its waypoints, half a metre above the sea.
fn route_entity(k: usize, start: [f64; 2], waypoints: &[[f64; 2]]) -> SceneEntity {
    let points = std::iter::once(&start)
        .chain(waypoints)
        .map(|w| point(DVec3::new(w[0], w[1], 0.5)))
        .collect();
    SceneEntity {
        timestamp: stamp(0.0),
        frame_id: "world".into(),
        id: format!("waypoints/{k}"),
        lines: vec![LinePrimitive {
            r#type: 0,
            pose: identity(),
            thickness: 2.0,
            scale_invariant: true,
            points,
            color: colour(1.0, 0.8, 0.1, 1.0),
            ..Default::default()
        }],
        ..Default::default()
    }
}

/// Island `k`'s relief as a coloured triangle mesh: grass above the waterline, sand below.
fn terrain_entity(k: usize, map: &crate::terrain::Heightmap) -> SceneEntity {
    // At most 64² grid points: plenty for a view.
    let step = (map.n / 64).max(1);
    let idx: Vec<usize> = (0..map.n).step_by(step).collect();
    let m = idx.len();
    let (grass, sand) = (
        Color {
            r: 0.35,
            g: 0.55,
            b: 0.25,
            a: 1.0,
        },
        Color {
            r: 0.75,
            g: 0.7,
            b: 0.5,
            a: 1.0,
        },
    );
    let mut points = Vec::with_capacity(m * m);
    let mut colors = Vec::with_capacity(m * m);
    for &j in &idx {
        for &i in &idx {
            let [x, y] = map.position(i, j);
            let z = map.heights[j * map.n + i];
            points.push(point(DVec3::new(x, y, z)));
            colors.push(if z > 0.0 { grass } else { sand });
        }
    }
    SceneEntity {
        timestamp: stamp(0.0),
        frame_id: "world".into(),
        id: format!("terrain/{k}"),
        triangles: vec![TriangleListPrimitive {
            pose: identity(),
            points,
            color: None,
            colors,
            indices: grid_indices(m),
        }],
        ..Default::default()
    }
}
