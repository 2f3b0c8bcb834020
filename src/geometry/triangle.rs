//! Stage 2e: triangles, with optional vertex normals for smooth shading (NFF's `pp`
//! records and OBJ meshes).
//!
//! A triangle is the lecture's polygon with three vertices (slides 17-20): the plane through
//! them, then the inner side of every edge. [`intersect_triangle_naive`] is that test as
//! printed; the robust test is the watertight one that polygons use
//! ([`super::polygon::intersect_triangle`]), so a mesh has no cracks between its triangles.
//!
//! A flat triangle is shaded with its plane's normal. With a normal at each vertex (a mesh
//! approximating a curved surface), the shading normal is Phong's: the vertex normals
//! interpolated with the hit's barycentric weights ([`smooth_normal`]). The geometric normal
//! stays the one that decides inside from outside and where a secondary ray starts: the
//! interpolated normal describes a surface that is not there.

use std::fmt;

use crate::ground::math::{Vec2, Vec3};
use crate::ground::ray::Ray;

/// A triangle `p0 p1 p2`, counter-clockwise seen from the front.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    /// The vertices `p0, p1, p2`.
    pub vertices: [Vec3; 3],
    /// Unit geometric normal, the direction of `(p1 − p0) × (p2 − p0)`.
    pub normal: Vec3,
    /// Unit normals at the vertices, for smooth shading, if any.
    pub normals: Option<Box<[Vec3; 3]>>,
    /// Texture coordinates at the vertices, if any.
    pub uvs: Option<Box<[Vec2; 3]>>,
}

/// Why three points (and their normals) do not make a triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TriangleError {
    /// The vertices are (nearly) on one line: no area, no normal.
    Degenerate,
    /// The normal given at vertex `index` is zero or not finite.
    BadNormal(usize),
}

impl fmt::Display for TriangleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Degenerate => write!(f, "the vertices are on one line: the triangle has no area"),
            Self::BadNormal(i) => write!(f, "the normal of vertex {i} has no direction"),
        }
    }
}

impl Triangle {
    /// Checks and prepares a triangle. Vertex normals are normalised; when most of them
    /// point behind the counter-clockwise front, the geometric normal is turned round to
    /// their side: the normals say deliberately where the outside is, the order of the
    /// vertices often does not.
    ///
    /// # Errors
    /// [`TriangleError::Degenerate`] for a triangle without area (relative to its size,
    /// [`super::polygon::PLANARITY_TOLERANCE`]), [`TriangleError::BadNormal`] for a zero
    /// vertex normal.
    pub fn new(
        vertices: [Vec3; 3],
        normals: Option<[Vec3; 3]>,
        uvs: Option<[Vec2; 3]>,
    ) -> Result<Self, TriangleError> {
        let [p0, p1, p2] = vertices;
        let cross = (p1 - p0).cross(p2 - p0);
        let size = (p1 - p0)
            .length()
            .max((p2 - p0).length())
            .max((p2 - p1).length());
        let area = cross.length();
        if area.is_nan() || area <= super::polygon::PLANARITY_TOLERANCE * size * size {
            return Err(TriangleError::Degenerate);
        }
        let mut normal = cross / area;
        let normals = match normals {
            Some(given) => {
                let mut unit = [Vec3::ZERO; 3];
                for (i, n) in given.iter().enumerate() {
                    let n = n.try_normalize().ok_or(TriangleError::BadNormal(i))?;
                    unit[i] = n;
                }
                let behind = unit.iter().filter(|n| n.dot(normal) < 0.0).count();
                if behind >= 2 {
                    normal = -normal;
                }
                Some(Box::new(unit))
            }
            None => None,
        };
        Ok(Self {
            vertices,
            normal,
            normals,
            uvs: uvs.map(Box::new),
        })
    }

    /// The lecture's plane normal `n = (p1 − p0) × (p2 − p0)` (not normalised).
    #[must_use]
    pub fn lecture_normal(&self) -> Vec3 {
        let [p0, p1, p2] = self.vertices;
        (p1 - p0).cross(p2 - p0)
    }

    /// The barycentric weights of a point `p` in the triangle's plane.
    #[must_use]
    pub fn barycentric(&self, p: Vec3) -> [f64; 3] {
        let [a, b, c] = self.vertices;
        let n = self.lecture_normal();
        let nn = n.dot(n);
        let b0 = n.dot((b - p).cross(c - p)) / nn;
        let b1 = n.dot((c - p).cross(a - p)) / nn;
        [b0, b1, 1.0 - b0 - b1]
    }
}

/// The lecture's ray-polygon test on a triangle, as printed (slides 18-20): the naive
/// variant.
///
/// ```text
/// n = (p1 − p0) × (p2 − p0),   t = ((p0 − e) · n) / (d · n)
/// pt = e + t d,   inside iff (pt − pi) · (n × (pi+1 − pi)) ≥ 0 for i = 0, 1, 2
/// ```
#[must_use]
pub fn intersect_triangle_naive(
    ray: &Ray,
    triangle: &Triangle,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let n = triangle.lecture_normal();
    let d_dot_n = ray.direction.dot(n);
    if d_dot_n.abs() < super::polygon::NAIVE_PARALLEL_EPSILON {
        return None;
    }
    let p = &triangle.vertices;
    let t = (p[0] - ray.origin).dot(n) / d_dot_n;
    if !(t > t_min && t < t_max) {
        return None;
    }
    let pt = ray.at(t);
    let inside = (0..3).all(|i| {
        let (pi, pj) = (p[i], p[(i + 1) % 3]);
        (pt - pi).dot(n.cross(pj - pi)) >= 0.0
    });
    inside.then_some(t)
}

/// Phong's interpolated normal at the point with barycentric weights `b`.
///
/// ```text
/// ns = normalize(b0 n0 + b1 n1 + b2 n2)
/// ```
/// The geometric normal when the triangle has no vertex normals, or when they cancel out.
#[must_use]
pub fn smooth_normal(triangle: &Triangle, b: [f64; 3]) -> Vec3 {
    match &triangle.normals {
        Some(n) => (b[0] * n[0] + b[1] * n[1] + b[2] * n[2])
            .try_normalize()
            .unwrap_or(triangle.normal),
        None => triangle.normal,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::intersect_triangle;

    fn flat() -> Triangle {
        Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], None, None).unwrap()
    }

    #[test]
    fn both_tests_agree_by_hand() {
        // e = (0.25, 0.25, 1), d = −z: t = 1, the point (0.25, 0.25, 0), weights (0.5, 0.25, 0.25).
        let ray = Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::NEG_Z);
        let tri = flat();
        assert_eq!(
            intersect_triangle_naive(&ray, &tri, 0.0, f64::INFINITY),
            Some(1.0)
        );
        let hit = intersect_triangle(&ray, tri.vertices, f64::INFINITY).unwrap();
        assert_eq!(hit.t, 1.0);
        assert_eq!(hit.barycentric, [0.5, 0.25, 0.25]);
        assert_eq!(
            tri.barycentric(Vec3::new(0.25, 0.25, 0.0)),
            [0.5, 0.25, 0.25]
        );
    }

    #[test]
    fn misses_outside_behind_and_parallel() {
        let tri = flat();
        for ray in [
            Ray::new(Vec3::new(0.75, 0.75, 1.0), Vec3::NEG_Z),
            Ray::new(Vec3::new(0.25, 0.25, 1.0), Vec3::Z),
            Ray::new(Vec3::new(0.25, 0.25, 0.0), Vec3::X),
        ] {
            assert_eq!(
                intersect_triangle_naive(&ray, &tri, 0.0, f64::INFINITY),
                None
            );
            assert!(intersect_triangle(&ray, tri.vertices, f64::INFINITY).is_none());
        }
    }

    #[test]
    fn smooth_normals_interpolate_and_stay_unit() {
        let n0 = Vec3::new(-1.0, 0.0, 1.0);
        let n1 = Vec3::new(1.0, 0.0, 1.0);
        let tri = Triangle::new(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            Some([n0, n1, Vec3::Z]),
            None,
        )
        .unwrap();
        // At a vertex, that vertex's normal; half way along p0-p1 the normalised mean.
        assert!((smooth_normal(&tri, [1.0, 0.0, 0.0]) - n0.normalize()).length() < 1e-15);
        assert!((smooth_normal(&tri, [0.5, 0.5, 0.0]) - Vec3::Z).length() < 1e-15);
        let m = smooth_normal(&tri, [0.2, 0.3, 0.5]);
        assert!((m.length() - 1.0).abs() < 1e-15);
        // The flat triangle's shading normal is its geometric normal.
        assert_eq!(smooth_normal(&flat(), [0.2, 0.3, 0.5]), Vec3::Z);
    }

    #[test]
    fn vertex_normals_decide_the_front() {
        let tri =
            Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], Some([Vec3::NEG_Z; 3]), None).unwrap();
        assert_eq!(tri.normal, Vec3::NEG_Z);
        assert_eq!(tri.normals.as_deref(), Some(&[Vec3::NEG_Z; 3]));
    }

    #[test]
    fn bad_triangles_are_rejected() {
        assert_eq!(
            Triangle::new([Vec3::ZERO, Vec3::X, 2.0 * Vec3::X], None, None),
            Err(TriangleError::Degenerate)
        );
        assert_eq!(
            Triangle::new(
                [Vec3::ZERO, Vec3::X, Vec3::Y],
                Some([Vec3::Z, Vec3::ZERO, Vec3::Z]),
                None
            ),
            Err(TriangleError::BadNormal(1))
        );
    }
}
