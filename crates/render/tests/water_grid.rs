//! The sea surface the camera sees against the physics' surface and eq. (31): every vertex
//! where the water surface puts it, less the Earth's curvature, out to d_H = 3570·√h.

use aeolus_ocean::{SurfaceSample, WaterSurface};
use aeolus_render::{EARTH_RADIUS, WaterGrid, curvature_drop, horizon_distance};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::{DVec2, DVec3};

/// A sea of one long-crested wave: η = a·sin(k·x), Jacobian 1 − a·k·sin(kx) (a Gerstner
/// wave's, made up: the grid only copies it).
struct Swell {
    amplitude: f64,
    k: f64,
}

impl WaterSurface for Swell {
    fn sample(&self, x: f64, _y: f64) -> SurfaceSample {
        let slope = self.amplitude * self.k * (self.k * x).cos();
        let n = DVec3::new(-slope, 0.0, 1.0).normalize();
        SurfaceSample {
            elevation: self.amplitude * (self.k * x).sin(),
            normal: n.into(),
            velocity: [0.0; 3],
            jacobian: 1.0 - self.amplitude * self.k * (self.k * x).sin(),
        }
    }
}

const SWELL: Swell = Swell {
    amplitude: 1.5,
    k: 0.05,
};

fn spec() -> CameraSpec {
    CameraSpec {
        width: 640,
        height: 480,
        fov_deg: 60.0,
        ..CameraSpec::default()
    }
}

#[test]
fn eq_31_is_the_distance_at_which_the_line_of_sight_grazes_the_earth() {
    for h in [1.0, 4.0, 25.0, 100.0] {
        // 3570·√h, to the printed constant's three figures.
        assert!((horizon_distance(h) / (3570.0 * f64::sqrt(h)) - 1.0).abs() < 2e-4);
        // The tangent from a height h: d² + R² = (R + h)², to first order in h/R.
        let exact = ((EARTH_RADIUS + h).powi(2) - EARTH_RADIUS.powi(2)).sqrt();
        assert!((horizon_distance(h) / exact - 1.0).abs() < 1e-5);
        // The surface there has dropped by the camera's height.
        assert!((curvature_drop(horizon_distance(h)) - h).abs() < 1e-9);
    }
}

#[test]
fn every_vertex_lies_on_the_surface_less_the_curvature_out_to_the_horizon() {
    let grid = WaterGrid::default();
    let level = 0.5;
    let pose = CameraPose {
        position: DVec3::new(300.0, -120.0, level + 4.0),
        heading: 2.0,
        tilt: 0.0,
    };
    let mesh = grid.mesh(&spec(), &pose, &SWELL, level);
    assert_eq!(mesh.vertices.len(), grid.rings * grid.bearings);
    assert_eq!(
        mesh.triangles.len(),
        2 * (grid.rings - 1) * (grid.bearings - 1)
    );
    assert!(
        mesh.triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < mesh.vertices.len())
    );
    let mut farthest: f64 = 0.0;
    for v in &mesh.vertices {
        let p = v.position;
        let r = DVec2::new(p.x - pose.position.x, p.y - pose.position.y).length();
        farthest = farthest.max(r);
        let s = SWELL.sample(p.x, p.y);
        assert!((p.z - (level + s.elevation - r * r / (2.0 * EARTH_RADIUS))).abs() < 1e-9);
        assert_eq!(v.jacobian, s.jacobian);
        assert!((v.normal.length() - 1.0).abs() < 1e-12 && v.normal.z > 0.0);
    }
    assert!(
        (farthest / horizon_distance(4.0) - 1.0).abs() < 1e-9,
        "{farthest}"
    );
}

#[test]
fn the_grid_spans_the_field_of_view_and_its_margins_and_smooths_only_far_normals() {
    let grid = WaterGrid::default();
    let pose = CameraPose {
        position: DVec3::new(0.0, 0.0, 3.0),
        heading: 0.3,
        tilt: 0.0,
    };
    let spec = spec();
    let mesh = grid.mesh(&spec, &pose, &SWELL, 0.0);
    let bearing = |k: usize| {
        let p = mesh.vertices[k].position;
        p.y.atan2(p.x) - pose.heading
    };
    let half = 30f64.to_radians() + grid.margin_deg.to_radians();
    assert!((bearing(0) + half).abs() < 1e-9);
    assert!((bearing(grid.bearings - 1) - half).abs() < 1e-9);
    // The nearest ring: inside where the image's lower edge meets the sea.
    let first = mesh.vertices[grid.bearings / 2].position;
    let lower_edge = 3.0 / (0.5 * spec.height as f64 / spec.focal_px());
    assert!(first.truncate().distance(pose.position.truncate()) < lower_edge);
    // Near the camera the normals are the surface's; on the last ring, level.
    let near = &mesh.vertices[grid.bearings / 2];
    let exact = DVec3::from(SWELL.sample(near.position.x, near.position.y).normal);
    assert!(
        (near.normal - exact).length() < 1e-3,
        "{:?} {exact:?}",
        near.normal
    );
    let last = &mesh.vertices[mesh.vertices.len() - 1];
    assert!(last.normal.z > 0.99999, "{:?}", last.normal);
}
