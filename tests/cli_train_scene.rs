//! End-to-end tests of `aeolus train-scene`: statistics, a recording with the sensors, and
//! errors.

use std::process::Command;

fn aeolus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

/// A scratch directory, removed when dropped, and the path `name` in it.
fn temp(name: &str) -> (tempfile::TempDir, std::path::PathBuf) {
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join(name);
    (scratch, path)
}

#[test]
fn a_small_scene_runs_records_its_sensors_and_reports_every_agent() {
    let (_config_dir, config) = temp("small.toml");
    std::fs::write(&config, "grid = 2\nagents_per_area = 1\n[camera]\n").unwrap();
    let (_mcap_path_dir, mcap_path) = temp("scene.mcap");
    let out = aeolus(&[
        "train-scene",
        "--config",
        config.to_str().unwrap(),
        "--steps",
        "20",
        "--policy",
        "random",
        "--threads",
        "1",
        "--quiet",
        "--out",
        mcap_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["agents"], 4);
    assert_eq!(v["physics_steps"], 100);
    assert_eq!(v["observation_length"], 3 + 5 * 50 + 4 * 8);
    let agents = v["per_agent"].as_array().unwrap();
    assert_eq!(agents.len(), 4);
    for a in agents {
        for key in [
            "episodes",
            "waypoints_reached",
            "collision_ends",
            "truncations",
        ] {
            assert!(a[key].is_u64(), "{key}: {a}");
        }
        assert!(
            a["mean_reward_per_step"]["reward"]
                .as_f64()
                .unwrap()
                .is_finite()
        );
    }
    // The recording: one sensor update and one detections message per decision, with the
    // world's transforms.
    let bytes = std::fs::read(&mcap_path).unwrap();
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        *counts.entry(m.unwrap().channel.topic.clone()).or_default() += 1;
    }
    assert_eq!(counts.get("/sensors"), Some(&20), "{counts:?}");
    assert_eq!(counts.get("/detections"), Some(&20), "{counts:?}");
    assert_eq!(counts.get("/tf"), Some(&20), "{counts:?}");
}

#[test]
fn a_bad_configuration_names_the_key() {
    let (_config_dir, config) = temp("bad.toml");
    std::fs::write(&config, "grid = 2\narenas = 3\n").unwrap();
    let out = aeolus(&[
        "train-scene",
        "--config",
        config.to_str().unwrap(),
        "--steps",
        "1",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("arenas") && err.contains("bad.toml"), "{err}");
    // A recipe's `[ppo]` table is the trainer's: left out, and the scene's keys still
    // checked.
    std::fs::write(&config, "grid = 1\nagents_per_area = 1\n[ppo]\nseed = 3\n").unwrap();
    let steps = ["--steps", "2", "--quiet", "--threads", "1"];
    let ok = aeolus(
        &[
            &["train-scene", "--config", config.to_str().unwrap()],
            &steps[..],
        ]
        .concat(),
    );
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&ok.stdout).unwrap();
    assert_eq!(v["agents"], 1, "{v}");
    std::fs::write(&config, "grid = 1\narenas = 3\n[ppo]\nseed = 3\n").unwrap();
    let bad = aeolus(
        &[
            &["train-scene", "--config", config.to_str().unwrap()],
            &steps[..],
        ]
        .concat(),
    );
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("arenas") && err.contains("bad.toml"), "{err}");
}
