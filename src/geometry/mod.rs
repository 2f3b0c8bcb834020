//! Stage 2: intersection. One file per primitive (sphere, convex polygon, concave polygon
//! by the crossings test, cylinder, cone, triangle with vertex normals); this module picks
//! the test for each shape.
//!
//! Finding the hit is split in two, as pbrt does: the per-primitive test returns only
//! `t` and what is needed to rebuild the point ([`ShapeHit`]); the full [`SurfacePoint`]
//! (point, error bound, normal) is computed once, for the closest hit only.

pub mod aabb;
pub mod axial;
pub mod bounds;
pub mod cone;
pub mod crossings;
pub mod cylinder;
pub mod float;
pub mod polygon;
pub mod precision;
pub mod sphere;
pub mod triangle;

use crate::geometry::aabb::Aabb;
#[cfg(doc)]
use crate::ground::math::offset_ray_origin;
use crate::ground::math::{Vec2, Vec3};
use crate::ground::ray::Ray;

pub use cone::Cone;
pub use cylinder::{AxialError, Cylinder};
pub use polygon::{
    intersect_polygon, intersect_polygon_naive, intersect_triangle, Polygon, PolygonError,
};
pub use sphere::{intersect_sphere, intersect_sphere_naive, Sphere, SphereQuadratic};
pub use triangle::{Triangle, TriangleError};

/// The fixed epsilon of the naive kernels: hits closer than this are ignored.
pub const NAIVE_T_MIN: f64 = 1e-4;

/// A primitive's geometry.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere.
    Sphere(Sphere),
    /// A planar polygon: convex (the lecture's edge test) or concave (the crossings test).
    Polygon(Polygon),
    /// A cylinder: an open tube, or capped, a solid.
    Cylinder(Cylinder),
    /// A truncated cone: open, or capped, a solid.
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

impl Shape {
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

    /// The point of a hit that an intersection test returned, and a bound on its
    /// rounding error (componentwise).
    ///
    /// ```text
    /// p = e + t d                         (slide 16: the root plugged into the ray equation)
    /// ```
    /// Where the test says more than `t`, the point is rebuilt from it, so that its error
    /// depends on the shape's size, not on how far the ray came: on a sphere, moved back
    /// onto the surface ([`sphere::sphere_hit_point`]); on a polygon or triangle, from the
    /// barycentric weights of the fan triangle it is in; on a cylinder or cone, from the
    /// point of the ray nearest the axis.
    #[must_use]
    pub fn hit_point(&self, ray: &Ray, hit: &ShapeHit) -> (Vec3, Vec3) {
        match self {
            Self::Sphere(s) => sphere::sphere_hit_point(ray, s, hit.t),
            Self::Polygon(p) => match hit.fan {
                Some((fan, b)) => polygon::polygon_hit_point(p, fan, b),
                None if !p.convex => crossings::plane_hit_point(ray, p, hit.t),
                None => (ray.at(hit.t), Vec3::ZERO),
            },
            Self::Cylinder(c) => cylinder::cylinder_hit_point(ray, c, hit.t),
            Self::Cone(c) => cone::cone_hit_point(ray, c, hit.t),
            Self::Triangle(triangle) => match hit.fan {
                Some((_, b)) => triangle_hit_point(triangle, b),
                None => (ray.at(hit.t), Vec3::ZERO),
            },
        }
    }

    /// The unit geometric normal at a point `p` of the shape, out of its front.
    ///
    /// ```text
    /// sphere:  n = (p − c) / R            polygon, triangle:  the plane's n
    /// cylinder, cone:  the part of p − base across the axis, tilted by the cone's slope
    /// ```
    #[must_use]
    pub fn outward_normal(&self, p: Vec3) -> Vec3 {
        match self {
            Self::Sphere(s) => sphere::sphere_normal(s, p),
            Self::Polygon(polygon) => polygon.normal,
            Self::Cylinder(c) => cylinder::cylinder_normal(c, p),
            Self::Cone(c) => cone::cone_normal(c, p),
            Self::Triangle(triangle) => triangle.normal,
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

    /// True for an open cylinder or cone: a sheet without an inside, which a ray enters and
    /// leaves at the same point ([`axial`]). A sphere, a capped cylinder or cone, and the
    /// polygons and triangles that closed solids are made of, have an inside behind their
    /// outward normal.
    #[must_use]
    pub fn is_sheet(&self) -> bool {
        match self {
            Self::Cylinder(c) => !c.capped,
            Self::Cone(c) => !c.capped,
            _ => false,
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
