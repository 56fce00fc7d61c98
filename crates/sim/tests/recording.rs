//! MCAP recordings read back with the mcap crate: channels, schemas, counts, timestamps;
//! an interrupted run still leaves a readable file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

use aeolus_sim::run::{RunOptions, run_scenario_with};
use aeolus_sim::scenario_file::load_scenario;

fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/scenarios")
        .join(name)
}

/// One message read back: topic, schema name, encoding, log time (ns), payload.
type Recorded = (String, Option<String>, String, u64, Vec<u8>);

fn read(path: &Path) -> Vec<Recorded> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (
                m.channel.topic.clone(),
                m.channel.schema.as_ref().map(|s| s.name.clone()),
                m.channel.message_encoding.clone(),
                m.log_time,
                m.data.to_vec(),
            )
        })
        .collect()
}

#[test]
fn a_recording_has_every_channel_with_its_schema_and_count() {
    let mut spec = load_scenario(&scenario("islands.toml")).unwrap();
    spec.duration = 2.0;
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join("rec.mcap");
    let options = RunOptions {
        record: Some(&path),
        stop: None,
    };
    let (_, summary) = run_scenario_with(&spec, Path::new("."), &options, |_, _| {}).unwrap();
    // 100 steps recorded every 5th, plus the initial frame.
    assert_eq!(summary.recording.as_ref().unwrap().frames, 21);
    let messages = read(&path);
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for (topic, schema, encoding, _, _) in &messages {
        *counts.entry(topic.clone()).or_default() += 1;
        let expected = match topic.as_str() {
            "/tf" => Some("foxglove.FrameTransforms"),
            "/scene" | "/ocean" => Some("foxglove.SceneUpdate"),
            t if t.starts_with("/vessels/") => Some("aeolus.VesselState"),
            other => panic!("unexpected topic {other}"),
        };
        assert_eq!(schema.as_deref(), expected, "{topic}");
        let enc = if topic.starts_with("/vessels/") {
            "json"
        } else {
            "protobuf"
        };
        assert_eq!(encoding, enc, "{topic}");
    }
    assert_eq!(counts["/tf"], 21);
    assert_eq!(counts["/scene"], 1);
    assert_eq!(counts["/ocean"], 3);
    for name in ["ego", "north", "east", "west"] {
        assert_eq!(counts[&format!("/vessels/{name}/state")], 21, "{name}");
    }
    // Times are simulation time: 0 to 2 s in 0.1 s frames, in order per topic.
    let tf: Vec<u64> = messages
        .iter()
        .filter(|m| m.0 == "/tf")
        .map(|m| m.3)
        .collect();
    assert_eq!(tf.first(), Some(&0));
    assert!((*tf.last().unwrap() as f64 - 2e9).abs() < 1e3, "{tf:?}");
    assert!(
        tf.windows(2)
            .all(|w| (w[1] - w[0]) as f64 > 0.99e8 && ((w[1] - w[0]) as f64) < 1.01e8)
    );
    // The JSON series parse and carry the plotted fields.
    let state = messages
        .iter()
        .find(|m| m.0 == "/vessels/ego/state")
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&state.4).unwrap();
    for key in [
        "speed_m_s",
        "heading_deg",
        "roll_deg",
        "pitch_deg",
        "heave_m",
        "thrust",
        "steering",
        "collision",
    ] {
        assert!(!v[key].is_null(), "{key} missing in {v}");
    }
}

#[test]
fn an_interrupted_run_leaves_a_readable_recording() {
    let spec = load_scenario(&scenario("head_on.toml")).unwrap();
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join("stop.mcap");
    let stop = AtomicBool::new(false);
    let options = RunOptions {
        record: Some(&path),
        stop: Some(&stop),
    };
    let (world, summary) = run_scenario_with(&spec, Path::new("."), &options, |step, _| {
        if step == 30 {
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    })
    .unwrap();
    assert!(summary.interrupted);
    assert_eq!(world.steps, 30);
    let messages = read(&path);
    assert_eq!(messages.iter().filter(|m| m.0 == "/tf").count(), 7);
}

#[test]
fn the_layout_names_recorded_topics() {
    let layout = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/foxglove/aeolus.json"),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&layout).unwrap();
    let text = v.to_string();
    for topic in ["/scene", "/ocean", "/vessels/ego/state"] {
        assert!(text.contains(topic), "the layout does not show {topic}");
    }
}

#[test]
fn states_carry_the_course_over_ground_and_the_ocean_patch_can_be_left_out() {
    let mut spec = load_scenario(&scenario("head_on.toml")).unwrap();
    spec.duration = 2.0;
    spec.recording.ocean = false;
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join("rec-lean.mcap");
    let options = RunOptions {
        record: Some(&path),
        stop: None,
    };
    run_scenario_with(&spec, Path::new("."), &options, |_, _| {}).unwrap();
    let messages = read(&path);
    assert!(
        messages.iter().all(|m| m.0 != "/ocean"),
        "an ocean patch was recorded"
    );
    let states: Vec<serde_json::Value> = messages
        .iter()
        .filter(|m| m.0.starts_with("/vessels/"))
        .map(|m| serde_json::from_slice(&m.4).unwrap())
        .collect();
    assert!(!states.is_empty());
    for s in &states {
        // Under way, the course over ground is within a few degrees of the heading.
        let (course, heading) = (
            s["course_deg"].as_f64().unwrap(),
            s["heading_deg"].as_f64().unwrap(),
        );
        let diff = (course - heading + 540.0).rem_euclid(360.0) - 180.0;
        assert!(diff.abs() < 10.0, "course {course}° vs heading {heading}°");
    }
}

/// The summary a seeking reader finds at the end of `bytes`, and the messages it reaches
/// through the summary's chunk indexes.
fn indexed(bytes: &[u8]) -> (mcap::Summary, usize) {
    let summary = mcap::Summary::read(bytes)
        .expect("the file ends in a footer and a summary")
        .expect("the file has a summary");
    let mut messages = 0;
    for chunk in &summary.chunk_indexes {
        messages += summary.stream_chunk(bytes, chunk).unwrap().count();
    }
    (summary, messages)
}

#[test]
fn a_recording_is_whole_on_disk_at_every_checkpoint_before_it_is_finished() {
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join("ckpt.mcap");
    let mut file = aeolus_sim::recording::McapFile::create(&path).unwrap();
    // Created: already a valid, empty recording.
    let (summary, n) = indexed(&std::fs::read(&path).unwrap());
    assert_eq!((summary.chunk_indexes.len(), n), (0, 0));
    let schema = file.add_schema("test.Count", "jsonschema", b"{}").unwrap();
    let channel = file.add_channel(schema, "/count", "json").unwrap();
    let write = |file: &mut aeolus_sim::recording::McapFile, range: std::ops::Range<u64>| {
        for k in range {
            file.write(channel, k * 1_000_000, format!("{{\"k\":{k}}}").as_bytes())
                .unwrap();
        }
    };
    write(&mut file, 0..100);
    file.checkpoint().unwrap();
    // What a kill -9 now would leave: the bytes on disk, unfinished.
    let (summary, n) = indexed(&std::fs::read(&path).unwrap());
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!((n, stats.message_count), (100, 100));
    assert_eq!(stats.channel_message_counts[&channel], 100);
    assert_eq!(
        (stats.message_start_time, stats.message_end_time),
        (0, 99_000_000)
    );
    assert_eq!(summary.channels[&channel].topic, "/count");
    // Messages after the last checkpoint are not yet on disk; the file is still whole.
    write(&mut file, 100..150);
    assert_eq!(indexed(&std::fs::read(&path).unwrap()).1, 100);
    file.checkpoint().unwrap();
    let (summary, n) = indexed(&std::fs::read(&path).unwrap());
    assert_eq!((n, summary.chunk_indexes.len()), (150, 2));
    // The linear reader agrees, message for message, in order.
    let bytes = std::fs::read(&path).unwrap();
    let ks: Vec<u64> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap().log_time / 1_000_000)
        .collect();
    assert_eq!(ks, (0..150).collect::<Vec<_>>());
    // Finished: the mcap crate's own summary, with the same messages.
    write(&mut file, 150..160);
    file.finish().unwrap();
    let (summary, n) = indexed(&std::fs::read(&path).unwrap());
    assert_eq!((n, summary.stats.unwrap().message_count), (160, 160));
}
