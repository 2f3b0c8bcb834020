//! Mistakes in the ray-sphere test (its roots, `t < 0`, the sphere's normal: slide 16),
//! the ray-polygon test (inside every edge: slide 20), and where a secondary ray starts.

use crate::geometry::polygon::Polygon;
use crate::geometry::sphere::Sphere;
use crate::geometry::{ShapeHit, SurfacePoint};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::stages::intersection::{PolygonIntersection, SphereIntersection};
use crate::stages::spawning::Spawning;

/// The roots of the ray-sphere quadratic, near first (slides 15-16), with `A = d · d`
/// where the lecture's unit `d` has 1.
///
/// ```text
/// A = d · d,  B = 2 d · (e − c),  C = |e − c|² − R²
/// t0,1 = (−B ∓ √(B² − 4AC)) / 2A
/// ```
fn roots(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    let f = ray.origin - sphere.center;
    let a = ray.direction.dot(ray.direction);
    let b = 2.0 * ray.direction.dot(f);
    let c = f.dot(f) - sphere.radius * sphere.radius;
    let disc = b * b - 4.0 * a * c;
    (disc >= 0.0).then(|| {
        (
            (-b - disc.sqrt()) / (2.0 * a),
            (-b + disc.sqrt()) / (2.0 * a),
        )
    })
}

/// Takes the far root.
pub struct FarRoot;
impl SphereIntersection for FarRoot {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (_, far) = roots(ray, sphere)?;
        (far > 1e-4 && far < t_max).then_some(far)
    }
}

crate::reference_stages!(
    FarRoot: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Takes the near root even when it is behind the ray (`t0` taken when `t0 < 0`).
pub struct NegativeT;
impl SphereIntersection for NegativeT {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (near, _) = roots(ray, sphere)?;
        (near < t_max).then_some(near)
    }
}

crate::reference_stages!(
    NegativeT: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Leaves `A` out, as if every direction were unit.
pub struct ForgotA;
impl SphereIntersection for ForgotA {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let f = ray.origin - sphere.center;
        let b = 2.0 * ray.direction.dot(f);
        let c = f.dot(f) - sphere.radius * sphere.radius;
        let disc = b * b - 4.0 * c;
        if disc < 0.0 {
            return None;
        }
        [(-b - disc.sqrt()) / 2.0, (-b + disc.sqrt()) / 2.0]
            .into_iter()
            .find(|&t| t > 1e-4 && t < t_max)
    }
}

crate::reference_stages!(
    ForgotA: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The sphere's normal as `p − c`, not divided by `R` (slide 16 has `(p − c) / R`): unit
/// only on a ball of radius 1.
pub struct NormalNotUnit;
impl SphereIntersection for NormalNotUnit {
    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        p - sphere.center
    }
}

crate::reference_stages!(
    NormalNotUnit: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The lecture's polygon test, with each edge's `qi` turned the wrong way (`edge × n`).
pub struct EdgesReversed;
impl PolygonIntersection for EdgesReversed {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let t = (p[0] - ray.origin).dot(n) / ray.direction.dot(n);
        if !(t > 1e-9 && t < t_max) {
            return None;
        }
        let pt = ray.at(t);
        let inside =
            (0..p.len()).all(|i| (pt - p[i]).dot((p[(i + 1) % p.len()] - p[i]).cross(n)) >= 0.0);
        inside.then(|| ShapeHit::at(t))
    }
}

crate::reference_stages!(
    EdgesReversed: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Counts a point on an edge as outside (`> 0` for `≥ 0`).
pub struct StrictEdges;
impl PolygonIntersection for StrictEdges {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let d_dot_n = ray.direction.dot(n);
        if d_dot_n == 0.0 {
            return None;
        }
        let t = (p[0] - ray.origin).dot(n) / d_dot_n;
        if !(t > 1e-9 && t < t_max) {
            return None;
        }
        let pt = ray.at(t);
        let inside =
            (0..p.len()).all(|i| (pt - p[i]).dot(n.cross(p[(i + 1) % p.len()] - p[i])) > 0.0);
        inside.then(|| ShapeHit::at(t))
    }
}

crate::reference_stages!(
    StrictEdges: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The lecture's test taking any root `t > 0`, and every secondary ray started on the hit
/// point itself: a shadow ray meets the surface it starts on about half the time (shadow
/// acne).
pub struct NoOffset;
impl SphereIntersection for NoOffset {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (near, far) = roots(ray, sphere)?;
        [near, far].into_iter().find(|&t| t > 0.0 && t < t_max)
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        (p - sphere.center) / sphere.radius
    }
}

impl Spawning for NoOffset {
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

crate::reference_stages!(
    NoOffset: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);
