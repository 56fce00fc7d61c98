//! The cell-skipping terrain cast against parry's own heightfield cast: the same answer, to
//! the bit, for rays of every kind over a rough island.

use aeolus_sensors::TerrainCells;
use glam::{Quat, Vec3};
use parry3d::math::Pose;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::HeightField;
use parry3d::utils::Array2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A 500 m island on a rough seabed, placed as the world places its terrain (Y-up rotated
/// to Z-up).
fn island(n: usize, rng: &mut ChaCha8Rng) -> (HeightField, Pose) {
    let mut heights = vec![0.0f32; n * n];
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (i as f32 / n as f32 - 0.5, j as f32 / n as f32 - 0.5);
            let r2 = x * x + y * y;
            // A 30 m peak over a seabed at −40 m with metre-scale roughness.
            heights[i + j * n] = -40.0 + 70.0 * (-r2 * 25.0).exp() + rng.random_range(-1.0..1.0);
        }
    }
    let field = HeightField::new(Array2::new(n, n, heights), Vec3::new(500.0, 1.0, 500.0));
    let pose = Pose::from_parts(
        Vec3::new(100.0, -50.0, 0.0),
        Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
    );
    (field, pose)
}

#[test]
fn cell_skipping_casts_equal_parry_casts() {
    // 96 cells a side (whole blocks of 8) and 132 (a partial block at the far edges).
    for n in [97, 133] {
        casts_equal_parry_casts(n);
    }
}

fn casts_equal_parry_casts(n: usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (field, pose) = island(n, &mut rng);
    let cells = TerrainCells::new(&field);
    let (mut hits, mut rays) = (0, 0);
    for k in 0..20_000 {
        let origin = Vec3::new(
            rng.random_range(-180.0..380.0),
            rng.random_range(-330.0..230.0),
            rng.random_range(-3.0..6.0),
        );
        let azimuth: f32 = rng.random_range(0.0..std::f32::consts::TAU);
        // Sonar-like rays mostly, a few steep or rising, some along the axes.
        let elevation: f32 = match k % 4 {
            0 => -4f32.to_radians(),
            1 => rng.random_range(-0.6..0.1),
            2 => rng.random_range(-0.1..0.0),
            _ => -0.07,
        };
        let azimuth = if k % 50 == 0 {
            (k / 50 % 4) as f32 * std::f32::consts::FRAC_PI_2
        } else {
            azimuth
        };
        let dir = Vec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        );
        let ray = Ray::new(origin, dir);
        let max = rng.random_range(20.0..300.0);
        let expected = field.cast_ray(&pose, &ray, max, true);
        let got = cells.cast_local_ray(&field, &ray.inverse_transform_by(&pose), max, true);
        assert_eq!(got, expected, "grid {n}, ray {k}: {ray:?}, max {max}");
        rays += 1;
        hits += usize::from(expected.is_some());
    }
    // Both outcomes are well represented, so the equality means something.
    assert!(
        hits > rays / 10 && hits < rays * 9 / 10,
        "{hits} hits of {rays}"
    );
}
