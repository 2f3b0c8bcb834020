//! How far apart two answers are: the largest difference of their components.

use crate::ground::math::{is_finite3, Color, Vec3, UNIT_ROUNDOFF};

/// The largest component of `v`, in absolute value.
pub fn largest(v: Vec3) -> f64 {
    v.abs().max_element()
}

/// The largest component difference, infinite when either side is not a number.
pub fn distance(a: Vec3, b: Vec3) -> f64 {
    let d = largest(a - b);
    if d.is_nan() || !is_finite3(a) || !is_finite3(b) {
        f64::INFINITY
    } else {
        d
    }
}

/// A colour's channels, for the hints: true when `a` is within `k` u of `b` at scale `s`.
pub fn near(a: Color, b: Color, s: f64) -> bool {
    distance(a, b) <= 1e6 * UNIT_ROUNDOFF * s.max(1.0)
}
