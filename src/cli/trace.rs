//! `whitted trace`: one pixel's ray tree, as text, JSON, SVG and a page of its own (HTML).

use std::path::PathBuf;

use clap::Args;

use super::render::check_distinct;
use super::{parse_pixel, SceneArgs};
use crate::ground::error::Result;
use crate::output;
use crate::tracer::render::trace_pixels;

/// `whitted trace`.
#[derive(Debug, Args)]
pub struct TraceArgs {
    /// Scene and tracing options.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The pixel to trace: X,Y from the top-left (0,0).
    #[arg(long, value_parser = parse_pixel, allow_hyphen_values = true)]
    pub pixel: (u32, u32),
    /// Write the tree as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the tree as an SVG picture to this file: the tree beside the scene slice
    /// (the plane of the viewing ray and the camera's up vector).
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write the pixel as one self-contained HTML page to this file (no server, no
    /// network): the tree, the steps of each ray, the breakdown of its colour and the
    /// scene slice, to open in any browser or put in a course page.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// The most nodes (rays traced and branches cut) a recorded ray tree may have; a
    /// larger tree is refused before it is built (default 20000).
    #[arg(long, default_value_t = crate::tracer::budget::DEFAULT_MAX_TREE_NODES,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_tree_nodes: u64,
}

/// Runs `whitted trace`.
///
/// # Errors
/// Bad scenes, a pixel outside the image, outputs that cannot be written.
pub fn run(args: &TraceArgs) -> Result<()> {
    let scene = args.scene.load()?;
    scene.check_pixel(args.pixel)?;
    let outputs: Vec<&PathBuf> = [args.json.as_ref(), args.svg.as_ref(), args.html.as_ref()]
        .into_iter()
        .flatten()
        .collect();
    check_distinct(&outputs)?;
    for path in &outputs {
        super::check_not_an_input(path, &scene)?;
        output::atomic::check_writable(path)?;
    }
    let tracer = args.scene.tracer(&scene);
    crate::tracer::budget::check_tree_sizes(&tracer, [args.pixel], args.max_tree_nodes)?;
    let trees = trace_pixels(&tracer, &[args.pixel]);
    let tree = &trees[0];
    crate::output::write_stdout(&output::text::tree_text(tree))?;
    let (x, y) = args.pixel;
    if let Some(path) = &args.json {
        output::json::write_pretty(path, tree)?;
        super::wrote(path, &format!("ray tree of pixel {x},{y}, JSON"));
    }
    if let Some(path) = &args.svg {
        output::atomic::write_atomic(path, output::svg::tree_svg(tree, &scene).as_bytes())?;
        super::wrote(path, &format!("ray tree of pixel {x},{y}, SVG"));
    }
    if let Some(path) = &args.html {
        let html = output::html::tree_html(&html_page(args, &tracer, tree));
        output::atomic::write_atomic(path, html.as_bytes())?;
        super::wrote(path, &format!("ray tree of pixel {x},{y}, HTML"));
    }
    Ok(())
}

/// The most rays whose steps the HTML file keeps.
pub const HTML_MAX_STEPS: usize = 400;

/// What `--html` shows: the rows of the tree, the steps of its first
/// [`HTML_MAX_STEPS`] rays (folded as the page folds them) and the SVG when the tree is
/// small enough to draw.
fn html_page<'t>(
    args: &TraceArgs,
    tracer: &crate::tracer::Tracer<'_>,
    tree: &'t crate::record::raytree::PixelTree,
) -> output::html::Page<'t> {
    let scene = tracer.scene;
    let rows = tree
        .nodes()
        .map(|n| output::html::Row {
            id: n.id,
            line: output::text::node_line(n),
            cut: crate::serve::api::cut_reason(n, scene),
        })
        .collect();
    let steps = crate::serve::steps::all_steps(tracer, tree, HTML_MAX_STEPS);
    let n = tree.nodes().count();
    let svg = if n <= crate::serve::api::SVG_MAX_RAYS {
        Ok(output::svg::tree_svg(tree, scene))
    } else {
        Err(format!(
            "this tree has {n} rays; the SVG is drawn for trees of at most {}",
            crate::serve::api::SVG_MAX_RAYS
        ))
    };
    output::html::Page {
        scene: args.scene.scene.display().to_string(),
        tree,
        rows,
        steps_left_out: n.saturating_sub(steps.len()),
        steps,
        svg,
    }
}
