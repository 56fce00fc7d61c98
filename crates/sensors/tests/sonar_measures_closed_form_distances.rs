//! The sonar fan against shapes whose ray distances have closed forms.

use aeolus_sensors::{Obstacle, SensorScene, SonarSpec, sonar_scan};
use glam::{DVec3, Vec3};
use parry3d::math::Pose;
use parry3d::shape::{Ball, Cuboid};
use proptest::prelude::*;

/// A wall whose near face is the plane x = 60 m, 100 m wide and 40 m tall.
fn wall() -> Cuboid {
    Cuboid::new(Vec3::new(1.0, 50.0, 20.0))
}

#[test]
fn rays_meet_a_wall_at_the_planar_distance() {
    let wall = wall();
    let scene = SensorScene::new(
        vec![Obstacle::new(&wall, Pose::translation(61.0, 0.0, 0.0))],
        vec![],
    );
    let spec = SonarSpec::default();
    let mut out = Vec::new();
    sonar_scan(&spec, &scene, DVec3::ZERO, 0.0, &mut out);
    assert_eq!(out.len(), 50);
    let dip = 4f64.to_radians();
    for (k, r) in out.iter().enumerate() {
        let theta = (k as f64 * 7.2).to_radians();
        assert!((r.bearing - theta).abs() < 1e-12);
        // ζ_ray: unit, 4° below the horizontal, at θ from the bow.
        let expected_dir = DVec3::new(dip.cos() * theta.cos(), dip.cos() * theta.sin(), -dip.sin());
        assert!((r.direction - expected_dir).length() < 1e-12);
        // Along the ray, the plane x = 60 is at 60/(cos 4°·cos θ); it is hit if that is in
        // range and the point is on the wall (|y| = 60·tan θ ≤ 50).
        let planar = 60.0 / (dip.cos() * theta.cos());
        let on_wall = theta.cos() > 0.0 && planar <= 150.0 && (60.0 * theta.tan()).abs() <= 50.0;
        assert_eq!(r.hit, on_wall, "ray {k} at {:.1}°", theta.to_degrees());
        if on_wall {
            assert!(
                (r.length(&spec) - planar).abs() < 2e-3,
                "ray {k}: {} m vs {planar} m",
                r.length(&spec)
            );
        } else {
            assert_eq!(r.fraction, 1.0);
        }
    }
}

#[test]
fn the_fan_turns_with_the_heading() {
    // The same wall to the north of a vessel heading north: the same returns, ray for ray.
    let wall = Cuboid::new(Vec3::new(50.0, 1.0, 20.0));
    let scene = SensorScene::new(
        vec![Obstacle::new(&wall, Pose::translation(10.0, 71.0, 0.0))],
        vec![],
    );
    let spec = SonarSpec::default();
    let mut north = Vec::new();
    sonar_scan(
        &spec,
        &scene,
        DVec3::new(10.0, 10.0, 0.0),
        std::f64::consts::FRAC_PI_2,
        &mut north,
    );
    let east_wall = self::wall();
    let east_scene = SensorScene::new(
        vec![Obstacle::new(&east_wall, Pose::translation(61.0, 0.0, 0.0))],
        vec![],
    );
    let mut east = Vec::new();
    sonar_scan(&spec, &east_scene, DVec3::ZERO, 0.0, &mut east);
    for (a, b) in north.iter().zip(&east) {
        assert_eq!(a.hit, b.hit);
        assert!((a.fraction - b.fraction).abs() < 1e-4);
    }
}

#[test]
fn a_rock_is_seen_by_the_rays_that_pass_within_its_radius() {
    // A sphere of radius 10 m centred 80 m dead ahead, at the depth the forward ray has
    // there: the forward ray meets it at 80/cos 4° − 10 (head-on on its centre).
    let dip = 4f64.to_radians();
    let rock = Ball::new(10.0);
    let centre = DVec3::new(80.0, 0.0, -80.0 * dip.tan());
    let scene = SensorScene::new(
        vec![Obstacle::new(
            &rock,
            Pose::translation(centre.x as f32, centre.y as f32, centre.z as f32),
        )],
        vec![],
    );
    let spec = SonarSpec::default();
    let mut out = Vec::new();
    sonar_scan(&spec, &scene, DVec3::ZERO, 0.0, &mut out);
    assert!((out[0].length(&spec) - (centre.length() - 10.0)).abs() < 2e-3);
    // The rays at ±7.2° pass at 80/cos4°·sin 7.2° = 10.05 m from the centre: just clear.
    assert!(!out[1].hit && !out[49].hit);
    assert_eq!(out.iter().filter(|r| r.hit).count(), 1);
}

#[test]
fn bad_parameters_name_their_field() {
    let bad = SonarSpec {
        rays: 0,
        ..SonarSpec::default()
    };
    assert!(
        bad.validate("sonar")
            .unwrap_err()
            .to_string()
            .contains("sonar.rays")
    );
    let bad = SonarSpec {
        range: f64::NAN,
        ..SonarSpec::default()
    };
    assert!(
        bad.validate("sonar")
            .unwrap_err()
            .to_string()
            .contains("sonar.range")
    );
    let bad: Result<SonarSpec, _> = toml::from_str("rays = 10\nbeams = 3");
    assert!(bad.unwrap_err().to_string().contains("beams"));
    assert!(SonarSpec::default().validate("sonar").is_ok());
}

proptest! {
    #[test]
    fn fractions_stay_in_the_unit_interval(x in -200.0f64..200.0, y in -200.0f64..200.0,
                                           heading in -10.0f64..10.0) {
        let wall = wall();
        let rock = Ball::new(12.0);
        let scene = SensorScene::new(
            vec![
                Obstacle::new(&wall, Pose::translation(61.0, 0.0, 0.0)),
                Obstacle::new(&rock, Pose::translation(-40.0, 30.0, -3.0)),
            ],
            vec![],
        );
        let mut out = Vec::new();
        sonar_scan(&SonarSpec::default(), &scene, DVec3::new(x, y, 0.0), heading, &mut out);
        for r in &out {
            prop_assert!(r.fraction.is_finite() && r.fraction >= 0.0 && r.fraction <= 1.0);
            // Without a hit the fraction is exactly 1.
            prop_assert!(r.hit || r.fraction == 1.0);
        }
    }
}
