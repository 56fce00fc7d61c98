//! The sonar-like fan of eq. (44) and (46): rays from the centre of gravity all around the
//! vessel, slightly downward, reporting where they meet static obstacles.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::error::check;
use crate::scene::direction;
use crate::{SensorError, SensorScene};

/// The sonar's parameters (Table 1 and section 3.D). Every field has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SonarSpec {
    /// Number of rays N_rays, equally spaced over 360° starting dead ahead and going
    /// counterclockwise (to port). Default 50 (every 7.2°); allowed 1 to 1024.
    pub rays: usize,
    /// Depression of every ray below the horizontal, degrees. Default 4 (the paper's −4°);
    /// allowed [0, 89].
    pub depression_deg: f64,
    /// Effective range D_Sonar, m. Default 150; allowed (0, 10⁴].
    pub range: f64,
    /// Time between pings, s: the returns are held in between. Default 0 (every physics
    /// step, as the paper); allowed [0, 60].
    pub ping_interval: f64,
}

impl Default for SonarSpec {
    fn default() -> Self {
        Self {
            rays: 50,
            depression_deg: 4.0,
            range: 150.0,
            ping_interval: 0.0,
        }
    }
}

impl SonarSpec {
    /// Checks every field; the error names it (under `prefix`, such as `sonar`).
    pub fn validate(&self, prefix: &str) -> Result<(), SensorError> {
        if !(1..=1024).contains(&self.rays) {
            return Err(SensorError::invalid(
                format!("{prefix}.rays"),
                self.rays,
                "1 to 1024 rays",
            ));
        }
        check(
            &format!("{prefix}.depression_deg"),
            self.depression_deg,
            0.0,
            89.0,
            "degrees",
        )?;
        check(&format!("{prefix}.range"), self.range, 1e-3, 1e4, "m")?;
        check(
            &format!("{prefix}.ping_interval"),
            self.ping_interval,
            0.0,
            60.0,
            "s",
        )
    }

    /// Bearing of ray `k` from the bow, rad counterclockwise: k·2π/N_rays.
    pub fn bearing(&self, k: usize) -> f64 {
        k as f64 * std::f64::consts::TAU / self.rays as f64
    }

    /// Unit vector of ray `k` in the heading frame (x forward, y to port, z up): ζ_ray.
    pub fn local_direction(&self, k: usize) -> DVec3 {
        direction(self.bearing(k), -self.depression_deg.to_radians())
    }
}

/// One ray's return, ζ of eq. (44).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SonarReturn {
    /// The unit ray vector in the heading frame, ζ_ray.
    pub direction: DVec3,
    /// Bearing of the ray from the bow, rad counterclockwise (θ_ray).
    pub bearing: f64,
    /// Whether the ray met an obstacle within range, ζ_hit.
    pub hit: bool,
    /// Distance to the hit as a fraction of the range, ζ_frac; 1 without a hit.
    pub fraction: f64,
}

impl SonarReturn {
    /// Length of the ray to its hit (the range without one), ζ_L = ζ_frac·D_Sonar, m.
    pub fn length(&self, spec: &SonarSpec) -> f64 {
        self.fraction * spec.range
    }
}

/// The distance to the nearest hit among `returns` of a sonar of range `range` (m),
/// ζ_frac·D_Sonar; infinite where no ray met anything.
pub fn nearest_hit(returns: &[SonarReturn], range: f64) -> f64 {
    returns
        .iter()
        .filter(|r| r.hit)
        .map(|r| r.fraction * range)
        .fold(f64::INFINITY, f64::min)
}

/// Casts every ray of `spec` from `origin` (the centre of gravity, world frame) for a vessel
/// heading `heading` (rad counterclockwise from east) against the scene's static
/// obstacles; `out` is cleared and receives N_rays returns in ray order.
pub fn sonar_scan(
    spec: &SonarSpec,
    scene: &SensorScene<'_>,
    origin: DVec3,
    heading: f64,
    out: &mut Vec<SonarReturn>,
) {
    out.clear();
    let elevation = -spec.depression_deg.to_radians();
    for k in 0..spec.rays {
        let bearing = spec.bearing(k);
        let world = direction(heading + bearing, elevation);
        let hit = scene.cast_obstacles(origin, world, spec.range);
        out.push(SonarReturn {
            direction: direction(bearing, elevation),
            bearing,
            hit: hit.is_some(),
            fraction: hit.map_or(1.0, |d| d / spec.range),
        });
    }
}
