//! The lecture's stages, each a unit a course may replace, and the kernels that compute
//! them.
//!
//! A stage is one step of the algorithm as the lecture teaches it, with every decision its
//! slide makes inside it, and the tracer calls it wherever the lecture uses that step:
//!
//! ```text
//! unit                    the lecture's step                                  file
//! Viewing                 the viewing ray through a pixel (slide 6)           viewing.rs
//! SphereIntersection      ray-sphere: the roots, the valid t, the normal       intersection.rs
//!                         (slides 13-16), for every ray, shadow rays too
//! PolygonIntersection     ray-polygon: the plane, then the edges (16-20)       intersection.rs
//! ShapeIntersection       concave polygons, cylinders, cones, triangles         intersection.rs
//!                         (this project's additions)
//! Spawning                where a secondary ray starts: P, or just past it     spawning.rs
//! Shading                 the local intensity Il: ambient and each light (8)  shading.rs
//! Shadows                 whether to shoot a shadow ray (n · L), where it      shadow.rs
//!                         goes, how a blocker's Kt filters the light (22-24)
//! Reflection              the mirror direction R (12)                          reflection.rs
//! Refraction              Snell's law: the normal turned to face the ray, ηr,  refraction.rs
//!                         T or total internal reflection (25-26)
//! Recursion               the weights Ws, Wt and color = Il + Ks·Is + Kt·It (12) recursion.rs
//! ```
//!
//! Each unit is a trait whose methods default to the reference. Every type that implements
//! all of them is a [`Stages`]: the tracer is generic over it, as it is over its recorder
//! and its search, so the calls are resolved at compile time and the reference compiles to
//! the same code as calling the formulas directly. Four implementations ship
//! ([`kernels`]): [`kernels::Robust`] (the reference), [`kernels::Naive`] (the lecture's
//! formulas as printed, with a fixed epsilon) and their single-precision versions;
//! `--kernels` chooses one ([`choice::KernelChoice`]). A student's stages are a fifth: the
//! student writes one unit whole and keeps the reference for every other.
//!
//! How a pixel's viewing rays are placed is [`sampling`].

pub mod choice;
pub mod intersection;
pub mod kernels;
pub mod recursion;
pub mod reflection;
pub mod refraction;
pub mod sampling;
pub mod shading;
pub mod shadow;
pub mod spawning;
pub mod viewing;

pub use intersection::{PolygonIntersection, ShapeIntersection, SphereIntersection};
pub use recursion::Recursion;
pub use reflection::Reflection;
pub use refraction::Refraction;
pub use shading::Shading;
pub use shadow::Shadows;
pub use spawning::Spawning;
pub use viewing::Viewing;

use crate::geometry::{Shape, ShapeHit, SurfacePoint};
use crate::ground::math::{is_finite3, Vec3};
use crate::ground::ray::Ray;

/// Every stage of the lecture: what the tracer needs. Implemented for every type that
/// implements all the units (each has the reference as its default), so there is nothing
/// to write here; the methods below are the steps the tracer takes with the units, shape
/// by shape.
///
/// Implementations must be deterministic and free of side effects: the tracer may call a
/// method more than once for the same inputs (a pixel traced twice gives the same colour
/// bit for bit).
pub trait Stages:
    Viewing
    + SphereIntersection
    + PolygonIntersection
    + ShapeIntersection
    + Spawning
    + Shading
    + Shadows
    + Reflection
    + Refraction
    + Recursion
    + Sync
    + Sized
{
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

    /// The full surface point of a hit that [`Stages::intersect`] returned: the point
    /// rebuilt where the test says it is ([`Shape::hit_point`]), its rounding-error bound,
    /// and the outward normal there (a sphere's by the unit's `sphere_normal`).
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
    /// Phong's interpolation of them ([`ShapeIntersection::smooth_normal`]).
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

    /// The start of a secondary ray leaving `surface` along `direction`, where the
    /// [`Spawning`] unit puts it.
    #[inline]
    #[must_use]
    fn spawn(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        debug_assert!(is_finite3(direction), "spawned direction must be finite");
        let origin = self.spawn_origin(surface, direction);
        debug_assert!(is_finite3(origin), "spawned origin must be finite");
        origin
    }
}

impl<T> Stages for T where
    T: Viewing
        + SphereIntersection
        + PolygonIntersection
        + ShapeIntersection
        + Spawning
        + Shading
        + Shadows
        + Reflection
        + Refraction
        + Recursion
        + Sync
        + Sized
{
}
