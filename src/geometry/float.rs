//! The floating-point type the intersection kernels compute in: `f64` for the tracer, `f32`
//! for the precision axis of `whitted cost`.
//!
//! Each kernel in [`super::sphere`] and [`super::polygon`] is written once, generic over
//! [`Float`], and instantiated twice: the `f64` functions there (`intersect_sphere`,
//! `intersect_triangle`, ...) and their `f32` twins in [`super::precision`]. A fix to a
//! formula therefore lands in both precisions. The trait holds only what the kernels use:
//! the four operations, `√`, `|x|`, `copysign`, the unit roundoff, rounding in from `f64`
//! and widening back, and a 3-vector type (glam's `DVec3` and `Vec3`, whose own methods do
//! the arithmetic, so the `f64` instantiation does the same operations in the same order
//! as a kernel written for `DVec3` directly, and gives the same bits).

use std::fmt::Debug;
use std::ops::{Add, Div, Index, Mul, Neg, Sub};

use crate::ground::math::Vec3;

/// A floating-point type the kernels can compute in (`f64` or `f32`).
pub trait Float:
    Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The 3-vector of this precision.
    type V3: Vector3<Self>;
    /// `0`.
    const ZERO: Self;
    /// `1`.
    const ONE: Self;
    /// The unit roundoff `u`: half the distance from 1 to the next float (2⁻⁵³ or 2⁻²⁴).
    const UNIT_ROUNDOFF: Self;
    /// Whether the sphere kernels take their lengths with a square root:
    /// `Δ = (R + l)(R − l)` with `l = |f − (f · d̂) d̂|`, and `t_min = 8 u (|f| + R)`.
    /// Otherwise (`f64`) the forms without one: `Δ = R² − l²`, `t_min = 8 u (|f|₁ + R)`.
    /// The `f32` kernels keep the square-root forms (lesson 11 and its answers quote
    /// numbers measured with them); the choice is made here, in one place, so that the
    /// rest of each formula is shared.
    const SQUARE_ROOT_SPHERE_FORMS: bool;

    /// The nearest value of this type to `x` (exact for `f64`).
    fn from_f64(x: f64) -> Self;
    /// The value as an `f64` (always exact).
    fn to_f64(self) -> f64;
    /// The nearest value of this type to `n`.
    fn from_u32(n: u32) -> Self;
    /// `√self`.
    #[must_use]
    fn sqrt(self) -> Self;
    /// `|self|`.
    #[must_use]
    fn abs(self) -> Self;
    /// `|self|` with the sign of `sign`.
    #[must_use]
    fn copysign(self, sign: Self) -> Self;
    /// True for NaN.
    fn is_nan(self) -> bool;
    /// `v` rounded to this precision, componentwise.
    fn vec3(v: Vec3) -> Self::V3;
    /// `v` widened to `f64` (exact).
    fn widen(v: Self::V3) -> Vec3;
    /// Three values widened to `f64` (exact; for `f64` the array itself, moved whole).
    fn widen_array(a: [Self; 3]) -> [f64; 3];

    /// `γn` in this precision (see [`crate::ground::math::gamma`]).
    ///
    /// ```text
    /// γn = n·u / (1 − n·u)
    /// ```
    #[must_use]
    fn gamma(n: u32) -> Self {
        let nu = Self::from_u32(n) * Self::UNIT_ROUNDOFF;
        nu / (Self::ONE - nu)
    }
}

/// The 3-vector operations the kernels use, with glam's arithmetic.
pub trait Vector3<F: Copy>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<F, Output = Self> + Index<usize, Output = F>
{
    /// The vector `(x, y, z)`.
    fn new(x: F, y: F, z: F) -> Self;
    /// The first component.
    fn x(self) -> F;
    /// The second component.
    fn y(self) -> F;
    /// The third component.
    fn z(self) -> F;
    /// `self · other`, summed `x`, `y`, `z` in that order.
    fn dot(self, other: Self) -> F;
    /// `self × other`.
    #[must_use]
    fn cross(self, other: Self) -> Self;
    /// `|self|`.
    fn length(self) -> F;
    /// The componentwise absolute value.
    #[must_use]
    fn abs(self) -> Self;
    /// The largest component.
    fn max_element(self) -> F;

    /// `self` with its components reordered to `(v[x], v[y], v[z])` (see
    /// [`crate::ground::math::permute`]).
    #[must_use]
    fn permute(self, x: usize, y: usize, z: usize) -> Self {
        Self::new(self[x], self[y], self[z])
    }
}

/// Implements [`Vector3`] for a glam vector by calling its own methods.
macro_rules! glam_vector3 {
    ($vector:ty, $float:ty) => {
        impl Vector3<$float> for $vector {
            #[inline]
            fn new(x: $float, y: $float, z: $float) -> Self {
                <$vector>::new(x, y, z)
            }
            #[inline]
            fn x(self) -> $float {
                self.x
            }
            #[inline]
            fn y(self) -> $float {
                self.y
            }
            #[inline]
            fn z(self) -> $float {
                self.z
            }
            #[inline]
            fn dot(self, other: Self) -> $float {
                <$vector>::dot(self, other)
            }
            #[inline]
            fn cross(self, other: Self) -> Self {
                <$vector>::cross(self, other)
            }
            #[inline]
            fn length(self) -> $float {
                <$vector>::length(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$vector>::abs(self)
            }
            #[inline]
            fn max_element(self) -> $float {
                <$vector>::max_element(self)
            }
            /// The components picked from an array: the same values as indexing the
            /// vector, without its per-index `match`.
            #[inline]
            fn permute(self, x: usize, y: usize, z: usize) -> Self {
                let a = self.to_array();
                Self::new(a[x], a[y], a[z])
            }
        }
    };
}

glam_vector3!(glam::DVec3, f64);
glam_vector3!(glam::Vec3, f32);

impl Float for f64 {
    type V3 = glam::DVec3;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const UNIT_ROUNDOFF: Self = crate::ground::math::UNIT_ROUNDOFF;
    const SQUARE_ROOT_SPHERE_FORMS: bool = false;

    #[inline]
    fn from_f64(x: f64) -> Self {
        x
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline]
    fn from_u32(n: u32) -> Self {
        f64::from(n)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline]
    fn vec3(v: Vec3) -> Self::V3 {
        v
    }
    #[inline]
    fn widen(v: Self::V3) -> Vec3 {
        v
    }
    #[inline]
    fn widen_array(a: [Self; 3]) -> [f64; 3] {
        a
    }
}

impl Float for f32 {
    type V3 = glam::Vec3;
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    const UNIT_ROUNDOFF: Self = f32::EPSILON * 0.5;
    const SQUARE_ROOT_SPHERE_FORMS: bool = true;

    #[inline]
    fn from_f64(x: f64) -> Self {
        x as f32
    }
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline]
    fn from_u32(n: u32) -> Self {
        n as f32
    }
    #[inline]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline]
    fn copysign(self, sign: Self) -> Self {
        f32::copysign(self, sign)
    }
    #[inline]
    fn is_nan(self) -> bool {
        f32::is_nan(self)
    }
    #[inline]
    fn vec3(v: Vec3) -> Self::V3 {
        v.as_vec3()
    }
    #[inline]
    fn widen(v: Self::V3) -> Vec3 {
        v.as_dvec3()
    }
    #[inline]
    fn widen_array(a: [Self; 3]) -> [f64; 3] {
        a.map(f64::from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_roundoff_and_gamma_in_both_precisions() {
        // u is half an ulp of 1: 1 + u rounds back to 1 (ties to even), 1 + 2u does not.
        fn half_ulp_of_one<F: Float>() {
            let (one, u) = (F::ONE, F::UNIT_ROUNDOFF);
            assert_eq!(one + u, one);
            assert!(one + (u + u) > one);
        }
        half_ulp_of_one::<f64>();
        half_ulp_of_one::<f32>();
        // γn = n·u/(1 − n·u), the same numbers as the f64 one in crate::ground::math.
        for n in [1, 2, 3, 5, 7, 8] {
            assert_eq!(<f64 as Float>::gamma(n), crate::ground::math::gamma(n));
            let nu = f64::from(n) * 2f64.powi(-24);
            assert!((f64::from(<f32 as Float>::gamma(n)) - nu / (1.0 - nu)).abs() <= 1e-7 * nu);
        }
    }

    #[test]
    fn rounding_in_and_widening_back() {
        let v = Vec3::new(0.1, -1e5 - 0.3, 3.0);
        assert_eq!(f64::widen(f64::vec3(v)), v);
        let narrowed = f32::widen(f32::vec3(v));
        // 0.1 is not an f32; 3 is. Each component moves by at most half an f32 ulp.
        assert_ne!(narrowed.x, 0.1);
        assert_eq!(narrowed.z, 3.0);
        for i in 0..3 {
            assert!((narrowed[i] - v[i]).abs() <= v[i].abs() * 2f64.powi(-24));
        }
        assert_eq!(f32::from_f64(0.1).to_f64(), f64::from(0.1f32));
    }

    #[test]
    fn vector_operations_by_hand() {
        fn check<F: Float>() {
            let v = |x: f64, y: f64, z: f64| F::vec3(Vec3::new(x, y, z));
            let (a, b) = (v(1.0, -2.0, 3.0), v(4.0, 5.0, -6.0));
            // 1·4 − 2·5 − 3·6 = −24;  a × b = (12 − 15, 12 + 6, 5 + 8) = (−3, 18, 13).
            assert_eq!(a.dot(b).to_f64(), -24.0);
            assert_eq!(F::widen(a.cross(b)), Vec3::new(-3.0, 18.0, 13.0));
            assert_eq!(v(3.0, -4.0, 0.0).length().to_f64(), 5.0);
            assert_eq!(b.abs().max_element().to_f64(), 6.0);
            assert_eq!(F::widen(a.permute(2, 0, 1)), Vec3::new(3.0, 1.0, -2.0));
            assert_eq!(F::from_f64(2.0).copysign(-F::ONE).to_f64(), -2.0);
        }
        check::<f64>();
        check::<f32>();
    }
}
