//! JSON outputs: ray trees (`--json`, `--tree-json`, `--tree-jsonl`) and statistics.

use serde::Serialize;
use serde_json::Value;

use crate::ground::error::{Error, Result};
use crate::record::raytree::PixelTree;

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
