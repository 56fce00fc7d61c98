//! Encounter waypoints: a new episode's waypoint drawn so that the agent's way there
//! crosses an area-mate's way to its own waypoint at the moment both get there
//! (`TrainingSpec::encounters`). Not the paper's — its agents meet by chance — but the
//! COLREG duties can only be learned where vessels meet, and two agents with random
//! waypoints in a 500 m area seldom do. Both vessels are learning agents (self-play); the
//! crossing angle follows from where they are, so head-on, crossing and fine-angle
//! meetings all occur.

use glam::DVec2;

/// Where a vessel at `here`, `lag` m behind (the way it loses turning and speeding up, see
/// [`lag_distance`]), meets a mate at `mate` heading along the unit vector `course`, both
/// then at one speed: the point m = mate + s·course with |m − here| = s − lag (so both
/// reach it together), with `min_run` ≤ s − lag and s ≤ `max_run`. `None` when no such
/// point lies ahead of the mate or s is out of bounds.
///
/// Squaring |e + s·course| = s − L, e = mate − here: s = (|e|² − L²)/(−2(course·e + L)),
/// a meeting ahead when course·e + L < 0 and s ≥ L.
pub fn meeting_point(
    here: DVec2,
    mate: DVec2,
    course: DVec2,
    lag: f64,
    min_run: f64,
    max_run: f64,
) -> Option<DVec2> {
    let e = mate - here;
    let along = course.dot(e) + lag;
    if along >= -1e-9 {
        return None;
    }
    let s = (e.length_squared() - lag * lag) / (-2.0 * along);
    (s - lag >= min_run && s <= max_run).then(|| mate + course * s)
}

/// Acceleration of the training vessel from rest toward top speed, m/s²: the motorboat
/// at full thrust gains 20 m/s in 10 s on calm water (measured here).
pub const ACCELERATION: f64 = 2.0;

/// Turning rate of the training vessel under way at full steering, rad/s: the motorboat
/// turns at about 2 rad/s at 10-20 m/s, taken at half that for the speed it loses.
pub const TURN_RATE: f64 = 1.0;

/// The way, m, a vessel at `speed` m/s that must first turn through `turn` rad loses on a
/// mate at `mate_speed`: the turn at [`TURN_RATE`] at the mate's speed, and the speed it
/// lacks gained at [`ACCELERATION`] ((ΔU)²/2a). A rough kinematic estimate: the
/// encounters need a risk of collision (a closest approach inside the benchmark's 60 m),
/// not a collision.
pub fn lag_distance(speed: f64, mate_speed: f64, turn: f64) -> f64 {
    let deficit = (mate_speed - speed).max(0.0);
    mate_speed * turn.abs() / TURN_RATE + deficit * deficit / (2.0 * ACCELERATION)
}

/// Waypoints beyond the meeting point `m` on the line from `here`, nearest the farthest
/// first: the run continues past the meeting by these distances, m, so that the agent's
/// reward still pulls it on through the encounter.
pub const OVERSHOOTS: [f64; 5] = [150.0, 100.0, 60.0, 30.0, 0.0];
