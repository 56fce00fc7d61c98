//! A ready-to-use ocean: spectrum, engine and field bundled, with `pub` access to each.

use crate::{
    Backend, CpuSynthesis, OceanError, OceanField, OceanParams, OceanSpectrum, SurfacePoint,
    SurfaceSample, WaterSurface,
};

/// The synthesis engine of an [`Ocean`]: rustfft on the CPU, or wgpu compute.
#[derive(Debug)]
#[non_exhaustive]
pub enum Engine {
    /// [`CpuSynthesis`].
    Cpu(CpuSynthesis),
    /// [`crate::gpu::GpuSynthesis`] (boxed: it holds the device).
    #[cfg(feature = "gpu")]
    Gpu(Box<crate::gpu::GpuSynthesis>),
}

impl Engine {
    /// The engine `backend` asks for; an error names what was tried when the GPU is asked
    /// for and none can be had.
    pub fn new(spectrum: &OceanSpectrum, backend: Backend) -> Result<Self, OceanError> {
        match backend {
            Backend::Cpu => Ok(Self::Cpu(CpuSynthesis::new(spectrum))),
            #[cfg(feature = "gpu")]
            Backend::Gpu => Ok(Self::Gpu(Box::new(crate::gpu::GpuSynthesis::new(
                spectrum,
                crate::gpu::AdapterChoice::Any,
            )?))),
            #[cfg(feature = "gpu")]
            Backend::Auto => Ok(
                match crate::gpu::GpuSynthesis::new(
                    spectrum,
                    crate::gpu::AdapterChoice::HardwareOnly,
                ) {
                    Ok(g) => Self::Gpu(Box::new(g)),
                    Err(_) => Self::Cpu(CpuSynthesis::new(spectrum)),
                },
            ),
            #[cfg(not(feature = "gpu"))]
            Backend::Gpu => Err(OceanError::NoAdapter {
                tried: "nothing: aeolus-ocean was built without its `gpu` feature".into(),
            }),
            #[cfg(not(feature = "gpu"))]
            Backend::Auto => Ok(Self::Cpu(CpuSynthesis::new(spectrum))),
        }
    }

    /// Writes the fields of `spectrum` at `t` into `field`. A GPU that fails mid-run hands
    /// over to a CPU engine rather than stopping the simulation; its error is returned so
    /// that the caller can say so (the library never prints).
    pub fn synthesize(
        &mut self,
        spectrum: &OceanSpectrum,
        t: f64,
        field: &mut OceanField,
    ) -> Option<OceanError> {
        match self {
            Self::Cpu(c) => {
                c.synthesize(spectrum, t, field);
                None
            }
            #[cfg(feature = "gpu")]
            Self::Gpu(g) => {
                let failed = g.synthesize(t, field).err()?;
                let mut cpu = CpuSynthesis::new(spectrum);
                cpu.synthesize(spectrum, t, field);
                *self = Self::Cpu(cpu);
                Some(failed)
            }
        }
    }

    /// Whether this is the GPU engine.
    pub fn is_gpu(&self) -> bool {
        !matches!(self, Self::Cpu(_))
    }
}

/// The spectral ocean on the CPU: [`OceanSpectrum`] (model), [`CpuSynthesis`] (scratch) and
/// [`OceanField`] (data at the last update), all public, hiding nothing.
#[derive(Debug)]
pub struct Ocean {
    /// The time-invariant sea.
    pub spectrum: OceanSpectrum,
    /// The FFT engine.
    pub engine: Engine,
    /// The fields at `field.time`.
    pub field: OceanField,
    /// The simulation time queries answer for, s: `field.time`, or later when
    /// [`Ocean::step_to`] holds the fields between syntheses.
    pub now: f64,
    /// The GPU error that moved the synthesis onto the CPU mid-run, if one did (see
    /// [`Engine::synthesize`]).
    pub fallback: Option<OceanError>,
}

impl Ocean {
    /// Builds the sea of `params` on the backend it names and synthesises it at t = 0.
    pub fn new(params: &OceanParams) -> Result<Self, OceanError> {
        let spectrum = OceanSpectrum::new(params)?;
        let engine = Engine::new(&spectrum, params.backend)?;
        Ok(Self::with_engine(spectrum, engine))
    }

    /// Wraps an existing spectrum (for example [`OceanSpectrum::from_modes`]), at t = 0, on
    /// the CPU.
    pub fn from_spectrum(spectrum: OceanSpectrum) -> Self {
        let engine = Engine::Cpu(CpuSynthesis::new(&spectrum));
        Self::with_engine(spectrum, engine)
    }

    /// Wraps a spectrum and an engine, synthesised at t = 0.
    pub fn with_engine(spectrum: OceanSpectrum, mut engine: Engine) -> Self {
        let mut field = CpuSynthesis::new_field(&spectrum);
        let fallback = engine.synthesize(&spectrum, 0.0, &mut field);
        Self {
            spectrum,
            engine,
            field,
            now: 0.0,
            fallback,
        }
    }

    /// Synthesises the sea at simulation time `t`, s, now, whatever the update interval.
    pub fn synthesize(&mut self, t: f64) {
        if let Some(e) = self.engine.synthesize(&self.spectrum, t, &mut self.field) {
            self.fallback = Some(e);
        }
        self.now = t;
    }

    /// Moves the ocean to simulation time `t`, s, as a simulator steps it. The sea is
    /// synthesised at the multiples of [`OceanParams::update_interval`], and each synthesis
    /// serves the half interval either side of its time: `t` is answered from the
    /// synthesis nearest to it (made now if the last one was another), extrapolated
    /// backward or forward to `t` (see [`OceanField::ahead`]). Centred so, no query
    /// reaches more than half an interval from its fields: the extrapolation's error,
    /// second order in the lead, is a quarter of what fields made at an interval's start
    /// would err at its end. The fields at a time depend on that time alone, not on the
    /// steps that led there (a rewound world replays its sea exactly). An interval of 0
    /// synthesises at every new `t`. Returns whether it synthesised.
    pub fn step_to(&mut self, t: f64) -> bool {
        let interval = self.spectrum.params.update_interval;
        // Which multiple of the interval serves t; steps accumulate Δt in floating point, so
        // a whisker below a midpoint counts. Times are always k·interval, computed so.
        let k = (t / interval + 0.5 + 1e-9).floor();
        let at = if interval > 0.0 { k * interval } else { t };
        let due = at != self.field.time;
        if due {
            self.synthesize(at);
            // On the GPU the next update is launched now and read back when it is due, an
            // interval of physics later: the step never waits on a GPU it just started.
            #[cfg(feature = "gpu")]
            if let Engine::Gpu(g) = &mut self.engine {
                if interval > 0.0 {
                    // A failed launch is redone synchronously at the next update.
                    let _ = g.launch((k + 1.0) * interval);
                }
            }
        }
        self.now = t;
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

    fn ceiling(&self) -> f64 {
        self.field.ahead(self.now - self.field.time).ceiling()
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        self.field
            .ahead(self.now - self.field.time)
            .samples(points, out);
    }

    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        self.field
            .ahead(self.now - self.field.time)
            .surface_points(points, out);
    }
}
