//! What accuracy costs in time: `whitted cost`.
//!
//! A reference picture is traced at the most accurate settings the tracer has; then one
//! axis at a time is swept from the scene's own settings, and for each setting the report
//! gives the time it takes, the rays it traces, the branches it cuts and the error it
//! causes against the reference:
//!
//! ```text
//! axis        settings swept                                  (the rest stay at the scene's own)
//! max_depth   1 … 10
//! min_weight  0.5, 0.1, 0.03, 0.01, 0.001, 0
//! samples     1, 2×2, 3×3, 4×4, adaptive
//! kernels     naive, robust
//! precision   f32, f64
//! ```
//!
//! The reference has `max_depth` [`REFERENCE_MAX_DEPTH`] (or the scene's, if deeper),
//! `min_weight` 0, robust `f64` kernels and a [`REFERENCE_SAMPLES`]² grid per pixel. The
//! samples axis is compared with it. The other axes keep the scene's sampling, so they are
//! compared with the reference traced at that same sampling: their error is what the
//! setting loses in shading, not the aliasing that every single-sample picture has.
//!
//! Errors are measured on colours clamped to `[0, 1]` (what the PNG stores, before
//! rounding), per channel `d = |setting − reference|`:
//!
//! ```text
//! RMSE = √( mean of d² over every pixel and channel )
//! PSNR = 20 log10(1 / RMSE) dB                  (none for identical pictures)
//! max  = the largest d
//! >1/255 = the share of pixels with some channel's d > 1/255 (visibly different in 8 bits)
//! ```
//! A setting is *within 1/255* when at most 1% of its pixels differ from the reference by
//! more than 1/255: the pictures match in 8 bits but for a few stray pixels. (RMSE is no
//! guide to that: a setting that darkens one object a little has a small RMSE and a
//! visibly different object.) Each setting is also compared with the picture at the
//! scene's own settings (`own_max`, the largest channel difference), which isolates what
//! changing this one axis does. The *cheapest* setting of an axis within 1/255 is the
//! one tracing the fewest rays (then making the fewest intersection tests, then the
//! faster), which does not depend on the machine or on timing noise unless two settings
//! trace and test exactly as much.
//!
//! The cost that does not depend on the machine comes from one run of each setting with a
//! [`Stats`](crate::record::stats::Stats) recorder, which is not timed: the rays traced
//! and the intersection tests made, in all and per pixel. A setting that traces a
//! superset of another's rays (a deeper `max_depth`, a smaller `min_weight`) never has
//! fewer of either.
//!
//! The times come from runs that record nothing, on one thread unless asked for more
//! (two threads share the caches and the machine's other work more unevenly than one):
//! *trace* is the render alone, *whole* also loads the scene and encodes the PNG (in
//! memory). The settings' runs are interleaved ([`sweep::interleaved`]), and each setting
//! runs until the interval holding its median with 95% confidence is narrow
//! ([`Timing::spread`] at most [`RunPlan::spread`]) or its budget of runs is spent; the
//! report gives the fastest run, the median and that spread, and says which settings
//! ran out of budget first.

pub mod axes;
pub mod clock;
pub mod heat;
#[cfg(feature = "cli")]
pub mod layout;
pub mod metrics;
#[cfg(feature = "cli")]
pub mod plot;
pub mod report;
pub mod sweep;

use std::path::Path;

use crate::ground::error::{Error, Result};
#[cfg(feature = "cli")]
use crate::output;
use crate::scene::Scene;
use crate::stages::sampling::Sampling;
use crate::tracer::render::Image;

pub use axes::{
    in_f32, in_f64, median_interval, quick_size, sweep, Axis, RunPlan, Setting, Settings, Timing,
};
pub use clock::Clock;
pub use heat::{heat_color, heat_map, with_colour_scale, with_scale_size};
pub use metrics::{image_error, pareto_front, pixel_difference, ImageError, ONE_STEP, STRAY_SHARE};
#[cfg(feature = "cli")]
pub use plot::{panel_point, plot_svg, Cost};
pub use report::{
    csv_text, mark_cheapest, table_text, CostReport, HeatMap, Measurement, Reference,
};
pub use sweep::interleaved;

/// The reference's `max_depth` (unless the scene asks for more).
pub const REFERENCE_MAX_DEPTH: u32 = 16;

/// The reference's antialiasing: a `REFERENCE_SAMPLES × REFERENCE_SAMPLES` grid per pixel.
pub const REFERENCE_SAMPLES: u32 = 8;

/// `--quick` traces images at most this wide (keeping the aspect ratio).
pub const QUICK_WIDTH: u32 = 160;

/// Version of the `cost.json` layout.
pub const SCHEMA_VERSION: u32 = 2;

/// Timed runs every setting gets by default: the fewest whose median has a 95% interval
/// ([`median_interval`]).
pub const LEAST_RUNS: usize = 6;

/// The default budget of timed runs per setting.
pub const MOST_RUNS: usize = 12;

/// The default spread at which a setting needs no more runs: ±5% around the median.
pub const TARGET_SPREAD: f64 = 0.05;

impl Default for RunPlan {
    fn default() -> Self {
        Self {
            least: LEAST_RUNS,
            most: MOST_RUNS,
            spread: TARGET_SPREAD,
        }
    }
}

/// How to run the sweep.
#[derive(Clone, Copy, Debug)]
pub struct CostOptions {
    /// How many timed runs each setting gets.
    pub runs: RunPlan,
    /// The smaller, faster sweep.
    pub quick: bool,
    /// Worker threads of the timed runs (at least 1); the untimed renders (references and
    /// counts) use every core.
    pub threads: usize,
    /// Show a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

/// Runs the sweep on `scene` (already at the size to trace), whose own settings are `base`.
/// `load` loads the scene again as the command line does (for the *whole* timing).
///
/// Returns the report and the pictures [`write_outputs`] needs.
///
/// # Errors
/// [`Error::Usage`] if the timing threads cannot be started; whatever `load` returns.
pub fn run_cost(
    scene: &Scene,
    base: Settings,
    adaptive: Sampling,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    options: CostOptions,
) -> Result<CostRun> {
    let threads = options.threads.max(1);
    let timing = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::Usage(format!("cannot start {threads} timing thread(s): {e}")))?;
    sweep::sweep_in_pool(scene, base, adaptive, load, options, &timing, threads)
}

/// What [`run_cost`] returns: the report and the pictures behind it.
#[derive(Clone, Debug)]
pub struct CostRun {
    /// The report.
    pub report: CostReport,
    /// The two references: for the samples axis, and at the scene's sampling.
    pub references: Vec<Image>,
    /// The heat maps, in the order of `report.heat_maps`, without their colour scale (the
    /// files add it: [`with_colour_scale`]).
    pub heat_maps: Vec<Image>,
}

/// Checks, before any work, that `folder` is a folder or can be made one: it is not empty,
/// neither it nor the nearest of its ancestors that exists is a file.
///
/// # Errors
/// [`Error::Write`] naming the folder and what is in the way.
pub fn check_output_folder(folder: &Path) -> Result<()> {
    let fail = |message: String| {
        Err(Error::Write {
            path: folder.to_path_buf(),
            message,
        })
    };
    if folder.as_os_str().is_empty() {
        return fail("the folder's name is empty".into());
    }
    match folder.ancestors().find(|a| a.exists()) {
        Some(existing) if !existing.is_dir() && existing == folder => {
            fail("it is a file, not a folder".into())
        }
        Some(existing) if !existing.is_dir() => {
            fail(format!("{} is a file, not a folder", existing.display()))
        }
        _ => Ok(()),
    }
}

/// Writes `cost.json`, `cost.csv`, `cost.svg` and the heat maps (each with its colour
/// scale) into `folder`, each atomically, making the folder (and its parents) first if it does not exist.
///
/// # Errors
/// [`Error::Write`] if the folder cannot be made or a file cannot be written.
#[cfg(feature = "cli")]
pub fn write_outputs(folder: &Path, run: &CostRun) -> Result<()> {
    check_output_folder(folder)?;
    // Build every file first, so that a failure to build one writes none.
    let report = &run.report;
    let json = output::json::to_pretty(report)? + "\n";
    let csv = csv_text(report);
    let svg = plot_svg(report)?;
    let mut heat = Vec::new();
    for (map, picture) in report.heat_maps.iter().zip(&run.heat_maps) {
        let path = folder.join(&map.file);
        let picture = with_colour_scale(picture);
        let png = output::png::encode_png(
            picture.width,
            picture.height,
            &output::png::to_rgb8(&picture, false),
            &path,
        )?;
        heat.push((path, png));
    }
    std::fs::create_dir_all(folder).map_err(|e| Error::Write {
        path: folder.to_path_buf(),
        message: format!("cannot make the folder: {e}"),
    })?;
    output::atomic::write_atomic(&folder.join("cost.json"), json.as_bytes())?;
    output::atomic::write_atomic(&folder.join("cost.csv"), csv.as_bytes())?;
    output::atomic::write_atomic(&folder.join("cost.svg"), svg.as_bytes())?;
    for (path, png) in heat {
        output::atomic::write_atomic(&path, &png)?;
    }
    Ok(())
}
