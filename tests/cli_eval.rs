//! End-to-end tests of `aeolus suite` and `aeolus eval` from the command line.

use std::path::PathBuf;
use std::process::Command;

/// `aeolus ARGS` run from `dir`.
fn aeolus_in(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

#[test]
fn a_policy_named_on_the_command_line_is_found_from_where_the_command_runs() {
    // The suite in one folder, the policy in the working folder: `policy:PATH` is a path
    // from the working folder, as any path on a command line, while the suite's own files
    // are read from the suite's folder.
    let scratch = tempfile::tempdir().unwrap();
    let work = scratch.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    let made = aeolus_in(
        &work,
        &[
            "suite",
            "random",
            "--n",
            "1",
            "--seed",
            "3",
            "--out",
            "../suites",
        ],
    );
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let shipped =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/policies/colav.safetensors");
    std::fs::copy(shipped, work.join("mine.safetensors")).unwrap();
    let out = aeolus_in(
        &work,
        &[
            "eval",
            "../suites/random.toml",
            "--own",
            "policy:mine.safetensors",
            "--pixels",
            "0",
            "--quiet",
            "--threads",
            "1",
            "--out",
            "report",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(work.join("report/report.json")).unwrap()).unwrap();
    assert_eq!(report["own"], "policy:mine.safetensors");
    assert_eq!(report["cases"].as_array().unwrap().len(), 1);
    // A file that is not there is named as the path tried, from the working folder.
    let missing = aeolus_in(
        &work,
        &[
            "eval",
            "../suites/random.toml",
            "--own",
            "policy:nonesuch.safetensors",
            "--quiet",
        ],
    );
    assert!(!missing.status.success());
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(
        err.contains(&work.join("nonesuch.safetensors").display().to_string()),
        "{err}"
    );
}
