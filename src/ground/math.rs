//! Vectors, colours and the floating-point error bounds the robust kernels rely on.
//!
//! Everything is `f64` (`glam::DVec3`): a student's hand computation and the tracer's
//! agree to many digits, and the error bounds below are those of pbrt-v4 §6.8.

pub use glam::{DVec2 as Vec2, DVec3 as Vec3};

/// A linear RGB colour; each channel is an intensity, 1.0 is "full".
pub type Color = glam::DVec3;

/// Unit roundoff of `f64`: half the distance from 1.0 to the next float, u = 2⁻⁵³.
pub const UNIT_ROUNDOFF: f64 = f64::EPSILON * 0.5;

/// The classic bound on `n` successive rounding errors (Higham; pbrt-v4 `gamma`).
///
/// ```text
/// γn = n·u / (1 − n·u)
/// ```
/// A value computed with `n` floating-point operations from exact inputs lies within
/// `γn·|x|` of the exact result `x`.
#[must_use]
pub fn gamma(n: u32) -> f64 {
    let nu = f64::from(n) * UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// Moves the origin of a ray spawned at `p` off the surface, to the side that `w` leaves on.
///
/// ```text
/// offset = (|n| · p_err) n     pushed to the side of w:  sign(w · n)
/// origin = p + offset, each coordinate rounded one more float away from p
/// ```
/// `p`: the computed hit point; `p_err`: a componentwise bound on its rounding error;
/// `n`: the surface normal (either orientation); `w`: the new ray's direction.
/// The new origin lies outside the box of points that `p` may stand for, so the ray
/// cannot hit the surface it starts on, at every scale and translation (pbrt-v4
/// `OffsetRayOrigin`). No fixed epsilon is involved.
#[must_use]
pub fn offset_ray_origin(p: Vec3, p_err: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let distance = n.abs().dot(p_err);
    let mut offset = distance * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut origin = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            origin[i] = origin[i].next_up();
        } else if offset[i] < 0.0 {
            origin[i] = origin[i].next_down();
        }
    }
    origin
}

/// True when every component of `v` is a finite number (no NaN, no infinity).
#[must_use]
pub fn is_finite3(v: Vec3) -> bool {
    v.x.is_finite() && v.y.is_finite() && v.z.is_finite()
}

/// Linear-to-8-bit quantisation of one channel, as the PNG stores it.
///
/// ```text
/// byte = round(255 · clamp(c, 0, 1))
/// ```
/// NaN (which the tracer never produces) maps to 0.
#[must_use]
pub fn quantize(c: f64) -> u8 {
    // `as` saturates and maps NaN to 0.
    (255.0 * c.clamp(0.0, 1.0)).round() as u8
}

/// The sRGB transfer curve (IEC 61966-2-1), applied by `--srgb` before quantising.
///
/// ```text
/// c ≤ 0.0031308:  12.92 c          otherwise:  1.055 c^(1/2.4) − 0.055
/// ```
#[must_use]
pub fn srgb_encode(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The largest absolute component of `v`, and its axis (0 = x, 1 = y, 2 = z).
#[must_use]
pub fn max_axis(v: Vec3) -> usize {
    let a = v.abs();
    if a.x > a.y {
        if a.x > a.z {
            0
        } else {
            2
        }
    } else if a.y > a.z {
        1
    } else {
        2
    }
}

/// `v` with its components reordered to `(v[x], v[y], v[z])`.
#[must_use]
pub fn permute(v: Vec3, x: usize, y: usize, z: usize) -> Vec3 {
    let a = v.to_array();
    Vec3::new(a[x], a[y], a[z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_slightly_more_than_n_u() {
        assert!(gamma(1) > UNIT_ROUNDOFF && gamma(1) < 1.000_001 * UNIT_ROUNDOFF);
        assert!(gamma(5) > 5.0 * UNIT_ROUNDOFF);
    }

    #[test]
    fn offset_goes_to_the_side_of_w_and_rounds_away() {
        let p = Vec3::new(1.0, 0.0, -0.0);
        let err = Vec3::splat(1e-12);
        let n = Vec3::new(0.0, 1.0, 0.0);
        let up = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.9, 0.0));
        let down = offset_ray_origin(p, err, n, Vec3::new(0.3, -0.9, 0.0));
        assert!(up.y >= 1e-12);
        assert!(down.y < 0.0);
        // Only the normal's axis moves.
        assert_eq!(up.x, 1.0);
        assert_eq!(up.z, -0.0);
    }

    #[test]
    fn offset_at_a_zero_coordinate_crosses_zero() {
        // At y = 0 with a denormal-sized error bound the origin still moves off the plane,
        // to the right side, in both directions (next_up(−0) > 0, next_down(0) < 0).
        let err = Vec3::new(0.0, 1e-300, 0.0);
        assert!(offset_ray_origin(Vec3::new(1.0, -0.0, 0.0), err, Vec3::Y, Vec3::Y).y > 0.0);
        assert!(offset_ray_origin(Vec3::new(1.0, 0.0, 0.0), err, Vec3::Y, Vec3::NEG_Y).y < 0.0);
        assert!((-0.0f64).next_up() > 0.0 && 0.0f64.next_down() < 0.0);
    }

    #[test]
    fn quantize_rounds_and_clamps() {
        assert_eq!(quantize(0.5), 128); // 127.5 rounds half away from zero
        assert_eq!(quantize(-1.0), 0);
        assert_eq!(quantize(7.0), 255);
        assert_eq!(quantize(f64::NAN), 0);
        assert_eq!(quantize(100.0 / 255.0), 100);
    }

    #[test]
    fn srgb_curve_endpoints_and_midpoint() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        // 18% grey encodes to about 46%.
        assert!((srgb_encode(0.18) - 0.4614).abs() < 1e-3);
    }

    #[test]
    fn max_axis_picks_the_largest_magnitude() {
        assert_eq!(max_axis(Vec3::new(-5.0, 1.0, 2.0)), 0);
        assert_eq!(max_axis(Vec3::new(0.0, -3.0, 2.0)), 1);
        assert_eq!(max_axis(Vec3::new(0.0, 0.0, 0.0)), 2);
    }
}
