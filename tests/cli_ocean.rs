//! End-to-end tests of `aeolus ocean`: the JSON statistics, the picture and the errors.

use std::process::Command;

fn aeolus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

fn stats(args: &[&str]) -> serde_json::Value {
    let out = aeolus(&[&["ocean", "--stats", "--timing-samples", "2"], args].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[test]
fn stats_report_the_sea_state_and_the_field() {
    let v = stats(&[
        "--spectrum",
        "pm",
        "--wind-speed",
        "10",
        "--seed",
        "4",
        "--time",
        "2.5",
    ]);
    for key in [
        "hs_spectrum_m",
        "hs_field_m",
        "hs_discrete_m",
        "peak_period_s",
        "update_ms",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x.is_finite() && x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    assert_eq!(v["grid"], 256);
    assert_eq!(v["cascades"].as_array().unwrap().len(), 3);
    // PM at 10 m/s: Hs = 0.2202·U²/g = 2.24 m, T_p = 2π·U/(0.855·g) = 7.49 s.
    let hs = v["hs_spectrum_m"].as_f64().unwrap();
    assert!((hs - 0.2202 * 100.0 / 9.81).abs() < 0.01, "{hs}");
    let tp = v["peak_period_s"].as_f64().unwrap();
    assert!(
        (tp - 2.0 * std::f64::consts::PI * 10.0 / (0.855 * 9.81)).abs() < 1e-6,
        "{tp}"
    );
    let field = v["hs_field_m"].as_f64().unwrap();
    let discrete = v["hs_discrete_m"].as_f64().unwrap();
    assert!(
        (field - discrete).abs() / discrete < 0.2,
        "{field} vs {discrete}"
    );
}

#[test]
fn the_same_seed_prints_the_same_sea() {
    let a = stats(&["--seed", "11"]);
    let b = stats(&["--seed", "11"]);
    let c = stats(&["--seed", "12"]);
    assert_eq!(a["hs_field_m"], b["hs_field_m"]);
    assert_ne!(a["hs_field_m"], c["hs_field_m"]);
}

#[test]
fn a_config_file_sets_parameters_and_flags_override_it() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let path = dir.join("sea.toml");
    std::fs::write(
        &path,
        "spectrum = \"jonswap\"\nfetch = 20000.0\nwind_speed = 9.0\n",
    )
    .unwrap();
    let v = stats(&["--config", path.to_str().unwrap(), "--wind-speed", "7"]);
    assert_eq!(v["spectrum"], "jonswap");
    assert_eq!(v["fetch_m"], 20000.0);
    assert_eq!(v["wind_speed_m_s"], 7.0);
    std::fs::write(&path, "fetch = 20000.0\nfecth = 1.0\n").unwrap();
    let out = aeolus(&["ocean", "--config", path.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("fecth") && err.contains("sea.toml"), "{err}");
}

#[test]
fn the_heightmap_is_a_png_of_a_real_surface() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let path = dir.join("sea.png");
    let out = aeolus(&[
        "ocean",
        "--heightmap",
        path.to_str().unwrap(),
        "--pixels",
        "96",
        "--timing-samples",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (96, 96));
    let pixels = &buf[..info.buffer_size()];
    let (lo, hi) = (pixels.iter().min().unwrap(), pixels.iter().max().unwrap());
    assert!(hi - lo > 40, "the picture is nearly uniform: {lo}..{hi}");
}

#[test]
fn bad_values_fail_with_the_field_and_its_range() {
    for (args, field) in [
        (vec!["--fetch", "-5"], "fetch"),
        (vec!["--grid", "300"], "grid"),
        (vec!["--wind-speed", "NaN"], "wind_speed"),
        (vec!["--cascades", "100,200"], "cascade_sizes[1]"),
        (vec!["--time", "1e300"], "--time"),
        (vec!["--time", "nan"], "--time"),
    ] {
        let out = aeolus(&[&["ocean"], &args[..]].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(field) && err.contains("allowed"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn help_states_units_and_defaults() {
    let out = aeolus(&["ocean", "--help"]);
    let help = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "m/s",
        "degrees",
        "default: 150",
        "default: tma",
        "--heightmap",
    ] {
        assert!(help.contains(needle), "--help lacks {needle}:\n{help}");
    }
}
