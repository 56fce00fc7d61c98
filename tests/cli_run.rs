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
        // Two seconds at about the 5 m/s both start at.
        let d = s["distance_m"].as_f64().unwrap();
        assert!((6.0..14.0).contains(&d), "{name}: {d} m");
    }
    // The ego vessel's encounter with the target is judged: the target crosses from its
    // starboard side, so it gives way (rule 15).
    let verdict = &v["colreg"]["target"];
    assert_eq!(verdict["situation"], "crossing_give_way", "{verdict}");
    assert_eq!(verdict["rule"], "15");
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
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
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

#[test]
fn a_recording_never_overwrites_its_scenario_or_a_file_that_is_not_a_recording() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let scenario = dir.join("victim.toml");
    let original = std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios/head_on.toml"),
    )
    .unwrap();
    std::fs::write(&scenario, &original).unwrap();
    let s = scenario.to_str().unwrap();
    let run = |out: &str, force: bool| {
        let mut args = vec!["run", s, "--duration", "0.2", "--quiet", "--out", out];
        if force {
            args.push("--force");
        }
        aeolus(&args)
    };
    // Its own input, even with --force: refused, the scenario untouched.
    for force in [false, true] {
        let out = run(s, force);
        assert!(!out.status.success());
        assert!(
            String::from_utf8_lossy(&out.stderr).contains("input"),
            "{out:?}"
        );
        assert_eq!(std::fs::read(&scenario).unwrap(), original);
    }
    // A file that is not a recording: refused without --force, overwritten with it.
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, "keep me").unwrap();
    let n = notes.to_str().unwrap();
    let out = run(n, false);
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--force"),
        "{out:?}"
    );
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "keep me");
    assert!(run(n, true).status.success());
    // An existing recording is overwritten as before.
    assert!(std::fs::read(&notes).unwrap().starts_with(b"\x89MCAP0\r\n"));
    assert!(run(n, false).status.success());
}

#[test]
fn an_endless_file_as_the_scenario_fails_at_once() {
    // /dev/zero would be read until memory runs out; the size limit stops it at 16 MiB.
    let out = aeolus(&["run", "/dev/zero", "--no-record", "--quiet"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("/dev/zero") && err.contains("longer than"),
        "{err}"
    );
}
