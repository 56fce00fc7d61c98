//! Cascades: periodic patches of different sizes whose wave-number bands do not overlap.
//!
//! The paper stacks several outputs of eq. (16) "at different scales" (its multi-resolution
//! approach, after Gamper). Each cascade here is an N×N periodic patch of side L. Its band is
//! the annulus k_min ≤ |k| < k_max, where k_max = π·N/(2L) is half the patch's Nyquist wave
//! number and k_min is the previous cascade's k_max (0 for the first). Stopping at half the
//! Nyquist number keeps at least four grid points per wavelength, so that bilinear sampling
//! between grid points stays accurate; since no wave number is held by two cascades, their sum
//! has the variance of the spectrum over the union of the bands, and tiling of the large
//! patch is broken up by the incommensurate small ones.

use std::f64::consts::PI;

use crate::OceanParams;

/// The wave-number band held by one cascade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CascadeBand {
    /// Side of the periodic patch L, m.
    pub patch_size: f64,
    /// Smallest wave number in the band (inclusive), rad/m.
    pub k_min: f64,
    /// Largest wave number in the band (exclusive), rad/m.
    pub k_max: f64,
}

impl CascadeBand {
    /// Whether the wave number magnitude `k` (rad/m) belongs to this band.
    pub fn contains(&self, k: f64) -> bool {
        k > 0.0 && k >= self.k_min && k < self.k_max
    }

    /// Wave-number spacing of the patch, Δk = 2π/L, rad/m.
    pub fn dk(&self) -> f64 {
        2.0 * PI / self.patch_size
    }
}

/// The bands of every cascade of `params` (which must have been validated).
pub fn cascade_bands(params: &OceanParams) -> Vec<CascadeBand> {
    let n = params.grid as f64;
    let mut k_min = 0.0;
    params
        .cascade_sizes
        .iter()
        .map(|&patch_size| {
            let k_max = PI * n / (2.0 * patch_size);
            let band = CascadeBand {
                patch_size,
                k_min,
                k_max,
            };
            k_min = k_max;
            band
        })
        .collect()
}
