//! The radar beam: when targets are detected, what is measured, what blocks it, and how
//! tracks age.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use aeolus_sensors::{
    Obstacle, RadarMode, RadarSpec, RadarState, SensorScene, VesselTarget, radar_step,
};
use glam::{DVec3, Vec3};
use parry3d::math::Pose;
use parry3d::shape::{Ball, Cuboid};

/// A vessel stand-in: a sphere of radius 2 m at `p` moving at `v`.
fn vessel(ball: &Ball, p: DVec3, v: DVec3, heading: f64) -> VesselTarget<'_> {
    VesselTarget {
        shape: ball,
        pose: Pose::translation(p.x as f32, p.y as f32, p.z as f32),
        position: p,
        velocity: v,
        heading,
        radius: 2.0,
    }
}

fn polar(d: f64, a: f64) -> DVec3 {
    DVec3::new(d * a.cos(), d * a.sin(), 0.0)
}

#[test]
fn a_target_is_detected_in_the_step_whose_sweep_covers_it() {
    let ball = Ball::new(2.0);
    // Ego at the origin heading east; target 200 m away at 30° to port.
    let target_bearing = 30f64.to_radians();
    let scene = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(200.0, target_bearing), DVec3::ZERO, 0.0),
        ],
    );
    let spec = RadarSpec::default();
    let dt = 0.02;
    // The beam turns clockwise from 90° at 7.2° a step: it reaches 30° + the target's
    // half-width (asin(2/200) = 0.57°) during step 9 (90 − 9·7.2 = 25.2°).
    let mut state = RadarState::new(FRAC_PI_2);
    let mut first = None;
    for step in 1..=50 {
        radar_step(&spec, &mut state, &scene, 0, dt);
        if first.is_none() && !state.tracks.is_empty() {
            first = Some(step);
        }
    }
    assert_eq!(first, Some(9));
    let t = state.tracks[0];
    assert_eq!(t.target, 1);
    // Distance to the hull (the sphere's near side), bearing from the bow.
    assert!((t.distance - 198.0).abs() < 1e-3, "{}", t.distance);
    assert!((t.bearing - target_bearing).abs() < 1e-9);
    // Refreshed once a revolution (every 50 steps), so never older than one revolution.
    assert!(t.age < 1.0 + 1e-9);
}

#[test]
fn the_sector_sweep_never_misses_what_a_single_ray_jumps_over() {
    let ball = Ball::new(2.0);
    // A small target (±0.57° wide) and a fast beam (600 rpm: 72° a step).
    let scene = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(200.0, 1.0), DVec3::ZERO, 0.0),
        ],
    );
    for (mode, expected) in [(RadarMode::Sector, true), (RadarMode::SingleRay, false)] {
        let spec = RadarSpec {
            rpm: 600.0,
            mode,
            track_lifetime: 100.0,
            ..RadarSpec::default()
        };
        let mut state = RadarState::new(0.0);
        // The single ray lands at multiples of 72° (0, 288, 216, ...), never at 57.3°.
        for _ in 0..100 {
            radar_step(&spec, &mut state, &scene, 0, 0.02);
        }
        assert_eq!(!state.tracks.is_empty(), expected, "{mode:?}");
    }
    // With the target on the ray's path, the single ray sees it too.
    let on_path = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(200.0, -72f64.to_radians()), DVec3::ZERO, 0.0),
        ],
    );
    let spec = RadarSpec {
        rpm: 600.0,
        mode: RadarMode::SingleRay,
        ..RadarSpec::default()
    };
    let mut state = RadarState::new(0.0);
    radar_step(&spec, &mut state, &on_path, 0, 0.02);
    assert!((state.tracks[0].distance - 198.0).abs() < 1e-3);
}

#[test]
fn terrain_blocks_the_beam_and_range_limits_it() {
    let ball = Ball::new(2.0);
    let rock = Cuboid::new(Vec3::new(5.0, 5.0, 10.0));
    let scene = SensorScene::new(
        vec![Obstacle::new(&rock, Pose::translation(100.0, 0.0, 0.0))],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(200.0, 0.0), DVec3::ZERO, 0.0), // behind the rock
            vessel(&ball, polar(200.0, PI), DVec3::ZERO, 0.0),  // clear, astern
            vessel(&ball, polar(503.0, FRAC_PI_2), DVec3::ZERO, 0.0), // hull beyond 500 m
            vessel(&ball, polar(501.0, -FRAC_PI_2), DVec3::ZERO, 0.0), // hull at 499 m
        ],
    );
    let spec = RadarSpec::default();
    let mut state = RadarState::new(0.0);
    for _ in 0..50 {
        radar_step(&spec, &mut state, &scene, 0, 0.02);
    }
    let mut seen: Vec<usize> = state.tracks.iter().map(|t| t.target).collect();
    seen.sort();
    assert_eq!(seen, vec![2, 4]);
}

#[test]
fn velocities_split_into_incoming_and_clockwise_orbital_parts() {
    let ball = Ball::new(2.0);
    // Ego heading north. Target A due east closing head-on at 5 m/s; target B due north
    // moving east at 3 m/s (clockwise about the ego, seen from above); target C due west
    // moving north at 4 m/s (also clockwise) while opening 1 m/s.
    let scene = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::new(0.0, 9.0, 0.0), FRAC_PI_2),
            vessel(&ball, polar(100.0, 0.0), DVec3::new(-5.0, 0.0, 0.0), PI),
            vessel(
                &ball,
                polar(100.0, FRAC_PI_2),
                DVec3::new(3.0, 0.0, 0.0),
                0.0,
            ),
            vessel(
                &ball,
                polar(100.0, PI),
                DVec3::new(-1.0, 4.0, 0.0),
                FRAC_PI_2,
            ),
        ],
    );
    let spec = RadarSpec::default();
    let mut state = RadarState::new(0.0);
    for _ in 0..50 {
        radar_step(&spec, &mut state, &scene, 0, 0.02);
    }
    let track = |i: usize| *state.tracks.iter().find(|t| t.target == i).unwrap();
    let (a, b, c) = (track(1), track(2), track(3));
    assert!((a.incoming - 5.0).abs() < 1e-9 && a.orbital.abs() < 1e-9);
    // Bearings from the bow (north), counterclockwise: east is −90°, west +90°, ahead 0.
    assert!((a.bearing + FRAC_PI_2).abs() < 1e-9);
    assert!(b.bearing.abs() < 1e-9);
    assert!((c.bearing - FRAC_PI_2).abs() < 1e-9);
    assert!(b.incoming.abs() < 1e-9 && (b.orbital - 3.0).abs() < 1e-9);
    assert!((c.incoming + 1.0).abs() < 1e-9 && (c.orbital - 4.0).abs() < 1e-9);
}

#[test]
fn tracks_age_between_sweeps_and_expire_when_the_target_leaves() {
    let ball = Ball::new(2.0);
    let here = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(100.0, 2.0), DVec3::ZERO, 0.0),
        ],
    );
    let gone = SensorScene::new(
        vec![],
        vec![
            vessel(&ball, DVec3::ZERO, DVec3::ZERO, 0.0),
            vessel(&ball, polar(900.0, 2.0), DVec3::ZERO, 0.0),
        ],
    );
    let spec = RadarSpec::default();
    let mut state = RadarState::new(0.0);
    for _ in 0..50 {
        radar_step(&spec, &mut state, &here, 0, 0.02);
    }
    assert_eq!(state.tracks.len(), 1);
    let mut steps_alive = 0;
    while !state.tracks.is_empty() {
        radar_step(&spec, &mut state, &gone, 0, 0.02);
        steps_alive += 1;
        assert!(steps_alive < 1000);
    }
    // Dropped once older than the 2 s lifetime: after at most 100 further steps, and not
    // before 2 s minus the up to one revolution it had already aged.
    assert!((50..=101).contains(&steps_alive), "{steps_alive}");
    assert!(state.beam >= 0.0 && state.beam < TAU);
}

#[test]
fn bad_parameters_name_their_field() {
    let bad = RadarSpec {
        rpm: 0.0,
        ..RadarSpec::default()
    };
    assert!(
        bad.validate("radar")
            .unwrap_err()
            .to_string()
            .contains("radar.rpm")
    );
    let bad: Result<RadarSpec, _> = toml::from_str("mode = \"laser\"");
    assert!(bad.is_err());
    let ok: RadarSpec = toml::from_str("mode = \"single_ray\"\nrpm = 30.0").unwrap();
    assert_eq!(ok.mode, RadarMode::SingleRay);
}
