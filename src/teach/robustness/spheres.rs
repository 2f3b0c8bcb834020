//! The sphere cases S1–S7: far and tiny spheres, origins just outside, at the centre and
//! inside, a planet-sized ground, the tangent band and spheres behind the ray. Each trial
//! runs `Shape::intersect` (and `Shape::crossings`) with the kernels under test and
//! compares `t` with the double-double oracle within [`sphere_t_tolerance`].

use super::oracle::sphere_roots_oracle;
use super::setup::ray_through;
use super::trial::Effort;
use super::trial::Tally;
use super::U;
use crate::geometry::{Shape, Sphere};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::ground::rng::Rng;
use crate::stages::choice::KernelChoice;

/// The bound on a sphere root's error for a well-conditioned ray (Ray Tracing Gems ch. 7
/// measured 5.6 u for the Hearn–Baker discriminant with stable roots).
///
/// ```text
/// |t − t_exact| ≤ 8 u (|e − c| + R)
/// ```
#[must_use]
pub fn sphere_t_tolerance(ray: &Ray, sphere: &Sphere) -> f64 {
    8.0 * U * ((ray.origin - sphere.center).length() + sphere.radius)
}

/// S1's silhouette band, as a fraction of the radius: inside it either answer is right.
pub const S1_BAND: f64 = 1e-6;

fn first_positive(roots: Option<(f64, f64)>) -> Option<f64> {
    let (t0, t1) = roots?;
    [t0, t1].into_iter().find(|&t| t > 0.0)
}

/// S1: a sphere of radius `r` at distance `D`; rays with impact parameter ≤ 0.9 r must hit
/// with `t` within [`sphere_t_tolerance`] of the oracle, rays with impact up to
/// (1 − 10⁻⁶) r must hit (near the silhouette `t` is ill-conditioned, so only the answer is
/// checked), rays with impact ≥ (1 + 10⁻⁶) r must miss.
///
/// The catalogue allows a ±10 % silhouette band; in double precision the inputs resolve
/// the silhouette far more finely (the ray's rounding moves it by about `u·D`, at most
/// 10⁻⁹ r here), so the band is [`S1_BAND`] = 10⁻⁶ of the radius.
pub(super) fn check_s1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x51);
    let mut tally = Tally::default();
    let mut configs: Vec<(f64, f64)> = (2..=7).map(|k| (1.0, 10f64.powi(k))).collect();
    configs.extend([(1e-4, 1.0), (1e-4, 10.0)]);
    for (radius, distance) in configs {
        for _ in 0..effort.per_config {
            let origin = rng.range(0.0, 1.0) * rng.unit_vector();
            let axis = rng.unit_vector();
            let sphere = Sphere {
                center: origin + distance * axis,
                radius,
            };
            // Half the trials near the silhouette, where a formula that cancels goes wrong.
            let impact = if rng.below(2) == 0 {
                radius * rng.range(0.0, 1.3)
            } else {
                radius * (1.0 + rng.range(-1e-3, 1e-3))
            };
            let ray = ray_through(origin, sphere.center + impact * rng.perpendicular(axis));
            // The ray aims at a point `impact` beside the centre, so it passes the centre at
            // impact · D / √(D² + impact²).
            let impact = impact * distance / distance.hypot(impact);
            if (impact - radius).abs() < S1_BAND * radius {
                continue; // the silhouette band: either answer is right
            }
            let hit = kernels.intersect(&Shape::Sphere(sphere), &ray, f64::INFINITY);
            let ok = if impact > 0.9 * radius && impact < radius {
                hit.is_some()
            } else if impact <= 0.9 * radius {
                match (hit, first_positive(sphere_roots_oracle(&ray, &sphere))) {
                    (Some(h), Some(exact)) => {
                        (h.t - exact).abs() <= sphere_t_tolerance(&ray, &sphere)
                    }
                    _ => false,
                }
            } else {
                hit.is_none()
            };
            tally.record(ok);
        }
    }
    tally
}

/// S2: the origin a distance δ = 10⁻⁶ r … 10⁻³ r outside the sphere, aimed inward: the near
/// root (≈ δ) within [`sphere_t_tolerance`] of the oracle.
pub(super) fn check_s2(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x52);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config * 4 {
        let radius = rng.log_uniform(1e-3, 1e4);
        let sphere = Sphere {
            center: radius * rng.translation(1e3),
            radius,
        };
        let n = rng.unit_vector();
        let delta = radius * rng.log_uniform(1e-6, 1e-3);
        let origin = sphere.center + (radius + delta) * n;
        let direction = (-n + 0.5 * rng.range(0.0, 1.0) * rng.perpendicular(n)).normalize();
        let ray = Ray::new(origin, direction);
        let hit = kernels.intersect(&Shape::Sphere(sphere), &ray, f64::INFINITY);
        let ok = match (hit, first_positive(sphere_roots_oracle(&ray, &sphere))) {
            (Some(h), Some(exact)) => (h.t - exact).abs() <= sphere_t_tolerance(&ray, &sphere),
            (None, None) => true,
            _ => false,
        };
        tally.record(ok);
    }
    tally
}

/// S3: a ground sphere of radius 10⁶ with the eye 1.7 above it, rays aimed at ground points
/// 1 … 1000 away: every ray hits, with `t` within [`sphere_t_tolerance`] of the oracle
/// plus the effect of rounding the eye's position relative to the centre.
pub(super) fn check_s3(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x53);
    let mut tally = Tally::default();
    let radius = 1e6;
    let sphere = Sphere {
        center: Vec3::new(0.0, -radius, 0.0),
        radius,
    };
    let eye = Vec3::new(0.0, 1.7, 0.0);
    for _ in 0..effort.per_config * 2 {
        let distance = rng.log_uniform(1.0, 1000.0);
        let phi = rng.range(0.0, std::f64::consts::TAU);
        let height = (radius * radius - distance * distance).sqrt() - radius;
        let target = Vec3::new(distance * phi.cos(), height, distance * phi.sin());
        let ray = ray_through(eye, target);
        let hit = kernels.intersect(&Shape::Sphere(sphere), &ray, f64::INFINITY);
        let ok = match (hit, first_positive(sphere_roots_oracle(&ray, &sphere))) {
            (Some(h), Some(exact)) => {
                // The eye's position relative to the centre, f = e − c, is itself rounded
                // (by up to u|f| per coordinate, ulp(10⁶)/2 here); that moves the hit along
                // a ray meeting the surface at cos θ = |d · n| by up to √3 u|f| / cos θ.
                let n = (ray.at(exact) - sphere.center) / radius;
                let cos = ray.direction.dot(n).abs();
                let f = (ray.origin - sphere.center).length();
                let tolerance = sphere_t_tolerance(&ray, &sphere) + 2.0 * U * f / cos;
                (h.t - exact).abs() <= tolerance
            }
            _ => false,
        };
        tally.record(ok);
    }
    tally
}

/// S4: rays passing a sphere at impact `r(1 − 10⁻ᵏ)` (must hit) and `r(1 + 10⁻ᵏ)` (must
/// miss), k = 1 … 15, at distances 10, 10³ and 10⁵.
///
/// The side must be right wherever the rounded inputs can still tell it: the ray's origin
/// is rounded by up to `u·|e|` per coordinate, which moves the impact parameter by about as
/// much, so the hit or miss is asserted when `10⁻ᵏ r > 8 u (|e| + |c| + R)` (k ≤ 8 at
/// D = 10⁵, k ≤ 10 at D = 10). Inside that band either answer is right, but a reported hit
/// must still lie on the sphere, `| |e + t d − c| − R | ≤ 8 u (|e| + |c| + R + t)`, and so
/// must every crossing a shadow ray would count.
pub(super) fn check_s4(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x54);
    let mut tally = Tally::default();
    for distance in [10.0, 1e3, 1e5] {
        for k in 1..=15 {
            for _ in 0..effort.per_config / 10 {
                let sphere = Sphere {
                    center: rng.translation(1e3),
                    radius: 1.0,
                };
                let d = rng.unit_vector();
                let inside = rng.below(2) == 0;
                let impact = if inside {
                    1.0 - 10f64.powi(-k)
                } else {
                    1.0 + 10f64.powi(-k)
                };
                let origin = sphere.center - distance * d + impact * rng.perpendicular(d);
                let ray = Ray::new(origin, d);
                let shape = Shape::Sphere(sphere);
                let hit = kernels.intersect(&shape, &ray, f64::INFINITY);
                // The point e + t d and its distance to c are rounded at the magnitudes of
                // e, c and t: the residual is allowed 8 u of their sum.
                let on_surface = |t: f64| {
                    let residual = ((ray.at(t) - sphere.center).length() - sphere.radius).abs();
                    let scale = origin.length() + sphere.center.length() + sphere.radius + t;
                    t.is_finite() && residual <= 8.0 * U * scale
                };
                let mut ok = hit.is_none_or(|h| on_surface(h.t));
                kernels.crossings(&shape, &ray, f64::INFINITY, |t| ok &= on_surface(t));
                let resolvable = 10f64.powi(-k) * sphere.radius
                    > 8.0 * U * (origin.length() + sphere.center.length() + sphere.radius);
                if resolvable {
                    ok &= hit.is_some() == inside;
                }
                tally.record(ok);
            }
        }
    }
    tally
}

/// S5: the origin at the centre gives `t = R` within `4u·R` (two ulps); a ray through the
/// centre from distance `D` gives `t = D − R` within `8u(D + R)` of the oracle.
pub(super) fn check_s5(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x55);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config {
        let radius = rng.log_uniform(1e-3, 1e3);
        let sphere = Sphere {
            center: rng.translation(1e5),
            radius,
        };
        let shape = Shape::Sphere(sphere);
        let d = rng.unit_vector();
        let from_centre = kernels.intersect(&shape, &Ray::new(sphere.center, d), f64::INFINITY);
        tally.record(from_centre.is_some_and(|h| (h.t - radius).abs() <= 4.0 * U * radius));
        let distance = radius * rng.log_uniform(2.0, 1e4);
        let ray = Ray::new(sphere.center - distance * d, d);
        let through = kernels.intersect(&shape, &ray, f64::INFINITY);
        let exact = first_positive(sphere_roots_oracle(&ray, &sphere));
        tally.record(match (through, exact) {
            (Some(h), Some(e)) => {
                // The oracle sees the rounded origin, off the intended one by u|e|.
                let rounding = 2.0 * U * (sphere.center.length() + distance);
                (h.t - e).abs() <= 8.0 * U * (distance + radius)
                    && (e - (distance - radius)).abs() <= 8.0 * U * (distance + radius) + rounding
            }
            _ => false,
        });
    }
    tally
}

/// S6: origins inside the sphere (radii 10⁻⁴ … 10⁴, centres moved up to 10⁵): exactly one
/// hit ahead, the far root, within [`sphere_t_tolerance`] of the oracle.
pub(super) fn check_s6(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x56);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config {
        let radius = rng.log_uniform(1e-4, 1e4);
        let sphere = Sphere {
            center: rng.translation(1e5),
            radius,
        };
        let origin = sphere.center + radius * rng.range(0.0, 0.99) * rng.unit_vector();
        let ray = Ray::new(origin, rng.unit_vector());
        let hit = kernels.intersect(&Shape::Sphere(sphere), &ray, f64::INFINITY);
        let ok = match (hit, sphere_roots_oracle(&ray, &sphere)) {
            (Some(h), Some((t0, t1))) => {
                t0 < 0.0 && t1 > 0.0 && (h.t - t1).abs() <= sphere_t_tolerance(&ray, &sphere)
            }
            _ => false,
        };
        tally.record(ok);
    }
    tally
}

/// S7: the sphere behind the ray (both roots negative): never a hit.
pub(super) fn check_s7(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x57);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config {
        let radius = rng.log_uniform(1e-3, 1e3);
        let d = rng.unit_vector();
        let origin = rng.translation(1e5);
        let back = (-d + 0.3 * rng.range(0.0, 1.0) * rng.perpendicular(d)).normalize();
        let sphere = Sphere {
            center: origin + radius * rng.log_uniform(1.01, 1e3) * back,
            radius,
        };
        let hit = kernels.intersect(&Shape::Sphere(sphere), &Ray::new(origin, d), f64::INFINITY);
        tally.record(hit.is_none());
    }
    tally
}
