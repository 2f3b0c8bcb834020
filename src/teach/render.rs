//! A whole render with everything `whitted render` can be asked for beside the picture: a
//! view of how the pixels were traced instead of it (`--aov`), the ray trees of chosen
//! pixels (as JSON, SVG or text), the trees of a rectangle streamed as JSON Lines, a copy
//! of the picture with the traced pixels framed, and the statistics. Every tree is traced
//! before anything is written, so that a tree over its size limit leaves no output
//! behind; what the render says as it goes is handed to the caller, in order, to print.

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::ground::error::Result;
use crate::output;
use crate::output::atomic::AtomicFile;
use crate::output::stats::{StatsReport, Timing};
use crate::record::raytree::PixelTree;
use crate::record::stats::Stats;
use crate::search::BuildInfo;
use crate::teach::aov::{AovKind, Legend};
use crate::tracer::budget::OverBudget;
use crate::tracer::render::{render, trace_pixels, Image, RenderOptions};
use crate::tracer::Tracer;

/// A rectangle of pixels `(x0, y0, x1, y1)`, both corners included.
pub type PixelRect = (u32, u32, u32, u32);

/// What a render is asked for, every path already checked by the caller (distinct, not
/// an input of the scene, writable).
#[derive(Clone, Copy, Debug)]
pub struct RenderRequest<'a> {
    /// The PNG of the picture (or of the view).
    pub output: &'a Path,
    /// Store the PNG through the sRGB curve instead of linear values.
    pub srgb: bool,
    /// How hard the PNG encoder works on the picture's file.
    pub png: output::png::PngCompression,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// A view of how the pixels were traced, written instead of the picture.
    pub aov: Option<AovKind>,
    /// Print the statistics.
    pub stats: bool,
    /// Write the statistics as JSON to this file.
    pub stats_json: Option<&'a Path>,
    /// The side of each pixel's grid of samples, for the statistics.
    pub samples: u32,
    /// The pixels whose ray trees are recorded.
    pub trace: &'a [(u32, u32)],
    /// Write the trees of `trace` as a JSON array to this file.
    pub tree_json: Option<&'a Path>,
    /// Write the tree of each pixel of `trace` as SVG to these files, one per pixel.
    pub tree_svgs: &'a [PathBuf],
    /// Write a copy of the picture with each pixel of `trace` framed to this file.
    pub mark: Option<&'a Path>,
    /// Stream the tree of every pixel of the rectangle `(x0, y0, x1, y1)` (inclusive) as
    /// JSON Lines to this file.
    pub region: Option<(PixelRect, &'a Path)>,
    /// The most nodes a recorded tree may have.
    pub max_tree_nodes: u64,
}

/// When the render's steps began: loading the scene, then tracing once it was loaded.
#[derive(Clone, Copy, Debug)]
pub struct Started {
    /// Before the scene was read.
    pub load: Instant,
    /// After the scene and the options were checked.
    pub trace: Instant,
}

/// What a render says as it goes, for the caller to print.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Said<'a> {
    /// A file was written: its path, and what it holds.
    Wrote(&'a Path, String),
    /// Something wrong with the result, though it was written.
    Warning(String),
    /// Text for standard output: a ray tree, the statistics.
    Text(String),
}

/// Renders the scene of `tracer` (its accelerator `accel` built) and writes every output
/// `request` asks for, telling `say` of each as it goes.
///
/// # Errors
/// A tree over its size limit (before anything is written), a render that fails, an
/// output that cannot be written.
pub fn render_outputs(
    tracer: &Tracer<'_>,
    request: &RenderRequest<'_>,
    accel: BuildInfo,
    started: Started,
    say: &mut dyn FnMut(Said<'_>),
) -> Result<()> {
    crate::tracer::budget::check_tree_sizes(
        tracer,
        request.trace.iter().copied(),
        request.max_tree_nodes,
    )?;
    let want_stats = request.stats || request.stats_json.is_some();
    let (image, stats, over_budget, legend) = picture(tracer, request, want_stats)?;
    let traced = Instant::now();

    // The trees, before anything is written: a tree over its size limit is an error that
    // leaves no output behind.
    let trees = trace_pixels(tracer, request.trace);
    let region = match request.region {
        Some((region, path)) => Some(stream_region(tracer, request, region, path)?),
        None => None,
    };
    write_pictures(&image, request, say)?;
    if let Some(legend) = legend {
        // What the view's legend says, in numbers a lesson can quote.
        say(Said::Text(legend.to_text()));
    }
    write_trees(&trees, tracer, request, say)?;
    if let Some((file, path, count)) = region {
        file.commit()?;
        say(Said::Wrote(path, format!("{count} ray trees, JSON Lines")));
    }
    let written = Instant::now();
    let pixels = u64::from(image.width) * u64::from(image.height);
    if let Some(warning) =
        crate::tracer::budget::over_budget_warning(tracer.scene, over_budget, pixels)
    {
        say(Said::Warning(warning));
    }

    if want_stats {
        let time_s = Timing {
            load: (started.trace - started.load).as_secs_f64(),
            trace: (traced - started.trace).as_secs_f64(),
            write: (written - traced).as_secs_f64(),
        };
        let size = [image.width, image.height];
        let kernels = tracer.kernels;
        let report = StatsReport::new(
            stats,
            tracer.scene,
            size,
            request.samples,
            kernels,
            accel,
            time_s,
        );
        write_stats(&report, request, say)?;
    }
    Ok(())
}

/// The image (the picture, or the view `request.aov` of how it was traced), the
/// statistics when they are wanted (else the default) and the number of pixels that used
/// up their ray budget.
fn picture(
    tracer: &Tracer<'_>,
    request: &RenderRequest<'_>,
    want_stats: bool,
) -> Result<(Image, Stats, u64, Option<Legend>)> {
    let options = RenderOptions {
        threads: request.threads,
        progress: true,
    };
    Ok(if let Some(kind) = request.aov {
        // The view draws the budget's cuts itself (`--aov cuts`).
        let (view, legend) = crate::teach::aov::render_view(tracer, kind, options)?;
        (view, Stats::default(), 0, Some(legend))
    } else if want_stats {
        let (image, stats) = render::<Stats>(tracer, options)?;
        let over = stats.pixels_over_budget;
        (image, stats, over, None)
    } else {
        let (image, over) = render::<OverBudget>(tracer, options)?;
        (image, Stats::default(), over.pixels, None)
    })
}

/// The trees of every pixel of `region`, streamed to a file at `path` that is not yet in
/// place, and how many there are.
///
/// ```text
/// count = (x1 − x0 + 1) · (y1 − y0 + 1)
/// ```
fn stream_region<'a>(
    tracer: &Tracer<'_>,
    request: &RenderRequest<'_>,
    region: PixelRect,
    path: &'a Path,
) -> Result<(AtomicFile, &'a Path, u64)> {
    let mut file = AtomicFile::create(path)?;
    output::json::stream_trees(
        tracer,
        region,
        request.max_tree_nodes,
        request.threads,
        &mut file,
    )?;
    let (x0, y0, x1, y1) = region;
    Ok((file, path, u64::from(x1 - x0 + 1) * u64::from(y1 - y0 + 1)))
}

/// Writes the PNG, and the copy with the traced pixels framed when it is asked for.
fn write_pictures(
    image: &Image,
    request: &RenderRequest<'_>,
    say: &mut dyn FnMut(Said<'_>),
) -> Result<()> {
    output::png::write_png_with(image, request.output, request.srgb, request.png)?;
    let size = format!("{}×{} PNG", image.width, image.height);
    say(Said::Wrote(request.output, size.clone()));
    if let Some(path) = request.mark {
        let mut rgb = output::png::to_rgb8(image, request.srgb);
        output::mark::mark_pixels(&mut rgb, image.width, image.height, request.trace);
        let bytes = output::png::encode_png(image.width, image.height, &rgb, path)?;
        output::atomic::write_atomic(path, &bytes)?;
        say(Said::Wrote(
            path,
            format!("{size}, the traced pixels framed"),
        ));
    }
    Ok(())
}

/// Writes the recorded trees as JSON and as SVG pictures when they are asked for; when
/// neither is, prints them as text.
fn write_trees(
    trees: &[PixelTree],
    tracer: &Tracer<'_>,
    request: &RenderRequest<'_>,
    say: &mut dyn FnMut(Said<'_>),
) -> Result<()> {
    if let Some(path) = request.tree_json {
        output::json::write_pretty(path, trees)?;
        say(Said::Wrote(
            path,
            format!("{} ray tree(s), JSON", trees.len()),
        ));
    }
    for (tree, path) in trees.iter().zip(request.tree_svgs) {
        let svg = output::svg::tree_svg(tree, tracer.scene);
        output::atomic::write_atomic(path, svg.as_bytes())?;
        let (x, y) = (tree.pixel[0], tree.pixel[1]);
        say(Said::Wrote(path, format!("ray tree of pixel {x},{y}, SVG")));
    }
    if !trees.is_empty() && request.tree_json.is_none() && request.tree_svgs.is_empty() {
        for tree in trees {
            say(Said::Text(output::text::tree_text(tree)));
        }
    }
    Ok(())
}

/// Prints the statistics and writes them as JSON, as asked.
fn write_stats(
    report: &StatsReport,
    request: &RenderRequest<'_>,
    say: &mut dyn FnMut(Said<'_>),
) -> Result<()> {
    if request.stats {
        say(Said::Text(report.to_text()));
    }
    if let Some(path) = request.stats_json {
        output::atomic::write_atomic(path, output::json::to_pretty(report)?.as_bytes())?;
        say(Said::Wrote(path, "render statistics, JSON".into()));
    }
    Ok(())
}
