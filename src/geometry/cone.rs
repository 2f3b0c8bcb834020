//! Stage 2d: ray-cone intersection, an open truncated cone (NFF's `c` record with
//! different radii), or with `capped` a solid closed by a disc at each end that has a radius
//! ([`super::axial`]).
//!
//! The cone narrows from radius `rb` at the base centre `b` to `rt` at the top, `h` further
//! along the unit axis `a`: at height `z = (p − b) · a` its radius is `r(z) = rb − k z` with
//! the slope `k = (rb − rt) / h`. In the cone's frame ([`AxisFrame`]) the surface is
//! `x² + y² = (rb − k z)²`, `0 ≤ z ≤ h`; substituting the ray gives a quadratic, as for the
//! sphere (slides 14-16) and the cylinder ([`super::cylinder`]). The naive and robust forms
//! differ as they do for the cylinder: the robust one moves the ray's origin next to the
//! cone and takes the stable roots.

use super::axial::{self, Outline, Quadratic};
use super::cylinder::{naive_cap_roots, AxialError, AxisFrame, BoundingSphere};
use crate::ground::math::{gamma, Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::Ray;

/// A truncated cone: radius `rb` at the base, `rt ≤ rb` at the top (0 for a pointed cone),
/// along the axis from `b` to `b + h a`; an open surface unless `capped`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The frame: base centre `b`, unit axis `a` towards the narrow end.
    pub frame: AxisFrame,
    /// Length of the axis `h` (> 0).
    pub height: f64,
    /// Radius `rb` at the base (> 0).
    pub base_radius: f64,
    /// Radius `rt` at the top (`0 ≤ rt ≤ rb`).
    pub top_radius: f64,
    /// Whether the ends are closed by discs (the base's, and the top's when `rt > 0`): a
    /// solid, not an open surface.
    pub capped: bool,
    /// The sphere around the cone that [`intersect_cone`] tests first.
    pub(crate) sphere: BoundingSphere,
}

impl Cone {
    /// The cone from the circle of radius `base_radius` around `base` to the circle of
    /// radius `top_radius` around `top`. The wider end becomes the base.
    ///
    /// # Errors
    /// [`AxialError::NoAxis`] when the ends are the same point, [`AxialError::Radius`] for
    /// a negative or non-finite radius, or both radii 0.
    pub fn new(
        base: Vec3,
        base_radius: f64,
        top: Vec3,
        top_radius: f64,
    ) -> Result<Self, AxialError> {
        for r in [base_radius, top_radius] {
            if !(r >= 0.0 && r.is_finite()) {
                return Err(AxialError::Radius(r));
            }
        }
        if base_radius == 0.0 && top_radius == 0.0 {
            return Err(AxialError::Radius(0.0));
        }
        let (base, base_radius, top, top_radius) = if top_radius > base_radius {
            (top, top_radius, base, base_radius)
        } else {
            (base, base_radius, top, top_radius)
        };
        let height = (top - base).length();
        let Some(axis) = (top - base).try_normalize().filter(|_| height > 0.0) else {
            return Err(AxialError::NoAxis);
        };
        let frame = AxisFrame::new(base, axis);
        let top = frame.base + height * frame.axis;
        Ok(Self {
            frame,
            height,
            base_radius,
            top_radius,
            capped: false,
            sphere: BoundingSphere::new(frame.base, top, base_radius),
        })
    }

    /// The same cone closed by a disc at each end that has a radius: a solid.
    #[must_use]
    pub fn with_caps(self) -> Self {
        Self {
            capped: true,
            ..self
        }
    }

    /// Its outline in the plane through the axis ([`Outline`]).
    #[must_use]
    pub fn outline(&self) -> Outline {
        Outline {
            height: self.height,
            rb: self.base_radius,
            rt: self.top_radius,
            capped: self.capped,
        }
    }

    /// The slope `k = (rb − rt) / h`: how much the radius shrinks per unit of height.
    #[must_use]
    pub fn slope(&self) -> f64 {
        (self.base_radius - self.top_radius) / self.height
    }

    /// The top end's centre `b + h a`.
    #[must_use]
    pub fn top(&self) -> Vec3 {
        self.frame.base + self.height * self.frame.axis
    }
}

/// The lecture-style coefficients of the ray-cone quadratic `A t² + B t + C = 0`, in the
/// cone's frame (`e`, `d` the ray's origin and direction there).
///
/// ```text
/// k = (rb − rt) / h
/// A = dx² + dy² − k² dz²
/// B = 2 (ex dx + ey dy + k dz (rb − k ez))
/// C = ex² + ey² − (rb − k ez)²
/// ```
#[must_use]
pub fn cone_quadratic(e: Vec3, d: Vec3, cone: &Cone) -> (f64, f64, f64) {
    let k = cone.slope();
    let r_e = cone.base_radius - k * e.z;
    (
        d.x * d.x + d.y * d.y - k * k * d.z * d.z,
        2.0 * (e.x * d.x + e.y * d.y + k * d.z * r_e),
        e.x * e.x + e.y * e.y - r_e * r_e,
    )
}

/// Calls `root(t)` for each textbook root whose point lies between the cone's ends (and,
/// capped, each crossing of an end disc by the textbook plane formula), nearer first.
pub fn cone_roots_naive(ray: &Ray, cone: &Cone, mut root: impl FnMut(f64)) {
    let mut found = Vec::new();
    let e = cone.frame.to_local(ray.origin);
    let d = cone.frame.direction_to_local(ray.direction);
    let (a, b, c) = cone_quadratic(e, d, cone);
    let discriminant = b * b - 4.0 * a * c;
    if a != 0.0 && discriminant >= 0.0 {
        let s = discriminant.sqrt();
        let (t0, t1) = ((-b - s) / (2.0 * a), (-b + s) / (2.0 * a));
        let (t0, t1) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        for t in [t0, t1] {
            if (0.0..=cone.height).contains(&(e.z + t * d.z)) {
                found.push(t);
            }
        }
    }
    naive_cap_roots(ray, &cone.frame, &cone.outline(), |t| found.push(t));
    if cone.capped {
        found.sort_by(f64::total_cmp);
    }
    found.into_iter().for_each(&mut root);
}

/// The ray's first hit with the open cone in `(t_min, t_max)`, by the lecture's method as
/// printed: the quadratic of [`cone_quadratic`] from the ray's own origin, textbook roots.
///
/// ```text
/// B² − 4AC
/// t = (−B ∓ √(B² − 4AC)) / 2A
/// 0 ≤ z(t) ≤ h,   z(t) = ez + t dz
/// ```
/// No hit when `A = 0` (the ray runs parallel to a line of the cone).
#[must_use]
pub fn intersect_cone_naive(ray: &Ray, cone: &Cone, t_min: f64, t_max: f64) -> Option<f64> {
    let mut first = None;
    cone_roots_naive(ray, cone, |t| {
        if first.is_none() && t > t_min && t < t_max {
            first = Some(t);
        }
    });
    first
}

/// Calls `root(t)` for each root of the ray-cone quadratic whose point lies between the
/// ends (and, capped, each crossing of an end disc), nearer first, computed so that the roots
/// keep their digits.
///
/// ```text
/// t_c = (m − e) · d      (m: the axis's middle; e' = e + t_c d is next to the cone)
/// in the frame, from e':  A = dx² + dy² − k² dz²,  b = ex' dx + ey' dy + k dz (rb − k ez')
///                         C = ex'² + ey'² − (rb − k ez')²
/// roots close together: e' moved to the point midway between them, t_c − b / A  (axial::solve)
/// q = −(b + sign(b) √(b² − A C)),   t = t_c + q / A,  t_c + C / q     (t = t_c − C / 2b if A = 0)
/// kept if 0 ≤ ez' + (t − t_c) dz ≤ h
/// ```
/// A ray into a flat cone (`h` much smaller than `rb`) meets both nappes of the double cone
/// close together, near its tip: from the axis's middle the two roots share few digits, from
/// the point between them all of them.
pub fn cone_roots(ray: &Ray, cone: &Cone, root: impl FnMut(f64)) {
    let solved = solve_cone(ray, cone);
    if solved.roots.is_none() && !cone.capped {
        return;
    }
    axial::emit(&solved, &cone.outline(), root);
}

/// The ray-cone quadratic solved from a well-placed origin ([`axial::solve`]).
///
/// ```text
/// A = dx² + dy² − k² dz²,  b = ex dx + ey dy + k dz (rb − k ez),  C = ex² + ey² − (rb − k ez)²
/// ```
#[must_use]
pub fn solve_cone(ray: &Ray, cone: &Cone) -> axial::Roots {
    let frame = &cone.frame;
    let centre = frame.base + (0.5 * cone.height) * frame.axis;
    let k = cone.slope();
    let rb = cone.base_radius;
    axial::solve(ray, frame, centre, |e, d, t0| {
        let r_e = rb - k * e.z;
        let a = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
        let b = e.x * d.x + e.y * d.y + k * d.z * r_e;
        let c = e.x * e.x + e.y * e.y - r_e * r_e;
        // The rounding of r(ez), C and b, with the error ε of e's coordinates themselves.
        let eps = axial::point_error(ray, frame, t0);
        let r_error = gamma(3) * (rb + (k * e.z).abs()) + k.abs() * eps;
        let across = e.x.abs() + e.y.abs();
        let c_error = gamma(3) * (e.x * e.x + e.y * e.y + r_e * r_e)
            + 2.0 * across * eps
            + 2.0 * r_e.abs() * r_error
            + 2.0 * eps * eps
            + r_error * r_error;
        let b_error = gamma(3) * ((e.x * d.x).abs() + (e.y * d.y).abs() + (k * d.z * r_e).abs())
            + (d.x.abs() + d.y.abs()) * eps
            + (k * d.z).abs() * r_error;
        let a_error = gamma(3) * (d.x * d.x + d.y * d.y + k * k * d.z * d.z);
        Quadratic {
            a,
            b,
            c,
            error: 2.0
                * (a.abs() * c_error
                    + a_error * c.abs()
                    + 2.0 * b.abs() * b_error
                    + gamma(3) * (b * b + (a * c).abs())),
        }
    })
}

/// The smallest `t` that the robust roots can tell from zero.
///
/// ```text
/// t_min = 32 u (|e − b|₁ + rb + h) / (√(dx² + dy²) + k |dz|)
/// ```
#[must_use]
pub fn cone_t_min(ray: &Ray, cone: &Cone) -> f64 {
    let f = (ray.origin - cone.frame.base).abs();
    let d = cone.frame.direction_to_local(ray.direction);
    let speed = (d.x * d.x + d.y * d.y).sqrt() + cone.slope() * d.z.abs();
    32.0 * UNIT_ROUNDOFF * (f.x + f.y + f.z + cone.base_radius + cone.height) / speed
}

/// The ray's first hit with the open cone in `(0, t_max)`, robust form (see
/// [`cone_roots`]); a root too close to zero to be told from it is rejected
/// ([`cone_t_min`]).
///
/// ```text
/// the smallest t > t_min of the roots with 0 ≤ (e + t d − b) · a ≤ h
/// ```
/// The ray is first tested against the cone's bounding sphere, which never rejects a hit.
#[must_use]
pub fn intersect_cone(ray: &Ray, cone: &Cone, t_max: f64) -> Option<f64> {
    if cone
        .sphere
        .misses(ray, cone.frame.base, cone.top(), cone.base_radius)
    {
        return None;
    }
    let t_min = cone_t_min(ray, cone);
    let mut first = None;
    cone_roots(ray, cone, |t| {
        if first.is_none() && t > t_min && t < t_max {
            first = Some(t);
        }
    });
    first
}

/// The unit outward normal of the cone at the surface point `p`.
///
/// ```text
/// p⊥ = p − b − ((p − b) · a) a
/// n = (p⊥ + k |p⊥| a) / (|p⊥| √(1 + k²))
/// ```
/// (the gradient of `x² + y² − (rb − k z)²`). At a pointed cone's tip, where `p⊥ = 0`, the
/// surface has no normal (every direction of the wall meets there); the tracer takes the
/// axis, out of the tip: the mean of the wall's normals around it. On a capped cone's end
/// disc, the axis out of that end: `−a` at the base, `a` at the top. Normalised once more.
#[must_use]
pub fn cone_normal(cone: &Cone, p: Vec3) -> Vec3 {
    let a = cone.frame.axis;
    if cone.capped {
        match cone.outline().part(cone.frame.to_local(p)) {
            axial::Part::Base => return -a,
            axial::Part::Top => return a,
            axial::Part::Wall => {}
        }
    }
    let f = p - cone.frame.base;
    let across = f - f.dot(a) * a;
    let length = across.length();
    if length == 0.0 || !length.is_finite() {
        return a;
    }
    let k = cone.slope();
    ((across + k * length * a) / (length * (1.0 + k * k).sqrt())).normalize()
}

/// The hit point at `t`, moved onto the surface, and a bound on its rounding error.
///
/// ```text
/// (x, y, z) = the point in the frame,  (ρ', z') = the wall's point nearest (√(x² + y²), z)
/// (x, y) ← ρ' (x, y) / √(x² + y²),  z ← z'
/// p' = b + x u + y v + z a,   |error| ≤ γ8 (|b| + |x u| + |y v| + |z a|)
/// ```
/// The point is moved along the wall's normal in the plane through the axis, not straight
/// out from the axis: on a flat cone a little height is a lot of radius, and moving out from
/// the axis would take the point far from the ray. On a capped cone, a point nearer an end
/// disc is moved onto the disc ([`axial::hit_point`]).
#[must_use]
pub fn cone_hit_point(ray: &Ray, cone: &Cone, t: f64) -> (Vec3, Vec3) {
    axial::hit_point(ray, &cone.frame, &cone.outline(), t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// From radius 2 at z = 0 to radius 1 at z = 1 around the z axis: k = 1.
    fn frustum() -> Cone {
        Cone::new(Vec3::ZERO, 2.0, Vec3::Z, 1.0).unwrap()
    }

    /// The radius of the frustum at the point, and its distance from the axis.
    fn on_surface(cone: &Cone, p: Vec3) -> (f64, f64) {
        let f = p - cone.frame.base;
        let z = f.dot(cone.frame.axis);
        let across = (f - z * cone.frame.axis).length();
        (cone.base_radius - cone.slope() * z, across)
    }

    #[test]
    fn a_ray_across_the_axis_by_hand() {
        // At z = 0.5 the radius is 1.5: from x = −5 along +x the hits are at t = 3.5 and 6.5.
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 0.5), Vec3::X);
        let t = intersect_cone(&ray, &frustum(), f64::INFINITY).unwrap();
        assert!((t - 3.5).abs() < 1e-12, "{t}");
        let naive = intersect_cone_naive(&ray, &frustum(), 0.0, f64::INFINITY).unwrap();
        assert!((naive - 3.5).abs() < 1e-12);
        let mut roots = Vec::new();
        cone_roots(&ray, &frustum(), |t| roots.push(t));
        assert_eq!(roots.len(), 2);
        assert!((roots[1] - 6.5).abs() < 1e-12);
    }

    #[test]
    fn a_slanted_ray_lands_on_the_implicit_surface() {
        let cone = Cone::new(
            Vec3::new(1.0, -1.0, 0.5),
            0.8,
            Vec3::new(1.5, 0.0, 2.0),
            0.1,
        )
        .unwrap();
        let ray = Ray::new(
            Vec3::new(-4.0, 2.0, 1.0),
            Vec3::new(1.0, -0.45, 0.05).normalize(),
        );
        let t = intersect_cone(&ray, &cone, f64::INFINITY).unwrap();
        let (radius, across) = on_surface(&cone, ray.at(t));
        assert!((radius - across).abs() < 1e-12, "{radius} vs {across}");
        let naive = intersect_cone_naive(&ray, &cone, 0.0, f64::INFINITY).unwrap();
        assert!((naive - t).abs() < 1e-10);
    }

    #[test]
    fn the_wider_end_becomes_the_base() {
        let swapped = Cone::new(Vec3::Z, 1.0, Vec3::ZERO, 2.0).unwrap();
        assert_eq!(swapped.frame.base, Vec3::ZERO);
        assert_eq!((swapped.base_radius, swapped.top_radius), (2.0, 1.0));
    }

    #[test]
    fn down_the_axis_through_both_open_ends_misses() {
        let ray = Ray::new(Vec3::new(0.1, 0.0, 3.0), Vec3::NEG_Z);
        assert_eq!(intersect_cone(&ray, &frustum(), f64::INFINITY), None);
        assert_eq!(
            intersect_cone_naive(&ray, &frustum(), 0.0, f64::INFINITY),
            None
        );
    }

    #[test]
    fn the_mirror_nappe_beyond_the_ends_is_not_hit() {
        // The full double cone x² + y² = (2 − z)² has a second nappe above z = 2; a ray
        // through it must miss the frustum.
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 3.0), Vec3::X);
        assert_eq!(intersect_cone(&ray, &frustum(), f64::INFINITY), None);
        assert_eq!(
            intersect_cone_naive(&ray, &frustum(), 0.0, f64::INFINITY),
            None
        );
    }

    #[test]
    fn parallel_to_a_line_of_the_cone_has_one_root() {
        // d = (1, 0, −1)/√2 runs parallel to the cone's line x = z − 2 (k = 1): A = 0, and
        // the quadratic is linear. From (−3, 0, 1.5): x = −3 + s/√2, z = 1.5 − s/√2 meets
        // −x = 2 − z once, at s/√2 = 1.25 (z = 0.25).
        let d = Vec3::new(1.0, 0.0, -1.0).normalize();
        let ray = Ray::new(Vec3::new(-3.0, 0.0, 1.5), d);
        let (a, _, _) = cone_quadratic(ray.origin, d, &frustum());
        assert!(a.abs() < 1e-15);
        let mut roots = Vec::new();
        cone_roots(&ray, &frustum(), |t| roots.push(t));
        assert_eq!(roots.len(), 1, "{roots:?}");
        assert!((roots[0] - 1.25 * 2f64.sqrt()).abs() < 1e-12, "{roots:?}");
    }

    #[test]
    fn tangent_behind_and_inside() {
        // Tangent to the circle of radius 1.5 at z = 0.5.
        let tangent = Ray::new(Vec3::new(-5.0, 1.5, 0.5), Vec3::X);
        let t = intersect_cone(&tangent, &frustum(), f64::INFINITY);
        assert!(t.is_some_and(|t| (t - 5.0).abs() < 1e-6), "{t:?}");
        let behind = Ray::new(Vec3::new(5.0, 0.0, 0.5), Vec3::X);
        assert_eq!(intersect_cone(&behind, &frustum(), f64::INFINITY), None);
        let inside = Ray::new(Vec3::new(0.0, 0.0, 0.5), Vec3::Y);
        let t = intersect_cone(&inside, &frustum(), f64::INFINITY).unwrap();
        assert!((t - 1.5).abs() < 1e-12);
    }

    #[test]
    fn a_pointed_cone_is_hit_next_to_its_tip() {
        let cone = Cone::new(Vec3::ZERO, 1.0, Vec3::Z, 0.0).unwrap();
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 0.999), Vec3::X);
        let t = intersect_cone(&ray, &cone, f64::INFINITY).unwrap();
        assert!((t - (5.0 - 0.001)).abs() < 1e-9, "{t}");
        assert_eq!(cone_normal(&cone, Vec3::Z), Vec3::Z);
    }

    #[test]
    fn a_ray_from_its_own_surface_does_not_hit_it_again() {
        let cone = frustum();
        let ray = Ray::new(
            Vec3::new(-5.0, 0.2, 0.3),
            Vec3::new(1.0, 0.01, 0.02).normalize(),
        );
        let t = intersect_cone(&ray, &cone, f64::INFINITY).unwrap();
        let (p, err) = cone_hit_point(&ray, &cone, t);
        let n = cone_normal(&cone, p);
        let out = crate::ground::math::offset_ray_origin(p, err, n, n);
        assert_eq!(
            intersect_cone(&Ray::new(out, n), &cone, f64::INFINITY),
            None
        );
        let start = crate::ground::math::offset_ray_origin(p, err, n, ray.direction);
        let again = intersect_cone(&Ray::new(start, ray.direction), &cone, f64::INFINITY);
        assert!(again.is_some_and(|t| t > 1.0), "{again:?}");
    }

    #[test]
    fn the_normal_is_the_gradient_of_the_implicit_equation() {
        // ∇(x² + y² − (rb − k z)²) = (2x, 2y, 2k(rb − k z)), normalised, by hand at a point.
        let cone = frustum();
        let p = Vec3::new(0.0, 1.5, 0.5);
        let gradient = Vec3::new(0.0, 2.0 * 1.5, 2.0 * 1.0 * 1.5).normalize();
        assert!((cone_normal(&cone, p) - gradient).length() < 1e-15);
    }

    #[test]
    fn a_far_small_cone_keeps_its_digits() {
        let cone = Cone::new(
            Vec3::new(0.0, 1e7, -1e-3),
            2e-3,
            Vec3::new(0.0, 1e7, 1e-3),
            1e-3,
        )
        .unwrap();
        let ray = Ray::new(Vec3::ZERO, Vec3::Y);
        // At z = 0 (half way) the radius is 1.5e-3.
        let exact = 1e7 - 1.5e-3;
        let t = intersect_cone(&ray, &cone, f64::INFINITY).unwrap();
        assert!((t - exact).abs() < 1e-8, "{t}");
        let naive = intersect_cone_naive(&ray, &cone, 0.0, f64::INFINITY);
        assert!(naive.is_none_or(|t| (t - exact).abs() > 1e-6), "{naive:?}");
    }
}
