//! `aeolus bench world`: the islands scenario with many vessels, timed by stage.

use crate::error::CliResult;
use std::path::Path;
use std::time::Instant;

use aeolus_sim::fleet::islands_fleet;
use aeolus_sim::world::{Pilots, World, WorldModel};
use clap::{Args, Subcommand};

/// Subcommands of `aeolus bench`.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// The islands scenario (TMA sea, two islands) with N motorboats on autopilot.
    World(WorldBench),
    /// The 32-agent training scene (ocean, hull forces, rapier, sonar, radar,
    /// observations, rewards) under the waypoint autopilot.
    TrainScene(TrainSceneBench),
    /// Ocean updates (3 cascades, the fields the queries read) on the CPU or the GPU: ms per
    /// update with and without the readback physics needs, and the adapter.
    Ocean(OceanBench),
    /// Camera frames of the islands scene (TMA sea, two islands, eight motorboats) from
    /// the first boat's forward camera: ms per frame, by stage, and the adapter.
    #[cfg(feature = "render")]
    Render(RenderBench),
}

/// Options of `aeolus bench render`.
#[cfg(feature = "render")]
#[derive(Debug, Args)]
pub struct RenderBench {
    /// Frames to time (after 2 warm-up frames), 25 physics steps apart.
    #[arg(long, default_value_t = 20)]
    frames: u64,
    /// Image width, pixels.
    #[arg(long, default_value_t = 640)]
    width: u32,
    /// Image height, pixels.
    #[arg(long, default_value_t = 480)]
    height: u32,
}

/// Options of `aeolus bench ocean`.
#[derive(Debug, Args)]
pub struct OceanBench {
    /// `cpu` or `gpu` (the GPU needs a build with `--features gpu`).
    #[arg(long, default_value = "cpu")]
    backend: String,
    /// Grid points per side of each cascade.
    #[arg(long, default_value_t = 256)]
    grid: usize,
    /// Updates to time (after 3 warm-up updates).
    #[arg(long, default_value_t = 50)]
    updates: u32,
}

/// Options of `aeolus bench train-scene`.
#[derive(Debug, Args)]
pub struct TrainSceneBench {
    /// Decision steps to time (5 physics steps each at the defaults).
    #[arg(long, default_value_t = 400)]
    steps: u64,
    /// Training-scene TOML file. [default: the paper's 4 × 4 areas, 2 agents each]
    #[arg(long)]
    config: Option<std::path::PathBuf>,
    /// Worker threads. [default: all cores]
    #[arg(long)]
    threads: Option<usize>,
}

/// Options of `aeolus bench world`.
#[derive(Debug, Args)]
pub struct WorldBench {
    /// Vessels.
    #[arg(long, default_value_t = 32)]
    vessels: usize,
    /// Physics steps to time (after 10 warm-up steps).
    #[arg(long, default_value_t = 200)]
    steps: u64,
}

/// Peak resident memory of this process, bytes (Linux), if known.
fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

pub fn run(cmd: BenchCommand) -> CliResult {
    let args = match cmd {
        BenchCommand::World(args) => args,
        BenchCommand::TrainScene(b) => return train_scene(b),
        BenchCommand::Ocean(b) => return ocean(b),
        #[cfg(feature = "render")]
        BenchCommand::Render(b) => return render(b),
    };
    if args.steps == 0 {
        return Err("invalid bench: --steps must be at least 1".into());
    }
    let spec = islands_fleet(args.vessels)?;
    let model = WorldModel::compile(&spec, Path::new("."))?;
    let mut world = World::new(model.clone(), spec.seed)?;
    let mut pilots = Pilots::new(&model);
    for _ in 0..10 {
        pilots.act(&mut world);
        world.step();
    }
    world.timings = Default::default();
    let start = Instant::now();
    for _ in 0..args.steps {
        pilots.act(&mut world);
        world.step();
    }
    let wall = start.elapsed().as_secs_f64();
    let steps_per_s = args.steps as f64 / wall;
    let report = serde_json::json!({
        "vessels": args.vessels,
        "triangles_per_hull": world.vessels[0].vessel.mesh.len(),
        "steps": args.steps,
        "wall_s": wall,
        "steps_per_s": steps_per_s,
        "vessel_steps_per_s": steps_per_s * args.vessels as f64,
        "real_time_factor": steps_per_s * spec.dt,
        "stage_ms_per_step": {
            "sea": 1e3 * world.timings.sea_s / args.steps as f64,
            "vessels": 1e3 * world.timings.vessels_s / args.steps as f64,
            "physics": 1e3 * world.timings.physics_s / args.steps as f64,
        },
        "peak_rss_mb": peak_rss().map(|b| b as f64 / 1048576.0),
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

fn train_scene(b: TrainSceneBench) -> CliResult {
    use crate::train_scene::{Policy, TrainSceneArgs, run_scene};
    let args = TrainSceneArgs {
        config: b.config,
        steps: b.steps,
        policy: Policy::Autopilot,
        seed: None,
        threads: b.threads,
        quiet: true,
        out: None,
        force: false,
        no_ocean_patch: false,
    };
    let run = run_scene(&args, false, None)?;
    let (scene, wall) = (run.scene, run.wall_s);
    let physics_steps = b.steps * scene.spec().decision_period as u64;
    let t = &scene.world.timings;
    let per_step = |s: f64| 1e3 * s / physics_steps as f64;
    let report = serde_json::json!({
        "agents": scene.len(),
        "decision_steps": b.steps,
        "physics_steps": physics_steps,
        "threads": b
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        "wall_s": wall,
        "agent_steps_per_s": (physics_steps * scene.len() as u64) as f64 / wall,
        "real_time_factor": physics_steps as f64 * scene.spec().dt / wall,
        // The sea's synthesis runs beside the sensors at each decision boundary: `sensors`
        // is the wall time of the two together, `sea` the synthesis' own.
        "stage_ms_per_physics_step": {
            "sea": per_step(t.sea_s),
            "vessels": per_step(t.vessels_s),
            "rapier": per_step(t.physics_s),
            "sensors": per_step(scene.sense_s),
            "rewards_observations": per_step(wall - t.vessels_s - t.physics_s - scene.sense_s),
        },
        "peak_rss_mb": peak_rss().map(|b| b as f64 / 1048576.0),
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

fn ocean(b: OceanBench) -> CliResult {
    use aeolus_ocean::{Backend, Engine, OceanParams, OceanSpectrum};
    let backend = match b.backend.as_str() {
        "cpu" => Backend::Cpu,
        "gpu" => Backend::Gpu,
        other => return Err(format!("invalid --backend `{other}`: allowed cpu or gpu").into()),
    };
    let params = OceanParams {
        grid: b.grid,
        backend,
        ..OceanParams::default()
    };
    let spectrum = OceanSpectrum::new(&params)?;
    let mut engine = Engine::new(&spectrum, backend)?;
    let mut field = aeolus_ocean::CpuSynthesis::new_field(&spectrum);
    let n = b.updates.max(1);
    for k in 0..3 {
        engine.synthesize(&spectrum, k as f64, &mut field);
    }
    let start = Instant::now();
    for k in 0..n {
        engine.synthesize(&spectrum, 10.0 + 0.1 * k as f64, &mut field);
    }
    let with_readback = start.elapsed().as_secs_f64() * 1e3 / n as f64;
    // Without readback: the GPU's work alone (on the CPU there is nothing to read back).
    #[allow(unused_mut)]
    let mut without_readback = with_readback;
    #[allow(unused_mut)]
    let mut adapter = serde_json::Value::Null;
    #[cfg(feature = "gpu")]
    if let Engine::Gpu(g) = &mut engine {
        let start = Instant::now();
        for k in 0..n {
            g.dispatch(20.0 + 0.1 * k as f64)?;
        }
        without_readback = start.elapsed().as_secs_f64() * 1e3 / n as f64;
        let info = g.adapter();
        adapter = serde_json::json!({
            "name": info.name,
            "backend": format!("{:?}", info.backend),
            "device_type": format!("{:?}", info.device_type),
        });
    }
    let report = serde_json::json!({
        "backend": b.backend,
        "adapter": adapter,
        "grid": b.grid,
        "cascades": params.cascade_sizes.len(),
        "updates": n,
        "ms_per_update_with_readback": with_readback,
        "ms_per_update_without_readback": without_readback,
        "updates_per_s_without_readback": 1e3 / without_readback,
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}

#[cfg(feature = "render")]
fn render(b: RenderBench) -> CliResult {
    use aeolus_sim::frames::{CameraMount, FrameMaker, WorldCamera};
    use aeolus_sim::sensors::CameraSpec;
    if b.frames == 0 {
        return Err("invalid bench: --frames must be at least 1".into());
    }
    let spec = islands_fleet(8)?;
    let model = WorldModel::compile(&spec, Path::new("."))?;
    let mut world = World::new(model.clone(), spec.seed)?;
    let mut pilots = Pilots::new(&model);
    let camera = WorldCamera {
        spec: CameraSpec {
            width: b.width,
            height: b.height,
            ..CameraSpec::default()
        },
        mount: CameraMount::Onboard { vessel: 0 },
    };
    camera
        .spec
        .validate("camera")
        .map_err(|e| crate::error::CliError::Usage(format!("{e} (--width, --height)")))?;
    let mut maker = FrameMaker::new(&model, &camera.spec)?;
    let mut labels = 0;
    for k in 0..2 + b.frames {
        if k == 2 {
            maker.reset_timings();
        }
        for _ in 0..25 {
            pilots.act(&mut world);
            world.step();
        }
        let shot = maker.render(&world, &camera, k)?;
        labels += shot.labels.len();
    }
    let t = maker.timings();
    let per_frame = |s: f64| 1e3 * s / t.frames as f64;
    let total = t.geometry_s + t.gpu_s + t.precipitation_s;
    let report = serde_json::json!({
        "adapter": maker.adapter(),
        "width": b.width,
        "height": b.height,
        "frames": t.frames,
        "labels": labels,
        "ms_per_frame": per_frame(total),
        "frames_per_s": t.frames as f64 / total,
        "stage_ms_per_frame": {
            "geometry": per_frame(t.geometry_s),
            "gpu_and_readback": per_frame(t.gpu_s),
            "precipitation": per_frame(t.precipitation_s),
        },
    });
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
