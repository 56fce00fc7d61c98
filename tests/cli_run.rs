//! End-to-end tests of `aeolus run`: the embedded default, a scenario file, errors.

use std::path::PathBuf;
use std::process::Command;

fn aeolus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

#[test]
fn the_default_scenario_runs_and_summarises_every_vessel() {
    let out = aeolus(&[
        "run",
        "--duration",
        "2",
        "--quiet",
        "--threads",
        "1",
        "--no-record",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["steps"], 100);
    for name in ["ego", "target"] {
        let s = &v["vessels"][name];
        for key in [
            "distance_m",
            "mean_speed_m_s",
            "max_speed_m_s",
            "max_roll_deg",
            "max_pitch_deg",
        ] {
            assert!(
                s[key].as_f64().is_some_and(f64::is_finite),
                "{name}.{key}: {s}"
            );
        }
        // Two seconds at about 10 m/s.
        let d = s["distance_m"].as_f64().unwrap();
        assert!((15.0..25.0).contains(&d), "{name}: {d} m");
    }
    // Same seed, any thread count: the same numbers.
    let again = aeolus(&[
        "run",
        "--duration",
        "2",
        "--quiet",
        "--threads",
        "2",
        "--no-record",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(v["vessels"], w["vessels"]);
}

#[test]
fn bad_scenarios_fail_with_the_file_and_key() {
    let dir = std::env::temp_dir().join(format!("aeolus-cli-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.toml");
    let shipped =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/head_on.toml");
    let text = std::fs::read_to_string(shipped)
        .unwrap()
        .replace("speed = 10.0 }\nwaypoints", "speed = -3.0 }\nwaypoints");
    std::fs::write(&path, text).unwrap();
    let out = aeolus(&["run", path.to_str().unwrap(), "--quiet", "--no-record"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("vessels[0].controller"), "{err}");
    let out = aeolus(&["run", "/no/such/scenario.toml"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/scenario.toml"));
}
