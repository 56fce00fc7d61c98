//! The random suite generator (`aeolus suite random`): seeded, every encounter type drawn,
//! and, among islands, the same encounters with an island beside the route that no
//! target's track runs over. (Its layouts are checked with the built-in suites'.)

use std::path::Path;

use aeolus_colreg::Situation;
use aeolus_sim::eval::random::{RandomSuite, random_suite, tracks_clear_of_land};
use aeolus_sim::eval::suite::{CaseSpec, SuiteSpec};
use aeolus_sim::terrain::IslandSpec;
use aeolus_sim::world::{ControllerSpec, Pilots, World, WorldModel};
use glam::DVec2;

fn suite(cases: usize, seed: u64, islands: bool) -> SuiteSpec {
    random_suite(&RandomSuite {
        cases,
        seed,
        islands,
        ..Default::default()
    })
    .unwrap()
}

fn model(suite: &SuiteSpec, case: &CaseSpec) -> std::sync::Arc<WorldModel> {
    WorldModel::compile(
        &suite.scenario(case, ControllerSpec::External),
        Path::new("."),
    )
    .unwrap()
}

#[test]
fn the_same_seed_draws_the_same_suite_and_another_seed_another() {
    assert_eq!(suite(30, 7, true), suite(30, 7, true));
    assert_ne!(suite(30, 7, false).cases, suite(30, 8, false).cases);
}

#[test]
fn every_case_has_one_to_three_targets_and_every_type_is_drawn() {
    // That each target is in the situation it is tallied as, meets the own ship and starts
    // 300-600 m off is checked with the built-in suites (suites_lay_out_their_encounters.rs).
    let s = suite(60, 3, false);
    let mut seen = std::collections::HashSet::new();
    for case in &s.cases {
        assert!((1..=3).contains(&case.targets.len()), "{}", case.name);
        seen.extend(case.targets.iter().map(|t| format!("{:?}", t.expect)));
    }
    for kind in [
        Situation::HeadOn,
        Situation::CrossingGiveWay,
        Situation::CrossingStandOn,
        Situation::Overtaking,
        Situation::Overtaken,
    ] {
        assert!(seen.contains(&format!("{kind:?}")), "{kind:?} never drawn");
    }
}

#[test]
fn islands_add_one_island_to_each_case_and_change_nothing_else() {
    let plain = suite(40, 1, false);
    let islands = suite(40, 1, true);
    assert_eq!(plain.cases.len(), islands.cases.len());
    for (a, b) in plain.cases.iter().zip(&islands.cases) {
        assert_eq!(b.islands.len(), 1, "{} has no island", b.name);
        let mut without = b.clone();
        without.islands.clear();
        assert_eq!(*a, without);
        // Beside the route: 200-320 m to one side of it, along its middle.
        let centre = b.islands[0].centre;
        let waypoint = islands.layout(b).waypoint;
        assert!((200.0..320.0).contains(&centre[0].abs()), "{centre:?}");
        assert!((0.2 * waypoint.y..0.8 * waypoint.y).contains(&centre[1]));
    }
}

/// Steps `model`'s world for its whole duration (the own ship idle) at a coarse step and
/// says whether any target touched terrain.
fn a_target_touches_terrain(model: &std::sync::Arc<WorldModel>) -> bool {
    let mut world = World::new(model.clone(), model.spec.seed).unwrap();
    let mut pilots = Pilots::new(model);
    let steps = (model.spec.duration / model.spec.dt).ceil() as usize;
    (0..steps).any(|_| {
        pilots.act(&mut world);
        world.step();
        world.vessels[1..].iter().any(|v| v.collision.terrain)
    })
}

#[test]
fn no_target_track_runs_over_land_and_one_that_does_touches_it() {
    // Stepped in the world, each target's run (a kinematic body holding course and speed
    // through whatever it meets) stays off the land the geometric check kept it from.
    let mut s = suite(30, 1, true);
    s.dt = 0.1; // the kinematic tracks do not depend on the step
    for case in &s.cases {
        let m = model(&s, case);
        assert!(
            !a_target_touches_terrain(&m),
            "{} touched terrain",
            case.name
        );
        assert!(tracks_clear_of_land(&m), "{}", case.name);
    }
    // The same case with a second island on the first target's track, where it passes
    // 30 s after its start: the check refuses it, and the world shows why.
    let mut case = s.cases[0].clone();
    let layout = s.layout(&case);
    let (at, heading, speed) = layout.targets[0];
    let on_track = at + DVec2::from_angle(heading) * speed * 30.0;
    case.islands.push(IslandSpec {
        centre: on_track.to_array(),
        ..case.islands[0]
    });
    let m = model(&s, &case);
    assert!(m.ground(on_track.x, on_track.y) > 0.0, "land on the track");
    assert!(!tracks_clear_of_land(&m));
    assert!(a_target_touches_terrain(&m));
}

#[test]
fn the_shipped_validation_suites_are_the_generators_seed_2() {
    // `assets/suites/validation.toml` and `validation_islands.toml`, the trainer's benchmark
    // suites: `aeolus suite random --n 100 --seed 2`, without and with `--islands`.
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/suites");
    for (file, islands) in [
        ("validation.toml", false),
        ("validation_islands.toml", true),
    ] {
        let shipped = SuiteSpec::load(assets.join(file).to_str().unwrap()).unwrap();
        assert_eq!(shipped.cases, suite(100, 2, islands).cases, "{file}");
    }
}
