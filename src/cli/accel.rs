//! `whitted accel`: scenes rendered with each search for hits, their work side by side.

use std::path::PathBuf;

use clap::Args;

use crate::ground::error::Result;
use crate::output;
use crate::scene::{self, LoadOptions, MAX_PIXELS};
use crate::search::AccelChoice;
use crate::teach::accelerators::{compare, plot_svg, table};

/// The most scenes one run compares.
pub const MAX_SCENES: usize = 64;

/// `whitted accel`.
#[derive(Debug, Args)]
pub struct AccelArgs {
    /// The scenes (JSON or NFF).
    #[arg(required = true, num_args = 1..=MAX_SCENES)]
    pub scenes: Vec<PathBuf>,
    /// The searches to compare (comma-separated): none, spheres, bvh.
    #[arg(
        long,
        value_enum,
        value_delimiter = ',',
        default_value = "none,spheres,bvh"
    )]
    pub accel: Vec<AccelChoice>,
    /// Each scene is traced at SIZE×SIZE pixels.
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub size: u32,
    /// Worker threads.
    #[arg(long, default_value_t = 1, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Renders timed per scene and search; the fastest counts.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    pub runs: u32,
    /// Write the plot (tests per ray and time against the number of objects) as SVG.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Plot the nodes visited per ray instead of the time: a plot of counts only, the same
    /// on every machine.
    #[arg(long)]
    pub no_time: bool,
    /// Write every number as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// Runs `whitted accel`.
///
/// # Errors
/// Bad scenes, outputs that cannot be written.
pub fn run(args: &AccelArgs) -> Result<()> {
    for path in args.svg.iter().chain(&args.json) {
        for scene in &args.scenes {
            super::check_not_the_input(path, scene)?;
        }
        output::atomic::check_writable(path)?;
    }
    let options = LoadOptions {
        max_pixels: MAX_PIXELS,
        width: Some(args.size),
        height: Some(args.size),
        ..LoadOptions::default()
    };
    let mut scenes = Vec::new();
    for path in &args.scenes {
        let scene = scene::load_with(path, &options)?;
        for output in args.svg.iter().chain(&args.json) {
            super::check_not_an_input(output, &scene)?;
        }
        for warning in &scene.warnings {
            super::warn(&warning.located_in(path));
        }
        let scene = scene.with_size(args.size, args.size);
        scenes.push((path.display().to_string(), scene));
    }
    let comparison = compare(&scenes, &args.accel, args.runs, args.threads)?;
    crate::output::write_stdout(&table(&comparison))?;
    if let Some(path) = &args.svg {
        output::atomic::write_atomic(path, plot_svg(&comparison, !args.no_time)?.as_bytes())?;
    }
    if let Some(path) = &args.json {
        output::atomic::write_atomic(path, output::json::to_pretty(&comparison)?.as_bytes())?;
    }
    Ok(())
}
