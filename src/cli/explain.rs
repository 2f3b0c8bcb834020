//! `whitted explain`: one pixel worked out step by step with the lecture's formulas.

use clap::{Args, ValueEnum};

use super::{parse_pixel, SceneArgs};
use crate::ground::error::Result;
use crate::teach::explain::{explain, explain_with_search, to_json, to_markdown, to_text, Stage};
use crate::tracer::render::trace_pixels;

/// How `whitted explain` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Indented text for the terminal.
    Text,
    /// Markdown with TeX formulas, for a lesson page.
    Markdown,
    /// The same steps as JSON data.
    Json,
}

/// `whitted explain`.
#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// Scene and tracing options.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The pixel to explain: X,Y from the top-left (0,0).
    #[arg(long, value_parser = parse_pixel, allow_hyphen_values = true)]
    pub pixel: (u32, u32),
    /// Only the steps of this stage (repeatable).
    #[arg(long, value_enum)]
    pub stage: Vec<Stage>,
    /// Only ray N of the pixel's tree (its number in `whitted trace`, #1 the first viewing
    /// ray): its own steps and the steps that spawn it, with its path from the viewing ray.
    #[arg(long, value_name = "N", conflicts_with = "depth")]
    pub ray: Option<u32>,
    /// Only explain the rays down to depth D of the tree (1: the viewing rays). This only
    /// shortens the explanation: every ray is still traced (to limit tracing, use
    /// --max-depth).
    #[arg(long, value_name = "D")]
    pub depth: Option<u32>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// The most nodes (rays traced and branches cut) a recorded ray tree may have; a
    /// larger tree is refused before it is built (default 20000).
    #[arg(long, default_value_t = crate::tracer::budget::DEFAULT_MAX_TREE_NODES,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_tree_nodes: u64,
}

/// Runs `whitted explain`.
///
/// # Errors
/// Bad scenes, a pixel outside the image, a `--ray` the pixel's tree does not have.
pub fn run(args: &ExplainArgs) -> Result<()> {
    let scene = args.scene.load()?;
    scene.check_pixel(args.pixel)?;
    let tracer = args.scene.tracer(&scene);
    crate::tracer::budget::check_tree_sizes(&tracer, [args.pixel], args.max_tree_nodes)?;
    let trees = trace_pixels(&tracer, &[args.pixel]);
    // The accelerator's searches are explained when asked for (--stage search).
    let mut explanation = if args.stage.contains(&Stage::Search) {
        explain_with_search(&tracer, &trees[0])
    } else {
        explain(&tracer, &trees[0])
    };
    if let Some(id) = args.ray {
        explanation = explanation.ray(&trees[0], id)?;
    }
    if let Some(depth) = args.depth {
        explanation = explanation.down_to(depth);
    }
    let explanation = explanation.only(&args.stage);
    let mut text = match args.format {
        Format::Text => to_text(&explanation),
        Format::Markdown => to_markdown(&explanation),
        Format::Json => to_json(&explanation)?,
    };
    if args.format == Format::Text && explanation.steps.is_empty() {
        text.push_str("\n(nothing to explain: no step of the stages and rays asked for)\n");
    }
    crate::output::write_stdout(&text)?;
    Ok(())
}
