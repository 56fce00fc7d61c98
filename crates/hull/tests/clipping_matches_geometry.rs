//! Waterline clipping against hand-computed pieces, and its invariants under proptest.

use aeolus_hull::clip::{DepthTriangle, clip};
use glam::DVec3;
use proptest::prelude::*;

fn tri(points: [DVec3; 3]) -> DepthTriangle {
    // Still water at z = 0: depth = z.
    DepthTriangle {
        points,
        depths: points.map(|p| p.z),
    }
}

#[test]
fn two_corners_under_water_give_the_trapezoid() {
    // A = (0,0,−1), B = (2,0,−1), C = (0,0,1): the wet part is the trapezoid z ∈ [−1, 0]
    // of width 1 − z, area 1.5, centroid x̄ = 7/9, z̄ = −5/9 (by integration over z).
    let t = tri([
        DVec3::new(0.0, 0.0, -1.0),
        DVec3::new(2.0, 0.0, -1.0),
        DVec3::new(0.0, 0.0, 1.0),
    ]);
    let c = clip(&t);
    assert_eq!((c.wet().len(), c.dry().len()), (2, 1));
    let area: f64 = c.wet().iter().map(|p| p.area()).sum();
    let moment: DVec3 = c.wet().iter().map(|p| p.centroid() * p.area()).sum();
    assert!((area - 1.5).abs() < 1e-12);
    let centroid = moment / area;
    assert!((centroid.x - 7.0 / 9.0).abs() < 1e-12 && (centroid.z + 5.0 / 9.0).abs() < 1e-12);
    assert!((c.dry()[0].area() - 0.5).abs() < 1e-12);
}

#[test]
fn one_corner_under_water_gives_the_tip() {
    // Only A = (0,0,−2) is wet; the edges to B = (2,0,2) and C = (−2,0,2) cross z = 0 at
    // (1,0,0) and (−1,0,0): a wet triangle of area 2, centroid (0, 0, −2/3).
    let t = tri([
        DVec3::new(0.0, 0.0, -2.0),
        DVec3::new(2.0, 0.0, 2.0),
        DVec3::new(-2.0, 0.0, 2.0),
    ]);
    let c = clip(&t);
    assert_eq!((c.wet().len(), c.dry().len()), (1, 2));
    let wet = c.wet()[0];
    assert!((wet.area() - 2.0).abs() < 1e-12);
    assert!((wet.centroid() - DVec3::new(0.0, 0.0, -2.0 / 3.0)).length() < 1e-12);
    assert!((wet.centroid_depth() + 2.0 / 3.0).abs() < 1e-12);
}

#[test]
fn the_centre_of_pressure_is_the_pressure_weighted_centroid() {
    // Vertical right triangle with its top edge at the surface: pressure ∝ depth.
    let t = tri([
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, -3.0),
    ]);
    // Independent: midpoint rule on a fine grid of the triangle.
    let n = 1000;
    let (mut w, mut m) = (0.0, DVec3::ZERO);
    for i in 0..n {
        for j in 0..n - i {
            let (u, v) = (
                (i as f64 + 1.0 / 3.0) / n as f64,
                (j as f64 + 1.0 / 3.0) / n as f64,
            );
            let p = DVec3::new(u, 0.0, -3.0 * v);
            w += -p.z;
            m += p * -p.z;
        }
    }
    let expected = m / w;
    assert!(
        (t.centre_of_pressure() - expected).length() < 2e-3,
        "{:?} vs {expected:?}",
        t.centre_of_pressure()
    );
}

proptest! {
    #[test]
    fn pieces_tile_the_triangle_and_stay_on_their_side(
        coords in proptest::array::uniform9(-5.0f64..5.0),
    ) {
        let p = [
            DVec3::new(coords[0], coords[1], coords[2]),
            DVec3::new(coords[3], coords[4], coords[5]),
            DVec3::new(coords[6], coords[7], coords[8]),
        ];
        let t = tri(p);
        prop_assume!(t.area() > 1e-6);
        let c = clip(&t);
        let total: f64 = c.wet().iter().chain(c.dry()).map(|q| q.area()).sum();
        prop_assert!((total - t.area()).abs() < 1e-9 * (1.0 + t.area()));
        for q in c.wet() {
            prop_assert!(q.points.iter().all(|v| v.z <= 1e-9));
            prop_assert!(q.depths.iter().zip(&q.points).all(|(d, v)| (d - v.z).abs() < 1e-9));
        }
        for q in c.dry() {
            prop_assert!(q.points.iter().all(|v| v.z >= -1e-9));
        }
        // Every piece keeps the parent's orientation.
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        for q in c.wet().iter().chain(c.dry()) {
            let m = (q.points[1] - q.points[0]).cross(q.points[2] - q.points[0]);
            prop_assert!(m.dot(n) >= -1e-12);
        }
    }
}
