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
    /// The simulation time queries answer for, s: `field.time`, or later when
    /// [`Ocean::advance`] holds the fields between syntheses.
    pub now: f64,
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
            now: 0.0,
        }
    }

    /// Synthesises the sea at simulation time `t`, s.
    pub fn update(&mut self, t: f64) {
        self.engine.synthesize(&self.spectrum, t, &mut self.field);
        self.now = t;
    }

    /// Moves the ocean to simulation time `t`, s, as a simulator steps it: synthesises when
    /// [`OceanParams::update_interval`] has passed since the last synthesis (or `t` is
    /// earlier than it), and otherwise lets the queries extrapolate the last fields to `t`
    /// (see [`OceanField::ahead`]). Returns whether it synthesised.
    pub fn advance(&mut self, t: f64) -> bool {
        let since = t - self.field.time;
        // Steps accumulate Δt in floating point: a whisker below the interval counts.
        let due = since < 0.0 || since >= self.spectrum.params.update_interval - 1e-9;
        if due {
            self.update(t);
        } else {
            self.now = t;
        }
        due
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
        self.field.ahead(self.now - self.field.time).sample(x, y)
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        self.field.ahead(self.now - self.field.time).elevation(x, y)
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        self.field
            .ahead(self.now - self.field.time)
            .samples(points, out);
    }
}
