//! The world's nautical chart: how far any point is from water too shallow to sail or from
//! a wall, for planners that keep off the land (SB-MPC's grounding risk,
//! [`aeolus_colav::sbmpc::grounding`]).
//!
//! A real vessel plans on an electronic chart, not on what its sonar happens to see: the
//! chart here is the world's own terrain, compiled once with the
//! [`WorldModel`](crate::world::WorldModel). Its hazards are the island grid points shallower than the safety
//! contour ([`SAFETY_CONTOUR`]) and the walls. For each island the Euclidean distance to
//! its nearest hazard point is tabulated on its grid, widened by [`CHART_REACH`] on every
//! side, with the exact sampled distance transform of Felzenszwalb and Huttenlocher (2012,
//! "Distance transforms of sampled functions", Theory of Computing 8): the squared
//! distance is the lower envelope of one parabola per hazard, per row and then per column.
//! A query interpolates the table bilinearly; a wall's distance is the segment's, less half
//! its thickness.

use glam::DVec2;

use crate::terrain::Heightmap;
use crate::world::WallSpec;

/// Depth of the safety contour, m: water shallower than this is a hazard. The benchmark's
/// starts need 1 m under the hull; the 8 m boat draws about 0.5 m, and waves lift and drop
/// it by their amplitude.
pub const SAFETY_CONTOUR: f64 = 2.0;

/// How far beyond an island's patch its clearance is tabulated, m. Farther out a query
/// gets the distance to the patch, a lower bound of at least this much (planners only need
/// clearances under their land distance, 40 m by default).
pub const CHART_REACH: f64 = 200.0;

/// One island's tabulated clearance.
#[derive(Clone, Debug)]
struct ClearanceGrid {
    /// World position of grid point (0, 0), m.
    origin: DVec2,
    /// Spacing, m.
    h: f64,
    /// Points per side.
    n: usize,
    /// Clearance at each point, m, row-major from the south-west (iy · n + ix).
    distance: Vec<f32>,
    /// The island's patch (south-west and north-east corners), m.
    patch: [DVec2; 2],
}

/// The chart (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct Chart {
    islands: Vec<ClearanceGrid>,
    /// Each wall's ends and half its thickness, m.
    walls: Vec<(DVec2, DVec2, f64)>,
}

impl Chart {
    /// The chart of `islands` and `walls`.
    pub fn new(islands: &[&Heightmap], walls: &[WallSpec]) -> Self {
        Self {
            islands: islands
                .iter()
                .filter_map(|m| ClearanceGrid::new(m))
                .collect(),
            walls: walls
                .iter()
                .map(|w| {
                    (
                        DVec2::from_array(w.from),
                        DVec2::from_array(w.to),
                        0.5 * w.thickness,
                    )
                })
                .collect(),
        }
    }

    /// Distance from `p` to the nearest hazard, m (0 on one; `f64::INFINITY` where the
    /// chart has none).
    pub fn clearance(&self, p: DVec2) -> f64 {
        nearest(&self.islands, &self.walls, p)
    }

    /// The part within `radius` m of `centre` (see [`LocalChart`]).
    pub fn near(&self, centre: DVec2, radius: f64) -> LocalChart<'_> {
        LocalChart {
            islands: self
                .islands
                .iter()
                .filter(|g| g.patch_distance(centre) <= radius)
                .collect(),
            walls: self
                .walls
                .iter()
                .copied()
                .filter(|&(a, b, half)| segment_distance(centre, a, b) - half <= radius)
                .collect(),
        }
    }
}

/// The least clearance from `p` among `islands` and `walls`, m.
fn nearest<'g>(
    islands: impl IntoIterator<Item = &'g ClearanceGrid>,
    walls: &[(DVec2, DVec2, f64)],
    p: DVec2,
) -> f64 {
    let walls = walls
        .iter()
        .map(|&(a, b, half)| (segment_distance(p, a, b) - half).max(0.0));
    islands
        .into_iter()
        .map(|g| g.clearance(p))
        .chain(walls)
        .fold(f64::INFINITY, f64::min)
}

impl aeolus_colav::Chart for Chart {
    fn clearance(&self, p: DVec2) -> f64 {
        Chart::clearance(self, p)
    }
}

/// The part of a [`Chart`] within some distance r of a point c: it asks only the islands
/// and walls that could be that near, and its clearance at q is the chart's wherever the
/// chart's is under r − |q − c| (a planner's runs from c, with the land distance beyond
/// their end: [`aeolus_colav::sbmpc::land_reach`]). The training scene's chart holds 16
/// islands and the areas' walls, most of them beyond any one vessel's reach.
#[derive(Clone, Debug)]
pub struct LocalChart<'a> {
    islands: Vec<&'a ClearanceGrid>,
    walls: Vec<(DVec2, DVec2, f64)>,
}

impl aeolus_colav::Chart for LocalChart<'_> {
    fn clearance(&self, p: DVec2) -> f64 {
        nearest(self.islands.iter().copied(), &self.walls, p)
    }
}

impl ClearanceGrid {
    /// The table of `map`, or none when no point of it is a hazard.
    fn new(map: &Heightmap) -> Option<Self> {
        let h = map.spacing();
        let pad = (CHART_REACH / h).ceil() as usize;
        let n = map.n + 2 * pad;
        let mut f = vec![f64::INFINITY; n * n];
        let mut any = false;
        for iy in 0..map.n {
            for ix in 0..map.n {
                if map.heights[iy * map.n + ix] > -SAFETY_CONTOUR {
                    f[(iy + pad) * n + ix + pad] = 0.0;
                    any = true;
                }
            }
        }
        if !any {
            return None;
        }
        squared_distance_transform(&mut f, n);
        let sw = DVec2::from_array(map.position(0, 0));
        Some(Self {
            origin: sw - DVec2::splat(pad as f64 * h),
            h,
            n,
            distance: f.iter().map(|d2| (d2.sqrt() * h) as f32).collect(),
            patch: [sw, sw + DVec2::splat(map.size)],
        })
    }

    /// Distance from `p` to the patch, m: a lower bound of the clearance, as every hazard
    /// lies on it.
    fn patch_distance(&self, p: DVec2) -> f64 {
        p.distance(p.clamp(self.patch[0], self.patch[1]))
    }

    fn clearance(&self, p: DVec2) -> f64 {
        let uv = (p - self.origin) / self.h;
        let max = (self.n - 1) as f64;
        if !(0.0..max).contains(&uv.x) || !(0.0..max).contains(&uv.y) {
            // Beyond the table: the distance to the patch.
            return self.patch_distance(p);
        }
        let (i, j) = (uv.x as usize, uv.y as usize);
        let (tx, ty) = (uv.x - i as f64, uv.y - j as f64);
        let at = |a: usize, b: usize| f64::from(self.distance[b * self.n + a]);
        let bottom = at(i, j) + (at(i + 1, j) - at(i, j)) * tx;
        let top = at(i, j + 1) + (at(i + 1, j + 1) - at(i, j + 1)) * tx;
        bottom + (top - bottom) * ty
    }
}

/// Distance from `p` to the segment from `a` to `b`, m.
fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * t)
}

/// Replaces `f` (n × n, row-major; 0 at the hazards, ∞ elsewhere) by the squared distance,
/// in grid units, from every point to its nearest hazard: the transform along every row,
/// then along every column of the result (the squared distance separates by axis).
fn squared_distance_transform(f: &mut [f64], n: usize) {
    let mut line = vec![0.0; n];
    let mut scratch = Envelope::new(n);
    for row in f.chunks_exact_mut(n) {
        line.copy_from_slice(row);
        scratch.transform(&line, row);
    }
    let mut out = vec![0.0; n];
    for x in 0..n {
        for y in 0..n {
            line[y] = f[y * n + x];
        }
        scratch.transform(&line, &mut out);
        for y in 0..n {
            f[y * n + x] = out[y];
        }
    }
}

/// Scratch of the one-dimensional transform: the parabolas of the lower envelope.
struct Envelope {
    /// Where each parabola of the envelope has its vertex.
    vertex: Vec<usize>,
    /// Where each begins to be the lowest (one more boundary than parabolas).
    from: Vec<f64>,
}

impl Envelope {
    fn new(n: usize) -> Self {
        Self {
            vertex: vec![0; n],
            from: vec![0.0; n + 1],
        }
    }

    /// d(q) = min over p of (q − p)² + f(p), into `d`. Points with f = ∞ put no parabola
    /// in the envelope; with none at all, d is ∞ throughout.
    fn transform(&mut self, f: &[f64], d: &mut [f64]) {
        let mut k = 0usize;
        let mut started = false;
        for q in 0..f.len() {
            if !f[q].is_finite() {
                continue;
            }
            if !started {
                self.vertex[0] = q;
                self.from[0] = f64::NEG_INFINITY;
                self.from[1] = f64::INFINITY;
                started = true;
                continue;
            }
            // Drop the parabolas the one from q is below wherever they were lowest; the
            // first begins at −∞, so it is never dropped this way.
            let s = loop {
                let p = self.vertex[k];
                // Where the parabolas from q and from p cross.
                let (qf, pf) = (q as f64, p as f64);
                let s = ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
                if s > self.from[k] {
                    break s;
                }
                k -= 1;
            };
            k += 1;
            self.vertex[k] = q;
            self.from[k] = s;
            self.from[k + 1] = f64::INFINITY;
        }
        if !started {
            d.fill(f64::INFINITY);
            return;
        }
        let mut k = 0;
        for (q, out) in d.iter_mut().enumerate() {
            let qf = q as f64;
            while self.from[k + 1] < qf {
                k += 1;
            }
            let p = self.vertex[k];
            let dp = qf - p as f64;
            *out = dp * dp + f[p];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::{IslandSpec, island_heights};
    use rand::{Rng, SeedableRng};

    /// A chart's clearance against the brute-force distance to the nearest grid point
    /// shallower than the contour, and to a wall's box, at random points on, around and
    /// far from an island: within the table, the bilinear reading of exact distances at
    /// the four corners is within one diagonal of a cell (h√2) of the sampled distance;
    /// beyond it (the test's edge of the table is a cell inside the chart's), no more than
    /// the true distance and at least the reach.
    #[test]
    fn a_charts_clearance_is_the_distance_to_the_nearest_hazard() {
        let spec = IslandSpec {
            centre: [100.0, -50.0],
            size: 300.0,
            grid: 64,
            seed: Some(7),
            params: Default::default(),
        };
        let map = island_heights(&spec, 7, 50.0);
        assert!(map.land_fraction() > 0.05, "the seed gives an island");
        let wall = WallSpec {
            from: [-400.0, 300.0],
            to: [-100.0, 300.0],
            height: 3.0,
            thickness: 2.0,
        };
        let chart = Chart::new(&[&map], std::slice::from_ref(&wall));
        let hazards: Vec<DVec2> = (0..map.n * map.n)
            .filter(|&k| map.heights[k] > -SAFETY_CONTOUR)
            .map(|k| DVec2::from_array(map.position(k % map.n, k / map.n)))
            .collect();
        let h = map.spacing();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..2000 {
            let p = DVec2::new(
                rng.random_range(-800.0..900.0),
                rng.random_range(-700.0..800.0),
            );
            let to_island = hazards
                .iter()
                .map(|q| p.distance(*q))
                .fold(f64::INFINITY, f64::min);
            // The wall's box: its segment widened by half its thickness.
            let to_wall = if (-400.0..=-100.0).contains(&p.x) {
                ((p.y - 300.0).abs() - 1.0).max(0.0)
            } else {
                let end = DVec2::new(p.x.clamp(-400.0, -100.0), 300.0);
                (p.distance(end) - 1.0).max(0.0)
            };
            let c = chart.clearance(p);
            let table = [spec.centre[0], spec.centre[1]]
                .iter()
                .zip([p.x, p.y])
                .all(|(c0, v)| (v - c0).abs() < 0.5 * spec.size + CHART_REACH - h);
            let nearest = to_island.min(to_wall);
            if table {
                assert!(
                    (c - nearest).abs() <= h * 2f64.sqrt(),
                    "{p}: {c} against {to_island} (island), {to_wall} (wall)"
                );
            } else {
                assert!(
                    c <= nearest + h * 2f64.sqrt() && c >= (CHART_REACH - h).min(to_wall),
                    "{p}: {c} against {to_island} (island), {to_wall} (wall)"
                );
            }
        }
        // No hazard at all: an open sea.
        assert_eq!(Chart::default().clearance(DVec2::ZERO), f64::INFINITY);
        // The part near a point answers as the whole chart wherever a planner's cost
        // needs it: at q, whenever the chart's clearance is under r − |q − c|.
        use aeolus_colav::Chart as _;
        for _ in 0..200 {
            let c = DVec2::new(
                rng.random_range(-800.0..900.0),
                rng.random_range(-700.0..800.0),
            );
            let r = rng.random_range(20.0..400.0);
            let local = chart.near(c, r);
            for _ in 0..50 {
                let q =
                    c + DVec2::from_angle(rng.random_range(0.0..6.3)) * rng.random_range(0.0..r);
                let whole = chart.clearance(q);
                if whole < r - q.distance(c) {
                    assert_eq!(local.clearance(q), whole, "{c} {r} {q}");
                }
            }
        }
    }

    /// SB-MPC decides the same on the part of the chart near the own ship as on the whole
    /// chart, from random states among an island and a wall, with nobody else near.
    #[test]
    fn sbmpc_on_the_near_part_of_the_chart_decides_as_on_the_whole() {
        use aeolus_colav::sbmpc::{Behaviour, SbmpcParams, choose_among, land_reach};
        let spec = IslandSpec {
            centre: [0.0, 0.0],
            size: 300.0,
            grid: 64,
            seed: Some(7),
            params: Default::default(),
        };
        let map = island_heights(&spec, 7, 50.0);
        let wall = WallSpec {
            from: [-300.0, 250.0],
            to: [300.0, 250.0],
            height: 3.0,
            thickness: 1.0,
        };
        let chart = Chart::new(&[&map], std::slice::from_ref(&wall));
        let p = SbmpcParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut acted = 0;
        for _ in 0..500 {
            let heading = rng.random_range(-3.2..3.2);
            let speed = rng.random_range(1.0..8.0);
            let own = aeolus_colav::Vessel {
                position: DVec2::new(
                    rng.random_range(-450.0..450.0),
                    rng.random_range(-450.0..450.0),
                ),
                velocity: DVec2::from_angle(heading) * speed,
                heading,
            };
            let local = chart.near(own.position, land_reach(speed, &p));
            let last = Behaviour::default();
            let whole = choose_among(&own, &[], Some(&chart), heading, speed, last, &p);
            let near = choose_among(&own, &[], Some(&local), heading, speed, last, &p);
            assert_eq!(whole, near, "{own:?}");
            acted += usize::from(whole.1);
        }
        assert!(acted > 50, "the land weighed in {acted} of 500");
    }

    /// The transform against the brute-force minimum over every hazard of a random grid.
    #[test]
    fn the_distance_transform_is_the_nearest_hazards_distance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for &(n, density) in &[(17usize, 0.05), (30, 0.01), (23, 0.5), (9, 0.0)] {
            let hazards: Vec<bool> = (0..n * n).map(|_| rng.random::<f64>() < density).collect();
            let mut f: Vec<f64> = hazards
                .iter()
                .map(|&h| if h { 0.0 } else { f64::INFINITY })
                .collect();
            squared_distance_transform(&mut f, n);
            for y in 0..n {
                for x in 0..n {
                    let brute = (0..n * n)
                        .filter(|&k| hazards[k])
                        .map(|k| {
                            let (dx, dy) = (x as f64 - (k % n) as f64, y as f64 - (k / n) as f64);
                            dx * dx + dy * dy
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert_eq!(f[y * n + x], brute, "n {n}, point ({x}, {y})");
                }
            }
        }
    }
}
