//! The observation vector O = [o_Col, o_WP, o_S, o_D] of eq. (42)-(47), and its layout as
//! data (names, offsets, bounds) so that other languages build their spaces from it.

use aeolus_sensors::{SonarReturn, Track};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};

/// Version of the observation layout; it changes whenever a slice is added, removed,
/// reordered or rescaled, so that a trained policy can refuse an observation it was not
/// trained on.
pub const LAYOUT_VERSION: u32 = 1;

/// The observation's parameters. Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ObservationSpec {
    /// Number of track slots in o_D (eq. 47), nearest target first; empty slots hold
    /// [`ObservationSpec::empty_track`]. Default 8; allowed 0 to 64.
    pub max_tracks: usize,
    /// Upper clamp of a track's distance ratio d_v/d_WP^{τ(0)}. Default 10.
    pub max_distance_ratio: f64,
    /// Clamp of the speed ratios v_i/U_max and v_o/U_max (both signs), and of the own
    /// vessel's surge and sway ratios of `own_motion`. Default 5.
    pub max_speed_ratio: f64,
    /// Not the paper's: append `o_own`, the own vessel's motion — surge and sway over
    /// ground over U_max (heading frame: forward, to port) and the yaw rate over
    /// [`YAW_RATE_SCALE`] (counterclockwise), clamped to ±`max_speed_ratio` and ±1. The
    /// paper's observation holds no own speed, and a network without memory then cannot
    /// tell the relative motion of a target (its closest point of approach) from its
    /// track: only the target's own velocity is observed. Default false.
    pub own_motion: bool,
    /// Not the paper's: append `o_d.range`, each track slot's distance over `range_scale`,
    /// clamped to [0, 1] (empty slots 1). The paper's d_v is a ratio to the episode's
    /// initial waypoint distance, which the observation does not hold, so the range in
    /// metres, where the rules' distances (a late range, a closest approach) are set, is
    /// not observable. Default false.
    pub track_range: bool,
    /// The range at which `o_d.range` is whole, m. Default 500; allowed [1, 10⁵].
    pub range_scale: f64,
}

/// The yaw rate at which the `own_motion` yaw value is whole, rad/s: well above a
/// motorboat's hardest turn (about 0.5 rad/s).
pub const YAW_RATE_SCALE: f64 = 1.0;

impl Default for ObservationSpec {
    fn default() -> Self {
        Self {
            max_tracks: 8,
            max_distance_ratio: 10.0,
            max_speed_ratio: 5.0,
            own_motion: false,
            track_range: false,
            range_scale: 500.0,
        }
    }
}

impl ObservationSpec {
    /// Checks every field against its bounds; the error names it under `prefix`
    /// (`observation`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        if self.max_tracks > 64 {
            return Err(ParamError {
                key: format!("{prefix}.max_tracks"),
                value: self.max_tracks.to_string(),
                allowed: "0 to 64".into(),
            });
        }
        let key = |k: &str| format!("{prefix}.{k}");
        check(
            key("max_distance_ratio"),
            self.max_distance_ratio,
            0.1,
            1e3,
            "",
        )?;
        check(key("max_speed_ratio"), self.max_speed_ratio, 0.1, 1e3, "")?;
        check(key("range_scale"), self.range_scale, 1.0, 1e5, " m")
    }

    /// The fill of an empty track slot: the largest distance ratio, dead ahead, at rest —
    /// a target as far as a target can be, so that "nothing" reads as "far away".
    pub fn empty_track(&self) -> [f32; 4] {
        [self.max_distance_ratio as f32, 0.0, 0.0, 0.0]
    }
}

/// One named slice of the observation vector.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Slice {
    /// Name, such as `o_wp.beta`.
    pub name: String,
    /// First index.
    pub start: usize,
    /// Number of values.
    pub len: usize,
    /// Lower bound of every value.
    pub low: f32,
    /// Upper bound of every value.
    pub high: f32,
    /// What it holds.
    pub doc: String,
}

/// The whole layout: versioned, every slice named and bounded, in order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObservationLayout {
    /// [`LAYOUT_VERSION`].
    pub version: u32,
    /// Total length.
    pub len: usize,
    /// The slices, contiguous and in order.
    pub slices: Vec<Slice>,
}

impl ObservationLayout {
    /// The layout for `rays` sonar rays and `spec`.
    pub fn new(rays: usize, spec: &ObservationSpec) -> Self {
        let mut slices = Vec::new();
        let mut at = 0;
        let mut push = |name: &str, len: usize, low: f32, high: f32, doc: &str| {
            slices.push(Slice {
                name: name.into(),
                start: at,
                len,
                low,
                high,
                doc: doc.into(),
            });
            at += len;
        };
        push(
            "o_col",
            1,
            0.0,
            1.0,
            "1 in contact with terrain or another vessel (eq. 42)",
        );
        push(
            "o_wp.beta",
            1,
            -1.0,
            1.0,
            "signed heading error to the waypoint / 180°, positive to port (eq. 43)",
        );
        push(
            "o_wp.distance",
            1,
            0.0,
            1.0,
            "distance to the waypoint over the episode's initial distance, clamped (eq. 43)",
        );
        // Per ray: the unit ray vector in the heading frame, the hit flag, the fraction.
        push(
            "o_s",
            5 * rays,
            -1.0,
            1.0,
            "per ray: ζ_ray (x fwd, y port, z up), ζ_hit ∈ {0, 1}, ζ_frac ∈ [0, 1] (eq. 44, 46)",
        );
        let (dr, sr) = (spec.max_distance_ratio as f32, spec.max_speed_ratio as f32);
        push(
            "o_d",
            4 * spec.max_tracks,
            -sr.max(1.0),
            dr.max(sr),
            "per track, nearest first: d_v/d_WP^τ(0) ∈ [0, max_distance_ratio], θ_v/180° \
             ∈ [−1, 1] (positive to port), v_i/U_max and v_o/U_max ∈ [−max_speed_ratio, \
             max_speed_ratio]; empty slots [max_distance_ratio, 0, 0, 0] (eq. 45, 47)",
        );
        if spec.own_motion {
            push(
                "o_own",
                3,
                -sr.max(1.0),
                sr.max(1.0),
                "own surge and sway over ground / U_max (forward, to port) ∈ \
                 [−max_speed_ratio, max_speed_ratio], yaw rate / YAW_RATE_SCALE ∈ [−1, 1] \
                 (counterclockwise); not the paper's (observation.own_motion)",
            );
        }
        if spec.track_range {
            push(
                "o_d.range",
                spec.max_tracks,
                0.0,
                1.0,
                "per track slot of o_d, its distance / range_scale ∈ [0, 1], empty slots 1; \
                 not the paper's (observation.track_range)",
            );
        }
        Self {
            version: LAYOUT_VERSION,
            len: at,
            slices,
        }
    }

    /// The slice called `name`.
    pub fn slice(&self, name: &str) -> Option<&Slice> {
        self.slices.iter().find(|s| s.name == name)
    }

    /// Elementwise bounds (low, high) of the whole vector, tighter than the slices' where a
    /// slice packs values of different ranges (o_S's flags and fractions, o_D's columns).
    pub fn bounds(&self, spec: &ObservationSpec) -> (Vec<f32>, Vec<f32>) {
        let mut low = vec![0.0; self.len];
        let mut high = vec![0.0; self.len];
        for s in &self.slices {
            for k in 0..s.len {
                let (lo, hi) = match s.name.as_str() {
                    "o_s" => match k % 5 {
                        0..=2 => (-1.0, 1.0),
                        _ => (0.0, 1.0),
                    },
                    "o_d" => match k % 4 {
                        0 => (0.0, spec.max_distance_ratio as f32),
                        1 => (-1.0, 1.0),
                        _ => (-spec.max_speed_ratio as f32, spec.max_speed_ratio as f32),
                    },
                    "o_own" => match k {
                        0 | 1 => (-spec.max_speed_ratio as f32, spec.max_speed_ratio as f32),
                        _ => (-1.0, 1.0),
                    },
                    _ => (s.low, s.high),
                };
                low[s.start + k] = lo;
                high[s.start + k] = hi;
            }
        }
        (low, high)
    }
}

/// Everything the observation reads, world frame, SI.
#[derive(Clone, Copy, Debug)]
pub struct ObservationInput<'a> {
    /// o_Col.
    pub collision: bool,
    /// Unit axial-forward vector x_fwd (horizontal).
    pub forward: DVec2,
    /// Vessel position (horizontal), m.
    pub position: DVec2,
    /// Waypoint (horizontal), m.
    pub waypoint: DVec2,
    /// The distance to the waypoint at the start of the episode, d_WP^{τ(t=0)}, m.
    pub initial_distance: f64,
    /// Sonar returns, in ray order.
    pub sonar: &'a [SonarReturn],
    /// Radar tracks, any order.
    pub tracks: &'a [Track],
    /// U_max, m/s.
    pub max_speed: f64,
    /// Velocity over ground of the centre of gravity (horizontal), m/s (`own_motion`).
    pub velocity: DVec2,
    /// Yaw rate, rad/s counterclockwise (`own_motion`).
    pub yaw_rate: f64,
}

/// The signed angle from `forward` to `to`, rad counterclockwise, in (−π, π].
pub fn signed_angle(forward: DVec2, to: DVec2) -> f64 {
    forward.perp_dot(to).atan2(forward.dot(to))
}

/// Writes O (eq. 42) into `out`, whose length must be the layout's. Eq. (43) prints β with
/// cos⁻¹, which is unsigned; the text asks for the signed angle, which is what is written.
pub fn observe(input: &ObservationInput<'_>, spec: &ObservationSpec, out: &mut [f32]) {
    let to_wp = input.waypoint - input.position;
    let distance = to_wp.length();
    out[0] = f32::from(u8::from(input.collision));
    let beta = if distance > 0.0 {
        signed_angle(input.forward, to_wp / distance) / std::f64::consts::PI
    } else {
        0.0
    };
    out[1] = beta as f32;
    let d0 = input.initial_distance.max(1e-6);
    out[2] = (distance / d0).clamp(0.0, 1.0) as f32;
    let mut at = 3;
    for r in input.sonar {
        out[at..at + 5].copy_from_slice(&[
            r.direction.x as f32,
            r.direction.y as f32,
            r.direction.z as f32,
            f32::from(u8::from(r.hit)),
            r.fraction as f32,
        ]);
        at += 5;
    }
    // Nearest first; ties by target index, so that the order never depends on the cache's.
    let mut order: Vec<&Track> = input.tracks.iter().collect();
    order.sort_by(|a, b| {
        a.distance
            .total_cmp(&b.distance)
            .then(a.target.cmp(&b.target))
    });
    let (dr, sr) = (spec.max_distance_ratio, spec.max_speed_ratio);
    for slot in 0..spec.max_tracks {
        let values = match order.get(slot) {
            Some(t) => [
                (t.distance / d0).clamp(0.0, dr) as f32,
                (t.bearing / std::f64::consts::PI) as f32,
                (t.incoming / input.max_speed).clamp(-sr, sr) as f32,
                (t.orbital / input.max_speed).clamp(-sr, sr) as f32,
            ],
            None => spec.empty_track(),
        };
        out[at..at + 4].copy_from_slice(&values);
        at += 4;
    }
    if spec.own_motion {
        let u = input.max_speed.max(1e-6);
        out[at..at + 3].copy_from_slice(&[
            (input.velocity.dot(input.forward) / u).clamp(-sr, sr) as f32,
            (input.velocity.dot(input.forward.perp()) / u).clamp(-sr, sr) as f32,
            (input.yaw_rate / YAW_RATE_SCALE).clamp(-1.0, 1.0) as f32,
        ]);
        at += 3;
    }
    if spec.track_range {
        for slot in 0..spec.max_tracks {
            out[at + slot] = order.get(slot).map_or(1.0, |t| {
                (t.distance / spec.range_scale).clamp(0.0, 1.0) as f32
            });
        }
    }
}
