//! End-to-end tests of `aeolus hull`: statistics of vessel files and bare meshes, errors.

use std::path::PathBuf;
use std::process::Command;

fn aeolus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

fn asset(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/hulls")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn stats_of_the_barge_match_the_box_formulas() {
    let out = aeolus(&["hull", "stats", &asset("barge.toml")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let t = 20_000.0 / (1025.0 * 10.0 * 4.0);
    let get = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k} missing"));
    assert!((get("draft_m") - t).abs() < 1e-3 * t);
    assert!((get("waterplane_area_m2") - 40.0).abs() < 1e-6);
    assert!((get("gm_t_m") - (t / 2.0 + 16.0 / (12.0 * t) - 0.8)).abs() < 1e-3);
    for key in [
        "volume_m3",
        "displacement_kg",
        "gm_l_m",
        "heave_period_s",
        "roll_period_s",
        "pitch_period_s",
    ] {
        assert!(get(key).is_finite(), "{key}");
    }
}

#[test]
fn a_bare_mesh_needs_a_mass_and_takes_one() {
    let mesh = asset("motorboat.obj");
    let out = aeolus(&["hull", "stats", &mesh]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--mass"));
    let out = aeolus(&["hull", "stats", &mesh, "--mass", "3500", "--cog-z", "0.55"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((v["displacement_kg"].as_f64().unwrap() - 3500.0).abs() < 1.0);
}

#[test]
fn broken_inputs_fail_with_a_message() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let toml = dir.join("v.toml");
    std::fs::write(&toml, "name = \"x\"\nmesh = \"nothere.obj\"\nmass = 10.0\ncentre_of_gravity = [0.0, 0.0, 0.0]\nmax_speed = 3.0\n").unwrap();
    let out = aeolus(&["hull", "stats", toml.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nothere.obj"));
    std::fs::write(&toml, "name = \"x\"\nmesh = \"a.obj\"\nmas = 10.0\n").unwrap();
    let out = aeolus(&["hull", "stats", toml.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("mas"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_centre_of_gravity_out_of_bounds_is_refused_and_a_capsizing_one_warned_of() {
    let boat = asset("motorboat.toml");
    let out = aeolus(&["hull", "stats", &boat, "--cog-z", "1e6"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--cog-z") && err.contains("allowed"), "{err}");
    // 3 m up on a 1.4 m deep hull: accepted, with GM_T < 0 and the warnings that say so.
    let out = aeolus(&["hull", "stats", &boat, "--cog-z", "3"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["gm_t_m"].as_f64().unwrap() < 0.0);
    let warnings: Vec<&str> = v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        warnings.iter().any(|w| w.contains("unstable in roll")),
        "{warnings:?}"
    );
    assert!(
        warnings.iter().any(|w| w.contains("above the hull's top")),
        "{warnings:?}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("warning: unstable in roll"));
    // Its own centre of gravity: stable, no warning.
    let out = aeolus(&["hull", "stats", &boat]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["warnings"].as_array().unwrap().len(), 0, "{v}");
}
