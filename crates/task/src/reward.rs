//! The rewards of section 3.E, eq. (48)-(63), as pure functions with named terms.
//!
//! Angles inside the reward formulas are in degrees, as the paper writes them, and a
//! target's bearing enters the COLREG factors in the paper's sense — positive to
//! **starboard** (Unity's signed angle about its up axis) — while the sensors report
//! bearings counterclockwise (positive to port): [`starboard_deg`] converts. Distances are
//! in metres and speeds in m/s.
//!
//! Several printed equations are garbled; each function states what is printed and what is
//! implemented.

use aeolus_sensors::{SonarReturn, Track};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};
use crate::shaping::{ColregShaping, EncounterMemory, OwnMotion, colreg_shaping};

/// The reward constants of Table 1. Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RewardParams {
    /// Reward scaling term r_r. Default 0.1.
    pub reward_scale: f64,
    /// Penalty scaling term p_r. Default 0.05.
    pub penalty_scale: f64,
    /// Safety collision time t_c,s, s. Default 20.
    pub safety_time: f64,
    /// Reward every step in collision, r_Col (eq. 48). Default −0.25.
    pub collision: f64,
    /// Reward at the end of an episode ended in collision, r_Col,τ (eq. 49). Default −3.
    pub collision_terminal: f64,
    /// Reward for reaching the waypoint, r_WP (eq. 49). Default 3.
    pub waypoint: f64,
    /// Speed margin U_up below U_max where the velocity factor falls, m/s (eq. 52).
    /// Default: U_max/5.
    pub speed_margin: Option<f64>,
    /// The COLREG shaping reward r_C (not the paper's; see [`crate::shaping`]). Default:
    /// off (weight 0).
    pub colreg: ColregShaping,
}

impl Default for RewardParams {
    fn default() -> Self {
        Self {
            reward_scale: 0.1,
            penalty_scale: 0.05,
            safety_time: 20.0,
            collision: -0.25,
            collision_terminal: -3.0,
            waypoint: 3.0,
            speed_margin: None,
            colreg: ColregShaping::default(),
        }
    }
}

impl RewardParams {
    /// Checks every constant against its bounds; the error names it under `prefix`
    /// (`rewards`). Rewards carry their sign: penalties are ≤ 0, bonuses ≥ 0.
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        let key = |k: &str| format!("{prefix}.{k}");
        check(key("reward_scale"), self.reward_scale, 0.0, 100.0, "")?;
        check(key("penalty_scale"), self.penalty_scale, 0.0, 100.0, "")?;
        check(key("safety_time"), self.safety_time, 0.01, 1e4, " s")?;
        check(key("collision"), self.collision, -100.0, 0.0, "")?;
        check(
            key("collision_terminal"),
            self.collision_terminal,
            -1e4,
            0.0,
            "",
        )?;
        check(key("waypoint"), self.waypoint, 0.0, 1e4, "")?;
        if let Some(margin) = self.speed_margin {
            check(key("speed_margin"), margin, 1e-3, 100.0, " m/s")?;
        }
        self.colreg.validate(&key("colreg"))
    }
}

/// Everything the per-step reward reads, world frame, SI.
#[derive(Clone, Copy, Debug)]
pub struct RewardInput<'a> {
    /// Vessel velocity U (horizontal), m/s.
    pub velocity: DVec2,
    /// Unit axial-forward vector x_fwd (horizontal).
    pub forward: DVec2,
    /// Unit vector from the vessel to its waypoint x_wp.
    pub to_waypoint: DVec2,
    /// o_Col: in contact with terrain or another vessel.
    pub collision: bool,
    /// The sonar returns (o_S).
    pub sonar: &'a [SonarReturn],
    /// Sonar range D_Sonar, m.
    pub sonar_range: f64,
    /// The radar tracks (o_D).
    pub tracks: &'a [Track],
    /// U_max, m/s.
    pub max_speed: f64,
    /// T_max of eq. (32), steps.
    pub max_steps: f64,
    /// The encounters under way (read by the COLREG shaping only; see
    /// [`crate::shaping::update_situations`]).
    pub encounters: &'a [EncounterMemory],
}

/// Every term of one step's reward, by name (eq. 48-63).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RewardTerms {
    /// Navigational reward r_N (eq. 51).
    pub r_n: f64,
    /// Static collision-avoidance reward r_S (eq. 57), ≤ 0.
    pub r_s: f64,
    /// Dynamic collision-avoidance reward r_D (eq. 58).
    pub r_d: f64,
    /// Time penalty r_X = −1/T_max.
    pub r_x: f64,
    /// COLREG shaping reward r_C ([`crate::shaping`]; 0 unless enabled).
    pub r_c: f64,
    /// r_Total = r_N + r_S + r_D + r_X (eq. 50), + r_C when the shaping is enabled.
    pub r_total: f64,
    /// The collision reward applied this step (r_Col when o_Col = 1, else 0).
    pub r_col: f64,
    /// The step's reward R_t (eq. 48): r_Total, or r_Col in collision.
    pub reward: f64,
    /// Weighting factor Ω ∈ [0, 1] (eq. 53).
    pub omega: f64,
    /// Velocity factor U_f (eq. 52).
    pub u_f: f64,
    /// Û·Ĥ of eq. (51) after the sign rule of Fig. 10, m/s.
    pub progress: f64,
    /// Mean H_Land over the sonar rays that hit (0 without hits) (eq. 56).
    pub h_land: f64,
    /// H_C of the nearest track (0 without tracks) (eq. 61).
    pub h_c: f64,
    /// Σ H_C·r_d over the tracks, the distance penalties (eq. 59, 62).
    pub distance_penalty: f64,
    /// Σ r_o over the tracks, the orbital rewards (eq. 63).
    pub orbital_reward: f64,
}

impl RewardTerms {
    /// Names of the terms, in the order of [`RewardTerms::values`].
    pub const NAMES: [&'static str; 15] = [
        "r_n",
        "r_s",
        "r_d",
        "r_x",
        "r_c",
        "r_total",
        "r_col",
        "reward",
        "omega",
        "u_f",
        "progress",
        "h_land",
        "h_c",
        "distance_penalty",
        "orbital_reward",
    ];

    /// Every term, in the order of [`RewardTerms::NAMES`].
    pub fn values(&self) -> [f64; 15] {
        [
            self.r_n,
            self.r_s,
            self.r_d,
            self.r_x,
            self.r_c,
            self.r_total,
            self.r_col,
            self.reward,
            self.omega,
            self.u_f,
            self.progress,
            self.h_land,
            self.h_c,
            self.distance_penalty,
            self.orbital_reward,
        ]
    }
}

/// Term by term, for sums over physics steps and episodes.
impl std::ops::AddAssign for RewardTerms {
    fn add_assign(&mut self, b: Self) {
        self.r_n += b.r_n;
        self.r_s += b.r_s;
        self.r_d += b.r_d;
        self.r_x += b.r_x;
        self.r_c += b.r_c;
        self.r_total += b.r_total;
        self.r_col += b.r_col;
        self.reward += b.reward;
        self.omega += b.omega;
        self.u_f += b.u_f;
        self.progress += b.progress;
        self.h_land += b.h_land;
        self.h_c += b.h_c;
        self.distance_penalty += b.distance_penalty;
        self.orbital_reward += b.orbital_reward;
    }
}

/// Eq. (60): σ_(S1,S2,S3)(x) = S1/(1 + e^{−S2·(x + S3)}).
pub fn sigmoid(s1: f64, s2: f64, s3: f64, x: f64) -> f64 {
    s1 / (1.0 + (-s2 * (x + s3)).exp())
}

/// A bearing counterclockwise from the bow (rad, positive to port) as the paper's angle in
/// degrees, positive to starboard, in (−180, 180].
pub fn starboard_deg(bearing: f64) -> f64 {
    let d = -bearing.to_degrees();
    let w = (d + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 { 180.0 } else { w }
}

/// `x` clamped to [10⁻³, 10³], the paper's [·]_{10⁻³}^{10³}.
fn clamp_speed(x: f64) -> f64 {
    x.clamp(1e-3, 1e3)
}

/// Eq. (52), the velocity factor U_f.
///
/// Printed: U_f = 0.2/(1 + e^{(0 − (U_max − U_up))}), which does not depend on the vessel's
/// speed at all. Implemented: U_f = 0.2/(1 + e^{(|U| − (U_max − U_up))}), the reading the
/// text describes — 0.2 at low speed, 0.1 at |U| = U_max − U_up, falling to zero beyond, to
/// discourage speeds near U_max.
pub fn velocity_factor(speed: f64, max_speed: f64, margin: f64) -> f64 {
    0.2 / (1.0 + (speed - (max_speed - margin)).exp())
}

/// Time to collision with a tracked target, t_c = d/(|U|_{v_i} + v_i), s: the distance over
/// the closing speed (the vessel's speed toward the target plus the target's incoming
/// speed). Infinite when the two are not closing.
pub fn collision_time(track: &Track, velocity: DVec2, heading: f64) -> f64 {
    let toward = DVec2::from_angle(heading + track.bearing);
    let closing = velocity.dot(toward) + track.incoming;
    if closing > 0.0 {
        track.distance / closing
    } else {
        f64::INFINITY
    }
}

/// Eq. (53): Ω = min over the tracks of 1/(1 + e^{−½(t_c − t_c,s)}); 1 without tracks.
pub fn weighting_factor(tracks: &[Track], velocity: DVec2, heading: f64, safety_time: f64) -> f64 {
    tracks
        .iter()
        .map(|t| {
            let t_c = collision_time(t, velocity, heading);
            1.0 / (1.0 + (-0.5 * (t_c - safety_time)).exp())
        })
        .fold(1.0, f64::min)
}

/// Û·Ĥ of eq. (51) with Fig. 10's rule: Û = U·x_wp, Ĥ = x_fwd·x_wp, and when the vessel
/// both points and moves away from the waypoint (case D, both negative) the product is made
/// negative.
pub fn progress(velocity: DVec2, forward: DVec2, to_waypoint: DVec2) -> f64 {
    let u = velocity.dot(to_waypoint);
    let h = forward.dot(to_waypoint);
    if u < 0.0 && h < 0.0 { -(u * h) } else { u * h }
}

/// Eq. (56), the heading weight of a sonar ray at `theta_deg` from the bow.
///
/// Printed: H_Land = 1 + 2/(1 + e^{½|θ|}) − 1/(1 + e^{(−θ−180)}) + 1/(1 + e^{(180−θ)}),
/// whose third term is −1 at every bearing but astern, which makes H_Land vanish abeam and
/// the weighted average of eq. (57) ill-defined. Implemented: the third term with its sign
/// and its exponent's sign corrected, H_Land = 1 + 2/(1 + e^{½|θ|}) + 1/(1 + e^{(θ+180)}) +
/// 1/(1 + e^{(180−θ)}): 2 dead ahead, 1 abeam, 1.5 dead astern — terrain ahead or astern
/// weighs more than terrain abeam, as the text says.
pub fn land_heading_weight(theta_deg: f64) -> f64 {
    1.0 + 2.0 / (1.0 + (0.5 * theta_deg.abs()).exp())
        + 1.0 / (1.0 + (theta_deg + 180.0).exp())
        + 1.0 / (1.0 + (180.0 - theta_deg).exp())
}

/// Eq. (54)-(55) for one ray that hit, of length ζ_L (m) at `theta_deg` from the bow:
/// U_Land = [|U|·|cos θ|]_{10⁻³}^{10³}, t_Land = ζ_L/U_Land and
/// r_S,ray = p_r·U_Land·e^{−t_Land/U_Land}. As printed.
pub fn land_ray_penalty(length: f64, theta_deg: f64, speed: f64, penalty_scale: f64) -> f64 {
    let u_land = clamp_speed(speed * theta_deg.to_radians().cos().abs());
    let t_land = length / u_land;
    penalty_scale * u_land * (-t_land / u_land).exp()
}

/// Eq. (57): r_S = −Σ H_Land·r_S,ray / Σ H_Land over the rays that hit, 0 without hits.
/// Returns (r_S, mean H_Land over the hits).
pub fn static_reward(
    sonar: &[SonarReturn],
    range: f64,
    speed: f64,
    penalty_scale: f64,
) -> (f64, f64) {
    let (mut weighted, mut weights, mut hits) = (0.0, 0.0, 0usize);
    for r in sonar.iter().filter(|r| r.hit) {
        let theta = starboard_deg(r.bearing);
        let h = land_heading_weight(theta);
        weighted += h * land_ray_penalty(r.fraction * range, theta, speed, penalty_scale);
        weights += h;
        hits += 1;
    }
    if hits == 0 {
        (0.0, 0.0)
    } else {
        (-weighted / weights, weights / hits as f64)
    }
}

/// Eq. (61), the COLREG influence factor H_C at the paper's bearing `x` (degrees, positive
/// to starboard): 1 − σ(1, ¼, −112.5) + σ(7/4, ¼, 5) − σ(¾, ¼, 112.5). As printed: about 2
/// on the starboard side ahead of the beam, 1 astern, ¼ on the port beam.
pub fn colreg_factor(x: f64) -> f64 {
    1.0 - sigmoid(1.0, 0.25, -112.5, x) + sigmoid(1.75, 0.25, 5.0, x)
        - sigmoid(0.75, 0.25, 112.5, x)
}

/// H_C,r_d of eq. (62) at the paper's bearing `x` (degrees): 1 − σ(1, ¼, 112.5) + σ(3, 1, 5)
/// − σ(2, 1, −5). As printed: about 3 within 5° of dead ahead, 1 elsewhere to starboard and
/// astern, near 0 on the port side.
pub fn distance_colreg_factor(x: f64) -> f64 {
    1.0 - sigmoid(1.0, 0.25, 112.5, x) + sigmoid(3.0, 1.0, 5.0, x) - sigmoid(2.0, 1.0, -5.0, x)
}

/// H_C,r_o of eq. (63) at the paper's bearing `x` (degrees): σ(1, ¼, 112.5) − σ(1, ¼, 5).
/// As printed: about 1 on the port side, 0 to starboard.
pub fn orbital_colreg_factor(x: f64) -> f64 {
    sigmoid(1.0, 0.25, 112.5, x) - sigmoid(1.0, 0.25, 5.0, x)
}

/// Eq. (62), the distance penalty r_d of one track, with U_ψ = [|U|·cos θ_v + v_i] clamped.
/// As printed, with d_v in metres.
pub fn distance_penalty(track: &Track, speed: f64, omega: f64, penalty_scale: f64) -> f64 {
    let x = starboard_deg(track.bearing);
    let u_psi = clamp_speed(speed * track.bearing.cos() + track.incoming);
    (1.0 - omega)
        * penalty_scale
        * u_psi
        * (-0.5 * track.distance / (u_psi * distance_colreg_factor(x))).exp()
}

/// Eq. (63), the orbital reward r_o of one track.
///
/// Printed: r_o = r_r·v_o·H_C,r_o·e^{(−0.15·v⃗/v_o)} − 2v_o/(v_o + e^{|0.25·d_v|}), with a
/// vector v⃗ in a scalar exponent. Implemented: r_o = r_r·v·H_C,r_o·e^{−0.15·d_v/v} −
/// 2v/(v + e^{|0.25·d_v|}), the exponent's v⃗ read as the distance d_v (m), so that the
/// reward decays with the time d_v/v the target takes to pass. v is the target's
/// anticlockwise orbital speed, clamped to [10⁻³, 10³] — the text asks for "a positive
/// (clamped) anti-clockwise tangential orbiting velocity", which is −v_o in Fig. 9's
/// clockwise-positive convention (a port-to-port passing is anticlockwise).
pub fn orbital_reward(track: &Track, reward_scale: f64) -> f64 {
    let x = starboard_deg(track.bearing);
    let v = clamp_speed(-track.orbital);
    let d = track.distance;
    reward_scale * v * orbital_colreg_factor(x) * (-0.15 * d / v).exp()
        - 2.0 * v / (v + (0.25 * d).abs().exp())
}

/// Eq. (48)-(59): every term of one step's reward, with the COLREG shaping r_C of
/// [`crate::shaping`] added to r_Total when `params.colreg` enables it.
pub fn step_reward(input: &RewardInput<'_>, params: &RewardParams) -> RewardTerms {
    let speed = input.velocity.length();
    let heading = input.forward.y.atan2(input.forward.x);
    let margin = params.speed_margin.unwrap_or(input.max_speed / 5.0);
    let omega = weighting_factor(input.tracks, input.velocity, heading, params.safety_time);
    let u_f = velocity_factor(speed, input.max_speed, margin);
    let progress = progress(input.velocity, input.forward, input.to_waypoint);
    let r_n = params.reward_scale * u_f * omega * progress;
    let (r_s, h_land) = static_reward(input.sonar, input.sonar_range, speed, params.penalty_scale);
    let (mut distance, mut orbital) = (0.0, 0.0);
    for t in input.tracks {
        let h_c = colreg_factor(starboard_deg(t.bearing));
        distance += h_c * distance_penalty(t, speed, omega, params.penalty_scale);
        orbital += orbital_reward(t, params.reward_scale);
    }
    let r_d = -distance + orbital;
    let h_c = input
        .tracks
        .iter()
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .map_or(0.0, |t| colreg_factor(starboard_deg(t.bearing)));
    let r_x = -1.0 / input.max_steps;
    let own = OwnMotion {
        velocity: input.velocity,
        heading,
        waypoint: (input.to_waypoint != DVec2::ZERO)
            .then(|| input.to_waypoint.y.atan2(input.to_waypoint.x)),
        // Read by the course-keeping and land-clearance terms only: no pass over the rays
        // without them.
        land: if params.colreg.keep_weight != 0.0 || params.colreg.land_weight != 0.0 {
            aeolus_sensors::nearest_hit(input.sonar, input.sonar_range)
        } else {
            f64::INFINITY
        },
    };
    let r_c = colreg_shaping(&own, input.tracks, input.encounters, &params.colreg);
    let r_total = r_n + r_s + r_d + r_x + r_c;
    let (reward, r_col) = if input.collision {
        (params.collision, params.collision)
    } else {
        (r_total, 0.0)
    };
    RewardTerms {
        r_n,
        r_s,
        r_d,
        r_x,
        r_c,
        r_total,
        r_col,
        reward,
        omega,
        u_f,
        progress,
        h_land,
        h_c,
        distance_penalty: distance,
        orbital_reward: orbital,
    }
}
