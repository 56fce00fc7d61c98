//! Recordings survive what stops a run: `kill -9` (the file on disk is readable by a
//! seeking reader up to its last checkpoint), SIGTERM and Ctrl-C (the run stops at the next
//! step, finishes its file and prints its JSON with `"interrupted": true`, exit status 130),
//! and a write that fails (the run stops at once, prints its JSON with the OS's reason, and
//! the file keeps its last checkpoint).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A scratch directory, removed when dropped, and the recording `name.mcap` in it.
fn temp(name: &str) -> (tempfile::TempDir, PathBuf) {
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join(format!("{name}.mcap"));
    (scratch, path)
}

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the aeolus binary runs")
}

/// The summary at the end of the file and the messages its chunk indexes reach; None while
/// the file cannot be read that way.
fn indexed(path: &Path) -> Option<(mcap::Summary, usize)> {
    let bytes = std::fs::read(path).ok()?;
    let summary = mcap::Summary::read(&bytes).ok()??;
    let mut n = 0;
    for chunk in &summary.chunk_indexes {
        n += summary.stream_chunk(&bytes, chunk).ok()?.count();
    }
    Some((summary, n))
}

/// Waits until the recording on disk holds at least `chunks` chunks.
fn wait_for_chunks(path: &Path, chunks: usize) {
    let start = Instant::now();
    while indexed(path).is_none_or(|(s, _)| s.chunk_indexes.len() < chunks) {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no {chunks} chunks on disk after 2 minutes"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// Sends `name` to `child` once its recording has a chunk on disk; checks that it exits
/// with status 130 and says it was interrupted; returns its JSON.
fn interrupt_once_recording(child: Child, path: &Path, name: &str) -> serde_json::Value {
    wait_for_chunks(path, 1);
    signal(&child, name);
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(v["interrupted"], true);
    v
}

#[test]
fn kill_9_leaves_a_recording_a_seeking_reader_opens() {
    let (_scratch, path) = temp("kill9");
    let out = path.to_str().unwrap();
    let mut child = spawn(&[
        "run",
        "--duration",
        "3600",
        "--quiet",
        "--out",
        out,
        "--force",
    ]);
    wait_for_chunks(&path, 3);
    child.kill().unwrap(); // SIGKILL: no handler runs.
    child.wait().unwrap();
    let (summary, messages) = indexed(&path).expect("readable after kill -9");
    let stats = summary.stats.unwrap();
    assert!(messages > 0);
    assert_eq!(messages as u64, stats.message_count);
    assert!(
        summary.channels.values().any(|c| c.topic == "/tf"),
        "{:?}",
        summary.channels
    );
}

#[test]
fn sigterm_finishes_the_recording_and_prints_the_summary() {
    let (_scratch, path) = temp("term");
    let out = path.to_str().unwrap();
    let child = spawn(&[
        "run",
        "--duration",
        "3600",
        "--quiet",
        "--out",
        out,
        "--force",
    ]);
    let v = interrupt_once_recording(child, &path, "TERM");
    assert!(v["sim_time_s"].as_f64().unwrap() < 3600.0);
    let frames = v["recording"]["frames"].as_u64().unwrap();
    // Finished: every frame is in the file, a /tf message each.
    let bytes = std::fs::read(&path).unwrap();
    let tf = mcap::MessageStream::new(&bytes)
        .unwrap()
        .filter(|m| m.as_ref().unwrap().channel.topic == "/tf")
        .count() as u64;
    assert_eq!(tf, frames);
}

#[test]
fn ctrl_c_stops_the_training_scene_with_its_statistics() {
    let (_scratch, path) = temp("scene-int");
    let out = path.to_str().unwrap();
    let child = spawn(&[
        "train-scene",
        "--steps",
        "1000000",
        "--quiet",
        "--threads",
        "1",
        "--out",
        out,
        "--force",
        "--no-ocean-patch",
    ]);
    let v = interrupt_once_recording(child, &path, "INT");
    let decisions = v["decision_steps"].as_u64().unwrap();
    assert!(decisions > 0 && decisions < 1_000_000);
    assert_eq!(v["recording"]["frames"].as_u64(), Some(decisions));
    assert_eq!(v["per_agent"].as_array().unwrap().len(), 32);
    let (summary, _) = indexed(&path).unwrap();
    let ocean = summary
        .channels
        .values()
        .find(|c| c.topic == "/ocean")
        .unwrap()
        .id;
    let counts = summary.stats.unwrap().channel_message_counts;
    assert_eq!(
        counts.get(&ocean),
        None,
        "--no-ocean-patch recorded a sea patch"
    );
}

#[test]
fn a_failed_write_stops_the_run_with_the_os_reason_and_its_summary() {
    // A file-size limit makes the kernel refuse a write past 200 KiB (EFBIG), as a full
    // disk would (ENOSPC); SIGXFSZ is ignored so that the write fails instead of killing.
    let (_scratch, path) = temp("efbig");
    let script = format!(
        "trap '' XFSZ; ulimit -f 200; exec '{}' run --duration 600 --quiet --out '{}' --force",
        env!("CARGO_BIN_EXE_aeolus"),
        path.display()
    );
    let output = Command::new("bash").args(["-c", &script]).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("File too large"), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(v["interrupted"], true);
    assert!(v["sim_time_s"].as_f64().unwrap() < 600.0, "it simulated on");
    let error = v["recording"]["error"].as_str().unwrap();
    assert!(error.contains("File too large"), "{error}");
    // The file is its last checkpoint: whole, with the frames the summary counts.
    let (summary, _) = indexed(&path).expect("readable after the failed write");
    let tf = summary
        .channels
        .values()
        .find(|c| c.topic == "/tf")
        .unwrap()
        .id;
    let on_disk = summary
        .stats
        .unwrap()
        .channel_message_counts
        .get(&tf)
        .copied()
        .unwrap_or(0);
    assert_eq!(Some(on_disk), v["recording"]["frames"].as_u64());
    assert!(std::fs::metadata(&path).unwrap().len() <= 200 * 1024);
}

#[test]
fn dev_null_is_a_valid_output_and_dev_full_says_why_it_fails() {
    let output = Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(["run", "--duration", "1", "--quiet", "--out", "/dev/null"])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let output = Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(["run", "--duration", "1", "--quiet", "--out", "/dev/full"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr.contains("No space left on device"), "{stderr}");
}

#[test]
fn ctrl_c_stops_an_evaluation_with_the_runs_done() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().join("out");
    let out = dir.to_str().unwrap();
    let child = spawn(&[
        "eval",
        "imazu",
        "--repeat",
        "20",
        "--pixels",
        "0",
        "--quiet",
        "--threads",
        "1",
        "--out",
        out,
    ]);
    let start = Instant::now();
    while !dir.exists() {
        assert!(start.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(2));
    signal(&child, "INT");
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["interrupted"], true);
    let runs = report["cases"].as_array().unwrap().len();
    assert!(runs < 22 * 20, "{runs} runs: it was not interrupted");
    assert!(
        std::fs::read_to_string(dir.join("report.md"))
            .unwrap()
            .contains("Interrupted")
    );
}
