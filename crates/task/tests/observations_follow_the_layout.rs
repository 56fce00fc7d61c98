//! The observation vector of eq. (42)-(47) against its exported layout.

use aeolus_sensors::{SonarReturn, SonarSpec, Track};
use aeolus_task::{
    LAYOUT_VERSION, ObservationInput, ObservationLayout, ObservationSpec, YAW_RATE_SCALE, observe,
};
use glam::{DVec2, DVec3};
use proptest::prelude::*;

fn sonar(spec: &SonarSpec, hit_every: usize) -> Vec<SonarReturn> {
    (0..spec.rays)
        .map(|k| SonarReturn {
            direction: spec.local_direction(k),
            bearing: spec.bearing(k),
            hit: k % hit_every == 0,
            fraction: if k % hit_every == 0 { 0.25 } else { 1.0 },
        })
        .collect()
}

fn track(target: usize, distance: f64, bearing: f64) -> Track {
    Track {
        target,
        distance,
        bearing,
        incoming: 5.0,
        orbital: -200.0,
        velocity: DVec3::ZERO,
        age: 0.0,
    }
}

#[test]
fn the_layout_is_contiguous_named_and_versioned() {
    let spec = ObservationSpec::default();
    let layout = ObservationLayout::new(50, &spec);
    assert_eq!(layout.version, LAYOUT_VERSION);
    assert_eq!(layout.len, 1 + 2 + 5 * 50 + 4 * 8);
    let mut at = 0;
    for s in &layout.slices {
        assert_eq!(s.start, at, "{}", s.name);
        at += s.len;
    }
    assert_eq!(at, layout.len);
    let names: Vec<&str> = layout.slices.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["o_col", "o_wp.beta", "o_wp.distance", "o_s", "o_d"]);
    let json = serde_json::to_string(&layout).unwrap();
    let back: ObservationLayout = serde_json::from_str(&json).unwrap();
    assert_eq!(back, layout);
}

#[test]
fn the_waypoint_feature_is_the_signed_heading_error_and_the_distance_ratio() {
    let spec = ObservationSpec::default();
    let s = SonarSpec::default();
    let rays = sonar(&s, 1000);
    let layout = ObservationLayout::new(s.rays, &spec);
    let mut out = vec![f32::NAN; layout.len];
    // Heading east; the waypoint 100 m away at 45° to port; the episode began 400 m away.
    let input = ObservationInput {
        collision: true,
        forward: DVec2::X,
        position: DVec2::new(10.0, 20.0),
        waypoint: DVec2::new(10.0, 20.0) + 100.0 * DVec2::from_angle(45f64.to_radians()),
        initial_distance: 400.0,
        sonar: &rays,
        tracks: &[],
        max_speed: 25.0,
        velocity: DVec2::ZERO,
        yaw_rate: 0.0,
    };
    observe(&input, &spec, &mut out);
    assert_eq!(out[0], 1.0);
    assert!((out[1] - 0.25).abs() < 1e-6, "β = {}", out[1]);
    assert!((out[2] - 0.25).abs() < 1e-6);
    // To starboard, negative; further than at the start, clamped to 1.
    let input = ObservationInput {
        waypoint: DVec2::new(10.0, 20.0) + 500.0 * DVec2::from_angle(-FRAC_3PI_4),
        ..input
    };
    observe(&input, &spec, &mut out);
    assert!((out[1] + 0.75).abs() < 1e-6 && out[2] == 1.0);
    assert!(out.iter().all(|v| v.is_finite()));
}
const FRAC_3PI_4: f64 = 3.0 * std::f64::consts::FRAC_PI_4;

#[test]
fn tracks_come_nearest_first_and_empty_slots_are_filled() {
    let spec = ObservationSpec {
        max_tracks: 3,
        ..ObservationSpec::default()
    };
    let s = SonarSpec::default();
    let rays = sonar(&s, 5);
    let layout = ObservationLayout::new(s.rays, &spec);
    let tracks = [track(7, 300.0, 0.5), track(2, 120.0, -1.0)];
    let input = ObservationInput {
        collision: false,
        forward: DVec2::Y,
        position: DVec2::ZERO,
        waypoint: DVec2::new(0.0, 200.0),
        initial_distance: 200.0,
        sonar: &rays,
        tracks: &tracks,
        max_speed: 25.0,
        velocity: DVec2::ZERO,
        yaw_rate: 0.0,
    };
    let mut out = vec![0.0; layout.len];
    observe(&input, &spec, &mut out);
    let o_s = layout.slice("o_s").unwrap();
    // Ray 5: its unit vector, hit, fraction.
    let r5 = &out[o_s.start + 25..o_s.start + 30];
    let d5 = s.local_direction(5);
    assert_eq!(r5, [d5.x as f32, d5.y as f32, d5.z as f32, 1.0, 0.25]);
    let o_d = &out[layout.slice("o_d").unwrap().start..];
    // Nearest (120 m) first: 120/200, −1/π, 5/25, −200/25 clamped to −5.
    let pi = std::f32::consts::PI;
    assert_eq!(&o_d[0..4], [0.6, -1.0 / pi, 0.2, -5.0]);
    assert_eq!(&o_d[4..8], [1.5, 0.5 / pi, 0.2, -5.0]);
    assert_eq!(&o_d[8..12], spec.empty_track());
}

/// The options that are not the paper's append their slices after o_D, which keeps its
/// place: the own motion in the heading frame (a vessel heading north that moves north-east
/// has equal surge and starboard sway) and the tracks' ranges in metres, in o_D's order.
#[test]
fn own_motion_and_track_ranges_follow_o_d() {
    let spec = ObservationSpec {
        max_tracks: 3,
        own_motion: true,
        track_range: true,
        range_scale: 400.0,
        ..ObservationSpec::default()
    };
    let s = SonarSpec::default();
    let rays = sonar(&s, 5);
    let layout = ObservationLayout::new(s.rays, &spec);
    let paper = ObservationLayout::new(
        s.rays,
        &ObservationSpec {
            max_tracks: 3,
            ..ObservationSpec::default()
        },
    );
    assert_eq!(layout.len, paper.len + 3 + 3);
    assert_eq!(&layout.slices[..paper.slices.len()], &paper.slices[..]);
    let names: Vec<&str> = layout.slices.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(&names[5..], ["o_own", "o_d.range"]);
    let tracks = [track(7, 300.0, 0.5), track(2, 120.0, -1.0)];
    // Heading north at 10 m/s north-east over ground (7.07 m/s ahead, 7.07 m/s to
    // starboard), turning to starboard at 0.2 rad/s.
    let input = ObservationInput {
        collision: false,
        forward: DVec2::Y,
        position: DVec2::ZERO,
        waypoint: DVec2::new(0.0, 200.0),
        initial_distance: 200.0,
        sonar: &rays,
        tracks: &tracks,
        max_speed: 25.0,
        velocity: 10.0 * DVec2::new(1.0, 1.0).normalize(),
        yaw_rate: -0.2,
    };
    let mut out = vec![f32::NAN; layout.len];
    observe(&input, &spec, &mut out);
    let mut paper_out = vec![f32::NAN; paper.len];
    observe(
        &input,
        &ObservationSpec {
            max_tracks: 3,
            ..ObservationSpec::default()
        },
        &mut paper_out,
    );
    assert_eq!(&out[..paper.len], &paper_out[..]);
    let own = &out[layout.slice("o_own").unwrap().start..][..3];
    let along = (10.0 / 2f64.sqrt() / 25.0) as f32;
    assert!(
        (own[0] - along).abs() < 1e-6 && (own[1] + along).abs() < 1e-6,
        "{own:?}"
    );
    assert!((own[2] - (-0.2 / YAW_RATE_SCALE) as f32).abs() < 1e-7);
    let range = &out[layout.slice("o_d.range").unwrap().start..][..3];
    assert_eq!(range, [0.3, 0.75, 1.0]);
}

proptest! {
    #[test]
    fn every_value_lies_inside_the_declared_bounds(
        heading in -7.0f64..7.0, px in -1e3f64..1e3, py in -1e3f64..1e3,
        wx in -1e3f64..1e3, wy in -1e3f64..1e3, d0 in 0.0f64..2e3,
        d in 0.0f64..1e4, bearing in -3.1f64..3.1, collision: bool,
        vx in -200.0f64..200.0, vy in -200.0f64..200.0, yaw_rate in -5.0f64..5.0,
        extended: bool,
    ) {
        let spec = ObservationSpec {
            own_motion: extended,
            track_range: extended,
            ..ObservationSpec::default()
        };
        let s = SonarSpec::default();
        let rays = sonar(&s, 3);
        let layout = ObservationLayout::new(s.rays, &spec);
        let (low, high) = layout.bounds(&spec);
        let tracks = [track(1, d, bearing), track(4, d * 2.0, -bearing)];
        let input = ObservationInput {
            collision,
            forward: DVec2::from_angle(heading),
            position: DVec2::new(px, py),
            waypoint: DVec2::new(wx, wy),
            initial_distance: d0,
            sonar: &rays,
            tracks: &tracks,
            max_speed: 25.0,
            velocity: DVec2::new(vx, vy),
            yaw_rate,
        };
        let mut out = vec![f32::NAN; layout.len];
        observe(&input, &spec, &mut out);
        for (k, v) in out.iter().enumerate() {
            prop_assert!(v.is_finite() && *v >= low[k] && *v <= high[k], "{k}: {v}");
        }
    }
}
