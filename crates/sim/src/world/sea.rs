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

    /// Back to t = 0 as [`Sea::new`] makes it, keeping the spectrum and the engine's
    /// scratch; returns false (and does nothing) where that cannot be done in place: a GPU
    /// engine, which may have an update in flight.
    pub fn restart(&mut self) -> bool {
        match self {
            Sea::Calm(_) => true,
            Sea::Waves(ocean) if !ocean.engine.is_gpu() => {
                ocean.synthesize(0.0);
                true
            }
            Sea::Waves(_) => false,
        }
    }

    /// The GPU error that moved the ocean's synthesis onto the CPU mid-run, if one did.
    pub fn gpu_fallback(&self) -> Option<&OceanError> {
        match self {
            Sea::Waves(ocean) => ocean.fallback.as_ref(),
            Sea::Calm(_) => None,
        }
    }

    /// Advances the sea to time `t`, s: a new synthesis every
    /// [`aeolus_ocean::OceanParams::update_interval`], extrapolated in between.
    pub fn step_to(&mut self, t: f64) {
        if let Sea::Waves(ocean) = self {
            ocean.step_to(t);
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

    fn ceiling(&self) -> f64 {
        match self {
            Sea::Calm(w) => w.ceiling(),
            Sea::Waves(o) => o.ceiling(),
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
