//! Stage 2 as units: the intersection test of each shape, the ray-sphere test (slides
//! 14-16) and the ray-polygon test (slides 17-20) and this project's other shapes, a unit a
//! course may replace shape by shape. The formulas themselves are geometry's
//! ([`crate::geometry`]); each method here defaults to the reference.
//!
//! A shadow ray needs every crossing of a transparent object, not only the closest (a
//! glass ball, crossed twice, filters the light twice): the quadrics' units answer that
//! too (`sphere_crossings`, ...). A test that only finds the first hit finds the others by
//! continuing the ray from where the next ray would start ([`continued_crossings`]).

use crate::geometry::cone::{self, intersect_cone, Cone};
use crate::geometry::crossings::intersect_concave_polygon;
use crate::geometry::cylinder::{self, intersect_cylinder, Cylinder};
use crate::geometry::polygon::{intersect_polygon, Polygon};
use crate::geometry::sphere::{self, intersect_sphere, Sphere};
use crate::geometry::triangle::{self, Triangle};
use crate::geometry::{ShapeHit, SurfacePoint};
use crate::ground::math::{is_finite3, Vec3};
use crate::ground::ray::Ray;
use crate::stages::spawning::Spawning;

/// Ray-sphere intersection (slides 13-16), a unit a course may replace.
pub trait SphereIntersection {
    /// the smallest `t` in `(0, t_max)` at which `ray` meets `sphere`.
    ///
    /// ```text
    /// A t² + B t + C = 0,   t = (−B ∓ √(B² − 4AC)) / 2A,   the smallest t > 0
    /// ```
    /// Reference: [`intersect_sphere`] (Hearn–Baker discriminant, stable roots).
    #[inline]
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        intersect_sphere(ray, sphere, t_max)
    }

    /// For shadow rays: calls `crossing(t)` for every point in `(0, t_max)` where `ray`
    /// crosses the sphere (a shadow ray through a glass ball crosses it twice).
    ///
    /// By default with this unit's own test and spawning: the first hit, then the first hit
    /// of the ray continued from where a ray leaving that hit starts, twice at the most
    /// ([`continued_crossings`]); a ray that starts on the surface and finds it again at
    /// once crosses it once more. The reference ([`sphere_crossings`]) takes both roots of
    /// one quadratic instead.
    #[inline]
    fn sphere_crossings(&self, ray: &Ray, sphere: &Sphere, t_max: f64, crossing: impl FnMut(f64))
    where
        Self: Spawning + Sized,
    {
        continued_crossings(
            self,
            ray,
            t_max,
            2,
            |segment, t_max| {
                let t = self.intersect_sphere(segment, sphere, t_max)?;
                let (point, error) = sphere::sphere_hit_point(segment, sphere, t);
                let outward_normal = self.sphere_normal(sphere, point);
                Some((
                    t,
                    SurfacePoint {
                        point,
                        error,
                        outward_normal,
                    },
                ))
            },
            crossing,
        );
    }

    /// the unit outward normal of `sphere` at the surface point `p`.
    ///
    /// ```text
    /// n = (p − c) / R
    /// ```
    /// Reference: [`sphere::sphere_normal`].
    #[inline]
    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        sphere::sphere_normal(sphere, p)
    }
}

/// Ray-polygon intersection (slides 17-20), a unit a course may replace.
pub trait PolygonIntersection {
    /// where `ray` meets `polygon` in `(0, t_max)`.
    ///
    /// ```text
    /// t = ((p0 − e) · n) / (d · n),   inside if (pt − pi) · qi ≥ 0 for every edge i
    /// ```
    /// Return [`ShapeHit::at`]`(t)` for a hit; the reference also returns where on the
    /// polygon it is, so that the hit point can be rebuilt without rounding error.
    /// Reference: [`intersect_polygon`] (watertight fan triangles).
    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        intersect_polygon(ray, polygon, t_max).map(|h| ShapeHit {
            t: h.t,
            fan: Some((h.fan, h.barycentric)),
        })
    }
}

/// The shapes beyond the lecture's sphere and convex polygon: concave polygons, open
/// cylinders and cones, triangles with vertex normals (this project's additions), a unit a
/// course may replace.
pub trait ShapeIntersection {
    /// Concave polygons: where `ray` meets a polygon with a clockwise turn, by the
    /// crossings test (Haines, Graphics Gems IV).
    ///
    /// ```text
    /// inside iff the half-line from pt crosses an odd number of edges
    /// ```
    /// Reference: [`intersect_concave_polygon`] (the count in the ray's frame, watertight).
    #[inline]
    fn intersect_concave_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<f64> {
        intersect_concave_polygon(ray, polygon, t_max)
    }

    /// the smallest `t` in `(0, t_max)` at which `ray` meets the open cylinder.
    ///
    /// ```text
    /// A t² + B t + C = 0 across the axis,   kept if 0 ≤ (e + t d − b) · a ≤ h
    /// ```
    /// Reference: [`intersect_cylinder`] (origin moved next to the cylinder, stable roots).
    #[inline]
    fn intersect_cylinder(&self, ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
        intersect_cylinder(ray, cylinder, t_max)
    }

    /// For shadow rays: calls `crossing(t)` for every root between the cylinder's
    /// ends in `(0, t_max)` (a shadow ray through a glass tube crosses its wall twice).
    ///
    /// Reference: [`cylinder::cylinder_roots`] past [`cylinder::cylinder_t_min`].
    #[inline]
    fn cylinder_crossings(
        &self,
        ray: &Ray,
        cylinder: &Cylinder,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        let c = cylinder;
        if c.sphere.misses(ray, c.frame.base, c.top(), c.radius) {
            return;
        }
        let t_min = cylinder::cylinder_t_min(ray, c);
        cylinder::cylinder_roots(ray, c, |t| {
            if t > t_min && t < t_max {
                crossing(t);
            }
        });
    }

    /// the smallest `t` in `(0, t_max)` at which `ray` meets the open cone.
    ///
    /// ```text
    /// A t² + B t + C = 0 for x² + y² = (rb − k z)²,   kept if 0 ≤ z ≤ h
    /// ```
    /// Reference: [`intersect_cone`] (origin moved next to the cone, stable roots).
    #[inline]
    fn intersect_cone(&self, ray: &Ray, cone: &Cone, t_max: f64) -> Option<f64> {
        intersect_cone(ray, cone, t_max)
    }

    /// For shadow rays: calls `crossing(t)` for every root between the cone's
    /// ends in `(0, t_max)`.
    ///
    /// Reference: [`cone::cone_roots`] past [`cone::cone_t_min`].
    #[inline]
    fn cone_crossings(&self, ray: &Ray, cone: &Cone, t_max: f64, mut crossing: impl FnMut(f64)) {
        if cone
            .sphere
            .misses(ray, cone.frame.base, cone.top(), cone.base_radius)
        {
            return;
        }
        let t_min = cone::cone_t_min(ray, cone);
        cone::cone_roots(ray, cone, |t| {
            if t > t_min && t < t_max {
                crossing(t);
            }
        });
    }

    /// where `ray` meets a triangle in `(0, t_max)`; the reference also returns
    /// the hit's barycentric weights (as fan triangle 0), which smooth shading needs.
    ///
    /// ```text
    /// t = ((p0 − e) · n) / (d · n),   inside if (pt − pi) · qi ≥ 0 for i = 0, 1, 2
    /// ```
    /// Reference: [`crate::geometry::polygon::intersect_triangle`] (watertight).
    #[inline]
    fn intersect_triangle(&self, ray: &Ray, triangle: &Triangle, t_max: f64) -> Option<ShapeHit> {
        crate::geometry::polygon::intersect_triangle(ray, triangle.vertices, t_max).map(|h| {
            ShapeHit {
                t: h.t,
                fan: Some((0, h.barycentric)),
            }
        })
    }

    /// the shading normal of a smooth triangle at barycentric weights `b`.
    ///
    /// ```text
    /// ns = normalize(b0 n0 + b1 n1 + b2 n2)
    /// ```
    /// Reference: [`triangle::smooth_normal`] (Phong's interpolation).
    #[inline]
    fn smooth_normal(&self, triangle: &Triangle, b: [f64; 3]) -> Vec3 {
        triangle::smooth_normal(triangle, b)
    }
}

/// The reference's crossings of a ray with a sphere: every root of the ray-sphere
/// quadratic in `(0, t_max)` (a shadow ray through a glass ball crosses it twice).
///
/// ```text
/// both roots of the stable quadratic, kept if t_min < t < t_max
/// ```
/// Both roots of [`sphere::sphere_roots`] past [`sphere::sphere_t_min`].
#[inline]
pub fn sphere_crossings(ray: &Ray, sphere: &Sphere, t_max: f64, mut crossing: impl FnMut(f64)) {
    // Outside and pointing away: no crossing, and no square root spent.
    let f = ray.origin - sphere.center;
    if ray.direction.dot(f) > 0.0 && f.dot(f) > sphere.radius * sphere.radius {
        return;
    }
    if let Some((t0, t1)) = sphere::sphere_roots(ray, sphere) {
        let t_min = sphere::sphere_t_min(ray, sphere);
        for t in [t0, t1] {
            if t > t_min && t < t_max {
                crossing(t);
            }
        }
    }
}

/// Every crossing of `ray` with a surface in `(0, t_max)`, found with a test that gives only
/// the first hit: the first hit, then the first hit of the ray continued from where a ray
/// leaving that hit starts ([`Spawning::spawn_origin`]), and so on, `most` crossings at the
/// most (a line meets a sphere, an open cylinder or a cone at most twice).
///
/// ```text
/// t1 = first(e, d, t_max);   e1 = spawn(p1, d);   t2 = (e1 − e) · d + first(e1, d, t_max − (e1 − e) · d);  ...
/// ```
/// `first(ray, t_max)` is the test: the first hit's `t` and its surface point. This is how
/// a tracer whose tests find the first hit alone filters light through a glass ball: a
/// start that is not past the surface finds the surface again at once.
pub fn continued_crossings(
    spawning: &impl Spawning,
    ray: &Ray,
    t_max: f64,
    most: usize,
    mut first: impl FnMut(&Ray, f64) -> Option<(f64, SurfacePoint)>,
    mut crossing: impl FnMut(f64),
) {
    let mut segment = *ray;
    let mut travelled = 0.0;
    for _ in 0..most {
        let Some((t, surface)) = first(&segment, t_max - travelled) else {
            return;
        };
        crossing(travelled + t);
        let origin = spawning.spawn_origin(&surface, ray.direction);
        if !is_finite3(origin) {
            return;
        }
        travelled = (origin - ray.origin).dot(ray.direction);
        if travelled.is_nan() || travelled >= t_max {
            return;
        }
        segment = Ray {
            origin,
            direction: ray.direction,
        };
    }
}
