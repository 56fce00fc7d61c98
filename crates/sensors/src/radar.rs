//! The radar-like beam of eq. (45) and (47): a ray turning about the vessel at ω_radar,
//! range D_Radar, that detects other vessels (not through terrain) and keeps a cache of
//! their tracks.

use std::f64::consts::TAU;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::check;
use crate::scene::direction;
use crate::{SensorError, SensorScene};

/// How the beam finds targets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RadarMode {
    /// Every target inside the sector the beam swept during the step is detected (the
    /// angular extent of its hull counted), so none is missed however fast the beam turns.
    /// Default.
    #[default]
    Sector,
    /// The paper's: one ray cast at the beam's angle at the end of each step. Targets that
    /// the beam jumps over between two steps are missed (section 3.D).
    SingleRay,
}

/// The radar's parameters (Table 1 and section 3.D). Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RadarSpec {
    /// Effective range D_Radar, m. Default 500; allowed (0, 10⁵].
    pub range: f64,
    /// Beam rotation ω_radar, revolutions per minute, clockwise seen from above (as marine
    /// radars turn). Default 60; allowed (0, 6000].
    pub rpm: f64,
    /// How the beam finds targets. Default `sector`.
    pub mode: RadarMode,
    /// A track not refreshed for this long is dropped, s. Default 2 (two revolutions at
    /// 60 rpm); allowed (0, 600].
    pub track_lifetime: f64,
}

impl Default for RadarSpec {
    fn default() -> Self {
        Self {
            range: 500.0,
            rpm: 60.0,
            mode: RadarMode::Sector,
            track_lifetime: 2.0,
        }
    }
}

impl RadarSpec {
    /// Checks every field; the error names it (under `prefix`, such as `radar`).
    pub fn validate(&self, prefix: &str) -> Result<(), SensorError> {
        check(&format!("{prefix}.range"), self.range, 1e-3, 1e5, "m")?;
        check(&format!("{prefix}.rpm"), self.rpm, 1e-3, 6000.0, "rpm")?;
        check(
            &format!("{prefix}.track_lifetime"),
            self.track_lifetime,
            1e-3,
            600.0,
            "s",
        )
    }

    /// Angular speed of the beam, rad/s.
    pub fn angular_speed(&self) -> f64 {
        self.rpm * TAU / 60.0
    }
}

/// One target in the cache: ψ of eq. (45) in SI units, as last measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    /// Index of the target in the scene's vessels.
    pub target: usize,
    /// Distance from the sensing vessel's centre of gravity to the target's hull, m (d_v).
    pub distance: f64,
    /// Bearing of the target from the bow, rad counterclockwise (positive to port), in
    /// (−π, π] (θ_v).
    pub bearing: f64,
    /// The target's speed toward the sensing vessel, m/s (v_i; positive closing).
    pub incoming: f64,
    /// The target's speed around the sensing vessel, m/s (v_o; positive clockwise seen
    /// from above, the convention of Fig. 9).
    pub orbital: f64,
    /// The target's velocity, world frame, m/s.
    pub velocity: DVec3,
    /// Time since the track was last refreshed, s.
    pub age: f64,
}

/// The radar of one vessel: the beam's angle and the track cache (the data; the model is
/// [`RadarSpec`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RadarState {
    /// Beam angle from the bow, rad counterclockwise, in [0, 2π).
    pub beam: f64,
    /// Live tracks, at most one per target, in no particular order.
    pub tracks: Vec<Track>,
}

impl RadarState {
    /// A radar whose beam starts at `beam` rad from the bow, with no tracks.
    pub fn new(beam: f64) -> Self {
        Self {
            beam: beam.rem_euclid(TAU),
            tracks: Vec::new(),
        }
    }
}

/// Angle wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > std::f64::consts::PI { w - TAU } else { w }
}

/// Advances the radar of vessel `ego` of `scene` by `dt` seconds: the beam turns, tracks
/// age (and expire), and every target the beam passes over during the step is measured.
pub fn radar_step(
    spec: &RadarSpec,
    state: &mut RadarState,
    scene: &SensorScene<'_>,
    ego: usize,
    dt: f64,
) {
    for t in &mut state.tracks {
        t.age += dt;
    }
    state.tracks.retain(|t| t.age <= spec.track_lifetime);
    let sweep = spec.angular_speed() * dt;
    // Clockwise: the beam ends the step `sweep` short of where it started, and has covered
    // [end, end + sweep] counterclockwise.
    let end = (state.beam - sweep).rem_euclid(TAU);
    state.beam = end;
    let me = &scene.vessels[ego];
    let origin = me.position;
    match spec.mode {
        RadarMode::Sector => {
            for (i, target) in scene.vessels.iter().enumerate() {
                if i == ego {
                    continue;
                }
                let rel = target.position - origin;
                let horizontal = rel.truncate().length();
                if horizontal <= 0.0 || horizontal - target.radius > spec.range {
                    continue;
                }
                let bearing = wrap(rel.y.atan2(rel.x) - me.heading);
                let half_width = (target.radius / horizontal).min(1.0).asin();
                let offset = (bearing - end).rem_euclid(TAU);
                let swept =
                    sweep >= TAU || offset <= sweep + half_width || offset >= TAU - half_width;
                if !swept {
                    continue;
                }
                let dir = rel.normalize();
                let to_centre = rel.length();
                // The hull's near side along the line of sight (the centre, if the ray
                // should miss a concave corner).
                let distance = scene
                    .cast_vessel(i, origin, dir, to_centre)
                    .unwrap_or((horizontal - target.radius).max(0.0));
                if distance > spec.range {
                    continue;
                }
                if scene.cast_obstacles(origin, dir, distance).is_some() {
                    continue; // behind terrain
                }
                record(state, scene, ego, i, distance);
            }
        }
        RadarMode::SingleRay => {
            let dir = direction(me.heading + end, 0.0);
            let blocked = scene
                .cast_obstacles(origin, dir, spec.range)
                .unwrap_or(spec.range);
            let mut nearest: Option<(usize, f64)> = None;
            for i in 0..scene.vessels.len() {
                if i == ego {
                    continue;
                }
                if let Some(d) = scene.cast_vessel(i, origin, dir, blocked) {
                    if nearest.is_none_or(|(_, n)| d < n) {
                        nearest = Some((i, d));
                    }
                }
            }
            if let Some((i, d)) = nearest {
                record(state, scene, ego, i, d);
            }
        }
    }
}

/// Measures target `i` at hull distance `distance` into the track cache of `ego`.
fn record(state: &mut RadarState, scene: &SensorScene<'_>, ego: usize, i: usize, distance: f64) {
    let rel = (scene.vessels[i].position - scene.vessels[ego].position).truncate();
    refresh(state, scene, ego, i, rel, distance);
}

/// Writes the track of target `i` into the cache of `ego`, measured along `rel` (from the
/// ego's centre of gravity toward the point seen, horizontal) at `distance` m: the bearing,
/// and the target's velocity split into incoming and clockwise orbital parts. Shared by
/// the radar and the camera's fusion.
pub(crate) fn refresh(
    state: &mut RadarState,
    scene: &SensorScene<'_>,
    ego: usize,
    i: usize,
    rel: glam::DVec2,
    distance: f64,
) {
    let me = &scene.vessels[ego];
    let target = &scene.vessels[i];
    let r = rel.normalize_or_zero();
    let v = target.velocity.truncate();
    let track = Track {
        target: i,
        distance,
        bearing: wrap(rel.y.atan2(rel.x) - me.heading),
        // Toward the sensing vessel: along −r̂.
        incoming: -v.dot(r),
        // Clockwise about the sensing vessel seen from above: along r̂ × ẑ = (r_y, −r_x).
        orbital: v.dot(glam::DVec2::new(r.y, -r.x)),
        velocity: target.velocity,
        age: 0.0,
    };
    match state.tracks.iter_mut().find(|t| t.target == i) {
        Some(t) => *t = track,
        None => state.tracks.push(track),
    }
}
