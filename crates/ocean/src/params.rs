//! The ocean's model: every parameter of the sea state, in SI units, in one serde struct.

use serde::{Deserialize, Serialize};

use crate::OceanError;

/// The non-directional wave spectrum S(ω) of section 2.I of the paper.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum SpectrumKind {
    /// Pierson-Moskowitz, eq. (6): a fully developed sea, independent of fetch and depth.
    #[serde(rename = "pm")]
    PiersonMoskowitz,
    /// JONSWAP, eq. (7): a fetch-limited, developing sea in deep water.
    Jonswap,
    /// TMA, eq. (8)-(9): JONSWAP attenuated by the Kitaigorodskii depth function.
    #[default]
    Tma,
}

impl SpectrumKind {
    /// The short name used in configuration files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::PiersonMoskowitz => "pm",
            Self::Jonswap => "jonswap",
            Self::Tma => "tma",
        }
    }
}

/// Where the ocean is synthesised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// rustfft on the CPU. Default.
    #[default]
    Cpu,
    /// wgpu compute on any adapter wgpu offers, a software one included (the `gpu`
    /// feature); an error naming what was tried where there is none.
    Gpu,
    /// The GPU when wgpu offers a real (non-CPU) adapter and the `gpu` feature is built,
    /// else the CPU.
    Auto,
}

/// Everything that defines a sea: spectrum, wind, fetch, depth, resolution and seed.
///
/// All quantities are SI. The world frame is the project's: x east, y north, z up
/// (see the crate documentation). Every field has a default, so a TOML table only
/// needs the fields that differ; unknown keys are rejected.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OceanParams {
    /// Non-directional spectrum. Default `tma`.
    pub spectrum: SpectrumKind,
    /// Wind speed 10 m above the sea, U10, m/s. Default 6.0; allowed (0, 60].
    pub wind_speed: f64,
    /// Direction the wind blows toward (and the dominant waves travel toward),
    /// degrees counterclockwise from +x (east); θ_p of eq. (10). Default 0.0; any finite value.
    pub wind_direction_deg: f64,
    /// Fetch F, m: the distance over which the wind has blown (JONSWAP and TMA).
    /// Default 5000.0 (Table 1); allowed (0, 1e7].
    pub fetch: f64,
    /// Uniform sea depth D, m: dispersion, eq. (2), and TMA attenuation, eq. (8).
    /// Default 150.0 (Table 1); allowed (0, 1e5].
    pub depth: f64,
    /// Swell (wave alignment) factor ξ of eq. (13), dimensionless. Default 0.0; allowed [0, 1].
    pub swell: f64,
    /// Choppiness λ: scale of the horizontal displacement x + λ·D(x). 0 gives a height field,
    /// 1 the linear-theory (trochoidal) particle orbit. Default 1.0; allowed [0, 2].
    pub choppiness: f64,
    /// Grid points per side of every cascade, N. Default 256; a power of two in [16, 2048].
    pub grid: usize,
    /// Side length L of each cascade's periodic patch, m, strictly decreasing. Each cascade
    /// holds the wave numbers between the previous cascade's cut-off and its own
    /// (half its Nyquist wave number, π·N/(2L)). Default [500, 85, 16].
    pub cascade_sizes: Vec<f64>,
    /// Seed of the Gaussian amplitudes, eq. (16). Same seed, same sea, bit for bit. Default 0.
    pub seed: u64,
    /// Also synthesise the surface particle velocity (two more FFTs per cascade), which the
    /// hull forces need for the relative water velocity. Default true.
    pub particle_velocity: bool,
    /// Also synthesise the stretch ∂(λD_x)/∂x, ∂(λD_y)/∂y on the grid (the
    /// [`crate::FieldPair::Stretch`] buffers, one more FFT per cascade), for
    /// [`crate::CascadeField::jacobian`]. The surface queries never need it: they take the
    /// displacement's gradient from its bilinear interpolation. Default false.
    pub stretch: bool,
    /// Gravitational acceleration g, m/s². Default 9.81; allowed [1, 30].
    pub gravity: f64,
    /// Sea water density ρ_sea, kg/m³. Default 1025.0 (Table 1); allowed [900, 1100].
    pub water_density: f64,
    /// Surface tension σ of eq. (2), N/m. Default 0.074; allowed [0, 1].
    pub surface_tension: f64,
    /// Simulation time between two spectral syntheses when a simulator advances the ocean
    /// with [`crate::Ocean::step_to`], s. The sea is synthesised at the multiples of the
    /// interval, each synthesis serving the half interval either side of it, and queries
    /// extrapolate the surface to the query time with the particle velocity (see
    /// [`crate::OceanField::ahead`]): an elevation error of about ½·(ωτ)²·a for a wave of
    /// amplitude a and frequency ω, |τ| ≤ half the interval the time from the synthesis
    /// (under 0.4 % of the amplitude at the peak of the default sea with 0.1 s), while the
    /// velocity is held. 0 synthesises at every step. Default 0.1; allowed [0, 1].
    pub update_interval: f64,
    /// Where the fields are synthesised. Default `cpu`; `gpu` and `auto` need the `gpu`
    /// feature of aeolus-ocean.
    pub backend: Backend,
}

impl Default for OceanParams {
    fn default() -> Self {
        Self {
            spectrum: SpectrumKind::Tma,
            wind_speed: 6.0,
            wind_direction_deg: 0.0,
            fetch: 5000.0,
            depth: 150.0,
            swell: 0.0,
            choppiness: 1.0,
            grid: 256,
            cascade_sizes: vec![500.0, 85.0, 16.0],
            seed: 0,
            particle_velocity: true,
            stretch: false,
            gravity: 9.81,
            water_density: 1025.0,
            surface_tension: 0.074,
            update_interval: 0.1,
            backend: Backend::Cpu,
        }
    }
}

/// The update interval of [`OceanParams::compact`], s: syntheses 0.2 s apart, each serving
/// 0.1 s either side of it, so that a query extrapolates its fields at most 0.1 s (an
/// elevation error of ½·(ω·0.1 s)²·a, 1.5 % of the amplitude at the default sea's peak).
pub const COMPACT_UPDATE_INTERVAL: f64 = 0.2;

/// `value` must be finite and inside `[lo, hi]` (or `(lo, hi]` when `open_lo`).
fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    open_lo: bool,
    unit: &str,
) -> Result<(), OceanError> {
    let below = if open_lo { value <= lo } else { value < lo };
    if !value.is_finite() || below || value > hi {
        let open = if open_lo { "(" } else { "[" };
        return Err(OceanError::invalid(
            field,
            value,
            format!("a finite value in {open}{lo}, {hi}] {unit}"),
        ));
    }
    Ok(())
}

impl OceanParams {
    /// Checks every field; the error names the field and its allowed range.
    pub fn validate(&self) -> Result<(), OceanError> {
        check_range("wind_speed", self.wind_speed, 0.0, 60.0, true, "m/s")?;
        if !self.wind_direction_deg.is_finite() {
            return Err(OceanError::invalid(
                "wind_direction_deg",
                self.wind_direction_deg,
                "a finite angle in degrees",
            ));
        }
        check_range("fetch", self.fetch, 0.0, 1e7, true, "m")?;
        check_range("depth", self.depth, 0.0, 1e5, true, "m")?;
        check_range("swell", self.swell, 0.0, 1.0, false, "")?;
        check_range("choppiness", self.choppiness, 0.0, 2.0, false, "")?;
        check_range("gravity", self.gravity, 1.0, 30.0, false, "m/s²")?;
        check_range(
            "water_density",
            self.water_density,
            900.0,
            1100.0,
            false,
            "kg/m³",
        )?;
        check_range(
            "surface_tension",
            self.surface_tension,
            0.0,
            1.0,
            false,
            "N/m",
        )?;
        check_range(
            "update_interval",
            self.update_interval,
            0.0,
            1.0,
            false,
            "s",
        )?;
        if !self.grid.is_power_of_two() || !(16..=2048).contains(&self.grid) {
            return Err(OceanError::invalid(
                "grid",
                self.grid,
                "a power of two in [16, 2048]",
            ));
        }
        if self.cascade_sizes.is_empty() || self.cascade_sizes.len() > 8 {
            return Err(OceanError::invalid(
                "cascade_sizes",
                format!("{:?}", self.cascade_sizes),
                "between 1 and 8 patch sizes",
            ));
        }
        for (i, &size) in self.cascade_sizes.iter().enumerate() {
            let field = format!("cascade_sizes[{i}]");
            check_range(&field, size, 0.0, 1e5, true, "m")?;
            if i == 0 {
                continue;
            }
            let coarser = self.cascade_sizes[i - 1];
            // The finer cascade must start its band at least four of its own wave-number
            // steps above zero, or the band boundary is resolved by too few modes.
            let min = 16.0 * coarser / self.grid as f64;
            if size >= coarser || size < min {
                return Err(OceanError::invalid(
                    field,
                    size,
                    format!(
                        "a patch size in [{min}, {coarser}) m: smaller than the previous \
                         cascade and at least 16·L_prev/N"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The same sea on a grid sized for one small vessel: N = 64 with three cascades of
    /// 300, 75 and 18.75 m (each the smallest the band rule allows below the last), in
    /// place of 256² over 500, 85 and 16 m, at about a sixteenth of the synthesis. The band
    /// edges keep their sampling (four grid points per wavelength at each cascade's
    /// cut-off); the waves run from 1.17 m (k < 5.36 rad/m, a seventh of the motorboat's
    /// 8 m, whose 0.4 m triangles resolve 0.8 m) to 300 m. What is coarser is the
    /// wave-number step: 16 radial samples per band instead of 64.
    ///
    /// The waves it leaves out, shorter than 1.17 m, hold 3.5 % of the variance of the
    /// default sea (U10 = 6 m/s, F = 5 km), 6 % of a light breeze's at that fetch (U10 =
    /// 4 m/s, whose peak is a 4.5 m wave) and under 1.5 % from U10 = 12 m/s; over the band
    /// it holds, its discrete variance is within 2 % of the continuous spectrum's from
    /// U10 = 4 to 20 m/s at fetches of 5 and 50 km. A fourth cascade of 4.69 m, down to
    /// 0.29 m waves, moved a vessel's RMS heave, pitch and roll by under 2 % and cost a
    /// fifth of the single env's time in waves (measured: 1,720 against 2,100 decisions
    /// per second). The error is measured in `crates/sim/tests/compact_sea.rs`: that
    /// variance, and a vessel's heave, roll and pitch against the default sea.
    ///
    /// It is also synthesised half as often ([`COMPACT_UPDATE_INTERVAL`]), which keeps
    /// the queries as close to their fields as they were when a synthesis served the
    /// interval after it (at most 0.1 s).
    pub fn compact(self) -> Self {
        Self {
            grid: 64,
            cascade_sizes: vec![300.0, 75.0, 18.75],
            update_interval: COMPACT_UPDATE_INTERVAL,
            ..self
        }
    }

    /// θ_p of eq. (10): the wind direction in radians from +x.
    pub fn wind_direction(&self) -> f64 {
        self.wind_direction_deg.to_radians()
    }
}
