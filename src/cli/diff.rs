//! `whitted diff`: two ray trees node by node, or two pictures pixel by pixel.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use crate::ground::error::{Error, Result};
use crate::ground::math::Color;
use crate::output;
use crate::record::raytree::PixelTree;
use crate::teach::diff::{diff_images, diff_trees, to_text, Quantity, Tolerances, TreeDiff};
use crate::tracer::render::Image;

/// How `whitted diff` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// One line per difference.
    Text,
    /// The differences as JSON data.
    Json,
}

/// `whitted diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// Tree A: a JSON file from `trace --json` or `render --tree-json` (or a PNG with --images).
    pub a: PathBuf,
    /// Tree B, compared with A.
    pub b: PathBuf,
    /// Compare two PNG pictures instead of two trees.
    #[arg(long)]
    pub images: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// A quantity's tolerance as NAME=K, meaning |a − b| ≤ K · u · scale (u = 2⁻⁵³);
    /// NAME is t, point, direction, color, ... or all (default 4096 for every quantity).
    /// Repeatable.
    #[arg(long = "tolerance", value_parser = parse_tolerance)]
    pub tolerances: Vec<(Option<Quantity>, f64)>,
    /// With --images: where to write the heat map of A's difference from B (never one of
    /// the two pictures).
    #[arg(long, default_value = "diff-heat.png")]
    pub heat: PathBuf,
    /// The largest file read, A or B, in bytes (default 67108864 = 64 MiB), checked from
    /// its size before it is read.
    #[arg(long, default_value_t = MAX_INPUT_BYTES, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_input_bytes: u64,
    /// With --images: the largest picture, in pixels (default 4096×4096 = 16777216),
    /// checked from the PNG's header before it is decoded.
    #[arg(long, default_value_t = crate::scene::MAX_PIXELS,
          value_parser = clap::value_parser!(u64).range(1..=crate::scene::MAX_PIXELS_LIMIT))]
    pub max_pixels: u64,
}

/// The default limit on the size of a file `whitted diff` reads (`--max-input-bytes`): 64 MiB,
/// the trees of many pixels or a large picture, checked from the file's size before it is
/// read.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The bytes of an input file, at most `limit` of them (see [`crate::scene::read_limited`]).
///
/// # Errors
/// [`Error::Usage`] naming the file and why.
pub(super) fn read_input(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    crate::scene::read_limited(path, limit, what, "--max-input-bytes")
        .map_err(|e| Error::Usage(format!("cannot read {}: {e}", path.display())))
}

fn parse_tolerance(text: &str) -> std::result::Result<(Option<Quantity>, f64), String> {
    let (name, k) = text
        .split_once('=')
        .ok_or_else(|| format!("\"{text}\": expected NAME=K, e.g. t=1e6"))?;
    let k: f64 = k
        .trim()
        .parse()
        .ok()
        .filter(|k: &f64| k.is_finite() && *k >= 0.0)
        .ok_or_else(|| format!("\"{text}\": K must be a number ≥ 0"))?;
    let name = name.trim();
    if name == "all" {
        return Ok((None, k));
    }
    match Quantity::from_name(name) {
        Some(quantity) => Ok((Some(quantity), k)),
        None => {
            let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
            Err(format!(
                "unknown quantity \"{name}\"; expected all or one of {}",
                names.join(", ")
            ))
        }
    }
}

/// The deepest nesting of arrays and objects a tree file may have: a tree of the deepest
/// `max_depth` nests two levels per generation, under an array of trees, the tree, its
/// samples, and a node's hit point.
pub const MAX_TREE_NESTING: usize = 2 * crate::scene::MAX_DEPTH_LIMIT as usize + 8;

/// The line and column (from 1) where `bytes`, read as JSON, first nest arrays and objects
/// more than `limit` levels deep; `None` if they never do.
fn too_deep(bytes: &[u8], limit: usize) -> Option<(usize, usize)> {
    let (mut depth, mut in_string, mut escaped) = (0usize, false, false);
    let (mut line, mut line_start) = (1, 0);
    for (i, &b) in bytes.iter().enumerate() {
        if in_string {
            match (escaped, b) {
                (true, _) => escaped = false,
                (false, b'\\') => escaped = true,
                (false, b'"') => in_string = false,
                _ => {}
            }
            continue;
        }
        match b {
            b'"' => in_string = true,
            b'[' | b'{' => {
                depth += 1;
                if depth > limit {
                    return Some((line, i - line_start + 1));
                }
            }
            b']' | b'}' => depth = depth.saturating_sub(1),
            b'\n' => (line, line_start) = (line + 1, i + 1),
            _ => {}
        }
    }
    None
}

/// The trees of a file: one tree, or an array of them; at most `limit` bytes, nested at
/// most [`MAX_TREE_NESTING`] levels (checked before it is parsed, which then needs no
/// other bound on its recursion).
fn read_trees(path: &Path, limit: u64) -> Result<Vec<PixelTree>> {
    use serde::Deserialize;
    let bytes = read_input(path, limit, "a tree file")?;
    if let Some((line, column)) = too_deep(&bytes, MAX_TREE_NESTING) {
        return Err(Error::Usage(format!(
            "{}:{line}:{column}: nested more than {MAX_TREE_NESTING} levels deep, deeper \
             than any ray tree (max_depth is at most {})",
            path.display(),
            crate::scene::MAX_DEPTH_LIMIT
        )));
    }
    let not_json = |e: serde_json::Error| {
        Error::Usage(format!(
            "{}:{}:{}: not JSON: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    };
    let mut deserializer = serde_json::Deserializer::from_slice(&bytes);
    deserializer.disable_recursion_limit();
    let value = serde_json::Value::deserialize(&mut deserializer).map_err(not_json)?;
    deserializer.end().map_err(not_json)?;
    let parsed = if value.is_array() {
        serde_json::from_value::<Vec<PixelTree>>(value)
    } else {
        serde_json::from_value::<PixelTree>(value).map(|tree| vec![tree])
    };
    parsed.map_err(|e| {
        Error::Usage(format!(
            "{}: not a ray tree (whitted trace --json writes one): {e}",
            path.display()
        ))
    })
}

/// A PNG as linear colours, `byte / 255` per channel: a file of at most `max_bytes`, a
/// picture of at most `max_pixels` (checked from its header before anything is decoded).
fn read_png(path: &Path, max_bytes: u64, max_pixels: u64) -> Result<Image> {
    let bytes = read_input(path, max_bytes, "a picture")?;
    let within = |width: u32, height: u32| {
        let pixels = u64::from(width) * u64::from(height);
        if pixels > max_pixels {
            return Err(format!(
                "its header says {width}×{height} = {pixels} pixels, more than the limit of \
                 {max_pixels}; pass --max-pixels {pixels} to compare it"
            ));
        }
        Ok(())
    };
    let (width, height, rgb) = crate::scene::image::decode_png_bytes_within(&bytes, within)
        .map_err(|e| Error::Usage(format!("cannot read {} as a PNG: {e}", path.display())))?;
    Ok(Image {
        width,
        height,
        pixels: rgb
            .chunks_exact(3)
            .map(|p| Color::new(p[0].into(), p[1].into(), p[2].into()) / 255.0)
            .collect(),
    })
}

/// Runs `whitted diff`: exit code 0 when A and B agree, 1 when they differ, 2 when they
/// cannot be compared.
///
/// # Errors
/// [`Error::Usage`] for files that cannot be read or compared; [`Error::Status`]`(1)` when
/// they differ (after printing how).
pub fn run(args: &DiffArgs) -> Result<()> {
    if args.images {
        return run_images(args);
    }
    let mut tolerances = Tolerances::default();
    for &(quantity, k) in &args.tolerances {
        tolerances = match quantity {
            Some(quantity) => tolerances.with(quantity, k),
            None => Tolerances::uniform(k),
        };
    }
    let limit = args.max_input_bytes;
    let (a, b) = (read_trees(&args.a, limit)?, read_trees(&args.b, limit)?);
    if a.len() != b.len() {
        return Err(Error::Usage(format!(
            "{} has {} tree(s) and {} has {}: give files of the same pixels",
            args.a.display(),
            a.len(),
            args.b.display(),
            b.len()
        )));
    }
    let diffs: Vec<TreeDiff> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| diff_trees(x, y, &tolerances))
        .collect();
    let text = match args.format {
        Format::Json => {
            if let [one] = diffs.as_slice() {
                output::json::to_pretty(one)?
            } else {
                output::json::to_pretty(&diffs)?
            }
        }
        Format::Text => diffs
            .iter()
            .map(|d| format!("pixel ({}, {}): {}", d.pixel[0], d.pixel[1], to_text(d)))
            .collect(),
    };
    crate::output::write_stdout(&text)?;
    if args.format == Format::Json {
        crate::output::write_stdout("\n")?;
    }
    if diffs.iter().all(TreeDiff::is_same) {
        Ok(())
    } else {
        Err(Error::Status(1))
    }
}

fn run_images(args: &DiffArgs) -> Result<()> {
    super::check_png(&args.heat, "--heat")?;
    for input in [&args.a, &args.b] {
        super::check_not_the_input(&args.heat, input)?;
    }
    output::atomic::check_writable(&args.heat)?;
    let (bytes, pixels) = (args.max_input_bytes, args.max_pixels);
    let (a, b) = (
        read_png(&args.a, bytes, pixels)?,
        read_png(&args.b, bytes, pixels)?,
    );
    let (found, heat) = diff_images(&a, &b)?;
    let error = &found.error;
    let text = match args.format {
        Format::Json => output::json::to_pretty(&found)? + "\n",
        Format::Text => format!(
            "{} against {}: {}×{}\nRMSE {:.6}, PSNR {}, largest difference {:.6} ({}/255)\n{} pixel(s) differ, {:.2}% by more than 1/255\nheat map: {}\n",
            args.a.display(),
            args.b.display(),
            found.size[0],
            found.size[1],
            error.rmse,
            error
                .psnr_db
                .map_or_else(|| "none (identical)".to_string(), |p| format!("{p:.2} dB")),
            error.max_difference,
            (error.max_difference * 255.0).round(),
            found.differing_pixels,
            100.0 * error.share_over_one_step,
            args.heat.display()
        ),
    };
    output::png::write_png(&heat, &args.heat, false)?;
    crate::output::write_stdout(&text)?;
    if found.is_same() {
        Ok(())
    } else {
        Err(Error::Status(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_counted_outside_strings_and_located() {
        assert_eq!(too_deep(br#"{"a": [1, {"b": "[[[["}]}"#, 3), None);
        assert_eq!(too_deep(b"[\n [[\"\\\"[\"]]]", 2), Some((2, 3)));
        assert_eq!(too_deep(b"[[]]", 1), Some((1, 2)));
    }
}
