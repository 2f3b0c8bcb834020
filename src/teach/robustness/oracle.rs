//! The oracle of the hard cases: double-double arithmetic ([`Dd`], about 106 bits) and
//! the two exact answers the checks compare with, the ray-sphere roots and the refraction
//! radicand, both evaluated from the same rounded inputs the kernels see, so that only a
//! kernel's own rounding error is measured.

use std::ops::{Add, Div, Mul, Neg, Sub};

use crate::geometry::Sphere;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

/// A double-double number `hi + lo` (|lo| ≤ ulp(hi)/2): about 106 significant bits.
///
/// ```text
/// two_sum(a, b):  s = a + b,  e = (a − (s − b')) + (b − b'),  b' = s − a     (exact: a + b = s + e)
/// two_prod(a, b): p = a·b,    e = fma(a, b, −p)                             (exact: a·b = p + e)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dd {
    /// The leading part.
    pub hi: f64,
    /// The trailing part.
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd {
        hi: s,
        lo: (a - (s - bb)) + (b - bb),
    }
}

fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: a.mul_add(b, -p),
    }
}

impl Dd {
    /// The exact value of an `f64`.
    #[must_use]
    pub fn from_f64(x: f64) -> Self {
        Self { hi: x, lo: 0.0 }
    }

    /// The nearest `f64`.
    #[must_use]
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `√self` (0 for a negative or zero argument).
    #[must_use]
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Self::from_f64(0.0);
        }
        let a = self.hi.sqrt();
        let r = self.sub(two_prod(a, a));
        quick_two_sum(a, r.hi / (2.0 * a))
    }
}

impl Add for Dd {
    type Output = Self;
    /// `self + other`.
    fn add(self, other: Self) -> Self {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let r = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(r.hi, r.lo + t.lo)
    }
}

impl Neg for Dd {
    type Output = Self;
    /// `−self`.
    fn neg(self) -> Self {
        Self {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Self;
    /// `self − other`.
    fn sub(self, other: Self) -> Self {
        self + (-other)
    }
}

impl Mul for Dd {
    type Output = Self;
    /// `self · other` (the product of the two low parts, below 106 bits, is dropped).
    fn mul(self, other: Self) -> Self {
        let p = two_prod(self.hi, other.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * other.lo + self.lo * other.hi))
    }
}

impl Div for Dd {
    type Output = Self;
    /// `self / other`, by three steps of long division.
    fn div(self, other: Self) -> Self {
        let q1 = self.hi / other.hi;
        let r = self - other * Self::from_f64(q1);
        let q2 = r.hi / other.hi;
        let r = r - other * Self::from_f64(q2);
        let q3 = r.hi / other.hi;
        quick_two_sum(q1, q2) + Self::from_f64(q3)
    }
}

/// A vector of three double-doubles.
type Dd3 = [Dd; 3];

fn dd3(v: Vec3) -> Dd3 {
    [Dd::from_f64(v.x), Dd::from_f64(v.y), Dd::from_f64(v.z)]
}

fn dd3_sub(a: Dd3, b: Dd3) -> Dd3 {
    [a[0].sub(b[0]), a[1].sub(b[1]), a[2].sub(b[2])]
}

fn dd3_dot(a: Dd3, b: Dd3) -> Dd {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

/// Both roots `t0 ≤ t1` of the ray-sphere quadratic for the given (rounded) inputs,
/// evaluated in double-double with stable roots; `None` when the line misses.
#[must_use]
pub fn sphere_roots_oracle(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    let d = dd3(ray.direction);
    let f = dd3_sub(dd3(ray.origin), dd3(sphere.center));
    let a = dd3_dot(d, d);
    let b = dd3_dot(d, f);
    let r = Dd::from_f64(sphere.radius);
    let c = dd3_dot(f, f).sub(r.mul(r));
    let disc = b.mul(b).sub(a.mul(c));
    if disc.hi < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = if b.hi >= 0.0 {
        b.add(root).neg()
    } else {
        root.sub(b)
    };
    if q.hi == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q.div(a).to_f64(), c.div(q).to_f64());
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// The refraction radicand `k = 1 − ηr² (1 − (n · I)²)` of the rounded inputs, in
/// double-double: its sign decides total internal reflection exactly.
#[must_use]
pub fn radicand_oracle(d: Vec3, n: Vec3, eta_r: f64) -> f64 {
    let cos_i = dd3_dot(dd3(n), dd3(-d));
    let eta = Dd::from_f64(eta_r);
    let one = Dd::from_f64(1.0);
    one.sub(eta.mul(eta).mul(one.sub(cos_i.mul(cos_i))))
        .to_f64()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_double_is_exact_where_f64_is_not() {
        // (1 + 2⁻⁶⁰)² − 1 = 2⁻⁵⁹ + 2⁻¹²⁰: f64 gives 0, double-double 2⁻⁵⁹ (the 2⁻¹²⁰
        // is below its 106 bits).
        let x = Dd::from_f64(1.0).add(Dd::from_f64(2f64.powi(-60)));
        assert_eq!((x.hi, x.lo), (1.0, 2f64.powi(-60)));
        let y = x.mul(x).sub(Dd::from_f64(1.0));
        assert_eq!(y.to_f64(), 2f64.powi(-59));
        let f = 1.0 + 2f64.powi(-60);
        assert_eq!(f * f - 1.0, 0.0);
        let third = Dd::from_f64(1.0).div(Dd::from_f64(3.0));
        let back = third.mul(Dd::from_f64(3.0)).sub(Dd::from_f64(1.0));
        assert!(back.to_f64().abs() < 1e-31);
        let root = Dd::from_f64(2.0).sqrt();
        assert!(root.mul(root).sub(Dd::from_f64(2.0)).to_f64().abs() < 1e-31);
    }

    #[test]
    fn oracle_roots_by_hand() {
        // e = 0, d = z, sphere at z = 5 of radius 1: t = 4 and 6.
        let sphere = Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        };
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert_eq!(sphere_roots_oracle(&ray, &sphere), Some((4.0, 6.0)));
        let miss = Ray::new(Vec3::new(0.0, 1.5, 0.0), Vec3::Z);
        assert_eq!(sphere_roots_oracle(&miss, &sphere), None);
    }
}
