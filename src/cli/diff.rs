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
    /// With --images: where to write the heat map of A's difference from B.
    #[arg(long, default_value = "diff-heat.png")]
    pub heat: PathBuf,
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

/// The trees of a file: one tree, or an array of them.
fn read_trees(path: &Path) -> Result<Vec<PixelTree>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Usage(format!("cannot read {}: {e}", path.display())))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        Error::Usage(format!(
            "{}:{}:{}: not JSON: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })?;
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

/// A PNG as linear colours, `byte / 255` per channel.
fn read_png(path: &Path) -> Result<Image> {
    let (width, height, rgb) = crate::scene::image::decode_png(path)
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
    let (a, b) = (read_trees(&args.a)?, read_trees(&args.b)?);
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
    crate::output::print_stdout(&text);
    if args.format == Format::Json {
        crate::output::print_stdout("\n");
    }
    if diffs.iter().all(TreeDiff::is_same) {
        Ok(())
    } else {
        Err(Error::Status(1))
    }
}

fn run_images(args: &DiffArgs) -> Result<()> {
    super::check_png(&args.heat, "--heat")?;
    output::atomic::check_writable(&args.heat)?;
    let (a, b) = (read_png(&args.a)?, read_png(&args.b)?);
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
    crate::output::print_stdout(&text);
    if found.is_same() {
        Ok(())
    } else {
        Err(Error::Status(1))
    }
}
