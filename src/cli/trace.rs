//! `whitted trace`: one pixel's ray tree, as text, JSON and SVG.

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
    let outputs: Vec<&PathBuf> = [args.json.as_ref(), args.svg.as_ref()]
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
        output::atomic::write_atomic(path, output::json::to_pretty(tree)?.as_bytes())?;
        super::wrote(path, &format!("ray tree of pixel {x},{y}, JSON"));
    }
    if let Some(path) = &args.svg {
        output::atomic::write_atomic(path, output::svg::tree_svg(tree, &scene).as_bytes())?;
        super::wrote(path, &format!("ray tree of pixel {x},{y}, SVG"));
    }
    Ok(())
}
