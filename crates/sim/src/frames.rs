//! Camera frames of a world (feature `render`): what a camera on a vessel, or one
//! following it, sees of the world's own data — the sea the hulls float on, the hulls at
//! their rigid-body poses, the islands' heightmaps, under the scenario's `[weather]` (the
//! weather that dims the phenomenological detector) — and the labels of the vessels in
//! view ([`aeolus_render::labels`]).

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

impl WorldCamera {
    /// The camera `choice` names in `world`: a vessel's name for its forward camera,
    /// `chase:NAME` for one following it ([`CHASE_BEHIND`] astern, [`CHASE_ABOVE`] up);
    /// `None` for the first vessel's forward camera.
    pub fn named(world: &World, choice: Option<&str>, spec: CameraSpec) -> Result<Self, SimError> {
        let (chase, name) = match choice {
            None => (false, None),
            Some(c) => match c.strip_prefix("chase:") {
                Some(name) => (true, Some(name)),
                None => (false, Some(c)),
            },
        };
        let vessel = match name {
            None => 0,
            Some(name) => world
                .vessels
                .iter()
                .position(|v| v.name == name)
                .ok_or_else(|| {
                    let names: Vec<&str> = world.vessels.iter().map(|v| v.name.as_str()).collect();
                    SimError::invalid(
                        "camera",
                        format!("`{name}`: no such vessel; the scenario's vessels are {names:?} (or chase:NAME)"),
                    )
                })?,
        };
        let mount = if chase {
            CameraMount::Chase {
                vessel,
                behind: CHASE_BEHIND,
                above: CHASE_ABOVE,
            }
        } else {
            CameraMount::Onboard { vessel }
        };
        Ok(Self { spec, mount })
    }

    /// The vessel the camera is on or follows.
    pub fn vessel(&self) -> usize {
        match self.mount {
            CameraMount::Onboard { vessel } | CameraMount::Chase { vessel, .. } => vessel,
        }
    }

    /// Where the camera is in `world` now.
    pub fn pose(&self, world: &World) -> CameraPose {
        let vessel = self.vessel();
        let (cog, heading) = (world.centre_of_gravity(vessel), world.heading(vessel));
        match self.mount {
            CameraMount::Onboard { .. } => CameraPose::mounted(&self.spec, cog, heading),
            CameraMount::Chase { behind, above, .. } => CameraPose {
                position: DVec3::new(
                    cog.x - behind * heading.cos(),
                    cog.y - behind * heading.sin(),
                    above,
                ),
                heading,
                tilt: 0.0,
            },
        }
    }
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
        if camera.vessel() >= world.vessels.len() {
            return Err(SimError::invalid(
                "camera",
                format!(
                    "vessel {}: the world has {}",
                    camera.vessel(),
                    world.vessels.len()
                ),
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
            CameraMount::Chase { .. } => None,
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
    /// Frames rendered.
    pub frames: usize,
    /// Simulated time at the end, s.
    pub sim_time_s: f64,
    /// Stopped by the `stop` flag.
    pub interrupted: bool,
}

/// Which frames [`scenario_frames`] renders.
#[derive(Clone, Copy, Debug)]
pub struct FramesOptions<'a> {
    /// The camera, as [`WorldCamera::named`] reads it (None: the first vessel's forward
    /// camera).
    pub camera: Option<&'a str>,
    /// Its intrinsics.
    pub spec: CameraSpec,
    /// Frames at most (fewer when the scenario ends first).
    pub frames: usize,
    /// Physics steps between frames, at least 1.
    pub every: u64,
    /// Checked every step: when set, the run stops.
    pub stop: Option<&'a std::sync::atomic::AtomicBool>,
}

/// Runs the scenario `spec` (files relative to `base`) and hands `on_frame` the frame of
/// the camera of `options` at t = 0 and every `every` physics steps after. Returns the
/// frame maker too, for its adapter and timings.
pub fn scenario_frames(
    spec: &crate::world::ScenarioSpec,
    base: &std::path::Path,
    options: &FramesOptions<'_>,
    mut on_frame: impl FnMut(&World, CameraFrame) -> Result<(), SimError>,
) -> Result<(FramesRun, FrameMaker), SimError> {
    let FramesOptions {
        camera,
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
    let camera = WorldCamera::named(&world, camera, camera_spec)?;
    let mut maker = FrameMaker::new(&model, &camera.spec)?;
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
        let shot = maker.render(&world, &camera, spec.seed.wrapping_add(k as u64))?;
        on_frame(&world, shot)?;
        run.frames += 1;
    }
    run.sim_time_s = world.time;
    Ok((run, maker))
}
