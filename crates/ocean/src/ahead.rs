//! The surface a little after the fields' time, without another synthesis.

use crate::{OceanField, SurfacePoint, SurfaceSample, WaterSurface};

/// The surface of an [`OceanField`] extrapolated `lead` seconds past its time: what a
/// simulator queries between two spectral syntheses (see
/// [`crate::OceanParams::update_interval`]).
///
/// The elevation follows the kinematic free-surface condition ∂η/∂t = v_z − v_h·∇η with the
/// synthesised particle velocity, so its error is second order in `lead` (about
/// ½·(ω·lead)²·a for a wave of amplitude a and frequency ω), either way in time. The velocity, normal and
/// Jacobian are the fields' own. A field without particle velocity is simply held.
#[derive(Clone, Copy, Debug)]
pub struct Ahead<'a> {
    /// The synthesised fields.
    pub field: &'a OceanField,
    /// Time past `field.time`, s: negative before it (the first half of a centred update
    /// interval, see [`crate::Ocean::step_to`]).
    pub lead: f64,
}

impl OceanField {
    /// This surface extrapolated `lead` seconds past [`OceanField::time`].
    pub fn ahead(&self, lead: f64) -> Ahead<'_> {
        Ahead { field: self, lead }
    }
}

impl WaterSurface for Ahead<'_> {
    fn sample(&self, x: f64, y: f64) -> SurfaceSample {
        self.field.sample_ahead(x, y, self.lead)
    }

    fn samples(&self, points: &[[f64; 2]], out: &mut Vec<SurfaceSample>) {
        self.field.samples_ahead(points, self.lead, out);
    }

    fn surface_points(&self, points: &[[f64; 2]], out: &mut Vec<SurfacePoint>) {
        self.field.surface_points_ahead(points, self.lead, out);
    }

    fn ceiling(&self) -> f64 {
        self.field.ceiling(self.lead)
    }

    fn elevation(&self, x: f64, y: f64) -> f64 {
        if self.lead == 0.0 {
            self.field.elevation(x, y)
        } else {
            self.sample(x, y).elevation
        }
    }
}
