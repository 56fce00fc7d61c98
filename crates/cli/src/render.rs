//! `aeolus render`: a scenario's camera frames as PNG files with their labels in COCO
//! format (`annotations.json`), and a video of them where ffmpeg is installed; one
//! folder of them a camera where several are asked for.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use aeolus_sim::frames::{FramesOptions, scenario_frames};
use aeolus_sim::render::CocoDataset;
use aeolus_sim::scenario_file::scenario_or_default;
use aeolus_sim::sensors::CameraSpec;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::png_file::write_png;

/// Options of `aeolus render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scenario TOML file. [default: the embedded crossing encounter]
    scenario: Option<PathBuf>,
    /// A camera, repeated for several (each drawn at every frame's instant, into a folder
    /// of its own under --out): a vessel's name for its forward camera; `chase:NAME` for
    /// one following it (30 m astern, 10 m up); `overview` for one over all the vessels,
    /// looking north 45° down from as near as keeps them all in the image
    /// (`overview:HEADING_DEG,TILT_DEG` to look another way); `fixed:X,Y,Z,HEADING_DEG,TILT_DEG`
    /// for a still one (m in the world frame; heading counterclockwise from east, tilt
    /// below the horizontal). [default: the scenario's `cameras`, or where it lists none
    /// the first vessel's forward camera]
    #[arg(long, value_name = "NAME")]
    camera: Vec<String>,
    /// Frames to render (fewer when the scenario ends first).
    #[arg(long, value_name = "N", default_value_t = 10)]
    frames: usize,
    /// Physics steps between frames (the first frame is at t = 0).
    #[arg(long, value_name = "K", default_value_t = 50)]
    every: u64,
    /// Output folder: frame_00000.png, … and annotations.json; with several cameras, a
    /// folder of them each, named after the camera (`chase:ego` → `chase_ego`).
    #[arg(long, value_name = "DIR", default_value = "frames")]
    out: PathBuf,
    /// Image width, pixels.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    width: u32,
    /// Image height, pixels.
    #[arg(long, value_name = "PX", default_value_t = 480)]
    height: u32,
    /// Horizontal field of view, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 90.0)]
    fov: f64,
    /// Also encode the frames as this video with ffmpeg (skipped, with a warning, where
    /// ffmpeg is not installed); with several cameras, one each, the camera's folder name
    /// added to the file's (`clip.mp4` → `clip_chase_ego.mp4`).
    #[arg(long, value_name = "OUT.mp4")]
    video: Option<PathBuf>,
    /// Seed of the run (overrides the scenario's).
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// What `aeolus render` prints.
#[derive(Debug, Serialize)]
struct RenderSummary {
    /// Frames rendered, each camera.
    frames: usize,
    /// Labels, all cameras.
    labels: usize,
    out: String,
    cameras: Vec<CameraSummary>,
    adapter: String,
    /// `--width` and `--height`: the size of every camera that has none of its own.
    width: u32,
    height: u32,
    /// Mean wall time of a frame's render and readback, ms (PNG encoding apart).
    ms_per_frame: f64,
    sim_time_s: f64,
    wall_time_s: f64,
    interrupted: bool,
}

/// One camera's part of the output.
#[derive(Debug, Serialize)]
struct CameraSummary {
    camera: String,
    /// Its images' size, pixels (a scenario's camera may have its own); 0 before a frame.
    width: u32,
    height: u32,
    out: String,
    annotations: String,
    labels: usize,
    video: Option<String>,
}

/// Where one camera's frames go, and their labels.
struct CameraOutput {
    name: String,
    dir: PathBuf,
    coco: CocoDataset,
}

/// A camera's folder name: its name with every character but letters, digits, `-` and
/// `.` made `_`.
fn folder_name(camera: &str) -> String {
    camera
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// `path` with `_suffix` before its extension.
fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let name = match path.extension() {
        Some(ext) => format!("{stem}_{suffix}.{}", ext.to_string_lossy()),
        None => format!("{stem}_{suffix}"),
    };
    path.with_file_name(name)
}

pub fn run(args: RenderArgs) -> CliResult {
    let (mut spec, base) = scenario_or_default(args.scenario.as_deref())?;
    if let Some(seed) = args.seed {
        spec.seed = seed;
    }
    if args.every == 0 {
        return Err("invalid --every 0: allowed ≥ 1 step".into());
    }
    let camera_spec = CameraSpec {
        width: args.width,
        height: args.height,
        fov_deg: args.fov,
        ..CameraSpec::default()
    };
    camera_spec
        .validate("camera")
        .map_err(|e| CliError::Usage(format!("{e} (--width, --height, --fov)")))?;
    let title = format!(
        "aeolus render of {}",
        args.scenario
            .as_ref()
            .map_or("the default scenario".into(), |p| p.display().to_string())
    );
    // The cameras named on the command line, or else the scenario's own (`cameras`).
    let chosen = aeolus_sim::frames::chosen_cameras(&args.camera, &spec);
    // One camera writes into --out itself, as it always has; several, a folder each.
    let mut outputs: Vec<CameraOutput> = if chosen.len() <= 1 {
        vec![CameraOutput {
            name: chosen.first().map_or("default", |c| c).to_owned(),
            dir: args.out.clone(),
            coco: CocoDataset::new(title.clone()),
        }]
    } else {
        chosen
            .iter()
            .map(|c| CameraOutput {
                name: (*c).to_owned(),
                dir: args.out.join(folder_name(c)),
                coco: CocoDataset::new(format!("{title}, camera {c}")),
            })
            .collect()
    };
    for (i, o) in outputs.iter().enumerate() {
        if let Some(other) = outputs[..i].iter().find(|p| p.dir == o.dir) {
            let (camera, once) = if args.camera.is_empty() {
                (format!("`cameras[{i}]` of the scenario"), "list")
            } else {
                ("--camera".to_owned(), "name")
            };
            return Err(CliError::Usage(format!(
                "invalid {camera}: `{}` would write into the folder of `{}`; {once} each camera once",
                o.name, other.name
            )));
        }
    }
    for o in &outputs {
        std::fs::create_dir_all(&o.dir)
            .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", o.dir.display())))?;
    }
    let total_steps = (spec.duration / spec.dt).round() as u64;
    let frames = args.frames.min((total_steps / args.every + 1) as usize);
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new((frames * outputs.len()) as u64).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames, {per_sec}, eta {eta}",
        )?)
    };
    let started = Instant::now();
    let mut write_error = None;
    // The cameras named, or none: then the scenario's own, each with its intrinsics.
    let named: Vec<&str> = args.camera.iter().map(String::as_str).collect();
    let options = FramesOptions {
        cameras: &named,
        spec: camera_spec,
        frames,
        every: args.every,
        stop: Some(crate::interrupt::stop_flag()),
    };
    let (run, makers) = scenario_frames(&spec, &base, &options, |world, camera, shot| {
        let output = &mut outputs[camera];
        let coco = &mut output.coco;
        let name = format!("frame_{:05}.png", coco.images.len());
        let picture = aeolus_sim::picture::Picture {
            width: shot.frame.width as usize,
            height: shot.frame.height as usize,
            rgb: shot.frame.rgb(),
        };
        if let Err(e) = write_png(&picture, &output.dir.join(&name)) {
            write_error = Some(e);
            return Err(aeolus_sim::SimError::invalid(
                "out",
                "a frame could not be written",
            ));
        }
        let image = coco.add_image(name, shot.frame.width, shot.frame.height, world.time);
        for (vessel, label) in &shot.labels {
            coco.add_label(
                image,
                label,
                &shot.frame,
                world.vessels[*vessel].name.clone(),
            );
        }
        bar.inc(1);
        Ok(())
    })
    .map_err(|e| match write_error.take() {
        Some(w) => CliError::from(w),
        None => CliError::from(e),
    })?;
    bar.finish_and_clear();
    let interrupted = run.interrupted;
    let fps = 1.0 / (args.every as f64 * spec.dt);
    let several = outputs.len() > 1;
    let mut cameras = Vec::with_capacity(outputs.len());
    for o in &outputs {
        // Written even when interrupted: the frames on disk keep their labels.
        let annotations = o.dir.join("annotations.json");
        std::fs::write(&annotations, serde_json::to_vec_pretty(&o.coco)?).map_err(|e| {
            CliError::Usage(format!("cannot write `{}`: {e}", annotations.display()))
        })?;
        let video = match &args.video {
            Some(path) if !o.coco.images.is_empty() => {
                let path = if several {
                    with_suffix(path, &folder_name(&o.name))
                } else {
                    path.clone()
                };
                encode_video(&o.dir, &path, fps)
            }
            _ => None,
        };
        let first = o.coco.images.first();
        cameras.push(CameraSummary {
            camera: o.name.clone(),
            width: first.map_or(0, |i| i.width),
            height: first.map_or(0, |i| i.height),
            out: o.dir.display().to_string(),
            annotations: annotations.display().to_string(),
            labels: o.coco.annotations.len(),
            video,
        });
    }
    let summary = RenderSummary {
        frames: run.frames,
        labels: cameras.iter().map(|c| c.labels).sum(),
        out: args.out.display().to_string(),
        cameras,
        adapter: makers.adapter().to_string(),
        width: args.width,
        height: args.height,
        ms_per_frame: {
            let t = makers.timings();
            if t.frames > 0 {
                1e3 * (t.geometry_s + t.gpu_s + t.precipitation_s) / t.frames as f64
            } else {
                0.0
            }
        },
        sim_time_s: run.sim_time_s,
        wall_time_s: started.elapsed().as_secs_f64(),
        interrupted,
    };
    println!("{}", serde_json::to_string_pretty(&summary)?);
    if interrupted {
        return Err(CliError::Interrupted(format!(
            "stopped at {:.2} s after {} frames",
            run.sim_time_s, summary.frames
        )));
    }
    Ok(())
}

/// Encodes `dir`'s frames as the video `path` at `fps` with ffmpeg; `None` (with a
/// warning) where ffmpeg is missing or fails.
fn encode_video(dir: &Path, path: &Path, fps: f64) -> Option<String> {
    let status = std::process::Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate"])
        .arg(format!("{fps}"))
        .arg("-i")
        .arg(dir.join("frame_%05d.png"))
        .args([
            "-pix_fmt",
            "yuv420p",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        ])
        .arg(path)
        .status();
    match status {
        Ok(s) if s.success() => Some(path.display().to_string()),
        Ok(s) => {
            eprintln!(
                "warning: ffmpeg failed ({s}); the frames are in {}",
                dir.display()
            );
            None
        }
        Err(e) => {
            eprintln!(
                "warning: no video: ffmpeg could not be run ({e}); the frames are in {}",
                dir.display()
            );
            None
        }
    }
}
