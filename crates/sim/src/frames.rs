//! Camera frames of a world (feature `render`): what a camera on a vessel, one
//! following it, one over the whole scene or one fixed in the world sees of the world's
//! own data — the sea the hulls float on, the hulls at their rigid-body poses, the
//! islands' heightmaps, under the scenario's `[weather]` (the weather that dims the
//! phenomenological detector) — and the labels of the vessels in view
//! ([`aeolus_render::labels`]).

use aeolus_render::{
    Atmosphere, Frame, HULL_PAINTS, Label, Mesh, Rasteriser, SEA_COLOUR, Scene, Sea, WaterGrid,
    labels,
};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::DVec3;

use crate::error::SimError;
use crate::navigation_lights::HullExtent;
use crate::world::{World, WorldModel};

/// Where a camera is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CameraMount {
    /// On vessel `vessel`, at the camera spec's mount point, looking along its heading
    /// (stabilised in roll and pitch, as the sensors' camera).
    Onboard {
        /// The vessel's index.
        vessel: usize,
    },
    /// Following vessel `vessel`: `behind` m astern of its centre of gravity and `above` m
    /// over the still water, looking along its heading.
    Chase {
        /// The vessel's index.
        vessel: usize,
        /// Distance astern, m.
        behind: f64,
        /// Height above the still water, m.
        above: f64,
    },
    /// Fixed in the world.
    Fixed {
        /// Where it is and which way it looks.
        pose: CameraPose,
    },
    /// Over the whole scene: looking along `heading` and down by `tilt` at the vessels'
    /// centroid, from the nearest distance at which every hull, `margin` m around it
    /// included, is inside the image (and at least [`OVERVIEW_MIN_DISTANCE`]). It is placed
    /// afresh each frame, so it follows the vessels and draws back as they spread.
    Overview {
        /// Heading of the optical axis, rad counterclockwise from east.
        heading: f64,
        /// Depression of the optical axis, rad, in (0, π/2].
        tilt: f64,
        /// Clearance kept around each hull's bounding sphere, m.
        margin: f64,
    },
}

/// A camera in a world: its intrinsics and where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldCamera {
    /// Resolution, field of view and (for [`CameraMount::Onboard`]) mount point.
    pub spec: CameraSpec,
    /// Where it is.
    pub mount: CameraMount,
}

/// Distance astern of a chase camera, m.
pub const CHASE_BEHIND: f64 = 30.0;
/// Height of a chase camera above the still water, m.
pub const CHASE_ABOVE: f64 = 10.0;
/// Heading of the default overview camera, rad: looking north, so that east is to the
/// right of the image as on a chart.
pub const OVERVIEW_HEADING: f64 = std::f64::consts::FRAC_PI_2;
/// Depression of the default overview camera, rad (45°).
pub const OVERVIEW_TILT: f64 = std::f64::consts::FRAC_PI_4;
/// Clearance the overview camera keeps around each hull, m.
pub const OVERVIEW_MARGIN: f64 = 5.0;
/// The overview camera comes no nearer its look-at point than this, m.
pub const OVERVIEW_MIN_DISTANCE: f64 = 20.0;

/// What `--camera` takes, for the error messages.
const CAMERA_CHOICES: &str = "a vessel's name, chase:NAME, overview[:HEADING_DEG,TILT_DEG] \
     or fixed:X,Y,Z,HEADING_DEG,TILT_DEG";

impl WorldCamera {
    /// The camera `choice` names in `world`; `None` is the first vessel's forward camera.
    ///
    /// - `NAME`: that vessel's forward camera (a vessel's name wins over the words below);
    /// - `chase:NAME`: following it, [`CHASE_BEHIND`] astern and [`CHASE_ABOVE`] up;
    /// - `overview`, or `overview:HEADING_DEG,TILT_DEG`: over all the vessels
    ///   ([`CameraMount::Overview`]; by default looking north, 45° down);
    /// - `fixed:X,Y,Z,HEADING_DEG,TILT_DEG`: still, at (X, Y, Z) m in the world frame,
    ///   its axis at HEADING_DEG counterclockwise from east and TILT_DEG below the
    ///   horizontal (as scenario files give headings: degrees, counterclockwise from east).
    pub fn named(world: &World, choice: Option<&str>, spec: CameraSpec) -> Result<Self, SimError> {
        let names = || -> Vec<&str> { world.vessels.iter().map(|v| v.name.as_str()).collect() };
        let missing = |name: &str| {
            SimError::invalid(
                "camera",
                format!(
                    "`{name}`: no such vessel; the scenario's vessels are {:?} (a camera is {CAMERA_CHOICES})",
                    names()
                ),
            )
        };
        let vessel = |name: &str| {
            world
                .vessels
                .iter()
                .position(|v| v.name == name)
                .ok_or_else(|| missing(name))
        };
        let Some(choice) = choice else {
            if world.vessels.is_empty() {
                return Err(SimError::invalid(
                    "camera",
                    "the scenario has no vessel to carry the default camera",
                ));
            }
            return Ok(Self {
                spec,
                mount: CameraMount::Onboard { vessel: 0 },
            });
        };
        let mount = if let Some(i) = world.vessels.iter().position(|v| v.name == choice) {
            CameraMount::Onboard { vessel: i }
        } else if let Some(name) = choice.strip_prefix("chase:") {
            CameraMount::Chase {
                vessel: vessel(name)?,
                behind: CHASE_BEHIND,
                above: CHASE_ABOVE,
            }
        } else if choice == "overview" {
            CameraMount::Overview {
                heading: OVERVIEW_HEADING,
                tilt: OVERVIEW_TILT,
                margin: OVERVIEW_MARGIN,
            }
        } else if let Some(numbers) = choice.strip_prefix("overview:") {
            let [heading, tilt] = numbers_of(choice, numbers)?;
            if !(tilt > 0.0 && tilt <= 90.0) {
                return Err(SimError::invalid(
                    "camera",
                    format!("`{choice}`: tilt {tilt}°: allowed (0, 90]° below the horizontal"),
                ));
            }
            CameraMount::Overview {
                heading: heading.to_radians(),
                tilt: tilt.to_radians(),
                margin: OVERVIEW_MARGIN,
            }
        } else if let Some(numbers) = choice.strip_prefix("fixed:") {
            let [x, y, z, heading, tilt] = numbers_of(choice, numbers)?;
            if tilt.abs() > 90.0 {
                return Err(SimError::invalid(
                    "camera",
                    format!("`{choice}`: tilt {tilt}°: allowed [-90, 90]°"),
                ));
            }
            CameraMount::Fixed {
                pose: CameraPose {
                    position: DVec3::new(x, y, z),
                    heading: heading.to_radians(),
                    tilt: tilt.to_radians(),
                },
            }
        } else {
            return Err(missing(choice));
        };
        Ok(Self { spec, mount })
    }

    /// The vessel the camera is on or follows; `None` for a fixed or overview camera.
    pub fn vessel(&self) -> Option<usize> {
        match self.mount {
            CameraMount::Onboard { vessel } | CameraMount::Chase { vessel, .. } => Some(vessel),
            CameraMount::Fixed { .. } | CameraMount::Overview { .. } => None,
        }
    }

    /// Where the camera is in `world` now.
    pub fn pose(&self, world: &World) -> CameraPose {
        let on = |vessel: usize| (world.centre_of_gravity(vessel), world.heading(vessel));
        match self.mount {
            CameraMount::Onboard { vessel } => {
                let (cog, heading) = on(vessel);
                CameraPose::mounted(&self.spec, cog, heading)
            }
            CameraMount::Chase {
                vessel,
                behind,
                above,
            } => {
                let (cog, heading) = on(vessel);
                CameraPose {
                    position: DVec3::new(
                        cog.x - behind * heading.cos(),
                        cog.y - behind * heading.sin(),
                        above,
                    ),
                    heading,
                    tilt: 0.0,
                }
            }
            CameraMount::Fixed { pose } => pose,
            CameraMount::Overview {
                heading,
                tilt,
                margin,
            } => {
                let spheres: Vec<(DVec3, f64)> = (0..world.vessels.len())
                    .map(|i| {
                        let cog = world.vessels[i].vessel.cog;
                        let radius = world.vessels[i]
                            .vessel
                            .mesh
                            .vertices
                            .iter()
                            .map(|&v| (v - cog).length())
                            .fold(0.0, f64::max);
                        (world.centre_of_gravity(i), radius + margin)
                    })
                    .collect();
                overview_pose(&self.spec, &spheres, heading, tilt)
            }
        }
    }
}

/// The numbers after the colon of `choice` (`numbers`, comma-separated), exactly `N`.
fn numbers_of<const N: usize>(choice: &str, numbers: &str) -> Result<[f64; N], SimError> {
    let bad = |why: String| {
        SimError::invalid(
            "camera",
            format!("`{choice}`: {why} (a camera is {CAMERA_CHOICES})"),
        )
    };
    let parsed: Vec<f64> = numbers
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("`{}` is not a finite number", s.trim())))
        })
        .collect::<Result<_, _>>()?;
    parsed
        .try_into()
        .map_err(|p: Vec<f64>| bad(format!("{} numbers, {N} wanted", p.len())))
}

/// The pose looking along `heading`, down by `tilt`, at the centroid of the `spheres`
/// (centre, radius; world frame, m) from the least distance D at which every sphere lies
/// inside the image of `spec` (and at least [`OVERVIEW_MIN_DISTANCE`]).
///
/// With q the offset of a sphere's centre from the look-at point in the camera's axes
/// (right, down, forward), the camera at look-at − D·forward sees it at (q_x, q_y, q_z + D);
/// it is inside the side planes x = ±z·tan(α/2) (α the horizontal field of view) when its
/// distance to each, (z·tan(α/2) − |x|)·cos(α/2), is at least its radius r:
/// D ≥ (|q_x| + r/cos(α/2))/tan(α/2) − q_z, and likewise with q_y and the vertical field
/// of view. D is the largest of these bounds, so the nearest sphere to an edge touches it.
pub fn overview_pose(
    spec: &CameraSpec,
    spheres: &[(DVec3, f64)],
    heading: f64,
    tilt: f64,
) -> CameraPose {
    let look_at = if spheres.is_empty() {
        DVec3::ZERO
    } else {
        spheres.iter().map(|s| s.0).sum::<DVec3>() / spheres.len() as f64
    };
    let mut pose = CameraPose {
        position: look_at,
        heading,
        tilt,
    };
    let [right, down, forward] = pose.axes();
    let half_h = 0.5 * spec.fov_deg.to_radians();
    let half_v = (half_h.tan() * spec.height as f64 / spec.width as f64).atan();
    let bound = |across: f64, along: f64, r: f64, half: f64| {
        (across.abs() + r / half.cos()) / half.tan() - along
    };
    let distance = spheres
        .iter()
        .map(|&(centre, r)| {
            let q = centre - look_at;
            let (x, y, z) = (q.dot(right), q.dot(down), q.dot(forward));
            bound(x, z, r, half_h).max(bound(y, z, r, half_v))
        })
        .fold(OVERVIEW_MIN_DISTANCE, f64::max);
    pose.position = look_at - distance * forward;
    pose
}

/// One frame of a world and the labels of the vessels in it.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraFrame {
    /// The image and its ids (vessel `i` is id `i + 1`).
    pub frame: Frame,
    /// Where the camera was.
    pub pose: CameraPose,
    /// The vessels in view, by index, and their labels: every vessel but the one an
    /// onboard camera is mounted on.
    pub labels: Vec<(usize, Label)>,
}

/// The terrain's colours, linear RGB, by height: sand to 1.5 m, grass to 15 m, rock above.
const TERRAIN_BANDS: [(f64, [f32; 3]); 3] = [
    (1.5, [0.62, 0.55, 0.38]),
    (15.0, [0.16, 0.26, 0.08]),
    (f64::INFINITY, [0.33, 0.31, 0.29]),
];

/// Most grid cells a side of an island's render mesh: finer heightmaps are sampled down.
const TERRAIN_CELLS: usize = 160;

/// The islands' triangles of one height band, world frame, and its colour.
struct TerrainBand {
    vertices: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    colour: [f32; 3],
}

/// Renders a world's cameras of one intrinsics: the rasteriser and the islands' meshes,
/// made once.
pub struct FrameMaker {
    rasteriser: Rasteriser,
    /// Every island, by height band.
    terrain: Vec<TerrainBand>,
    /// Each vessel's hull extents, in the model's order (where its lights go at night).
    extents: Vec<HullExtent>,
}

impl std::fmt::Debug for FrameMaker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrameMaker")
            .field("rasteriser", &self.rasteriser)
            .finish_non_exhaustive()
    }
}

impl FrameMaker {
    /// A frame maker for the images of `spec` in worlds of `model`.
    pub fn new(model: &WorldModel, spec: &CameraSpec) -> Result<Self, SimError> {
        let rasteriser = Rasteriser::new(spec)?;
        let mut terrain: Vec<TerrainBand> = TERRAIN_BANDS
            .iter()
            .map(|&(_, colour)| TerrainBand {
                vertices: Vec::new(),
                triangles: Vec::new(),
                colour,
            })
            .collect();
        for island in &model.islands {
            let h = &island.heights;
            let stride = h.n.div_ceil(TERRAIN_CELLS).max(1);
            let at = |i: usize, j: usize| {
                let (i, j) = (i.min(h.n - 1), j.min(h.n - 1));
                let p = h.position(i, j);
                DVec3::new(p[0], p[1], h.heights[j * h.n + i])
            };
            for j in (0..h.n - 1).step_by(stride) {
                for i in (0..h.n - 1).step_by(stride) {
                    let quad = [
                        at(i, j),
                        at(i + stride, j),
                        at(i + stride, j + stride),
                        at(i, j + stride),
                    ];
                    // Under a metre of water the sea hides it.
                    if quad.iter().all(|p| p.z < -1.0) {
                        continue;
                    }
                    let mean = quad.iter().map(|p| p.z).sum::<f64>() / 4.0;
                    let band = TERRAIN_BANDS
                        .iter()
                        .position(|&(top, _)| mean < top)
                        .unwrap_or(TERRAIN_BANDS.len() - 1);
                    let t = &mut terrain[band];
                    let base = t.vertices.len() as u32;
                    t.vertices.extend(quad);
                    t.triangles.push([base, base + 1, base + 2]);
                    t.triangles.push([base, base + 2, base + 3]);
                }
            }
        }
        terrain.retain(|t| !t.vertices.is_empty());
        let extents = model
            .vessels
            .iter()
            .map(|v| HullExtent::of(&v.vessel.mesh))
            .collect();
        Ok(Self {
            rasteriser,
            terrain,
            extents,
        })
    }

    /// The adapter the frames are drawn on.
    pub fn adapter(&self) -> &str {
        self.rasteriser.adapter()
    }

    /// The camera intrinsics it draws.
    pub fn spec(&self) -> &CameraSpec {
        self.rasteriser.spec()
    }

    /// Where the time of the frames rendered so far went.
    pub fn timings(&self) -> aeolus_render::RenderTimings {
        self.rasteriser.timings()
    }

    /// Starts the timings afresh.
    pub fn reset_timings(&mut self) {
        self.rasteriser.reset_timings();
    }

    /// The frame `camera` sees of `world` now; `seed` places the rain and snow.
    pub fn render(
        &mut self,
        world: &World,
        camera: &WorldCamera,
        seed: u64,
    ) -> Result<CameraFrame, SimError> {
        if let Some(vessel) = camera.vessel()
            && vessel >= world.vessels.len()
        {
            return Err(SimError::invalid(
                "camera",
                format!("vessel {vessel}: the world has {}", world.vessels.len()),
            ));
        }
        if camera.spec != *self.rasteriser.spec() {
            return Err(SimError::invalid(
                "camera",
                "its intrinsics differ from the frame maker's: make one per camera spec",
            ));
        }
        let hulls: Vec<Vec<DVec3>> = (0..world.vessels.len())
            .map(|i| {
                let s = world.body_state(i);
                world.vessels[i]
                    .vessel
                    .mesh
                    .vertices
                    .iter()
                    .map(|&v| s.position + s.orientation * v)
                    .collect()
            })
            .collect();
        let n = hulls.len() as u32;
        let mut meshes: Vec<Mesh<'_>> = hulls
            .iter()
            .enumerate()
            .map(|(i, vertices)| Mesh {
                vertices,
                triangles: &world.vessels[i].vessel.mesh.triangles,
                colour: HULL_PAINTS[i % HULL_PAINTS.len()],
                id: i as u32 + 1,
            })
            .collect();
        meshes.extend(self.terrain.iter().enumerate().map(|(k, t)| Mesh {
            vertices: &t.vertices,
            triangles: &t.triangles,
            colour: t.colour,
            id: n + 1 + k as u32,
        }));
        let atmosphere = Atmosphere::from_weather(&world.spec().weather);
        // At night every vessel shows its navigation lights.
        let lamps: Vec<_> = if atmosphere.is_night() {
            self.extents
                .iter()
                .enumerate()
                .flat_map(|(i, extent)| {
                    let s = world.body_state(i);
                    extent.navigation_lights(s.position, s.orientation, i as u32 + 1)
                })
                .collect()
        } else {
            Vec::new()
        };
        let scene = Scene {
            meshes: &meshes,
            lamps: &lamps,
            sea: Some(Sea {
                surface: &world.sea,
                level: 0.0,
                colour: SEA_COLOUR,
                grid: WaterGrid::default(),
            }),
            atmosphere,
            seed,
        };
        let pose = camera.pose(world);
        let frame = self.rasteriser.render(&pose, &scene)?;
        let own = match camera.mount {
            CameraMount::Onboard { vessel } => Some(vessel),
            _ => None,
        };
        let labels = labels(&camera.spec, &pose, &scene, &frame)
            .into_iter()
            .filter(|l| l.id <= n)
            .map(|l| (l.id as usize - 1, l))
            .filter(|&(i, _)| Some(i) != own)
            .collect();
        Ok(CameraFrame {
            frame,
            pose,
            labels,
        })
    }
}

/// What [`scenario_frames`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramesRun {
    /// Frames rendered, each camera.
    pub frames: usize,
    /// Simulated time at the end, s.
    pub sim_time_s: f64,
    /// Stopped by the `stop` flag.
    pub interrupted: bool,
}

/// Which frames [`scenario_frames`] renders.
#[derive(Clone, Copy, Debug)]
pub struct FramesOptions<'a> {
    /// The cameras, as [`WorldCamera::named`] reads them, all drawn at each frame's
    /// instant (none: the scenario's `cameras`, or where it lists none the first vessel's
    /// forward camera).
    pub cameras: &'a [&'a str],
    /// Their intrinsics, and those of the scenario's cameras where their entries give
    /// none.
    pub spec: CameraSpec,
    /// Frames at most, each camera (fewer when the scenario ends first).
    pub frames: usize,
    /// Physics steps between frames, at least 1.
    pub every: u64,
    /// Checked every step: when set, the run stops.
    pub stop: Option<&'a std::sync::atomic::AtomicBool>,
}

/// The cameras the scenario `spec` lists (its `cameras`), in `world`, each with the
/// intrinsics `camera_spec` but for those its entry gives; an error names the entry
/// (`cameras[i]`, `cameras[i].width`, …): one that is not a camera, intrinsics out of
/// range, or a camera listed twice (its frames would go where the first's do).
pub fn scenario_cameras(
    spec: &crate::world::ScenarioSpec,
    world: &World,
    camera_spec: CameraSpec,
) -> Result<Vec<WorldCamera>, SimError> {
    spec.cameras
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let name = &c.camera;
            if spec.cameras[..i].iter().any(|d| d.camera == *name) {
                return Err(SimError::invalid(
                    format!("cameras[{i}]"),
                    format!("`{name}` is listed twice; list each camera once"),
                ));
            }
            let own = CameraSpec {
                width: c.width.unwrap_or(camera_spec.width),
                height: c.height.unwrap_or(camera_spec.height),
                fov_deg: c.fov_deg.unwrap_or(camera_spec.fov_deg),
                ..camera_spec
            };
            own.validate(&format!("cameras[{i}]"))?;
            WorldCamera::named(world, Some(name), own).map_err(|e| match e {
                SimError::Invalid { message, .. } => {
                    SimError::invalid(format!("cameras[{i}]"), message)
                }
                other => other,
            })
        })
        .collect()
}

/// The cameras a render draws: those `named` (on a command line, in a call), or where
/// none is, the scenario's own `cameras` (empty where it lists none: then the default
/// camera): the rule [`scenario_frames`] draws by, for callers that name its outputs
/// (the CLI's folders, the Python binding's dictionary keys).
pub fn chosen_cameras<'a, S: AsRef<str>>(
    named: &'a [S],
    spec: &'a crate::world::ScenarioSpec,
) -> Vec<&'a str> {
    if named.is_empty() {
        spec.cameras.iter().map(|c| c.camera.as_str()).collect()
    } else {
        named.iter().map(AsRef::as_ref).collect()
    }
}

/// The frame makers of a render, one for each camera intrinsics in it (a rasteriser draws
/// one image size and field of view).
#[derive(Debug, Default)]
pub struct FrameMakers {
    makers: Vec<FrameMaker>,
}

impl FrameMakers {
    /// The maker of `spec`'s images, made the first time they are asked for.
    pub fn for_spec(
        &mut self,
        model: &WorldModel,
        spec: &CameraSpec,
    ) -> Result<&mut FrameMaker, SimError> {
        let k = match self.makers.iter().position(|m| m.spec() == spec) {
            Some(k) => k,
            None => {
                self.makers.push(FrameMaker::new(model, spec)?);
                self.makers.len() - 1
            }
        };
        Ok(&mut self.makers[k])
    }

    /// The adapter the frames are drawn on (every maker asks for the same one); empty
    /// before the first.
    pub fn adapter(&self) -> &str {
        self.makers.first().map_or("", FrameMaker::adapter)
    }

    /// Where the time of all their frames went.
    pub fn timings(&self) -> aeolus_render::RenderTimings {
        self.makers.iter().map(FrameMaker::timings).sum()
    }
}

/// Runs the scenario `spec` (files relative to `base`) and hands `on_frame` the world, the
/// camera's index in `options.cameras` (or, where that is empty, in the scenario's
/// `cameras`) and its frame, for every camera at t = 0 and every
/// `every` physics steps after. Returns the frame makers too, for their adapter and
/// timings.
pub fn scenario_frames(
    spec: &crate::world::ScenarioSpec,
    base: &std::path::Path,
    options: &FramesOptions<'_>,
    mut on_frame: impl FnMut(&World, usize, CameraFrame) -> Result<(), SimError>,
) -> Result<(FramesRun, FrameMakers), SimError> {
    let FramesOptions {
        cameras,
        spec: camera_spec,
        frames,
        every,
        stop,
    } = *options;
    use crate::world::Pilots;
    if every == 0 {
        return Err(SimError::invalid("every", "0: allowed ≥ 1 physics step"));
    }
    camera_spec.validate("camera")?;
    let model = WorldModel::compile(spec, base)?;
    let mut world = World::new(model.clone(), spec.seed)?;
    let mut pilots = Pilots::new(&model);
    // The scenario's own cameras are checked whether or not `cameras` replaces them: a bad
    // entry in a file is an error wherever the file is used to render.
    let listed = scenario_cameras(spec, &world, camera_spec)?;
    let cameras: Vec<WorldCamera> = if !cameras.is_empty() {
        cameras
            .iter()
            .map(|&c| WorldCamera::named(&world, Some(c), camera_spec))
            .collect::<Result<_, _>>()?
    } else if !listed.is_empty() {
        listed
    } else {
        vec![WorldCamera::named(&world, None, camera_spec)?]
    };
    let mut makers = FrameMakers::default();
    let total_steps = (spec.duration / spec.dt).round() as u64;
    let frames = frames.min((total_steps / every + 1) as usize);
    let stopped = || stop.is_some_and(|s| s.load(std::sync::atomic::Ordering::Relaxed));
    let mut run = FramesRun {
        frames: 0,
        sim_time_s: 0.0,
        interrupted: false,
    };
    'frames: for k in 0..frames {
        if k > 0 {
            for _ in 0..every {
                if stopped() {
                    run.interrupted = true;
                    break 'frames;
                }
                pilots.act(&mut world);
                world.step();
            }
        }
        // Every camera's frame k has the same rain and snow seed: one instant, one sky.
        for (c, camera) in cameras.iter().enumerate() {
            let maker = makers.for_spec(&model, &camera.spec)?;
            let shot = maker.render(&world, camera, spec.seed.wrapping_add(k as u64))?;
            on_frame(&world, c, shot)?;
        }
        run.frames += 1;
    }
    run.sim_time_s = world.time;
    Ok((run, makers))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use rand::{Rng, SeedableRng};

    /// Signed distances of a sphere from the four planes bounding the image of `spec`
    /// seen from `pose`, positive inside, each less the radius: the planes are built
    /// from the pixel rays of the image's corners, independently of [`overview_pose`]'s
    /// closed form.
    fn clearances(spec: &CameraSpec, pose: &CameraPose, centre: DVec3, r: f64) -> [f64; 4] {
        let (w, h) = (spec.width as f64, spec.height as f64);
        let corners = [
            DVec2::new(0.0, 0.0),
            DVec2::new(w, 0.0),
            DVec2::new(w, h),
            DVec2::new(0.0, h),
        ]
        .map(|c| pose.pixel_ray(spec, c));
        let middle = pose.pixel_ray(spec, DVec2::new(0.5 * w, 0.5 * h));
        let d = centre - pose.position;
        std::array::from_fn(|k| {
            let mut n = corners[k].cross(corners[(k + 1) % 4]).normalize();
            if n.dot(middle) < 0.0 {
                n = -n;
            }
            n.dot(d) - r
        })
    }

    #[test]
    fn the_overview_camera_is_as_near_as_keeps_every_hull_in_the_image() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for trial in 0..200 {
            let spec = CameraSpec {
                width: rng.random_range(64..1280),
                height: rng.random_range(48..960),
                fov_deg: rng.random_range(30.0..120.0),
                ..CameraSpec::default()
            };
            let n = rng.random_range(1..6);
            let spheres: Vec<(DVec3, f64)> = (0..n)
                .map(|_| {
                    let p = DVec3::new(
                        rng.random_range(-400.0..400.0),
                        rng.random_range(-400.0..400.0),
                        rng.random_range(-1.0..1.0),
                    );
                    (p, rng.random_range(3.0..40.0))
                })
                .collect();
            let heading = rng.random_range(-3.2..3.2);
            let tilt = rng.random_range(0.2..std::f64::consts::FRAC_PI_2);
            let pose = overview_pose(&spec, &spheres, heading, tilt);
            assert_eq!((pose.heading, pose.tilt), (heading, tilt));
            let worst = spheres
                .iter()
                .flat_map(|&(c, r)| clearances(&spec, &pose, c, r))
                .fold(f64::INFINITY, f64::min);
            // Every sphere inside, and the nearest one touching an edge (unless the
            // camera is held off at its least distance).
            assert!(
                worst > -1e-6,
                "trial {trial}: a sphere is {worst} m outside"
            );
            let centroid = spheres.iter().map(|s| s.0).sum::<DVec3>() / n as f64;
            let distance = (centroid - pose.position).length();
            if distance > OVERVIEW_MIN_DISTANCE + 1e-9 {
                assert!(worst < 1e-6, "trial {trial}: {worst} m to spare");
            }
            // And the look-at point is on the optical axis.
            let axis = pose.axes()[2];
            assert!((centroid - pose.position).normalize().dot(axis) > 1.0 - 1e-12);
        }
    }

    #[test]
    fn a_lone_small_vessel_is_seen_from_the_least_distance() {
        let spec = CameraSpec::default();
        let pose = overview_pose(&spec, &[(DVec3::new(10.0, 20.0, 0.0), 1.0)], 0.3, 0.5);
        let d = (DVec3::new(10.0, 20.0, 0.0) - pose.position).length();
        assert!((d - OVERVIEW_MIN_DISTANCE).abs() < 1e-9, "{d}");
        // 45° down from OVERVIEW_MIN_DISTANCE: the camera is above the water.
        assert!((pose.position.z - OVERVIEW_MIN_DISTANCE * 0.5f64.sin()).abs() < 1e-9);
    }
}
