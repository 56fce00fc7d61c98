//! Synthetic detection images (feature `render`): the shots of the paper's curriculum
//! ([`aeolus_render::paper_curriculum`], its Fig. 5) rendered — a built-in vessel floating
//! on the spectral sea of the shot's Beaufort number, seen from the shot's azimuth,
//! inclination and distance, in its light and weather — with the vessel's label.

use std::collections::BTreeMap;

use aeolus_hull::hydrostatics::equilibrium_draft;
use aeolus_hull::library::builtin_vessels;
use aeolus_hull::{HullForceParams, Vessel};
use aeolus_ocean::{Ocean, OceanParams, WaterSurface};
use aeolus_render::{
    Atmosphere, Frame, HULL_PAINTS, Label, Mesh, Rasteriser, SEA_COLOUR, Scene, Sea, Shot,
    WaterGrid, labels,
};
use aeolus_sensors::{CameraPose, CameraSpec};
use glam::{DQuat, DVec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::SimError;
use crate::navigation_lights::HullExtent;

/// Fetch of the curriculum's seas, m: the paper's 5 km.
pub const DATASET_FETCH: f64 = 5_000.0;

/// Lowest camera above the still water, m (a view at 5° of a small vessel 5 lengths off
/// would put the camera under the crests).
pub const MIN_CAMERA_HEIGHT: f64 = 1.5;

/// A built-in vessel as the dataset shows it: its hull floating at its draft.
struct Model {
    vessel: Vessel,
    draft: f64,
    extent: HullExtent,
}

/// The images of a curriculum: its vessels, its seas (one per wind speed, synthesised at
/// each shot's time) and a rasteriser.
pub struct DatasetMaker {
    rasteriser: Rasteriser,
    models: BTreeMap<String, Model>,
    seas: BTreeMap<u64, Ocean>,
}

impl std::fmt::Debug for DatasetMaker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DatasetMaker")
            .field("rasteriser", &self.rasteriser)
            .field("vessels", &self.models.keys().collect::<Vec<_>>())
            .finish_non_exhaustive()
    }
}

/// The names of the built-in vessels, the curriculum's models.
pub fn builtin_names() -> Vec<String> {
    builtin_vessels().into_iter().map(|b| b.spec.name).collect()
}

impl DatasetMaker {
    /// A maker of `spec`'s images of the built-in `vessels`.
    pub fn new(vessels: &[String], spec: &CameraSpec) -> Result<Self, SimError> {
        let mut models = BTreeMap::new();
        for name in vessels {
            let key = format!("vessels: {name}");
            let builtin = builtin_vessels()
                .into_iter()
                .find(|b| b.spec.name == *name)
                .ok_or_else(|| {
                    SimError::invalid(
                        "vessels",
                        format!(
                            "`{name}` is not a built-in vessel: allowed {:?}",
                            builtin_names()
                        ),
                    )
                })?;
            let hull = |source| SimError::Hull {
                key: key.clone(),
                source,
            };
            let mesh = builtin.shape.mesh(builtin.resolution).map_err(hull)?;
            let vessel = Vessel::from_spec(builtin.spec, mesh).map_err(hull)?;
            let draft =
                equilibrium_draft(&vessel.mesh, vessel.spec.mass, &HullForceParams::default())
                    .map_err(hull)?;
            let model = Model {
                extent: HullExtent::of(&vessel.mesh),
                draft,
                vessel,
            };
            models.insert(name.clone(), model);
        }
        Ok(Self {
            rasteriser: Rasteriser::new(spec)?,
            models,
            seas: BTreeMap::new(),
        })
    }

    /// The adapter the images are drawn on.
    pub fn adapter(&self) -> &str {
        self.rasteriser.adapter()
    }

    /// Where the time of the images rendered so far went.
    pub fn timings(&self) -> aeolus_render::RenderTimings {
        self.rasteriser.timings()
    }

    /// The image of `shot` and the label of its vessel (none when the vessel is hidden:
    /// behind a crest, or beyond the fog's visibility).
    pub fn render(&mut self, shot: &Shot) -> Result<(Frame, Vec<Label>), SimError> {
        let model = self.models.get(&shot.vessel).ok_or_else(|| {
            SimError::invalid(
                "shot.vessel",
                format!("`{}`: not among this maker's vessels", shot.vessel),
            )
        })?;
        let ocean = match self.seas.entry(shot.wind_speed.to_bits()) {
            std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::btree_map::Entry::Vacant(e) => {
                let params = OceanParams {
                    wind_speed: shot.wind_speed,
                    fetch: DATASET_FETCH,
                    seed: 0,
                    ..OceanParams::default()
                };
                e.insert(Ocean::new(&params).map_err(|source| SimError::Sea {
                    key: "sea".into(),
                    source,
                })?)
            }
        };
        ocean.synthesize(shot.sea_time);
        // The vessel at the origin, heaved to the sea there and tilted with its surface.
        let at = ocean.sample(0.0, 0.0);
        let tilt = DQuat::from_rotation_arc(DVec3::Z, DVec3::from(at.normal));
        let rotation = tilt * DQuat::from_rotation_z(shot.heading);
        let origin = DVec3::new(0.0, 0.0, at.elevation - model.draft);
        let vertices: Vec<DVec3> = model
            .vessel
            .mesh
            .vertices
            .iter()
            .map(|&v| origin + rotation * v)
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(shot.seed);
        let meshes = [Mesh {
            vertices: &vertices,
            triangles: &model.vessel.mesh.triangles,
            colour: HULL_PAINTS[rng.random_range(0..HULL_PAINTS.len())],
            id: 1,
        }];
        let atmosphere = Atmosphere::from_weather(&shot.condition.weather());
        let lamps = if atmosphere.is_night() {
            model.extent.navigation_lights(origin, rotation, 1)
        } else {
            Vec::new()
        };
        // The camera: the shot's distance from the vessel's centre, at its azimuth from the
        // bow and its inclination, looking at the vessel.
        let e = &model.extent;
        let centre = origin + rotation * DVec3::new(0.5 * (e.x[0] + e.x[1]), 0.0, model.draft);
        let range = shot.distance_lengths * e.length();
        let (incl, azimuth) = (
            shot.inclination_deg.to_radians(),
            shot.heading + shot.azimuth_deg.to_radians(),
        );
        let across = range * incl.cos();
        let height = (range * incl.sin()).max(MIN_CAMERA_HEIGHT);
        let pose = CameraPose {
            position: DVec3::new(
                centre.x + across * azimuth.cos(),
                centre.y + across * azimuth.sin(),
                height,
            ),
            heading: azimuth + std::f64::consts::PI,
            // Tilted down onto the vessel's centre.
            tilt: ((height - centre.z) / across).atan(),
        };
        let scene = Scene {
            meshes: &meshes,
            lamps: &lamps,
            sea: Some(Sea {
                surface: &*ocean,
                level: 0.0,
                colour: SEA_COLOUR,
                grid: WaterGrid::default(),
            }),
            atmosphere,
            seed: shot.seed,
        };
        let frame = self.rasteriser.render(&pose, &scene)?;
        let found = labels(self.rasteriser.spec(), &pose, &scene, &frame);
        Ok((frame, found))
    }
}
