//! The borrowed view the sensors cast against: static obstacles and vessels, world frame.

use glam::DVec3;
use parry3d::bounding_volume::Aabb;
use parry3d::math::Pose;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::Shape;

use crate::TerrainCells;

/// A static obstacle: a terrain heightfield, the seabed, an enclosure wall.
#[derive(Clone, Copy)]
pub struct Obstacle<'a> {
    /// Its shape (local frame).
    pub shape: &'a dyn Shape,
    /// Its pose in the world.
    pub pose: Pose,
    /// Its world-frame bounding box (rays that miss it skip the shape).
    pub aabb: Aabb,
    /// The cell maxima of a heightfield shape, for casts that skip the cells a ray passes
    /// over (same answer, see [`TerrainCells`]); `None` casts through parry directly.
    pub cells: Option<&'a TerrainCells>,
}

impl<'a> Obstacle<'a> {
    /// `shape` at `pose`.
    pub fn new(shape: &'a dyn Shape, pose: Pose) -> Self {
        Self {
            shape,
            pose,
            aabb: shape.compute_aabb(&pose),
            cells: None,
        }
    }

    /// The obstacle with the cell maxima of its heightfield (computed once for a static
    /// terrain).
    pub fn with_cells(self, cells: &'a TerrainCells) -> Self {
        Self {
            cells: Some(cells),
            ..self
        }
    }
}

impl std::fmt::Debug for Obstacle<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Obstacle")
            .field("pose", &self.pose)
            .field("aabb", &self.aabb)
            .finish_non_exhaustive()
    }
}

/// A vessel as the sensors see it.
#[derive(Clone, Copy)]
pub struct VesselTarget<'a> {
    /// Its collider's shape (local frame).
    pub shape: &'a dyn Shape,
    /// The collider's pose in the world.
    pub pose: Pose,
    /// Its centre of gravity, world frame, m.
    pub position: DVec3,
    /// Its velocity, world frame, m/s.
    pub velocity: DVec3,
    /// Heading, rad counterclockwise from east.
    pub heading: f64,
    /// Radius of a horizontal circle about `position` that holds the whole collider, m.
    pub radius: f64,
}

impl std::fmt::Debug for VesselTarget<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VesselTarget")
            .field("position", &self.position)
            .field("velocity", &self.velocity)
            .field("heading", &self.heading)
            .field("radius", &self.radius)
            .finish_non_exhaustive()
    }
}

/// Everything a sensor can see at one instant: a short-lived view over borrowed shapes
/// (as rapier's query pipeline is over its collider set). Vessels are indexed as given;
/// each sensor is told which one it rides on.
#[derive(Debug, Default)]
pub struct SensorScene<'a> {
    /// Static obstacles.
    pub obstacles: Vec<Obstacle<'a>>,
    /// The vessels.
    pub vessels: Vec<VesselTarget<'a>>,
}

impl<'a> SensorScene<'a> {
    /// A scene of `obstacles` and `vessels`.
    pub fn new(obstacles: Vec<Obstacle<'a>>, vessels: Vec<VesselTarget<'a>>) -> Self {
        Self { obstacles, vessels }
    }

    /// Distance along the unit direction `dir` from `origin` to the first static obstacle,
    /// if one is closer than `max`, m.
    pub fn cast_obstacles(&self, origin: DVec3, dir: DVec3, max: f64) -> Option<f64> {
        let ray = Ray::new(origin.as_vec3(), dir.as_vec3());
        let mut nearest = max as f32;
        let mut hit = false;
        for o in &self.obstacles {
            // The box test is a few comparisons; a heightfield cast walks cells.
            if o.aabb.cast_local_ray(&ray, nearest, true).is_none() {
                continue;
            }
            let t = match (o.cells, o.shape.as_heightfield()) {
                (Some(cells), Some(field)) => {
                    // As `RayCast::cast_ray` does: the ray into the shape's frame.
                    let local = ray.inverse_transform_by(&o.pose);
                    cells.cast_local_ray(field, &local, nearest, true)
                }
                _ => o.shape.cast_ray(&o.pose, &ray, nearest, true),
            };
            if let Some(t) = t {
                nearest = t;
                hit = true;
            }
        }
        hit.then_some(nearest as f64)
    }

    /// Distance along `dir` from `origin` to vessel `i`'s collider, if closer than `max`, m.
    pub fn cast_vessel(&self, i: usize, origin: DVec3, dir: DVec3, max: f64) -> Option<f64> {
        let v = &self.vessels[i];
        let ray = Ray::new(origin.as_vec3(), dir.as_vec3());
        v.shape
            .cast_ray(&v.pose, &ray, max as f32, true)
            .map(f64::from)
    }
}

/// A horizontal unit vector at angle `a` (rad counterclockwise from east) tilted by
/// `elevation` (rad, negative downward).
pub(crate) fn direction(a: f64, elevation: f64) -> DVec3 {
    let (s, c) = a.sin_cos();
    let (se, ce) = elevation.sin_cos();
    DVec3::new(ce * c, ce * s, se)
}
