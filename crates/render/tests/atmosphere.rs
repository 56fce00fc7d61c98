//! The sky, the sun and the fog against their closed forms: the sun's path of
//! `Weather::sun_elevation_deg`, Kasten and Young's air mass, Koschmieder's contrast.

use aeolus_render::{Atmosphere, OPTICAL_DEPTH, air_mass, sun_direction, sun_transmittance};
use aeolus_sensors::Weather;
use glam::DVec3;

fn at(time_of_day: f64) -> Atmosphere {
    Atmosphere::from_weather(&Weather {
        time_of_day,
        ..Weather::default()
    })
}

fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

#[test]
fn the_sun_rises_in_the_east_culminates_in_the_south_at_60_degrees_and_sets_in_the_west() {
    let close = |a: DVec3, b: DVec3| (a - b).length() < 1e-12;
    let noon = 60f64.to_radians();
    assert!(close(
        at(12.0).sun,
        DVec3::new(0.0, -noon.cos(), noon.sin())
    ));
    assert!(close(at(6.0).sun, DVec3::X));
    assert!(close(at(18.0).sun, -DVec3::X));
    // At 9 h the sun is south-east, 60°·sin(45°) up.
    let e = (60.0 * std::f64::consts::FRAC_1_SQRT_2).to_radians();
    let s = sun_direction(9.0, e.to_degrees());
    assert!(close(
        s,
        DVec3::new(e.cos() * 0.5f64.sqrt(), -e.cos() * 0.5f64.sqrt(), e.sin())
    ));
    assert!((at(9.0).sun - s).length() < 1e-12);
    // Midnight: below the horizon, night; the day is not.
    assert!(at(0.0).sun.z < 0.0 && at(0.0).is_night());
    assert!(!at(12.0).is_night() && !at(6.5).is_night());
}

#[test]
fn the_air_mass_is_kasten_and_youngs() {
    // Their table: 1.0 at the zenith, 1.994 at 60° from it, 37.92 at the horizon.
    assert!((air_mass(90.0) - 1.0).abs() < 5e-4);
    assert!((air_mass(30.0) - 1.9943).abs() < 2e-3, "{}", air_mass(30.0));
    assert!((air_mass(0.0) - 37.92).abs() < 0.05, "{}", air_mass(0.0));
    // Below the horizon it holds the horizon's value.
    assert_eq!(air_mass(-5.0), air_mass(0.0));
}

#[test]
fn the_sun_reddens_as_it_sinks() {
    let mut last = f64::INFINITY;
    for elevation in [60.0, 30.0, 15.0, 8.0, 4.0, 2.0, 0.0] {
        let t = sun_transmittance(elevation);
        for (c, tau) in OPTICAL_DEPTH.iter().enumerate() {
            assert!((t[c] - (-tau * air_mass(elevation)).exp()).abs() < 1e-15);
        }
        let blue_over_red = t[2] / t[0];
        assert!(blue_over_red < last, "{elevation}°");
        last = blue_over_red;
    }
    // Near white at noon, orange-red two degrees up.
    let noon = sun_transmittance(60.0);
    assert!(noon[2] / noon[0] > 0.75, "{noon:?}");
    let low = sun_transmittance(2.0);
    assert!(low[2] / low[0] < 0.05, "{low:?}");
}

#[test]
fn the_fog_dims_as_koschmieder_says_and_as_the_detector_assumes() {
    for visibility in [50.0, 400.0, 5_000.0, 20_000.0] {
        let weather = Weather {
            fog_visibility: visibility,
            ..Weather::default()
        };
        let a = Atmosphere::from_weather(&weather);
        for d in [0.0, 10.0, 0.5 * visibility, visibility, 3.0 * visibility] {
            assert!((a.transmittance(d) - weather.contrast(d)).abs() < 1e-15);
        }
        // The visibility is where the contrast falls to 2 %.
        assert!((a.transmittance(visibility) - 0.02).abs() < 1e-4);
    }
}

#[test]
fn night_is_dark_cloud_hides_the_sun_and_rain_darkens_the_sky() {
    let (noon, night) = (at(12.0), at(0.0));
    assert!(luminance(night.skylight) < 0.01 * luminance(noon.skylight));
    assert_eq!(night.sunlight, [0.0; 3]);
    let overcast = Atmosphere::from_weather(&Weather {
        cloud_cover: 1.0,
        ..Weather::default()
    });
    assert_eq!(overcast.sun_disc, [0.0; 3]);
    for c in 0..3 {
        assert!((overcast.sunlight[c] - 0.15 * noon.sunlight[c]).abs() < 1e-12);
    }
    let rain = Atmosphere::from_weather(&Weather {
        cloud_cover: 1.0,
        rain: 1.0,
        ..Weather::default()
    });
    assert!(luminance(rain.horizon) < luminance(overcast.horizon));
    // The camera exposes for the light it has, within its range.
    assert!(night.exposure() > noon.exposure() && night.exposure() <= 12.0);
}
