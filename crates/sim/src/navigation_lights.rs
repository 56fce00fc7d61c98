//! A vessel's navigation lights (feature `render`): what a camera sees of it at night.

use aeolus_hull::HullMesh;
use aeolus_render::Lamp;
use glam::{DQuat, DVec3};

/// A hull's extents in its body frame (x forward, y port, z up from the keel), m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullExtent {
    /// Aftmost and foremost x.
    pub x: [f64; 2],
    /// Largest |y|.
    pub half_beam: f64,
    /// Highest z: the deck or the top of the superstructure.
    pub top: f64,
}

impl HullExtent {
    /// The extents of `mesh`.
    pub fn of(mesh: &HullMesh) -> Self {
        let mut e = Self {
            x: [f64::INFINITY, f64::NEG_INFINITY],
            half_beam: 0.0,
            top: f64::NEG_INFINITY,
        };
        for v in &mesh.vertices {
            e.x = [e.x[0].min(v.x), e.x[1].max(v.x)];
            e.half_beam = e.half_beam.max(v.y.abs());
            e.top = e.top.max(v.z);
        }
        e
    }

    /// Length overall, m.
    pub fn length(&self) -> f64 {
        self.x[1] - self.x[0]
    }

    /// The lamps of a power-driven vessel under way (COLREG Annex I, simplified): a white
    /// masthead light above the deck forward of amidships, the red (port, +y) and green
    /// sidelights at the bow quarters, a white stern light; for the body at `origin` turned
    /// by `rotation`, counted as the pixels of mesh `id`.
    pub fn navigation_lights(&self, origin: DVec3, rotation: DQuat, id: u32) -> Vec<Lamp> {
        let l = self.length();
        let mast = (0.12 * l).clamp(0.8, 10.0);
        let white = [6.0, 6.0, 5.5];
        let place = |x: f64, y: f64, z: f64| origin + rotation * DVec3::new(x, y, z);
        let bow = self.x[1] - 0.25 * l;
        let radius = (0.01 * l).clamp(0.08, 0.5);
        [
            (place(self.x[0] + 0.6 * l, 0.0, self.top + mast), white),
            (
                place(bow, 0.9 * self.half_beam, self.top + 0.2),
                [8.0, 0.1, 0.05],
            ),
            (
                place(bow, -0.9 * self.half_beam, self.top + 0.2),
                [0.05, 8.0, 1.0],
            ),
            (place(self.x[0] + 0.02 * l, 0.0, self.top + 0.2), white),
        ]
        .into_iter()
        .map(|(position, colour)| Lamp {
            position,
            colour,
            radius,
            id,
        })
        .collect()
    }
}
