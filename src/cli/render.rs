//! `whitted render`: the whole image, with statistics and the trees of chosen pixels.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use super::{parse_pixel, parse_region, SceneArgs};
use crate::ground::error::{Error, Result};
use crate::output;
use crate::output::png::PngCompression;
use crate::scene::Scene;
use crate::teach::render::{render_outputs, RenderRequest, Said, Started};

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
    /// How hard the PNG encoder works: fast (several times faster, larger files), balanced
    /// or high (smallest files). The pixels are the same.
    #[arg(long, value_enum, default_value_t = PngCompression::Balanced)]
    pub png: PngCompression,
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
    let svg_paths = args
        .tree_svg
        .as_deref()
        .map(|path| tree_svg_paths(path, &args.trace))
        .unwrap_or_default();
    check_request(args, &scene, &output, &svg_paths)?;
    let loaded = Instant::now();

    let tracer = args.scene.tracer(&scene);
    let accel = super::build::build(&tracer);
    let request = RenderRequest {
        output: &output,
        srgb: args.srgb,
        png: args.png,
        threads: args.threads,
        aov: args.aov,
        stats: args.stats,
        stats_json: args.stats_json.as_deref(),
        samples: args.scene.samples,
        trace: &args.trace,
        tree_json: args.tree_json.as_deref(),
        tree_svgs: &svg_paths,
        mark: args.mark.as_deref(),
        region: args.trace_region.zip(args.tree_jsonl.as_deref()),
        max_tree_nodes: args.max_tree_nodes,
    };
    let started = Started {
        load: started,
        trace: loaded,
    };
    render_outputs(&tracer, &request, accel, started, &mut |said| match said {
        Said::Wrote(path, what) => super::wrote(path, &what),
        Said::Warning(text) => super::warn(&text),
        Said::Text(text) => crate::output::print_stdout(&text),
    })
}

/// Checks every request before the (possibly long) render, so that a mistake costs
/// nothing: the traced pixels are in the image, each option has what it needs, and every
/// output is a file of its own that may be written, the images named `.png`.
fn check_request(
    args: &RenderArgs,
    scene: &Scene,
    output: &PathBuf,
    svg_paths: &[PathBuf],
) -> Result<()> {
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
    let outputs: Vec<&PathBuf> = [
        Some(output),
        args.stats_json.as_ref(),
        args.tree_json.as_ref(),
        args.tree_jsonl.as_ref(),
        args.mark.as_ref(),
    ]
    .into_iter()
    .flatten()
    .chain(svg_paths)
    .collect();
    check_distinct(&outputs)?;
    for path in &outputs {
        super::check_not_an_input(path, scene)?;
        output::atomic::check_writable(path)?;
    }
    super::check_png(output, "-o")?;
    if let Some(mark) = &args.mark {
        super::check_png(mark, "--mark")?;
    }
    Ok(())
}
