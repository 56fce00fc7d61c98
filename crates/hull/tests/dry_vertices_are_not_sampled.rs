//! The hull forces skip the water queries under vertices that lie above the surface's
//! ceiling (`WaterSurface::ceiling`) on every triangle they belong to: the wrench is the one
//! sampling every vertex gives, and the deck is not sampled.

use aeolus_hull::{BodyState, HullForceParams, HullForces, HullMesh, HullShape, Resolution, Wind};
use aeolus_ocean::{Ocean, OceanParams, SurfacePoint, SurfaceSample, WaterSurface};
use glam::{DQuat, DVec3};

fn boat() -> HullMesh {
    HullShape::PlaningV {
        length: 8.0,
        beam: 2.6,
        depth: 1.4,
        deadrise_deg: 20.0,
    }
    .mesh(Resolution {
        stations: 16,
        section_points: 20,
    })
    .unwrap()
}

/// The same surface without a ceiling: every vertex is sampled.
struct Unbounded<'a>(&'a Ocean);

impl WaterSurface for Unbounded<'_> {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.0.sample(x, y)
    }
    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        self.0.surface_points(points, out);
    }
}

#[test]
fn skipping_dry_vertices_leaves_the_wrench_as_sampling_every_one() {
    let mut ocean = Ocean::new(&OceanParams {
        seed: 4,
        ..OceanParams::default().compact()
    })
    .unwrap();
    let mesh = boat();
    let cog = DVec3::new(-0.4, 0.0, 0.55);
    let wind = Wind {
        speed: 6.0,
        direction: 0.3,
    };
    let params = HullForceParams::default();
    let mut skipped = 0;
    let (mut forces, mut every) = (HullForces::new(), HullForces::new());
    for k in 0..40 {
        // Steps across a centred update interval: leads from −0.1 s to +0.08 s.
        ocean.step_to(3.0 + 0.02 * k as f64);
        let state = BodyState {
            position: DVec3::new(
                13.0 * k as f64 - 200.0,
                7.0 * k as f64,
                -0.45 + 0.01 * (k % 7) as f64,
            ),
            orientation: DQuat::from_rotation_z(0.4 * k as f64)
                * DQuat::from_rotation_x(0.08 * ((k % 5) as f64 - 2.0))
                * DQuat::from_rotation_y(0.05 * ((k % 3) as f64 - 1.0)),
            linear_velocity: DVec3::new(6.0, 0.5, 0.1),
            angular_velocity: DVec3::new(0.05, -0.02, 0.1),
        };
        let w = forces.compute(&mesh, cog, 8.0, &state, &ocean, &wind, &params);
        let all = every.compute(&mesh, cog, 8.0, &state, &Unbounded(&ocean), &wind, &params);
        assert_eq!(every.sampled_vertices(), mesh.vertices.len());
        skipped += mesh.vertices.len() - forces.sampled_vertices();
        // The inversions start from other guesses (their neighbours in the query differ), so
        // the samples agree to within the inversion's tolerance, not bit for bit.
        for (part, a, b) in [
            ("total", w.total, all.total),
            ("buoyancy", w.buoyancy, all.buoyancy),
            ("aero", w.aero, all.aero),
        ] {
            let scale = all.total.force.length().max(1e3);
            let (df, dt) = ((a.force - b.force).length(), (a.torque - b.torque).length());
            assert!(
                df < 1e-3 * scale && dt < 1e-3 * 8.0 * scale,
                "{k} {part}: {a:?} against {b:?}"
            );
        }
        assert!(
            (w.wetted_area - all.wetted_area).abs() < 1e-3 * all.wetted_area,
            "{k}"
        );
    }
    // The deck and the upper topsides: about a third of the vertices, on average.
    let mean = skipped as f64 / 40.0 / mesh.vertices.len() as f64;
    println!("skipped {:.0} % of the vertices", 100.0 * mean);
    assert!(mean > 0.2, "skipped {mean}");
}
