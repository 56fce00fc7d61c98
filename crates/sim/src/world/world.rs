//! The world: the mutable state of a simulation (MuJoCo's `mjData`) — rapier bodies moved
//! by hull forces and thrusters on a shared sea — made from a compiled [`WorldModel`], and
//! its step as a list of named stages.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use aeolus_hull::{Action, BodyState, HullForces, HullWrench, ThrusterState, Vessel, Wind, Wrench};
use aeolus_ocean::WaterSurface;
use aeolus_sensors::{Obstacle, SensorScene, VesselTarget};
use glam::{DQuat, DVec2, DVec3, Quat, Vec3};
use rapier3d::prelude::*;
use rayon::prelude::*;

use super::model::{IslandModel, PilotModel, VesselModel, WorldModel};
use super::region::{PhysicsRegion, region_of, transfer};
use super::sea::Sea;
use super::spec::ScenarioSpec;
use crate::error::SimError;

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

/// One vessel of the world: the handles of its body, its action and actuator state.
pub struct VesselBody {
    /// Name from the scenario.
    pub name: String,
    /// Its physics region (an index into [`World::regions`]), whose rapier world holds its
    /// body and collider.
    pub region: usize,
    /// The rapier body.
    pub body: RigidBodyHandle,
    /// Its collider (the model's collision hull).
    pub collider: ColliderHandle,
    /// Contacts during the last step.
    pub collision: CollisionFlags,
    /// Hull, mass properties and thrusters (the model's, shared).
    pub vessel: Arc<Vessel>,
    /// Actuator state of each thruster.
    pub thrusters: Vec<ThrusterState>,
    /// The action the next step applies (MuJoCo's `ctrl`): written by the vessel's pilot
    /// ([`Pilots::act`](super::Pilots::act)) or by the caller ([`World::set_action`]).
    pub action: Action,
    /// The hull wrench of the last step, world frame, about the centre of gravity.
    pub last_wrench: HullWrench,
    /// Radius of the smallest vertical cylinder about the centre of gravity that holds
    /// the hull, m (for the sensors' angular extents).
    pub radius: f64,
    /// A kinematic body at constant velocity (a `constant_velocity` target): no hull
    /// forces act on it.
    pub kinematic: bool,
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
    /// Hull forces and thrusters.
    pub vessels_s: f64,
    /// rapier's step, the collision flags and moving vessels between regions.
    pub physics_s: f64,
}

/// Times consecutive stages: each [`Stopwatch::lap`] adds the time since the last one to
/// a [`StepTimings`] field, so the step's code reads as its stages alone.
struct Stopwatch(Instant);

impl Stopwatch {
    fn start() -> Self {
        Self(Instant::now())
    }

    fn lap(&mut self, total: &mut f64) {
        let now = Instant::now();
        *total += (now - self.0).as_secs_f64();
        self.0 = now;
    }
}

/// The mutable state of a simulation, made from a [`WorldModel`].
pub struct World {
    /// The compiled scenario (shared, immutable).
    pub model: Arc<WorldModel>,
    /// The seed of this world's sea.
    pub seed: u64,
    /// The physics regions, each a rapier world: region 0 is the open sea, which also holds
    /// every static collider (see [`PhysicsRegion`]); the others are the model's `regions`,
    /// in order.
    pub regions: Vec<PhysicsRegion>,
    /// The sea, shared by every vessel.
    pub sea: Sea,
    /// The wind (drives the sea's spectrum and the aerodynamic forces).
    pub wind: Wind,
    /// The vessels, in the model's order.
    pub vessels: Vec<VesselBody>,
    /// The islands' heightfield colliders in region 0, in the model's order (copies of
    /// them are in the regions they come near).
    pub obstacles: Vec<ColliderHandle>,
    /// The walls' colliders in region 0.
    pub walls: Vec<ColliderHandle>,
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

impl World {
    /// A world of `model` at t = 0 with its vessels at their starts and the sea of `seed`
    /// (the scenario's own seed gives the scenario's sea).
    pub fn new(model: Arc<WorldModel>, seed: u64) -> Result<Self, SimError> {
        let (sea, wind) = Sea::new(&model.spec.sea, seed).map_err(|source| SimError::Sea {
            key: "sea".into(),
            source,
        })?;
        Ok(Self::with_sea(model, seed, sea, wind))
    }

    /// Compiles `spec` (files relative to `base`) and makes its world with the scenario's
    /// seed: [`WorldModel::compile`] then [`World::new`].
    pub fn from_spec(spec: &ScenarioSpec, base: &Path) -> Result<Self, SimError> {
        Self::new(WorldModel::compile(spec, base)?, spec.seed)
    }

    /// Back to t = 0 with the sea of `seed`: every body at its start, every action and
    /// thruster at rest. Nothing of the model is rebuilt, and the sea's spectrum is kept
    /// when the seed is the same; the result is the world [`World::new`] would make.
    pub fn reset(&mut self, seed: u64) -> Result<(), SimError> {
        if seed == self.seed && self.sea.restart() {
            let calm = Sea::Calm(aeolus_ocean::FlatWater::default());
            let sea = std::mem::replace(&mut self.sea, calm);
            *self = Self::with_sea(self.model.clone(), seed, sea, self.wind);
        } else {
            *self = Self::new(self.model.clone(), seed)?;
        }
        Ok(())
    }

    /// The rapier worlds and vessels of `model` around a sea at t = 0.
    fn with_sea(model: Arc<WorldModel>, seed: u64, sea: Sea, wind: Wind) -> Self {
        let gravity = model.spec.hull_forces.gravity;
        let dt = model.spec.dt;
        let mut regions = vec![PhysicsRegion::new(None, gravity, dt)];
        regions.extend(
            model
                .regions
                .iter()
                .map(|&b| PhysicsRegion::new(Some(b), gravity, dt)),
        );
        let open = &mut regions[0].physics;
        let obstacles = model
            .islands
            .iter()
            .map(|island| open.insert_collider(island.collider.clone(), None))
            .collect();
        let walls = model
            .walls
            .iter()
            .map(|wall| open.insert_collider(wall.clone(), None))
            .collect();
        let vessels = model
            .vessels
            .iter()
            .map(|v| spawn_vessel(v, &mut regions, model.ccd))
            .collect();
        copy_statics_into_regions(&mut regions, &model);
        Self {
            model,
            seed,
            regions,
            sea,
            wind,
            vessels,
            obstacles,
            walls,
            time: 0.0,
            steps: 0,
            timings: StepTimings::default(),
        }
    }

    /// The scenario the model was compiled from.
    pub fn spec(&self) -> &ScenarioSpec {
        &self.model.spec
    }

    /// The kinematic state of vessel `i`, f64, world frame.
    pub fn body_state(&self, i: usize) -> BodyState {
        let v = &self.vessels[i];
        state_of(&self.regions[v.region].physics, v)
    }

    /// Height of the terrain at (x, y), m (negative under water): the highest island there,
    /// −∞ where no island is (over the flat seabed).
    pub fn ground(&self, x: f64, y: f64) -> f64 {
        self.model.ground(x, y)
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

    /// Vessel `i`'s speed over ground (its horizontal velocity's length), m/s.
    pub fn speed(&self, i: usize) -> f64 {
        self.body_state(i).linear_velocity.truncate().length()
    }

    /// Vessel `i`'s state as a helm reads it (its centre of gravity, heading, speed over
    /// ground and yaw rate), for a command held `dt` s.
    pub fn controller_input(&self, i: usize, dt: f64) -> super::ControllerInput {
        super::ControllerInput {
            position: self.centre_of_gravity(i).truncate().to_array(),
            heading: self.heading(i),
            speed: self.speed(i),
            yaw_rate: self.body_state(i).angular_velocity.z,
            dt,
        }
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
            &self.model.islands,
            shown,
        )
    }

    /// [`World::sensor_scene`] and, beside it, the sea and the time: the next step's
    /// synthesis (`sea.step_to(time)`, which that step would run first) can then run while
    /// the sensors cast, as neither touches what the other reads.
    pub fn sensor_scene_and_sea(&mut self, walls: bool) -> (SensorScene<'_>, &mut Sea, f64) {
        let shown: &[ColliderHandle] = if walls { &self.walls } else { &[] };
        let scene = scene_of(
            &self.regions,
            &self.vessels,
            &self.obstacles,
            &self.model.islands,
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

    /// Whether vessels `i` and `j` were in contact at the end of the last step (vessels in
    /// different regions never are).
    pub fn touching(&self, i: usize, j: usize) -> bool {
        let (a, b) = (&self.vessels[i], &self.vessels[j]);
        a.region == b.region
            && self.regions[a.region]
                .physics
                .narrow_phase
                .contact_pair(a.collider, b.collider)
                .is_some_and(|pair| pair.has_any_active_contact())
    }

    /// The distance between the collision hulls of vessels `i` and `j` now, m (0 where
    /// they touch or overlap).
    pub fn hull_distance(&self, i: usize, j: usize) -> f64 {
        let collider = |k: usize| {
            let v = &self.vessels[k];
            &self.regions[v.region].physics.colliders[v.collider]
        };
        let (a, b) = (collider(i), collider(j));
        rapier3d::parry::query::distance(a.position(), a.shape(), b.position(), b.shape())
            .map_or(f64::NAN, |d| d.distance as f64)
    }

    /// Sets the action vessel `i`'s next step applies. A vessel with a pilot (anything but
    /// an `external` controller) has it overwritten at the pilot's next
    /// [`Pilots::act`](super::Pilots::act); an external one keeps it until set again.
    pub fn set_action(&mut self, i: usize, action: Action) {
        self.vessels[i].action = action;
    }

    /// One step of Δt: the sea advances, every vessel's hull wrench and thrust are
    /// computed from its state and action, and every region's rapier world integrates.
    /// Pilots run before it ([`Pilots::act`](super::Pilots::act)); the step itself only
    /// reads the actions.
    ///
    /// Runs on the current rayon pool; called from outside one, the whole step moves onto
    /// the global pool. A thread that is not a worker hands each parallel stage over to the
    /// pool and sleeps until it is done, so one hand-over a step spares a wake-up of each
    /// side for every stage.
    pub fn step(&mut self) {
        rayon::scope(|_| self.step_on_pool());
    }

    fn step_on_pool(&mut self) {
        let mut clock = Stopwatch::start();
        let mut timings = self.timings;
        self.advance_sea();
        clock.lap(&mut timings.sea_s);
        let wrenches = self.compute_wrenches();
        clock.lap(&mut timings.vessels_s);
        self.integrate_regions(wrenches);
        self.rehome_vessels();
        clock.lap(&mut timings.physics_s);
        self.timings = timings;
        self.time += self.model.spec.dt;
        self.steps += 1;
    }

    /// Stage 1: the sea to the step's start time.
    fn advance_sea(&mut self) {
        self.sea.step_to(self.time);
    }

    /// Stage 2: every vessel's total wrench (hull, thrusters, steering foil) about its
    /// centre of gravity, world frame. Vessels are independent within a step: their forces
    /// are computed in parallel on the current rayon pool (one scratch per worker), each
    /// from its own state, so the result does not depend on the thread count.
    fn compute_wrenches(&mut self) -> Vec<Wrench> {
        let states: Vec<BodyState> = (0..self.vessels.len())
            .map(|i| self.body_state(i))
            .collect();
        let (sea, wind) = (&self.sea, &self.wind);
        let (params, dt) = (&self.model.spec.hull_forces, self.model.spec.dt);
        self.vessels
            .par_iter_mut()
            .zip(states.par_iter())
            .map(|(v, state)| {
                HULL_FORCES.with_borrow_mut(|forces| {
                    vessel_wrench(v, state, sea, wind, params, dt, forces)
                })
            })
            .collect()
    }

    /// Stage 3: each region applies its vessels' wrenches and steps its rapier world, in
    /// parallel with the others, each a task of its own (a region whose vessels are aground
    /// costs several times one whose vessels are afloat).
    fn integrate_regions(&mut self, wrenches: Vec<Wrench>) {
        let dt = self.model.spec.dt;
        let mut groups: Vec<Vec<(&mut VesselBody, Wrench)>> =
            self.regions.iter().map(|_| Vec::new()).collect();
        for (v, total) in self.vessels.iter_mut().zip(wrenches) {
            groups[v.region].push((v, total));
        }
        self.regions
            .par_iter_mut()
            .zip(groups.into_par_iter())
            .with_max_len(1)
            .for_each(|(region, mut group)| step_region(&mut region.physics, &mut group, dt));
    }

    /// Stage 4: vessels that left their region's rectangle (by more than the margin) move
    /// into the rapier world of the region they are in now.
    fn rehome_vessels(&mut self) {
        for i in 0..self.vessels.len() {
            let p = self.body_state(i).position.truncate();
            if !self.regions[self.vessels[i].region].keeps(p, self.model.region_margin) {
                self.move_to_region(i, region_of(&self.regions, p));
            }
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

/// Vessel `v`'s body and collider at its start, in the region its start lies in.
fn spawn_vessel(v: &VesselModel, regions: &mut [PhysicsRegion], ccd: bool) -> VesselBody {
    let s = v.start;
    let rotation = Quat::from_rotation_z(s.heading_deg.to_radians() as f32);
    let i3 = v.vessel.inertia;
    let inertia = rapier3d::math::Matrix::from_cols(
        i3.x_axis.as_vec3(),
        i3.y_axis.as_vec3(),
        i3.z_axis.as_vec3(),
    );
    // A constant-velocity target is a kinematic body moving at its speed along its start
    // heading; everything else is dynamic.
    let (builder, speed, kinematic) = match v.pilot {
        PilotModel::ConstantVelocity { speed } => {
            (RigidBodyBuilder::kinematic_velocity_based(), speed, true)
        }
        _ => (RigidBodyBuilder::dynamic(), s.speed, false),
    };
    let body = builder
        .pose(Pose::from_parts(
            Vec3::new(s.x as f32, s.y as f32, s.z as f32),
            rotation,
        ))
        .linvel(rotation * Vec3::new(speed as f32, 0.0, 0.0))
        .additional_mass_properties(MassProperties::with_inertia_matrix(
            v.vessel.cog.as_vec3(),
            v.vessel.spec.mass as f32,
            inertia,
        ))
        .can_sleep(false)
        .ccd_enabled(ccd)
        .build();
    let region = region_of(regions, DVec2::new(s.x, s.y));
    let physics = &mut regions[region].physics;
    let body = physics.insert_body(body);
    // Kinematic hulls report their contacts with terrain and walls too (rapier skips
    // kinematic-fixed pairs by default).
    let types = if kinematic {
        ActiveCollisionTypes::default() | ActiveCollisionTypes::KINEMATIC_FIXED
    } else {
        ActiveCollisionTypes::default()
    };
    let collider = ColliderBuilder::new(v.hull.clone())
        .density(0.0)
        .active_events(ActiveEvents::COLLISION_EVENTS)
        .active_collision_types(types)
        .build();
    let collider = physics.insert_collider(collider, Some(body));
    // Mass properties are otherwise computed at the first step, after the first impulses
    // would have been applied to a body of zero mass.
    physics.bodies[body].recompute_mass_properties_from_colliders(&physics.colliders);
    let action = match v.pilot {
        PilotModel::Constant(a) => a,
        _ => Action::default(),
    };
    VesselBody {
        name: v.name.clone(),
        region,
        body,
        collider,
        collision: CollisionFlags::default(),
        vessel: v.vessel.clone(),
        thrusters: vec![ThrusterState::default(); v.vessel.spec.thrusters.len()],
        action,
        last_wrench: HullWrench::default(),
        radius: v.radius,
        kinematic,
    }
}

/// Gives each region after the open sea a copy of the static colliders that come within
/// reach of a vessel it holds: one whose body origin is at most the model's region margin
/// outside it. Sets every region's CCD substeps by the model's decision.
fn copy_statics_into_regions(regions: &mut [PhysicsRegion], model: &WorldModel) {
    let reach = 2.0 * model.region_margin + 10.0;
    let (open, rest) = regions.split_first_mut().expect("region 0 exists");
    for c in model
        .islands
        .iter()
        .map(|i| &i.collider)
        .chain(&model.walls)
    {
        let aabb = c.compute_aabb();
        for r in rest.iter_mut().filter(|r| r.near(&aabb, reach)) {
            r.physics.insert_collider(c.clone(), None);
        }
    }
    for physics in std::iter::once(&mut open.physics).chain(rest.iter_mut().map(|r| &mut r.physics))
    {
        physics.integration_parameters.max_ccd_substeps = usize::from(model.ccd);
    }
}

thread_local! {
    /// Each worker's hull-force scratch, kept warm from step to step.
    static HULL_FORCES: std::cell::RefCell<HullForces> = std::cell::RefCell::new(HullForces::new());
}

/// One region's step: its vessels' wrenches applied to their bodies, its rapier step, and
/// the vessels' collision flags. A region of static colliders alone is left as it is.
fn step_region(physics: &mut PhysicsWorld, group: &mut [(&mut VesselBody, Wrench)], dt: f64) {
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

/// The sensors' view of `vessels`, the islands (`obstacles`, their handles, with the
/// model's `islands` for their cells) and the walls `walls`, borrowing only the rapier
/// sets and the model (the vessels' data is copied in), so that the vessels can be
/// updated while it lives.
fn scene_of<'a>(
    regions: &'a [PhysicsRegion],
    vessels: &[VesselBody],
    obstacles: &[ColliderHandle],
    islands: &'a [IslandModel],
    walls: &[ColliderHandle],
) -> SensorScene<'a> {
    let colliders = &regions[0].physics.colliders;
    let obstacle = |h: ColliderHandle| {
        let c = &colliders[h];
        Obstacle::new(c.shape(), *c.position())
    };
    let obstacles = obstacles
        .iter()
        .zip(islands)
        .map(|(&h, island)| match &island.cells {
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

/// One vessel's share of a step: its hull wrench, and its thrusters stepped toward its
/// action. Returns the total wrench about the centre of gravity, world frame.
fn vessel_wrench(
    v: &mut VesselBody,
    state: &BodyState,
    sea: &Sea,
    wind: &Wind,
    params: &aeolus_hull::HullForceParams,
    dt: f64,
    forces: &mut HullForces,
) -> Wrench {
    if v.kinematic {
        return Wrench::default();
    }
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
    let g = state.position + state.orientation * model.cog;
    let mut total = wrench.total;
    let speed = state.linear_velocity.length();
    for (spec, thruster) in model.spec.thrusters.iter().zip(&mut v.thrusters) {
        spec.step(thruster, v.action, dt);
        let (f, p) = spec.body_force(thruster, speed);
        let at = state.position + state.orientation * p;
        total += Wrench::at(state.orientation * f, at, g);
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
                total += Wrench::at(state.orientation * side, at, g);
            }
        }
    }
    v.last_wrench = wrench;
    total
}
