//! Stage 2 as the tracer runs it (slides 13-20): the intersection test of each shape by the
//! kernels' formulas, the surface point of the closest hit, the normal shading uses there,
//! and where a secondary ray leaving it starts.
//!
//! The formulas themselves are geometry's ([`crate::geometry`]); which of them run is the
//! kernels' choice ([`Kernels`]). [`Intersect`] gives every implementation of the kernels
//! these steps, shape by shape, so that the tracer, the search for hits and the teaching
//! tools ask one question ("where does this ray meet this shape?") and get the kernels'
//! answer.

use crate::geometry::{Shape, ShapeHit, SurfacePoint};
use crate::ground::math::{is_finite3, Vec3};
use crate::ground::ray::Ray;
use crate::stages::kernels::Kernels;

/// The steps of stage 2 for any shape, by the kernels' formulas. Implemented for every
/// [`Kernels`]; nothing to override here: a course replaces the formulas, in [`Kernels`].
pub trait Intersect: Kernels {
    /// The ray's closest hit with `shape` in `(0, t_max)`.
    ///
    /// ```text
    /// sphere:  A t² + B t + C = 0, the smallest t > 0          (slides 14-16)
    /// polygon: t = ((p0 − e) · n) / (d · n), inside every edge (slides 17-20)
    /// ```
    #[inline]
    #[must_use]
    fn intersect(&self, shape: &Shape, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        let hit = match shape {
            Shape::Sphere(s) => self.intersect_sphere(ray, s, t_max).map(ShapeHit::at),
            Shape::Polygon(p) if p.convex => self.intersect_polygon(ray, p, t_max),
            Shape::Polygon(p) => self
                .intersect_concave_polygon(ray, p, t_max)
                .map(ShapeHit::at),
            Shape::Cylinder(c) => self.intersect_cylinder(ray, c, t_max).map(ShapeHit::at),
            Shape::Cone(c) => self.intersect_cone(ray, c, t_max).map(ShapeHit::at),
            Shape::Triangle(triangle) => self.intersect_triangle(ray, triangle, t_max),
        };
        debug_assert!(
            hit.is_none_or(|h| h.t.is_finite() && h.t > 0.0),
            "an intersection must be at a finite t > 0"
        );
        hit
    }

    /// Calls `crossing(t)` for every point where the ray crosses the surface of `shape` in
    /// `(0, t_max)`: both roots of a sphere, cylinder or cone, the one hit of a polygon or
    /// triangle. Shadow rays use it to filter light through every transparent surface on
    /// their way.
    #[inline]
    fn crossings(&self, shape: &Shape, ray: &Ray, t_max: f64, mut crossing: impl FnMut(f64)) {
        match shape {
            Shape::Sphere(s) => self.sphere_crossings(ray, s, t_max, crossing),
            Shape::Cylinder(c) => self.cylinder_crossings(ray, c, t_max, crossing),
            Shape::Cone(c) => self.cone_crossings(ray, c, t_max, crossing),
            Shape::Polygon(_) | Shape::Triangle(_) => {
                if let Some(hit) = self.intersect(shape, ray, t_max) {
                    crossing(hit.t);
                }
            }
        }
    }

    /// The full surface point of a hit that [`Intersect::intersect`] returned: the point
    /// rebuilt where the test says it is ([`Shape::hit_point`]), its rounding-error bound,
    /// and the outward normal there (a sphere's by the kernels' `sphere_normal`).
    #[inline]
    #[must_use]
    fn surface_point(&self, shape: &Shape, ray: &Ray, hit: &ShapeHit) -> SurfacePoint {
        let (point, error) = shape.hit_point(ray, hit);
        let outward_normal = match shape {
            Shape::Sphere(s) => self.sphere_normal(s, point),
            _ => shape.outward_normal(point),
        };
        debug_assert!(
            is_finite3(point) && is_finite3(error),
            "a hit point and its error bound must be finite"
        );
        debug_assert!(
            (outward_normal.length() - 1.0).abs() <= 1e-12,
            "a normal must be finite and unit"
        );
        SurfacePoint {
            point,
            error,
            outward_normal,
        }
    }

    /// The normal that shading uses at a hit, on the side of `surface.outward_normal`'s
    /// front: the geometric normal, except on a triangle with vertex normals, where it is
    /// Phong's interpolation of them ([`Kernels::smooth_normal`]).
    #[inline]
    #[must_use]
    fn shading_normal(&self, shape: &Shape, hit: &ShapeHit, surface: &SurfacePoint) -> Vec3 {
        match shape {
            Shape::Triangle(triangle) if triangle.normals.is_some() => {
                let b = hit
                    .fan
                    .map_or_else(|| triangle.barycentric(surface.point), |(_, b)| b);
                self.smooth_normal(triangle, b)
            }
            _ => surface.outward_normal,
        }
    }

    /// The start of a secondary ray leaving `surface` along `direction`, as the kernels
    /// place it ([`Kernels::spawn_origin`]): the robust ones past the point's
    /// rounding-error bound, on the side `direction` leaves on; the naive ones on the point
    /// itself, relying on their fixed epsilon.
    #[inline]
    #[must_use]
    fn spawn(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        debug_assert!(is_finite3(direction), "spawned direction must be finite");
        let origin = self.spawn_origin(surface, direction);
        debug_assert!(is_finite3(origin), "spawned origin must be finite");
        origin
    }
}

impl<K: Kernels> Intersect for K {}

#[cfg(test)]
mod tests {
    use super::Intersect;
    use crate::geometry::{Shape, Sphere};
    use crate::ground::math::Vec3;
    use crate::ground::ray::Ray;
    use crate::stages::kernels::Robust;

    #[test]
    fn sphere_crossings_are_both_roots() {
        let shape = Shape::Sphere(Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        });
        let mut ts = Vec::new();
        Robust.crossings(&shape, &Ray::new(Vec3::ZERO, Vec3::Z), 100.0, |t| {
            ts.push(t)
        });
        assert_eq!(ts, vec![4.0, 6.0]);
        ts.clear();
        Robust.crossings(&shape, &Ray::new(Vec3::ZERO, Vec3::Z), 5.0, |t| ts.push(t));
        assert_eq!(ts, vec![4.0]);
    }
}
