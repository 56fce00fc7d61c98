//! A seeded generator of encounter suites: cases of one to several targets, each of an
//! encounter type drawn in turn — head-on, crossing give-way and stand-on, overtaking and
//! overtaken — on a course and speed drawn from that type's range and kept only if the
//! sector classification (`aeolus_colreg::classify`) agrees, optionally with an island
//! beside the route.

use aeolus_colreg::{Sample, ScoreParams, Situation, classify};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::suite::{CaseSpec, SuiteSpec, TargetSpec};
use crate::error::SimError;
use crate::terrain::IslandSpec;
use crate::world::{ControllerSpec, PilotModel, WorldModel};

/// What to generate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomSuite {
    /// Cases. Default 200.
    pub cases: usize,
    /// The seed of every draw. Default 0.
    pub seed: u64,
    /// Most targets a case has (each case has 1 to this many). Default 3.
    pub max_targets: usize,
    /// Whether each case gets an island beside the route (the cases are otherwise those
    /// of the same seed without). Default false.
    pub islands: bool,
}

impl Default for RandomSuite {
    fn default() -> Self {
        Self {
            cases: 200,
            seed: 0,
            max_targets: 3,
            islands: false,
        }
    }
}

/// The encounter types drawn, in turn.
const TYPES: [Situation; 5] = [
    Situation::HeadOn,
    Situation::CrossingGiveWay,
    Situation::CrossingStandOn,
    Situation::Overtaking,
    Situation::Overtaken,
];

/// Draws before a type or a case is given up.
const TRIES: usize = 1000;

/// A target course (degrees clockwise from north; the own ship's is 000) and speed ratio
/// to the own ship's, drawn for `kind`.
fn draw(kind: Situation, rng: &mut ChaCha8Rng) -> (f64, f64) {
    match kind {
        Situation::HeadOn => (rng.random_range(175.0..185.0), rng.random_range(0.6..1.4)),
        Situation::CrossingGiveWay => (rng.random_range(190.0..340.0), rng.random_range(0.6..1.4)),
        Situation::CrossingStandOn => (rng.random_range(20.0..170.0), rng.random_range(0.6..1.4)),
        Situation::Overtaking => (rng.random_range(-15.0..15.0), rng.random_range(0.3..0.6)),
        _ => (rng.random_range(-15.0..15.0), rng.random_range(1.5..2.0)),
    }
}

/// The suite.
pub fn random_suite(options: &RandomSuite) -> Result<SuiteSpec, SimError> {
    if !(1..=10_000).contains(&options.cases) {
        return Err(SimError::invalid(
            "n",
            format!("{}: allowed 1 to 10000 cases", options.cases),
        ));
    }
    if !(1..=6).contains(&options.max_targets) {
        return Err(SimError::invalid(
            "max_targets",
            format!("{}: allowed 1 to 6", options.max_targets),
        ));
    }
    let mut suite = SuiteSpec {
        name: "random".into(),
        description: format!(
            "{} seeded random encounters (seed {}), 1 to {} targets{}",
            options.cases,
            options.seed,
            options.max_targets,
            if options.islands {
                ", among islands"
            } else {
                ""
            }
        ),
        vessel: "motorboat".into(),
        own_speed: 5.0,
        target_speed: None,
        meet_after: 60.0,
        start_range: [300.0, 600.0],
        run_on: 300.0,
        sea: Default::default(),
        dt: 0.02,
        cases: Vec::new(),
    };
    let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
    let mut turn = 0;
    for k in 0..options.cases {
        let count = rng.random_range(1..=options.max_targets);
        let mut case = CaseSpec {
            name: format!("random-{k:04}"),
            family: None,
            targets: Vec::new(),
            sea: None,
            islands: Vec::new(),
            // Within TOML's integers.
            seed: u64::from(rng.random::<u32>()),
        };
        for _ in 0..count {
            let kind = TYPES[turn % TYPES.len()];
            turn += 1;
            if let Some(t) = draw_target(&suite, &case, kind, &mut rng) {
                case.targets.push(t);
            }
        }
        if case.targets.is_empty() {
            continue;
        }
        if options.islands {
            // The island from a stream of its own, so that a suite among islands has the
            // same encounters as the one without (`--islands` adds an island to each case
            // and changes nothing else).
            let mut island_rng = ChaCha8Rng::seed_from_u64(options.seed);
            island_rng.set_stream(k as u64 + 1);
            case.islands = place_island(&suite, &case, &mut island_rng);
        }
        suite.cases.push(case);
    }
    Ok(suite)
}

/// A target of `kind` whose start is clear of the case's other vessels, if one is found.
fn draw_target(
    suite: &SuiteSpec,
    case: &CaseSpec,
    kind: Situation,
    rng: &mut ChaCha8Rng,
) -> Option<TargetSpec> {
    let p = ScoreParams::default();
    for _ in 0..TRIES {
        let (course, ratio) = draw(kind, rng);
        let target = TargetSpec {
            course_deg: course.rem_euclid(360.0),
            speed: Some(ratio * suite.own_speed),
            expect: kind,
            controller: ControllerSpec::ConstantVelocity { speed: None },
        };
        let mut trial = case.clone();
        trial.targets.push(target.clone());
        let layout = suite.layout(&trial);
        let (at, heading, speed) = *layout.targets.last()?;
        let own = Sample {
            t: 0.0,
            position: layout.own_start,
            velocity: DVec2::Y * suite.own_speed,
            heading: std::f64::consts::FRAC_PI_2,
        };
        let them = Sample {
            t: 0.0,
            position: at,
            velocity: DVec2::from_angle(heading) * speed,
            heading,
        };
        let clear = std::iter::once(layout.own_start)
            .chain(
                layout.targets[..layout.targets.len() - 1]
                    .iter()
                    .map(|t| t.0),
            )
            .all(|q| q.distance(at) > 50.0);
        if clear && classify(&own, &them, &p) == kind {
            return Some(target);
        }
    }
    None
}

/// An island of 300 m beside the route, 200-320 m to one side of it, where every start
/// and the waypoint are in open water and every target's track keeps clear of land (see
/// [`tracks_clear_of_land`]); none if no place is found in `ISLAND_TRIES` tries.
fn place_island(suite: &SuiteSpec, case: &CaseSpec, rng: &mut ChaCha8Rng) -> Vec<IslandSpec> {
    let layout = suite.layout(case);
    for _ in 0..ISLAND_TRIES {
        let side = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let island = IslandSpec {
            centre: [
                side * rng.random_range(200.0..320.0),
                rng.random_range(0.2..0.8) * layout.waypoint.y,
            ],
            size: 300.0,
            grid: 128,
            seed: Some(u64::from(rng.random::<u32>())),
            params: Default::default(),
        };
        let mut trial = case.clone();
        trial.islands = vec![island];
        let spec = suite.scenario(&trial, ControllerSpec::External);
        if let Ok(model) = WorldModel::compile(&spec, std::path::Path::new("."))
            && tracks_clear_of_land(&model)
        {
            return vec![island];
        }
    }
    Vec::new()
}

/// Places tried for a case's island before it is left without one.
const ISLAND_TRIES: usize = 100;

/// Whether the track of every constant-velocity vessel of `model` (its start heading and
/// speed, for the scenario's whole duration) keeps the benchmark's safe distance
/// ([`ScoreParams::safe_distance`], 30 m) from land, so that the own ship can keep that
/// distance from a target without going aground: water deeper than 1 m (the depth a start
/// needs) across the band, sampled every 5 m.
///
/// Why: such a target is a kinematic body (it holds course and speed whatever it meets),
/// so a track over an island would carry it through the land, and push an own ship near
/// the shore into it: a situation no vessel can be in, and one that charged the own ship
/// with terrain contacts it could not avoid.
pub fn tracks_clear_of_land(model: &WorldModel) -> bool {
    const STEP: f64 = 5.0;
    let duration = model.spec.duration;
    let lateral = (ScoreParams::default().safe_distance / STEP).round() as i32;
    model.vessels.iter().all(|v| {
        let PilotModel::ConstantVelocity { speed } = v.pilot else {
            return true;
        };
        let start = DVec2::new(v.start.x, v.start.y);
        let along = DVec2::from_angle(v.start.heading_deg.to_radians());
        let across = along.perp();
        let length = speed * duration;

        (0..=(length / STEP).ceil() as usize).all(|i| {
            let on = start + along * (i as f64 * STEP).min(length);
            (-lateral..=lateral).all(|j| {
                let p = on + across * (f64::from(j) * STEP);
                model.ground(p.x, p.y) < -1.0
            })
        })
    })
}
