//! The paper's Fig. 3 as a sheet of twelve frames: a TMA sea (U10 = 10 m/s, F = 5 km) at
//! dawn, midday and evening (columns) under a clear sky, an overcast, an overcast with
//! rain and light fog, and an overcast with snow and heavy fog (rows), with three of the
//! built-in vessels floating on it. As in the paper, the dawn frames look the other way.
//!
//! cargo run --release -p aeolus-render --features gpu --example sheet -- sheet.png

use std::path::Path;
use std::time::Instant;

use aeolus_hull::hydrostatics::equilibrium_draft;
use aeolus_hull::{HullForceParams, Vessel};
use aeolus_ocean::{Ocean, OceanParams, WaterSurface};
use aeolus_render::{Atmosphere, Mesh, Rasteriser, SEA_COLOUR, Scene, Sea, WaterGrid};
use aeolus_sensors::{CameraPose, CameraSpec, Weather};
use glam::{DQuat, DVec3};

const TILE: (u32, u32) = (320, 240);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "sheet.png".into());
    let spec = CameraSpec {
        width: TILE.0,
        height: TILE.1,
        fov_deg: 60.0,
        ..CameraSpec::default()
    };
    let params = OceanParams {
        wind_speed: 10.0,
        fetch: 5_000.0,
        ..OceanParams::default()
    };
    let mut ocean = Ocean::new(&params)?;
    ocean.synthesize(40.0);
    let weathers = [
        ("clear", 0.0, 0.0, 0.0, 20_000.0),
        ("overcast", 1.0, 0.0, 0.0, 20_000.0),
        ("rain, light fog", 1.0, 0.6, 0.0, 1_500.0),
        ("snow, heavy fog", 1.0, 0.0, 0.7, 350.0),
    ];
    // (name, local solar time, camera heading: east at dawn, west after)
    let times = [
        ("dawn", 6.4, 0.0),
        ("midday", 12.0, std::f64::consts::PI),
        ("evening", 17.6, std::f64::consts::PI),
    ];
    let hulls = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hulls");
    let mut rasteriser = Rasteriser::new(&spec)?;
    let (w, h) = (TILE.0 * times.len() as u32, TILE.1 * weathers.len() as u32);
    let mut sheet = vec![0u8; (3 * w * h) as usize];
    let mut total = 0.0;
    for (row, (name, cloud, rain, snow, visibility)) in weathers.iter().enumerate() {
        for (column, (time_name, time, heading)) in times.iter().enumerate() {
            let weather = Weather {
                fog_visibility: *visibility,
                rain: *rain,
                snow: *snow,
                cloud_cover: *cloud,
                time_of_day: *time,
            };
            let camera = CameraPose {
                position: DVec3::new(0.0, 0.0, 3.0),
                heading: *heading,
                tilt: 0.0,
            };
            // (vessel, metres ahead, metres to port, heading relative to the camera's, colour)
            let placed = [
                ("workboat", 28.0, -9.0, 130.0, [0.8, 0.35, 0.1]),
                ("ferry", 90.0, 22.0, 70.0, [0.9, 0.9, 0.92]),
                ("cargo", 260.0, -60.0, 20.0, [0.25, 0.3, 0.45]),
            ];
            let mut owned = Vec::new();
            for (vessel, ahead, left, turn, colour) in placed {
                let v = Vessel::load(&hulls.join(format!("{vessel}.toml")))?;
                let draft = equilibrium_draft(&v.mesh, v.spec.mass, &HullForceParams::default())?;
                let (s, c) = heading.sin_cos();
                let at = DVec3::new(c * ahead - s * left, s * ahead + c * left, 0.0);
                let heave = ocean.elevation(at.x, at.y);
                let rotation = DQuat::from_rotation_z(heading + f64::to_radians(turn));
                let vertices: Vec<DVec3> = v
                    .mesh
                    .vertices
                    .iter()
                    .map(|&p| at + DVec3::new(0.0, 0.0, heave - draft) + rotation * p)
                    .collect();
                owned.push((vertices, v.mesh.triangles.clone(), colour));
            }
            let meshes: Vec<Mesh<'_>> = owned
                .iter()
                .enumerate()
                .map(|(k, (v, t, colour))| Mesh {
                    vertices: v,
                    triangles: t,
                    colour: *colour,
                    id: k as u32 + 1,
                })
                .collect();
            let scene = Scene {
                meshes: &meshes,
                lamps: &[],
                sea: Some(Sea {
                    surface: &ocean,
                    level: 0.0,
                    colour: SEA_COLOUR,
                    grid: WaterGrid::default(),
                }),
                atmosphere: Atmosphere::from_weather(&weather),
                seed: (row * times.len() + column) as u64,
            };
            let started = Instant::now();
            let frame = rasteriser.render(&camera, &scene)?;
            let ms = started.elapsed().as_secs_f64() * 1e3;
            total += ms;
            println!("{name}, {time_name}: {ms:.1} ms");
            for y in 0..TILE.1 {
                for x in 0..TILE.0 {
                    let src = 4 * (y * TILE.0 + x) as usize;
                    let (sx, sy) = (column as u32 * TILE.0 + x, row as u32 * TILE.1 + y);
                    let dst = 3 * (sy * w + sx) as usize;
                    sheet[dst..dst + 3].copy_from_slice(&frame.rgba[src..src + 3]);
                }
            }
        }
    }
    let file = std::io::BufWriter::new(std::fs::File::create(&out)?);
    let mut encoder = png::Encoder::new(file, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&sheet)?;
    println!(
        "wrote {out} on {}: {:.1} ms a {}×{} frame on average",
        rasteriser.adapter(),
        total / 12.0,
        TILE.0,
        TILE.1
    );
    Ok(())
}
