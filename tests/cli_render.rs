//! End-to-end tests of `aeolus render`: the frames and their COCO labels, the boxes
//! against the projection of the hull at its start pose, the masks against the areas, and
//! the errors. (Rendered on Mesa's software Vulkan where there is no GPU.)

use std::path::Path;
use std::process::Command;

use aeolus_hull::Vessel;
use aeolus_sim::render::hull_box;
use aeolus_sim::sensors::{CameraPose, CameraSpec};
use glam::{DQuat, DVec3};

fn aeolus(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_aeolus"))
        .args(args)
        .output()
        .expect("the aeolus binary runs")
}

/// `aeolus render SCENARIO FLAGS... --out OUT --quiet`, which must succeed: its JSON
/// summary.
fn render(scenario: &str, out: &Path, flags: &[&str]) -> serde_json::Value {
    let mut args = vec!["render", scenario];
    args.extend(flags);
    args.extend(["--out", out.to_str().unwrap(), "--quiet"]);
    let run = aeolus(&args);
    assert!(
        run.status.success(),
        "{flags:?}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    serde_json::from_slice(&run.stdout).unwrap()
}

/// Two motorboats meeting head-on on still water, 200 m apart.
const HEAD_ON: &str = r#"
seed = 3
dt = 0.02
duration = 4.0

[[vessels]]
name = "ego"
vessel = "motorboat"
start = { x = -100.0, y = 20.0, z = -0.45, heading_deg = 0.0, speed = 5.0 }
controller = { kind = "autopilot", speed = 5.0 }
waypoints = [[300.0, 20.0]]

[[vessels]]
name = "target"
vessel = "motorboat"
start = { x = 100.0, y = 20.0, z = -0.45, heading_deg = 180.0, speed = 5.0 }
controller = { kind = "autopilot", speed = 5.0 }
waypoints = [[-300.0, 20.0]]
"#;

fn scenario(dir: &Path) -> String {
    let path = dir.join("head_on.toml");
    std::fs::write(&path, HEAD_ON).unwrap();
    path.display().to_string()
}

/// A scratch directory, removed when dropped, and its path.
fn temp() -> (tempfile::TempDir, std::path::PathBuf) {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    (scratch, dir)
}

/// The output folder of each camera in `aeolus render`'s summary, in order.
fn camera_folders(summary: &serde_json::Value) -> Vec<String> {
    summary["cameras"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["out"].as_str().unwrap().to_owned())
        .collect()
}

/// Decodes COCO's uncompressed RLE: the number of pixels set.
fn rle_pixels(counts: &[serde_json::Value]) -> u64 {
    counts
        .iter()
        .skip(1)
        .step_by(2)
        .map(|c| c.as_u64().unwrap())
        .sum()
}

#[test]
fn frames_come_with_coco_boxes_that_match_the_projected_hull() {
    let (_scratch, dir) = temp();
    let out = dir.join("frames");
    let summary = render(
        &scenario(&dir),
        &out,
        &[
            "--frames", "3", "--every", "50", "--width", "320", "--height", "240", "--fov", "40",
        ],
    );
    assert_eq!(summary["frames"], 3);
    let coco: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("annotations.json")).unwrap()).unwrap();
    let images = coco["images"].as_array().unwrap();
    assert_eq!(images.len(), 3);
    for (k, image) in images.iter().enumerate() {
        let file = out.join(image["file_name"].as_str().unwrap());
        assert_eq!(png_size(&file), (320, 240));
        assert!((image["sim_time_s"].as_f64().unwrap() - k as f64).abs() < 1e-9);
    }
    assert_eq!(coco["categories"][0]["name"], "boat");
    let annotations = coco["annotations"].as_array().unwrap();
    // The target, dead ahead in every frame (the ego's own hull is not labelled).
    assert_eq!(annotations.len(), 3, "{annotations:?}");
    for a in annotations {
        assert_eq!(a["vessel"], "target");
        assert_eq!(a["category_id"], 9);
        let seg = &a["segmentation"];
        assert_eq!(seg["size"], serde_json::json!([240, 320]));
        let counts = seg["counts"].as_array().unwrap();
        let total: u64 = counts.iter().map(|c| c.as_u64().unwrap()).sum();
        assert_eq!(total, 320 * 240);
        assert_eq!(rle_pixels(counts), a["area"].as_f64().unwrap() as u64);
        assert!(a["area"].as_f64().unwrap() > 0.0);
    }
    // Frame 0 is the start: the box is the projection of the target's hull at its start
    // pose from the ego's forward camera.
    let hull = Vessel::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/hulls/motorboat.toml"),
    )
    .unwrap();
    let spec = CameraSpec {
        width: 320,
        height: 240,
        fov_deg: 40.0,
        ..CameraSpec::default()
    };
    let f32_exact = |v: f64| f64::from(v as f32);
    let ego_cog = DVec3::new(-100.0, 20.0, f32_exact(-0.45)) + hull.cog;
    let camera = CameraPose::mounted(&spec, ego_cog, 0.0);
    let turn = DQuat::from_rotation_z(std::f64::consts::PI);
    let target: Vec<DVec3> = hull
        .mesh
        .vertices
        .iter()
        .map(|&v| DVec3::new(100.0, 20.0, f32_exact(-0.45)) + turn * v)
        .collect();
    let expected = hull_box(&spec, &camera, &target, &hull.mesh.triangles, Some(0.0)).unwrap();
    let b: Vec<f64> = annotations[0]["bbox"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let want = [
        expected.min.x,
        expected.min.y,
        expected.max.x - expected.min.x,
        expected.max.y - expected.min.y,
    ];
    for k in 0..4 {
        assert!(
            (b[k] - want[k]).abs() < 0.01,
            "box {b:?}, projected {want:?}"
        );
    }
    // Head-on and centred: the box straddles the image's middle column.
    assert!(b[0] < 160.0 && b[0] + b[2] > 160.0);
}

#[test]
fn a_chase_camera_labels_the_vessel_it_follows() {
    let (_scratch, dir) = temp();
    let out = dir.join("frames");
    render(
        &scenario(&dir),
        &out,
        &[
            "--camera",
            "chase:ego",
            "--frames",
            "1",
            "--width",
            "160",
            "--height",
            "120",
        ],
    );
    let coco: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("annotations.json")).unwrap()).unwrap();
    let names: Vec<&str> = coco["annotations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["vessel"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"ego"), "{names:?}");
}

#[test]
fn bad_render_options_are_named() {
    let (_scratch, dir) = temp();
    let path = scenario(&dir);
    let out = dir.join("frames");
    for (flags, message) in [
        (vec!["--camera", "nobody"], "no such vessel"),
        (vec!["--camera", "chase:nobody"], "no such vessel"),
        (vec!["--camera", "fixed:1,2"], "2 numbers, 5 wanted"),
        (
            vec!["--camera", "fixed:1,2,3,0,x"],
            "`x` is not a finite number",
        ),
        (vec!["--camera", "fixed:0,0,10,0,95"], "allowed [-90, 90]"),
        (vec!["--camera", "overview:0,0"], "allowed (0, 90]"),
        (
            vec!["--camera", "ego", "--camera", "ego"],
            "name each camera once",
        ),
        (vec!["--every", "0"], "--every"),
        (vec!["--fov", "0"], "fov_deg"),
        (vec!["--width", "0"], "width"),
    ] {
        let mut args = vec![
            "render",
            path.as_str(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ];
        args.extend(flags.iter());
        let run = aeolus(&args);
        assert_eq!(run.status.code(), Some(2), "{flags:?}");
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(stderr.contains(message), "{flags:?}: {stderr}");
    }
}

#[test]
fn the_dataset_follows_the_curriculum_into_three_coco_splits() {
    let (_scratch, dir) = temp();
    let run = aeolus(&[
        "dataset",
        "--limit",
        "6",
        "--vessels",
        "motorboat,workboat",
        "--width",
        "160",
        "--height",
        "120",
        "--seed",
        "2",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(summary["images"], 6);
    let mut shots = Vec::new();
    for split in ["train", "val", "test"] {
        let path = dir.join("annotations").join(format!("{split}.json"));
        let coco: serde_json::Value =
            serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        for image in coco["images"].as_array().unwrap() {
            let shot = &image["shot"];
            assert_eq!(shot["split"], split);
            assert!(dir.join(image["file_name"].as_str().unwrap()).exists());
            // Dawn, Beaufort 1, 5 lengths off at 5°: the vessel is seen, its box about
            // the image's centre (the camera is tilted onto it).
            let boxes: Vec<&serde_json::Value> = coco["annotations"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|a| a["image_id"] == image["id"])
                .collect();
            assert_eq!(boxes.len(), 1, "{shot}");
            let b = &boxes[0]["bbox"];
            let centre = [
                b[0].as_f64().unwrap() + 0.5 * b[2].as_f64().unwrap(),
                b[1].as_f64().unwrap() + 0.5 * b[3].as_f64().unwrap(),
            ];
            assert!(
                (centre[0] - 80.0).abs() < 12.0 && (centre[1] - 60.0).abs() < 12.0,
                "{centre:?}"
            );
            assert_eq!(boxes[0]["vessel"], shot["vessel"]);
            shots.push(shot.clone());
        }
    }
    shots.sort_by_key(|s| s["index"].as_u64().unwrap());
    let order: Vec<(String, f64)> = shots
        .iter()
        .map(|s| {
            (
                s["vessel"].as_str().unwrap().to_string(),
                s["azimuth_deg"].as_f64().unwrap(),
            )
        })
        .collect();
    let expected: Vec<(String, f64)> = [0.0, 45.0, 90.0]
        .iter()
        .flat_map(|&a| [("motorboat".to_string(), a), ("workboat".to_string(), a)])
        .collect();
    assert_eq!(order, expected);
    for s in &shots {
        assert_eq!(s["condition"], "dawn");
        assert_eq!(s["beaufort"], 1.0);
        assert_eq!(s["distance_lengths"], 5.0);
    }
}

/// Frame 0 of `scenario` (TOML text) at 320 × 240 through a 40° lens: its RGB bytes and
/// its number of labels.
fn first_frame(dir: &Path, name: &str, scenario: &str) -> (Vec<u8>, usize) {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, scenario).unwrap();
    let out = dir.join(name);
    render(
        path.to_str().unwrap(),
        &out,
        &[
            "--frames", "1", "--width", "320", "--height", "240", "--fov", "40",
        ],
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(out.join("frame_00000.png")).unwrap(),
    ));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    reader.next_frame(&mut rgb).unwrap();
    let coco: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("annotations.json")).unwrap()).unwrap();
    (rgb, coco["annotations"].as_array().unwrap().len())
}

#[test]
fn at_night_a_vessel_is_seen_by_its_navigation_lights() {
    let (_scratch, dir) = temp();
    let mean = |rgb: &[u8]| rgb.iter().map(|&c| f64::from(c)).sum::<f64>() / rgb.len() as f64;
    let (day, _) = first_frame(&dir, "day", HEAD_ON);
    let (night, labels) = first_frame(
        &dir,
        "night",
        &format!("{HEAD_ON}\n[weather]\ntime_of_day = 0.5\n"),
    );
    // The night is darker than the day; the lamps are what shines in it — the target
    // meets us head-on, so both its sidelights face the camera.
    assert!(
        mean(&night) < 0.5 * mean(&day),
        "night {}, day {}",
        mean(&night),
        mean(&day)
    );
    let pixels: Vec<&[u8]> = night.chunks_exact(3).collect();
    assert!(
        pixels.iter().any(|p| p[0] > 200 && p[1] < 120),
        "no red sidelight"
    );
    assert!(
        pixels.iter().any(|p| p[1] > 200 && p[0] < 120),
        "no green sidelight"
    );
    assert!(
        !day.chunks_exact(3).any(|p| p[0] > 200 && p[1] < 120),
        "a red lamp by day"
    );
    assert_eq!(labels, 1);
}

/// The vessel names of each image's labels in a COCO file, and whether any is truncated.
fn labelled(coco: &serde_json::Value) -> Vec<(Vec<String>, bool)> {
    coco["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|image| {
            let of_image: Vec<&serde_json::Value> = coco["annotations"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|a| a["image_id"] == image["id"])
                .collect();
            let mut names: Vec<String> = of_image
                .iter()
                .map(|a| a["vessel"].as_str().unwrap().to_string())
                .collect();
            names.sort();
            let truncated = of_image.iter().any(|a| a["truncated"] == true);
            (names, truncated)
        })
        .collect()
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn several_cameras_draw_the_same_instants_into_folders_of_their_own() {
    let (_scratch, dir) = temp();
    let path = scenario(&dir);
    let render = |out: &Path, cameras: &[&str]| {
        let mut flags = vec![
            "--frames", "2", "--every", "100", "--width", "160", "--height", "120",
        ];
        for c in cameras {
            flags.extend(["--camera", c]);
        }
        render(&path, out, &flags)
    };
    let alone = dir.join("alone");
    render(&alone, &["ego"]);
    let all = dir.join("all");
    // A still camera 150 m south of the meeting point, 40 m up, looking north 15° down.
    let fixed = "fixed:0,-150,40,90,15";
    let summary = render(&all, &["ego", "overview", fixed]);
    let folders = camera_folders(&summary);
    let expected: Vec<String> = ["ego", "overview", "fixed_0_-150_40_90_15"]
        .iter()
        .map(|f| all.join(f).display().to_string())
        .collect();
    assert_eq!(folders, expected);
    assert_eq!(summary["frames"], 2);
    // The ego camera draws the same frames beside the others as alone, bit for bit.
    for frame in ["frame_00000.png", "frame_00001.png"] {
        assert_eq!(
            std::fs::read(alone.join(frame)).unwrap(),
            std::fs::read(all.join("ego").join(frame)).unwrap(),
            "{frame}"
        );
    }
    // The overview sees both vessels whole in every frame: it is placed to.
    let both = vec!["ego".to_string(), "target".to_string()];
    let overview = read_json(&all.join("overview/annotations.json"));
    assert_eq!(labelled(&overview), vec![(both.clone(), false); 2]);
    // The still camera sees both, and them move between its frames (2 s at 5 m/s each).
    let still = read_json(&all.join("fixed_0_-150_40_90_15/annotations.json"));
    assert_eq!(labelled(&still).len(), 2);
    assert!(labelled(&still).iter().all(|(names, _)| *names == both));
    let ego_box = |image: u64| -> Vec<f64> {
        still["annotations"]
            .as_array()
            .unwrap()
            .iter()
            .find(|a| a["image_id"] == image && a["vessel"] == "ego")
            .unwrap()["bbox"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let ids: Vec<u64> = still["images"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["id"].as_u64().unwrap())
        .collect();
    // The ego heads east, so its box moves right in a camera looking north.
    assert!(ego_box(ids[1])[0] > ego_box(ids[0])[0] + 1.0);
}

#[test]
fn a_scenario_names_its_own_cameras_and_the_command_line_replaces_them() {
    let (_scratch, dir) = temp();
    let listed = dir.join("listed.toml");
    std::fs::write(
        &listed,
        format!("cameras = [\"overview\", \"chase:ego\"]\n{HEAD_ON}"),
    )
    .unwrap();
    let flags = ["--frames", "1", "--width", "160", "--height", "120"];
    // Without --camera, the scenario's two, as if named on the command line.
    let from_file = dir.join("from_file");
    let summary = render(listed.to_str().unwrap(), &from_file, &flags);
    let folders = camera_folders(&summary);
    let expected: Vec<String> = ["overview", "chase_ego"]
        .iter()
        .map(|f| from_file.join(f).display().to_string())
        .collect();
    assert_eq!(folders, expected);
    let from_flags = dir.join("from_flags");
    let mut named = flags.to_vec();
    named.extend(["--camera", "overview", "--camera", "chase:ego"]);
    render(&scenario(&dir), &from_flags, &named);
    for folder in ["overview", "chase_ego"] {
        let frame = |root: &Path| std::fs::read(root.join(folder).join("frame_00000.png")).unwrap();
        assert_eq!(frame(&from_file), frame(&from_flags), "{folder}");
    }
    // --camera replaces them: one camera, into --out itself.
    let replaced = dir.join("replaced");
    let mut one = flags.to_vec();
    one.extend(["--camera", "ego"]);
    let summary = render(listed.to_str().unwrap(), &replaced, &one);
    assert_eq!(summary["cameras"].as_array().unwrap().len(), 1);
    assert!(replaced.join("frame_00000.png").exists());
    // A bad entry is named by its index, even where --camera replaces the list.
    for (cameras, message) in [
        ("[\"ego\", \"nobody\"]", "cameras[1]"),
        ("[\"overview\", \"overview\"]", "list each camera once"),
    ] {
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, format!("cameras = {cameras}\n{HEAD_ON}")).unwrap();
        let out = dir.join("bad");
        for extra in [&[][..], &["--camera", "ego"][..]] {
            let mut args = vec!["render", bad.to_str().unwrap(), "--quiet"];
            args.extend(["--out", out.to_str().unwrap()]);
            args.extend(extra);
            let run = aeolus(&args);
            assert_eq!(run.status.code(), Some(2), "{cameras} {extra:?}");
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(stderr.contains(message), "{cameras}: {stderr}");
        }
    }
}

/// The size of a PNG file, pixels.
fn png_size(file: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(file).unwrap()));
    let info = decoder.read_info().unwrap().info().clone();
    (info.width, info.height)
}

#[test]
fn a_scenarios_camera_may_have_its_own_size_and_field_of_view() {
    let (_scratch, dir) = temp();
    let listed = dir.join("sized.toml");
    std::fs::write(
        &listed,
        format!(
            "cameras = [{{ camera = \"overview\", width = 96, height = 64, fov_deg = 50.0 }}, \"chase:ego\"]\n{HEAD_ON}"
        ),
    )
    .unwrap();
    let flags = ["--frames", "1", "--width", "160", "--height", "120"];
    let out = dir.join("sized");
    let summary = render(listed.to_str().unwrap(), &out, &flags);
    let sizes: Vec<(u64, u64)> = summary["cameras"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["width"].as_u64().unwrap(), c["height"].as_u64().unwrap()))
        .collect();
    assert_eq!(sizes, [(96, 64), (160, 120)]);
    assert_eq!(png_size(&out.join("overview/frame_00000.png")), (96, 64));
    assert_eq!(png_size(&out.join("chase_ego/frame_00000.png")), (160, 120));
    // The same pixels as that camera drawn alone with those intrinsics on the command
    // line: its own rasteriser, nothing shared with the other camera's.
    let alone = dir.join("alone");
    render(
        &scenario(&dir),
        &alone,
        &[
            "--frames", "1", "--width", "96", "--height", "64", "--fov", "50", "--camera",
            "overview",
        ],
    );
    assert_eq!(
        std::fs::read(out.join("overview/frame_00000.png")).unwrap(),
        std::fs::read(alone.join("frame_00000.png")).unwrap()
    );
    // Intrinsics out of range are named by the entry.
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        format!("cameras = [\"ego\", {{ camera = \"overview\", width = 4 }}]\n{HEAD_ON}"),
    )
    .unwrap();
    let bad_out = dir.join("bad");
    let run = aeolus(&[
        "render",
        bad.to_str().unwrap(),
        "--quiet",
        "--out",
        bad_out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("cameras[1].width"), "{stderr}");
}
