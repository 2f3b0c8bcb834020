//! `whitted convert`: an NFF scene to a JSON scene file.

use std::path::PathBuf;

use clap::Args;

use crate::ground::error::{Error, Result};
use crate::output;
use crate::scene::{self, LoadOptions};

/// `whitted convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The NFF file to read (ending in .nff).
    pub input: PathBuf,
    /// The JSON scene file to write.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The largest image allowed, in pixels (width × height); default 4096×4096 = 16777216,
    /// at most 65536×65536 = 4294967296.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=crate::scene::MAX_PIXELS_LIMIT))]
    pub max_pixels: Option<u64>,
    /// The most vertices one polygon may have (default 10000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(3..))]
    pub max_polygon_vertices: Option<u64>,
    /// The largest NFF file read, in bytes (default 33554432 = 32 MiB).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_scene_bytes: Option<u64>,
}

/// Runs `whitted convert`: reads the NFF file, checks that it builds a scene, and writes
/// the scene file (atomically: a failed conversion leaves no file).
///
/// # Errors
/// A file that is not NFF, a scene the checks refuse, an output that cannot be written.
pub fn run(args: &ConvertArgs) -> Result<()> {
    if !scene::nff::is_nff(&args.input) {
        return Err(Error::Usage(format!(
            "{}: convert reads NFF files, named .nff",
            args.input.display()
        )));
    }
    super::check_not_the_input(&args.output, &args.input)?;
    output::atomic::check_writable(&args.output)?;
    let defaults = LoadOptions::default();
    let options = LoadOptions {
        max_pixels: args.max_pixels.unwrap_or(defaults.max_pixels),
        max_polygon_vertices: args
            .max_polygon_vertices
            .unwrap_or(defaults.max_polygon_vertices),
        max_scene_bytes: args.max_scene_bytes.unwrap_or(defaults.max_scene_bytes),
        ..defaults
    };
    let text = scene::read_text(&args.input, options.max_scene_bytes)?;
    let (json, warnings) = scene::nff::to_json(&text, &args.input, &options)?;
    for warning in &warnings {
        super::warn(&warning.located_in(&args.input));
    }
    output::atomic::write_atomic(&args.output, json.as_bytes())?;
    super::wrote(
        &args.output,
        &format!("JSON scene from {}", args.input.display()),
    );
    Ok(())
}
