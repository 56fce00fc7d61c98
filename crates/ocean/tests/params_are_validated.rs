//! Bad parameters give errors that name the field and its allowed range; TOML round-trips.

use aeolus_ocean::{Ocean, OceanError, OceanParams};

fn field_of(err: OceanError) -> String {
    match err {
        OceanError::InvalidParameter { field, .. } => field,
        other => panic!("not a parameter error: {other}"),
    }
}

#[test]
fn each_bad_value_names_its_field() {
    let cases: Vec<(OceanParams, &str)> = vec![
        (
            OceanParams {
                fetch: -3.0,
                ..Default::default()
            },
            "fetch",
        ),
        (
            OceanParams {
                wind_speed: f64::NAN,
                ..Default::default()
            },
            "wind_speed",
        ),
        (
            OceanParams {
                wind_speed: 0.0,
                ..Default::default()
            },
            "wind_speed",
        ),
        (
            OceanParams {
                depth: f64::INFINITY,
                ..Default::default()
            },
            "depth",
        ),
        (
            OceanParams {
                swell: 1.5,
                ..Default::default()
            },
            "swell",
        ),
        (
            OceanParams {
                choppiness: -0.1,
                ..Default::default()
            },
            "choppiness",
        ),
        (
            OceanParams {
                grid: 100,
                ..Default::default()
            },
            "grid",
        ),
        (
            OceanParams {
                grid: 8,
                ..Default::default()
            },
            "grid",
        ),
        (
            OceanParams {
                wind_direction_deg: f64::NAN,
                ..Default::default()
            },
            "wind_direction_deg",
        ),
        (
            OceanParams {
                cascade_sizes: vec![],
                ..Default::default()
            },
            "cascade_sizes",
        ),
        (
            OceanParams {
                cascade_sizes: vec![100.0, 200.0],
                ..Default::default()
            },
            "cascade_sizes[1]",
        ),
        (
            OceanParams {
                cascade_sizes: vec![500.0, 20.0],
                ..Default::default()
            },
            "cascade_sizes[1]",
        ),
        (
            OceanParams {
                cascade_sizes: vec![-1.0],
                ..Default::default()
            },
            "cascade_sizes[0]",
        ),
    ];
    for (params, field) in cases {
        let err = Ocean::new(&params).expect_err(field);
        let text = err.to_string();
        assert!(text.contains(field) && text.contains("allowed"), "{text}");
        assert_eq!(field_of(err), field);
    }
}

#[test]
fn the_defaults_are_valid_and_follow_table_1() {
    let p = OceanParams::default();
    p.validate().unwrap();
    assert_eq!((p.fetch, p.depth, p.water_density), (5000.0, 150.0, 1025.0));
    assert_eq!((p.grid, p.cascade_sizes.len()), (256, 3));
}

#[test]
fn toml_round_trips_and_rejects_unknown_keys() {
    let p = OceanParams {
        wind_speed: 11.0,
        seed: 9,
        ..Default::default()
    };
    let text = toml::to_string(&p).unwrap();
    assert_eq!(toml::from_str::<OceanParams>(&text).unwrap(), p);
    let partial: OceanParams = toml::from_str("spectrum = \"pm\"\nfetch = 1200.0\n").unwrap();
    assert_eq!(partial.fetch, 1200.0);
    assert_eq!(partial.depth, 150.0);
    let err = toml::from_str::<OceanParams>("wind_sped = 3.0\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("wind_sped"), "{err}");
    let err = toml::from_str::<OceanParams>("spectrum = \"bretschneider\"\n")
        .unwrap_err()
        .to_string();
    assert!(err.contains("bretschneider"), "{err}");
}

#[cfg(not(feature = "gpu"))]
#[test]
fn asking_for_the_gpu_without_its_feature_is_a_clear_error() {
    let params = aeolus_ocean::OceanParams {
        backend: aeolus_ocean::Backend::Gpu,
        ..Default::default()
    };
    let err = aeolus_ocean::Ocean::new(&params).unwrap_err().to_string();
    assert!(err.contains("without its `gpu` feature"), "{err}");
    let parsed: aeolus_ocean::OceanParams = toml::from_str("backend = \"auto\"").unwrap();
    assert_eq!(parsed.backend, aeolus_ocean::Backend::Auto);
    assert!(toml::from_str::<aeolus_ocean::OceanParams>("backend = \"tpu\"").is_err());
}
