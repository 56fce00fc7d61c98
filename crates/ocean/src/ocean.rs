//! A ready-to-use ocean: spectrum, engine and field bundled, with `pub` access to each.

use crate::{
    CpuSynthesis, OceanError, OceanField, OceanParams, OceanSpectrum, SurfaceSample, WaterSurface,
};

/// The spectral ocean on the CPU: [`OceanSpectrum`] (model), [`CpuSynthesis`] (scratch) and
/// [`OceanField`] (data at the last update), all public, hiding nothing.
#[derive(Debug)]
pub struct Ocean {
    /// The time-invariant sea.
    pub spectrum: OceanSpectrum,
    /// The FFT engine.
    pub engine: CpuSynthesis,
    /// The fields at `field.time`.
    pub field: OceanField,
}

impl Ocean {
    /// Builds the sea of `params` and synthesises it at t = 0.
    pub fn new(params: &OceanParams) -> Result<Self, OceanError> {
        Ok(Self::from_spectrum(OceanSpectrum::new(params)?))
    }

    /// Wraps an existing spectrum (for example [`OceanSpectrum::from_modes`]), at t = 0.
    pub fn from_spectrum(spectrum: OceanSpectrum) -> Self {
        let mut engine = CpuSynthesis::new(&spectrum);
        let mut field = CpuSynthesis::new_field(&spectrum);
        engine.synthesize(&spectrum, 0.0, &mut field);
        Self {
            spectrum,
            engine,
            field,
        }
    }

    /// Synthesises the sea at simulation time `t`, s.
    pub fn update(&mut self, t: f64) {
        self.engine.synthesize(&self.spectrum, t, &mut self.field);
    }

    /// The parameters of the sea.
    pub fn params(&self) -> &OceanParams {
        &self.spectrum.params
    }

    /// Simulation time of the current fields, s.
    pub fn time(&self) -> f64 {
        self.field.time
    }
}

impl WaterSurface for Ocean {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.field.sample(x, y)
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        self.field.elevation(x, y)
    }
}
