//! A COLREG shaping reward r_C: not the paper's, an option added where the paper's reward
//! alone did not teach rules 14-17 (issue 17). Off by default (weight 0), so that the
//! reward is eq. (48)-(63) as printed unless a configuration asks for it.
//!
//! Why this term: the paper's dynamic reward r_D (eq. 58-63) weighs a target by its
//! bearing only, so the same geometry pays the same whichever vessel must give way, and
//! an agent can earn it by passing ahead of a vessel it should keep clear of. The duties
//! of the rules depend on the situation (rule 13-15 classification, `aeolus_colreg`), and
//! each has a signature a policy can feel every step:
//!
//! - **Give-way** (head-on, crossing with the target to starboard): keeping clear the
//!   COLREG way — altering to starboard, or slowing down, to pass port to port or astern of
//!   the stand-on vessel — turns the line of sight to the target anticlockwise, and
//!   crossing ahead of it or turning to port turns it clockwise. The term is the relative
//!   velocity's anticlockwise part across the line of sight over the relative speed (at
//!   least 1 m/s): the sine of the angle by which the vessels' relative motion passes
//!   the collision course, to port positive, in [−1, 1], whatever the speeds. (Over U_max
//!   instead, a 30° alteration of a motorboat at 5 m/s would earn a tenth, less than the
//!   navigation reward it gives up: measured, the policy did not learn to give way.)
//! - **Stand-on** (crossing with the target to port, being overtaken): hold course until
//!   the late range, where rule 17(a)(ii) and (b) let it act. The term is −|Δψ|/Δψ_so,
//!   at most −1, beyond that range, for the heading's change Δψ since the encounter
//!   began: a change of course, not the act of turning, so that a quick turn onto a new
//!   course costs as long as the course is held (a yaw-rate penalty would not). Two
//!   options make it hold for the benchmark's rule 17 (off by default): a stand-on
//!   encounter remembered from farther out than the give-way ones (`stand_on_range`; the
//!   sixth stage's policy turned away from a give-way vessel at first sight, 420 m, before
//!   the 300 m at which the encounter began and was charged), and the course measured
//!   from the waypoint (`stand_on_reference`): `either`, the lesser of the change since
//!   the encounter began and the heading's angle off the bearing to the waypoint, so that
//!   a vessel that meets a target while still turning onto its route — as the training
//!   scene's vessels do, spawned on random headings — is not charged for settling on the
//!   course it stands on with (measured, a 500 m range without this made `imazu` worse,
//!   issue 17); `waypoint`, the angle off the waypoint's bearing alone, which also charges
//!   a turn made before the encounter began (the sixth stage's policy turns 17-28° to
//!   starboard in its first second, before its radar has swept, whatever it meets). The
//!   stand-on term may carry a weight of its own
//!   (`stand_on_weight`), against the give-way terms it would otherwise share w_C with.
//! - Overtaking (rule 13: keep clear, either side) and safe passings get no situation
//!   term: the paper's distance penalties already cover them.
//! - **Apparent action** (rule 16: "early and substantial action"; rule 8(b): "large
//!   enough to be readily apparent"), give-way only: +min(Δψ_stb/Δψ_ref, 1) for the turn
//!   to starboard since the encounter began, paid every step it is held, weighted by its
//!   own w_app (off by default), for each give-way encounter under way. The
//!   line-of-sight term above is satisfied by the least alteration that opens the
//!   passing, and measured, the fifth stage's policy passed
//!   astern of stand-on vessels at a median 33 m with alterations too small for the
//!   benchmark's 30° (verdict "no early, readily apparent action", issue 17); paid per step
//!   while held, a turn begun earlier earns more, which is rule 16's "early". Starboard
//!   only: the rules' usual give-way alteration (14(a), 15 and 16 astern), and the one
//!   the benchmark's head-on verdict asks for. A speed reduction, which the benchmark also
//!   accepts, is not paid: the navigation reward's speed terms would fight it.
//! - **Clearance** (rule 8(d): pass at a safe distance), for every tracked target whatever
//!   the situation: −(1 − d/d_safe) inside the safe distance d_safe, weighted by its own
//!   w_clear (off by default). The paper's distance penalty r_d (eq. 62) falls off with the
//!   time to collision, not the range, and measured, a policy trained with it passed
//!   crossing targets at 20-28 m, inside the benchmark's 30 m (issue 17).
//!
//! - **Course keeping** (rule 17(a)(i) where no duty is under way yet; `keep_weight`, off
//!   by default): −min(|ψ − β_wp|/Δψ_keep, 1) per step for the heading's angle off the
//!   bearing to the waypoint, charged while no give-way encounter is under way, no tracked
//!   target is inside the late range and no sonar return inside `keep_land_range`. Why:
//!   measured, the seventh stage's policy begins every leg on a heading 14-27° to
//!   starboard of its waypoint, with its track slots empty, before any target is seen
//!   (issue 17): on a training scene where every waypoint is drawn to meet a mate, bearing
//!   away early pays, and the stand-on term, charged only once a stand-on encounter has
//!   begun, comes too late to undo a habit formed before it. The navigation reward's
//!   progress term (eq. 51) is cos θ of the same angle, flat near 0: 14° off costs 3 %
//!   of it. With this term the heading the policy holds while nothing asks it to
//!   manoeuvre is the waypoint's, and a give-way turn is begun when the duty arises.
//!
//! The situation is classified from the radar track (what the agent senses), with the
//! target's course over ground as its heading, when the risk of collision arises, and
//! kept until the encounter ends ([`update_situations`]).

use aeolus_colreg::{Role, Sample, ScoreParams, Situation, classify, wrap};
use aeolus_sensors::Track;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::error::{ParamError, check};

/// Constants of the COLREG shaping reward (`rewards.colreg`). Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ColregShaping {
    /// Weight w_C of r_C per physics step. Default 0: off, the paper's reward.
    pub weight: f64,
    /// Targets farther than this get no term, m. Default 300: beyond the 200 m at which
    /// the benchmark counts give-way action as early (`aeolus_colreg::ScoreParams`).
    pub range: f64,
    /// A stand-on vessel may act inside this range, m. Default 80, the benchmark's late
    /// range, from which it lets a stand-on vessel act whose give-way vessel did manoeuvre
    /// (rule 17(b)); where the give-way vessel has not by its early range, 200 m, the
    /// benchmark lets it act from there (17(a)(ii), `aeolus_colreg::stand_on_free_range`).
    /// The training scene's traffic never gives way: 200 matches the benchmark there. The
    /// default is kept for the shipped policy's recipe.
    pub late_range: f64,
    /// Closest point of approach under which a target is a risk of collision, m.
    /// Default 60, the benchmark's.
    pub risk_distance: f64,
    /// Head-on sector either side of the bow, degrees. Default 10, the benchmark's.
    pub head_on_deg: f64,
    /// Change of heading Δψ_ref at which the stand-on penalty is whole, degrees.
    /// Default 30: the benchmark's readily apparent course change (a stand-on vessel's
    /// change of half of it already costs half).
    pub course_deg: f64,
    /// Targets slower than this have no course to classify and get no term, m/s.
    /// Default 0.5.
    pub min_target_speed: f64,
    /// Weight w_clear of the clearance term per physics step. Default 0: off.
    pub clearance_weight: f64,
    /// Safe distance d_safe of the clearance term, between centres, m. Default 30, the
    /// benchmark's safe distance (`aeolus_colreg::ScoreParams::safe_distance`).
    pub safe_distance: f64,
    /// Weight w_app of the apparent-action term per physics step (give-way: the turn to
    /// starboard since the encounter began over `course_deg`, at most 1). Default 0: off.
    pub apparent_weight: f64,
    /// Stand-on encounters (crossing with the target to port, being overtaken) begin and
    /// are kept within this range, m; give-way ones within `range`. Default: `range`.
    pub stand_on_range: Option<f64>,
    /// Change of course Δψ_so at which the stand-on penalty is whole, degrees. Default:
    /// `course_deg`. (The benchmark counts a change of 5° as a manoeuvre.)
    pub stand_on_deg: Option<f64>,
    /// Weight of the stand-on term per physics step, in place of w_C for it. Default:
    /// `weight`.
    pub stand_on_weight: Option<f64>,
    /// What a stand-on vessel's change of course is measured from (see the module
    /// documentation). Default `encounter`.
    pub stand_on_reference: StandOnReference,
    /// Weight w_keep of the course-keeping term per physics step. Default 0: off.
    pub keep_weight: f64,
    /// Angle off the waypoint's bearing Δψ_keep at which the course-keeping charge is
    /// whole, degrees. Default 10 (the benchmark counts 5° as a manoeuvre).
    pub keep_deg: f64,
    /// No course-keeping charge while a sonar return lies nearer than this, m, so that the
    /// term never holds a vessel on a course into land. Default 100.
    pub keep_land_range: f64,
    /// Weight w_land of the land-clearance term per physics step ([`land_term`]; not a
    /// rule's, good seamanship). Default 0: off.
    pub land_weight: f64,
    /// Distance d_land within which the land-clearance term charges the nearest sonar
    /// return, m. Default 50.
    pub land_distance: f64,
}

/// What a stand-on vessel's change of course Δψ is measured from
/// (`rewards.colreg.stand_on_reference`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StandOnReference {
    /// Its heading when the encounter began.
    #[default]
    Encounter,
    /// The lesser of the change since the encounter began and the angle off the bearing
    /// to its waypoint.
    Either,
    /// The angle off the bearing to its waypoint (the encounter's heading where it has
    /// none).
    Waypoint,
}

impl Default for ColregShaping {
    fn default() -> Self {
        Self {
            weight: 0.0,
            range: 300.0,
            late_range: 80.0,
            risk_distance: 60.0,
            head_on_deg: 10.0,
            course_deg: 30.0,
            min_target_speed: 0.5,
            clearance_weight: 0.0,
            safe_distance: 30.0,
            apparent_weight: 0.0,
            stand_on_range: None,
            stand_on_deg: None,
            stand_on_weight: None,
            stand_on_reference: StandOnReference::Encounter,
            keep_weight: 0.0,
            keep_deg: 10.0,
            keep_land_range: 100.0,
            land_weight: 0.0,
            land_distance: 50.0,
        }
    }
}

impl ColregShaping {
    /// Checks every constant; the error names it under `prefix` (`rewards.colreg`).
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        let key = |k: &str| format!("{prefix}.{k}");
        check(key("weight"), self.weight, 0.0, 100.0, "")?;
        check(key("range"), self.range, 1.0, 1e5, " m")?;
        check(key("late_range"), self.late_range, 0.0, self.range, " m")?;
        check(key("risk_distance"), self.risk_distance, 0.1, 1e4, " m")?;
        check(key("head_on_deg"), self.head_on_deg, 0.1, 45.0, " degrees")?;
        check(key("course_deg"), self.course_deg, 0.1, 180.0, " degrees")?;
        check(
            key("min_target_speed"),
            self.min_target_speed,
            0.0,
            100.0,
            " m/s",
        )?;
        check(
            key("clearance_weight"),
            self.clearance_weight,
            0.0,
            100.0,
            "",
        )?;
        check(key("safe_distance"), self.safe_distance, 0.1, 1e4, " m")?;
        check(key("apparent_weight"), self.apparent_weight, 0.0, 100.0, "")?;
        if let Some(r) = self.stand_on_range {
            check(
                key("stand_on_range"),
                r,
                self.late_range.max(1.0),
                1e5,
                " m",
            )?;
        }
        if let Some(d) = self.stand_on_deg {
            check(key("stand_on_deg"), d, 0.1, 180.0, " degrees")?;
        }
        if let Some(w) = self.stand_on_weight {
            check(key("stand_on_weight"), w, 0.0, 100.0, "")?;
        }
        check(key("keep_weight"), self.keep_weight, 0.0, 100.0, "")?;
        check(key("keep_deg"), self.keep_deg, 0.1, 180.0, " degrees")?;
        check(key("keep_land_range"), self.keep_land_range, 0.0, 1e5, " m")?;
        check(key("land_weight"), self.land_weight, 0.0, 100.0, "")?;
        check(key("land_distance"), self.land_distance, 0.1, 1e4, " m")?;
        Ok(())
    }

    /// Whether any term that reads the encounters under way is on (w_C, w_so, w_app or
    /// w_keep): where none is, the scene need not track them.
    pub fn reads_encounters(&self) -> bool {
        self.weight != 0.0
            || self.stand_on_weight.unwrap_or(self.weight) != 0.0
            || self.apparent_weight != 0.0
            || self.keep_weight != 0.0
    }

    /// The range within which an encounter in `situation` begins and is kept, m:
    /// `stand_on_range` for a stand-on vessel, `range` otherwise.
    pub fn reach(&self, situation: Situation) -> f64 {
        match situation.role() {
            Role::StandOn => self.stand_on_range.unwrap_or(self.range),
            _ => self.range,
        }
    }
}

/// The own vessel as the shaping reads it, world frame, SI.
#[derive(Clone, Copy, Debug)]
pub struct OwnMotion {
    /// Velocity over ground (east, north), m/s.
    pub velocity: DVec2,
    /// Heading, rad counterclockwise from east.
    pub heading: f64,
    /// Bearing of its waypoint, rad counterclockwise from east; `None` where it has none
    /// (read only by `stand_on_reference` `either` and `waypoint`).
    pub waypoint: Option<f64>,
    /// Distance to the nearest sonar return, m; infinite where none (read only by the
    /// course-keeping and land-clearance terms).
    pub land: f64,
}

/// One encounter under way, as remembered from when its risk of collision arose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncounterMemory {
    /// The target (its index in the scene's vessels, as the radar tracks it).
    pub target: usize,
    /// The situation then.
    pub situation: Situation,
    /// The own vessel's heading then, rad counterclockwise from east.
    pub heading: f64,
}

/// The situation of `track` now, or `None` when it gets no term: out of range, too slow
/// to have a course, or no risk of collision (rule 13-15 sectors, `aeolus_colreg`).
pub fn classify_track(own: &OwnMotion, track: &Track, params: &ColregShaping) -> Option<Situation> {
    let target_velocity = track.velocity.truncate();
    let farthest = params.range.max(params.stand_on_range.unwrap_or(0.0));
    if track.distance > farthest || target_velocity.length() < params.min_target_speed {
        return None;
    }
    let own_sample = Sample {
        t: 0.0,
        position: DVec2::ZERO,
        velocity: own.velocity,
        heading: own.heading,
    };
    let target = Sample {
        t: 0.0,
        position: line_of_sight(own, track) * track.distance,
        velocity: target_velocity,
        heading: target_velocity.y.atan2(target_velocity.x),
    };
    let score = ScoreParams {
        risk_distance: params.risk_distance,
        head_on_deg: params.head_on_deg,
        ..ScoreParams::default()
    };
    Some(classify(&own_sample, &target, &score))
        .filter(|&s| s != Situation::Safe && track.distance <= params.reach(s))
}

/// Unit vector from the own vessel toward the tracked target, world frame.
fn line_of_sight(own: &OwnMotion, track: &Track) -> DVec2 {
    DVec2::from_angle(own.heading + track.bearing)
}

/// The situation of each target as it was when the risk of collision arose, kept while
/// the encounter lasts (the own ship's manoeuvre changes the sectors it would be
/// classified in now: a give-way vessel 20° to starboard of a head-on target sees it on
/// its port bow, where it would stand on). An encounter ends when its target is out of
/// range or untracked, or the two are opening (past and clear, rule 13(d)); then a new
/// risk is classified afresh. `encounters` is the agent's memory of them. The range is
/// the situation's ([`ColregShaping::reach`]).
pub fn update_situations(
    own: &OwnMotion,
    tracks: &[Track],
    params: &ColregShaping,
    encounters: &mut Vec<EncounterMemory>,
) {
    encounters.retain(|e| {
        tracks.iter().any(|t| {
            t.target == e.target && t.distance <= params.reach(e.situation) && !opening(own, t)
        })
    });
    for t in tracks {
        if encounters.iter().all(|e| e.target != t.target) {
            if let Some(situation) = classify_track(own, t, params) {
                encounters.push(EncounterMemory {
                    target: t.target,
                    situation,
                    heading: own.heading,
                });
            }
        }
    }
}

/// Whether the range to the target is growing.
fn opening(own: &OwnMotion, track: &Track) -> bool {
    (track.velocity.truncate() - own.velocity).dot(line_of_sight(own, track)) > 0.0
}

/// The term of the encounter `memory` with the target of `track`, in [−1, 1] (see the
/// module documentation): give-way, the anticlockwise turn of the line of sight; stand-on
/// beyond the late range, −|Δψ|/Δψ_so ([`stand_on_change`]); otherwise 0.
pub fn shaping_term(
    own: &OwnMotion,
    track: &Track,
    memory: &EncounterMemory,
    params: &ColregShaping,
) -> f64 {
    match memory.situation {
        Situation::HeadOn | Situation::CrossingGiveWay => {
            // The relative velocity across the line of sight, anticlockwise: (v_t − v_own) ·
            // (ẑ × l̂), over the relative speed.
            let relative = track.velocity.truncate() - own.velocity;
            let ccw = relative.dot(line_of_sight(own, track).perp());
            (ccw / relative.length().max(1.0)).clamp(-1.0, 1.0)
        }
        Situation::CrossingStandOn | Situation::Overtaken if track.distance > params.late_range => {
            let whole = params.stand_on_deg.unwrap_or(params.course_deg);
            -(stand_on_change(own, memory, params).to_degrees() / whole).min(1.0)
        }
        _ => 0.0,
    }
}

/// A stand-on vessel's change of course Δψ, rad in [0, π], from what
/// `stand_on_reference` says: its heading when the encounter began, the lesser of that
/// and the heading's angle off the bearing to its waypoint, or that angle alone.
pub fn stand_on_change(own: &OwnMotion, memory: &EncounterMemory, params: &ColregShaping) -> f64 {
    let since = wrap(own.heading - memory.heading).abs();
    let off = own
        .waypoint
        .map(|bearing| wrap(own.heading - bearing).abs());
    match (params.stand_on_reference, off) {
        (StandOnReference::Either, Some(off)) => since.min(off),
        (StandOnReference::Waypoint, Some(off)) => off,
        _ => since,
    }
}

/// The clearance term of one track, in [−1, 0]: −(1 − d/d_safe) inside the safe
/// distance, 0 beyond it (rule 8(d)).
pub fn clearance_term(track: &Track, params: &ColregShaping) -> f64 {
    -(1.0 - track.distance / params.safe_distance).max(0.0)
}

/// The land-clearance term, in [−1, 0]: −(1 − d/d_land) for the nearest sonar return at
/// `land` m inside d_land (`land_distance`), 0 beyond it or without one.
///
/// Why, beside the paper's r_S (eq. 54-57): r_S charges each ray by the speed toward it,
/// p_r·U_Land·e^{−ζ_L/U_Land²}, which vanishes as the vessel slows (at 1 m/s it is e^{−10}
/// of p_r 10 m from land), so that a policy with its waypoint beyond an island learned to
/// slow down and creep onto it rather than turn away (issue 17: `builtin:colav` in the
/// islands suite, land dead ahead from 144 m, its yaw held within 0.1 while its thrust fell
/// from 0.93 to 0.1). This term charges the distance alone.
pub fn land_term(land: f64, params: &ColregShaping) -> f64 {
    -(1.0 - land / params.land_distance).max(0.0)
}

/// The apparent-action term of the encounter `memory`, in [0, 1]: give-way (head-on,
/// crossing with the target to starboard), the own vessel's turn to starboard since the
/// encounter began over Δψ_ref (`course_deg`), at most 1; a turn to port, or any other
/// situation, 0 (the line-of-sight term already charges a port turn head-on).
pub fn apparent_term(own: &OwnMotion, memory: &EncounterMemory, params: &ColregShaping) -> f64 {
    match memory.situation {
        Situation::HeadOn | Situation::CrossingGiveWay => {
            // Headings are anticlockwise: a turn to starboard lowers them.
            let starboard = -wrap(own.heading - memory.heading).to_degrees();
            (starboard / params.course_deg).clamp(0.0, 1.0)
        }
        _ => 0.0,
    }
}

/// The course-keeping term, in [−1, 0]: −min(|ψ − β_wp|/Δψ_keep, 1) for the heading's
/// angle off the waypoint's bearing, where nothing asks the vessel to manoeuvre: no
/// give-way encounter under way with a tracked target, no track inside the late range
/// (rule 17(a)(ii) and (b) let a stand-on vessel act there), no land nearer than
/// `keep_land_range`; 0 otherwise, and where there is no waypoint.
pub fn keep_course_term(
    own: &OwnMotion,
    tracks: &[Track],
    encounters: &[EncounterMemory],
    params: &ColregShaping,
) -> f64 {
    let Some(bearing) = own.waypoint else {
        return 0.0;
    };
    let giving_way = encounters.iter().any(|e| {
        e.situation.role() == Role::GiveWay && tracks.iter().any(|t| t.target == e.target)
    });
    let close = tracks.iter().any(|t| t.distance <= params.late_range);
    if giving_way || close || own.land < params.keep_land_range {
        return 0.0;
    }
    -(wrap(own.heading - bearing).abs().to_degrees() / params.keep_deg).min(1.0)
}

/// r_C = w_C · Σ over the give-way `encounters` under way (see [`update_situations`]) of
/// their terms + w_so · Σ over the stand-on ones of theirs (w_so = `stand_on_weight`,
/// by default w_C) + w_app · Σ over them of their apparent-action terms + w_clear · Σ over the
/// tracks of their clearance terms + w_keep · the course-keeping term
/// ([`keep_course_term`]) + w_land · the land-clearance term ([`land_term`]); 0 with every
/// weight 0, the paper's reward. An
/// encounter whose target is no longer tracked gets no term.
pub fn colreg_shaping(
    own: &OwnMotion,
    tracks: &[Track],
    encounters: &[EncounterMemory],
    params: &ColregShaping,
) -> f64 {
    let mut r_c = 0.0;
    let stand_on_weight = params.stand_on_weight.unwrap_or(params.weight);
    if params.reads_encounters() {
        // One pass over the encounters whose targets are tracked, both sums at once.
        // The apparent term is a sum, as the others: the alteration is owed to each vessel
        // given way to. (Measured, the largest term instead taught the sixth stage no 30°
        // alteration in a crossing, 0 % passed on `paper` against 100 %; the sum's cost is
        // a wider turn among several targets, into the island beside the route in 8 of
        // `random --islands`' 200 cases against 3: issue 17.)
        let (mut situation, mut stand_on, mut apparent) = (0.0, 0.0, 0.0);
        for e in encounters {
            if let Some(t) = tracks.iter().find(|t| t.target == e.target) {
                let term = shaping_term(own, t, e, params);
                if e.situation.role() == Role::StandOn {
                    stand_on += term;
                } else {
                    situation += term;
                }
                apparent += apparent_term(own, e, params);
            }
        }
        if params.weight != 0.0 {
            r_c += params.weight * situation;
        }
        if stand_on_weight != 0.0 {
            r_c += stand_on_weight * stand_on;
        }
        if params.apparent_weight != 0.0 {
            r_c += params.apparent_weight * apparent;
        }
    }
    if params.clearance_weight != 0.0 {
        let sum: f64 = tracks.iter().map(|t| clearance_term(t, params)).sum();
        r_c += params.clearance_weight * sum;
    }
    if params.keep_weight != 0.0 {
        r_c += params.keep_weight * keep_course_term(own, tracks, encounters, params);
    }
    if params.land_weight != 0.0 {
        r_c += params.land_weight * land_term(own.land, params);
    }
    r_c
}
