//! The sea of a world: still water or the spectral ocean, with its wind.

use aeolus_hull::Wind;
use aeolus_ocean::{FlatWater, Ocean, OceanError, SurfacePoint, SurfaceSample, WaterSurface};

use super::spec::SeaSpec;

/// Still water or the spectral ocean, advanced with simulation time.
#[derive(Debug)]
pub enum Sea {
    /// Still water.
    Calm(FlatWater),
    /// The spectral ocean (boxed: it carries its FFT scratch).
    Waves(Box<Ocean>),
}

impl Sea {
    /// The sea of `spec` (the ocean's seed is the scenario's) and its wind.
    pub fn new(spec: &SeaSpec, seed: u64) -> Result<(Self, Wind), OceanError> {
        Ok(match spec {
            SeaSpec::Calm {
                wind_speed,
                wind_direction_deg,
            } => (
                Sea::Calm(FlatWater::default()),
                Wind {
                    speed: *wind_speed,
                    direction: wind_direction_deg.to_radians(),
                },
            ),
            SeaSpec::Waves(params) => {
                let params = aeolus_ocean::OceanParams {
                    seed,
                    ..params.clone()
                };
                let wind = Wind {
                    speed: params.wind_speed,
                    direction: params.wind_direction(),
                };
                let mut ocean = Ocean::new(&params)?;
                // Cascades are synthesised in parallel on the world's rayon pool; the result is
                // bit-identical whatever the thread count (tested in aeolus-ocean).
                if let aeolus_ocean::Engine::Cpu(cpu) = &mut ocean.engine {
                    cpu.parallel = true;
                }
                (Sea::Waves(Box::new(ocean)), wind)
            }
        })
    }

    /// Advances the sea to time `t`, s: a new synthesis every
    /// [`aeolus_ocean::OceanParams::update_interval`], extrapolated in between.
    pub fn update(&mut self, t: f64) {
        if let Sea::Waves(ocean) = self {
            ocean.advance(t);
        }
    }
}

impl WaterSurface for Sea {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        match self {
            Sea::Calm(w) => w.sample(x, y),
            Sea::Waves(o) => o.sample(x, y),
        }
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        match self {
            Sea::Calm(w) => w.elevation(x, y),
            Sea::Waves(o) => o.elevation(x, y),
        }
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        match self {
            Sea::Calm(w) => w.samples(points, out),
            Sea::Waves(o) => o.samples(points, out),
        }
    }

    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        match self {
            Sea::Calm(w) => w.surface_points(points, out),
            Sea::Waves(o) => o.surface_points(points, out),
        }
    }
}
