//! Stage 5: reflection. The mirror direction `Rs` of the incoming ray about the normal: the
//! pseudocode's "reflection direction R" (slide 12), whose formula the slides do not give;
//! it is this project's addition, the law of reflection as Whitted (1980) uses it.

use crate::ground::math::Vec3;

/// Mirror direction of `d` about the unit normal `n` (addition: Whitted 1980 writes the same
/// direction `R = V′ + 2N` with `V′ = V / |V · N|`).
///
/// ```text
/// Rs = d − 2 (d · n) n
/// ```
/// `d`: incoming direction (towards the surface); `n`: unit normal (either side).
/// The result is unit when `d` and `n` are, and the angle to the normal is preserved.
///
/// See `lessons/06-reflection.md`.
#[must_use]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    debug_assert!((n.length() - 1.0).abs() < 1e-9, "reflect: n must be unit");
    let r = d - 2.0 * d.dot(n) * n;
    debug_assert!(
        crate::ground::math::is_finite3(r),
        "reflect: the direction must be finite"
    );
    r
}

/// The mirror direction, a unit a course may replace.
pub trait Reflection {
    /// The mirror direction of the incoming direction `d` about the unit normal `n`: the
    /// pseudocode's "compute reflection direction R" (slide 12).
    ///
    /// ```text
    /// Rs = d − 2 (d · n) n
    /// ```
    /// Reference: [`reflect`].
    #[inline]
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        reflect(d, n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflect_by_hand() {
        // d = (1, −1, 0)/√2 onto the floor n = (0, 1, 0): R = (1, 1, 0)/√2.
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        assert!((reflect(d, Vec3::Y) - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-15);
    }

    #[test]
    fn reflect_preserves_length_and_angle_and_is_an_involution() {
        let n = Vec3::new(0.3, -0.5, 0.8).normalize();
        for k in 0..100 {
            let a = f64::from(k) * 0.37;
            let d = Vec3::new(a.cos(), (1.3 * a).sin(), (0.7 * a).cos()).normalize();
            let r = reflect(d, n);
            assert!((r.length() - 1.0).abs() < 1e-15);
            assert!(
                (r.dot(n) + d.dot(n)).abs() < 1e-15,
                "angle to the normal is preserved"
            );
            assert!((reflect(r, n) - d).length() < 1e-14);
        }
    }
}
