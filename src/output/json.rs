//! JSON outputs: ray trees (`--json`, `--tree-json`, `--tree-jsonl`) and statistics.

use serde::Serialize;
use serde_json::Value;

use crate::ground::error::{Error, Result};
use rayon::prelude::*;

use crate::record::raytree::{PixelTree, TreeRecorder};
use crate::tracer::render::in_pool;
use crate::tracer::Tracer;

/// The deepest nesting whose lines are indented further: below it, lines keep the
/// indentation of this level. A ray tree nests two levels per generation, so a tree down
/// to depth 6 is indented in full, and the bytes of a deeper tree grow with its nodes, not
/// with depth × nodes (at `max_depth` 64, full indentation would be some 260 spaces a line).
pub const MAX_INDENT_LEVELS: usize = 16;

/// Pretty JSON, two spaces per level as `serde_json`'s own pretty printer, but indented at
/// most [`MAX_INDENT_LEVELS`] levels deep.
#[derive(Clone, Copy, Debug, Default)]
pub struct BoundedPretty {
    level: usize,
    has_value: bool,
}

impl BoundedPretty {
    fn indent<W: ?Sized + std::io::Write>(&self, out: &mut W) -> std::io::Result<()> {
        const SPACES: &[u8] = &[b' '; 2 * MAX_INDENT_LEVELS];
        out.write_all(&SPACES[..2 * self.level.min(MAX_INDENT_LEVELS)])
    }

    fn open<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
        bracket: &[u8],
    ) -> std::io::Result<()> {
        self.level += 1;
        self.has_value = false;
        out.write_all(bracket)
    }

    fn close<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
        bracket: &[u8],
    ) -> std::io::Result<()> {
        self.level -= 1;
        if self.has_value {
            out.write_all(b"\n")?;
            self.indent(out)?;
        }
        out.write_all(bracket)
    }

    fn item<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        out.write_all(if first { b"\n" } else { b",\n" })?;
        self.indent(out)
    }
}

impl serde_json::ser::Formatter for BoundedPretty {
    fn begin_array<W: ?Sized + std::io::Write>(&mut self, out: &mut W) -> std::io::Result<()> {
        self.open(out, b"[")
    }
    fn end_array<W: ?Sized + std::io::Write>(&mut self, out: &mut W) -> std::io::Result<()> {
        self.close(out, b"]")
    }
    fn begin_array_value<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.item(out, first)
    }
    fn end_array_value<W: ?Sized + std::io::Write>(&mut self, _out: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
    fn begin_object<W: ?Sized + std::io::Write>(&mut self, out: &mut W) -> std::io::Result<()> {
        self.open(out, b"{")
    }
    fn end_object<W: ?Sized + std::io::Write>(&mut self, out: &mut W) -> std::io::Result<()> {
        self.close(out, b"}")
    }
    fn begin_object_key<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.item(out, first)
    }
    fn begin_object_value<W: ?Sized + std::io::Write>(
        &mut self,
        out: &mut W,
    ) -> std::io::Result<()> {
        out.write_all(b": ")
    }
    fn end_object_value<W: ?Sized + std::io::Write>(
        &mut self,
        _out: &mut W,
    ) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

/// Writes `value` as pretty JSON ([`BoundedPretty`]) to `out`.
///
/// # Errors
/// The writer's.
pub fn write_pretty_to<T: Serialize + ?Sized>(
    value: &T,
    out: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let mut serializer = serde_json::Serializer::with_formatter(out, BoundedPretty::default());
    value
        .serialize(&mut serializer)
        .map_err(std::io::Error::other)
}

/// A value as pretty JSON text ([`BoundedPretty`]).
///
/// # Errors
/// [`Error::Write`] if the value cannot be serialised (it always can for this crate's types).
pub fn to_pretty<T: Serialize + ?Sized>(value: &T) -> Result<String> {
    let mut bytes = Vec::new();
    write_pretty_to(value, &mut bytes).map_err(|e| Error::Write {
        path: "<json>".into(),
        message: e.to_string(),
    })?;
    String::from_utf8(bytes).map_err(|e| Error::Write {
        path: "<json>".into(),
        message: e.to_string(),
    })
}

/// Writes `value` as pretty JSON ([`BoundedPretty`]) to the file at `path`, as it is
/// serialised (no copy of the whole text in memory) and put in place all at once
/// ([`crate::output::atomic::AtomicFile`]).
///
/// # Errors
/// [`Error::Write`] if the file cannot be written.
pub fn write_pretty<T: Serialize + ?Sized>(path: &std::path::Path, value: &T) -> Result<()> {
    let mut file = crate::output::atomic::AtomicFile::create(path)?;
    write_pretty_to(value, &mut file).map_err(|e| file.error(&e))?;
    file.commit()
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
    fn shallow_json_is_printed_as_serde_json_prints_it() {
        let v =
            serde_json::json!({"a": [1, [], {}, {"b": [2.5, "x"]}], "c": null, "d": {"e": true}});
        assert_eq!(
            to_pretty(&v).unwrap(),
            serde_json::to_string_pretty(&v).unwrap()
        );
    }

    #[test]
    fn indentation_stops_growing_at_its_bound() {
        let mut v = serde_json::json!(1);
        for _ in 0..40 {
            v = serde_json::json!({ "k": [v] });
        }
        let text = to_pretty(&v).unwrap();
        let widest = text.lines().map(|l| l.len() - l.trim_start().len()).max();
        assert_eq!(widest, Some(2 * MAX_INDENT_LEVELS));
        let back: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back, v, "the text is the same JSON");
    }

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
