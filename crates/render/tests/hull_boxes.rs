//! The box of a hull against its closed-form projection.

use aeolus_render::{ImageBox, hull_box};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::{DVec2, DVec3};
use proptest::prelude::*;

mod common;
use common::block;

fn spec() -> CameraSpec {
    CameraSpec {
        width: 640,
        height: 480,
        fov_deg: 60.0,
        ..CameraSpec::default()
    }
}

/// An 8 m × 2.6 m hull from 0.5 m below the water to 1 m above it, broadside 100 m ahead
/// of a camera 2 m up looking east: the box is that of the corners that bound it in closed
/// form — the near face's ends (u), the far top edge and the near waterline (v) — or the
/// near keel without the water.
#[test]
fn a_broadside_hull_has_its_closed_form_box() {
    let spec = spec();
    let f = spec.focal_px();
    let (cx, cy) = (320.0, 240.0);
    let pose = CameraPose {
        position: DVec3::new(0.0, 0.0, 2.0),
        heading: 0.0,
        tilt: 0.0,
    };
    let (near, far) = (98.7, 101.3);
    let (v, t) = block(DVec3::new(near, -4.0, -0.5), DVec3::new(far, 4.0, 1.0));
    let b = hull_box(&spec, &pose, &v, &t, Some(0.0)).unwrap();
    let expected = ImageBox {
        min: DVec2::new(cx - f * 4.0 / near, cy + f * (2.0 - 1.0) / far),
        max: DVec2::new(cx + f * 4.0 / near, cy + f * 2.0 / near),
        truncated: false,
    };
    assert!(
        (b.min - expected.min).abs().max_element() < 1e-9,
        "{b:?} against {expected:?}"
    );
    assert!(
        (b.max - expected.max).abs().max_element() < 1e-9,
        "{b:?} against {expected:?}"
    );
    assert!(!b.truncated);
    let dry = hull_box(&spec, &pose, &v, &t, None).unwrap();
    assert!((dry.max.y - (cy + f * 2.5 / near)).abs() < 1e-9, "{dry:?}");
    // Turned through a quarter of a turn (bow on), the same hull is narrower.
    let (v, t) = block(DVec3::new(96.0, -1.3, -0.5), DVec3::new(104.0, 1.3, 1.0));
    let bow = hull_box(&spec, &pose, &v, &t, Some(0.0)).unwrap();
    assert!(
        (bow.size().x - 2.0 * f * 1.3 / 96.0).abs() < 1e-9,
        "{bow:?}"
    );
}

/// A hull alongside that reaches behind the camera keeps the box of its part in front,
/// running to the image's edge, and is flagged truncated; one wholly behind the camera or
/// outside the field of view has no box.
#[test]
fn hulls_out_of_view_are_truncated_or_have_no_box() {
    let spec = spec();
    let pose = CameraPose {
        position: DVec3::new(0.0, 0.0, 2.0),
        heading: 0.0,
        tilt: 0.0,
    };
    // Alongside to starboard, from 20 m behind to 20 m ahead.
    let (v, t) = block(DVec3::new(-20.0, -12.0, -0.5), DVec3::new(20.0, -10.0, 1.0));
    let b = hull_box(&spec, &pose, &v, &t, Some(0.0)).unwrap();
    assert!(b.truncated && b.max.x == 640.0, "{b:?}");
    // Its nearest part in view, on the near plane's edge of the field of view: the box's
    // left edge is where the far end, 20 m ahead and 10 m to starboard, projects.
    let f = spec.focal_px();
    assert!((b.min.x - (320.0 + f * 10.0 / 20.0)).abs() < 1e-9, "{b:?}");
    let (v, t) = block(DVec3::new(-30.0, -2.0, -0.5), DVec3::new(-20.0, 2.0, 1.0));
    assert_eq!(
        hull_box(&spec, &pose, &v, &t, Some(0.0)),
        None,
        "behind the camera"
    );
    let (v, t) = block(DVec3::new(10.0, 100.0, -0.5), DVec3::new(12.0, 110.0, 1.0));
    assert_eq!(
        hull_box(&spec, &pose, &v, &t, Some(0.0)),
        None,
        "far to port, out of the 60° view"
    );
    let (v, t) = block(DVec3::new(50.0, -2.0, -3.0), DVec3::new(60.0, 2.0, -1.0));
    assert_eq!(
        hull_box(&spec, &pose, &v, &t, Some(0.0)),
        None,
        "wholly under the water"
    );
}

proptest! {
    /// Whatever the pose, the box lies in the image, holds the projection of every corner
    /// above the water that is in front of the camera and in the image, and is exactly their
    /// bounds when no part is cut away.
    #[test]
    fn the_box_bounds_every_corner_in_view(
        x in -200.0f64..200.0, y in -200.0f64..200.0, heading in -7.0f64..7.0,
        length in 2.0f64..40.0, beam in 1.0f64..10.0, height in 0.5f64..20.0,
    ) {
        let spec = spec();
        let pose = CameraPose { position: DVec3::new(0.0, 0.0, 2.0), heading, tilt: 0.0 };
        let lo = DVec3::new(x, y, -1.0);
        let (v, t) = block(lo, lo + DVec3::new(length, beam, height));
        let Some(b) = hull_box(&spec, &pose, &v, &t, Some(0.0)) else {
            return Ok(());
        };
        prop_assert!(b.min.x >= 0.0 && b.min.y >= 0.0 && b.max.x <= 640.0 && b.max.y <= 480.0);
        let mut corners = Vec::new();
        for c in &v {
            let c = DVec3::new(c.x, c.y, c.z.max(0.0));
            if let Some(p) = pose.project(&spec, c) {
                if p.x >= 0.0 && p.y >= 0.0 && p.x <= 640.0 && p.y <= 480.0 {
                    prop_assert!(p.x >= b.min.x - 1e-6 && p.x <= b.max.x + 1e-6, "{p} {b:?}");
                    prop_assert!(p.y >= b.min.y - 1e-6 && p.y <= b.max.y + 1e-6, "{p} {b:?}");
                }
                corners.push(p);
            }
        }
        if !b.truncated {
            // Every corner (the clipped-at-waterline ones included) is in front and in view.
            prop_assert_eq!(corners.len(), 8);
            let lo = corners.iter().fold(DVec2::splat(f64::INFINITY), |a, p| a.min(*p));
            let hi = corners.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, p| a.max(*p));
            prop_assert!((lo - b.min).abs().max_element() < 1e-6 && (hi - b.max).abs().max_element() < 1e-6);
        }
    }
}
