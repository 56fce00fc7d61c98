//! SB-MPC's grounding risk on a chart: the closed form of the risk along a straight run
//! toward a coast; a clear coast beside the route changes nothing; land across the route
//! makes it act with nobody near; and meeting a vessel head-on with the shore to
//! starboard, it keeps off the shore where without the chart it turns onto it. (Its
//! parameters are checked with the others, in `avoidance_follows_the_rules.rs`.)

use aeolus_colav::sbmpc::{self, Behaviour, SbmpcParams};
use aeolus_colav::{Chart, Vessel};
use glam::DVec2;

const NORTH: f64 = std::f64::consts::FRAC_PI_2;

/// Land on the far side of a straight coast through `point` whose normal `toward`
/// (unit) points onto the land.
struct Coast {
    point: DVec2,
    toward: DVec2,
}

impl Chart for Coast {
    fn clearance(&self, p: DVec2) -> f64 {
        (self.point - p).dot(self.toward).max(0.0)
    }
}

fn own() -> Vessel {
    Vessel {
        position: DVec2::ZERO,
        velocity: DVec2::new(0.0, 5.0),
        heading: NORTH,
    }
}

/// Whether the straight run of `b` from the own ship at 5 m/s keeps off `chart`'s land
/// over the grounding risk's horizon (30 s), by at least `margin` m.
fn run_keeps_off(b: Behaviour, chart: &dyn Chart, margin: f64) -> bool {
    let p = SbmpcParams::default();
    let u = b.velocity(NORTH, 5.0);
    (1..=(p.land_horizon / p.step) as usize)
        .all(|k| chart.clearance(u * (k as f64 * p.step)) >= margin)
}

#[test]
fn the_grounding_risk_toward_a_coast_is_its_closed_form() {
    // A coast 170 m ahead: at 5 m/s the clearance is 170 − 5t, under d_land = 40 m after
    // 26 s, 20 m at the grounding horizon (30 s), where K_g |u|² (d_land / c)^Q / t^P is
    // largest: 0.5 · 25 · 2⁴ / 30.
    let coast = Coast {
        point: DVec2::new(0.0, 170.0),
        toward: DVec2::Y,
    };
    let p = SbmpcParams::default();
    let u = DVec2::new(0.0, 5.0);
    let g = sbmpc::grounding(&own(), u, &coast, &p);
    assert!((g - 0.5 * 25.0 * 16.0 / 30.0).abs() < 1e-12, "{g}");
    // Looking as far as the whole horizon (60 s), the run would reach the land: the
    // clearance clamped at 1 mm weighs (40 / 10⁻³)⁴.
    let far_sighted = SbmpcParams {
        land_horizon: 60.0,
        ..p.clone()
    };
    assert!(sbmpc::grounding(&own(), u, &coast, &far_sighted) > 1e17);
    // A coast beyond what the 30 s run comes within d_land of (190 m): no risk.
    let beyond = Coast {
        point: DVec2::new(0.0, 191.0),
        toward: DVec2::Y,
    };
    assert_eq!(sbmpc::grounding(&own(), u, &beyond, &p), 0.0);
    // At half the speed the run ends 95 m off: no risk. Stopped: none. The land not
    // weighed (d_land = 0): none.
    assert_eq!(sbmpc::grounding(&own(), u * 0.5, &coast, &p), 0.0);
    assert_eq!(sbmpc::grounding(&own(), DVec2::ZERO, &coast, &p), 0.0);
    let blind = SbmpcParams {
        land_distance: 0.0,
        ..p.clone()
    };
    assert_eq!(sbmpc::grounding(&own(), u, &coast, &blind), 0.0);
    // Away from the coast: none.
    assert_eq!(sbmpc::grounding(&own(), -u, &coast, &p), 0.0);
}

#[test]
fn land_beside_a_clear_route_changes_nothing_and_land_across_it_makes_sbmpc_act() {
    let p = SbmpcParams::default();
    let beside = Coast {
        point: DVec2::new(100.0, 0.0),
        toward: DVec2::X,
    };
    let (b, acting) = sbmpc::choose_among(
        &own(),
        &[],
        Some(&beside),
        NORTH,
        5.0,
        Behaviour::default(),
        &p,
    );
    assert_eq!((b, acting), (Behaviour::default(), false));
    // A coast 150 m ahead across the route, nobody near: it acts, onto a run that stays
    // off the land (a turn of at least 60° or a stop).
    let across = Coast {
        point: DVec2::new(0.0, 150.0),
        toward: DVec2::Y,
    };
    let (b, acting) = sbmpc::choose_among(
        &own(),
        &[],
        Some(&across),
        NORTH,
        5.0,
        Behaviour::default(),
        &p,
    );
    assert!(acting);
    assert_ne!(b, Behaviour::default());
    assert!(run_keeps_off(b, &across, 1e-9), "{b:?} runs aground");
    // Without the chart, the nominal behaviour.
    let (b, acting) = sbmpc::choose_among(&own(), &[], None, NORTH, 5.0, Behaviour::default(), &p);
    assert_eq!((b, acting), (Behaviour::default(), false));
}

#[test]
fn meeting_head_on_with_the_shore_to_starboard_sbmpc_keeps_off_the_shore() {
    // A vessel 250 m ahead, head-on; the shore 60 m to starboard, parallel to the route.
    // Any starboard turn of more than asin(60/150) = 23.6° at full speed reaches the land
    // within the grounding risk's 30 s.
    let target = [Vessel {
        position: DVec2::new(0.0, 250.0),
        velocity: DVec2::new(0.0, -5.0),
        heading: -NORTH,
    }];
    let shore = Coast {
        point: DVec2::new(60.0, 0.0),
        toward: DVec2::X,
    };
    let p = SbmpcParams::default();
    let blind = sbmpc::choose(&own(), &target, None, NORTH, 5.0, Behaviour::default(), &p);
    assert!(
        !run_keeps_off(blind, &shore, 1e-9),
        "without the chart it turns onto the shore: {blind:?}"
    );
    let charted = sbmpc::choose(
        &own(),
        &target,
        Some(&shore),
        NORTH,
        5.0,
        Behaviour::default(),
        &p,
    );
    assert!(
        run_keeps_off(charted, &shore, 1e-9),
        "{charted:?} runs aground"
    );
}
