//! Empirical coefficients: the pressure-drag curve C_D(Re) and the ITTC-1957 friction line.

use serde::{Deserialize, Serialize};

/// Eq. (38), the ITTC-1957 model-ship correlation line: C_F = 0.075 / (log10 Re − 2)².
///
/// The line is defined for turbulent flow; below Re = 1e5 (a boat creeping at a few cm/s)
/// it is evaluated at 1e5, which keeps it finite (it is singular at Re = 100) while the
/// friction force, ∝ C_F·|V|², is negligible there anyway.
pub fn ittc_1957(reynolds: f64) -> f64 {
    let re = reynolds.max(1e5);
    let d = re.log10() - 2.0;
    0.075 / (d * d)
}

/// Morrison's fit to the measured drag of a sphere over the whole Reynolds range, including
/// the drag crisis near Re = 2.6e5 (F. A. Morrison, *An Introduction to Fluid Mechanics*,
/// Cambridge University Press, 2013, eq. 8.83; data of Schlichting and others):
///
/// C_D = 24/Re + 2.6·(Re/5)/(1 + (Re/5)^1.52) + 0.411·(Re/2.63e5)^−7.94/(1 + (Re/2.63e5)^−8)
///       + 0.25·(Re/1e6)/(1 + Re/1e6).
///
/// The paper's Fig. 8 (C_D against Re "from experimental data according to [58]") is not
/// reproduced in its text, so this published curve of the same kind stands in for it. At
/// the Reynolds numbers of boats (1e6–1e9) it is close to 0.25.
pub fn morrison_sphere(reynolds: f64) -> f64 {
    let re = reynolds.max(1e-6);
    let a = re / 5.0;
    let b = re / 2.63e5;
    let c = re / 1e6;
    24.0 / re
        + 2.6 * a / (1.0 + a.powf(1.52))
        + 0.411 * b.powf(-7.94) / (1.0 + b.powf(-8.0))
        + 0.25 * c / (1.0 + c)
}

/// The C_D(Re) curve of the pressure drag, eq. (35). Replaceable: a constant, or a curve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DragCurve {
    /// [`morrison_sphere`]. Default.
    #[default]
    MorrisonSphere,
    /// A constant coefficient.
    Constant(f64),
}

impl DragCurve {
    /// C_D at Reynolds number `re`.
    pub fn at(&self, re: f64) -> f64 {
        match *self {
            Self::MorrisonSphere => morrison_sphere(re),
            Self::Constant(c) => c,
        }
    }
}
