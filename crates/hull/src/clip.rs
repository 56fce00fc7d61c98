//! Waterline clipping: a triangle with vertex depths split into its submerged and emerged
//! parts, each a list of at most two triangles (the three cases of the paper's Fig. 7).

use glam::DVec3;

/// A (sub-)triangle with the depth of each corner below the local water surface
/// (z − η: negative under water).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DepthTriangle {
    /// Corners, world frame, m.
    pub points: [DVec3; 3],
    /// z − η at each corner, m.
    pub depths: [f64; 3],
}

impl DepthTriangle {
    /// Area, m².
    pub fn area(&self) -> f64 {
        let [a, b, c] = self.points;
        0.5 * (b - a).cross(c - a).length()
    }

    /// Centroid C, m.
    pub fn centroid(&self) -> DVec3 {
        // × ⅓ rather than ÷ 3: one multiplication a component instead of a division.
        (self.points[0] + self.points[1] + self.points[2]) * (1.0 / 3.0)
    }

    /// Depth at the centroid, C_h, m (depth is linear over the triangle).
    pub fn centroid_depth(&self) -> f64 {
        (self.depths[0] + self.depths[1] + self.depths[2]) * (1.0 / 3.0)
    }

    /// Centre of pressure of a hydrostatic pressure linear over the triangle and zero at
    /// zero depth: ∫ p·r dA / ∫ p dA = (Σp_i·Σr_i + Σ p_i·r_i) / (4·Σp_i), from
    /// ∫ λ_i λ_j dA = A/12·(1 + δ_ij). Falls back to the centroid where Σp = 0.
    pub fn centre_of_pressure(&self) -> DVec3 {
        let p = self.depths;
        let sum = p[0] + p[1] + p[2];
        if sum == 0.0 {
            return self.centroid();
        }
        let [a, b, c] = self.points;
        ((a + b + c) * sum + a * p[0] + b * p[1] + c * p[2]) * (4.0 * sum).recip()
    }
}

/// The parts of a clipped triangle: `wet[..n_wet]` under water, `dry[..n_dry]` above.
#[derive(Clone, Copy, Debug, Default)]
pub struct Clipped {
    /// Submerged pieces.
    pub wet: [DepthTriangle; 2],
    /// Number of submerged pieces.
    pub n_wet: usize,
    /// Emerged pieces.
    pub dry: [DepthTriangle; 2],
    /// Number of emerged pieces.
    pub n_dry: usize,
}

impl Clipped {
    /// The submerged pieces.
    pub fn wet(&self) -> &[DepthTriangle] {
        &self.wet[..self.n_wet]
    }

    /// The emerged pieces.
    pub fn dry(&self) -> &[DepthTriangle] {
        &self.dry[..self.n_dry]
    }
}

/// Point on edge a→b where the depth crosses zero (depths of opposite sign).
fn crossing(pa: DVec3, da: f64, pb: DVec3, db: f64) -> DVec3 {
    let t = da / (da - db);
    pa + (pb - pa) * t
}

/// Splits `tri` at the waterline (depth 0), keeping the parent's winding in every piece.
///
/// Depth is taken linear along each edge, so the waterline is the straight segment between
/// the two edge crossings. One corner under water gives one wet triangle and a dry quad
/// (two triangles); two corners under water the reverse; three or none, the whole triangle.
pub fn clip(tri: &DepthTriangle) -> Clipped {
    let mut out = Clipped::default();
    let d = tri.depths;
    let wet = [d[0] <= 0.0, d[1] <= 0.0, d[2] <= 0.0];
    let count = wet.iter().filter(|&&w| w).count();
    match count {
        3 => {
            out.wet[0] = *tri;
            out.n_wet = 1;
        }
        0 => {
            out.dry[0] = *tri;
            out.n_dry = 1;
        }
        _ => {
            // Rotate so that corner 0 is the odd one out (alone on its side), keeping winding.
            let lone = (0..3)
                .find(|&i| wet[i] == (count == 1))
                .expect("one corner differs");
            let (i0, i1, i2) = (lone, (lone + 1) % 3, (lone + 2) % 3);
            let p = tri.points;
            let a = crossing(p[i0], d[i0], p[i1], d[i1]);
            let b = crossing(p[i0], d[i0], p[i2], d[i2]);
            let single = DepthTriangle {
                points: [p[i0], a, b],
                depths: [d[i0], 0.0, 0.0],
            };
            let quad = [
                DepthTriangle {
                    points: [a, p[i1], p[i2]],
                    depths: [0.0, d[i1], d[i2]],
                },
                DepthTriangle {
                    points: [a, p[i2], b],
                    depths: [0.0, d[i2], 0.0],
                },
            ];
            if count == 1 {
                out.wet[0] = single;
                out.n_wet = 1;
                out.dry = quad;
                out.n_dry = 2;
            } else {
                out.dry[0] = single;
                out.n_dry = 1;
                out.wet = quad;
                out.n_wet = 2;
            }
        }
    }
    out
}
