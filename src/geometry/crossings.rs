//! Stage 2b for concave polygons: the crossings test (Haines, "Point in Polygon
//! Strategies", Graphics Gems IV, 1994).
//!
//! The lecture's polygon inside test, the inner side of every edge (slides 18-20), holds
//! only for convex polygons: at a notch of a concave outline (a gear's teeth) a point can be outside
//! an edge and still inside the polygon. The crossings test works for any simple outline:
//! from the point, follow a half-line in the polygon's plane and count the edges it
//! crosses; the point is inside when the count is odd (the Jordan curve theorem). Convex
//! polygons keep the lecture's test ([`super::polygon`]); a polygon goes here only when
//! one of its turns is clockwise.
//!
//! [`intersect_concave_polygon_naive`] is the test as Haines prints it: the plane hit as
//! the lecture computes it, the polygon and the point projected onto the coordinate plane
//! where the polygon is largest, and the half-line along `+u` there. The robust
//! [`intersect_concave_polygon`] counts in the ray's own frame (the one of the watertight
//! triangle test): there the ray is the point `(0, 0)`, and an edge shared with a
//! neighbouring polygon is evaluated from the same two numbers on both sides, so a ray
//! aimed at the edge cannot slip between them.

use super::polygon::{dominant_plane, Polygon, RayFrame, NAIVE_PARALLEL_EPSILON};
use crate::ground::math::{gamma, Vec2, Vec3};
use crate::ground::ray::Ray;

/// The number of edges of the closed outline `points` that the half-line from `p` along
/// `+u` crosses (Haines' crossings test, in the plane).
///
/// ```text
/// project p0 … pN−1 and pt onto the coordinate plane where the polygon is largest
/// edge (a, b) is crossed iff (a_v ≥ p_v) ≠ (b_v ≥ p_v)  and  a_u + (p_v − a_v)(b_u − a_u)/(b_v − a_v) > p_u
/// inside iff the number of crossed edges is odd
/// ```
/// (the projection is the caller's: [`dominant_plane`] gives the two axes kept)
/// A vertex exactly at the half-line's height counts as above it, so that the half-line
/// through a vertex crosses its two edges either twice or not at all.
#[must_use]
pub fn crossings(points: &[Vec2], p: Vec2) -> usize {
    let Some(&last) = points.last() else {
        return 0;
    };
    let mut count = 0;
    let mut a = last;
    for &b in points {
        if (a.y >= p.y) != (b.y >= p.y) {
            let u = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if u > p.x {
                count += 1;
            }
        }
        a = b;
    }
    count
}

/// The lecture's plane hit and Haines' crossings test as printed: the naive variant for
/// concave polygons.
///
/// ```text
/// n = (p1 − p0) × (p2 − p0),   t = ((p0 − e) · n) / (d · n),   pt = e + t d
/// project p0 … pN−1 and pt onto the plane of the two axes where n is smallest
/// inside iff the half-line from pt crosses an odd number of edges
/// ```
#[must_use]
pub fn intersect_concave_polygon_naive(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let n = polygon.lecture_normal();
    let d_dot_n = ray.direction.dot(n);
    if d_dot_n.abs() < NAIVE_PARALLEL_EPSILON {
        return None;
    }
    let t = (polygon.vertices[0] - ray.origin).dot(n) / d_dot_n;
    if !(t > t_min && t < t_max) {
        return None;
    }
    let pt = ray.at(t);
    let (i, j) = dominant_plane(n);
    let points: Vec<Vec2> = polygon
        .vertices
        .iter()
        .map(|v| Vec2::new(v[i], v[j]))
        .collect();
    (crossings(&points, Vec2::new(pt[i], pt[j])) % 2 == 1).then_some(t)
}

/// The ray's hit with a concave polygon, robust form: the plane's `t` with a bound on its
/// rounding error, then the crossings test in the ray's frame.
///
/// ```text
/// t = ((p0 − e) · n) / (d · n),   rejected unless t > γ7 (|p0 − e| · |n|) / |d · n|
/// each vertex moved into the ray's frame (the ray becomes the point (0, 0))
/// edge (a, b) is crossed iff (a_y ≥ 0) ≠ (b_y ≥ 0)  and  e_ab = a_x b_y − a_y b_x ≠ 0 has the sign of b_y − a_y
/// inside iff the number of crossed edges is odd
/// ```
/// `e_ab / (b_y − a_y)` is where the edge crosses the `x` axis; its sign decides, so no
/// division is needed. A neighbour sharing the edge computes `e_ba = −e_ab` and
/// `a_y − b_y` exactly, and reaches the same decision: a point exactly on a shared edge
/// belongs to exactly one of the two polygons.
#[must_use]
pub fn intersect_concave_polygon(ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<f64> {
    let n = polygon.normal;
    let d_dot_n = ray.direction.dot(n);
    if d_dot_n == 0.0 {
        return None;
    }
    let to_plane = polygon.vertices[0] - ray.origin;
    let t = to_plane.dot(n) / d_dot_n;
    let delta_t = gamma(7) * to_plane.abs().dot(n.abs()) / d_dot_n.abs();
    if !(t > delta_t && t < t_max) {
        return None;
    }
    // Every vertex's `y` in the ray's frame decides whether its edges can cross the `x`
    // axis; the two `x` are computed only for the edges that do. Each is the coordinate
    // of `RayFrame::transform`, by the same operations.
    let ((kx, ky, kz), [ex, ey, ez], (sx, sy)) = RayFrame::<f64>::new(ray).parts();
    let y = |p: &[f64; 3]| (p[ky] - ey) + sy * (p[kz] - ez);
    let x = |p: &[f64; 3]| (p[kx] - ex) + sx * (p[kz] - ez);
    let mut a = polygon.vertices[polygon.vertices.len() - 1].as_ref();
    let mut a_y = y(a);
    let mut inside = false;
    for b in &polygon.vertices {
        let b = b.as_ref();
        let b_y = y(b);
        if (a_y >= 0.0) != (b_y >= 0.0) {
            let e = x(a) * b_y - a_y * x(b);
            if e != 0.0 && (e > 0.0) == (b_y > a_y) {
                inside = !inside;
            }
        }
        (a, a_y) = (b, b_y);
    }
    inside.then_some(t)
}

/// The hit point at `t` moved onto the polygon's plane, and a bound on its rounding error.
///
/// ```text
/// p = e + t d,   p' = p − ((p − p0) · n) n,   |error| ≤ γ8 (|p'| + |p0|)
/// ```
#[must_use]
pub fn plane_hit_point(ray: &Ray, polygon: &Polygon, t: f64) -> (Vec3, Vec3) {
    let p0 = polygon.vertices[0];
    let p = ray.at(t);
    let projected = p - (p - p0).dot(polygon.normal) * polygon.normal;
    (projected, gamma(8) * (projected.abs() + p0.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L: the square [0, 2]² without its top-right quarter, in the plane z = 0.
    fn ell() -> Polygon {
        let v = |x: f64, y: f64| Vec3::new(x, y, 0.0);
        Polygon::with_concave(
            vec![
                v(0.0, 0.0),
                v(2.0, 0.0),
                v(2.0, 1.0),
                v(1.0, 1.0),
                v(1.0, 2.0),
                v(0.0, 2.0),
            ],
            None,
        )
        .unwrap()
    }

    fn down_at(x: f64, y: f64) -> Ray {
        Ray::new(Vec3::new(x, y, 1.0), Vec3::NEG_Z)
    }

    #[test]
    fn the_notch_is_outside_and_the_arms_inside() {
        let l = ell();
        assert!(!l.convex);
        for (x, y, inside) in [
            (0.5, 0.5, true),
            (1.5, 0.5, true),
            (0.5, 1.5, true),
            (1.5, 1.5, false),
            (2.5, 0.5, false),
            (-0.5, 1.5, false),
        ] {
            let ray = down_at(x, y);
            let robust = intersect_concave_polygon(&ray, &l, f64::INFINITY);
            let naive = intersect_concave_polygon_naive(&ray, &l, 0.0, f64::INFINITY);
            assert_eq!(robust.is_some(), inside, "robust at ({x}, {y})");
            assert_eq!(naive.is_some(), inside, "naive at ({x}, {y})");
            if inside {
                assert_eq!(robust, Some(1.0));
            }
        }
    }

    #[test]
    fn the_lecture_edge_test_would_reject_the_inside_of_an_arm() {
        // (1.5, 0.5) is inside the L but on the outer side of the edge (1,1)→(1,2)'s line.
        let l = ell();
        let n = l.lecture_normal();
        let (pi, pj) = (l.vertices[3], l.vertices[4]);
        let pt = Vec3::new(1.5, 0.5, 0.0);
        assert!((pt - pi).dot(n.cross(pj - pi)) < 0.0);
    }

    #[test]
    fn crossings_by_hand() {
        // The unit square; from (0.5, 0.5) the half-line along +u crosses only the right edge.
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        assert_eq!(crossings(&square, Vec2::new(0.5, 0.5)), 1);
        assert_eq!(crossings(&square, Vec2::new(-0.5, 0.5)), 2);
        assert_eq!(crossings(&square, Vec2::new(1.5, 0.5)), 0);
        // At a vertex's height: the vertex counts as above, so (−1, 0) sees 0 or 2, never 1.
        assert_eq!(crossings(&square, Vec2::new(-1.0, 0.0)) % 2, 0);
        assert_eq!(crossings(&square, Vec2::new(-1.0, 1.0)) % 2, 0);
    }

    #[test]
    fn a_point_on_a_shared_edge_belongs_to_exactly_one_polygon() {
        // The L and the square filling its notch share the edges (1,1)-(1,2) and (1,1)-(2,1).
        let v = |x: f64, y: f64| Vec3::new(x, y, 0.0);
        let notch = Polygon::with_concave(
            vec![v(1.0, 1.0), v(2.0, 1.0), v(2.0, 2.0), v(1.0, 2.0)],
            None,
        )
        .unwrap();
        assert!(notch.convex);
        let l = ell();
        for (x, y) in [(1.0, 1.5), (1.5, 1.0), (1.0, 1.0)] {
            let ray = down_at(x, y);
            let in_l = intersect_concave_polygon(&ray, &l, f64::INFINITY).is_some();
            // The square, tested the same way (the crossings test works for convex ones too).
            let in_square = intersect_concave_polygon(&ray, &notch, f64::INFINITY).is_some();
            assert!(in_l ^ in_square, "({x}, {y}): L {in_l}, square {in_square}");
        }
    }

    #[test]
    fn a_vertex_on_the_rays_line_is_counted_once() {
        // Rays through the L's vertices and along its edges' heights, at slight tilts.
        let l = ell();
        for (x, y) in [(0.5, 1.0), (0.5, 2.0), (1.5, 1.0), (0.5, 0.0)] {
            let ray = Ray::new(Vec3::new(x, y, 1.0), Vec3::new(1e-3, 0.0, -1.0).normalize());
            let hit = intersect_concave_polygon(&ray, &l, f64::INFINITY).is_some();
            let naive = intersect_concave_polygon_naive(&ray, &l, 0.0, f64::INFINITY).is_some();
            assert_eq!(hit, naive, "({x}, {y})");
        }
    }

    #[test]
    fn parallel_behind_and_from_the_plane_itself() {
        let l = ell();
        let parallel = Ray::new(Vec3::new(0.5, 0.5, 0.0), Vec3::X);
        assert_eq!(
            intersect_concave_polygon(&parallel, &l, f64::INFINITY),
            None
        );
        let behind = Ray::new(Vec3::new(0.5, 0.5, 1.0), Vec3::Z);
        assert_eq!(intersect_concave_polygon(&behind, &l, f64::INFINITY), None);
        // A ray leaving the hit point, offset off the plane, does not hit the polygon again.
        let ray = Ray::new(
            Vec3::new(0.5e5, 0.5e5, 1e5),
            Vec3::new(-0.1, -0.2, -1.0).normalize(),
        );
        let big =
            Polygon::with_concave(l.vertices.iter().map(|v| *v * 1e5).collect(), None).unwrap();
        let t = intersect_concave_polygon(&ray, &big, f64::INFINITY).unwrap();
        let (p, err) = plane_hit_point(&ray, &big, t);
        let d = Vec3::new(0.2, 0.1, 1.0).normalize();
        let origin = crate::ground::math::offset_ray_origin(p, err, big.normal, d);
        assert_eq!(
            intersect_concave_polygon(&Ray::new(origin, d), &big, f64::INFINITY),
            None
        );
        let back = Vec3::new(0.2, 0.1, -1.0).normalize();
        let origin = crate::ground::math::offset_ray_origin(p, err, big.normal, back);
        assert_eq!(
            intersect_concave_polygon(&Ray::new(origin, back), &big, f64::INFINITY),
            None
        );
    }
}
