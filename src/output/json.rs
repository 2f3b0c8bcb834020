//! JSON outputs: ray trees (`--json`, `--tree-json`, `--tree-jsonl`) and statistics.

use serde::Serialize;
use serde_json::Value;

use crate::ground::error::{Error, Result};
use rayon::prelude::*;

use crate::record::raytree::{PixelTree, TreeRecorder};
use crate::tracer::render::in_pool;
use crate::tracer::Tracer;

/// A value as pretty JSON text.
///
/// # Errors
/// [`Error::Write`] if the value cannot be serialised (it always can for this crate's types).
pub fn to_pretty<T: Serialize>(value: &T) -> Result<String> {
    serde_json::to_string_pretty(value).map_err(|e| Error::Write {
        path: "<json>".into(),
        message: e.to_string(),
    })
}

/// One tree per line (JSON Lines), for `--tree-jsonl`.
///
/// # Errors
/// As [`to_pretty`].
pub fn to_json_lines(trees: &[PixelTree]) -> Result<String> {
    let mut text = String::new();
    for tree in trees {
        let line = serde_json::to_string(tree).map_err(|e| Error::Write {
            path: "<json>".into(),
            message: e.to_string(),
        })?;
        text.push_str(&line);
        text.push('\n');
    }
    Ok(text)
}

/// Rounds every number in `value` to `digits` significant digits, for snapshots that
/// should not change when the last bits of a float do.
pub fn round_numbers(value: &mut Value, digits: i32) {
    match value {
        Value::Number(number) => {
            if let Some(f) = number
                .as_f64()
                .filter(|_| !number.is_u64() && !number.is_i64())
            {
                if let Some(rounded) = serde_json::Number::from_f64(round_significant(f, digits)) {
                    *number = rounded;
                }
            }
        }
        Value::Array(items) => items.iter_mut().for_each(|v| round_numbers(v, digits)),
        Value::Object(map) => map.values_mut().for_each(|v| round_numbers(v, digits)),
        _ => {}
    }
}

/// `x` rounded to `digits` significant digits (0 and non-finite values unchanged;
/// a result of −0 becomes 0).
#[must_use]
pub fn round_significant(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let magnitude = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits - 1 - magnitude);
    let rounded = (x * scale).round() / scale;
    if !rounded.is_finite() {
        // Below about 1e-290 the scale overflows: such a value is kept as it is.
        return x;
    }
    // Go through the shortest decimal text so that 0.1 + 0.2 prints as 0.3.
    let text = format!("{:.*e}", (digits - 1).max(0) as usize, rounded);
    let value: f64 = text.parse().unwrap_or(rounded);
    if value == 0.0 {
        0.0
    } else {
        value
    }
}

/// The most tree nodes one chunk of [`stream_trees`] may hold at once, in the worst case
/// the scene allows: with about 700 bytes of JSON per node, some 70 MB.
pub const STREAM_CHUNK_NODES: u64 = 100_000;

/// The largest chunk of pixels [`stream_trees`] traces at once.
const STREAM_CHUNK_PIXELS: u64 = 1024;

/// Writes the ray tree of every pixel of the rectangle `(x0, y0)`–`(x1, y1)` (inclusive)
/// to `out` as JSON Lines, one pixel per line, in image order (row by row, left to right),
/// each traced exactly as [`crate::tracer::render::render`] traces it.
///
/// The pixels are traced in parallel in chunks; each tree is turned into its line as soon
/// as it is traced and the chunk's lines are written in order, so memory holds one chunk,
/// not the region, and the file is the same for any thread count. A chunk holds at most
/// [`STREAM_CHUNK_NODES`] nodes in the scene's worst case (and never fewer than one pixel,
/// whose tree `max_tree_nodes` bounds): each tree over `max_tree_nodes` nodes is an error,
/// found before it is recorded.
///
/// # Errors
/// [`Error::Usage`] for a tree over `max_tree_nodes` nodes or a thread pool that cannot be
/// built; [`Error::Write`] if `out` fails.
pub fn stream_trees(
    tracer: &Tracer<'_>,
    (x0, y0, x1, y1): (u32, u32, u32, u32),
    max_tree_nodes: u64,
    threads: Option<usize>,
    out: &mut (dyn std::io::Write + Send),
) -> Result<()> {
    let width = u64::from(x1 - x0) + 1;
    let count = width * (u64::from(y1 - y0) + 1);
    let bound = crate::tracer::budget::worst_case_per_pixel(tracer.scene, tracer.sampling).nodes;
    let check = bound > max_tree_nodes as f64;
    let per_pixel = bound.clamp(1.0, max_tree_nodes as f64);
    let chunk = ((STREAM_CHUNK_NODES as f64 / per_pixel) as u64).clamp(1, STREAM_CHUNK_PIXELS);
    let pixel = |i: u64| (x0 + (i % width) as u32, y0 + (i / width) as u32);
    let line = |i: u64| -> Result<String> {
        let (x, y) = pixel(i);
        if check {
            crate::tracer::budget::check_tree_sizes(tracer, [(x, y)], max_tree_nodes)?;
        }
        let mut recorder = TreeRecorder::new(tracer.scene);
        tracer.trace_pixel(x, y, &mut recorder);
        to_json_lines(&recorder.trees)
    };
    in_pool(threads, || -> Result<()> {
        let mut start = 0;
        while start < count {
            let end = (start + chunk).min(count);
            let lines: Vec<Result<String>> = (start..end).into_par_iter().map(line).collect();
            for text in lines {
                out.write_all(text?.as_bytes()).map_err(|e| Error::Write {
                    path: "<tree-jsonl>".into(),
                    message: e.to_string(),
                })?;
            }
            start = end;
        }
        Ok(())
    })?
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(round_significant(0.123_456_789, 6), 0.123_457);
        assert_eq!(round_significant(-98_765.432_1, 3), -98_800.0);
        assert_eq!(round_significant(1e-20 * 1.234_567_8, 2), 1.2e-20);
        assert_eq!(round_significant(-1e-300, 2), -1e-300);
    }

    #[test]
    fn rounding_leaves_integers_alone() {
        let mut v = serde_json::json!({"a": [1, 2.123456789], "b": {"c": 7}});
        round_numbers(&mut v, 3);
        assert_eq!(v, serde_json::json!({"a": [1, 2.12], "b": {"c": 7}}));
    }

    #[test]
    fn tiny_values_stay_finite() {
        for x in [1e-300, -5e-324, 1e-310, 2.5e-290] {
            let r = round_significant(x, 6);
            assert!(r.is_finite(), "{x} became {r}");
            assert!((r - x).abs() <= x.abs() * 1e-5, "{x} became {r}");
        }
    }
}
