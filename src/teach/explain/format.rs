//! How numbers are printed in an explanation: four decimals, no negative zero, negative
//! numbers in parentheses inside a formula, vectors as `(x, y, z)`. Every stage module
//! prints through these, so the text, markdown and JSON outputs agree digit for digit.

use crate::ground::math::Vec3;

/// A number inside a substituted formula: as [`num`], in parentheses when negative, so that
/// `(−9.9999)²` and `+ (−0.2730)·x` read as the arithmetic they stand for.
#[must_use]
pub fn signed_term(x: f64) -> String {
    let s = num(x);
    if s.starts_with('-') {
        format!("({s})")
    } else {
        s
    }
}

/// A number as printed: four decimals, no negative zero.
#[must_use]
pub fn num(x: f64) -> String {
    let s = format!("{x:.4}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// A number that may be far below one unit, so that it can be read: as [`num`], or with
/// two significant digits and an exponent when it is smaller than 10⁻³ (`2.7e-5`, where
/// [`num`] would print `0.0000`).
#[must_use]
pub fn readable(x: f64) -> String {
    if x != 0.0 && x.abs() < 1e-3 {
        format!("{x:.1e}")
    } else {
        num(x)
    }
}

/// A vector as printed: `(x, y, z)`; a vector beside zero (every coordinate printing as
/// `0.0000`, not all of them zero) with its digits kept (as `readable` prints them), so that a hit
/// point next to the origin reads `(-1.9e-6, 0.0000, -4.5e-5)`.
#[must_use]
pub fn vec3(v: Vec3) -> String {
    let tiny = [v.x, v.y, v.z].iter().all(|x| x.abs() < 5e-5);
    let show = if tiny && v != Vec3::ZERO {
        readable
    } else {
        num
    };
    format!("({}, {}, {})", show(v.x), show(v.y), show(v.z))
}

/// A vector as numbers, for [`super::Calc::value`].
pub(super) fn values(v: Vec3) -> Vec<f64> {
    vec![v.x, v.y, v.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_without_negative_zero() {
        assert_eq!(num(-0.00001), "0.0000");
        assert_eq!(num(-0.5), "-0.5000");
        assert_eq!(vec3(Vec3::new(1.0, -0.0, 2.5)), "(1.0000, 0.0000, 2.5000)");
        assert_eq!(
            vec3(Vec3::new(-1.94e-6, 0.0, -4.5e-5)),
            "(-1.9e-6, 0.0000, -4.5e-5)"
        );
        assert_eq!(vec3(Vec3::new(2e-5, 0.5, 0.0)), "(0.0000, 0.5000, 0.0000)");
        assert_eq!(vec3(Vec3::ZERO), "(0.0000, 0.0000, 0.0000)");
        assert_eq!(readable(2.7e-5), "2.7e-5");
        assert_eq!(readable(-1.94e-6), "-1.9e-6");
        assert_eq!(readable(0.0), "0.0000");
        assert_eq!(readable(0.25), "0.2500");
    }
}
