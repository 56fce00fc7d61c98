//! `aeolus dataset`: the paper's synthetic detection dataset (its Fig. 5 curriculum) as PNG
//! images with COCO labels, split into train, validation and test sets.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use aeolus_sim::dataset::{DatasetMaker, builtin_names};
use aeolus_sim::render::{CocoDataset, Split, paper_curriculum};
use aeolus_sim::sensors::CameraSpec;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use crate::error::{CliError, CliResult};
use crate::png_file::write_png;

/// Options of `aeolus dataset`.
#[derive(Debug, Args)]
pub struct DatasetArgs {
    /// The schedule: `paper` (azimuth every 45°, inclination 5° and 25°, 5, 20 and 50
    /// hull lengths, Beaufort 1, 3, 6.5 and 9, dawn, midday and evening, then fog, rain,
    /// snow and night; every built-in vessel).
    #[arg(long, default_value = "paper")]
    curriculum: String,
    /// Output folder: images/, annotations/{train,val,test}.json.
    #[arg(long, value_name = "DIR", default_value = "dataset")]
    out: PathBuf,
    /// Seed of the vessels' headings, the seas' times, the rain and the split.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Render only the first N shots of the schedule (its splits stay the full run's).
    #[arg(long, value_name = "N")]
    limit: Option<usize>,
    /// Built-in vessels to show, comma-separated. [default: all of them]
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    vessels: Option<Vec<String>>,
    /// Image width, pixels.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    width: u32,
    /// Image height, pixels.
    #[arg(long, value_name = "PX", default_value_t = 480)]
    height: u32,
    /// Horizontal field of view, degrees.
    #[arg(long, value_name = "DEG", default_value_t = 60.0)]
    fov: f64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Debug, Serialize)]
struct DatasetSummary {
    images: usize,
    labels: usize,
    /// Images per split, in the order train, val, test.
    splits: [usize; 3],
    out: String,
    adapter: String,
    images_per_minute: f64,
    wall_time_s: f64,
    interrupted: bool,
}

pub fn run(args: DatasetArgs) -> CliResult {
    if args.curriculum != "paper" {
        return Err(CliError::Usage(format!(
            "--curriculum {}: allowed `paper`",
            args.curriculum
        )));
    }
    let vessels = args.vessels.clone().unwrap_or_else(builtin_names);
    let spec = CameraSpec {
        width: args.width,
        height: args.height,
        fov_deg: args.fov,
        ..CameraSpec::default()
    };
    spec.validate("camera")
        .map_err(|e| CliError::Usage(format!("{e} (--width, --height, --fov)")))?;
    let mut maker = DatasetMaker::new(&vessels, &spec)?;
    let shots = paper_curriculum(&vessels, args.seed);
    let count = args.limit.unwrap_or(shots.len()).min(shots.len());
    let images = args.out.join("images");
    let annotations = args.out.join("annotations");
    for dir in [&images, &annotations] {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::Usage(format!("cannot create `{}`: {e}", dir.display())))?;
    }
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(count as u64).with_style(ProgressStyle::with_template(
            "{bar:40} {pos}/{len} images, {per_sec}, eta {eta}",
        )?)
    };
    let describe = |split: Split| {
        CocoDataset::new(format!(
            "aeolus dataset --curriculum paper --seed {}: the {} set",
            args.seed,
            split.name()
        ))
    };
    let mut sets = [Split::Train, Split::Val, Split::Test].map(describe);
    let stop = crate::interrupt::stop_flag();
    let started = Instant::now();
    let mut interrupted = false;
    for shot in &shots[..count] {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            interrupted = true;
            break;
        }
        let (frame, labels) = maker.render(shot)?;
        let name = format!("images/{:06}.png", shot.index);
        let picture = aeolus_sim::picture::Picture {
            width: frame.width as usize,
            height: frame.height as usize,
            rgb: frame.rgb(),
        };
        write_png(&picture, &args.out.join(&name))?;
        let set = &mut sets[shot.split as usize];
        let image = set.add_image(name, frame.width, frame.height, shot.sea_time);
        set.images.last_mut().expect("just added").shot = Some(shot.clone());
        for label in &labels {
            set.add_label(image, label, &frame, shot.vessel.clone());
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    for (set, split) in sets.iter().zip([Split::Train, Split::Val, Split::Test]) {
        let path = annotations.join(format!("{}.json", split.name()));
        std::fs::write(&path, serde_json::to_vec(set)?)
            .map_err(|e| CliError::Usage(format!("cannot write `{}`: {e}", path.display())))?;
    }
    let wall = started.elapsed().as_secs_f64();
    let done: usize = sets.iter().map(|s| s.images.len()).sum();
    let summary = DatasetSummary {
        images: done,
        labels: sets.iter().map(|s| s.annotations.len()).sum(),
        splits: [0, 1, 2].map(|k| sets[k].images.len()),
        out: args.out.display().to_string(),
        adapter: maker.adapter().to_string(),
        images_per_minute: if wall > 0.0 {
            60.0 * done as f64 / wall
        } else {
            0.0
        },
        wall_time_s: wall,
        interrupted,
    };
    println!("{}", serde_json::to_string_pretty(&summary)?);
    if interrupted {
        return Err(CliError::Interrupted(format!(
            "stopped after {done} images"
        )));
    }
    Ok(())
}
