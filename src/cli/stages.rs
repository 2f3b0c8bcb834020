//! `whitted stages`: one render per stage of the algorithm, in one labelled PNG.

use std::path::PathBuf;

use clap::Args;

use super::SceneArgs;
use crate::ground::error::Result;
use crate::output;
use crate::teach::strip::stages_image;
use crate::tracer::render::RenderOptions;

/// `whitted stages`.
#[derive(Debug, Args)]
pub struct StagesArgs {
    /// Scene and tracing options.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The PNG to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = super::parse_threads)]
    pub threads: Option<usize>,
}

/// Runs `whitted stages`.
///
/// # Errors
/// Bad scenes, an output that cannot be written.
pub fn run(args: &StagesArgs) -> Result<()> {
    let scene = args.scene.load()?;
    crate::teach::strip::check_sheet_size(&scene, args.scene.pixel_limit())?;
    super::check_not_an_input(&args.output, &scene)?;
    output::atomic::check_writable(&args.output)?;
    super::check_png(&args.output, "-o")?;
    let tracer = args.scene.tracer(&scene);
    let options = RenderOptions {
        threads: args.threads,
        progress: false,
    };
    let sheet = stages_image(&tracer, options)?;
    output::png::write_png(&sheet, &args.output, false)?;
    super::wrote(
        &args.output,
        &format!(
            "{}×{} PNG, {} stages",
            sheet.width,
            sheet.height,
            crate::teach::strip::stage_scenes(&scene).len()
        ),
    );
    Ok(())
}
