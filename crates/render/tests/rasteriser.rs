//! The offscreen rasteriser (feature `gpu`) against the projection and the closed forms:
//! the pixels a vessel fills match the box of its projected hull, a vessel hidden behind
//! another, under the water, behind a wave's crest or beyond the fog's visibility has no
//! label, the horizon lies where eq. (31) puts it, and the same scene gives the same image
//! bit for bit (on Mesa's software Vulkan where there is no GPU).
#![cfg(feature = "gpu")]

use aeolus_ocean::{FlatWater, OceanParams, SurfaceSample, WaterSurface};
use aeolus_render::{
    Atmosphere, Mesh, Rasteriser, SEA_COLOUR, SEA_ID, Scene, Sea, WaterGrid, horizon_dip, hull_box,
    labels,
};
use aeolus_sensors::{CameraPose, CameraSpec, Weather};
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
        tilt: 0.0,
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

/// Still water at level 0.
const FLAT: FlatWater = FlatWater {
    level: 0.0,
    velocity: [0.0; 3],
};

/// `meshes` on `surface` (or still water) under `weather`.
fn scene<'a>(
    meshes: &'a [Mesh<'a>],
    surface: &'a dyn WaterSurface,
    weather: &Weather,
) -> Scene<'a> {
    Scene {
        meshes,
        lamps: &[],
        sea: Some(Sea {
            surface,
            level: 0.0,
            colour: SEA_COLOUR,
            grid: WaterGrid::default(),
        }),
        atmosphere: Atmosphere::from_weather(weather),
        seed: 0,
    }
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
    for (range, left, length) in [(80.0, 3.0, 8.0), (150.0, -20.0, 12.0), (40.0, 6.0, 8.0)] {
        let (v, t) = vessel(range, left, length, 2.6, -0.6, 1.4);
        let meshes = [Mesh {
            vertices: &v,
            triangles: &t,
            colour: [0.8, 0.8, 0.75],
            id: 7,
        }];
        let scene = scene(&meshes, &FLAT, &Weather::default());
        let frame = r.render(&pose(), &scene).unwrap();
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
        let found = labels(&spec, &pose(), &scene, &frame);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].bbox, projected);
    }
}

#[test]
fn a_vessel_hidden_behind_another_or_under_the_water_has_no_label() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    let weather = Weather::default();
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
    let s = scene(&meshes, &FLAT, &weather);
    let frame = r.render(&pose(), &s).unwrap();
    let found = labels(&spec, &pose(), &s, &frame);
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
    let s = scene(&meshes, &FLAT, &weather);
    let frame = r.render(&pose(), &s).unwrap();
    let found = labels(&spec, &pose(), &s, &frame);
    assert_eq!(
        found.iter().map(|l| l.id).collect::<Vec<_>>(),
        [1, 2],
        "{found:?}"
    );
}

/// A long-crested swell across the camera's axis: one crest of `height` m, `at` m ahead
/// of the camera, a Gaussian of `width` m across.
struct Ridge {
    height: f64,
    at: f64,
    width: f64,
}

impl WaterSurface for Ridge {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        let p = pose();
        let (s, c) = p.heading.sin_cos();
        let along = c * (x - p.position.x) + s * (y - p.position.y) - self.at;
        let elevation = self.height * (-(along / self.width).powi(2)).exp();
        let slope = -2.0 * along / (self.width * self.width) * elevation;
        let n = DVec3::new(-slope * c, -slope * s, 1.0).normalize();
        SurfaceSample {
            elevation,
            normal: n.into(),
            velocity: [0.0; 3],
            jacobian: 1.0,
        }
    }
}

#[test]
fn a_vessel_behind_a_wave_crest_has_no_label_and_is_seen_over_a_lower_one() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    // The camera 2 m up; a boat 1.4 m high 150 m off; a crest 40 m ahead. The line from
    // the camera to the boat's top passes 40 m ahead at 2 − 0.6·40/150 = 1.84 m.
    let (v, t) = vessel(150.0, 0.0, 8.0, 2.6, -0.6, 1.4);
    let meshes = [Mesh {
        vertices: &v,
        triangles: &t,
        colour: [0.8, 0.8, 0.75],
        id: 5,
    }];
    for (height, seen) in [(2.5, false), (1.0, true), (0.0, true)] {
        let ridge = Ridge {
            height,
            at: 40.0,
            width: 6.0,
        };
        let s = scene(&meshes, &ridge, &Weather::default());
        let frame = r.render(&pose(), &s).unwrap();
        let found = labels(&spec, &pose(), &s, &frame);
        assert_eq!(!found.is_empty(), seen, "crest {height} m: {found:?}");
        // The crest itself is sea.
        assert!(frame.ids.contains(&SEA_ID));
    }
}

#[test]
fn the_horizon_lies_where_eq_31_puts_it() {
    // 100 m up with a narrow lens, the horizon dips √(2h/R) = 5.6 mrad, 20 pixels (a flat
    // sea out to d_H would dip h/d_H, half that).
    let spec = CameraSpec {
        width: 64,
        height: 96,
        fov_deg: 1.0,
        ..CameraSpec::default()
    };
    let f = spec.focal_px();
    for (height, tilt) in [
        (4.0, 0.0),
        (30.0, 0.0),
        (100.0, 0.0),
        (30.0, 0.003),
        (100.0, -0.002),
    ] {
        let pose = CameraPose {
            position: DVec3::new(0.0, 0.0, height),
            heading: 1.0,
            tilt,
        };
        let weather = Weather::default();
        let s = scene(&[], &FLAT, &weather);
        let frame = Rasteriser::new(&spec).unwrap().render(&pose, &s).unwrap();
        // Tilted down by τ, the camera sees the horizon's dip √(2h/R) at τ less (in the
        // middle column; a tilted camera's horizon bows away from it toward the edges).
        let expected = 0.5 * spec.height as f64 + f * (horizon_dip(height) - tilt).tan();
        let columns: &[u32] = if tilt == 0.0 {
            &[0, spec.width / 2, spec.width - 1]
        } else {
            &[spec.width / 2]
        };
        for &u in columns {
            // The first sea pixel down the column: its top edge is the horizon's row.
            let row = (0..spec.height)
                .find(|&v| frame.ids[(v * spec.width + u) as usize] == SEA_ID)
                .unwrap() as f64;
            assert!(
                (row - expected).abs() <= 1.0,
                "h = {height} m, tilt {tilt}, column {u}: the horizon at row {row}, eq. (31) puts it at {expected:.2}"
            );
            assert!(
                (0..row as u32).all(|v| frame.ids[(v * spec.width + u) as usize] == 0),
                "sky above it"
            );
        }
    }
}

#[test]
fn a_tilted_camera_draws_a_vessel_in_the_box_of_its_projected_hull() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    // 40 m up, looking down 25° at a boat 86 m ahead (where the axis meets the sea).
    let pose = CameraPose {
        position: DVec3::new(0.0, 0.0, 40.0),
        heading: 0.3,
        tilt: 25f64.to_radians(),
    };
    let range = 40.0 / 25f64.to_radians().tan();
    let (s, c) = pose.heading.sin_cos();
    let (v, t) = block(DVec3::new(-4.0, -1.3, -0.6), DVec3::new(4.0, 1.3, 1.4));
    let v: Vec<DVec3> = v
        .into_iter()
        .map(|p| {
            DVec3::new(
                range * c + c * p.x - s * p.y,
                range * s + s * p.x + c * p.y,
                p.z,
            )
        })
        .collect();
    let meshes = [Mesh {
        vertices: &v,
        triangles: &t,
        colour: [0.8, 0.8, 0.75],
        id: 4,
    }];
    let scene = scene(&meshes, &FLAT, &Weather::default());
    let frame = r.render(&pose, &scene).unwrap();
    let drawn = pixel_box(&frame.ids, spec.width, 4).unwrap();
    let projected = hull_box(&spec, &pose, &v, &t, Some(0.0)).unwrap();
    let expected = [
        projected.min.x,
        projected.min.y,
        projected.max.x,
        projected.max.y,
    ];
    for k in 0..4 {
        assert!(
            (drawn[k] - expected[k]).abs() <= 1.0,
            "drawn {drawn:?}, projected {expected:?}"
        );
    }
    // It is near the image's centre, where the tilted axis points.
    let centre = 0.5 * (projected.min + projected.max);
    assert!(
        (centre.y - 0.5 * spec.height as f64).abs() < 10.0,
        "{centre}"
    );
}

#[test]
fn the_fog_hides_a_vessel_beyond_its_visibility() {
    let spec = spec();
    let mut r = Rasteriser::new(&spec).unwrap();
    let fog = Weather {
        fog_visibility: 100.0,
        ..Weather::default()
    };
    for (range, labelled) in [(60.0, true), (90.0, true), (130.0, false)] {
        let (v, t) = vessel(range, 0.0, 8.0, 2.6, -0.6, 1.4);
        let meshes = [Mesh {
            vertices: &v,
            triangles: &t,
            colour: [0.9, 0.2, 0.1],
            id: 3,
        }];
        let s = scene(&meshes, &FLAT, &fog);
        let frame = r.render(&pose(), &s).unwrap();
        // Drawn either way (its pixels are in the id image), labelled only while its
        // contrast e^{−3.912·d/V} is at least 2 %.
        assert!(frame.ids.contains(&3));
        let found = labels(&spec, &pose(), &s, &frame);
        assert_eq!(!found.is_empty(), labelled, "{range} m: {found:?}");
        if let Some(l) = found.first() {
            assert!((l.contrast - fog.contrast(l.distance)).abs() < 1e-12);
        }
    }
    // Far beyond it, the vessel's pixels are the fog's colour, as the sky's at the horizon.
    let (v, t) = vessel(600.0, 0.0, 30.0, 8.0, -1.0, 12.0);
    let meshes = [Mesh {
        vertices: &v,
        triangles: &t,
        colour: [0.9, 0.2, 0.1],
        id: 3,
    }];
    let s = scene(&meshes, &FLAT, &fog);
    let frame = r.render(&pose(), &s).unwrap();
    let k = frame.ids.iter().position(|&i| i == 3).unwrap();
    let vessel_px = &frame.rgba[4 * k..4 * k + 3];
    let sky_px = &frame.rgba[4 * (k - 3 * spec.width as usize)..][..3];
    for c in 0..3 {
        assert!(
            (i32::from(vessel_px[c]) - i32::from(sky_px[c])).abs() <= 2,
            "vessel {vessel_px:?}, sky above it {sky_px:?}"
        );
    }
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
    // A wind sea at the camera (the compact sea: three cascades, built in a blink).
    let params = OceanParams {
        wind_speed: 10.0,
        fetch: 5_000.0,
        ..OceanParams::default()
    }
    .compact();
    let mut ocean = aeolus_ocean::Ocean::new(&params).unwrap();
    ocean.synthesize(12.5);
    let weather = Weather {
        time_of_day: 17.0,
        cloud_cover: 0.3,
        ..Weather::default()
    };
    let s = scene(&meshes, &ocean, &weather);
    let a = Rasteriser::new(&spec).unwrap().render(&pose(), &s).unwrap();
    let b = Rasteriser::new(&spec).unwrap().render(&pose(), &s).unwrap();
    assert!(a == b, "two renders of one scene differ");
    // Sky at the top, sea at the bottom, the vessel between.
    assert_eq!(a.ids[5], 0);
    assert_eq!(*a.ids.last().unwrap(), SEA_ID);
    assert!(a.ids.contains(&1));
    // The sea is not one colour: waves, reflections.
    let bottom = &a.rgba[4 * (spec.width * (spec.height - 40)) as usize..];
    let first = &bottom[..3];
    assert!(bottom.chunks_exact(4).any(|p| &p[..3] != first));
}

#[test]
fn bad_meshes_are_refused_with_what_is_wrong() {
    let spec = spec();
    let (v, _) = vessel(70.0, 4.0, 8.0, 2.6, -0.6, 1.4);
    let mut r = Rasteriser::new(&spec).unwrap();
    let bad = [Mesh {
        vertices: &v,
        triangles: &[[0, 1, 99]],
        colour: [1.0; 3],
        id: 1,
    }];
    let err = r
        .render(&pose(), &scene(&bad, &FLAT, &Weather::default()))
        .unwrap_err();
    assert!(err.to_string().contains("vertex 99"), "{err}");
    let sea_id = [Mesh {
        vertices: &v,
        triangles: &[[0, 1, 2]],
        colour: [1.0; 3],
        id: SEA_ID,
    }];
    let err = r
        .render(&pose(), &scene(&sea_id, &FLAT, &Weather::default()))
        .unwrap_err();
    assert!(err.to_string().contains("the sea's"), "{err}");
}
