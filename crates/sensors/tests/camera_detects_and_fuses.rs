//! The camera: pinhole projection against closed forms, the detector's dependence on size
//! and weather, its noise statistics, and the fusion of detections into tracks.

use aeolus_sensors::{
    CameraPose, CameraSpec, Detection, Detector, Obstacle, PhenomenologicalDetector, RadarState,
    SensorScene, VesselTarget, VisibleVessel, Weather, fuse_detections, visible_vessels,
};
use glam::{DVec2, DVec3, Vec3};
use parry3d::math::Pose;
use parry3d::shape::Cuboid;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A box hull (beam 2.6 m along x, length 8 m along y, 2 m tall) broadside at `p`.
fn broadside(hull: &Cuboid, p: DVec3, v: DVec3) -> VesselTarget<'_> {
    VesselTarget {
        shape: hull,
        pose: Pose::translation(p.x as f32, p.y as f32, p.z as f32),
        position: p,
        velocity: v,
        heading: std::f64::consts::FRAC_PI_2,
        radius: 4.3,
    }
}

fn camera_at_origin() -> CameraPose {
    CameraPose {
        position: DVec3::ZERO,
        heading: 0.0,
        tilt: 0.0,
    }
}

#[test]
fn projection_and_pixel_rays_invert_each_other() {
    let spec = CameraSpec::default();
    let cam = CameraPose {
        position: DVec3::new(3.0, -2.0, 1.5),
        heading: 0.7,
        tilt: 0.0,
    };
    for p in [
        DVec3::new(50.0, 30.0, 0.0),
        DVec3::new(10.0, 20.0, 4.0),
        DVec3::new(200.0, 150.0, -3.0),
    ] {
        let px = cam.project(&spec, p).unwrap();
        let ray = cam.pixel_ray(&spec, px);
        let to = (p - cam.position).normalize();
        assert!((ray - to).length() < 1e-9, "{ray} vs {to}");
    }
    // Straight ahead is the image centre; behind, nothing.
    let ahead = cam.position + 10.0 * DVec3::new(0.7f64.cos(), 0.7f64.sin(), 0.0);
    let c = cam.project(&spec, ahead).unwrap();
    assert!((c - DVec2::new(640.0, 360.0)).length() < 1e-9);
    assert!(
        cam.project(&spec, cam.position - (ahead - cam.position))
            .is_none()
    );
}

#[test]
fn a_tilted_camera_sees_the_point_its_axis_points_at_in_the_centre_and_keeps_the_horizon_level() {
    let spec = CameraSpec::default();
    for tilt in [0.2f64, -0.1, 0.9] {
        let cam = CameraPose {
            position: DVec3::new(3.0, -2.0, 40.0),
            heading: 0.7,
            tilt,
        };
        // The axes are orthonormal and right-handed (right × down = forward).
        let [r, d, f] = cam.axes();
        assert!((r.cross(d) - f).length() < 1e-12);
        assert!(r.z.abs() < 1e-15, "no roll: the right axis stays level");
        // A point on the axis, `tilt` below the horizontal along the heading, is the centre.
        let along = DVec3::new(
            0.7f64.cos() * tilt.cos(),
            0.7f64.sin() * tilt.cos(),
            -tilt.sin(),
        );
        let c = cam.project(&spec, cam.position + 30.0 * along).unwrap();
        assert!(
            (c - DVec2::new(640.0, 360.0)).length() < 1e-9,
            "{tilt}: {c}"
        );
        // A level point dead ahead sits f·tan(tilt) above the centre.
        let level = cam.position + 500.0 * DVec3::new(0.7f64.cos(), 0.7f64.sin(), 0.0);
        let px = cam.project(&spec, level).unwrap();
        assert!((px.y - (360.0 - spec.focal_px() * tilt.tan())).abs() < 1e-9);
        for p in [DVec3::new(50.0, 30.0, 0.0), DVec3::new(200.0, 150.0, -3.0)] {
            if let Some(px) = cam.project(&spec, p) {
                let ray = cam.pixel_ray(&spec, px);
                assert!((ray - (p - cam.position).normalize()).length() < 1e-9);
            }
        }
    }
}

#[test]
fn a_hull_projects_to_its_closed_form_box() {
    let spec = CameraSpec::default();
    let hull = Cuboid::new(Vec3::new(1.3, 4.0, 1.0));
    let me = Cuboid::new(Vec3::new(1.0, 1.0, 1.0));
    let scene = SensorScene::new(
        vec![],
        vec![
            broadside(&me, DVec3::new(-5.0, 0.0, 0.0), DVec3::ZERO),
            broadside(&hull, DVec3::new(100.0, 0.0, 0.0), DVec3::ZERO),
        ],
    );
    let mut out = Vec::new();
    visible_vessels(&spec, &camera_at_origin(), &scene, 0, &mut out);
    assert_eq!(out.len(), 1);
    // The nearest face is at x = 98.7 m: half-width f·4/98.7, half-height f·1/98.7.
    let f = 640.0; // (1280/2)/tan 45°
    let (hw, hh) = (f * 4.0 / 98.7, f * 1.0 / 98.7);
    let expected = [640.0 - hw, 360.0 - hh, 640.0 + hw, 360.0 + hh];
    for k in 0..4 {
        assert!(
            (out[0].bbox[k] - expected[k]).abs() < 1e-3,
            "{:?} vs {expected:?}",
            out[0].bbox
        );
    }
    assert!((out[0].distance - 100.0).abs() < 1e-9);
}

#[test]
fn hulls_outside_the_view_behind_terrain_or_beyond_range_are_not_visible() {
    let spec = CameraSpec::default();
    let hull = Cuboid::new(Vec3::new(1.3, 4.0, 1.0));
    let rock = Cuboid::new(Vec3::new(5.0, 5.0, 10.0));
    let scene = SensorScene::new(
        vec![Obstacle::new(&rock, Pose::translation(50.0, 50.0, 0.0))],
        vec![
            broadside(&hull, DVec3::new(-5.0, 0.0, 0.0), DVec3::ZERO),
            broadside(&hull, DVec3::new(-100.0, 0.0, 0.0), DVec3::ZERO), // astern
            broadside(&hull, DVec3::new(30.0, 100.0, 0.0), DVec3::ZERO), // 73° off the axis
            broadside(&hull, DVec3::new(100.0, 100.0, 0.0), DVec3::ZERO), // behind the rock
            broadside(&hull, DVec3::new(3000.0, 0.0, 0.0), DVec3::ZERO), // beyond 2 km
            broadside(&hull, DVec3::new(300.0, -100.0, 0.0), DVec3::ZERO), // in view
        ],
    );
    let mut out = Vec::new();
    visible_vessels(&spec, &camera_at_origin(), &scene, 0, &mut out);
    let seen: Vec<usize> = out.iter().map(|v| v.target).collect();
    assert_eq!(seen, vec![5]);
}

#[test]
fn confidence_falls_with_size_fog_night_and_precipitation() {
    let d = PhenomenologicalDetector::default();
    let clear = Weather::default();
    // Large and near on a clear noon: p_max·f_fog·f_light = 0.95·(1 − e^{−C/0.05})·…
    let p = d.expected_confidence(200.0, 100.0, &clear);
    assert!((p - 0.95).abs() < 1e-4, "{p}");
    // At the half-size height, half of it.
    let half = d.expected_confidence(12.0, 100.0, &clear);
    assert!((half - 0.5 * p).abs() < 1e-4);
    // Fog of 500 m visibility at 400 m: C = e^{−3.130} = 0.0437, f_fog = 1 − e^{−0.874} = 0.583.
    let foggy = Weather {
        fog_visibility: 500.0,
        ..clear
    };
    let c = (-3.912f64 * 400.0 / 500.0).exp();
    let expected = 0.95 * (1.0 - (-c / 0.05).exp());
    assert!((d.expected_confidence(200.0, 400.0, &foggy) - expected).abs() < 1e-4);
    assert!(
        d.expected_confidence(200.0, 100.0, &foggy) > d.expected_confidence(200.0, 400.0, &foggy)
    );
    // Midnight: the night level; heavy rain and snow: their losses.
    let night = Weather {
        time_of_day: 0.0,
        ..clear
    };
    assert!((d.expected_confidence(200.0, 100.0, &night) - 0.95 * 0.3).abs() < 1e-3);
    let rain = Weather { rain: 1.0, ..clear };
    assert!((d.expected_confidence(200.0, 100.0, &rain) - 0.95 * 0.7).abs() < 1e-3);
    let snow = Weather {
        snow: 1.0,
        cloud_cover: 1.0,
        ..clear
    };
    assert!((d.expected_confidence(200.0, 100.0, &snow) - 0.95 * 0.5 * 0.8).abs() < 1e-3);
}

#[test]
fn detections_are_kept_at_the_rate_and_with_the_box_noise_the_model_states() {
    let spec = CameraSpec::default();
    let d = PhenomenologicalDetector::default();
    let weather = Weather::default();
    // A box whose expected confidence is exactly O_conf = 0.5 is kept half of the time.
    // f_size = 0.5/0.95 at h = 12 + 4·ln(p/(1 − p)) with p = 0.5/0.95.
    let ratio: f64 = 0.5 / 0.95;
    let h = 12.0 + 4.0 * (ratio / (1.0 - ratio)).ln();
    let visible = [VisibleVessel {
        target: 1,
        bbox: [600.0, 300.0, 660.0, 300.0 + h],
        distance: 50.0,
    }];
    assert!((d.expected_confidence(h, 50.0, &weather) - 0.5).abs() < 1e-3);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut out: Vec<Detection> = Vec::new();
    let (mut kept, mut errs) = (0usize, Vec::new());
    let trials = 4000;
    for _ in 0..trials {
        d.detect(&spec, &weather, &visible, &mut rng, &mut out);
        if let Some(det) = out.first() {
            kept += 1;
            errs.push(det.bbox[0] - 600.0);
        }
    }
    // Binomial: 2000 ± 3σ (σ = 31.6).
    assert!((kept as f64 - 2000.0).abs() < 95.0, "{kept} of {trials}");
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let sd = (errs.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / errs.len() as f64).sqrt();
    // σ = 0.03·60 + 0.5 = 2.3 px.
    assert!(
        mean.abs() < 0.2 && (sd - 2.3).abs() < 0.15,
        "mean {mean}, sd {sd}"
    );
}

#[test]
fn a_detection_refreshes_the_track_of_the_vessel_its_ray_meets() {
    let spec = CameraSpec::default();
    let hull = Cuboid::new(Vec3::new(1.3, 4.0, 1.0));
    let ego = VesselTarget {
        heading: 0.0,
        ..broadside(&hull, DVec3::new(-1.0, 0.0, 0.0), DVec3::ZERO)
    };
    let scene = SensorScene::new(
        vec![],
        vec![
            ego,
            broadside(
                &hull,
                DVec3::new(100.0, 0.0, 0.0),
                DVec3::new(0.0, -6.0, 0.0),
            ),
        ],
    );
    let cam = camera_at_origin();
    let mut visible = Vec::new();
    visible_vessels(&spec, &cam, &scene, 0, &mut visible);
    let hit = Detection {
        target: 1,
        bbox: visible[0].bbox,
        confidence: 0.9,
    };
    let sky = Detection {
        target: 1,
        bbox: [10.0, 10.0, 30.0, 30.0],
        confidence: 0.9,
    };
    let mut radar = RadarState::default();
    assert_eq!(
        fuse_detections(&spec, &cam, &[sky], &scene, 0, &mut radar),
        0
    );
    assert_eq!(
        fuse_detections(&spec, &cam, &[hit], &scene, 0, &mut radar),
        1
    );
    let t = radar.tracks[0];
    // The ray through the box centre meets the near face at x = 98.7 m, 99.7 m from the
    // ego's centre of gravity at x = −1; the target crosses clockwise (southward, east of
    // the ego) at 6 m/s.
    assert_eq!(t.target, 1);
    assert!((t.distance - 99.7).abs() < 1e-3, "{}", t.distance);
    assert!(t.bearing.abs() < 1e-9);
    assert!(t.incoming.abs() < 1e-9 && (t.orbital - 6.0).abs() < 1e-9);
}

#[test]
fn bad_camera_and_weather_parameters_name_their_field() {
    let bad = CameraSpec {
        fov_deg: 0.0,
        ..CameraSpec::default()
    };
    assert!(
        bad.validate("camera")
            .unwrap_err()
            .to_string()
            .contains("camera.fov_deg")
    );
    let bad = Weather {
        rain: 2.0,
        ..Weather::default()
    };
    assert!(
        bad.validate("weather")
            .unwrap_err()
            .to_string()
            .contains("weather.rain")
    );
    assert!(toml::from_str::<Weather>("fog = 3.0").is_err());
}
