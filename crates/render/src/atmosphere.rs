//! The sky, the sun and the air of a frame, from the sensors' [`Weather`]: the same
//! weather that dims the phenomenological camera detector is what the renderer draws.
//!
//! A small analytic model, not the paper's physically based sky ([52], which HDRP
//! integrates numerically), with the parts that set what a detector sees:
//! - **the sun** where [`Weather::sun_elevation_deg`] puts it, its azimuth turning from
//!   east at 6 h through south at noon to west at 18 h (a northern mid-latitude day), its
//!   colour the top of the atmosphere's white through the air mass m of Kasten and Young
//!   (1989) with per-channel optical depths τ: T = e^{−τ·m}, white at noon, red at dusk;
//! - **the sky** a gradient from a horizon colour to a zenith colour, both set by the sun's
//!   elevation (day, golden hour, civil twilight, night), greyed by the cloud cover;
//! - **the fog**, Koschmieder's extinction β = 3.912/V from the visibility V, so that an
//!   object's contrast at distance d is [`Weather::contrast`], e^{−β·d}, in the image too.

use aeolus_sensors::Weather;
use glam::DVec3;

/// Optical depth τ of a clear atmosphere at the zenith, per channel (red, green, blue):
/// Rayleigh scattering grows as λ⁻⁴, so blue is lost first at a low sun. Chosen so that
/// the midday sun is near white and the sun at the horizon orange-red.
pub const OPTICAL_DEPTH: [f64; 3] = [0.06, 0.12, 0.27];

/// Sun elevation, degrees, below which the sky is night: the end of civil twilight.
pub const NIGHT_ELEVATION_DEG: f64 = -6.0;

/// Everything the shaders read of the sky, the sun and the air, world frame (x east,
/// y north, z up), linear RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Atmosphere {
    /// Unit vector toward the sun (below the horizon at night).
    pub sun: DVec3,
    /// Direct sunlight on a surface facing the sun, linear RGB (0 at night, dimmed by
    /// cloud).
    pub sunlight: [f64; 3],
    /// Colour of the sun's disc, linear RGB (hidden under a full overcast).
    pub sun_disc: [f64; 3],
    /// Sky colour at the zenith, linear RGB.
    pub zenith: [f64; 3],
    /// Sky colour at the horizon, linear RGB.
    pub horizon: [f64; 3],
    /// Light from the whole sky on an upward surface, linear RGB (the ambient term).
    pub skylight: [f64; 3],
    /// Fog extinction coefficient β, 1/m (Koschmieder: 3.912/V).
    pub extinction: f64,
    /// The colour fog fades to, linear RGB: the horizon's.
    pub fog: [f64; 3],
    /// Cloud cover in [0, 1].
    pub cloud_cover: f64,
    /// Rain intensity in [0, 1].
    pub rain: f64,
    /// Snow intensity in [0, 1].
    pub snow: f64,
}

impl Atmosphere {
    /// The atmosphere of `weather` (which should be valid: [`Weather::validate`]).
    pub fn from_weather(weather: &Weather) -> Self {
        let elevation = weather.sun_elevation_deg();
        let sun = sun_direction(weather.time_of_day, elevation);
        let transmittance = sun_transmittance(elevation);
        // Day light rises over the last degrees before sunrise (twilight), from 0 at the
        // end of civil twilight to 1 when the sun is 10° up.
        let day = smoothstep(NIGHT_ELEVATION_DEG, 10.0, elevation);
        // The golden hour: a warm horizon while the sun is within about 15° of it.
        let golden = day * (1.0 - smoothstep(0.0, 15.0, elevation));
        let cloud = weather.cloud_cover;
        let above = smoothstep(-1.0, 1.0, elevation);
        let sunlight = transmittance.map(|t| 2.2 * t * above * (1.0 - 0.85 * cloud));
        let sun_disc = transmittance.map(|t| 40.0 * t * above * (1.0 - cloud));
        let night_zenith = [0.0008, 0.0012, 0.003];
        let night_horizon = [0.002, 0.003, 0.006];
        let mut zenith = mix3(night_zenith, [0.10, 0.25, 0.75], day);
        let mut horizon = mix3(night_horizon, [0.60, 0.72, 0.90], day);
        horizon = mix3(horizon, [1.0, 0.50, 0.25], golden);
        zenith = mix3(zenith, [0.22, 0.22, 0.50], 0.6 * golden);
        // Overcast: a uniform grey, as bright as the day allows.
        let grey = [0.45 * day + 0.004, 0.47 * day + 0.005, 0.50 * day + 0.008];
        zenith = mix3(zenith, grey.map(|g| 0.85 * g), cloud);
        horizon = mix3(horizon, grey, cloud);
        // Precipitation darkens the sky further: the clouds that carry it are thicker.
        let dim = 1.0 - 0.35 * weather.rain.max(weather.snow);
        zenith = zenith.map(|c| c * dim);
        horizon = horizon.map(|c| c * dim);
        let skylight = mix3(zenith, horizon, 0.5);
        Self {
            sun,
            sunlight,
            sun_disc,
            zenith,
            horizon,
            skylight,
            extinction: 3.912 / weather.fog_visibility,
            fog: horizon,
            cloud_cover: cloud,
            rain: weather.rain,
            snow: weather.snow,
        }
    }

    /// Share of an object's light that reaches a camera `distance` m away through the fog:
    /// e^{−β·d}, equal to [`Weather::contrast`].
    pub fn transmittance(&self, distance: f64) -> f64 {
        (-self.extinction * distance).exp()
    }

    /// The camera's exposure: its tone curve maps a radiance c to 1 − e^{−exposure·c}, so
    /// that the scene's mean light, the sky's and a third of the sun's, sits in the middle
    /// of the range, as an auto-exposing camera would; at most 12 (a night stays dark).
    pub fn exposure(&self) -> f64 {
        let luminance = |c: [f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        (0.9 / (luminance(self.skylight) + 0.35 * luminance(self.sunlight) + 0.003)).min(12.0)
    }

    /// Whether it is night (the sun below [`NIGHT_ELEVATION_DEG`]): vessels show their
    /// lights.
    pub fn is_night(&self) -> bool {
        self.sun.z < NIGHT_ELEVATION_DEG.to_radians().sin()
    }
}

/// Unit vector toward the sun at local solar `time` (h) and `elevation` (degrees): the
/// azimuth, clockwise from north, goes from 90° (east) at 6 h through 180° (south) at
/// noon to 270° (west) at 18 h, 15° an hour.
pub fn sun_direction(time: f64, elevation_deg: f64) -> DVec3 {
    let azimuth = (90.0 + 15.0 * (time - 6.0)).to_radians();
    let elevation = elevation_deg.to_radians();
    DVec3::new(
        azimuth.sin() * elevation.cos(),
        azimuth.cos() * elevation.cos(),
        elevation.sin(),
    )
}

/// Relative optical air mass at a sun elevation (degrees), Kasten and Young (1989):
/// m = 1/(sin h + 0.50572·(h + 6.07995°)^−1.6364); 1 at the zenith, about 38 at the
/// horizon. Clamped to the horizon's below it.
pub fn air_mass(elevation_deg: f64) -> f64 {
    let h = elevation_deg.max(0.0);
    1.0 / (h.to_radians().sin() + 0.50572 * (h + 6.07995).powf(-1.6364))
}

/// The share of each channel of sunlight that crosses the atmosphere at a sun elevation:
/// e^{−τ·m} with [`OPTICAL_DEPTH`] and [`air_mass`].
pub fn sun_transmittance(elevation_deg: f64) -> [f64; 3] {
    let m = air_mass(elevation_deg);
    OPTICAL_DEPTH.map(|tau| (-tau * m).exp())
}

/// Hermite smoothstep of x from `a` to `b`: 0 below a, 1 above b.
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

fn mix3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
}
