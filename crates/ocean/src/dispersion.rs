//! The dispersion relation ω(k) of gravity-capillary waves on finite depth, eq. (2).

/// Eq. (2): ω = √((g·k + σ/ρ·k³)·tanh(k·D)), and its derivative dω/dk for eq. (14)-(15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dispersion {
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// Sea depth D, m.
    pub depth: f64,
    /// Surface tension over density σ/ρ_sea, m³/s².
    pub tension_over_density: f64,
}

impl Dispersion {
    /// The relation for the given gravity (m/s²), depth (m), surface tension (N/m) and
    /// density (kg/m³).
    pub fn new(gravity: f64, depth: f64, surface_tension: f64, water_density: f64) -> Self {
        Self {
            gravity,
            depth,
            tension_over_density: surface_tension / water_density,
        }
    }

    /// Angular frequency ω, rad/s, of a wave of wave number `k` (rad/m), eq. (2).
    pub fn omega(&self, k: f64) -> f64 {
        let restoring = self.gravity * k + self.tension_over_density * k * k * k;
        (restoring * (k * self.depth).tanh()).sqrt()
    }

    /// Group velocity dω/dk, m/s, by the chain rule on eq. (2).
    ///
    /// With F(k) = (g·k + σ/ρ·k³)·tanh(kD), ω = √F and dω/dk = F'/(2ω), where
    /// F' = (g + 3σ/ρ·k²)·tanh(kD) + (g·k + σ/ρ·k³)·D·sech²(kD).
    pub fn d_omega_dk(&self, k: f64) -> f64 {
        if k <= 0.0 {
            // Shallow-water limit at k → 0: ω ≈ k·√(gD).
            return (self.gravity * self.depth).sqrt();
        }
        let kd = k * self.depth;
        let tanh = kd.tanh();
        // sech² written with e^{-2kD} so that it neither overflows nor loses precision.
        let e = (-2.0 * kd).exp();
        let sech2 = 4.0 * e / ((1.0 + e) * (1.0 + e));
        let restoring = self.gravity * k + self.tension_over_density * k * k * k;
        let d_restoring = self.gravity + 3.0 * self.tension_over_density * k * k;
        let derivative = d_restoring * tanh + restoring * self.depth * sech2;
        derivative / (2.0 * self.omega(k))
    }
}
