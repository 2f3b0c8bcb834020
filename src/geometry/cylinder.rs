//! Stage 2c: ray-cylinder intersection, an open tube (NFF's `c` record with equal radii),
//! or with `capped` a solid closed by a disc at each end ([`super::axial`]).
//!
//! The cylinder is the set of points at distance `R` from its axis, the segment from the
//! base centre `b` along the unit axis `a` to the top, `0 ≤ (p − b) · a ≤ h`. As the
//! lecture does for the sphere (slides 14-16), substitute the ray `p(t) = e + t·d` into
//! that equation and get a quadratic `A t² + B t + C = 0`; its roots whose points lie
//! between the ends are the hits. [`intersect_cylinder_naive`] solves it as printed;
//! [`intersect_cylinder`] first moves the ray's origin next to the cylinder and solves with
//! the stable roots (as [`super::sphere::sphere_roots`] does), so that far and small
//! cylinders keep their digits.
//!
//! Computations run in the cylinder's own frame ([`AxisFrame`]): `x`, `y` across the axis,
//! `z` along it, so the tube is `x² + y² = R²`, `0 ≤ z ≤ h`.

use std::fmt;

pub use super::axial::AxisFrame;
use super::axial::{self, Outline, Quadratic};
use crate::ground::math::{gamma, Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::Ray;

/// A cylinder: radius `R` around the axis from `b` to `b + h a`; an open tube (a surface)
/// unless `capped`, then a closed solid with a disc at each end ([`super::axial`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cylinder {
    /// The frame: base centre `b`, unit axis `a` and two unit vectors across it.
    pub frame: AxisFrame,
    /// Length of the axis `h` (> 0).
    pub height: f64,
    /// Radius `R` (> 0).
    pub radius: f64,
    /// Whether the ends are closed by discs: a solid, not an open tube.
    pub capped: bool,
    /// The sphere around the cylinder that [`intersect_cylinder`] tests first.
    pub(crate) sphere: BoundingSphere,
}

/// Why two end points and a radius do not make a cylinder or cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AxialError {
    /// The two ends are the same point: there is no axis.
    NoAxis,
    /// A radius is negative, zero where it may not be, or not finite.
    Radius(f64),
}

impl fmt::Display for AxialError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAxis => write!(f, "the two ends are the same point: there is no axis"),
            Self::Radius(r) => write!(f, "{r} is not a valid radius"),
        }
    }
}

impl Cylinder {
    /// The cylinder of radius `radius` around the segment from `base` to `top`.
    ///
    /// # Errors
    /// [`AxialError::NoAxis`] when `base == top`, [`AxialError::Radius`] when the radius
    /// is not a positive finite number.
    pub fn new(base: Vec3, top: Vec3, radius: f64) -> Result<Self, AxialError> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(AxialError::Radius(radius));
        }
        let height = (top - base).length();
        let Some(axis) = (top - base).try_normalize().filter(|_| height > 0.0) else {
            return Err(AxialError::NoAxis);
        };
        let frame = AxisFrame::new(base, axis);
        let top = frame.base + height * frame.axis;
        Ok(Self {
            frame,
            height,
            radius,
            capped: false,
            sphere: BoundingSphere::new(frame.base, top, radius),
        })
    }

    /// The same cylinder closed by a disc at each end: a solid.
    #[must_use]
    pub fn with_caps(self) -> Self {
        Self {
            capped: true,
            ..self
        }
    }

    /// The top end's centre `b + h a`.
    #[must_use]
    pub fn top(&self) -> Vec3 {
        self.frame.base + self.height * self.frame.axis
    }

    /// Its outline in the plane through the axis ([`Outline`]).
    #[must_use]
    pub fn outline(&self) -> Outline {
        Outline {
            height: self.height,
            rb: self.radius,
            rt: self.radius,
            capped: self.capped,
        }
    }
}

/// The lecture-style coefficients of the ray-cylinder quadratic `A t² + B t + C = 0`.
///
/// ```text
/// d⊥ = d − (d · a) a
/// f⊥ = f − (f · a) a,   f = e − b
/// A = d⊥ · d⊥
/// B = 2 d⊥ · f⊥
/// C = f⊥ · f⊥ − R²
/// ```
/// (`d⊥` and `f⊥` are the parts of `d` and `f` across the axis: in the cylinder's frame,
/// `(dx, dy)` and `(ex, ey)`.)
#[must_use]
pub fn cylinder_quadratic(ray: &Ray, cylinder: &Cylinder) -> (f64, f64, f64) {
    let a = cylinder.frame.axis;
    let f = ray.origin - cylinder.frame.base;
    let d_across = ray.direction - ray.direction.dot(a) * a;
    let f_across = f - f.dot(a) * a;
    (
        d_across.dot(d_across),
        2.0 * d_across.dot(f_across),
        f_across.dot(f_across) - cylinder.radius * cylinder.radius,
    )
}

/// The ray's first hit with the open cylinder in `(t_min, t_max)`, by the lecture's
/// method as printed: the quadratic of [`cylinder_quadratic`] and its textbook roots.
///
/// ```text
/// B² − 4AC
/// t = (−B ∓ √(B² − 4AC)) / 2A
/// 0 ≤ z(t) ≤ h,   z(t) = (e + t d − b) · a
/// ```
/// (a root counts only where `z(t)`, its height along the axis, is between the ends)
/// No hit when `A = 0` (the ray runs parallel to the axis). Loses far and thin cylinders
/// as the sphere's textbook roots do.
#[must_use]
pub fn intersect_cylinder_naive(
    ray: &Ray,
    cylinder: &Cylinder,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let mut first = None;
    cylinder_roots_naive(ray, cylinder, |t| {
        if first.is_none() && t > t_min && t < t_max {
            first = Some(t);
        }
    });
    first
}

/// Calls `root(t)` for each textbook root whose point lies between the cylinder's ends,
/// nearer first.
/// A capped cylinder's end discs are crossed where the textbook plane formula puts them
/// ([`axial::cap_roots`]), and all the crossings are then given in order.
pub fn cylinder_roots_naive(ray: &Ray, cylinder: &Cylinder, mut root: impl FnMut(f64)) {
    let mut found = Vec::new();
    let (a, b, c) = cylinder_quadratic(ray, cylinder);
    let discriminant = b * b - 4.0 * a * c;
    if a != 0.0 && discriminant >= 0.0 {
        let s = discriminant.sqrt();
        for t in [(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)] {
            let z = (ray.at(t) - cylinder.frame.base).dot(cylinder.frame.axis);
            if (0.0..=cylinder.height).contains(&z) {
                found.push(t);
            }
        }
    }
    naive_cap_roots(ray, &cylinder.frame, &cylinder.outline(), |t| found.push(t));
    if cylinder.capped {
        found.sort_by(f64::total_cmp);
    }
    found.into_iter().for_each(&mut root);
}

/// The textbook crossings of a capped shape's end discs, from the ray's own origin.
///
/// ```text
/// t = (z_cap − ez) / dz  (in the frame),   kept if the point is within the disc's radius
/// ```
pub(crate) fn naive_cap_roots(
    ray: &Ray,
    frame: &AxisFrame,
    outline: &Outline,
    root: impl FnMut(f64),
) {
    let e = frame.to_local(ray.origin);
    let d = frame.direction_to_local(ray.direction);
    axial::cap_roots(outline, e, d, root);
}

/// Calls `root(t)` for each root of the ray-cylinder quadratic whose point lies between
/// the ends (and, capped, each crossing of an end disc), nearer first, computed so that the
/// roots keep their digits.
///
/// ```text
/// t_c = (m − e) · d      (m: the axis's middle; e' = e + t_c d is next to the cylinder)
/// in the frame:  A = dx² + dy²,  b = ex' dx + ey' dy,  C = ex'² + ey'² − R²
/// roots close together: e' moved to the point midway between them, t_c − b / A  (axial::solve)
/// q = −(b + sign(b) √(b² − A C)),   t = t_c + q / A,  t_c + C / q
/// kept if 0 ≤ ez' + (t − t_c) dz ≤ h
/// ```
/// Far from the cylinder, `C` of the unmoved origin is a difference of two huge numbers;
/// from `e'` every coefficient is of the cylinder's size.
pub fn cylinder_roots(ray: &Ray, cylinder: &Cylinder, root: impl FnMut(f64)) {
    let solved = solve_cylinder(ray, cylinder);
    if solved.roots.is_none() && !cylinder.capped {
        return;
    }
    axial::emit(&solved, &cylinder.outline(), root);
}

/// The ray-cylinder quadratic solved from a well-placed origin ([`axial::solve`]).
///
/// ```text
/// A = dx² + dy²,  b = ex dx + ey dy,  C = ex² + ey² − R²      (in the frame, from e)
/// ```
#[must_use]
pub fn solve_cylinder(ray: &Ray, cylinder: &Cylinder) -> axial::Roots {
    let frame = &cylinder.frame;
    let centre = frame.base + (0.5 * cylinder.height) * frame.axis;
    let radius = cylinder.radius;
    axial::solve(ray, frame, centre, |e, d, t0| {
        let a = d.x * d.x + d.y * d.y;
        let b = e.x * d.x + e.y * d.y;
        let c = e.x * e.x + e.y * e.y - radius * radius;
        // The rounding of C and of b, with the error ε of e's coordinates themselves.
        let eps = axial::point_error(ray, frame, t0);
        let across = e.x.abs() + e.y.abs();
        let c_error = gamma(3) * (e.x * e.x + e.y * e.y + radius * radius)
            + 2.0 * across * eps
            + 2.0 * eps * eps;
        let b_error = gamma(2) * (e.x * d.x).abs().max((e.y * d.y).abs()) * 2.0
            + (d.x.abs() + d.y.abs()) * eps;
        Quadratic {
            a,
            b,
            c,
            error: 2.0
                * (a * c_error + 2.0 * b.abs() * b_error + gamma(3) * (b * b + (a * c).abs())),
        }
    })
}

/// The smallest `t` that the robust roots can tell from zero.
///
/// ```text
/// t_min = 32 u (|e − b|₁ + R + h) / √(dx² + dy²)
/// ```
/// The roots are accurate to a few `u` times the sizes involved, divided by how fast the
/// ray crosses the axis; a root below this may be the rounding of zero, as for a ray that
/// starts on the surface.
#[must_use]
pub fn cylinder_t_min(ray: &Ray, cylinder: &Cylinder) -> f64 {
    let f = (ray.origin - cylinder.frame.base).abs();
    let d = cylinder.frame.direction_to_local(ray.direction);
    let across = (d.x * d.x + d.y * d.y).sqrt();
    32.0 * UNIT_ROUNDOFF * (f.x + f.y + f.z + cylinder.radius + cylinder.height) / across
}

/// The ray's first hit with the open cylinder in `(0, t_max)`, robust form (see
/// [`cylinder_roots`]); a root too close to zero to be told from it is rejected
/// ([`cylinder_t_min`]).
///
/// ```text
/// the smallest t > t_min of the roots with 0 ≤ (e + t d − b) · a ≤ h
/// ```
/// The ray's line is first tested against the cylinder's bounding sphere, which costs
/// no square root and never rejects a hit.
#[must_use]
pub fn intersect_cylinder(ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
    if cylinder
        .sphere
        .misses(ray, cylinder.frame.base, cylinder.top(), cylinder.radius)
    {
        return None;
    }
    let t_min = cylinder_t_min(ray, cylinder);
    let mut first = None;
    cylinder_roots(ray, cylinder, |t| {
        if first.is_none() && t > t_min && t < t_max {
            first = Some(t);
        }
    });
    first
}

/// The radius of the sphere around the segment `p–q` thickened by `radius`, before the
/// ray-dependent widening of [`BoundingSphere::misses`]. A cylinder or cone keeps its own,
/// computed once with the shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BoundingSphere {
    reach: f64,
}

impl BoundingSphere {
    /// The sphere around the segment `p–q` thickened by `radius`.
    ///
    /// ```text
    /// half = |q − p| / 2,   reach = √(half² + radius²) (1 + 1e-9)
    /// ```
    #[must_use]
    pub(crate) fn new(p: Vec3, q: Vec3, radius: f64) -> Self {
        let half = 0.5 * (q - p).length();
        Self {
            reach: (half * half + radius * radius).sqrt() * (1.0 + 1e-9),
        }
    }

    /// True when the ray passes outside the sphere around the segment `p–q` thickened by
    /// `radius`, or starts outside it and points away: then it cannot hit the shape. The
    /// sphere is widened by the rounding error of the test, so that it never rejects a hit.
    ///
    /// ```text
    /// f = e − (p + q)/2,   r = reach + 8 u (|f|₁ + |q − p|/2 + radius)
    /// missed iff (f · d > 0 and f · f > r²) or |f − (f · d) d|² > r²
    /// ```
    #[must_use]
    pub(crate) fn misses(&self, ray: &Ray, p: Vec3, q: Vec3, radius: f64) -> bool {
        let centre = 0.5 * (p + q);
        let half = 0.5 * (q - p).length();
        let f = ray.origin - centre;
        let reach = self.reach + 8.0 * UNIT_ROUNDOFF * (f.abs().element_sum() + half + radius);
        let along = f.dot(ray.direction);
        if along > 0.0 && f.dot(f) > reach * reach {
            return true;
        }
        let across = f - along * ray.direction;
        across.dot(across) > reach * reach
    }
}

/// The unit outward normal of the cylinder at the surface point `p`.
///
/// ```text
/// n = (p − b − ((p − b) · a) a) / R
/// ```
/// Normalised once more, so that it is unit even when `p` is a little off the surface. On a
/// capped cylinder's end disc, the axis out of that end: `−a` at the base, `a` at the top.
#[must_use]
pub fn cylinder_normal(cylinder: &Cylinder, p: Vec3) -> Vec3 {
    let a = cylinder.frame.axis;
    if cylinder.capped {
        match cylinder.outline().part(cylinder.frame.to_local(p)) {
            axial::Part::Base => return -a,
            axial::Part::Top => return a,
            axial::Part::Wall => {}
        }
    }
    let f = p - cylinder.frame.base;
    ((f - f.dot(a) * a) / cylinder.radius)
        .try_normalize()
        .unwrap_or(cylinder.frame.u)
}

/// The hit point at `t`, moved onto the surface, and a bound on its rounding error.
///
/// ```text
/// (x, y, z) = the point in the frame,  (x, y) ← R (x, y) / √(x² + y²)   (on the wall)
/// p' = b + x u + y v + z a,   |error| ≤ γ8 (|b| + |x u| + |y v| + |z a|)
/// ```
/// On a capped cylinder, a point nearer an end disc is moved onto the disc instead
/// ([`axial::hit_point`]).
#[must_use]
pub fn cylinder_hit_point(ray: &Ray, cylinder: &Cylinder, t: f64) -> (Vec3, Vec3) {
    axial::hit_point(ray, &cylinder.frame, &cylinder.outline(), t)
}

/// Texture coordinates on the cylinder: around the axis and along it.
///
/// ```text
/// u = φ / 2π,  φ = atan2(y, x) in [0, 2π),   v = z / h      (in the frame)
/// ```
#[must_use]
pub fn axial_uv(frame: &AxisFrame, height: f64, p: Vec3) -> crate::ground::math::Vec2 {
    let local = frame.to_local(p);
    let phi = local.y.atan2(local.x).rem_euclid(std::f64::consts::TAU);
    crate::ground::math::Vec2::new(phi / std::f64::consts::TAU, local.z / height)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Radius 1 around the z axis from z = 0 to z = 2.
    fn upright() -> Cylinder {
        Cylinder::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 2.0), 1.0).unwrap()
    }

    #[test]
    fn the_bounding_sphere_holds_the_cylinder_and_rejects_rays_beside_it() {
        // Around the upright cylinder: centre (0, 0, 1), half 1, reach √2 (1 + 1e-9).
        let c = upright();
        assert_eq!(c.sphere.reach, 2.0_f64.sqrt() * (1.0 + 1e-9));
        let misses = |ray: Ray| c.sphere.misses(&ray, c.frame.base, c.top(), c.radius);
        let along_x = |y: f64, z: f64| Ray::new(Vec3::new(-5.0, y, z), Vec3::X);
        // Through the cylinder's side, and grazing the sphere's edge at distance 1.4.
        assert!(!misses(along_x(0.0, 1.0)));
        assert!(!misses(along_x(1.4, 1.0)));
        // Beside the sphere (distance 1.5 > √2), and pointing away from it.
        assert!(misses(along_x(1.5, 1.0)));
        assert!(misses(Ray::new(Vec3::new(5.0, 0.0, 1.0), Vec3::X)));
    }

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for axis in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let f = AxisFrame::new(Vec3::ONE, axis);
            assert!((f.u.length() - 1.0).abs() < 1e-15 && (f.v.length() - 1.0).abs() < 1e-15);
            assert!(f.u.dot(axis).abs() < 1e-15 && f.v.dot(axis).abs() < 1e-15);
            assert!((f.u.cross(f.v) - axis).length() < 1e-15);
        }
    }

    #[test]
    fn a_ray_across_the_axis_hits_at_the_radius_by_hand() {
        // e = (−5, 0, 1), d = +x: A = 1, B = 2·(1·−5) = −10, C = 25 − 1 = 24, t = 4 and 6.
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 1.0), Vec3::X);
        let (a, b, c) = cylinder_quadratic(&ray, &upright());
        assert_eq!((a, b, c), (1.0, -10.0, 24.0));
        assert_eq!(
            intersect_cylinder(&ray, &upright(), f64::INFINITY),
            Some(4.0)
        );
        assert_eq!(
            intersect_cylinder_naive(&ray, &upright(), 0.0, f64::INFINITY),
            Some(4.0)
        );
        let mut roots = Vec::new();
        cylinder_roots(&ray, &upright(), |t| roots.push(t));
        assert_eq!(roots, vec![4.0, 6.0]);
    }

    #[test]
    fn a_slanted_ray_agrees_with_the_implicit_equation() {
        // An independent check: the hit point is at distance R from the axis and between
        // the ends, and the two tests agree.
        let cyl = Cylinder::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 4.0, 5.0), 0.7).unwrap();
        let ray = Ray::new(
            Vec3::new(-3.0, 1.0, 4.0),
            Vec3::new(1.0, 0.55, 0.1).normalize(),
        );
        let t = intersect_cylinder(&ray, &cyl, f64::INFINITY).unwrap();
        let p = ray.at(t);
        let f = p - cyl.frame.base;
        let along = f.dot(cyl.frame.axis);
        let distance = (f - along * cyl.frame.axis).length();
        assert!((distance - 0.7).abs() < 1e-12, "{distance}");
        assert!((0.0..=cyl.height).contains(&along));
        let naive = intersect_cylinder_naive(&ray, &cyl, 0.0, f64::INFINITY).unwrap();
        assert!((naive - t).abs() < 1e-12);
    }

    #[test]
    fn parallel_to_the_axis_misses_even_on_the_surface() {
        let on_surface = Ray::new(Vec3::new(1.0, 0.0, -1.0), Vec3::Z);
        assert_eq!(
            intersect_cylinder(&on_surface, &upright(), f64::INFINITY),
            None
        );
        assert_eq!(
            intersect_cylinder_naive(&on_surface, &upright(), 0.0, f64::INFINITY),
            None
        );
    }

    #[test]
    fn the_open_ends_let_rays_through() {
        // Down the axis through both open ends: no hit; in through the top end, out through
        // the wall: one hit, from inside.
        let down = Ray::new(Vec3::new(0.2, 0.1, 5.0), Vec3::NEG_Z);
        assert_eq!(intersect_cylinder(&down, &upright(), f64::INFINITY), None);
        let d = Vec3::new(1.0, 0.0, -1.0).normalize();
        let slanted = Ray::new(Vec3::new(0.0, 0.0, 2.5), d);
        // Enters the open top at z = 2, x = 0.5, meets the wall at x = 1, z = 1.5.
        let t = intersect_cylinder(&slanted, &upright(), f64::INFINITY).unwrap();
        assert!((t - 2f64.sqrt()).abs() < 1e-12, "{t}");
        // Passing above the top: the line meets the infinite tube, but not between the ends.
        let above = Ray::new(Vec3::new(-5.0, 0.0, 2.5), Vec3::X);
        assert_eq!(intersect_cylinder(&above, &upright(), f64::INFINITY), None);
    }

    #[test]
    fn tangent_behind_and_inside() {
        let tangent = Ray::new(Vec3::new(-5.0, 1.0, 1.0), Vec3::X);
        assert_eq!(
            intersect_cylinder(&tangent, &upright(), f64::INFINITY),
            Some(5.0)
        );
        let behind = Ray::new(Vec3::new(5.0, 0.0, 1.0), Vec3::X);
        assert_eq!(intersect_cylinder(&behind, &upright(), f64::INFINITY), None);
        let inside = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::Y);
        assert_eq!(
            intersect_cylinder(&inside, &upright(), f64::INFINITY),
            Some(1.0)
        );
    }

    #[test]
    fn a_ray_from_its_own_surface_does_not_hit_it_again() {
        let cyl = upright();
        let ray = Ray::new(
            Vec3::new(-5.0, 0.3, 1.2),
            Vec3::new(1.0, 0.01, 0.02).normalize(),
        );
        let t = intersect_cylinder(&ray, &cyl, f64::INFINITY).unwrap();
        let (p, err) = cylinder_hit_point(&ray, &cyl, t);
        let n = cylinder_normal(&cyl, p);
        // Leaving outwards: nothing; going inwards: the far wall, not the start.
        let out = crate::ground::math::offset_ray_origin(p, err, n, n);
        assert_eq!(
            intersect_cylinder(&Ray::new(out, n), &cyl, f64::INFINITY),
            None
        );
        let inward = ray.direction;
        let start = crate::ground::math::offset_ray_origin(p, err, n, inward);
        let again = intersect_cylinder(&Ray::new(start, inward), &cyl, f64::INFINITY).unwrap();
        assert!(again > 1.0, "{again}");
    }

    #[test]
    fn a_far_thin_cylinder_keeps_its_digits_where_the_textbook_form_does_not() {
        // Radius 1e-3 at 1e7: C = |f⊥|² − R² loses R² entirely in the textbook form.
        let cyl = Cylinder::new(Vec3::new(0.0, 1e7, -1.0), Vec3::new(0.0, 1e7, 1.0), 1e-3).unwrap();
        let ray = Ray::new(Vec3::new(0.0, 0.0, 0.0), Vec3::Y);
        let exact = 1e7 - 1e-3;
        let t = intersect_cylinder(&ray, &cyl, f64::INFINITY).unwrap();
        assert!((t - exact).abs() < 1e-8, "{t}");
        let naive = intersect_cylinder_naive(&ray, &cyl, 0.0, f64::INFINITY);
        assert!(naive.is_none_or(|t| (t - exact).abs() > 1e-6), "{naive:?}");
    }

    #[test]
    fn hit_point_is_on_the_surface_and_the_normal_outward() {
        let cyl = upright();
        let ray = Ray::new(Vec3::new(-5.0, 0.5, 1.0), Vec3::X);
        let t = intersect_cylinder(&ray, &cyl, f64::INFINITY).unwrap();
        let (p, err) = cylinder_hit_point(&ray, &cyl, t);
        assert!(((p.x * p.x + p.y * p.y).sqrt() - 1.0).abs() <= err.length());
        let n = cylinder_normal(&cyl, p);
        assert!((n - Vec3::new(p.x, p.y, 0.0)).length() < 1e-12);
        let uv = axial_uv(&cyl.frame, cyl.height, p);
        assert!((uv.y - 0.5).abs() < 1e-12 && (0.0..1.0).contains(&uv.x));
    }

    #[test]
    fn bad_cylinders_are_rejected() {
        assert_eq!(
            Cylinder::new(Vec3::ONE, Vec3::ONE, 1.0),
            Err(AxialError::NoAxis)
        );
        assert_eq!(
            Cylinder::new(Vec3::ZERO, Vec3::Z, -1.0),
            Err(AxialError::Radius(-1.0))
        );
    }
}
