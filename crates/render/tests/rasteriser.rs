//! The offscreen rasteriser (feature `gpu`) against the projection: the pixels a vessel
//! fills match the box of its projected hull, a hidden vessel has no label, and the same
//! scene gives the same image bit for bit (on Mesa's software Vulkan where there is no GPU).
#![cfg(feature = "gpu")]

use aeolus_render::{Lighting, Mesh, Rasteriser, hull_box, labels};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::DVec3;

mod common;
use common::block;

fn spec() -> CameraSpec {
    CameraSpec {
        width: 320,
        height: 240,
        fov_deg: 40.0,
        ..CameraSpec::default()
    }
}

fn pose() -> CameraPose {
    CameraPose {
        position: DVec3::new(1000.0, -2000.0, 2.0),
        heading: 0.4,
    }
}

/// A point `ahead` m along the camera's axis and `left` m to its port, at height `z`.
fn ahead(ahead: f64, left: f64, z: f64) -> DVec3 {
    let p = pose();
    let (s, c) = p.heading.sin_cos();
    DVec3::new(
        p.position.x + c * ahead - s * left,
        p.position.y + s * ahead + c * left,
        z,
    )
}

/// The block of `length` × `beam` m (along × across the camera's axis), from `keel` to
/// `deck` m, centred `range` m ahead and `left` m to port.
fn vessel(
    range: f64,
    left: f64,
    length: f64,
    beam: f64,
    keel: f64,
    deck: f64,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let (v, t) = block(
        DVec3::new(-0.5 * beam, -0.5 * length, keel),
        DVec3::new(0.5 * beam, 0.5 * length, deck),
    );
    let v = v
        .into_iter()
        .map(|p| ahead(range + p.x, left + p.y, p.z))
        .collect();
    (v, t)
}

/// The box of the pixels of `id` in the id image: [u_min, v_min, u_max, v_max] with the
/// maxima one past the last pixel.
fn pixel_box(ids: &[u32], width: u32, id: u32) -> Option<[f64; 4]> {
    let mut b: Option<[f64; 4]> = None;
    for (k, _) in ids.iter().enumerate().filter(|&(_, &i)| i == id) {
        let (u, v) = ((k as u32 % width) as f64, (k as u32 / width) as f64);
        b = Some(match b {
            None => [u, v, u + 1.0, v + 1.0],
            Some([a, c, d, e]) => [a.min(u), c.min(v), d.max(u + 1.0), e.max(v + 1.0)],
        });
    }
    b
}

#[test]
fn a_vessel_fills_the_box_of_its_projected_hull_within_a_pixel() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    println!("adapter: {}", r.adapter());
    let lighting = Lighting::default();
    for (range, left, length) in [(80.0, 3.0, 8.0), (150.0, -20.0, 12.0), (40.0, 6.0, 8.0)] {
        let (v, t) = vessel(range, left, length, 2.6, -0.6, 1.4);
        let meshes = [Mesh {
            vertices: &v,
            triangles: &t,
            colour: [0.8, 0.8, 0.75],
            id: 7,
        }];
        let frame = r.render(&pose(), &meshes, &lighting).unwrap();
        let drawn = pixel_box(&frame.ids, spec.width, 7).unwrap();
        let projected = hull_box(&spec, &pose(), &v, &t, Some(0.0)).unwrap();
        let expected = [
            projected.min.x,
            projected.min.y,
            projected.max.x,
            projected.max.y,
        ];
        for k in 0..4 {
            assert!(
                (drawn[k] - expected[k]).abs() <= 1.0,
                "range {range}: drawn {drawn:?}, projected {expected:?}"
            );
        }
        let found = labels(&spec, &pose(), &meshes, &lighting, &frame);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].bbox, projected);
    }
}

#[test]
fn a_vessel_hidden_behind_another_or_under_the_water_has_no_label() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    let lighting = Lighting::default();
    let (near_v, near_t) = vessel(60.0, 0.0, 20.0, 4.0, -1.0, 4.0);
    let (far_v, far_t) = vessel(200.0, 0.0, 8.0, 2.6, -0.6, 1.4);
    let (sunk_v, sunk_t) = vessel(90.0, 15.0, 8.0, 2.6, -3.0, -0.5);
    let meshes = [
        Mesh {
            vertices: &near_v,
            triangles: &near_t,
            colour: [0.7, 0.2, 0.2],
            id: 1,
        },
        Mesh {
            vertices: &far_v,
            triangles: &far_t,
            colour: [0.2, 0.7, 0.2],
            id: 2,
        },
        Mesh {
            vertices: &sunk_v,
            triangles: &sunk_t,
            colour: [0.2, 0.2, 0.7],
            id: 3,
        },
    ];
    let frame = r.render(&pose(), &meshes, &lighting).unwrap();
    let found = labels(&spec, &pose(), &meshes, &lighting, &frame);
    assert_eq!(
        found.iter().map(|l| l.id).collect::<Vec<_>>(),
        [1],
        "{found:?}"
    );
    // Moved out from behind it (60 m to port, 17° off the axis, inside the 20° half-field),
    // the far vessel is seen.
    let (far_v, far_t) = vessel(200.0, 60.0, 8.0, 2.6, -0.6, 1.4);
    let meshes = [
        meshes[0],
        Mesh {
            vertices: &far_v,
            triangles: &far_t,
            colour: [0.2, 0.7, 0.2],
            id: 2,
        },
    ];
    let frame = r.render(&pose(), &meshes, &lighting).unwrap();
    let found = labels(&spec, &pose(), &meshes, &lighting, &frame);
    assert_eq!(
        found.iter().map(|l| l.id).collect::<Vec<_>>(),
        [1, 2],
        "{found:?}"
    );
}

#[test]
fn the_same_scene_renders_the_same_image_bit_for_bit() {
    let spec = spec();
    let (v, t) = vessel(70.0, 4.0, 8.0, 2.6, -0.6, 1.4);
    let meshes = [Mesh {
        vertices: &v,
        triangles: &t,
        colour: [0.8, 0.8, 0.75],
        id: 1,
    }];
    let lighting = Lighting::default();
    let a = Rasteriser::new(&spec)
        .unwrap()
        .render(&pose(), &meshes, &lighting)
        .unwrap();
    let b = Rasteriser::new(&spec)
        .unwrap()
        .render(&pose(), &meshes, &lighting)
        .unwrap();
    assert_eq!(a, b);
    // Sky above the horizon, water below it (their colours to the 8-bit step), the vessel
    // between.
    let near = |u: u32, v: u32, colour: [f32; 3]| {
        let px = &a.rgba[4 * (v * spec.width + u) as usize..][..3];
        px.iter()
            .zip(colour)
            .all(|(&p, c)| (f32::from(p) - 255.0 * c).abs() <= 1.0)
    };
    assert!(near(5, 5, lighting.sky), "sky");
    let lit = lighting.ambient + (1.0 - lighting.ambient) * lighting.sun.z as f32;
    assert!(near(5, 235, lighting.water.map(|c| c * lit)), "water");
    assert!(a.ids.contains(&1));
    let bad = [Mesh {
        vertices: &v,
        triangles: &[[0, 1, 99]],
        colour: [1.0; 3],
        id: 1,
    }];
    let err = Rasteriser::new(&spec)
        .unwrap()
        .render(&pose(), &bad, &lighting)
        .unwrap_err();
    assert!(err.to_string().contains("vertex 99"), "{err}");
}
