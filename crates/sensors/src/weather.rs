//! The visibility conditions the camera detector depends on (and that rendering will use):
//! fog, precipitation, clouds and the time of day.

use serde::{Deserialize, Serialize};

use crate::SensorError;
use crate::error::check;

/// Weather and light of a scene. Every field has a default (a clear midday).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Weather {
    /// Meteorological visibility V in fog or haze, m: the distance at which a black object's
    /// contrast against the horizon falls to 2 % (Koschmieder). Default 20 000 (clear);
    /// allowed [10, 10⁶].
    pub fog_visibility: f64,
    /// Rain intensity, 0 (none) to 1 (downpour). Default 0.
    pub rain: f64,
    /// Snow intensity, 0 (none) to 1 (blizzard). Default 0.
    pub snow: f64,
    /// Cloud cover, 0 (clear) to 1 (overcast). Default 0.
    pub cloud_cover: f64,
    /// Local solar time, hours in [0, 24). Default 12.
    pub time_of_day: f64,
}

impl Default for Weather {
    fn default() -> Self {
        Self {
            fog_visibility: 20_000.0,
            rain: 0.0,
            snow: 0.0,
            cloud_cover: 0.0,
            time_of_day: 12.0,
        }
    }
}

impl Weather {
    /// Checks every field; the error names it (under `prefix`, such as `weather`).
    pub fn validate(&self, prefix: &str) -> Result<(), SensorError> {
        let f = |k: &str| format!("{prefix}.{k}");
        check(&f("fog_visibility"), self.fog_visibility, 10.0, 1e6, "m")?;
        check(&f("rain"), self.rain, 0.0, 1.0, "")?;
        check(&f("snow"), self.snow, 0.0, 1.0, "")?;
        check(&f("cloud_cover"), self.cloud_cover, 0.0, 1.0, "")?;
        check(&f("time_of_day"), self.time_of_day, 0.0, 24.0, "h")
    }

    /// Apparent contrast of an object at `distance` m relative to its contrast at zero
    /// distance: Koschmieder's law C = e^{−3.912·d/V} (3.912 = −ln 0.02).
    pub fn contrast(&self, distance: f64) -> f64 {
        (-3.912 * distance / self.fog_visibility).exp()
    }

    /// Elevation of the sun, degrees: a day from 6 h to 18 h with the sun at 60° at noon
    /// (a mid-latitude equinox), below the horizon at night.
    pub fn sun_elevation_deg(&self) -> f64 {
        60.0 * (std::f64::consts::PI * (self.time_of_day - 6.0) / 12.0).sin()
    }
}
