//! Stage 2a: ray-sphere intersection (slides 14-16).
//!
//! The lecture substitutes the ray `p(t) = e + t·d` into the sphere's equation
//! `|p − c|² = R²` and gets the quadratic `A t² + B t + C = 0`. Solved as printed, that
//! formula loses every digit for small or far spheres (B² and 4C cancel) and for rays that
//! start on the surface (−B and √(B² − 4C) cancel). [`intersect_sphere`] solves the same
//! quadratic in a form that keeps its digits (Hearn–Baker discriminant, stable roots, as
//! in Ray Tracing Gems ch. 7 and pbrt-v4); [`intersect_sphere_naive`] is the lecture's form,
//! kept to show what the robust one buys.
//!
//! Each kernel is written once, generic over the precision ([`Float`]); the `f64`
//! functions here are the tracer's, and [`super::precision`] has their `f32` twins.

use super::float::{Float, Vector3};
use crate::ground::math::{gamma, Vec3};
use crate::ground::ray::Ray;

/// A sphere with centre `c = (xc, yc, zc)` and radius `R > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre `c`.
    pub center: Vec3,
    /// Radius `R`.
    pub radius: f64,
}

/// The lecture's coefficients of `A t² + B t + C = 0` for a ray and a sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereQuadratic {
    /// `A = xd² + yd² + zd²` (1 for a unit direction).
    pub a: f64,
    /// `B = 2 [xd(x0 − xc) + yd(y0 − yc) + zd(z0 − zc)]`.
    pub b: f64,
    /// `C = (x0 − xc)² + (y0 − yc)² + (z0 − zc)² − R²`.
    pub c: f64,
}

impl SphereQuadratic {
    /// The lecture's coefficients (slide 15), in the slide's components and as vectors,
    /// with `e = (x0, y0, z0)`, `d = (xd, yd, zd)` and `c = (xc, yc, zc)`.
    ///
    /// ```text
    /// A = xd² + yd² + zd² = d · d
    /// B = 2[xd(x0 − xc) + yd(y0 − yc) + zd(z0 − zc)] = 2 d · (e − c)
    /// C = (x0 − xc)² + (y0 − yc)² + (z0 − zc)² − R² = (e − c) · (e − c) − R²
    /// ```
    #[must_use]
    pub fn new(ray: &Ray, sphere: &Sphere) -> Self {
        let (a, b, c) = lecture_coefficients(ray, sphere);
        Self { a, b, c }
    }

    /// The discriminant as the lecture writes it: `B² − 4AC` (`B² − 4C` when `A = 1`).
    #[must_use]
    pub fn discriminant(&self) -> f64 {
        lecture_discriminant(self.a, self.b, self.c)
    }
}

/// `(A, B, C)` of [`SphereQuadratic::new`] in any precision.
fn lecture_coefficients<F: Float>(ray: &Ray, sphere: &Sphere) -> (F, F, F) {
    let d = F::vec3(ray.direction);
    let f = F::vec3(ray.origin) - F::vec3(sphere.center);
    let radius = F::from_f64(sphere.radius);
    (
        d.dot(d),
        F::from_f64(2.0) * d.dot(f),
        f.dot(f) - radius * radius,
    )
}

/// `B² − 4AC` in any precision.
fn lecture_discriminant<F: Float>(a: F, b: F, c: F) -> F {
    b * b - F::from_f64(4.0) * a * c
}

/// Both roots `t0 ≤ t1` of the ray-sphere quadratic, computed so that they keep their digits.
///
/// ```text
/// f = e − c,   b = d · f                     (half the lecture's B)
/// Δ = R² − |f − (f · d̂) d̂|²                  (Hearn–Baker: B² − 4AC = 4A·Δ, without cancellation)
/// q = −(b + sign(b) √(A·Δ))                   (no subtraction of nearly equal numbers)
/// t0 = q / A,   t1 = C / q                    (then sorted)
/// ```
/// `None` when `Δ < 0`: the ray's line misses the sphere. A tangent ray (`Δ = 0`) is a hit
/// with `t0 = t1`. The square root never sees a negative number.
#[must_use]
pub fn sphere_roots(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    sphere_roots_in(ray, sphere)
}

/// [`sphere_roots`] in any precision (`F::SQUARE_ROOT_SPHERE_FORMS`: `Δ = (R + l)(R − l)`).
#[inline]
pub(crate) fn sphere_roots_in<F: Float>(ray: &Ray, sphere: &Sphere) -> Option<(F, F)> {
    let d = F::vec3(ray.direction);
    let f = F::vec3(ray.origin) - F::vec3(sphere.center);
    let radius = F::from_f64(sphere.radius);
    let a = d.dot(d);
    let b = d.dot(f);
    let c = f.dot(f) - radius * radius;
    // The part of f perpendicular to d: its length is the distance from the centre to the line.
    let perpendicular = f - d * (b / a);
    let delta = if F::SQUARE_ROOT_SPHERE_FORMS {
        let distance = perpendicular.length();
        (radius + distance) * (radius - distance)
    } else {
        radius * radius - perpendicular.dot(perpendicular)
    };
    if delta < F::ZERO {
        return None;
    }
    let root = (a * delta).sqrt();
    let q = -(b + root.copysign(b));
    if q == F::ZERO {
        // b = 0 and Δ = 0: the origin is the tangent point itself.
        return Some((F::ZERO, F::ZERO));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// The smallest `t` that the robust roots can tell from zero, for this ray and sphere.
///
/// ```text
/// t_min = 8 u (|e − c|₁ + R)          (|v|₁ = |vx| + |vy| + |vz| ≥ |v|: no square root)
/// ```
/// The stable roots are accurate to 5.6 u(|f| + R) (measured, Ray Tracing Gems ch. 7);
/// a root below this bound may be a rounding of zero or of a negative value, as for a ray
/// that starts on the sphere's surface.
#[must_use]
pub fn sphere_t_min(ray: &Ray, sphere: &Sphere) -> f64 {
    sphere_t_min_in(ray, sphere)
}

/// [`sphere_t_min`] in any precision (`F::SQUARE_ROOT_SPHERE_FORMS`: `|e − c|` for `|e − c|₁`).
#[inline]
pub(crate) fn sphere_t_min_in<F: Float>(ray: &Ray, sphere: &Sphere) -> F {
    let f = F::vec3(ray.origin) - F::vec3(sphere.center);
    let size = if F::SQUARE_ROOT_SPHERE_FORMS {
        f.length()
    } else {
        let f = f.abs();
        f.x() + f.y() + f.z()
    };
    F::from_f64(8.0) * F::UNIT_ROUNDOFF * (size + F::from_f64(sphere.radius))
}

/// The ray's first hit with the sphere in `(t_min, t_max)`, robust form (see [`sphere_roots`]).
///
/// Returns the distance `t` of the closest valid root, or `None` for a miss. Roots with
/// `t < 0` are behind the ray and are rejected (slide 16); so is a root too close to zero
/// to be told from it ([`sphere_t_min`]). A ray that starts outside the sphere
/// (`C > 0`) and points away from it (`B > 0`) is rejected before any square root.
#[must_use]
pub fn intersect_sphere(ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
    intersect_sphere_in::<f64>(ray, sphere, t_max)
}

/// [`intersect_sphere`] in any precision; `t` is compared with `t_max` and returned in `f64`.
pub(crate) fn intersect_sphere_in<F: Float>(ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
    let f = F::vec3(ray.origin) - F::vec3(sphere.center);
    let radius = F::from_f64(sphere.radius);
    if F::vec3(ray.direction).dot(f) > F::ZERO && f.dot(f) > radius * radius {
        return None;
    }
    let (t0, t1) = sphere_roots_in::<F>(ray, sphere)?;
    let t_min = sphere_t_min_in::<F>(ray, sphere);
    [t0, t1]
        .into_iter()
        .find(|&t| t > t_min && t.to_f64() < t_max)
        .map(F::to_f64)
}

/// The ray's first hit with the sphere in `(t_min, t_max)`, by the lecture's formula as printed.
///
/// ```text
/// t = (−B ∓ √(B² − 4C)) / 2
/// ```
/// Kept as the naive variant: it loses hits on far and tiny spheres and near roots for
/// rays that start on the surface, which `t_min` (a fixed epsilon) is meant to hide.
#[must_use]
pub fn intersect_sphere_naive(ray: &Ray, sphere: &Sphere, t_min: f64, t_max: f64) -> Option<f64> {
    intersect_sphere_naive_in::<f64>(ray, sphere, t_min, t_max)
}

/// [`intersect_sphere_naive`] in any precision; the roots are compared in `f64`.
pub(crate) fn intersect_sphere_naive_in<F: Float>(
    ray: &Ray,
    sphere: &Sphere,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let (t0, t1) = sphere_roots_naive_in::<F>(ray, sphere)?;
    [t0, t1]
        .into_iter()
        .map(F::to_f64)
        .find(|&t| t > t_min && t < t_max)
}

/// Both roots by the lecture's formula: `t = (−B ∓ √(B² − 4AC)) / 2A`.
#[must_use]
pub fn sphere_roots_naive(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    sphere_roots_naive_in(ray, sphere)
}

/// [`sphere_roots_naive`] in any precision.
pub(crate) fn sphere_roots_naive_in<F: Float>(ray: &Ray, sphere: &Sphere) -> Option<(F, F)> {
    let (a, b, c) = lecture_coefficients::<F>(ray, sphere);
    let discriminant = lecture_discriminant(a, b, c);
    if discriminant < F::ZERO {
        return None;
    }
    let root = discriminant.sqrt();
    let two_a = F::from_f64(2.0) * a;
    Some(((-b - root) / two_a, (-b + root) / two_a))
}

/// The unit outward normal `n` at a point `p = (xi, yi, zi)` on the sphere (slide 16).
///
/// ```text
/// n = ((xi − xc)/R, (yi − yc)/R, (zi − zc)/R)
/// ```
/// Normalised once more, so that it is unit even when `p` is a little off the surface.
#[must_use]
pub fn sphere_normal(sphere: &Sphere, p: Vec3) -> Vec3 {
    ((p - sphere.center) / sphere.radius).normalize()
}

/// The hit point at `t`, moved back onto the sphere, and a bound on its rounding error.
///
/// ```text
/// p' = c + R · (p − c)/|p − c|
/// |error| ≤ γ5 |p' − c| + γ2 (|c| + |p' − c|)      (componentwise; pbrt-v4 §6.8.5)
/// ```
/// Reprojection makes the error depend on the sphere's size, not on how far the ray came.
#[must_use]
pub fn sphere_hit_point(ray: &Ray, sphere: &Sphere, t: f64) -> (Vec3, Vec3) {
    let mut relative = (ray.origin - sphere.center) + t * ray.direction;
    let length = relative.length();
    if length > 0.0 && length.is_finite() {
        relative *= sphere.radius / length;
    } else {
        // A ray from very far away can round p − c to nothing: take the point facing it.
        relative = -sphere.radius * ray.direction;
    }
    let point = sphere.center + relative;
    let error = gamma(5) * relative.abs() + gamma(2) * (sphere.center.abs() + relative.abs());
    (point, error)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::UNIT_ROUNDOFF;

    fn unit_at(z: f64) -> Sphere {
        Sphere {
            center: Vec3::new(0.0, 0.0, z),
            radius: 1.0,
        }
    }

    #[test]
    fn lecture_coefficients_by_hand() {
        // e = (0,0,0), d = (0,0,1), c = (0,0,5), R = 1:  A = 1, B = 2·(1·(0−5)) = −10, C = 25 − 1 = 24.
        let q = SphereQuadratic::new(&Ray::new(Vec3::ZERO, Vec3::Z), &unit_at(5.0));
        assert_eq!((q.a, q.b, q.c), (1.0, -10.0, 24.0));
        // B² − 4C = 100 − 96 = 4 > 0: two hits, t = (10 ∓ 2)/2 = 4 and 6.
        assert_eq!(q.discriminant(), 4.0);
    }

    #[test]
    fn robust_and_naive_agree_on_an_easy_case() {
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert_eq!(sphere_roots(&ray, &unit_at(5.0)), Some((4.0, 6.0)));
        assert_eq!(sphere_roots_naive(&ray, &unit_at(5.0)), Some((4.0, 6.0)));
        assert_eq!(
            intersect_sphere(&ray, &unit_at(5.0), f64::INFINITY),
            Some(4.0)
        );
    }

    #[test]
    fn miss_tangent_and_behind() {
        let sphere = unit_at(5.0);
        let miss = Ray::new(Vec3::new(0.0, 1.5, 0.0), Vec3::Z);
        assert_eq!(intersect_sphere(&miss, &sphere, f64::INFINITY), None);
        let tangent = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::Z);
        assert_eq!(
            intersect_sphere(&tangent, &sphere, f64::INFINITY),
            Some(5.0)
        );
        let away = Ray::new(Vec3::ZERO, Vec3::NEG_Z);
        assert_eq!(intersect_sphere(&away, &sphere, f64::INFINITY), None);
    }

    #[test]
    fn origin_inside_gives_the_far_root() {
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::X);
        assert_eq!(
            intersect_sphere(&ray, &unit_at(5.0), f64::INFINITY),
            Some(1.0)
        );
    }

    #[test]
    fn normal_is_unit_and_outward() {
        let sphere = Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 2.0,
        };
        let n = sphere_normal(&sphere, Vec3::new(1.0, 4.0, 3.0));
        assert_eq!(n, Vec3::Y);
    }

    #[test]
    fn far_small_sphere_keeps_its_digits_where_the_lecture_form_does_not() {
        // r = 1 at D = 1e8, a ray with impact parameter 0.5: B² ≈ 4e16 and 4C ≈ 4e16 cancel,
        // and C = 1e16 − 0.75 is not even representable (ulp 2).
        let sphere = Sphere {
            center: Vec3::new(0.0, 0.0, 1e8),
            radius: 1.0,
        };
        let ray = Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Z);
        let exact = 1e8 - (1.0f64 - 0.25).sqrt();
        let t = intersect_sphere(&ray, &sphere, f64::INFINITY).unwrap();
        assert!((t - exact).abs() <= 8.0 * UNIT_ROUNDOFF * (1e8 + 1.0));
        let naive = sphere_roots_naive(&ray, &sphere).map(|(t0, _)| t0);
        assert!(
            naive.is_none_or(|t0| (t0 - exact).abs() > 1e-3),
            "the lecture form loses the root"
        );
    }

    #[test]
    fn reprojected_point_lies_on_the_sphere() {
        let sphere = Sphere {
            center: Vec3::new(1e5, -3.0, 2e5),
            radius: 0.7,
        };
        let ray = Ray::new(Vec3::new(1e5, -3.0, 0.0), Vec3::Z);
        let t = intersect_sphere(&ray, &sphere, f64::INFINITY).unwrap();
        let (p, err) = sphere_hit_point(&ray, &sphere, t);
        assert!(((p - sphere.center).length() - 0.7).abs() <= err.length());
    }
}
