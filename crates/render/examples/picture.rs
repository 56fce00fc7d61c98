//! A picture from the rasteriser: the built-in vessels floating at their equilibrium
//! drafts in still water, seen from the paper's forward camera on a motorboat, with their
//! label boxes drawn in.
//!
//! cargo run --release -p aeolus-render --features gpu --example picture -- frame.png

use std::path::Path;

use aeolus_hull::hydrostatics::equilibrium_draft;
use aeolus_hull::{HullForceParams, Vessel};
use aeolus_ocean::FlatWater;
use aeolus_render::{Atmosphere, Mesh, Rasteriser, SEA_COLOUR, Scene, Sea, WaterGrid, labels};
use aeolus_sensors::{CameraPose, CameraSpec, Weather};
use glam::{DQuat, DVec3};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "frame.png".into());
    let spec = CameraSpec {
        width: 640,
        height: 480,
        fov_deg: 50.0,
        ..CameraSpec::default()
    };
    let camera = CameraPose::mounted(&spec, DVec3::new(0.0, 0.0, 0.3), 0.0);
    // (vessel, east m, north m, heading degrees, colour)
    let placed = [
        ("motorboat", 22.0, 5.0, 200.0, [0.85, 0.85, 0.8]),
        ("workboat", 40.0, -9.0, 120.0, [0.8, 0.35, 0.1]),
        ("ferry", 110.0, 22.0, 80.0, [0.9, 0.9, 0.92]),
        ("cargo", 170.0, -38.0, 20.0, [0.25, 0.3, 0.45]),
    ];
    let hulls = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hulls");
    let mut meshes = Vec::new();
    for (name, east, north, heading, colour) in placed {
        let vessel = Vessel::load(&hulls.join(format!("{name}.toml")))?;
        let draft = equilibrium_draft(&vessel.mesh, vessel.spec.mass, &HullForceParams::default())?;
        let turn = DQuat::from_rotation_z(f64::to_radians(heading));
        let vertices: Vec<DVec3> = vessel
            .mesh
            .vertices
            .iter()
            .map(|&v| DVec3::new(east, north, -draft) + turn * v)
            .collect();
        meshes.push((vertices, vessel.mesh.triangles.clone(), colour));
    }
    let meshes: Vec<Mesh<'_>> = meshes
        .iter()
        .enumerate()
        .map(|(k, (v, t, colour))| Mesh {
            vertices: v,
            triangles: t,
            colour: *colour,
            id: k as u32 + 1,
        })
        .collect();
    let still = FlatWater::default();
    let scene = Scene {
        meshes: &meshes,
        lamps: &[],
        sea: Some(Sea {
            surface: &still,
            level: 0.0,
            colour: SEA_COLOUR,
            grid: WaterGrid::default(),
        }),
        atmosphere: Atmosphere::from_weather(&Weather::default()),
        seed: 0,
    };
    let mut rasteriser = Rasteriser::new(&spec)?;
    let frame = rasteriser.render(&camera, &scene)?;
    let found = labels(&spec, &camera, &scene, &frame);
    let mut rgb = frame.rgb();
    for label in &found {
        let (lo, hi) = (label.bbox.min.as_uvec2(), label.bbox.max.as_uvec2());
        let (x1, y1) = (hi.x.min(spec.width - 1), hi.y.min(spec.height - 1));
        for x in lo.x..=x1 {
            for y in [lo.y, y1] {
                rgb[3 * (y * spec.width + x) as usize..][..3].copy_from_slice(&[255, 210, 0]);
            }
        }
        for y in lo.y..=y1 {
            for x in [lo.x, x1] {
                rgb[3 * (y * spec.width + x) as usize..][..3].copy_from_slice(&[255, 210, 0]);
            }
        }
        println!(
            "vessel {}: box {:.1?}–{:.1?}{}, {} pixels seen",
            placed[label.id as usize - 1].0,
            label.bbox.min,
            label.bbox.max,
            if label.bbox.truncated {
                " (truncated)"
            } else {
                ""
            },
            label.visible_pixels
        );
    }
    let file = std::io::BufWriter::new(std::fs::File::create(&out)?);
    let mut encoder = png::Encoder::new(file, spec.width, spec.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(&rgb)?;
    println!("wrote {out} on {}", rasteriser.adapter());
    Ok(())
}
