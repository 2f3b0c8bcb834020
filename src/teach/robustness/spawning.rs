//! The spawning cases R1–R7: rays leaving a sphere or a polygon at every scale and place,
//! grazing, towards either side, from zero coordinates, and the shadow rays of a contact
//! shadow and of a lamp on the ceiling. Each trial spawns with
//! `SurfacePoint::spawn_origin` (or `shadow_ray`) and the kernels under test, then asks
//! whether the surface left behind is hit again, or the occluder found.

use super::setup::{floor, floor_vertices, ray_through, tilted_quad};
use super::trial::Effort;
use super::trial::Tally;
use crate::geometry::{Polygon, Shape, Sphere, SurfacePoint};
use crate::ground::math::{Color, Vec3};
use crate::ground::ray::Ray;
use crate::ground::rng::Rng;
use crate::scene::light::PointLight;
use crate::stages::choice::KernelChoice;
use crate::stages::kernels::Robust;
use crate::stages::Stages;

/// A sphere of radius `r` at a random place (up to 10⁵ from the origin), hit from outside
/// by a ray from a random direction; returns the sphere and the surface point. `None`
/// when the robust test misses it (which S1–S7 would report).
fn hit_sphere(rng: &mut Rng, radius: f64) -> Option<(Shape, SurfacePoint)> {
    let sphere = Sphere {
        center: rng.translation(1e5),
        radius,
    };
    let shape = Shape::Sphere(sphere);
    let origin = sphere.center + 3.0 * radius * rng.unit_vector();
    let target = sphere.center + 0.95 * radius * rng.unit_vector();
    let ray = ray_through(origin, target);
    // The hit point is found with the robust test for both variants, so that only the
    // spawning and the re-test differ.
    let hit = KernelChoice::Robust.intersect(&shape, &ray, f64::INFINITY)?;
    let surface = Robust.surface_point(&shape, &ray, &hit);
    Some((shape, surface))
}

const SCALES: [f64; 8] = [1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4];

/// R1 (and S8): rays spawned into the outward hemisphere of a sphere hit point never hit
/// the sphere again; scales 10⁻³ … 10⁴, centres moved up to 10⁵.
pub(super) fn check_r1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x61);
    let mut tally = Tally::default();
    for radius in SCALES {
        for _ in 0..effort.per_config {
            let Some((shape, surface)) = hit_sphere(&mut rng, radius) else {
                continue;
            };
            let w = rng.hemisphere(surface.outward_normal);
            let ray = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&shape, &ray, f64::INFINITY).is_none());
        }
    }
    tally
}

/// R2: rays spawned into the inward hemisphere must hit the sphere's far side (the sphere
/// occludes itself): no leaks; scales 10⁻³ … 10⁴, centres moved up to 10⁵.
pub(super) fn check_r2(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x62);
    let mut tally = Tally::default();
    for radius in SCALES {
        for _ in 0..effort.per_config {
            let Some((shape, surface)) = hit_sphere(&mut rng, radius) else {
                continue;
            };
            let w = rng.hemisphere(-surface.outward_normal);
            let ray = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&shape, &ray, f64::INFINITY).is_some());
        }
    }
    tally
}

/// R3: grazing outgoing rays, `n · w` = 10⁻⁶ … 10⁻³: no re-hit.
pub(super) fn check_r3(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x63);
    let mut tally = Tally::default();
    for radius in SCALES {
        for _ in 0..effort.per_config / 4 {
            let Some((shape, surface)) = hit_sphere(&mut rng, radius) else {
                continue;
            };
            let n = surface.outward_normal;
            let w = (rng.log_uniform(1e-6, 1e-3) * n + rng.perpendicular(n)).normalize();
            let ray = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&shape, &ray, f64::INFINITY).is_none());
        }
    }
    tally
}

/// R4: a sphere resting a gap `g = 10⁻⁴ r … 10⁻² r` above a floor polygon; a shadow ray
/// from the floor under it towards a light above must report the sphere in the way.
/// Scales 10⁻⁵ … 10³, moved up to 10⁵.
pub(super) fn check_r4(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x64);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config * 4 {
        let radius = rng.log_uniform(1e-5, 1e3);
        let ground = rng.translation(1e5);
        let gap = radius * rng.log_uniform(1e-4, 1e-2);
        let centre = ground + Vec3::new(0.0, radius + gap, 0.0);
        let sphere = Shape::Sphere(Sphere {
            center: centre,
            radius,
        });
        let floor = floor(ground, 10.0 * radius);
        // A point of the floor at most 0.3 r from the contact point, hit from above.
        let spot = ground
            + radius
                * rng.range(0.0, 0.3)
                * Vec3::new(rng.range(-1.0, 1.0), 0.0, rng.range(-1.0, 1.0));
        let eye = spot + radius * Vec3::new(3.0, 0.5, 0.2);
        let ray = ray_through(eye, spot);
        // The floor point is found by the robust test for both variants: only the shadow
        // ray differs.
        let Some(hit) = KernelChoice::Robust.intersect(&floor, &ray, f64::INFINITY) else {
            continue;
        };
        let surface = Robust.surface_point(&floor, &ray, &hit);
        let light = PointLight {
            position: centre + radius * Vec3::new(rng.range(-0.2, 0.2), 10.0, rng.range(-0.2, 0.2)),
            color: Color::ONE,
        };
        let Some((shadow, t_max)) = kernels.shadow_ray(&surface, &light) else {
            continue;
        };
        let mut crossings = 0;
        kernels.crossings(&sphere, &shadow, t_max, |_| crossings += 1);
        tally.record(crossings > 0);
    }
    tally
}

/// R5: a lamp exactly on the ceiling polygon (any scale 10⁻³ … 10⁴, moved up to 10⁵); the
/// shadow ray from a floor point stops short of it, so the ceiling never blocks it.
pub(super) fn check_r5(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x65);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config * 4 {
        let scale = rng.log_uniform(1e-3, 1e4);
        let ground = rng.translation(1e5);
        let floor = floor(ground, 10.0 * scale);
        let ceiling_centre = ground + Vec3::new(0.0, scale, 0.0);
        // The ceiling faces down: its vertices run the other way round.
        let mut vertices = floor_vertices(ceiling_centre, 10.0 * scale);
        vertices.reverse();
        let ceiling = Shape::Polygon(Polygon::new(vertices, None).expect("a square is a polygon"));
        let spot = ground + scale * Vec3::new(rng.range(-5.0, 5.0), 0.0, rng.range(-5.0, 5.0));
        let ray = ray_through(spot + scale * Vec3::new(0.3, 0.5, -0.2), spot);
        // The floor point is found by the robust test for both variants: only the shadow
        // ray differs.
        let Some(hit) = KernelChoice::Robust.intersect(&floor, &ray, f64::INFINITY) else {
            continue;
        };
        let surface = Robust.surface_point(&floor, &ray, &hit);
        let lamp = Vec3::new(
            ceiling_centre.x + scale * rng.range(-5.0, 5.0),
            ceiling_centre.y,
            ceiling_centre.z + scale * rng.range(-5.0, 5.0),
        );
        let light = PointLight {
            position: lamp,
            color: Color::ONE,
        };
        let Some((shadow, t_max)) = kernels.shadow_ray(&surface, &light) else {
            continue;
        };
        let mut crossings = 0;
        kernels.crossings(&ceiling, &shadow, t_max, |_| crossings += 1);
        tally.record(crossings == 0);
    }
    tally
}

/// R6: every spawned origin lies on the side of the surface its ray leaves on:
/// `sign((o' − p) · n) = sign(w · n)`, for spheres and tilted polygons, from either side.
pub(super) fn check_r6(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x66);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config * 4 {
        let scale = rng.log_uniform(1e-3, 1e4);
        let surface = if rng.below(2) == 0 {
            match hit_sphere(&mut rng, scale) {
                Some((_, s)) => s,
                None => continue,
            }
        } else {
            let centre = rng.translation(1e5);
            let Some(quad) = tilted_quad(&mut rng, centre, scale) else {
                continue;
            };
            let side = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let origin = centre + side * 3.0 * scale * rng.hemisphere(quad.normal);
            let shape = Shape::Polygon(quad);
            let ray = ray_through(origin, centre);
            match kernels.intersect(&shape, &ray, f64::INFINITY) {
                Some(hit) => Robust.surface_point(&shape, &ray, &hit),
                None => continue,
            }
        };
        let w = rng.unit_vector();
        let offset = kernels.spawn(&surface, w) - surface.point;
        let n = surface.outward_normal;
        tally.record(offset.dot(n).signum() == w.dot(n).signum() && offset.dot(n) != 0.0);
    }
    tally
}

/// R7: hit points with zero (and negative-zero) coordinates: a polygon in the plane y = 0
/// hit at x = 0 or z = 0, and a sphere at the origin hit on an axis; rays spawned to
/// either side never hit the surface they leave on the wrong side.
pub(super) fn check_r7(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x67);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config {
        let scale = rng.log_uniform(1e-3, 1e3);
        let plane = floor(Vec3::new(-0.0, 0.0, -0.0), scale);
        let spot = if rng.below(2) == 0 {
            Vec3::new(0.0, 0.0, scale * rng.range(-0.5, 0.5))
        } else {
            Vec3::new(-0.0, -0.0, 0.0)
        };
        let ray = ray_through(spot + scale * rng.hemisphere(Vec3::Y), spot);
        if let Some(hit) = kernels.intersect(&plane, &ray, f64::INFINITY) {
            let surface = Robust.surface_point(&plane, &ray, &hit);
            let w = rng.hemisphere(Vec3::Y);
            let up = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&plane, &up, f64::INFINITY).is_none());
        }
        let sphere = Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: scale,
        });
        let axis = [Vec3::X, Vec3::NEG_Y, Vec3::Z][rng.below(3)];
        let ray = Ray::new(3.0 * scale * axis, -axis);
        if let Some(hit) = kernels.intersect(&sphere, &ray, f64::INFINITY) {
            let surface = Robust.surface_point(&sphere, &ray, &hit);
            let w = rng.hemisphere(surface.outward_normal);
            let out = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&sphere, &out, f64::INFINITY).is_none());
        }
    }
    tally
}
