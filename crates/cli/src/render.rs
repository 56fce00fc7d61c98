//! `aeolus render`: a scenario's camera frames as PNG files with their labels in COCO
//! format (`annotations.json`), and a video of them where ffmpeg is installed.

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
    /// The camera: a vessel's name for its forward camera, or `chase:NAME` for a camera
    /// following it (30 m astern, 10 m up). [default: the first vessel's forward camera]
    #[arg(long, value_name = "NAME")]
    camera: Option<String>,
    /// Frames to render (fewer when the scenario ends first).
    #[arg(long, value_name = "N", default_value_t = 10)]
    frames: usize,
    /// Physics steps between frames (the first frame is at t = 0).
    #[arg(long, value_name = "K", default_value_t = 50)]
    every: u64,
    /// Output folder: frame_00000.png, … and annotations.json.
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
    /// ffmpeg is not installed).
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
    frames: usize,
    labels: usize,
    out: String,
    annotations: String,
    video: Option<String>,
    adapter: String,
    width: u32,
    height: u32,
    /// Mean wall time of a frame's render and readback, ms (PNG encoding apart).
    ms_per_frame: f64,
    sim_time_s: f64,
    wall_time_s: f64,
    interrupted: bool,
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
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", args.out.display())))?;
    let total_steps = (spec.duration / spec.dt).round() as u64;
    let frames = args.frames.min((total_steps / args.every + 1) as usize);
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(frames as u64).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames, {per_sec}, eta {eta}",
        )?)
    };
    let mut coco = CocoDataset::new(format!(
        "aeolus render of {}",
        args.scenario
            .as_ref()
            .map_or("the default scenario".into(), |p| p.display().to_string())
    ));
    let started = Instant::now();
    let mut write_error = None;
    let options = FramesOptions {
        camera: args.camera.as_deref(),
        spec: camera_spec,
        frames,
        every: args.every,
        stop: Some(crate::interrupt::stop_flag()),
    };
    let (run, maker) = scenario_frames(&spec, &base, &options, |world, shot| {
        let name = format!("frame_{:05}.png", coco.images.len());
        let picture = aeolus_sim::picture::Picture {
            width: shot.frame.width as usize,
            height: shot.frame.height as usize,
            rgb: shot.frame.rgb(),
        };
        if let Err(e) = write_png(&picture, &args.out.join(&name)) {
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
    let annotations = args.out.join("annotations.json");
    std::fs::write(&annotations, serde_json::to_vec_pretty(&coco)?)
        .map_err(|e| CliError::Usage(format!("cannot write `{}`: {e}", annotations.display())))?;
    let done = coco.images.len();
    let video = match &args.video {
        Some(path) if done > 0 => {
            encode_video(&args.out, path, 1.0 / (args.every as f64 * spec.dt))
        }
        _ => None,
    };
    let summary = RenderSummary {
        frames: done,
        labels: coco.annotations.len(),
        out: args.out.display().to_string(),
        annotations: annotations.display().to_string(),
        video,
        adapter: maker.adapter().to_string(),
        width: args.width,
        height: args.height,
        ms_per_frame: {
            let t = maker.timings();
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
            "stopped at {:.2} s after {done} frames",
            run.sim_time_s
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
