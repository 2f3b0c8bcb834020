//! The intersection kernels in single precision (`f32`), for the precision axis of
//! `whitted cost`: what 24 bits of mantissa instead of 53 cost in accuracy, and buy in time.
//!
//! Each function is the `f32` instantiation of a kernel written once, generic over the
//! precision ([`super::float::Float`]), in [`super::sphere`] and [`super::polygon`], where
//! the formulas are stated: the ray and the primitive are rounded to `f32` first and
//! everything after is computed in `f32`, as a single-precision tracer (most GPU ones)
//! would. Only the resulting `t` (and barycentric weights) is widened back to `f64` for
//! shading, which stays in `f64`.
//!
//! The robust kernels keep their guarantees with `f32` bounds: the sphere's `t_min` and
//! the triangle's `δt` use `f32`'s unit roundoff, and [`f32_spawn_error`] widens the hit
//! point's error bound so that secondary rays start past the rounding of their origin to
//! `f32`. The naive kernels keep the lecture's fixed epsilon.

use super::float::Float;
use super::polygon::{self, Polygon, PolygonHit};
use super::sphere::{self, Sphere};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

/// Unit roundoff of `f32`: u = 2⁻²⁴.
pub const UNIT_ROUNDOFF_F32: f32 = <f32 as Float>::UNIT_ROUNDOFF;

/// `γn` for `f32` arithmetic (see [`crate::ground::math::gamma`]).
///
/// ```text
/// γn = n·u / (1 − n·u),   u = 2⁻²⁴
/// ```
#[must_use]
pub fn gamma_f32(n: u32) -> f32 {
    <f32 as Float>::gamma(n)
}

/// Both roots `t0 ≤ t1` of the ray-sphere quadratic in `f32`, robust form (the twin of
/// [`super::sphere::sphere_roots`]).
///
/// ```text
/// f = e − c,   b = d · f,   Δ = (R + l)(R − l),   l = |f − (f · d̂) d̂|
/// q = −(b + sign(b) √(A·Δ)),   t0 = q / A,   t1 = C / q
/// ```
#[must_use]
pub fn sphere_roots_f32(ray: &Ray, sphere: &Sphere) -> Option<(f32, f32)> {
    sphere::sphere_roots_in(ray, sphere)
}

/// The smallest `t` the `f32` robust roots can tell from zero (the twin of
/// [`super::sphere::sphere_t_min`]).
///
/// ```text
/// t_min = 8 u (|e − c| + R),   u = 2⁻²⁴
/// ```
#[must_use]
pub fn sphere_t_min_f32(ray: &Ray, sphere: &Sphere) -> f32 {
    sphere::sphere_t_min_in(ray, sphere)
}

/// The ray's first hit with the sphere in `(t_min, t_max)`, robust form in `f32` (the twin
/// of [`super::sphere::intersect_sphere`]).
#[must_use]
pub fn intersect_sphere_f32(ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
    sphere::intersect_sphere_in::<f32>(ray, sphere, t_max)
}

/// Both roots by the lecture's formula in `f32`: `t = (−B ∓ √(B² − 4AC)) / 2A`.
#[must_use]
pub fn sphere_roots_naive_f32(ray: &Ray, sphere: &Sphere) -> Option<(f32, f32)> {
    sphere::sphere_roots_naive_in(ray, sphere)
}

/// The ray's first hit with the sphere in `(t_min, t_max)`, the lecture's formula in `f32`.
#[must_use]
pub fn intersect_sphere_naive_f32(
    ray: &Ray,
    sphere: &Sphere,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    sphere::intersect_sphere_naive_in::<f32>(ray, sphere, t_min, t_max)
}

/// Watertight ray-triangle intersection in `f32` (the twin of
/// [`super::polygon::intersect_triangle`]): `t` and the barycentric weights, widened to `f64`.
///
/// ```text
/// translate by −e, permute so that d's largest axis is z, shear the ray onto +z,
/// e0 = x1 y2 − y1 x2,  e1 = x2 y0 − y2 x0,  e2 = x0 y1 − y0 x1   (all the same sign: inside)
/// t = (e0 z0 + e1 z1 + e2 z2) / (e0 + e1 + e2),   rejected when t ≤ δt (f32 bound)
/// ```
#[must_use]
pub fn intersect_triangle_f32(
    ray: &Ray,
    triangle: [Vec3; 3],
    t_max: f64,
) -> Option<(f64, [f64; 3])> {
    polygon::intersect_triangle_in::<f32>(ray, triangle, t_max)
}

/// The ray's closest hit with a convex polygon: the `f32` watertight test on each fan
/// triangle (the twin of [`super::polygon::intersect_polygon`]).
#[must_use]
pub fn intersect_polygon_f32(ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<PolygonHit> {
    polygon::intersect_polygon_in::<f32>(ray, polygon, t_max)
}

/// The lecture's ray-polygon test in `f32` (the twin of
/// [`super::polygon::intersect_polygon_naive`]).
///
/// ```text
/// np = (p1 − p0) × (p2 − p0),   t = ((p0 − e) · np) / (d · np)     (|d · np| < 1e-6: no hit)
/// inside iff (pt − pi) · (np × (pi+1 − pi)) ≥ 0 for every edge i
/// ```
#[must_use]
pub fn intersect_polygon_naive_f32(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    polygon::intersect_polygon_naive_in::<f32>(ray, polygon, t_min, t_max)
}

/// The hit point's error bound widened for an `f32` tracer: the next ray's origin is
/// rounded to `f32` before any test, so it must start past that rounding.
///
/// ```text
/// error' = max(error, γ8 |p|)      (γ8 with u = 2⁻²⁴)
/// ```
#[must_use]
pub fn f32_spawn_error(point: Vec3, error: Vec3) -> Vec3 {
    error.max(point.abs() * f64::from(gamma_f32(8)))
}

#[cfg(test)]
mod written_out;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{intersect_polygon, intersect_sphere};

    fn unit_at(z: f64) -> Sphere {
        Sphere {
            center: Vec3::new(0.0, 0.0, z),
            radius: 1.0,
        }
    }

    fn square(size: f64) -> Polygon {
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
    fn easy_cases_by_hand_match_f64() {
        // e = 0, d = +z, c = (0,0,5), R = 1: t = 4 and 6, exact in f32 too.
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert_eq!(sphere_roots_f32(&ray, &unit_at(5.0)), Some((4.0, 6.0)));
        assert_eq!(
            sphere_roots_naive_f32(&ray, &unit_at(5.0)),
            Some((4.0, 6.0))
        );
        assert_eq!(
            intersect_sphere_f32(&ray, &unit_at(5.0), f64::INFINITY),
            Some(4.0)
        );
        // The square at z = 0 seen from z = 2: t = 2.
        let down = Ray::new(Vec3::new(0.25, 0.5, 2.0), Vec3::NEG_Z);
        let hit = intersect_polygon_f32(&down, &square(1.0), f64::INFINITY).unwrap();
        assert_eq!(hit.t, 2.0);
        let b = hit.barycentric;
        assert!((b[0] + b[1] + b[2] - 1.0).abs() < 1e-6);
        assert_eq!(
            intersect_polygon_naive_f32(&down, &square(1.0), 0.0, f64::INFINITY),
            Some(2.0)
        );
    }

    #[test]
    fn f32_agrees_with_f64_to_single_precision_on_random_rays() {
        // A seeded walk over rays aimed near a sphere and a square: same hit or miss except
        // within f32 rounding of the silhouette, and t to about 1e-6 relative.
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let sphere = Sphere {
            center: Vec3::new(0.3, -0.2, 6.0),
            radius: 1.5,
        };
        let (mut compared, mut disagreed) = (0, 0);
        for _ in 0..2000 {
            let d = Vec3::new(next() - 0.5, next() - 0.5, 2.0).normalize();
            let ray = Ray::new(Vec3::new(0.0, 0.0, -1.0), d);
            match (
                intersect_sphere(&ray, &sphere, f64::INFINITY),
                intersect_sphere_f32(&ray, &sphere, f64::INFINITY),
            ) {
                (Some(a), Some(b)) => {
                    compared += 1;
                    assert!((a - b).abs() <= 1e-5 * a, "{a} vs {b}");
                }
                (None, None) => {}
                _ => disagreed += 1,
            }
            let ray = Ray::new(Vec3::new(next(), next(), 3.0), Vec3::NEG_Z);
            let a = intersect_polygon(&ray, &square(1.0), f64::INFINITY).map(|h| h.t);
            let b = intersect_polygon_f32(&ray, &square(1.0), f64::INFINITY).map(|h| h.t);
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                assert!((a - b).abs() <= 1e-6 * a);
            }
        }
        assert!(compared > 100);
        assert!(disagreed <= 2, "{disagreed} silhouette disagreements");
    }

    #[test]
    fn f32_loses_a_far_sphere_that_f64_keeps() {
        // A unit sphere 1e5 away: f32 has a spacing of about 0.008 there, so t is off by
        // far more than f64's error, yet the robust f32 test still reports a hit.
        let sphere = unit_at(1e5);
        let ray = Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Z);
        let exact = 1e5 - 0.75f64.sqrt();
        let t64 = intersect_sphere(&ray, &sphere, f64::INFINITY).unwrap();
        let t32 = intersect_sphere_f32(&ray, &sphere, f64::INFINITY).unwrap();
        assert!((t64 - exact).abs() < 1e-9);
        assert!((t32 - exact).abs() > 1e-4 && (t32 - exact).abs() < 0.05);
    }

    #[test]
    fn rays_leaving_a_surface_do_not_hit_it_again() {
        // From points on the square (offset by the f32 bound), towards the front: no hit.
        let poly = square(10.0);
        for k in 0..50 {
            let p = Vec3::new(0.1 + 0.19 * f64::from(k), 9.7 - 0.18 * f64::from(k), 0.0);
            let error = f32_spawn_error(p, Vec3::ZERO);
            let d = Vec3::new(0.3, -0.2, 1.0).normalize();
            let origin = crate::ground::math::offset_ray_origin(p, error, Vec3::Z, d);
            let ray = Ray::new(origin, d);
            assert!(intersect_polygon_f32(&ray, &poly, f64::INFINITY).is_none());
        }
        // From inside a sphere at its surface: only the far root.
        let sphere = unit_at(3.0);
        let ray = Ray::new(Vec3::new(0.0, 0.0, 2.0), Vec3::Z);
        let t = intersect_sphere_f32(&ray, &sphere, f64::INFINITY).unwrap();
        assert!((t - 2.0).abs() < 1e-6);
    }

    #[test]
    fn gamma_f32_is_n_u() {
        assert!(gamma_f32(1) > UNIT_ROUNDOFF_F32);
        assert!((gamma_f32(8) / (8.0 * UNIT_ROUNDOFF_F32) - 1.0).abs() < 1e-5);
    }

    /// The same bits, compared through the shortest round-trip decimal form (which tells
    /// `0.0` from `-0.0` and every float from its neighbours).
    fn same<T: std::fmt::Debug>(what: &str, generic: T, written_out: T) {
        let (a, b) = (format!("{generic:?}"), format!("{written_out:?}"));
        assert_eq!(a, b, "{what}");
    }

    #[test]
    fn generic_kernels_give_the_bits_of_the_written_out_ones_in_both_precisions() {
        use super::written_out as w;
        use crate::geometry::polygon::{intersect_polygon_naive, intersect_triangle};
        use crate::geometry::sphere::{
            intersect_sphere_naive, sphere_roots, sphere_roots_naive, sphere_t_min,
        };
        use crate::ground::rng::Rng;
        let mut rng = Rng::new(0xF10A7);
        let (mut sphere_hits, mut sphere_hits_f32) = (0, 0);
        for _ in 0..4000 {
            // Spheres at every scale and place; origins far, near, on and inside the
            // surface; directions at it (grazing included) or anywhere.
            let radius = rng.log_uniform(1e-4, 1e4);
            let sphere = Sphere {
                center: rng.translation(1e6),
                radius,
            };
            let origin = match rng.below(4) {
                0 => sphere.center + radius * rng.log_uniform(1.0, 1e4) * rng.unit_vector(),
                1 => sphere.center + radius * rng.unit_vector(),
                2 => sphere.center + radius * rng.uniform() * rng.unit_vector(),
                _ => sphere.center,
            };
            let d = if rng.below(3) == 0 {
                rng.unit_vector()
            } else {
                let towards = sphere.center + radius * rng.range(0.0, 1.2) * rng.unit_vector();
                (towards - origin).try_normalize().unwrap_or(Vec3::X)
            };
            let ray = Ray::new(origin, d);
            let t_max = [f64::INFINITY, rng.log_uniform(1e-3, 1e5)][rng.below(2)];
            same(
                "sphere_roots",
                sphere_roots(&ray, &sphere),
                w::sphere_roots(&ray, &sphere),
            );
            same(
                "sphere_t_min",
                sphere_t_min(&ray, &sphere),
                w::sphere_t_min(&ray, &sphere),
            );
            let hit = intersect_sphere(&ray, &sphere, t_max);
            sphere_hits += usize::from(hit.is_some());
            same(
                "intersect_sphere",
                hit,
                w::intersect_sphere(&ray, &sphere, t_max),
            );
            same(
                "sphere_roots_naive",
                sphere_roots_naive(&ray, &sphere),
                w::sphere_roots_naive(&ray, &sphere),
            );
            same(
                "intersect_sphere_naive",
                intersect_sphere_naive(&ray, &sphere, 1e-4, t_max),
                w::intersect_sphere_naive(&ray, &sphere, 1e-4, t_max),
            );
            same(
                "sphere_roots_f32",
                sphere_roots_f32(&ray, &sphere),
                w::sphere_roots_f32(&ray, &sphere),
            );
            same(
                "sphere_t_min_f32",
                sphere_t_min_f32(&ray, &sphere),
                w::sphere_t_min_f32(&ray, &sphere),
            );
            let hit = intersect_sphere_f32(&ray, &sphere, t_max);
            sphere_hits_f32 += usize::from(hit.is_some());
            same(
                "intersect_sphere_f32",
                hit,
                w::intersect_sphere_f32(&ray, &sphere, t_max),
            );
            same(
                "sphere_roots_naive_f32",
                sphere_roots_naive_f32(&ray, &sphere),
                w::sphere_roots_naive_f32(&ray, &sphere),
            );
            same(
                "intersect_sphere_naive_f32",
                intersect_sphere_naive_f32(&ray, &sphere, 1e-4, t_max),
                w::intersect_sphere_naive_f32(&ray, &sphere, 1e-4, t_max),
            );
        }
        let (mut polygon_hits, mut polygon_hits_f32) = (0, 0);
        for _ in 0..4000 {
            // Convex polygons of 3 to 12 vertices (more than 8 take the heap path), of
            // size 1e-5 … 1e5, anywhere; rays at the inside, an edge, a vertex, or anywhere.
            let size = rng.log_uniform(1e-5, 1e5);
            let centre = rng.translation(1e5) * size.max(1.0);
            let normal = rng.unit_vector();
            let u = rng.perpendicular(normal);
            let v = normal.cross(u);
            let count = 3 + rng.below(10);
            let vertices: Vec<Vec3> = (0..count)
                .map(|k| {
                    let angle = std::f64::consts::TAU * k as f64 / count as f64;
                    centre + size * (angle.cos() * u + angle.sin() * v)
                })
                .collect();
            let Ok(polygon) = Polygon::new(vertices, None) else {
                continue;
            };
            let k = rng.below(count);
            let (a, b) = (polygon.vertices[k], polygon.vertices[(k + 1) % count]);
            let target = match rng.below(4) {
                0 => centre + rng.uniform() * (a - centre),
                1 => a + rng.uniform() * (b - a),
                2 => a,
                _ => centre + size * rng.range(-2.0, 2.0) * rng.unit_vector(),
            };
            let origin = target + size * rng.log_uniform(1e-3, 1e3) * rng.unit_vector();
            let Some(d) = (target - origin).try_normalize() else {
                continue;
            };
            let ray = Ray::new(origin, d);
            let t_max = [f64::INFINITY, size * rng.log_uniform(1e-3, 1e4)][rng.below(2)];
            let triangle = polygon.fan_triangle(0);
            same(
                "intersect_triangle",
                intersect_triangle(&ray, triangle, t_max).map(|h| (h.t, h.barycentric)),
                w::intersect_triangle(&ray, triangle, t_max),
            );
            let hit = intersect_polygon(&ray, &polygon, t_max);
            polygon_hits += usize::from(hit.is_some());
            same(
                "intersect_polygon",
                hit,
                w::intersect_polygon(&ray, &polygon, t_max),
            );
            same(
                "intersect_polygon_naive",
                intersect_polygon_naive(&ray, &polygon, 1e-4, t_max),
                w::intersect_polygon_naive(&ray, &polygon, 1e-4, t_max),
            );
            same(
                "intersect_triangle_f32",
                intersect_triangle_f32(&ray, triangle, t_max),
                w::intersect_triangle_f32(&ray, triangle, t_max),
            );
            let hit = intersect_polygon_f32(&ray, &polygon, t_max);
            polygon_hits_f32 += usize::from(hit.is_some());
            same(
                "intersect_polygon_f32",
                hit,
                w::intersect_polygon_f32(&ray, &polygon, t_max),
            );
            same(
                "intersect_polygon_naive_f32",
                intersect_polygon_naive_f32(&ray, &polygon, 1e-4, t_max),
                w::intersect_polygon_naive_f32(&ray, &polygon, 1e-4, t_max),
            );
        }
        // Enough hits and misses on every side for the comparison to mean something.
        for hits in [sphere_hits, sphere_hits_f32, polygon_hits, polygon_hits_f32] {
            assert!((500..3500).contains(&hits), "{hits} hits of 4000");
        }
    }
}
