//! Writing case files: the reference's answers filled in (`whitted coursework answers
//! FILE`), in a layout that keeps one input on one line where it fits.

use std::path::Path;

use serde_json::Value;

use crate::ground::error::{Error, Result};
use crate::stages::kernels::Robust;

use super::cases::{parse_cases, CaseKind};

/// The default limit on the size of a case file `whitted coursework answers` reads
/// (`--max-input-bytes`): 64 MiB, as for the files `whitted diff` reads, far more than
/// any case file needs.
pub const MAX_CASE_FILE_BYTES: u64 = 64 << 20;

/// The case file at `file` (at most `max_bytes` of UTF-8 text, its size checked before
/// it is read) with the reference's answers filled in, as [`with_reference_answers`].
///
/// # Errors
/// [`Error::Read`] for a file that cannot be read or is over `max_bytes` (naming
/// `--max-input-bytes`); as [`with_reference_answers`] for a bad case file.
pub fn answered_within(file: &Path, max_bytes: u64) -> Result<String> {
    let text =
        crate::scene::read_text_limited(file, max_bytes, "a case file", "--max-input-bytes")?;
    let name = file.display().to_string();
    with_reference_answers(&text, &name, file.parent())
}

/// `text`, a case file, with every unit input's `expect` set to the reference's answer
/// (what `whitted coursework answers FILE` writes).
///
/// # Errors
/// As [`parse_cases`].
pub fn with_reference_answers(text: &str, file: &str, folder: Option<&Path>) -> Result<String> {
    let (mut parsed, cases) = parse_cases(text, file, folder)?;
    for (spec, case) in parsed.cases.iter_mut().zip(&cases) {
        if let CaseKind::Unit(inputs) = &case.kind {
            for (value, input) in spec.inputs.iter_mut().zip(inputs) {
                if let Some(object) = value.as_object_mut() {
                    let answer = input.call.run(&Robust);
                    object.insert("expect".into(), answer.to_json());
                }
            }
        }
    }
    let value = serde_json::to_value(&parsed).map_err(|e| Error::Write {
        path: file.into(),
        message: e.to_string(),
    })?;
    Ok(compact_json(&value, 0) + "\n")
}

/// The order of keys in a written case file; other keys follow, in name order.
const KEY_ORDER: &[&str] = &[
    "format",
    "assignment",
    "version",
    "tolerance",
    "time_limit_s",
    "cases",
    "name",
    "points",
    "description",
    "hard",
    "visibility",
    "method",
    "scene",
    "width",
    "height",
    "inputs",
    "e",
    "d",
    "c",
    "r",
    "p",
    "vertices",
    "t_max",
    "ia",
    "kd",
    "color",
    "n",
    "l",
    "v",
    "specular",
    "shininess",
    "reaching",
    "error",
    "normal",
    "direction",
    "origin",
    "light",
    "lights",
    "j",
    "weight",
    "eta_i",
    "eta_t",
    "il",
    "ks",
    "is",
    "kt",
    "it",
    "either",
    "note",
    "expect",
];

/// JSON as case files are written: an object's keys one per line (in the order of
/// `KEY_ORDER`), but any array or object that fits on one line (100 characters with its
/// indent) on one line, and whole numbers without `.0`.
#[must_use]
pub fn compact_json(value: &Value, indent: usize) -> String {
    fn ordered(map: &serde_json::Map<String, Value>) -> Vec<(&String, &Value)> {
        let mut entries: Vec<_> = map.iter().collect();
        let rank = |k: &str| {
            KEY_ORDER
                .iter()
                .position(|o| *o == k)
                .unwrap_or(KEY_ORDER.len())
        };
        entries.sort_by(|a, b| rank(a.0).cmp(&rank(b.0)).then(a.0.cmp(b.0)));
        entries
    }
    fn one_line(value: &Value) -> String {
        match value {
            Value::Array(items) => format!(
                "[{}]",
                items.iter().map(one_line).collect::<Vec<_>>().join(", ")
            ),
            Value::Object(map) => format!(
                "{{{}}}",
                ordered(map)
                    .iter()
                    .map(|(k, v)| format!("{}: {}", Value::String((*k).clone()), one_line(v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Value::Number(n) => {
                let text = n.to_string();
                text.strip_suffix(".0").map_or(text.clone(), str::to_string)
            }
            other => other.to_string(),
        }
    }
    let line = one_line(value);
    if line.chars().count() + indent <= 100 || !(value.is_array() || value.is_object()) {
        return line;
    }
    let inner = " ".repeat(indent + 2);
    let parts: Vec<String> = match value {
        Value::Array(items) => items
            .iter()
            .map(|v| format!("{inner}{}", compact_json(v, indent + 2)))
            .collect(),
        Value::Object(map) => ordered(map)
            .iter()
            .map(|(k, v)| {
                format!(
                    "{inner}{}: {}",
                    Value::String((*k).clone()),
                    compact_json(v, indent + 2)
                )
            })
            .collect(),
        _ => Vec::new(),
    };
    let (open, close) = if value.is_array() {
        ('[', ']')
    } else {
        ('{', '}')
    };
    format!(
        "{open}\n{}\n{}{close}",
        parts.join(",\n"),
        " ".repeat(indent)
    )
}
