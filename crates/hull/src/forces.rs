//! Per-triangle hull forces, equations (33)-(40): buoyancy, pressure drag, friction with the
//! wind-driven current, and aerodynamic drag, summed into one wrench about the centre of
//! gravity.

use aeolus_ocean::{SurfacePoint, WaterSurface};
use glam::{DQuat, DVec3};
use serde::{Deserialize, Serialize};

use crate::clip::{DepthTriangle, clip};
use crate::coefficients::{DragCurve, ittc_1957};
use crate::{HullError, HullMesh, Wrench};

/// Position, orientation and velocity of a vessel, world frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyState {
    /// Position of the body-frame origin, m.
    pub position: DVec3,
    /// Orientation (body → world).
    pub orientation: DQuat,
    /// Velocity of the centre of gravity U, m/s.
    pub linear_velocity: DVec3,
    /// Angular velocity Ω, rad/s.
    pub angular_velocity: DVec3,
}

/// The wind: speed U10 and the direction it blows toward.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Wind {
    /// U10, m/s.
    pub speed: f64,
    /// Direction the wind blows toward, rad counterclockwise from +x (east).
    pub direction: f64,
}

impl Wind {
    /// Unit vector W̃ of the paper (horizontal).
    pub fn unit(&self) -> DVec3 {
        DVec3::new(self.direction.cos(), self.direction.sin(), 0.0)
    }
}

/// Which hydrostatic force eq. (34) stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HydrostaticForm {
    /// Eq. (34) as printed: F_B = ρ·A·C_h·g·(n·ẑ)·ẑ, the vertical part only. Exact for force
    /// and moment in still water; drops the horizontal Froude-Krylov force of waves. Default.
    #[default]
    Vertical,
    /// The whole pressure force −p·A·n with p = −ρ·g·C_h: also the horizontal wave forces.
    FullPressure,
}

/// Which friction force eq. (37) stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionForm {
    /// Skin friction on the tangential relative velocity, F = −½·ρ·C_F·A·|V_t|·V_t, with
    /// the water moving at the wave particle velocity plus the wind-driven current
    /// w_C·U10·W̃. Default: eq. (37) as printed is dimensionally a mass flow (kg/s), and its
    /// factor (1 − n·V̂)(n·V̂) vanishes for flow along the surface, where friction is largest.
    #[default]
    Tangential,
    /// Eq. (37) as printed: ρ·A·s_F·(W̃·w_C·U10 − V), s_F = (1 − n·V̂)(n·V̂)·C_F(Re).
    Paper,
}

/// Which aerodynamic force eq. (40) stands for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AeroForm {
    /// Pressure of the apparent wind (wind minus the point's velocity) on the emerged faces
    /// that face it, along the wind: F = ½·ρ_air·C_air·A·max(0, −n·V̂_a)·|V_a|²·V̂_a.
    /// Default: eq. (40) as printed, summed over a closed emerged surface, cancels to zero
    /// (its leeward faces pull upwind as hard as the windward ones push), and it ignores
    /// the vessel's own speed through the air.
    #[default]
    ApparentWind,
    /// Eq. (40) as printed: F_AD = −½·ρ_air·A·U10²·W̃·(n·W̃) on every emerged face.
    Paper,
}

/// The constants and model choices of the hull forces. Defaults from Table 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HullForceParams {
    /// Sea water density ρ_sea, kg/m³. Default 1025.
    pub water_density: f64,
    /// Air density ρ_air, kg/m³. Default 1.225.
    pub air_density: f64,
    /// Dynamic viscosity of sea water μ_sea (20 °C), N·s/m². Default 0.00109.
    pub water_viscosity: f64,
    /// Gravitational acceleration g, m/s². Default 9.81.
    pub gravity: f64,
    /// Form of the hydrostatic force. Default `vertical` (eq. 34 as printed).
    pub hydrostatics: HydrostaticForm,
    /// Pressure-drag coefficient curve C_D(Re) of eq. (35). Default Morrison's sphere curve.
    pub drag_curve: DragCurve,
    /// Exponent q ≥ 1 of eq. (35): drag ∝ |V|^q, implemented as
    /// F = −½·ρ·A·C_D·(n·V̂)·|V|^q·n (|V| in m/s). Default 2, the dimensionally sound
    /// quadratic drag. The paper uses q = 1 and no ½, a linear damping in which C_D carries
    /// units of m/s; q = 1 with `drag_scale` = 2 reproduces it.
    pub drag_exponent: f64,
    /// Multiplier on C_D. Default 2: eq. (35) as printed has no dynamic-pressure ½
    /// (F = −ρ·A·C_D·…), so 2 on the ½·ρ form keeps the paper's magnitude. It also makes up
    /// for Morrison's sphere curve, whose drag crisis puts C_D near 0.25 at a hull's
    /// Re ≈ 10⁸, where sharp-edged hull sections in cross-flow have C_D ≈ 1. With 2 the
    /// 300 HP motorboat reaches 24.0 m/s in calm water (the paper's U_max: 25 m/s) and turns
    /// a 20 m circle at full steering; with 1 it reaches 22.0 m/s and its turn is 63 m wide
    /// (`examples/speed_trial.rs`, `examples/turning_circle.rs`).
    pub drag_scale: f64,
    /// Fraction of eq. (35)'s pull kept on faces turned away from the flow (n·V̂ < 0).
    /// The paper keeps all of it (1). Behind a transom or a chine the flow separates (and at
    /// speed ventilates), so the pressure there stays near ambient: the measured C_D(Re)
    /// already holds the whole body's drag, and applying it again as suction on the lee
    /// faces double-counts it. With 1 the 300 HP motorboat tops out at 9.5 m/s in
    /// calm water; with 0 at 24.0 m/s, against the paper's U_max = 25 m/s. Default 0.
    pub suction_factor: f64,
    /// Form of the friction force. Default `tangential`.
    pub friction: FrictionForm,
    /// Wind-driven surface current factor w_C of eq. (37): the current is w_C·U10 along
    /// the wind. Default 0.03 (the surface drift is about 3 % of U10).
    pub current_factor: f64,
    /// Form of the aerodynamic force. Default `apparent_wind`.
    pub aero: AeroForm,
    /// Aerodynamic pressure coefficient of the emerged faces. Default 1 (eq. 40 has none).
    pub air_drag_coefficient: f64,
}

impl Default for HullForceParams {
    fn default() -> Self {
        Self {
            water_density: 1025.0,
            air_density: 1.225,
            water_viscosity: 0.00109,
            gravity: 9.81,
            hydrostatics: HydrostaticForm::Vertical,
            drag_curve: DragCurve::MorrisonSphere,
            drag_exponent: 2.0,
            drag_scale: 2.0,
            suction_factor: 0.0,
            friction: FrictionForm::Tangential,
            current_factor: 0.03,
            aero: AeroForm::ApparentWind,
            air_drag_coefficient: 1.0,
        }
    }
}

impl HullForceParams {
    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), HullError> {
        let checks: [(&str, f64, f64, f64); 10] = [
            ("suction_factor", self.suction_factor, 0.0, 1.0),
            ("water_density", self.water_density, 500.0, 2000.0),
            ("air_density", self.air_density, 0.0, 10.0),
            ("water_viscosity", self.water_viscosity, 1e-5, 1.0),
            ("gravity", self.gravity, 1.0, 30.0),
            ("drag_exponent", self.drag_exponent, 1.0, 3.0),
            ("drag_scale", self.drag_scale, 0.0, 100.0),
            ("current_factor", self.current_factor, 0.0, 1.0),
            ("air_drag_coefficient", self.air_drag_coefficient, 0.0, 10.0),
            (
                "drag_curve",
                match self.drag_curve {
                    DragCurve::Constant(c) => c,
                    DragCurve::MorrisonSphere => 1.0,
                },
                0.0,
                100.0,
            ),
        ];
        for (field, v, lo, hi) in checks {
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(HullError::invalid(
                    field,
                    v,
                    format!("a finite value in [{lo}, {hi}]"),
                ));
            }
        }
        Ok(())
    }
}

/// The wrench on a hull and its parts, all about the centre of gravity, world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HullWrench {
    /// Everything summed (eq. 39 over wet pieces plus eq. 40 over dry ones).
    pub total: Wrench,
    /// Hydrostatic part, eq. (34).
    pub buoyancy: Wrench,
    /// Pressure drag, eq. (35).
    pub pressure_drag: Wrench,
    /// Friction and current, eq. (37).
    pub friction: Wrench,
    /// Aerodynamic drag, eq. (40).
    pub aero: Wrench,
    /// Wetted area, m².
    pub wetted_area: f64,
    /// Displaced volume, m³ (from the vertical hydrostatic force: |F_z|/(ρ·g) in still water).
    pub displaced_volume: f64,
}

/// Scratch for the hull forces: world-frame vertices and their water samples. Holds no
/// state between calls; one per thread.
#[derive(Clone, Debug, Default)]
pub struct HullForces {
    world: Vec<DVec3>,
    /// The vertices that need a water sample: a corner of a triangle with a corner at or
    /// below the surface's ceiling.
    needed: Vec<bool>,
    /// Their indices and horizontal positions, in mesh order.
    queried: Vec<u32>,
    horizontal: Vec<[f64; 2]>,
    samples: Vec<SurfacePoint>,
    /// One sample per vertex: the water under it, or none (an elevation of −∞) where every
    /// triangle it belongs to lies above the ceiling.
    water: Vec<SurfacePoint>,
}

impl HullForces {
    /// Empty scratch (it grows to the largest mesh seen).
    pub fn new() -> Self {
        Self::default()
    }

    /// How many vertices the last [`HullForces::compute`] asked the water for (the others
    /// were certainly dry, above [`WaterSurface::ceiling`]).
    pub fn sampled_vertices(&self) -> usize {
        self.horizontal.len()
    }

    /// The hull's vertices in the world, and one water sample under each that a triangle
    /// can need (shared by its triangles).
    ///
    /// A triangle whose three corners lie above the surface's ceiling is certainly dry: its
    /// aerodynamic force needs no water, so its corners are not sampled unless a triangle
    /// that may be wet shares them (a clipped triangle needs every corner's depth and
    /// velocity). The deck and upper topsides of a vessel in a moderate sea are 40 to 50 %
    /// of its vertices, and the surface queries are most of the cost of the forces in waves.
    #[inline]
    fn sample_water(&mut self, mesh: &HullMesh, state: &BodyState, water: &impl WaterSurface) {
        self.world.clear();
        self.world.extend(
            mesh.vertices
                .iter()
                .map(|&v| state.position + state.orientation * v),
        );
        let ceiling = water.ceiling();
        self.horizontal.clear();
        self.queried.clear();
        if ceiling == f64::INFINITY {
            // No bound (still water, whose samples cost less than the sorting): every vertex.
            self.horizontal
                .extend(self.world.iter().map(|p| [p.x, p.y]));
            water.surface_points(&self.horizontal, &mut self.water);
            return;
        }
        self.needed.clear();
        self.needed.resize(self.world.len(), false);
        for tri in &mesh.triangles {
            let idx = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            if idx.iter().any(|&i| self.world[i].z <= ceiling) {
                for i in idx {
                    self.needed[i] = true;
                }
            }
        }
        for (i, p) in self.world.iter().enumerate() {
            if self.needed[i] {
                self.queried.push(i as u32);
                self.horizontal.push([p.x, p.y]);
            }
        }
        water.surface_points(&self.horizontal, &mut self.samples);
        self.water.clear();
        self.water.resize(
            self.world.len(),
            SurfacePoint {
                elevation: f64::NEG_INFINITY,
                velocity: [0.0; 3],
            },
        );
        for (&i, sample) in self.queried.iter().zip(&self.samples) {
            self.water[i as usize] = *sample;
        }
    }

    /// The wrench on `mesh` (body frame, centre of gravity `cog` in the body frame, axial
    /// length `length` for the Reynolds number, eq. 36) moving as `state` in `water` under
    /// `wind`.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &mut self,
        mesh: &HullMesh,
        cog: DVec3,
        length: f64,
        state: &BodyState,
        water: &impl WaterSurface,
        wind: &Wind,
        params: &HullForceParams,
    ) -> HullWrench {
        self.sample_water(mesh, state, water);
        let flow = Flow::new(&self.world, &self.water, cog, length, state, wind, params);
        let mut out = HullWrench::default();
        for tri in &mesh.triangles {
            // Plain indexing, not `array::map`: the closures of `map` were not inlined, and
            // their results went through the stack at a width that defeats store forwarding.
            let idx = [tri[0] as usize, tri[1] as usize, tri[2] as usize];
            let points = [self.world[idx[0]], self.world[idx[1]], self.world[idx[2]]];
            let depths = [
                points[0].z - self.water[idx[0]].elevation,
                points[1].z - self.water[idx[1]].elevation,
                points[2].z - self.water[idx[2]].elevation,
            ];
            let cross = (points[1] - points[0]).cross(points[2] - points[0]);
            let wet = [depths[0] <= 0.0, depths[1] <= 0.0, depths[2] <= 0.0];
            if !(wet[0] || wet[1] || wet[2]) {
                // Wholly above the water (the common case): the aerodynamic force needs only
                // the area vector A·n = (b − a) × (c − a)/2, no normalisation.
                let piece = DepthTriangle { points, depths };
                flow.dry(&mut out, &piece, cross * 0.5);
                continue;
            }
            let twice_area = cross.length();
            if twice_area == 0.0 {
                continue;
            }
            let n = cross * twice_area.recip();
            // Wholly under the water, the other common case, needs no clipping either: its
            // area and normal are the parent's, and the water velocity at the centroid is the
            // mean of the corners'.
            if wet[0] && wet[1] && wet[2] {
                let velocity = (DVec3::from_array(self.water[idx[0]].velocity)
                    + DVec3::from_array(self.water[idx[1]].velocity)
                    + DVec3::from_array(self.water[idx[2]].velocity))
                    * (1.0 / 3.0);
                let piece = DepthTriangle { points, depths };
                flow.wet(&mut out, &piece, 0.5 * twice_area, n, velocity);
            } else {
                let clipped = clip(&DepthTriangle { points, depths });
                for piece in clipped.wet() {
                    let velocity = interpolate_velocity(&self.water, idx, piece, &points);
                    flow.wet(&mut out, piece, piece.area(), n, velocity);
                }
                for piece in clipped.dry() {
                    flow.dry(&mut out, piece, n * piece.area());
                }
            }
        }
        out.displaced_volume = out.buoyancy.force.z / (params.water_density * params.gravity);
        out.total = out.buoyancy + out.pressure_drag + out.friction + out.aero;
        out
    }
}

/// What every piece of one hull shares in a step: the body's motion, the flow and the
/// coefficients (eq. 35-37 and 40 evaluated once per vessel).
struct Flow<'a> {
    g_world: DVec3,
    linear_velocity: DVec3,
    angular_velocity: DVec3,
    current: DVec3,
    wind: DVec3,
    wind_unit: DVec3,
    wind_speed: f64,
    c_d: f64,
    c_f: f64,
    q: f64,
    params: &'a HullForceParams,
}

impl<'a> Flow<'a> {
    /// The flow of a step over a hull of axial length `length` (m) with its centre of
    /// gravity at `cog` (body frame), whose vertices `world` see the water `water`.
    #[inline]
    fn new(
        world: &[DVec3],
        water: &[SurfacePoint],
        cog: DVec3,
        length: f64,
        state: &BodyState,
        wind: &Wind,
        params: &'a HullForceParams,
    ) -> Self {
        let g_world = state.position + state.orientation * cog;
        let rho = params.water_density;
        let w_unit = wind.unit();
        let current = w_unit * (params.current_factor * wind.speed);
        // Eq. (36): one Reynolds number per vessel, from its axial length and a flow speed.
        // The paper takes the vessel's speed |U|. A hull at rest in waves would then get
        // Re = 0 and the Stokes branch of C_D ∝ 1/Re, multiplied by the facets' |V|² from
        // the orbital motion, would explode (10¹⁰ N on a 3.5 t boat); one that turns,
        // heaves or rolls on the spot likewise. The flow speed used here is the largest of
        // the speed through the (mean) water, |U − ū_water|, and |Ω|·L/2, and at least
        // 1 mm/s, below which any drag ∝ |V|² is negligible. The mean is over the
        // vertices under water, the water the hull moves through (zero if none is).
        let (sum, wetted) = world
            .iter()
            .zip(water)
            .filter(|(p, w)| p.z <= w.elevation)
            .fold((DVec3::ZERO, 0usize), |(sum, k), (_, w)| {
                (sum + DVec3::from_array(w.velocity), k + 1)
            });
        let mean_water = if wetted == 0 {
            DVec3::ZERO
        } else {
            sum / wetted as f64
        } + current;
        let speed = (state.linear_velocity - mean_water)
            .length()
            .max(state.angular_velocity.length() * 0.5 * length)
            .max(1e-3);
        let re = rho * speed * length / params.water_viscosity;
        Self {
            g_world,
            linear_velocity: state.linear_velocity,
            angular_velocity: state.angular_velocity,
            current,
            wind: w_unit * wind.speed,
            wind_unit: w_unit,
            wind_speed: wind.speed,
            c_d: params.drag_scale * params.drag_curve.at(re),
            c_f: ittc_1957(re),
            q: params.drag_exponent,
            params,
        }
    }

    /// Adds the forces on a submerged piece of area `area` and normal `n` (its parent's),
    /// where the water moves at `water_velocity` (orbital, without the current).
    #[inline(always)]
    fn wet(
        &self,
        out: &mut HullWrench,
        piece: &DepthTriangle,
        area: f64,
        n: DVec3,
        water_velocity: DVec3,
    ) {
        let params = self.params;
        let rho = params.water_density;
        let c = piece.centroid();
        let c_h = piece.centroid_depth();
        out.wetted_area += area;
        // Eq. (34), applied at the centre of pressure (exact for planar facets).
        let f_b = match params.hydrostatics {
            HydrostaticForm::Vertical => DVec3::Z * (rho * area * c_h * params.gravity * n.z),
            HydrostaticForm::FullPressure => n * (rho * area * c_h * params.gravity),
        };
        out.buoyancy += Wrench::at(f_b, piece.centre_of_pressure(), self.g_world);
        // Eq. (33), relative to the water (wave orbital velocity plus the wind-driven
        // current).
        let water_velocity = water_velocity + self.current;
        let r = c - self.g_world;
        let v = self.linear_velocity + self.angular_velocity.cross(r) - water_velocity;
        let v_len = v.length();
        if v_len > 0.0 {
            let normal_speed = n.dot(v);
            // Eq. (35) with the dynamic-pressure ½: −½·ρ·A·(n·V̂)·|V|^q·C_D·n, written
            // (n·V)·|V|^(q−1) to spare a division. powf is a libm call; the default
            // quadratic law needs none.
            let v_q1 = if self.q == 2.0 {
                v_len
            } else {
                v_len.powf(self.q - 1.0)
            };
            let side = if normal_speed < 0.0 {
                params.suction_factor
            } else {
                1.0
            };
            let f_d = n * (-0.5 * rho * area * normal_speed * v_q1 * self.c_d * side);
            out.pressure_drag += Wrench {
                force: f_d,
                torque: r.cross(f_d),
            };
            let f_f = match params.friction {
                FrictionForm::Tangential => {
                    let vt = v - n * v.dot(n);
                    vt * (-0.5 * rho * self.c_f * area * vt.length())
                }
                FrictionForm::Paper => {
                    let point_v = v + water_velocity;
                    let cos = normal_speed / v_len;
                    let s_f = (1.0 - cos) * cos * self.c_f;
                    (self.current - point_v) * (rho * area * s_f)
                }
            };
            out.friction += Wrench {
                force: f_f,
                torque: r.cross(f_f),
            };
        }
    }

    /// Adds the aerodynamic force on an emerged piece of area vector `area` (its area A
    /// times its outward normal n).
    #[inline(always)]
    fn dry(&self, out: &mut HullWrench, piece: &DepthTriangle, area: DVec3) {
        let params = self.params;
        let c = piece.centroid();
        let r = c - self.g_world;
        let f_a = match params.aero {
            AeroForm::ApparentWind => {
                // ½·ρ·C·A·max(0, −n·V̂a)·|Va|²·V̂a, written ½·ρ·C·max(0, −A·n·Va)·Va: the
                // same force without a square root or a division.
                let point_v = self.linear_velocity + self.angular_velocity.cross(r);
                let va = self.wind - point_v;
                let facing = (-area.dot(va)).max(0.0);
                va * (0.5 * params.air_density * params.air_drag_coefficient * facing)
            }
            AeroForm::Paper => {
                self.wind_unit
                    * (-0.5
                        * params.air_density
                        * self.wind_speed
                        * self.wind_speed
                        * area.dot(self.wind_unit))
            }
        };
        out.aero += Wrench {
            force: f_a,
            torque: r.cross(f_a),
        };
    }
}

/// The water velocity at a piece's centroid, interpolated linearly from the parent
/// triangle's corner samples (barycentric coordinates of the centroid in the parent).
fn interpolate_velocity(
    water: &[SurfacePoint],
    idx: [usize; 3],
    piece: &DepthTriangle,
    parent: &[DVec3; 3],
) -> DVec3 {
    let v = [
        DVec3::from_array(water[idx[0]].velocity),
        DVec3::from_array(water[idx[1]].velocity),
        DVec3::from_array(water[idx[2]].velocity),
    ];
    if v[0] == v[1] && v[1] == v[2] {
        return v[0];
    }
    let [a, b, c] = *parent;
    let p = piece.centroid();
    let (e0, e1, e2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (e0.dot(e0), e0.dot(e1), e1.dot(e1));
    let (d20, d21) = (e2.dot(e0), e2.dot(e1));
    let denom = d00 * d11 - d01 * d01;
    if denom <= 0.0 {
        return (v[0] + v[1] + v[2]) / 3.0;
    }
    let l1 = (d11 * d20 - d01 * d21) / denom;
    let l2 = (d00 * d21 - d01 * d20) / denom;
    v[0] * (1.0 - l1 - l2) + v[1] * l1 + v[2] * l2
}
