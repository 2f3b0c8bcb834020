//! Stage 2b: ray-polygon intersection (slides 17-20).
//!
//! The lecture intersects the ray with the polygon's plane, `t = ((p0 − e)·np)/(d·np)` with
//! the un-normalised plane normal `np = (p1 − p0) × (p2 − p0)`, then keeps the point if it
//! lies on the inner side of every edge, `(pt − pi)·qi ≥ 0` with `qi = np × (pi+1 − pi)`.
//! That is [`intersect_polygon_naive`]. Shading uses the unit normal `n = np / |np|`. Two neighbouring polygons
//! evaluate their shared edge with different planes and rounding, so a ray aimed at the edge
//! can slip between them. [`intersect_polygon`] splits the convex polygon into the fan of
//! triangles `(p0, pi, pi+1)` and tests each with the watertight algorithm of Woop, Benthin
//! and Wald (JCGT 2013), which evaluates a shared edge identically from both sides: no cracks,
//! and no epsilon anywhere (a polygon of any size is hit).
//!
//! Each kernel is written once, generic over the precision ([`Float`]); the `f64`
//! functions here are the tracer's, and [`super::precision`] has their `f32` twins.

use super::float::{Float, Vector3};
use crate::ground::math::{gamma, max_axis, Vec2, Vec3};
use crate::ground::ray::Ray;

mod error;
pub mod simple;
pub use error::PolygonError;

/// A planar polygon, convex unless it was made with [`Polygon::with_concave`]. Its front is
/// the side from which the vertices run counter-clockwise; `normal` points out of the front.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    /// The vertices `p0, p1, …, pN−1`, counter-clockwise seen from the front.
    pub vertices: Vec<Vec3>,
    /// Optional texture coordinates, one per vertex.
    pub uvs: Option<Vec<Vec2>>,
    /// Unit outward normal `n`, the direction of `np = (p1 − p0) × (p2 − p0)`.
    pub normal: Vec3,
    /// Unit vector along the first edge: the `u` axis of planar texture coordinates.
    pub u_axis: Vec3,
    /// `normal × u_axis`: the `v` axis of planar texture coordinates.
    pub v_axis: Vec3,
    /// True when every turn of the outline is counter-clockwise: the lecture's edge test
    /// applies. A concave polygon is tested by the crossings test ([`super::crossings`]).
    pub convex: bool,
}

/// Relative tolerance of the planarity and collinearity checks, as a fraction of the
/// polygon's size.
pub const PLANARITY_TOLERANCE: f64 = 1e-6;

impl Polygon {
    /// Checks and prepares a convex polygon.
    ///
    /// The normal is Newell's (the sum of the cross products of consecutive vertices
    /// about their centroid), made unit: for a planar convex polygon it has the direction
    /// of the lecture's `np = (p1 − p0) × (p2 − p0)`, and it stays accurate when the first
    /// three vertices are nearly collinear.
    ///
    /// ```text
    /// n = np / |np|
    /// ```
    ///
    /// # Errors
    /// A [`PolygonError`] when there are fewer than 3 vertices, one repeats its
    /// predecessor, they have no area, lie off one plane by more than
    /// [`PLANARITY_TOLERANCE`] of the polygon's size, or do not turn counter-clockwise
    /// at every vertex.
    pub fn new(vertices: Vec<Vec3>, uvs: Option<Vec<Vec2>>) -> Result<Self, PolygonError> {
        Self::build(vertices, uvs, false)
    }

    /// Checks and prepares a polygon that may be concave (NFF's `p`, a scene's
    /// `"concave": true`): as [`Polygon::new`], but a clockwise turn makes it concave
    /// instead of an error, and then no two of its edges may cross. A polygon that turns
    /// out convex is the same as one from [`Polygon::new`].
    ///
    /// # Errors
    /// As [`Polygon::new`], except [`PolygonError::NotConvex`]; and
    /// [`PolygonError::EdgesCross`] for a concave outline that crosses itself,
    /// [`PolygonError::UvOnConcave`] for `uv` on a concave one.
    pub fn with_concave(vertices: Vec<Vec3>, uvs: Option<Vec<Vec2>>) -> Result<Self, PolygonError> {
        Self::build(vertices, uvs, true)
    }

    fn build(
        vertices: Vec<Vec3>,
        uvs: Option<Vec<Vec2>>,
        allow_concave: bool,
    ) -> Result<Self, PolygonError> {
        check_counts(&vertices, uvs.as_deref())?;
        check_repeats(&vertices)?;
        let (centroid, extent, normal) = newell_normal(&vertices)?;
        check_planar(&vertices, centroid, extent, normal)?;
        let convex = convexity(&vertices, normal, allow_concave)?;
        if !convex {
            if uvs.is_some() {
                return Err(PolygonError::UvOnConcave);
            }
            if let Some((first, second)) = crossing_edges(&vertices, normal) {
                return Err(PolygonError::EdgesCross { first, second });
            }
        }
        let u_axis = (vertices[1] - vertices[0]).normalize();
        let v_axis = normal.cross(u_axis);
        Ok(Self {
            vertices,
            uvs,
            normal,
            u_axis,
            v_axis,
            convex,
        })
    }

    /// The lecture's plane normal (slide 18), not normalised.
    ///
    /// ```text
    /// np = (p1 − p0) × (p2 − p0)
    /// ```
    #[must_use]
    pub fn lecture_normal(&self) -> Vec3 {
        (self.vertices[1] - self.vertices[0]).cross(self.vertices[2] - self.vertices[0])
    }

    /// The fan triangle `(p0, pk+1, pk+2)`.
    #[must_use]
    pub fn fan_triangle(&self, k: usize) -> [Vec3; 3] {
        [self.vertices[0], self.vertices[k + 1], self.vertices[k + 2]]
    }

    /// Number of fan triangles, `N − 2`.
    #[must_use]
    pub fn fan_len(&self) -> usize {
        self.vertices.len() - 2
    }
}

/// Checks that there are at least 3 vertices, and as many `uv` entries as vertices.
fn check_counts(vertices: &[Vec3], uvs: Option<&[Vec2]>) -> Result<(), PolygonError> {
    let n = vertices.len();
    if n < 3 {
        return Err(PolygonError::TooFewVertices(n));
    }
    if let Some(uvs) = uvs {
        if uvs.len() != n {
            return Err(PolygonError::UvCount {
                vertices: n,
                uvs: uvs.len(),
            });
        }
    }
    Ok(())
}

/// Checks that no vertex is the same point as the one before it (the last one's next is
/// the first).
fn check_repeats(vertices: &[Vec3]) -> Result<(), PolygonError> {
    let n = vertices.len();
    for i in 0..n {
        let before = (i + n - 1) % n;
        if vertices[i] == vertices[before] {
            let (index, same_as) = (i.max(before), i.min(before));
            return Err(PolygonError::RepeatedVertex { index, same_as });
        }
    }
    Ok(())
}

/// The centroid `c` of the vertices, their extent (the largest distance from it) and the
/// unit normal of Newell's method; an error when the area is too small for a normal (the
/// vertices on one line, or an outline that crosses itself).
///
/// ```text
/// c = Σ pi / N,   extent = max |pi − c|
/// 2A n = Σ (pi − c) × (pi+1 − c),   n = 2A n / |2A n|
/// ```
fn newell_normal(vertices: &[Vec3]) -> Result<(Vec3, f64, Vec3), PolygonError> {
    let n = vertices.len();
    let centroid = vertices.iter().copied().sum::<Vec3>() / n as f64;
    let extent = vertices
        .iter()
        .map(|v| (*v - centroid).length())
        .fold(0.0, f64::max);
    let twice_area_normal: Vec3 = (0..n)
        .map(|i| (vertices[i] - centroid).cross(vertices[(i + 1) % n] - centroid))
        .sum();
    let twice_area = twice_area_normal.length();
    // Written so that a NaN area is rejected too.
    if twice_area.is_nan() || twice_area <= PLANARITY_TOLERANCE * extent * extent {
        return Err(if is_on_one_line(vertices, extent) {
            PolygonError::Degenerate
        } else {
            PolygonError::SelfIntersecting
        });
    }
    Ok((centroid, extent, twice_area_normal / twice_area))
}

/// Checks that every vertex lies within [`PLANARITY_TOLERANCE`] of the polygon's size of
/// its plane.
///
/// ```text
/// |(pi − p0) · np| / |np| ≤ PLANARITY_TOLERANCE · extent
/// ```
fn check_planar(
    vertices: &[Vec3],
    centroid: Vec3,
    extent: f64,
    normal: Vec3,
) -> Result<(), PolygonError> {
    let limit = PLANARITY_TOLERANCE * extent;
    // Planarity is judged against the lecture's plane, through p0 with normal
    // (p1 − p0) × (p2 − p0), so the vertex named is the first one off it; when the first
    // three vertices are (nearly) on one line, against the plane of best fit.
    let lecture = (vertices[1] - vertices[0]).cross(vertices[2] - vertices[0]);
    let (origin, plane_normal) = if lecture.length() > PLANARITY_TOLERANCE * extent * extent {
        (vertices[0], lecture.normalize())
    } else {
        (centroid, normal)
    };
    let off_plane = vertices
        .iter()
        .map(|v| (*v - origin).dot(plane_normal).abs())
        .enumerate()
        .find(|&(_, distance)| distance > limit);
    if let Some((index, distance)) = off_plane {
        return Err(PolygonError::NotPlanar {
            index,
            distance,
            limit,
        });
    }
    Ok(())
}

/// Whether the outline is convex: it turns left (counter-clockwise about `normal`) at
/// every vertex and winds round once. A concave outline is an error unless
/// `allow_concave`.
///
/// ```text
/// left turn at pi+1:  ((pi+1 − pi) × (pi+2 − pi+1)) · n ≥ −PLANARITY_TOLERANCE |e1| |e2|
/// ```
fn convexity(vertices: &[Vec3], normal: Vec3, allow_concave: bool) -> Result<bool, PolygonError> {
    let n = vertices.len();
    for i in 0..n {
        let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
        let (e1, e2) = (b - a, c - b);
        if e1.cross(e2).dot(normal) < -PLANARITY_TOLERANCE * e1.length() * e2.length() {
            if !allow_concave {
                return Err(PolygonError::NotConvex((i + 1) % n));
            }
            return Ok(false);
        }
    }
    // Left turns everywhere still allow a star, whose outline winds round twice.
    if winds_more_than_once(vertices, normal) {
        if !allow_concave {
            return Err(PolygonError::SelfIntersecting);
        }
        return Ok(false);
    }
    Ok(true)
}

/// True when the outline's turns add up to more than one full turn around `normal` (a
/// five-pointed star turns twice, each of its corners to the left).
fn winds_more_than_once(vertices: &[Vec3], normal: Vec3) -> bool {
    let n = vertices.len();
    let turning: f64 = (0..n)
        .map(|i| {
            let e1 = vertices[(i + 1) % n] - vertices[i];
            let e2 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
            e1.cross(e2).dot(normal).atan2(e1.dot(e2))
        })
        .sum();
    turning > 1.5 * std::f64::consts::TAU
}

/// The first pair of edges of the outline found to cross each other (each one's ends
/// strictly on both sides of the other's line, by exact orientations), in the coordinate
/// plane where the polygon projects largest; `None` for a simple outline. Edge `i` runs from
/// vertex `i` to the next. A sweep over the edges ([`simple::first_crossing`]), `O(n log n)`.
fn crossing_edges(vertices: &[Vec3], normal: Vec3) -> Option<(usize, usize)> {
    let (i, j) = dominant_plane(normal);
    let p: Vec<Vec2> = vertices.iter().map(|v| Vec2::new(v[i], v[j])).collect();
    simple::first_crossing(&p)
}

/// True when every vertex lies within the tolerance of the line through the first vertex
/// and the vertex farthest from it: a polygon without area because it is a segment.
fn is_on_one_line(vertices: &[Vec3], extent: f64) -> bool {
    let first = vertices[0];
    let far = vertices
        .iter()
        .copied()
        .max_by(|a, b| (*a - first).length().total_cmp(&(*b - first).length()))
        .unwrap_or(first);
    let Some(direction) = (far - first).try_normalize() else {
        return true;
    };
    vertices
        .iter()
        .all(|v| (*v - first).cross(direction).length() <= PLANARITY_TOLERANCE * extent)
}

/// Where a ray hits a triangle: the distance and the barycentric coordinates of the point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Barycentric weights of the three vertices: `p = b0 p0 + b1 p1 + b2 p2`.
    pub barycentric: [f64; 3],
}

/// Watertight ray-triangle intersection (Woop, Benthin and Wald 2013; pbrt-v4 `Triangle`).
///
/// ```text
/// 1. translate the vertices by −e and permute axes so that d's largest component is z
/// 2. shear so that the ray becomes the +z axis:  x' = x − (dx/dz) z,  y' = y − (dy/dz) z
/// 3. 2D edge functions  e0 = x1 y2 − y1 x2,  e1 = x2 y0 − y2 x0,  e2 = x0 y1 − y0 x1
///    the ray passes inside when all three have the same sign (0 counts as inside)
/// 4. t = (e0 z0 + e1 z1 + e2 z2) / (e0 + e1 + e2)
/// ```
/// A shared edge is computed from the same two vertices in both triangles, so its edge
/// function has exactly opposite signs: a ray on the edge hits one of them (or both).
/// Both windings are accepted. `None` for a miss, a degenerate triangle, or a `t` that
/// cannot be told from zero given the rounding error of the computation (pbrt's δt bound).
#[must_use]
pub fn intersect_triangle(ray: &Ray, triangle: [Vec3; 3], t_max: f64) -> Option<TriangleHit> {
    let (t, barycentric) = intersect_triangle_in::<f64>(ray, triangle, t_max)?;
    debug_assert!(t.is_finite());
    Some(TriangleHit { t, barycentric })
}

/// [`intersect_triangle`] in any precision: `t` and the barycentric weights, widened to `f64`.
pub(crate) fn intersect_triangle_in<F: Float>(
    ray: &Ray,
    triangle: [Vec3; 3],
    t_max: f64,
) -> Option<(f64, [f64; 3])> {
    let frame = RayFrame::<F>::new(ray);
    let [a, b, c] = triangle;
    let (p0, p1, p2) = (frame.transform(a), frame.transform(b), frame.transform(c));
    let (t, barycentric) = triangle_in_frame::<F>(p0, p1, p2, t_max)?;
    Some((t.to_f64(), F::widen_array(barycentric)))
}

/// Steps 1 and 2 of the watertight test for one ray: the permutation that makes the ray's
/// largest direction component `z`, and the shear that turns the ray into the `+z` axis.
/// Computed once per ray and polygon; every vertex goes through the same arithmetic, so a
/// vertex shared by two polygons lands on exactly the same point in both.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayFrame<F: Float> {
    origin: F::V3,
    axes: (usize, usize, usize),
    shear: F::V3,
}

impl<F: Float> RayFrame<F> {
    pub(crate) fn new(ray: &Ray) -> Self {
        let direction = F::vec3(ray.direction);
        // Widening to f64 is exact, so every precision picks its axis by the same rule.
        let kz = max_axis(F::widen(direction));
        let kx = (kz + 1) % 3;
        let ky = (kx + 1) % 3;
        let d = direction.permute(kx, ky, kz);
        Self {
            origin: F::vec3(ray.origin),
            axes: (kx, ky, kz),
            shear: F::V3::new(-d.x() / d.z(), -d.y() / d.z(), F::ONE / d.z()),
        }
    }

    /// `p` translated by `−e`, permuted and sheared (with `z` scaled by `1/dz`).
    #[inline]
    pub(crate) fn transform(&self, p: Vec3) -> F::V3 {
        let (kx, ky, kz) = self.axes;
        let q = (F::vec3(p) - self.origin).permute(kx, ky, kz);
        F::V3::new(
            q.x() + self.shear.x() * q.z(),
            q.y() + self.shear.y() * q.z(),
            q.z() * self.shear.z(),
        )
    }

    /// The frame's parts, each coordinate's axes as indices into `[x, y, z]`:
    /// `((kx, ky, kz), [e_kx, e_ky, e_kz], (sx, sy))`, so that
    /// [`RayFrame::transform`]'s `x` is `(p[kx] − e_kx) + sx (p[kz] − e_kz)` and its `y`
    /// is `(p[ky] − e_ky) + sy (p[kz] − e_kz)`.
    pub(crate) fn parts(&self) -> ((usize, usize, usize), [F; 3], (F, F)) {
        let (kx, ky, kz) = self.axes;
        (
            self.axes,
            [self.origin[kx], self.origin[ky], self.origin[kz]],
            (self.shear.x(), self.shear.y()),
        )
    }
}

/// Steps 3 and 4 of the watertight test, on vertices already in the ray's frame.
fn triangle_in_frame<F: Float>(p0: F::V3, p1: F::V3, p2: F::V3, t_max: f64) -> Option<(F, [F; 3])> {
    let zero = F::ZERO;
    // Step 3: edge functions; plain products, so that opposite edges are exact negatives.
    let e0 = p1.x() * p2.y() - p1.y() * p2.x();
    let e1 = p2.x() * p0.y() - p2.y() * p0.x();
    let e2 = p0.x() * p1.y() - p0.y() * p1.x();
    if (e0 < zero || e1 < zero || e2 < zero) && (e0 > zero || e1 > zero || e2 > zero) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == zero {
        return None;
    }

    // Step 4: the scaled distance, compared before dividing (in f64, exact widening, as
    // t_max may be infinite or beyond f32's range).
    let t_scaled = e0 * p0.z() + e1 * p1.z() + e2 * p2.z();
    let (t_scaled64, det64) = (t_scaled.to_f64(), det.to_f64());
    if det < zero && (t_scaled >= zero || t_scaled64 < t_max * det64) {
        return None;
    }
    if det > zero && (t_scaled <= zero || t_scaled64 > t_max * det64) {
        return None;
    }
    let inv_det = F::ONE / det;
    let t = t_scaled * inv_det;

    // A conservative bound on t's rounding error: a t below it may really be ≤ 0.
    let largest = |a: F, b: F, c: F| F::V3::new(a, b, c).abs().max_element();
    let max_z = largest(p0.z(), p1.z(), p2.z());
    let max_x = largest(p0.x(), p1.x(), p2.x());
    let max_y = largest(p0.y(), p1.y(), p2.y());
    let delta_z = F::gamma(3) * max_z;
    let delta_x = F::gamma(5) * (max_x + max_z);
    let delta_y = F::gamma(5) * (max_y + max_z);
    let delta_e =
        F::from_f64(2.0) * (F::gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
    let max_e = largest(e0, e1, e2);
    let delta_t = F::from_f64(3.0)
        * (F::gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e)
        * inv_det.abs();
    if t.is_nan() || t <= delta_t {
        return None;
    }
    Some((t, [e0 * inv_det, e1 * inv_det, e2 * inv_det]))
}

/// Where a ray hits a polygon: the distance, which fan triangle, and the barycentric
/// coordinates within it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolygonHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Index `k` of the fan triangle `(p0, pk+1, pk+2)` that was hit.
    pub fan: usize,
    /// Barycentric weights within that triangle.
    pub barycentric: [f64; 3],
}

/// The ray's closest hit with a convex polygon, robust form: the watertight test on each
/// fan triangle (see [`intersect_triangle`]).
#[must_use]
pub fn intersect_polygon(ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<PolygonHit> {
    let hit = intersect_polygon_in::<f64>(ray, polygon, t_max);
    debug_assert!(hit.is_none_or(|h| h.t.is_finite()));
    hit
}

/// [`intersect_polygon`] in any precision; the hit is widened to `f64`.
pub(crate) fn intersect_polygon_in<F: Float>(
    ray: &Ray,
    polygon: &Polygon,
    t_max: f64,
) -> Option<PolygonHit> {
    // Each vertex is moved into the ray's frame once, however many fan triangles share it.
    const ON_STACK: usize = 8;
    let frame = RayFrame::<F>::new(ray);
    let mut stack = [F::V3::new(F::ZERO, F::ZERO, F::ZERO); ON_STACK];
    let heap: Vec<F::V3>;
    let moved: &[F::V3] = if polygon.vertices.len() <= ON_STACK {
        for (m, v) in stack.iter_mut().zip(&polygon.vertices) {
            *m = frame.transform(*v);
        }
        &stack[..polygon.vertices.len()]
    } else {
        heap = polygon
            .vertices
            .iter()
            .map(|v| frame.transform(*v))
            .collect();
        &heap
    };
    let mut best: Option<PolygonHit> = None;
    for fan in 0..polygon.fan_len() {
        let limit = best.map_or(t_max, |b| b.t);
        if let Some((t, barycentric)) =
            triangle_in_frame::<F>(moved[0], moved[fan + 1], moved[fan + 2], limit)
        {
            best = Some(PolygonHit {
                t: t.to_f64(),
                fan,
                barycentric: F::widen_array(barycentric),
            });
        }
    }
    best
}

/// The smallest `|d · np|` that the naive polygon test accepts: a fixed epsilon, as
/// textbook code has it (it rejects every polygon whose area is below about 1e-6).
pub const NAIVE_PARALLEL_EPSILON: f64 = 1e-6;

/// The lecture's ray-polygon test as printed (slides 18-20), the naive variant.
///
/// ```text
/// np = (p1 − p0) × (p2 − p0)
/// d · np                                  no hit if 0 (here: |d · np| < 1e-6)
/// t = ((p0 − e) · np) / (d · np)
/// pt = e + t d
/// qi = np × (pi+1 − pi)
/// (pt − pi) · qi ≥ 0                      for every edge i: inside
/// ```
#[must_use]
pub fn intersect_polygon_naive(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    intersect_polygon_naive_in::<f64>(ray, polygon, t_min, t_max)
}

/// [`intersect_polygon_naive`] in any precision; `|d · n|` and `t` are compared in `f64`.
pub(crate) fn intersect_polygon_naive_in<F: Float>(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let vertex = |i: usize| F::vec3(polygon.vertices[i]);
    let (origin, d) = (F::vec3(ray.origin), F::vec3(ray.direction));
    let n = (vertex(1) - vertex(0)).cross(vertex(2) - vertex(0));
    let d_dot_n = d.dot(n);
    if d_dot_n.abs().to_f64() < NAIVE_PARALLEL_EPSILON {
        return None;
    }
    let t = (vertex(0) - origin).dot(n) / d_dot_n;
    let t64 = t.to_f64();
    if !(t64 > t_min && t64 < t_max) {
        return None;
    }
    let pt = origin + d * t;
    let count = polygon.vertices.len();
    let inside = (0..count).all(|i| {
        let (pi, pj) = (vertex(i), vertex((i + 1) % count));
        (pt - pi).dot(n.cross(pj - pi)) >= F::ZERO
    });
    inside.then_some(t64)
}

/// The fan triangle containing `p` (a point in the polygon's plane) and its barycentric
/// coordinates there; used to interpolate per-vertex `uv` when the hit came from the naive
/// test, which does not produce them.
#[must_use]
pub fn fan_barycentric(polygon: &Polygon, p: Vec3) -> (usize, [f64; 3]) {
    let mut last = (0, [1.0, 0.0, 0.0]);
    for fan in 0..polygon.fan_len() {
        let [a, b, c] = polygon.fan_triangle(fan);
        let normal = (b - a).cross(c - a);
        let denominator = normal.dot(normal);
        let ba = normal.dot((b - p).cross(c - p)) / denominator;
        let bb = normal.dot((c - p).cross(a - p)) / denominator;
        let weights = [ba, bb, 1.0 - ba - bb];
        last = (fan, weights);
        if weights.iter().all(|&w| w >= -1e-9) {
            break;
        }
    }
    last
}

/// The point with barycentric weights `b` in fan triangle `fan`, and its rounding-error bound.
///
/// ```text
/// p = b0 p0 + b1 p1 + b2 p2,     |error| ≤ γ7 (|b0 p0| + |b1 p1| + |b2 p2|)   (pbrt-v4 §6.8.4)
/// ```
#[must_use]
pub fn polygon_hit_point(polygon: &Polygon, fan: usize, b: [f64; 3]) -> (Vec3, Vec3) {
    let [p0, p1, p2] = polygon.fan_triangle(fan);
    let point = b[0] * p0 + b[1] * p1 + b[2] * p2;
    let abs_sum = (b[0] * p0).abs() + (b[1] * p1).abs() + (b[2] * p2).abs();
    (point, gamma(7) * abs_sum)
}

/// The two axes of the coordinate plane onto which a polygon with normal `n` projects
/// largest: the axis where `n` is largest is dropped, and the other two are kept in the
/// order that keeps the outline counter-clockwise when `n` points along the dropped axis.
#[must_use]
pub fn dominant_plane(n: Vec3) -> (usize, usize) {
    let drop = max_axis(n);
    let (i, j) = ((drop + 1) % 3, (drop + 2) % 3);
    if n[drop] >= 0.0 {
        (i, j)
    } else {
        (j, i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(size: f64) -> Polygon {
        // In the plane z = 0, counter-clockwise seen from +z.
        let s = size;
        Polygon::new(
            vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(s, 0.0, 0.0),
                Vec3::new(s, s, 0.0),
                Vec3::new(0.0, s, 0.0),
            ],
            None,
        )
        .unwrap()
    }

    #[test]
    fn normal_follows_the_counter_clockwise_rule() {
        assert_eq!(square(1.0).normal, Vec3::Z);
        // The lecture's np = (p1 − p0) × (p2 − p0) = (1,0,0) × (1,1,0) = (0,0,1).
        assert_eq!(square(1.0).lecture_normal(), Vec3::Z);
    }

    #[test]
    fn both_tests_hit_the_inside_by_hand() {
        // e = (0.25, 0.5, 2), d = −z: t = ((p0 − e)·n)/(d·n) = (−2)/(−1) = 2.
        let ray = Ray::new(Vec3::new(0.25, 0.5, 2.0), Vec3::NEG_Z);
        let robust = intersect_polygon(&ray, &square(1.0), f64::INFINITY).unwrap();
        assert_eq!(robust.t, 2.0);
        assert_eq!(
            intersect_polygon_naive(&ray, &square(1.0), 0.0, f64::INFINITY),
            Some(2.0)
        );
        let (p, _) = polygon_hit_point(&square(1.0), robust.fan, robust.barycentric);
        assert!((p - Vec3::new(0.25, 0.5, 0.0)).length() < 1e-15);
    }

    #[test]
    fn outside_parallel_and_behind_miss() {
        let poly = square(1.0);
        let outside = Ray::new(Vec3::new(1.5, 0.5, 2.0), Vec3::NEG_Z);
        assert!(intersect_polygon(&outside, &poly, f64::INFINITY).is_none());
        let parallel = Ray::new(Vec3::new(0.5, 0.5, 0.0), Vec3::X);
        assert!(intersect_polygon(&parallel, &poly, f64::INFINITY).is_none());
        let behind = Ray::new(Vec3::new(0.5, 0.5, 2.0), Vec3::Z);
        assert!(intersect_polygon(&behind, &poly, f64::INFINITY).is_none());
    }

    #[test]
    fn a_tiny_polygon_is_hit_by_the_robust_test_only() {
        let poly = square(1e-5);
        let ray = Ray::new(Vec3::new(0.5e-5, 0.5e-5, 1.0), Vec3::NEG_Z);
        assert!(intersect_polygon(&ray, &poly, f64::INFINITY).is_some());
        assert!(intersect_polygon_naive(&ray, &poly, 0.0, f64::INFINITY).is_none());
    }

    #[test]
    fn a_ray_through_the_shared_diagonal_hits() {
        // The diagonal p0-p2 is shared by both fan triangles.
        let ray = Ray::new(Vec3::new(0.3, 0.3, 1.0), Vec3::NEG_Z);
        assert!(intersect_polygon(&ray, &square(1.0), f64::INFINITY).is_some());
    }

    #[test]
    fn bad_polygons_are_rejected() {
        let v = |x: f64, y: f64, z: f64| Vec3::new(x, y, z);
        assert_eq!(
            Polygon::new(vec![v(0., 0., 0.), v(1., 0., 0.)], None),
            Err(PolygonError::TooFewVertices(2))
        );
        assert_eq!(
            Polygon::new(vec![v(0., 0., 0.), v(1., 0., 0.), v(2., 0., 0.)], None),
            Err(PolygonError::Degenerate)
        );
        assert_eq!(
            Polygon::new(vec![v(0., 0., 0.), v(0., 0., 0.), v(1., 1., 0.)], None),
            Err(PolygonError::RepeatedVertex {
                index: 1,
                same_as: 0
            })
        );
        let bow_tie = vec![v(0., 0., 0.), v(1., 1., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        assert_eq!(
            Polygon::new(bow_tie, None),
            Err(PolygonError::SelfIntersecting)
        );
        let dart = vec![v(0., 0., 0.), v(2., 0., 0.), v(1., 0.5, 0.), v(1., 2., 0.)];
        assert_eq!(
            Polygon::new(dart.clone(), None),
            Err(PolygonError::NotConvex(2))
        );
        assert!(!Polygon::with_concave(dart, None).unwrap().convex);
        // A pentagram crosses itself although its area does not cancel, and it turns left
        // at every corner.
        let star: Vec<Vec3> = (0..5)
            .map(|k| {
                let a = f64::from(k * 2) * std::f64::consts::TAU / 5.0;
                v(a.cos(), a.sin(), 0.0)
            })
            .collect();
        assert_eq!(
            Polygon::new(star.clone(), None),
            Err(PolygonError::SelfIntersecting)
        );
        assert!(matches!(
            Polygon::with_concave(star, None),
            Err(PolygonError::EdgesCross { .. })
        ));
        let bent = vec![v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.1), v(0., 1., 0.)];
        assert!(matches!(
            Polygon::new(bent, None),
            Err(PolygonError::NotPlanar { .. })
        ));
    }

    #[test]
    fn fan_barycentric_reconstructs_the_point() {
        let poly = square(2.0);
        let p = Vec3::new(0.5, 1.5, 0.0);
        let (fan, b) = fan_barycentric(&poly, p);
        let (q, _) = polygon_hit_point(&poly, fan, b);
        assert!((p - q).length() < 1e-12);
        assert!(b.iter().all(|&w| w >= 0.0));
    }

    #[test]
    fn dominant_plane_keeps_the_winding() {
        assert_eq!(dominant_plane(Vec3::Z), (0, 1));
        assert_eq!(dominant_plane(Vec3::NEG_Z), (1, 0));
        assert_eq!(dominant_plane(Vec3::X), (1, 2));
    }
}
