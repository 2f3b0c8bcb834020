//! Stage 2: intersection. One file per primitive (sphere, convex polygon, concave polygon
//! by the crossings test, cylinder, cone, triangle with vertex normals); this module picks
//! the test for each shape.
//!
//! Finding the hit is split in two, as pbrt does: the per-primitive test returns only
//! `t` and what is needed to rebuild the point ([`ShapeHit`]); the full [`SurfacePoint`]
//! (point, error bound, normal) is computed once, for the closest hit only.

pub mod aabb;
pub mod bounds;
pub mod cone;
pub mod crossings;
pub mod cylinder;
pub mod float;
pub mod polygon;
pub mod precision;
pub mod sphere;
pub mod triangle;

use serde::Serialize;

use crate::geometry::aabb::Aabb;
#[cfg(doc)]
use crate::ground::math::offset_ray_origin;
use crate::ground::math::{is_finite3, Vec2, Vec3};
use crate::ground::ray::Ray;
use crate::stages::kernels::Kernels;

pub use cone::Cone;
pub use cylinder::{AxialError, Cylinder};
pub use polygon::{
    intersect_polygon, intersect_polygon_naive, intersect_triangle, Polygon, PolygonError,
};
pub use sphere::{intersect_sphere, intersect_sphere_naive, Sphere, SphereQuadratic};
pub use triangle::{Triangle, TriangleError};

/// Which intersection and ray-spawning kernels the tracer uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// Numerically careful: Hearn–Baker sphere test with stable roots, watertight polygon
    /// test, secondary rays spawned past the hit point's rounding-error bound.
    #[default]
    Robust,
    /// The lecture's formulas as printed, with a fixed epsilon (t > 1e-4) to keep
    /// secondary rays from re-hitting the surface they start on.
    Naive,
    /// The robust tests computed in single precision, f32 (src/geometry/precision.rs).
    RobustF32,
    /// The lecture's formulas computed in single precision, f32 (src/geometry/precision.rs).
    NaiveF32,
}

/// The fixed epsilon of the naive kernels: hits closer than this are ignored.
pub const NAIVE_T_MIN: f64 = 1e-4;

/// A primitive's geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// A planar polygon: convex (the lecture's edge test) or concave (the crossings test).
    Polygon(Polygon),
    /// An open cylinder, without end caps.
    Cylinder(Cylinder),
    /// An open truncated cone, without end caps.
    Cone(Cone),
    /// A triangle, with vertex normals when it is smooth.
    Triangle(Triangle),
}

/// The result of one ray-primitive test: how far, and where on the primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// For convex polygons and triangles: the fan triangle (0 for a triangle) and the
    /// barycentric weights of the hit (robust tests only).
    pub fan: Option<(usize, [f64; 3])>,
}

/// Everything about a hit point that shading and spawning need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The hit point `p`.
    pub point: Vec3,
    /// Componentwise bound on the rounding error of `point`.
    pub error: Vec3,
    /// Unit geometric normal pointing out of the object's front (outward for a sphere).
    pub outward_normal: Vec3,
}

impl ShapeHit {
    /// A hit at `t` with nothing more known about where on the shape it is: the hit point is
    /// then `e + t·d` (what the lecture computes).
    #[must_use]
    pub fn at(t: f64) -> Self {
        Self { t, fan: None }
    }
}

impl SurfacePoint {
    /// The start of a secondary ray leaving this point along `direction`, as the kernels
    /// `kernels` place it ([`Kernels::spawn_origin`]).
    ///
    /// Robust kernels move it past the point's rounding-error bound, to the side of the
    /// surface that `direction` leaves on ([`offset_ray_origin`]); naive kernels start on
    /// the point itself and rely on [`NAIVE_T_MIN`].
    #[must_use]
    pub fn spawn_origin(&self, direction: Vec3, kernels: KernelChoice) -> Vec3 {
        crate::with_kernels!(kernels, |k| self.spawn_origin_with(direction, k))
    }

    /// [`SurfacePoint::spawn_origin`] with kernels chosen at compile time.
    #[inline]
    #[must_use]
    pub fn spawn_origin_with<K: Kernels>(&self, direction: Vec3, kernels: &K) -> Vec3 {
        debug_assert!(is_finite3(direction), "spawned direction must be finite");
        let origin = kernels.spawn_origin(self, direction);
        debug_assert!(is_finite3(origin), "spawned origin must be finite");
        origin
    }
}

impl Shape {
    /// The ray's closest hit with this shape in `(0, t_max)`, by the kernels `kernels`.
    #[must_use]
    pub fn intersect(&self, ray: &Ray, t_max: f64, kernels: KernelChoice) -> Option<ShapeHit> {
        crate::with_kernels!(kernels, |k| self.intersect_with(ray, t_max, k))
    }

    /// [`Shape::intersect`] with kernels chosen at compile time.
    #[inline]
    #[must_use]
    pub fn intersect_with<K: Kernels>(
        &self,
        ray: &Ray,
        t_max: f64,
        kernels: &K,
    ) -> Option<ShapeHit> {
        let hit = match self {
            Self::Sphere(s) => kernels.intersect_sphere(ray, s, t_max).map(ShapeHit::at),
            Self::Polygon(p) if p.convex => kernels.intersect_polygon(ray, p, t_max),
            Self::Polygon(p) => kernels
                .intersect_concave_polygon(ray, p, t_max)
                .map(ShapeHit::at),
            Self::Cylinder(c) => kernels.intersect_cylinder(ray, c, t_max).map(ShapeHit::at),
            Self::Cone(c) => kernels.intersect_cone(ray, c, t_max).map(ShapeHit::at),
            Self::Triangle(triangle) => kernels.intersect_triangle(ray, triangle, t_max),
        };
        debug_assert!(
            hit.is_none_or(|h| h.t.is_finite() && h.t > 0.0),
            "an intersection must be at a finite t > 0"
        );
        hit
    }

    /// Calls `crossing(t)` for every point where the ray crosses this shape's surface in
    /// `(0, t_max)`: both roots of a sphere, cylinder or cone, the one hit of a polygon or
    /// triangle. Shadow rays use it
    /// to filter light through every transparent surface on their way.
    pub fn crossings(
        &self,
        ray: &Ray,
        t_max: f64,
        kernels: KernelChoice,
        crossing: impl FnMut(f64),
    ) {
        crate::with_kernels!(kernels, |k| self.crossings_with(ray, t_max, k, crossing))
    }

    /// [`Shape::crossings`] with kernels chosen at compile time.
    #[inline]
    pub fn crossings_with<K: Kernels>(
        &self,
        ray: &Ray,
        t_max: f64,
        kernels: &K,
        mut crossing: impl FnMut(f64),
    ) {
        match self {
            Self::Sphere(s) => kernels.sphere_crossings(ray, s, t_max, crossing),
            Self::Cylinder(c) => kernels.cylinder_crossings(ray, c, t_max, crossing),
            Self::Cone(c) => kernels.cone_crossings(ray, c, t_max, crossing),
            Self::Polygon(_) | Self::Triangle(_) => {
                if let Some(hit) = self.intersect_with(ray, t_max, kernels) {
                    crossing(hit.t);
                }
            }
        }
    }

    /// The smallest axis-aligned box that holds the shape, widened where it is computed so
    /// that it holds the exact shape ([`bounds`]). Accelerators group objects by it.
    ///
    /// ```text
    /// sphere:  [c − R, c + R]           polygon, triangle:  [min over pi, max over pi]
    /// cylinder, cone:  the box of the two end circles, ci ± r √(ui² + vi²)
    /// ```
    #[must_use]
    pub fn bounds(&self) -> Aabb {
        match self {
            Self::Sphere(s) => bounds::sphere_bounds(s.center, s.radius),
            Self::Polygon(p) => bounds::vertex_bounds(&p.vertices),
            Self::Triangle(t) => bounds::vertex_bounds(&t.vertices),
            Self::Cylinder(c) => bounds::axial_bounds(&c.frame, c.height, c.radius, c.radius),
            Self::Cone(c) => bounds::axial_bounds(&c.frame, c.height, c.base_radius, c.top_radius),
        }
    }

    /// The full surface point for a hit that [`Shape::intersect`] returned.
    #[must_use]
    pub fn surface_point(&self, ray: &Ray, hit: &ShapeHit) -> SurfacePoint {
        self.surface_point_with(ray, hit, &crate::stages::kernels::Robust)
    }

    /// [`Shape::surface_point`], with the sphere's normal from the kernels `kernels`.
    #[inline]
    #[must_use]
    pub fn surface_point_with<K: Kernels>(
        &self,
        ray: &Ray,
        hit: &ShapeHit,
        kernels: &K,
    ) -> SurfacePoint {
        let surface = self.surface_point_unchecked(ray, hit, kernels);
        debug_assert!(
            is_finite3(surface.point) && is_finite3(surface.error),
            "a hit point and its error bound must be finite"
        );
        debug_assert!(
            (surface.outward_normal.length() - 1.0).abs() <= 1e-12,
            "a normal must be finite and unit"
        );
        surface
    }

    fn surface_point_unchecked<K: Kernels>(
        &self,
        ray: &Ray,
        hit: &ShapeHit,
        kernels: &K,
    ) -> SurfacePoint {
        match self {
            Self::Sphere(s) => {
                let (point, error) = sphere::sphere_hit_point(ray, s, hit.t);
                SurfacePoint {
                    point,
                    error,
                    outward_normal: kernels.sphere_normal(s, point),
                }
            }
            Self::Polygon(p) => {
                let (point, error) = match hit.fan {
                    Some((fan, b)) => polygon::polygon_hit_point(p, fan, b),
                    None if !p.convex => crossings::plane_hit_point(ray, p, hit.t),
                    None => (ray.at(hit.t), Vec3::ZERO),
                };
                SurfacePoint {
                    point,
                    error,
                    outward_normal: p.normal,
                }
            }
            Self::Cylinder(c) => {
                let (point, error) = cylinder::cylinder_hit_point(ray, c, hit.t);
                SurfacePoint {
                    point,
                    error,
                    outward_normal: cylinder::cylinder_normal(c, point),
                }
            }
            Self::Cone(c) => {
                let (point, error) = cone::cone_hit_point(ray, c, hit.t);
                SurfacePoint {
                    point,
                    error,
                    outward_normal: cone::cone_normal(c, point),
                }
            }
            Self::Triangle(triangle) => {
                let (point, error) = match hit.fan {
                    Some((_, b)) => triangle_hit_point(triangle, b),
                    None => (ray.at(hit.t), Vec3::ZERO),
                };
                SurfacePoint {
                    point,
                    error,
                    outward_normal: triangle.normal,
                }
            }
        }
    }

    /// The normal that shading uses at a hit, on the side of `surface.outward_normal`'s
    /// front: the geometric normal, except on a triangle with vertex normals, where it is
    /// Phong's interpolation of them ([`Kernels::smooth_normal`]).
    #[inline]
    #[must_use]
    pub fn shading_normal_with<K: Kernels>(
        &self,
        hit: &ShapeHit,
        surface: &SurfacePoint,
        kernels: &K,
    ) -> Vec3 {
        match self {
            Self::Triangle(triangle) if triangle.normals.is_some() => {
                let b = hit
                    .fan
                    .map_or_else(|| triangle.barycentric(surface.point), |(_, b)| b);
                kernels.smooth_normal(triangle, b)
            }
            _ => surface.outward_normal,
        }
    }

    /// Texture coordinates of a surface point.
    ///
    /// Sphere (latitude/longitude), from the unit outward normal `n`:
    /// ```text
    /// u = φ / 2π,  φ = atan2(nz, nx) in [0, 2π)          (around the y axis)
    /// v = θ / π,   θ = acos(ny)                           (0 at the top, 1 at the bottom)
    /// ```
    /// Polygon: the per-vertex `uv`, interpolated with the barycentric weights; without
    /// them, planar coordinates in scene units, with `û` along the first edge and
    /// `v̂ = n × û`:
    /// ```text
    /// (u, v) = the vertices' uv, interpolated at p
    /// (u, v) = ((p − p0) · û, (p − p0) · v̂)
    /// ```
    /// Triangle: its `uv` interpolated, or the barycentric weights `(b1, b2)`. Cylinder and
    /// cone: the angle around the axis and the height along it ([`cylinder::axial_uv`]).
    #[must_use]
    pub fn uv(&self, hit: &ShapeHit, surface: &SurfacePoint) -> Vec2 {
        match self {
            Self::Sphere(_) => {
                let n = surface.outward_normal;
                let phi = n.z.atan2(n.x).rem_euclid(std::f64::consts::TAU);
                let theta = n.y.clamp(-1.0, 1.0).acos();
                Vec2::new(phi / std::f64::consts::TAU, theta / std::f64::consts::PI)
            }
            Self::Polygon(p) => match &p.uvs {
                Some(uvs) => {
                    let (fan, b) = hit
                        .fan
                        .unwrap_or_else(|| polygon::fan_barycentric(p, surface.point));
                    b[0] * uvs[0] + b[1] * uvs[fan + 1] + b[2] * uvs[fan + 2]
                }
                None => {
                    let relative = surface.point - p.vertices[0];
                    Vec2::new(relative.dot(p.u_axis), relative.dot(p.v_axis))
                }
            },
            Self::Cylinder(c) => cylinder::axial_uv(&c.frame, c.height, surface.point),
            Self::Cone(c) => cylinder::axial_uv(&c.frame, c.height, surface.point),
            Self::Triangle(triangle) => {
                let b = hit
                    .fan
                    .map_or_else(|| triangle.barycentric(surface.point), |(_, b)| b);
                match &triangle.uvs {
                    Some(uvs) => b[0] * uvs[0] + b[1] * uvs[1] + b[2] * uvs[2],
                    None => Vec2::new(b[1], b[2]),
                }
            }
        }
    }

    /// The shape's kind in words, as default object names use it (`"sphere 3"`).
    #[must_use]
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Sphere(_) => "sphere",
            Self::Polygon(_) => "polygon",
            Self::Cylinder(_) => "cylinder",
            Self::Cone(_) => "cone",
            Self::Triangle(_) => "triangle",
        }
    }
}

/// The point with barycentric weights `b` on a triangle, and its rounding-error bound.
///
/// ```text
/// p = b0 p0 + b1 p1 + b2 p2,     |error| ≤ γ7 (|b0 p0| + |b1 p1| + |b2 p2|)
/// ```
#[must_use]
pub fn triangle_hit_point(triangle: &Triangle, b: [f64; 3]) -> (Vec3, Vec3) {
    let [p0, p1, p2] = triangle.vertices;
    let point = b[0] * p0 + b[1] * p1 + b[2] * p2;
    let abs_sum = (b[0] * p0).abs() + (b[1] * p1).abs() + (b[2] * p2).abs();
    (point, crate::ground::math::gamma(7) * abs_sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_uv_poles_and_seam() {
        let shape = Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        });
        let hit = ShapeHit { t: 1.0, fan: None };
        let at = |n: Vec3| {
            shape.uv(
                &hit,
                &SurfacePoint {
                    point: n,
                    error: Vec3::ZERO,
                    outward_normal: n,
                },
            )
        };
        assert_eq!(at(Vec3::Y).y, 0.0);
        assert_eq!(at(Vec3::NEG_Y).y, 1.0);
        assert_eq!(at(Vec3::X), Vec2::new(0.0, 0.5));
        assert!((at(Vec3::Z).x - 0.25).abs() < 1e-15);
    }

    #[test]
    fn sphere_crossings_are_both_roots() {
        let shape = Shape::Sphere(Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        });
        let mut ts = Vec::new();
        shape.crossings(
            &Ray::new(Vec3::ZERO, Vec3::Z),
            100.0,
            KernelChoice::Robust,
            |t| ts.push(t),
        );
        assert_eq!(ts, vec![4.0, 6.0]);
        ts.clear();
        shape.crossings(
            &Ray::new(Vec3::ZERO, Vec3::Z),
            5.0,
            KernelChoice::Robust,
            |t| ts.push(t),
        );
        assert_eq!(ts, vec![4.0]);
    }

    #[test]
    fn bounds_hold_the_shape() {
        let sphere = Shape::Sphere(Sphere {
            center: Vec3::new(1.0, 2.0, 3.0),
            radius: 0.1,
        });
        let b = sphere.bounds();
        assert!(b.min.x <= 0.9 && b.min.x > 0.9 - 1e-15 && b.max.z >= 3.1);
        let triangle = Shape::Polygon(
            Polygon::new(
                vec![
                    Vec3::ZERO,
                    Vec3::new(2.0, 0.0, -1.0),
                    Vec3::new(0.0, 3.0, 0.0),
                ],
                None,
            )
            .unwrap(),
        );
        let b = triangle.bounds();
        assert_eq!(
            (b.min, b.max),
            (Vec3::new(0.0, 0.0, -1.0), Vec3::new(2.0, 3.0, 0.0))
        );
    }
}
