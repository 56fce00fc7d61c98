//! The compiled world model: everything about a scenario that stepping never changes —
//! vessels with their mass properties and collision hulls, islands with their heightfields,
//! walls, regions, the CCD decision — checked and built once from a [`ScenarioSpec`]
//! (MuJoCo's `mjModel` to the [`World`](super::World)'s `mjData`). Worlds and their resets
//! are made from it many times without regenerating any of it.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use aeolus_hull::hydrostatics::{hydrostatic_report, hydrostatic_warnings};
use aeolus_hull::library::builtin_vessels;
use aeolus_hull::{Action, Vessel};
use aeolus_sensors::TerrainCells;
use glam::{DVec2, Quat, Vec3};
use rapier3d::prelude::*;

use super::colav_pilot::{Planner, Sensing};
use super::collision_hull::collision_hull;
use super::controller::ControllerSpec;
use super::policy_pilot::PolicyPilot;
use super::spec::{ScenarioSpec, SeaSpec, StartPose, VesselEntry, WallSpec};
use crate::chart::Chart;
use crate::error::SimError;
use crate::policy::Policy;
use crate::terrain::{Heightmap, IslandSpec, island_heights};

/// Depth of the flat seabed under still water, m (a calm sea has no depth of its own).
const CALM_SEABED: f64 = 150.0;

/// Half the side of the square the world's positions must lie in, m. rapier keeps
/// positions in f32, whose spacing at 100 km is 8 mm: farther out, a step of a slow boat
/// loses centimetres (at 10⁶ km, metres).
pub const WORLD_EXTENT: f64 = 1e5;

/// Fastest a vessel may start, m/s (the fastest built-in vessel tops out at 24 m/s).
pub const MAX_START_SPEED: f64 = 100.0;

/// Longest run, s (11.6 days of simulated time).
pub const MAX_DURATION: f64 = 1e6;

/// Strongest calm-water wind, m/s (a hurricane's U10 is under 80).
pub const MAX_WIND_SPEED: f64 = 100.0;

/// A compiled scenario (see the module doc). Shared by every world made from it.
#[derive(Debug)]
pub struct WorldModel {
    /// The scenario it was compiled from.
    pub spec: ScenarioSpec,
    /// The vessels, in the scenario's order.
    pub vessels: Vec<VesselModel>,
    /// The islands, in the scenario's order.
    pub islands: Vec<IslandModel>,
    /// The walls' colliders (cuboids from the seabed to their top).
    pub walls: Vec<Collider>,
    /// The rectangles of the physics regions after the open sea (region 0), in order: the
    /// south-west and north-east corners (east, north), m.
    pub regions: Vec<[DVec2; 2]>,
    /// Whether continuous collision detection is on (the scenario's `ccd`, or
    /// [`auto_ccd`]).
    pub ccd: bool,
    /// How far, m, a vessel's body origin may go past the edge of its region before it
    /// moves to another: the largest hull radius (see
    /// [`PhysicsRegion::keeps`](super::PhysicsRegion::keeps)).
    pub region_margin: f64,
    /// Depth of the flat seabed the islands and walls stand on, m.
    pub seabed: f64,
    /// The chart of the islands and walls, for the planners that keep off the land.
    pub chart: Chart,
    /// What the scenario holds that is accepted but suspicious, one sentence each naming
    /// its key (the command line prints them).
    pub warnings: Vec<String>,
}

/// One island: its heights, its heightfield collider and the cell maxima the sensors'
/// ray casts skip empty cells with.
#[derive(Debug)]
pub struct IslandModel {
    /// The heightmap (Algorithm 2).
    pub heights: Heightmap,
    /// The fixed heightfield collider, posed in the world.
    pub collider: Collider,
    /// The cell maxima of the collider's heightfield.
    pub cells: Option<TerrainCells>,
}

/// One vessel of the model.
#[derive(Debug)]
pub struct VesselModel {
    /// Name from the scenario (unique).
    pub name: String,
    /// Hull, mass properties and thrusters (shared by every vessel of the same file).
    pub vessel: Arc<Vessel>,
    /// The collision hull: the mesh's convex hull simplified within
    /// [`ScenarioSpec::collision_tolerance`].
    pub hull: SharedShape,
    /// Radius of the smallest vertical cylinder about the centre of gravity that holds the
    /// hull, m (for the sensors' angular extents and the regions' margin).
    pub radius: f64,
    /// Where it starts.
    pub start: StartPose,
    /// Its waypoints (east, north), m.
    pub waypoints: Vec<[f64; 2]>,
    /// Who steers it, with its assets loaded.
    pub pilot: PilotModel,
}

/// A vessel's controller as compiled: the scenario's [`ControllerSpec`], checked, with any
/// file it names loaded.
#[derive(Clone, Debug)]
pub enum PilotModel {
    /// A fixed action.
    Constant(Action),
    /// Actions are written by the caller ([`World::set_action`](super::World::set_action)).
    External,
    /// A kinematic vessel holding its start heading at `speed` exactly.
    ConstantVelocity {
        /// Speed over ground, m/s.
        speed: f64,
    },
    /// The waypoint autopilot.
    Autopilot {
        /// Cruise speed, m/s.
        speed: f64,
        /// Waypoint switching radius, m.
        radius: f64,
    },
    /// A collision-avoidance planner with its helm.
    Colav {
        /// The planner and its parameters.
        planner: super::colav_pilot::Planner,
        /// Where it learns of the others.
        sensing: super::colav_pilot::Sensing,
        /// Cruise speed, m/s.
        speed: f64,
        /// Waypoint switching radius, m.
        radius: f64,
    },
    /// A trained policy on the sensors it was trained with.
    Policy {
        /// The loaded policy.
        policy: Arc<Policy>,
        /// Waypoint switching radius, m.
        radius: f64,
        /// Cruise speed it is held to, m/s (none: its own).
        speed: Option<f64>,
    },
}

impl WorldModel {
    /// Checks `spec` and builds its model; vessel and policy files are looked up relative
    /// to `base`. Every error names the scenario key and what is allowed.
    pub fn compile(spec: &ScenarioSpec, base: &Path) -> Result<Arc<Self>, SimError> {
        check_scalars(spec)?;
        let seabed = match &spec.sea {
            SeaSpec::Waves(p) => {
                p.validate().map_err(|source| SimError::Sea {
                    key: "sea".into(),
                    source,
                })?;
                p.depth
            }
            SeaSpec::Calm { .. } => CALM_SEABED,
        };
        let regions = compile_regions(spec)?;
        let islands = spec
            .islands
            .iter()
            .enumerate()
            .map(|(k, island)| compile_island(k, island, spec.seed, seabed))
            .collect::<Result<Vec<_>, _>>()?;
        let walls = spec
            .walls
            .iter()
            .enumerate()
            .map(|(k, wall)| compile_wall(k, wall, seabed))
            .collect::<Result<Vec<_>, _>>()?;
        let (vessels, warnings) = compile_vessels(spec, base, &islands)?;
        let fastest = vessels
            .iter()
            .map(|v| v.vessel.spec.max_speed)
            .fold(0.0, f64::max);
        let ccd = spec
            .ccd
            .unwrap_or_else(|| auto_ccd(fastest, spec.dt, &spec.walls));
        let region_margin = vessels.iter().map(|v| v.radius).fold(0.0, f64::max);
        let heights: Vec<&Heightmap> = islands.iter().map(|m| &m.heights).collect();
        let chart = Chart::new(&heights, &spec.walls);
        Ok(Arc::new(Self {
            spec: spec.clone(),
            vessels,
            islands,
            walls,
            regions,
            ccd,
            region_margin,
            seabed,
            chart,
            warnings,
        }))
    }

    /// Height of the terrain at (x, y), m (negative under water): the highest island there,
    /// −∞ where no island is (over the flat seabed).
    pub fn ground(&self, x: f64, y: f64) -> f64 {
        ground_of(&self.islands, x, y)
    }
}

fn ground_of(islands: &[IslandModel], x: f64, y: f64) -> f64 {
    islands
        .iter()
        .filter_map(|m| m.heights.height_at(x, y))
        .fold(f64::NEG_INFINITY, f64::max)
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

/// The scenario's scalars: time step, duration, force parameters, collision tolerance.
fn check_scalars(spec: &ScenarioSpec) -> Result<(), SimError> {
    if !(spec.dt.is_finite() && spec.dt > 0.0 && spec.dt <= 0.1) {
        return Err(SimError::invalid(
            "dt",
            format!("{} s: allowed (0, 0.1] s", spec.dt),
        ));
    }
    if !(spec.duration.is_finite() && (0.0..=MAX_DURATION).contains(&spec.duration)) {
        return Err(SimError::invalid(
            "duration",
            format!("{:?} s: allowed [0, {MAX_DURATION:e}] s", spec.duration),
        ));
    }
    if let SeaSpec::Calm {
        wind_speed,
        wind_direction_deg,
    } = spec.sea
    {
        if !(wind_speed.is_finite() && (0.0..=MAX_WIND_SPEED).contains(&wind_speed)) {
            return Err(SimError::invalid(
                "sea.calm.wind_speed",
                format!("{wind_speed:?} m/s: allowed [0, {MAX_WIND_SPEED}] m/s"),
            ));
        }
        if !(wind_direction_deg.is_finite() && wind_direction_deg.abs() <= 3600.0) {
            return Err(SimError::invalid(
                "sea.calm.wind_direction_deg",
                format!("{wind_direction_deg:?}°: allowed [−3600, 3600]°"),
            ));
        }
    }
    spec.weather.validate("weather")?;
    spec.hull_forces
        .validate()
        .map_err(|source| SimError::Hull {
            key: "hull_forces".into(),
            source,
        })?;
    if spec.vessels.is_empty() {
        return Err(SimError::invalid(
            "vessels",
            "none given: at least one vessel is needed",
        ));
    }
    if !(0.0..=1.0).contains(&spec.collision_tolerance) {
        return Err(SimError::invalid(
            "collision_tolerance",
            format!("{} m: allowed [0, 1] m", spec.collision_tolerance),
        ));
    }
    Ok(())
}

fn compile_regions(spec: &ScenarioSpec) -> Result<Vec<[DVec2; 2]>, SimError> {
    spec.regions
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let (lo, hi) = (DVec2::from_array(r.min), DVec2::from_array(r.max));
            if lo.is_finite() && hi.is_finite() && lo.cmplt(hi).all() {
                Ok([lo, hi])
            } else {
                Err(SimError::invalid(
                    format!("regions[{k}]"),
                    format!(
                        "min {:?}, max {:?}: allowed finite corners, min < max",
                        r.min, r.max
                    ),
                ))
            }
        })
        .collect()
}

/// Island `k`: its heights (seeded by its own seed, else the scenario's + k) and its fixed
/// heightfield collider on the seabed.
fn compile_island(
    k: usize,
    island: &IslandSpec,
    seed: u64,
    seabed: f64,
) -> Result<IslandModel, SimError> {
    let key = |f: &str| format!("islands[{k}].{f}");
    if !(island.size.is_finite() && island.size > 0.0 && island.size <= 1e5) {
        return Err(SimError::invalid(
            key("size"),
            format!("{} m: allowed (0, 1e5] m", island.size),
        ));
    }
    if !(8..=2048).contains(&island.grid) {
        return Err(SimError::invalid(
            key("grid"),
            format!("{}: allowed [8, 2048]", island.grid),
        ));
    }
    if !island.centre.iter().all(|v| v.is_finite()) {
        return Err(SimError::invalid(
            key("centre"),
            "allowed finite coordinates, m",
        ));
    }
    let heights = island_heights(
        island,
        island.seed.unwrap_or(seed.wrapping_add(k as u64)),
        seabed,
    );
    let n = heights.n;
    // parry's heightfield is Y-up over (x, z) with rows along z; rotated +90° about x its z
    // rows run along −y, so row i holds the world row n − 1 − i.
    let mut data = vec![0.0f32; n * n];
    for i in 0..n {
        for j in 0..n {
            data[i + j * n] = heights.heights[(n - 1 - i) * n + j] as f32;
        }
    }
    let grid = rapier3d::parry::utils::Array2::new(n, n, data);
    let collider =
        ColliderBuilder::heightfield(grid, Vec3::new(island.size as f32, 1.0, island.size as f32))
            .position(Pose::from_parts(
                Vec3::new(island.centre[0] as f32, island.centre[1] as f32, 0.0),
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            ))
            .build();
    let cells = collider.shape().as_heightfield().map(TerrainCells::new);
    Ok(IslandModel {
        heights,
        collider,
        cells,
    })
}

/// Wall `k`: a cuboid from the seabed to its top, centred on its segment.
fn compile_wall(k: usize, wall: &WallSpec, seabed: f64) -> Result<Collider, SimError> {
    let key = |f: &str| format!("walls[{k}].{f}");
    if !wall.from.iter().chain(&wall.to).all(|v| v.is_finite()) {
        return Err(SimError::invalid(
            key("from"),
            "allowed finite coordinates, m",
        ));
    }
    let (a, b) = (DVec2::from_array(wall.from), DVec2::from_array(wall.to));
    let length = (b - a).length();
    if !(length > 0.0 && length <= 1e5) {
        return Err(SimError::invalid(
            key("to"),
            format!("{length} m from `from`: allowed (0, 1e5] m"),
        ));
    }
    for (field, value) in [("height", wall.height), ("thickness", wall.thickness)] {
        if !(value.is_finite() && value > 0.0 && value <= 100.0) {
            return Err(SimError::invalid(
                key(field),
                format!("{value} m: allowed (0, 100] m"),
            ));
        }
    }
    let mid = 0.5 * (a + b);
    let half_height = 0.5 * (wall.height + seabed);
    let centre_z = wall.height - half_height;
    let along = (b - a).y.atan2((b - a).x);
    Ok(ColliderBuilder::cuboid(
        0.5 * length as f32,
        0.5 * wall.thickness as f32,
        half_height as f32,
    )
    .position(Pose::from_parts(
        Vec3::new(mid.x as f32, mid.y as f32, centre_z as f32),
        Quat::from_rotation_z(along as f32),
    ))
    .build())
}

/// A loaded hull and what is derived from it alone, shared by the vessels of one file.
#[derive(Clone)]
struct Hull {
    vessel: Arc<Vessel>,
    shape: SharedShape,
    /// Largest horizontal distance of a vertex from the body origin, m.
    reach: f64,
    /// Largest horizontal distance of a vertex from the centre of gravity, m.
    radius: f64,
    /// What is suspicious in its hydrostatics (it is accepted).
    warnings: Vec<String>,
}

/// The vessels, and the warnings about what is suspicious in them.
fn compile_vessels(
    spec: &ScenarioSpec,
    base: &Path,
    islands: &[IslandModel],
) -> Result<(Vec<VesselModel>, Vec<String>), SimError> {
    let mut warnings = Vec::new();
    // The training scene's vessels share one file: it is loaded and hulled once.
    let mut hulls: HashMap<PathBuf, Hull> = HashMap::new();
    let mut vessels: Vec<VesselModel> = Vec::with_capacity(spec.vessels.len());
    let mut reaches: Vec<f64> = Vec::with_capacity(spec.vessels.len());
    for (i, entry) in spec.vessels.iter().enumerate() {
        let key = |k: &str| format!("vessels[{i}].{k}");
        if let Some(j) = spec.vessels[..i].iter().position(|o| o.name == entry.name) {
            return Err(SimError::invalid(
                key("name"),
                format!("`{}` is also the name of vessels[{j}]", entry.name),
            ));
        }
        check_waypoints(i, entry, islands)?;
        let hull = match hulls.get(&entry.vessel) {
            Some(h) => h.clone(),
            None => {
                let h = load_hull(&entry.vessel, base, spec)
                    .map_err(|e| e.at(&key("vessel"), &entry.vessel))?;
                for w in &h.warnings {
                    warnings.push(format!(
                        "{}: vessel `{}`: {w}",
                        key("vessel"),
                        entry.vessel.display()
                    ));
                }
                hulls.insert(entry.vessel.clone(), h.clone());
                h
            }
        };
        check_start(i, entry, &hull, &spec.vessels, &reaches, islands)?;
        let top = hull.vessel.spec.max_speed;
        if entry.start.speed.abs() > 2.0 * top {
            warnings.push(format!(
                "{}: {} m/s, more than twice the vessel's top speed {top} m/s",
                key("start.speed"),
                entry.start.speed
            ));
        }
        let pilot = compile_pilot(
            &entry.controller,
            &key("controller"),
            &hull.vessel,
            entry.start.speed,
            base,
        )?;
        reaches.push(hull.reach);
        vessels.push(VesselModel {
            name: entry.name.clone(),
            vessel: hull.vessel,
            hull: hull.shape,
            radius: hull.radius,
            start: entry.start,
            waypoints: entry.waypoints.clone(),
            pilot,
        });
    }
    Ok((vessels, warnings))
}

/// Waypoints must be finite and in water deeper than 1 m: one on land cannot be reached.
fn check_waypoints(i: usize, entry: &VesselEntry, islands: &[IslandModel]) -> Result<(), SimError> {
    for (k, w) in entry.waypoints.iter().enumerate() {
        let key = format!("vessels[{i}].waypoints[{k}]");
        if !w.iter().all(|v| v.is_finite() && v.abs() <= WORLD_EXTENT) {
            return Err(SimError::invalid(
                key,
                format!("{w:?}: allowed coordinates within ±{WORLD_EXTENT:e} m"),
            ));
        }
        let ground = ground_of(islands, w[0], w[1]);
        if ground > -1.0 {
            return Err(SimError::invalid(
                key,
                format!(
                    "({}, {}) is inside an island (terrain at {ground:.1} m); allowed: water deeper than 1 m",
                    w[0], w[1]
                ),
            ));
        }
    }
    Ok(())
}

/// A start must be finite, in water deeper than 1 m, and clear of the vessels before it
/// (bounding circles in the horizontal plane).
fn check_start(
    i: usize,
    entry: &VesselEntry,
    hull: &Hull,
    entries: &[VesselEntry],
    reaches: &[f64],
    islands: &[IslandModel],
) -> Result<(), SimError> {
    let key = format!("vessels[{i}].start");
    let s = entry.start;
    let bounded = [
        (s.x, WORLD_EXTENT, "x", "m"),
        (s.y, WORLD_EXTENT, "y", "m"),
        (s.z, 100.0, "z", "m"),
        (s.heading_deg, 3600.0, "heading_deg", "°"),
        (s.speed, MAX_START_SPEED, "speed", "m/s"),
    ];
    for (v, limit, field, unit) in bounded {
        if !(v.is_finite() && v.abs() <= limit) {
            return Err(SimError::invalid(
                format!("{key}.{field}"),
                format!("{v} {unit}: allowed [−{limit:e}, {limit:e}] {unit}"),
            ));
        }
    }
    if ground_of(islands, s.x, s.y) > -1.0 {
        return Err(SimError::invalid(
            key,
            format!(
                "({}, {}) is inside an island; allowed: water deeper than 1 m",
                s.x, s.y
            ),
        ));
    }
    if ![s.x, s.y, s.z, s.heading_deg, s.speed]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(SimError::invalid(
            key,
            format!("{s:?}: allowed finite values"),
        ));
    }
    for (j, r_other) in reaches.iter().enumerate() {
        let o = entries[j].start;
        let gap = (s.x - o.x).hypot(s.y - o.y);
        if gap < hull.reach + r_other {
            return Err(SimError::invalid(
                key,
                format!(
                    "overlaps vessels[{j}] (`{}`): centres {gap:.1} m apart, at least {:.1} m needed",
                    entries[j].name,
                    hull.reach + r_other
                ),
            ));
        }
    }
    Ok(())
}

/// Why a hull could not be loaded, before the key is known.
enum HullLoad {
    Vessel(aeolus_hull::HullError),
    NoHull(super::collision_hull::NoHull),
}

impl HullLoad {
    fn at(self, key: &str, vessel: &Path) -> SimError {
        let vessel = vessel.display().to_string();
        match self {
            Self::Vessel(source) => SimError::Vessel {
                key: key.into(),
                vessel,
                source,
            },
            Self::NoHull(why) => SimError::Vessel {
                key: key.into(),
                vessel,
                source: aeolus_hull::HullError::InvalidMesh {
                    name: None,
                    reason: format!("no collision hull: {why}"),
                },
            },
        }
    }
}

/// A vessel by built-in name, else by file relative to `base`, with its collision hull; one
/// that sinks in the scenario's water is refused, as `aeolus hull stats` refuses it.
fn load_hull(name: &Path, base: &Path, spec: &ScenarioSpec) -> Result<Hull, HullLoad> {
    let tolerance = spec.collision_tolerance;
    let key = name.to_string_lossy();
    let vessel = match builtin_vessels().into_iter().find(|b| b.spec.name == key) {
        Some(b) => {
            let mesh = b.shape.mesh(b.resolution).map_err(HullLoad::Vessel)?;
            Vessel::from_spec(b.spec, mesh).map_err(HullLoad::Vessel)?
        }
        None => Vessel::load(&base.join(name)).map_err(HullLoad::Vessel)?,
    };
    let points: Vec<Vec3> = vessel.mesh.vertices.iter().map(|v| v.as_vec3()).collect();
    let shape = SharedShape::new(collision_hull(&points, tolerance).map_err(HullLoad::NoHull)?);
    let horizontal = |origin: glam::DVec3| {
        vessel
            .mesh
            .vertices
            .iter()
            .map(|v| (*v - origin).truncate().length())
            .fold(0.0, f64::max)
    };
    let (reach, radius) = (horizontal(glam::DVec3::ZERO), horizontal(vessel.cog));
    let v = &vessel;
    let report = hydrostatic_report(&v.mesh, v.spec.mass, v.cog, v.inertia, &spec.hull_forces)
        .map_err(HullLoad::Vessel)?;
    let warnings = hydrostatic_warnings(&report, &v.mesh);
    Ok(Hull {
        vessel: Arc::new(vessel),
        shape,
        reach,
        radius,
        warnings,
    })
}

/// A collision-avoidance pilot, its cruise speed (≥ 0 m/s) and waypoint radius (> 0 m)
/// checked.
fn colav(
    key: &str,
    planner: Planner,
    sensing: Sensing,
    speed: f64,
    radius: f64,
) -> Result<PilotModel, SimError> {
    if speed.is_finite() && speed >= 0.0 && radius.is_finite() && radius > 0.0 {
        Ok(PilotModel::Colav {
            planner,
            sensing,
            speed,
            radius,
        })
    } else {
        Err(SimError::invalid(
            key,
            format!("speed {speed} m/s, radius {radius} m: allowed speed ≥ 0 m/s and radius > 0 m"),
        ))
    }
}

/// The controller of a vessel, checked, its policy file loaded (relative to `base`).
fn compile_pilot(
    spec: &ControllerSpec,
    key: &str,
    vessel: &Vessel,
    start_speed: f64,
    base: &Path,
) -> Result<PilotModel, SimError> {
    Ok(match spec.clone() {
        ControllerSpec::Constant { thrust, yaw } => {
            PilotModel::Constant(Action::new(thrust, yaw).map_err(|source| SimError::Hull {
                key: key.into(),
                source,
            })?)
        }
        ControllerSpec::External => PilotModel::External,
        ControllerSpec::ConstantVelocity { speed } => {
            let speed = speed.unwrap_or(start_speed);
            if !(speed.is_finite() && (0.0..=100.0).contains(&speed)) {
                return Err(SimError::invalid(
                    format!("{key}.speed"),
                    format!("{speed} m/s: allowed [0, 100] m/s"),
                ));
            }
            PilotModel::ConstantVelocity { speed }
        }
        ControllerSpec::VelocityObstacle {
            speed,
            radius,
            sensing,
            params,
        } => {
            params
                .validate()
                .map_err(|e| SimError::invalid(format!("{key}.params"), e))?;
            colav(
                key,
                Planner::VelocityObstacle(params),
                sensing,
                speed,
                radius,
            )?
        }
        ControllerSpec::Sbmpc {
            speed,
            radius,
            sensing,
            params,
        } => {
            params
                .validate()
                .map_err(|e| SimError::invalid(format!("{key}.params"), e))?;
            colav(key, Planner::Sbmpc(params), sensing, speed, radius)?
        }
        ControllerSpec::Autopilot { speed, radius } => {
            if !(speed.is_finite() && speed >= 0.0 && radius.is_finite() && radius > 0.0) {
                return Err(SimError::invalid(
                    key,
                    format!(
                        "autopilot speed {speed} m/s, radius {radius} m: allowed speed ≥ 0 m/s and radius > 0 m"
                    ),
                ));
            }
            PilotModel::Autopilot { speed, radius }
        }
        ControllerSpec::Policy {
            path,
            radius,
            speed,
        } => compile_policy(&path, radius, speed, key, vessel, base)?,
    })
}

/// A policy controller: its radius and speed checked, its policy (a `builtin:NAME` or a
/// file relative to `base`) loaded.
fn compile_policy(
    path: &Path,
    radius: f64,
    speed: Option<f64>,
    key: &str,
    vessel: &Vessel,
    base: &Path,
) -> Result<PilotModel, SimError> {
    if !(radius.is_finite() && radius > 0.0) {
        return Err(SimError::invalid(
            format!("{key}.radius"),
            format!("{radius} m: allowed > 0 m"),
        ));
    }
    if let Some(v) = speed {
        if !(v.is_finite() && v > 0.0 && v <= vessel.spec.max_speed) {
            return Err(SimError::invalid(
                format!("{key}.speed"),
                format!(
                    "{v} m/s: allowed (0, {}] m/s, the vessel's top speed",
                    vessel.spec.max_speed
                ),
            ));
        }
    }
    let key = format!("{key}.path");
    let policy =
        Policy::open(&path.to_string_lossy(), base).map_err(|source| SimError::Policy {
            key: key.clone(),
            source,
        })?;
    PolicyPilot::check(&policy).map_err(|source| SimError::Policy { key, source })?;
    Ok(PilotModel::Policy {
        policy: Arc::new(policy),
        radius,
        speed,
    })
}
