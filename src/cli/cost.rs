//! `whitted cost`: what accuracy costs in time (the work is in [`crate::teach::cost`]).

use std::path::PathBuf;

use clap::Args;

use super::SceneArgs;
use crate::ground::error::{Error, Result};
use crate::stages::sampling::Sampling;
use crate::teach::cost::{self, CostOptions, RunPlan, Settings};

/// `whitted cost`.
#[derive(Debug, Args)]
pub struct CostArgs {
    /// Scene and tracing options: the scene's own settings, from which each axis is swept.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The folder for cost.json, cost.csv, cost.svg and the heat maps (made if missing).
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Time each setting exactly N times, whatever the spread (instead of running until the
    /// spread is small).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeat: Option<u32>,
    /// The budget: at most N timed runs per setting (default 12; at least 6).
    #[arg(long, value_name = "N", conflicts_with = "repeat", value_parser = clap::value_parser!(u32).range(6..=1000))]
    pub max_runs: Option<u32>,
    /// A smaller, faster sweep: fewer settings, the image at most 160 pixels wide.
    #[arg(long)]
    pub quick: bool,
    /// Threads of the timed runs (default 1, the steadiest; the untimed renders use every
    /// core).
    #[arg(long, value_parser = super::parse_threads)]
    pub threads: Option<usize>,
}

/// Runs `whitted cost`.
///
/// # Errors
/// Bad scenes, an output folder that is a file, outputs that cannot be written.
pub fn run(args: &CostArgs) -> Result<()> {
    cost::check_output_folder(&args.out)?;
    if args.threads == Some(0) {
        return Err(Error::Usage("--threads must be at least 1".into()));
    }
    let mut scene = args.scene.load()?;
    let files = ["cost.json", "cost.csv", "cost.svg"]
        .map(String::from)
        .into_iter()
        .chain(cost::Axis::ALL.map(|axis| format!("heat-{}.png", axis.name())));
    for file in files {
        super::check_not_an_input(&args.out.join(file), &scene)?;
    }
    let size = if args.quick {
        cost::quick_size(scene.camera.width, scene.camera.height)
    } else {
        (scene.camera.width, scene.camera.height)
    };
    scene = scene.with_size(size.0, size.1);
    let tracer = args.scene.tracer(&scene);
    let base = Settings {
        max_depth: scene.max_depth,
        min_weight: scene.min_weight,
        sampling: tracer.sampling,
        kernels: tracer.kernels,
        accel: tracer.accel(),
    };
    let adaptive = Sampling::Adaptive {
        threshold: args.scene.aa_threshold,
        depth: args.scene.aa_depth,
    };
    let load = || args.scene.load().map(|s| s.with_size(size.0, size.1));
    let runs = match (args.repeat, args.max_runs) {
        (Some(n), _) => RunPlan::exactly(n as usize),
        (None, Some(most)) => RunPlan {
            most: most as usize,
            ..RunPlan::default()
        },
        (None, None) => RunPlan::default(),
    };
    let options = CostOptions {
        runs,
        quick: args.quick,
        threads: args.threads.unwrap_or(1),
        progress: true,
    };
    let run = cost::run_cost(&scene, base, adaptive, &load, options)?;
    cost::write_outputs(&args.out, &run)?;
    crate::output::write_stdout(&cost::table_text(&run.report))?;
    // In the current folder, the files' own names; elsewhere, with the folder.
    let at = |file: &str| {
        if args.out == std::path::Path::new(".") {
            PathBuf::from(file)
        } else {
            args.out.join(file)
        }
    };
    for (file, what) in [
        ("cost.json", "the sweep, JSON"),
        ("cost.csv", "the sweep, CSV"),
        ("cost.svg", "error against time, rays and tests, SVG"),
    ] {
        super::wrote(&at(file), what);
    }
    for map in &run.report.heat_maps {
        super::wrote(&at(&map.file), "heat map of the error, PNG");
    }
    Ok(())
}
