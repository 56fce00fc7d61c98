//! The world: rapier rigid bodies moved by hull forces and thrusters on a shared sea (the
//! data), built from a [`ScenarioSpec`] (the model).

use std::path::Path;
use std::sync::Arc;

use aeolus_hull::library::builtin_vessels;
use aeolus_hull::{Action, BodyState, HullForces, HullWrench, ThrusterState, Vessel, Wind};
use aeolus_ocean::WaterSurface;
use aeolus_sensors::{Obstacle, SensorScene, TerrainCells, VesselTarget};
use glam::{DQuat, DVec2, DVec3, Quat, Vec3};
use rapier3d::prelude::*;
use rayon::prelude::*;

use super::collision_hull::collision_hull;
use super::controller::{
    Autopilot, Constant, Controller, ControllerInput, ControllerSpec, External, Perception,
};
use super::policy_pilot::PolicyPilot;
use super::region::{PhysicsRegion, region_of, transfer};
use super::sea::Sea;
use super::spec::{ScenarioSpec, SeaSpec, WallSpec};
use crate::terrain::{Heightmap, island_heights};

/// Errors building a world: the message names the file, the key and what is allowed.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// A value in the scenario is invalid.
    #[error("scenario `{key}`: {message}")]
    Invalid {
        /// Key path in the scenario (`vessels[1].start`).
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
}

fn invalid(key: impl Into<String>, message: impl Into<String>) -> WorldError {
    WorldError::Invalid {
        key: key.into(),
        message: message.into(),
    }
}

/// What a vessel touched during the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CollisionFlags {
    /// In contact with another vessel.
    pub vessel: bool,
    /// In contact with anything else (terrain, obstacles).
    pub terrain: bool,
}

impl CollisionFlags {
    /// In contact with anything.
    pub fn any(&self) -> bool {
        self.vessel || self.terrain
    }
}

/// One vessel of the world: the handle of its body, its model and its actuator state.
pub struct VesselBody {
    /// Name from the scenario.
    pub name: String,
    /// Its physics region (an index into [`World::regions`]), whose rapier world holds its
    /// body and collider.
    pub region: usize,
    /// The rapier body.
    pub body: RigidBodyHandle,
    /// Its collider (the convex hull of the hull mesh, simplified within
    /// [`ScenarioSpec::collision_tolerance`]).
    pub collider: ColliderHandle,
    /// Contacts during the last step.
    pub collision: CollisionFlags,
    /// Hull, mass properties and thrusters (shared, immutable).
    pub vessel: Arc<Vessel>,
    /// Actuator state of each thruster.
    pub thrusters: Vec<ThrusterState>,
    /// Who steers it.
    pub controller: Box<dyn Controller>,
    /// The hull wrench of the last step, world frame, about the centre of gravity.
    pub last_wrench: HullWrench,
    /// The action of the last step.
    pub last_action: Action,
    /// Radius of the smallest vertical cylinder about the centre of gravity that holds
    /// the hull, m (for the sensors' angular extents).
    pub radius: f64,
}

impl std::fmt::Debug for VesselBody {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VesselBody")
            .field("name", &self.name)
            .field("body", &self.body)
            .finish()
    }
}

/// Wall-clock seconds spent in each stage of [`World::step`], summed over steps.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct StepTimings {
    /// Advancing the sea (ocean synthesis).
    pub sea_s: f64,
    /// Hull forces, controllers and thrusters.
    pub vessels_s: f64,
    /// rapier's step and the collision flags.
    pub physics_s: f64,
}

/// The mutable state of a simulation.
pub struct World {
    /// The scenario it was built from.
    pub spec: ScenarioSpec,
    /// The physics regions, each a rapier world: region 0 is the open sea, which also holds
    /// every static collider (see [`PhysicsRegion`]); the others are the scenario's
    /// `regions`, in order.
    pub regions: Vec<PhysicsRegion>,
    /// The sea, shared by every vessel.
    pub sea: Sea,
    /// The wind (drives the sea's spectrum and the aerodynamic forces).
    pub wind: Wind,
    /// The vessels.
    pub vessels: Vec<VesselBody>,
    /// The islands' heightmaps.
    pub terrain: Vec<Heightmap>,
    /// The islands' heightfield colliders in region 0 (copies of them are in the regions
    /// they come near).
    pub obstacles: Vec<ColliderHandle>,
    /// The cell maxima of each of `obstacles` (for the sensors' ray casts).
    pub obstacle_cells: Vec<Option<TerrainCells>>,
    /// The walls' colliders in region 0.
    pub walls: Vec<ColliderHandle>,
    /// How far, m, a vessel's body origin may go past the edge of its region before it moves
    /// to another (the largest hull radius; see [`PhysicsRegion::keeps`]).
    pub region_margin: f64,
    /// Simulation time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Where the time of the steps went.
    pub timings: StepTimings,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("time", &self.time)
            .field("vessels", &self.vessels)
            .finish()
    }
}

fn load_vessel(name: &Path, base: &Path) -> Result<Vessel, String> {
    let key = name.to_string_lossy();
    if let Some(b) = builtin_vessels().into_iter().find(|b| b.spec.name == key) {
        let mesh = b.shape.mesh(b.resolution).map_err(|e| e.to_string())?;
        return Vessel::from_spec(b.spec, mesh).map_err(|e| e.to_string());
    }
    Vessel::load(&base.join(name)).map_err(|e| e.to_string())
}

impl World {
    /// Builds the world of `spec`; vessel files are looked up relative to `base`.
    pub fn new(spec: &ScenarioSpec, base: &Path) -> Result<Self, WorldError> {
        if !(spec.dt.is_finite() && spec.dt > 0.0 && spec.dt <= 0.1) {
            return Err(invalid("dt", format!("{} s: allowed (0, 0.1] s", spec.dt)));
        }
        if !(spec.duration.is_finite() && spec.duration >= 0.0) {
            return Err(invalid(
                "duration",
                format!("{} s: allowed a finite time ≥ 0 s", spec.duration),
            ));
        }
        spec.hull_forces
            .validate()
            .map_err(|e| invalid("hull_forces", e.to_string()))?;
        let (sea, wind) =
            Sea::new(&spec.sea, spec.seed).map_err(|e| invalid("sea", e.to_string()))?;
        let gravity = spec.hull_forces.gravity;
        let mut regions = vec![PhysicsRegion::new(None, gravity, spec.dt)];
        for (k, r) in spec.regions.iter().enumerate() {
            let (lo, hi) = (DVec2::from_array(r.min), DVec2::from_array(r.max));
            if !(lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all()) {
                return Err(invalid(
                    format!("regions[{k}]"),
                    format!(
                        "min {:?}, max {:?}: allowed finite corners, min < max",
                        r.min, r.max
                    ),
                ));
            }
            regions.push(PhysicsRegion::new(Some([lo, hi]), gravity, spec.dt));
        }
        let physics = &mut regions[0].physics;
        // Terrain: one fixed heightfield collider per island, on a flat seabed at the depth.
        let seabed = match &spec.sea {
            SeaSpec::Waves(p) => p.depth,
            SeaSpec::Calm { .. } => 150.0,
        };
        let mut terrain = Vec::with_capacity(spec.islands.len());
        let mut obstacles = Vec::with_capacity(spec.islands.len());
        let mut obstacle_cells = Vec::with_capacity(spec.islands.len());
        let mut walls = Vec::with_capacity(spec.walls.len());
        for (k, island) in spec.islands.iter().enumerate() {
            let key = |f: &str| format!("islands[{k}].{f}");
            if !(island.size.is_finite() && island.size > 0.0 && island.size <= 1e5) {
                return Err(invalid(
                    key("size"),
                    format!("{} m: allowed (0, 1e5] m", island.size),
                ));
            }
            if !(8..=2048).contains(&island.grid) {
                return Err(invalid(
                    key("grid"),
                    format!("{}: allowed [8, 2048]", island.grid),
                ));
            }
            if !island.centre.iter().all(|v| v.is_finite()) {
                return Err(invalid(key("centre"), "allowed finite coordinates, m"));
            }
            let map = island_heights(
                island,
                island.seed.unwrap_or(spec.seed.wrapping_add(k as u64)),
                seabed,
            );
            let n = map.n;
            // parry's heightfield is Y-up over (x, z) with rows along z; rotated +90° about x
            // its z rows run along −y, so row i holds the world row n − 1 − i.
            let mut data = vec![0.0f32; n * n];
            for i in 0..n {
                for j in 0..n {
                    data[i + j * n] = map.heights[(n - 1 - i) * n + j] as f32;
                }
            }
            let heights = rapier3d::parry::utils::Array2::new(n, n, data);
            let collider = ColliderBuilder::heightfield(
                heights,
                Vec3::new(island.size as f32, 1.0, island.size as f32),
            )
            .position(Pose::from_parts(
                Vec3::new(island.centre[0] as f32, island.centre[1] as f32, 0.0),
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            ))
            .build();
            let handle = physics.insert_collider(collider, None);
            obstacle_cells.push(
                physics.colliders[handle]
                    .shape()
                    .as_heightfield()
                    .map(TerrainCells::new),
            );
            obstacles.push(handle);
            terrain.push(map);
        }
        for (k, wall) in spec.walls.iter().enumerate() {
            let key = |f: &str| format!("walls[{k}].{f}");
            if !wall.from.iter().chain(&wall.to).all(|v| v.is_finite()) {
                return Err(invalid(key("from"), "allowed finite coordinates, m"));
            }
            let (a, b) = (DVec2::from_array(wall.from), DVec2::from_array(wall.to));
            let length = (b - a).length();
            if !(length > 0.0 && length <= 1e5) {
                return Err(invalid(
                    key("to"),
                    format!("{length} m from `from`: allowed (0, 1e5] m"),
                ));
            }
            if !(wall.height.is_finite() && wall.height > 0.0 && wall.height <= 100.0) {
                return Err(invalid(
                    key("height"),
                    format!("{} m: allowed (0, 100] m", wall.height),
                ));
            }
            if !(wall.thickness.is_finite() && wall.thickness > 0.0 && wall.thickness <= 100.0) {
                return Err(invalid(
                    key("thickness"),
                    format!("{} m: allowed (0, 100] m", wall.thickness),
                ));
            }
            // From the seabed to its top, centred on the segment.
            let mid = 0.5 * (a + b);
            let half_height = 0.5 * (wall.height + seabed);
            let centre_z = wall.height - half_height;
            let along = (b - a).y.atan2((b - a).x);
            let collider = ColliderBuilder::cuboid(
                0.5 * length as f32,
                0.5 * wall.thickness as f32,
                half_height as f32,
            )
            .position(Pose::from_parts(
                Vec3::new(mid.x as f32, mid.y as f32, centre_z as f32),
                Quat::from_rotation_z(along as f32),
            ))
            .build();
            walls.push(physics.insert_collider(collider, None));
        }
        let ground = |x: f64, y: f64| {
            terrain
                .iter()
                .filter_map(|m| m.height_at(x, y))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        if spec.vessels.is_empty() {
            return Err(invalid("vessels", "at least one vessel is needed"));
        }
        if !(0.0..=1.0).contains(&spec.collision_tolerance) {
            return Err(invalid(
                "collision_tolerance",
                format!("{} m: allowed [0, 1] m", spec.collision_tolerance),
            ));
        }
        let mut vessels: Vec<VesselBody> = Vec::with_capacity(spec.vessels.len());
        for (i, entry) in spec.vessels.iter().enumerate() {
            if let Some(j) = spec.vessels[..i].iter().position(|o| o.name == entry.name) {
                return Err(invalid(
                    format!("vessels[{i}].name"),
                    format!("`{}` is also the name of vessels[{j}]", entry.name),
                ));
            }
            if let Some(k) = entry
                .waypoints
                .iter()
                .position(|w| !w.iter().all(|v| v.is_finite()))
            {
                return Err(invalid(
                    format!("vessels[{i}].waypoints[{k}]"),
                    "allowed finite coordinates, m",
                ));
            }
            // A waypoint or start on land (or in less than 1 m of water) cannot be reached.
            if let Some(k) = entry
                .waypoints
                .iter()
                .position(|w| ground(w[0], w[1]) > -1.0)
            {
                let w = entry.waypoints[k];
                return Err(invalid(
                    format!("vessels[{i}].waypoints[{k}]"),
                    format!(
                        "({}, {}) is inside an island (terrain at {:.1} m); allowed: water deeper than 1 m",
                        w[0],
                        w[1],
                        ground(w[0], w[1])
                    ),
                ));
            }
            if ground(entry.start.x, entry.start.y) > -1.0 {
                return Err(invalid(
                    format!("vessels[{i}].start"),
                    format!(
                        "({}, {}) is inside an island; allowed: water deeper than 1 m",
                        entry.start.x, entry.start.y
                    ),
                ));
            }
            let key = |k: &str| format!("vessels[{i}].{k}");
            let vessel = load_vessel(&entry.vessel, base).map_err(|e| invalid(key("vessel"), e))?;
            let s = entry.start;
            if ![s.x, s.y, s.z, s.heading_deg, s.speed]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(invalid(
                    key("start"),
                    format!("{s:?}: allowed finite values"),
                ));
            }
            // Spawned hulls must not overlap: compare bounding circles in the horizontal plane.
            let radius = vessel
                .mesh
                .vertices
                .iter()
                .map(|v| v.truncate().length())
                .fold(0.0, f64::max);
            for (j, other) in vessels.iter().enumerate() {
                let o = spec.vessels[j].start;
                let r_other = other
                    .vessel
                    .mesh
                    .vertices
                    .iter()
                    .map(|v| v.truncate().length())
                    .fold(0.0, f64::max);
                let gap = (s.x - o.x).hypot(s.y - o.y);
                if gap < radius + r_other {
                    return Err(invalid(
                        key("start"),
                        format!(
                            "overlaps vessels[{j}] (`{}`): centres {gap:.1} m apart, at least {:.1} m needed",
                            other.name,
                            radius + r_other
                        ),
                    ));
                }
            }
            let heading = s.heading_deg.to_radians();
            let rotation = Quat::from_rotation_z(heading as f32);
            let cog = vessel.cog.as_vec3();
            let i3 = vessel.inertia;
            let inertia = rapier3d::math::Matrix::from_cols(
                i3.x_axis.as_vec3(),
                i3.y_axis.as_vec3(),
                i3.z_axis.as_vec3(),
            );
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(
                    Vec3::new(s.x as f32, s.y as f32, s.z as f32),
                    rotation,
                ))
                .linvel(rotation * Vec3::new(s.speed as f32, 0.0, 0.0))
                .additional_mass_properties(MassProperties::with_inertia_matrix(
                    cog,
                    vessel.spec.mass as f32,
                    inertia,
                ))
                .can_sleep(false)
                .build();
            let region = region_of(&regions, DVec2::new(s.x, s.y));
            let physics = &mut regions[region].physics;
            let handle = physics.insert_body(body);
            let points: Vec<Vec3> = vessel.mesh.vertices.iter().map(|v| v.as_vec3()).collect();
            let hull = collision_hull(&points, spec.collision_tolerance).ok_or_else(|| {
                invalid(key("vessel"), "its hull has no convex hull (flat mesh?)")
            })?;
            let collider = ColliderBuilder::new(SharedShape::new(hull))
                .density(0.0)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .build();
            let collider = physics.insert_collider(collider, Some(handle));
            // Mass properties are otherwise computed at the first step, after the first
            // impulses would have been applied to a body of zero mass.
            let colliders = &physics.colliders;
            physics.bodies[handle].recompute_mass_properties_from_colliders(colliders);
            let controller: Box<dyn Controller> = match entry.controller.clone() {
                ControllerSpec::Constant { thrust, yaw } => Box::new(Constant(
                    Action::new(thrust, yaw)
                        .map_err(|e| invalid(key("controller"), e.to_string()))?,
                )),
                ControllerSpec::External => Box::new(External::default()),
                ControllerSpec::Autopilot { speed, radius } => {
                    if !(speed.is_finite() && speed >= 0.0 && radius.is_finite() && radius > 0.0) {
                        return Err(invalid(
                            key("controller"),
                            "autopilot speed ≥ 0 m/s and radius > 0 m",
                        ));
                    }
                    Box::new(Autopilot::new(entry.waypoints.clone(), speed, radius))
                }
                ControllerSpec::Policy { path, radius } => {
                    if !(radius.is_finite() && radius > 0.0) {
                        return Err(invalid(key("controller.radius"), "allowed > 0 m"));
                    }
                    let file = if path.is_absolute() {
                        path
                    } else {
                        base.join(path)
                    };
                    let policy = crate::policy::Policy::load(&file)
                        .map_err(|e| invalid(key("controller.path"), e))?;
                    Box::new(
                        PolicyPilot::new(
                            Arc::new(policy),
                            entry.waypoints.clone(),
                            radius,
                            vessel.spec.max_speed,
                        )
                        .map_err(|e| invalid(key("controller.path"), e))?,
                    )
                }
            };
            let thrusters = vec![ThrusterState::default(); vessel.spec.thrusters.len()];
            let radius_about_cog = vessel
                .mesh
                .vertices
                .iter()
                .map(|v| (*v - vessel.cog).truncate().length())
                .fold(0.0, f64::max);
            vessels.push(VesselBody {
                radius: radius_about_cog,
                name: entry.name.clone(),
                region,
                body: handle,
                collider,
                collision: CollisionFlags::default(),
                vessel: Arc::new(vessel),
                thrusters,
                controller,
                last_wrench: HullWrench::default(),
                last_action: Action::default(),
            });
        }
        // Continuous collision detection, where a step could carry a hull through a wall.
        let fastest = vessels
            .iter()
            .map(|v| v.vessel.spec.max_speed)
            .fold(0.0, f64::max);
        let ccd = spec
            .ccd
            .unwrap_or_else(|| auto_ccd(fastest, spec.dt, &spec.walls));
        for r in &mut regions {
            r.physics.integration_parameters.max_ccd_substeps = usize::from(ccd);
        }
        for v in &vessels {
            regions[v.region].physics.bodies[v.body].enable_ccd(ccd);
        }
        // Each region gets a copy of the static colliders that come within reach of a vessel
        // it holds: one whose body origin is at most `region_margin` outside it.
        let region_margin = vessels.iter().map(|v| v.radius).fold(0.0, f64::max);
        let reach = 2.0 * region_margin + 10.0;
        let (open, rest) = regions.split_first_mut().expect("region 0 exists");
        for &h in obstacles.iter().chain(&walls) {
            let c = &open.physics.colliders[h];
            let aabb = c.compute_aabb();
            for r in rest.iter_mut().filter(|r| r.near(&aabb, reach)) {
                r.physics.insert_collider(c.clone(), None);
            }
        }
        Ok(Self {
            spec: spec.clone(),
            regions,
            sea,
            wind,
            vessels,
            terrain,
            obstacles,
            obstacle_cells,
            walls,
            region_margin,
            time: 0.0,
            steps: 0,
            timings: StepTimings::default(),
        })
    }

    /// The kinematic state of vessel `i`, f64, world frame.
    pub fn body_state(&self, i: usize) -> BodyState {
        let v = &self.vessels[i];
        state_of(&self.regions[v.region].physics, v)
    }

    /// Height of the terrain at (x, y), m (negative under water): the highest island there,
    /// −∞ where no island is (over the flat seabed).
    pub fn ground(&self, x: f64, y: f64) -> f64 {
        self.terrain
            .iter()
            .filter_map(|m| m.height_at(x, y))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Position of vessel `i`'s centre of gravity, world frame, m.
    pub fn centre_of_gravity(&self, i: usize) -> DVec3 {
        let s = self.body_state(i);
        s.position + s.orientation * self.vessels[i].vessel.cog
    }

    /// Heading of vessel `i`, rad counterclockwise from east (its bow's horizontal
    /// direction).
    pub fn heading(&self, i: usize) -> f64 {
        let f = self.body_state(i).orientation * DVec3::X;
        f.y.atan2(f.x)
    }

    /// A view of the world for the sensors: the islands (and the walls, with `walls`) as
    /// static obstacles, and every vessel (in the world's order), borrowed from the rapier
    /// sets.
    pub fn sensor_scene(&self, walls: bool) -> SensorScene<'_> {
        let shown: &[ColliderHandle] = if walls { &self.walls } else { &[] };
        scene_of(
            &self.regions,
            &self.vessels,
            &self.obstacles,
            &self.obstacle_cells,
            shown,
        )
    }

    /// [`World::sensor_scene`] and, beside it, the sea and the time: the next step's
    /// synthesis (`sea.update(time)`, which that step would run first) can then run while
    /// the sensors cast, as neither touches what the other reads.
    pub fn sensor_scene_and_sea(&mut self, walls: bool) -> (SensorScene<'_>, &mut Sea, f64) {
        let shown: &[ColliderHandle] = if walls { &self.walls } else { &[] };
        let scene = scene_of(
            &self.regions,
            &self.vessels,
            &self.obstacles,
            &self.obstacle_cells,
            shown,
        );
        (scene, &mut self.sea, self.time)
    }

    /// Moves vessel `i` to (x, y) with heading `heading` (rad counterclockwise from east) and
    /// forward speed `speed` (m/s), upright at height `z` of its body origin, without
    /// rotation; its thrusters are reset. For episode resets.
    pub fn place_vessel(&mut self, i: usize, x: f64, y: f64, z: f64, heading: f64, speed: f64) {
        self.move_to_region(i, region_of(&self.regions, DVec2::new(x, y)));
        let v = &mut self.vessels[i];
        let rotation = Quat::from_rotation_z(heading as f32);
        let body = &mut self.regions[v.region].physics.bodies[v.body];
        body.set_position(
            Pose::from_parts(Vec3::new(x as f32, y as f32, z as f32), rotation),
            true,
        );
        body.set_linvel(rotation * Vec3::new(speed as f32, 0.0, 0.0), true);
        body.set_angvel(Vec3::ZERO, true);
        for t in &mut v.thrusters {
            *t = ThrusterState::default();
        }
        v.collision = CollisionFlags::default();
    }

    /// Sets the action of an `external` vessel (ignored by the other controllers).
    pub fn set_external_action(&mut self, i: usize, action: Action) {
        let v = &mut self.vessels[i];
        v.controller = Box::new(External(action));
    }

    /// One step of Δt: the sea advances, every vessel gets its hull wrench and thrust, and
    /// rapier integrates.
    ///
    /// Runs on the current rayon pool; called from outside one, the whole step moves onto
    /// the global pool. A thread that is not a worker hands each parallel stage over to the
    /// pool and sleeps until it is done, so one hand-over a step spares a wake-up of each
    /// side for every stage.
    pub fn step(&mut self) {
        rayon::scope(|_| self.step_on_pool());
    }

    fn step_on_pool(&mut self) {
        let dt = self.spec.dt;
        let clock = std::time::Instant::now();
        self.sea.update(self.time);
        let sea_done = clock.elapsed().as_secs_f64();
        self.perceive(dt);
        // Vessels are independent within a step: their forces are computed in parallel on the
        // current rayon pool (one scratch per worker), each from its own state, so the result
        // does not depend on the thread count.
        let states: Vec<BodyState> = (0..self.vessels.len())
            .map(|i| self.body_state(i))
            .collect();
        let (sea, wind, params) = (&self.sea, &self.wind, &self.spec.hull_forces);
        let totals: Vec<aeolus_hull::Wrench> = self
            .vessels
            .par_iter_mut()
            .zip(states.par_iter())
            .map(|(v, state)| {
                HULL_FORCES
                    .with_borrow_mut(|forces| vessel_step(v, state, sea, wind, params, dt, forces))
            })
            .collect();
        let vessels_done = clock.elapsed().as_secs_f64();
        // The regions are independent too: each applies its vessels' wrenches and steps its
        // rapier world in parallel with the others, each a task of its own (a region whose
        // vessels are aground costs several times one whose vessels are afloat).
        let mut groups: Vec<Vec<(&mut VesselBody, aeolus_hull::Wrench)>> =
            self.regions.iter().map(|_| Vec::new()).collect();
        for (v, total) in self.vessels.iter_mut().zip(totals) {
            groups[v.region].push((v, total));
        }
        self.regions
            .par_iter_mut()
            .zip(groups.into_par_iter())
            .with_max_len(1)
            .for_each(|(region, mut group)| step_region(&mut region.physics, &mut group, dt));
        for i in 0..self.vessels.len() {
            let p = self.body_state(i).position.truncate();
            if !self.regions[self.vessels[i].region].keeps(p, self.region_margin) {
                self.move_to_region(i, region_of(&self.regions, p));
            }
        }
        let physics_done = clock.elapsed().as_secs_f64();
        self.timings.sea_s += sea_done;
        self.timings.vessels_s += vessels_done - sea_done;
        self.timings.physics_s += physics_done - vessels_done;
        self.time += dt;
        self.steps += 1;
    }

    /// Shows the sensors' view to every controller that perceives (policy pilots). Those
    /// controllers are lifted out of their vessels while the view borrows the world.
    fn perceive(&mut self, dt: f64) {
        if !self.vessels.iter().any(|v| v.controller.perceives()) {
            return;
        }
        // The view borrows only the rapier sets, so the controllers can be told in place.
        let scene = scene_of(
            &self.regions,
            &self.vessels,
            &self.obstacles,
            &self.obstacle_cells,
            &self.walls,
        );
        for (i, v) in self.vessels.iter_mut().enumerate() {
            if !v.controller.perceives() {
                continue;
            }
            let me = &scene.vessels[i];
            v.controller.perceive(&Perception {
                scene: &scene,
                ego: i,
                forward: DVec2::from_angle(me.heading),
                position: me.position.truncate(),
                collision: v.collision.any(),
                dt,
            });
        }
    }

    /// Moves vessel `i` into region `to`'s rapier world, if it is not there.
    fn move_to_region(&mut self, i: usize, to: usize) {
        let v = &mut self.vessels[i];
        if v.region == to {
            return;
        }
        let (from, into) = if v.region < to {
            let (a, b) = self.regions.split_at_mut(to);
            (&mut a[v.region].physics, &mut b[0].physics)
        } else {
            let (a, b) = self.regions.split_at_mut(v.region);
            (&mut b[0].physics, &mut a[to].physics)
        };
        (v.body, v.collider) = transfer(from, into, v.body, v.collider);
        v.region = to;
    }
}

/// Whether continuous collision detection is on when [`ScenarioSpec::ccd`] is left
/// automatic: when the fastest vessel, at its top speed `fastest` (m/s), moves in a step of
/// `dt` s more than half the thinnest of `walls`, or more than 0.5 m (half a metre-thick
/// wall) whatever the walls.
///
/// Below that a hull cannot cross a wall's mid-plane in one step, so the contact pushes it
/// back out on the side it came from; terrain is a surface over solid ground, and hulls are
/// metres across. (rapier 0.36 recomputes the mass properties of every fast convex hull at
/// every step of its sweeps, which at the default Δt cost as much as the rest of the
/// training scene's rigid-body step.)
pub fn auto_ccd(fastest: f64, dt: f64, walls: &[WallSpec]) -> bool {
    let thinnest = walls.iter().map(|w| w.thickness).fold(1.0, f64::min);
    fastest * dt > 0.5 * thinnest
}

thread_local! {
    /// Each worker's hull-force scratch, kept warm from step to step.
    static HULL_FORCES: std::cell::RefCell<HullForces> = std::cell::RefCell::new(HullForces::new());
}

/// One region's step: its vessels' wrenches applied to their bodies, its rapier step, and
/// the vessels' collision flags. A region of static colliders alone is left as it is.
fn step_region(
    physics: &mut PhysicsWorld,
    group: &mut [(&mut VesselBody, aeolus_hull::Wrench)],
    dt: f64,
) {
    if group.is_empty() {
        return;
    }
    for (v, total) in group.iter() {
        // Applied as impulses, changing the velocities before rapier moves the bodies:
        // that is symplectic Euler. As persistent forces (`add_force`) rapier's position
        // update used the old velocity, an explicit Euler step whose energy grows by
        // (ω·Δt)² a step: a floating barge's heave doubled in amplitude every few cycles.
        let body = &mut physics.bodies[v.body];
        body.apply_impulse((total.force * dt).as_vec3(), true);
        body.apply_torque_impulse((total.torque * dt).as_vec3(), true);
    }
    physics.step();
    // Collision flags from the narrow phase's active contacts; handles are per rapier
    // world, so a vessel's partner is a vessel if it is one of this region's.
    for k in 0..group.len() {
        let mine = group[k].0.collider;
        let mut flags = CollisionFlags::default();
        for pair in physics.narrow_phase.contact_pairs_with(mine) {
            if !pair.has_any_active_contact() {
                continue;
            }
            let other = if pair.collider1 == mine {
                pair.collider2
            } else {
                pair.collider1
            };
            if group.iter().any(|(v, _)| v.collider == other) {
                flags.vessel = true;
            } else {
                flags.terrain = true;
            }
        }
        group[k].0.collision = flags;
    }
}

/// The kinematic state of vessel `v` in `physics`, f64, world frame.
fn state_of(physics: &PhysicsWorld, v: &VesselBody) -> BodyState {
    let b = &physics.bodies[v.body];
    let pose = b.position();
    BodyState {
        position: pose.translation.as_dvec3(),
        orientation: DQuat::from_xyzw(
            pose.rotation.x as f64,
            pose.rotation.y as f64,
            pose.rotation.z as f64,
            pose.rotation.w as f64,
        )
        .normalize(),
        linear_velocity: b.linvel().as_dvec3(),
        angular_velocity: b.angvel().as_dvec3(),
    }
}

/// The sensors' view of `vessels` and the static colliders `obstacles` and `walls`,
/// borrowing only the rapier sets (the vessels' data is copied in), so that the vessels
/// can be updated while it lives.
fn scene_of<'a>(
    regions: &'a [PhysicsRegion],
    vessels: &[VesselBody],
    obstacles: &[ColliderHandle],
    cells: &'a [Option<TerrainCells>],
    walls: &[ColliderHandle],
) -> SensorScene<'a> {
    let colliders = &regions[0].physics.colliders;
    let obstacle = |h: ColliderHandle| {
        let c = &colliders[h];
        Obstacle::new(c.shape(), *c.position())
    };
    let obstacles = obstacles
        .iter()
        .enumerate()
        .map(|(i, &h)| match cells.get(i).and_then(Option::as_ref) {
            Some(cells) => obstacle(h).with_cells(cells),
            None => obstacle(h),
        })
        .chain(walls.iter().map(|&h| obstacle(h)))
        .collect();
    let vessels = vessels
        .iter()
        .map(|v| {
            let physics = &regions[v.region].physics;
            let c = &physics.colliders[v.collider];
            let s = state_of(physics, v);
            let forward = s.orientation * DVec3::X;
            VesselTarget {
                shape: c.shape(),
                pose: *c.position(),
                position: s.position + s.orientation * v.vessel.cog,
                velocity: s.linear_velocity,
                heading: forward.y.atan2(forward.x),
                radius: v.radius,
            }
        })
        .collect();
    SensorScene::new(obstacles, vessels)
}

/// One vessel's share of a step: hull wrench, controller, thrusters. Returns the total
/// wrench about the centre of gravity, world frame.
fn vessel_step(
    v: &mut VesselBody,
    state: &BodyState,
    sea: &Sea,
    wind: &Wind,
    params: &aeolus_hull::HullForceParams,
    dt: f64,
    forces: &mut HullForces,
) -> aeolus_hull::Wrench {
    let model = &v.vessel;
    let wrench = forces.compute(
        &model.mesh,
        model.cog,
        model.length,
        state,
        sea,
        wind,
        params,
    );
    let forward = state.orientation * DVec3::X;
    let input = ControllerInput {
        position: [state.position.x, state.position.y],
        heading: forward.y.atan2(forward.x),
        speed: state.linear_velocity.truncate().length(),
        yaw_rate: state.angular_velocity.z,
        dt,
    };
    let action = v.controller.act(&input);
    let g = state.position + state.orientation * model.cog;
    let mut total = wrench.total;
    let speed = state.linear_velocity.length();
    for (spec, thruster) in model.spec.thrusters.iter().zip(&mut v.thrusters) {
        spec.step(thruster, action, dt);
        let (f, p) = spec.body_force(thruster, speed);
        let at = state.position + state.orientation * p;
        total += aeolus_hull::Wrench::at(state.orientation * f, at, g);
        // The steering foil works where it is under water, on its velocity through the
        // water (orbital motion and the wind-driven current included, as for the hull).
        if spec.foil_area > 0.0 {
            let water = sea.sample(at.x, at.y);
            if at.z < water.elevation {
                let current = wind.unit() * (params.current_factor * wind.speed);
                let through_water = state.linear_velocity + state.angular_velocity.cross(at - g)
                    - DVec3::from_array(water.velocity)
                    - current;
                let body_velocity = state.orientation.inverse() * through_water;
                let side = spec.foil_force(thruster, body_velocity, params.water_density);
                total += aeolus_hull::Wrench::at(state.orientation * side, at, g);
            }
        }
    }
    v.last_wrench = wrench;
    v.last_action = action;
    total
}
