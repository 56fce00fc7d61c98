//! What happened between the own ship and one target, measured from their tracks: the
//! closest point of approach, the passing side, whether the own ship crossed ahead, when
//! it first manoeuvred and by how much.

use serde::{Deserialize, Serialize};

use crate::encounter::{Situation, classify};
use crate::params::ScoreParams;
use crate::track::{Sample, Track, relative_bearing_deg, wrap};

/// The side of the own ship on which a target passes at the closest point of approach.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// On the own ship's port side (relative bearing 180°-360°): port to port when met
    /// head-on.
    Port,
    /// On its starboard side (0°-180°).
    Starboard,
}

/// A vessel's first evident manoeuvre: a course change of
/// [`ScoreParams::manoeuvre_course_deg`] or a speed change of
/// [`ScoreParams::manoeuvre_speed_ratio`] from its initial heading and speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manoeuvre {
    /// When, s.
    pub t: f64,
    /// Range to the other vessel then, m (between centres).
    pub range: f64,
}

/// Everything measured of one own-ship/target pair. Distances are between centres of
/// gravity unless named hull distances; angles in degrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairMetrics {
    /// The target's name.
    pub target: String,
    /// The situation at the start ([`classify`] on the first samples).
    pub situation: Situation,
    /// Whether the two touched.
    pub collision: bool,
    /// Smallest distance between centres, m (the range at the closest point of approach).
    pub min_distance: f64,
    /// Smallest distance between the hulls, m, where the simulator measured it.
    pub min_hull_distance: Option<f64>,
    /// Time of the closest point of approach, s.
    pub t_cpa: f64,
    /// Relative bearing of the target from the own ship at the closest point of approach,
    /// degrees clockwise from the bow.
    pub bearing_at_cpa_deg: f64,
    /// Relative bearing of the own ship from the target then, degrees clockwise from the
    /// target's bow.
    pub aspect_at_cpa_deg: f64,
    /// The side of the own ship the target passed on.
    pub passing: Side,
    /// Whether the own ship crossed the target's line of advance ahead of its bow.
    pub crossed_ahead: bool,
    /// The first evident manoeuvre before the closest point of approach, if any.
    pub manoeuvre: Option<Manoeuvre>,
    /// The target's own first evident manoeuvre before the closest point of approach (the
    /// same thresholds, from its own initial heading and speed), if any: whether a vessel
    /// the own ship stands on for took action, and from how far (Rule 17(a)(ii)).
    pub target_manoeuvre: Option<Manoeuvre>,
    /// Largest alteration to starboard from the initial heading before the closest point
    /// of approach, degrees (≥ 0).
    pub max_starboard_deg: f64,
    /// Largest alteration to port, degrees (≥ 0).
    pub max_port_deg: f64,
    /// Smallest and largest speed before the closest point of approach over the initial
    /// speed.
    pub speed_ratio: [f64; 2],
}

/// The metrics of `own` against `target` (tracks sampled at the same times). `hull_gap`
/// (per sample, m) and `contact` (per sample) come from the simulator where it has them;
/// without `contact`, centres closer than [`ScoreParams::collision_distance`] count as a
/// collision.
pub fn pair_metrics(
    own: &Track,
    target: &Track,
    hull_gap: Option<&[f64]>,
    contact: Option<&[bool]>,
    p: &ScoreParams,
) -> PairMetrics {
    let n = own.samples.len().min(target.samples.len());
    if n == 0 {
        return PairMetrics::empty(&target.name);
    }
    let (a, b) = (&own.samples[..n], &target.samples[..n]);
    let range = |k: usize| a[k].position.distance(b[k].position);
    let k_cpa = (0..n)
        .min_by(|&i, &j| range(i).total_cmp(&range(j)))
        .unwrap_or(0);
    let min_distance = range(k_cpa);
    let collision = match contact {
        Some(c) => c.iter().any(|&x| x),
        None => min_distance <= p.collision_distance,
    };
    let bearing = relative_bearing_deg(a[k_cpa].position, a[k_cpa].heading, b[k_cpa].position);
    let aspect = relative_bearing_deg(b[k_cpa].position, b[k_cpa].heading, a[k_cpa].position);
    let changes = alterations(&a[..=k_cpa]);
    PairMetrics {
        target: target.name.clone(),
        situation: classify(&a[0], &b[0], p),
        collision,
        min_distance,
        min_hull_distance: hull_gap.and_then(|g| g.iter().copied().reduce(f64::min)),
        t_cpa: a[k_cpa].t,
        bearing_at_cpa_deg: bearing,
        aspect_at_cpa_deg: aspect,
        passing: if bearing >= 180.0 {
            Side::Port
        } else {
            Side::Starboard
        },
        crossed_ahead: crossed_ahead(a, b),
        manoeuvre: first_manoeuvre(&a[..=k_cpa], b, p),
        target_manoeuvre: first_manoeuvre(&b[..=k_cpa], a, p),
        max_starboard_deg: changes.starboard,
        max_port_deg: changes.port,
        speed_ratio: changes.speed_ratio,
    }
}

impl PairMetrics {
    /// The metrics of a pair with no samples: nothing happened.
    pub fn empty(target: &str) -> Self {
        Self {
            target: target.to_owned(),
            situation: Situation::Safe,
            collision: false,
            min_distance: f64::INFINITY,
            min_hull_distance: None,
            t_cpa: 0.0,
            bearing_at_cpa_deg: 0.0,
            aspect_at_cpa_deg: 0.0,
            passing: Side::Port,
            crossed_ahead: false,
            manoeuvre: None,
            target_manoeuvre: None,
            max_starboard_deg: 0.0,
            max_port_deg: 0.0,
            speed_ratio: [1.0, 1.0],
        }
    }
}

/// The largest course alterations and speed ratios of `own` from its first sample.
struct Alterations {
    starboard: f64,
    port: f64,
    speed_ratio: [f64; 2],
}

fn alterations(own: &[Sample]) -> Alterations {
    let Some(first) = own.first() else {
        return Alterations {
            starboard: 0.0,
            port: 0.0,
            speed_ratio: [1.0, 1.0],
        };
    };
    let v0 = first.speed().max(1e-6);
    let mut out = Alterations {
        starboard: 0.0,
        port: 0.0,
        speed_ratio: [f64::INFINITY, 0.0],
    };
    for s in own {
        // Counterclockwise is to port.
        let turn = wrap(s.heading - first.heading).to_degrees();
        out.port = out.port.max(turn);
        out.starboard = out.starboard.max(-turn);
        let r = s.speed() / v0;
        out.speed_ratio = [out.speed_ratio[0].min(r), out.speed_ratio[1].max(r)];
    }
    out
}

/// The first sample of `own` whose heading or speed has changed evidently from the first,
/// with the range to `other` then (the two sampled at the same times).
fn first_manoeuvre(own: &[Sample], other: &[Sample], p: &ScoreParams) -> Option<Manoeuvre> {
    let first = own.first()?;
    let v0 = first.speed().max(1e-6);
    own.iter().zip(other).find_map(|(s, t)| {
        let turn = wrap(s.heading - first.heading).to_degrees().abs();
        let dv = (s.speed() / v0 - 1.0).abs();
        (turn >= p.manoeuvre_course_deg || dv >= p.manoeuvre_speed_ratio).then(|| Manoeuvre {
            t: s.t,
            range: s.position.distance(t.position),
        })
    })
}

/// Whether `own` crossed `target`'s line of advance (the line through it along its
/// heading) ahead of its bow, the first time it crossed it at all.
fn crossed_ahead(own: &[Sample], target: &[Sample]) -> bool {
    let side = |o: &Sample, t: &Sample| t.forward().perp_dot(o.position - t.position);
    own.windows(2).zip(target.windows(2)).find_map(|(o, t)| {
        let (before, after) = (side(&o[0], &t[0]), side(&o[1], &t[1]));
        (before != 0.0 && before.signum() != after.signum())
            .then(|| t[1].forward().dot(o[1].position - t[1].position) > 0.0)
    }) == Some(true)
}
