//! `whitted render`: the whole image, with statistics and the trees of chosen pixels.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use serde::Serialize;

use super::{parse_pixel, parse_region, SceneArgs};
use crate::ground::error::{Error, Result};
use crate::output;
use crate::record::stats::Stats;
use crate::scene::effects::Effect;
use crate::search::{AccelChoice, BuildInfo};
use crate::stages::choice::KernelChoice;
use crate::tracer::budget::OverBudget;
use crate::tracer::render::{render, trace_pixels, RenderOptions};

/// `whitted render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Scene and tracing options.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The PNG to write (default: the scene's name with .png, in the current folder).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Worker threads (default: all cores). The image is the same for any count.
    #[arg(long, value_parser = super::parse_threads)]
    pub threads: Option<usize>,
    /// Print render statistics: rays by kind, intersection tests, terminations, effects.
    #[arg(long)]
    pub stats: bool,
    /// Write the statistics as JSON to this file.
    #[arg(long)]
    pub stats_json: Option<PathBuf>,
    /// Store the PNG through the sRGB curve instead of linear values.
    #[arg(long)]
    pub srgb: bool,
    /// Also record the ray tree of this pixel (repeatable): X,Y from the top-left.
    #[arg(long = "trace", value_parser = parse_pixel, allow_hyphen_values = true)]
    pub trace: Vec<(u32, u32)>,
    /// Write the trees of the --trace pixels as JSON (an array) to this file.
    #[arg(long)]
    pub tree_json: Option<PathBuf>,
    /// Record the tree of every pixel in the rectangle X0,Y0,X1,Y1 (inclusive).
    #[arg(long, value_parser = parse_region, allow_hyphen_values = true)]
    pub trace_region: Option<(u32, u32, u32, u32)>,
    /// Write the --trace-region trees as JSON Lines (one pixel per line) to this file.
    #[arg(long)]
    pub tree_jsonl: Option<PathBuf>,
    /// Write each --trace pixel's tree as an SVG picture. With one --trace, to this file;
    /// with several, one file per pixel, named after it: trees.svg becomes
    /// trees-X-Y.svg.
    #[arg(long)]
    pub tree_svg: Option<PathBuf>,
    /// Also write a copy of the PNG with each --trace pixel framed (white inside black),
    /// to find the traced pixels in the picture.
    #[arg(long)]
    pub mark: Option<PathBuf>,
    /// The most nodes (rays traced and branches cut) a recorded ray tree may have; a
    /// larger tree is refused before it is built (default 20000).
    #[arg(long, default_value_t = crate::tracer::budget::DEFAULT_MAX_TREE_NODES,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_tree_nodes: u64,
    /// Write a whole-image view of how the pixels were traced instead of the picture:
    /// depth (reached), rays or tests (per pixel), object (hit by the viewing ray) or cuts
    /// (total internal reflection, max_depth, min_weight, budget); its legend is drawn in
    /// a strip below the view.
    #[arg(long, value_enum, conflicts_with_all = ["stats", "stats_json", "srgb"])]
    pub aov: Option<crate::teach::aov::AovKind>,
}

/// The SVG file of each traced pixel: `path` itself for a single pixel, otherwise
/// `path` with `-X-Y` added to its name (`trees.svg` → `trees-100-150.svg`).
#[must_use]
pub fn tree_svg_paths(path: &Path, pixels: &[(u32, u32)]) -> Vec<PathBuf> {
    if pixels.len() == 1 {
        return vec![path.to_path_buf()];
    }
    let stem = path
        .file_stem()
        .map_or_else(|| "tree".into(), |s| s.to_string_lossy().into_owned());
    let extension = path
        .extension()
        .map_or_else(|| "svg".into(), |e| e.to_string_lossy().into_owned());
    pixels
        .iter()
        .map(|(x, y)| path.with_file_name(format!("{stem}-{x}-{y}.{extension}")))
        .collect()
}

/// A usage error if two outputs of one run are the same file (one would overwrite the
/// other).
pub(super) fn check_distinct(paths: &[&PathBuf]) -> Result<()> {
    for (i, a) in paths.iter().enumerate() {
        if let Some(b) = paths[i + 1..].iter().find(|b| super::same_file(a, b)) {
            return Err(Error::Usage(format!(
                "{} is given for two outputs; each output needs its own file",
                b.display()
            )));
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct Timing {
    load: f64,
    trace: f64,
    write: f64,
}

#[derive(Serialize)]
struct EffectOff {
    effect: &'static str,
    reason: String,
}

#[derive(Serialize)]
struct StatsReport {
    #[serde(flatten)]
    stats: Stats,
    effects: Vec<&'static str>,
    effects_off: Vec<EffectOff>,
    image: [u32; 2],
    samples: u32,
    kernels: KernelChoice,
    accel: BuildInfo,
    time_s: Timing,
}

fn default_output(scene: &Path) -> PathBuf {
    let stem = scene
        .file_stem()
        .map_or_else(|| "render".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from(format!("{stem}.png"))
}

/// Runs `whitted render`.
///
/// # Errors
/// Bad scenes, pixels outside the image, outputs that cannot be written.
pub fn run(args: &RenderArgs) -> Result<()> {
    let started = Instant::now();
    let scene = args.scene.load()?;
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.scene.scene));
    // Check every request before the (possibly long) render, so that a mistake costs nothing.
    for &pixel in &args.trace {
        scene.check_pixel(pixel)?;
    }
    if let Some((x0, y0, x1, y1)) = args.trace_region {
        scene.check_pixel((x0, y0))?;
        scene.check_pixel((x1, y1))?;
        if args.tree_jsonl.is_none() {
            return Err(Error::Usage(
                "--trace-region needs --tree-jsonl FILE to write the trees to".into(),
            ));
        }
    }
    for (option, given) in [
        ("--tree-json", args.tree_json.is_some()),
        ("--tree-svg", args.tree_svg.is_some()),
        ("--mark", args.mark.is_some()),
    ] {
        if given && args.trace.is_empty() {
            return Err(Error::Usage(format!(
                "{option} needs at least one --trace X,Y"
            )));
        }
    }
    let svg_paths = args
        .tree_svg
        .as_deref()
        .map(|path| tree_svg_paths(path, &args.trace))
        .unwrap_or_default();
    let outputs: Vec<&PathBuf> = [
        Some(&output),
        args.stats_json.as_ref(),
        args.tree_json.as_ref(),
        args.tree_jsonl.as_ref(),
        args.mark.as_ref(),
    ]
    .into_iter()
    .flatten()
    .chain(&svg_paths)
    .collect();
    check_distinct(&outputs)?;
    for path in &outputs {
        super::check_not_an_input(path, &scene)?;
        output::atomic::check_writable(path)?;
    }
    super::check_png(&output, "-o")?;
    if let Some(mark) = &args.mark {
        super::check_png(mark, "--mark")?;
    }
    let loaded = Instant::now();

    let tracer = args.scene.tracer(&scene);
    let accel = super::build::build(&tracer);
    crate::tracer::budget::check_tree_sizes(
        &tracer,
        args.trace.iter().copied(),
        args.max_tree_nodes,
    )?;
    let options = RenderOptions {
        threads: args.threads,
        progress: true,
    };
    let want_stats = args.stats || args.stats_json.is_some();
    let (image, stats, over_budget) = if let Some(kind) = args.aov {
        // The view draws the budget's cuts itself (`--aov cuts`).
        let view = crate::teach::aov::render_view(&tracer, kind, options)?;
        (view, Stats::default(), 0)
    } else if want_stats {
        let (image, stats) = render::<Stats>(&tracer, options)?;
        let over = stats.pixels_over_budget;
        (image, stats, over)
    } else {
        let (image, over) = render::<OverBudget>(&tracer, options)?;
        (image, Stats::default(), over.pixels)
    };
    let traced = Instant::now();

    // The trees, before anything is written: a tree over its size limit is an error that
    // leaves no output behind.
    let trees = trace_pixels(&tracer, &args.trace);
    let region = match (args.trace_region, &args.tree_jsonl) {
        (Some(region), Some(path)) => {
            let mut file = output::atomic::AtomicFile::create(path)?;
            crate::output::json::stream_trees(
                &tracer,
                region,
                args.max_tree_nodes,
                args.threads,
                &mut file,
            )?;
            let (x0, y0, x1, y1) = region;
            Some((file, path, u64::from(x1 - x0 + 1) * u64::from(y1 - y0 + 1)))
        }
        _ => None,
    };

    output::png::write_png(&image, &output, args.srgb)?;
    let size = format!("{}×{} PNG", image.width, image.height);
    super::wrote(&output, &size);
    if let Some(path) = &args.mark {
        let mut rgb = output::png::to_rgb8(&image, args.srgb);
        output::mark::mark_pixels(&mut rgb, image.width, image.height, &args.trace);
        let bytes = output::png::encode_png(image.width, image.height, &rgb, path)?;
        output::atomic::write_atomic(path, &bytes)?;
        super::wrote(path, &format!("{size}, the traced pixels framed"));
    }
    if let Some(path) = &args.tree_json {
        output::atomic::write_atomic(path, output::json::to_pretty(&trees)?.as_bytes())?;
        super::wrote(path, &format!("{} ray tree(s), JSON", trees.len()));
    }
    for (tree, path) in trees.iter().zip(&svg_paths) {
        output::atomic::write_atomic(path, output::svg::tree_svg(tree, &scene).as_bytes())?;
        let (x, y) = (tree.pixel[0], tree.pixel[1]);
        super::wrote(path, &format!("ray tree of pixel {x},{y}, SVG"));
    }
    if !trees.is_empty() && args.tree_json.is_none() && args.tree_svg.is_none() {
        for tree in &trees {
            crate::output::print_stdout(&output::text::tree_text(tree));
        }
    }
    if let Some((file, path, count)) = region {
        file.commit()?;
        super::wrote(path, &format!("{count} ray trees, JSON Lines"));
    }
    let written = Instant::now();
    let pixels = u64::from(image.width) * u64::from(image.height);
    if let Some(warning) = crate::tracer::budget::over_budget_warning(&scene, over_budget, pixels) {
        super::warn(&warning);
    }

    if want_stats {
        let report = StatsReport {
            stats,
            effects: scene.effects.active.iter().map(Effect::name).collect(),
            effects_off: scene
                .effects
                .off
                .iter()
                .map(|(e, why)| EffectOff {
                    effect: e.name(),
                    reason: why.to_string(),
                })
                .collect(),
            image: [image.width, image.height],
            samples: args.scene.samples,
            kernels: tracer.kernels,
            accel,
            time_s: Timing {
                load: (loaded - started).as_secs_f64(),
                trace: (traced - loaded).as_secs_f64(),
                write: (written - traced).as_secs_f64(),
            },
        };
        if args.stats {
            crate::output::print_stdout(&stats_text(&report));
        }
        if let Some(path) = &args.stats_json {
            output::atomic::write_atomic(path, output::json::to_pretty(&report)?.as_bytes())?;
            super::wrote(path, "render statistics, JSON");
        }
    }
    Ok(())
}

/// What the accelerator is, what it cost to build, and what it saved.
fn accel_line(info: &BuildInfo, s: &Stats) -> String {
    let built = format!(
        "{:.1} KiB, built in {:.3} s",
        info.bytes as f64 / 1024.0,
        info.seconds
    );
    let per_ray = |n: u64| n as f64 / s.rays.total().max(1) as f64;
    match info.accel {
        AccelChoice::None => format!(
            "accel           none: every ray tests all {} objects",
            info.objects
        ),
        AccelChoice::Spheres => format!(
            "accel           spheres: {} groups, {} bounding spheres, {built}; {} spheres entered ({:.1} a ray)",
            info.leaves,
            info.volumes,
            s.nodes_visited,
            per_ray(s.nodes_visited)
        ),
        AccelChoice::Bvh => format!(
            "accel           bvh: {} boxes, {} leaves, depth {}, {built}; {} nodes visited ({:.1} a ray)",
            info.volumes,
            info.leaves,
            info.depth,
            s.nodes_visited,
            per_ray(s.nodes_visited)
        ),
    }
}

fn stats_text(report: &StatsReport) -> String {
    let s = &report.stats;
    let mut lines = vec![
        format!("image           {}×{}, {} sample(s) per pixel, {:?} kernels", report.image[0], report.image[1], report.samples * report.samples, report.kernels),
        format!(
            "rays            {} viewing, {} shadow, {} reflection, {} refraction ({} in all)",
            s.rays.viewing,
            s.rays.shadow,
            s.rays.reflection,
            s.rays.refraction,
            s.rays.total()
        ),
        format!("tests           {} ray-object intersection tests", s.intersection_tests),
        accel_line(&report.accel, s),
        format!(
            "shadow rays     {} lit, {} blocked, {} filtered",
            s.shadow_rays.lit, s.shadow_rays.blocked, s.shadow_rays.filtered
        ),
        format!(
            "terminated      {} missed, {} below min_weight, {} at max_depth, {} total internal reflection, {} effect off, {} over the ray budget ({} pixels)",
            s.terminated.missed,
            s.terminated.below_min_weight,
            s.terminated.max_depth,
            s.terminated.total_internal_reflection,
            s.terminated.effect_off,
            s.terminated.budget,
            s.pixels_over_budget
        ),
        format!("deepest ray     depth {}", s.max_depth_reached),
    ];
    let on = if report.effects.is_empty() {
        "none".to_string()
    } else {
        report.effects.join(", ")
    };
    lines.push(format!("effects         {on}"));
    for off in &report.effects_off {
        lines.push(format!(
            "                {} off: {}",
            off.effect, off.reason
        ));
    }
    lines.push(format!(
        "time            load {:.3} s, trace {:.3} s, write {:.3} s",
        report.time_s.load, report.time_s.trace, report.time_s.write
    ));
    lines.join("\n") + "\n"
}
