//! The polygon cases T1–T5: rays at the shared edges and vertices of a mesh, tiny and
//! huge polygons, re-hits of the triangle a ray leaves, rays parallel to or in a polygon's
//! plane, and degenerate polygons, which the scene loader must reject.

use std::path::Path;

use super::setup::{floor, ray_through, tilted_quad};
use super::trial::Effort;
use super::trial::Tally;
use super::U;
use crate::geometry::{Polygon, Shape};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::ground::rng::Rng;
use crate::stages::choice::KernelChoice;
use crate::stages::kernels::Robust;
use crate::stages::Stages;

/// A grid of `n × n` convex quads, edge `h`, on a tilted plane through `origin`, with the
/// inner vertices jittered within the plane. `quads[j][i]` is the quad at column `i`, row
/// `j`; its vertices are `v(i,j), v(i+1,j), v(i+1,j+1), v(i,j+1)`.
struct Mesh {
    vertices: Vec<Vec<Vec3>>,
    quads: Vec<Vec<Shape>>,
    normal: Vec3,
}

fn mesh(rng: &mut Rng, origin: Vec3, h: f64, n: usize) -> Mesh {
    let normal = rng.unit_vector();
    let u = rng.perpendicular(normal);
    let v = normal.cross(u);
    let vertices: Vec<Vec<Vec3>> = (0..=n)
        .map(|j| {
            (0..=n)
                .map(|i| {
                    let inner = i > 0 && i < n && j > 0 && j < n;
                    let (ji, jj) = if inner {
                        (rng.range(-0.2, 0.2), rng.range(-0.2, 0.2))
                    } else {
                        (0.0, 0.0)
                    };
                    origin + h * ((i as f64 + ji) * u + (j as f64 + jj) * v)
                })
                .collect()
        })
        .collect();
    let quads = (0..n)
        .map(|j| {
            (0..n)
                .map(|i| {
                    let quad = vec![
                        vertices[j][i],
                        vertices[j][i + 1],
                        vertices[j + 1][i + 1],
                        vertices[j + 1][i],
                    ];
                    Shape::Polygon(
                        Polygon::new(quad, None).expect("a jittered grid quad is convex"),
                    )
                })
                .collect()
        })
        .collect();
    Mesh {
        vertices,
        quads,
        normal,
    }
}

/// T1 and T6: steep rays aimed exactly at shared edges and shared vertices of a polygon
/// mesh (edge 1 and 0.01, at the origin and 10³ away, from both sides): at least one of the
/// polygons around the point is hit. Duplicate hits are allowed.
pub(super) fn check_t1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x71);
    let mut tally = Tally::default();
    let n = 6;
    for (h, distance) in [(1.0, 0.0), (1.0, 1e3), (0.01, 0.0), (0.01, 1e3)] {
        let centre = distance * rng.unit_vector();
        let mesh = mesh(&mut rng, centre, h, n);
        for _ in 0..effort.per_config / 4 {
            let (target, around): (Vec3, Vec<(usize, usize)>) = match rng.below(3) {
                0 => {
                    // A horizontal inner edge v(i,j)–v(i+1,j), between quads (i,j−1) and (i,j).
                    let (i, j) = (rng.below(n), 1 + rng.below(n - 1));
                    let (a, b) = (mesh.vertices[j][i], mesh.vertices[j][i + 1]);
                    (a + rng.uniform() * (b - a), vec![(i, j - 1), (i, j)])
                }
                1 => {
                    // A vertical inner edge v(i,j)–v(i,j+1), between quads (i−1,j) and (i,j).
                    let (i, j) = (1 + rng.below(n - 1), rng.below(n));
                    let (a, b) = (mesh.vertices[j][i], mesh.vertices[j + 1][i]);
                    (a + rng.uniform() * (b - a), vec![(i - 1, j), (i, j)])
                }
                _ => {
                    let (i, j) = (1 + rng.below(n - 1), 1 + rng.below(n - 1));
                    (
                        mesh.vertices[j][i],
                        vec![(i - 1, j - 1), (i, j - 1), (i - 1, j), (i, j)],
                    )
                }
            };
            let side = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let steep = (side * mesh.normal
                + 0.5 * rng.range(0.0, 1.0) * rng.perpendicular(mesh.normal))
            .normalize();
            let ray = ray_through(target + h * rng.log_uniform(1.0, 100.0) * steep, target);
            let hit = around.iter().any(|&(i, j)| {
                kernels
                    .intersect(&mesh.quads[j][i], &ray, f64::INFINITY)
                    .is_some()
            });
            tally.record(hit);
        }
    }
    tally
}

/// T2: polygons of edge 10⁻⁵ … 10⁵ seen from 1 … 10⁵ edges away: every ray through the
/// interior hits.
pub(super) fn check_t2(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x72);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config * 2 {
        let size = rng.log_uniform(1e-5, 1e5);
        let centre = rng.translation(1e3) * size;
        let Some(quad) = tilted_quad(&mut rng, centre, size) else {
            continue;
        };
        let (a, b, c) = (quad.vertices[0], quad.vertices[1], quad.vertices[2]);
        // A point well inside the fan triangle (p0, p1, p2).
        let (w1, w2) = (rng.range(0.1, 0.45), rng.range(0.1, 0.45));
        let target = a + w1 * (b - a) + w2 * (c - a);
        let origin = target
            + size * rng.log_uniform(1.0, 1e5) * {
                let w = rng.hemisphere(quad.normal);
                (w + quad.normal).normalize()
            };
        let shape = Shape::Polygon(quad);
        tally.record(
            kernels
                .intersect(&shape, &ray_through(origin, target), f64::INFINITY)
                .is_some(),
        );
    }
    tally
}

/// T3: random triangles with vertices log-uniform over 10⁻⁸ … 10⁸ (pbrt's
/// `Triangle.Reintersect`): rays spawned from a hit point to either side never hit the
/// triangle again.
pub(super) fn check_t3(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x73);
    let mut tally = Tally::default();
    let per_triangle = 100;
    let coordinate = |rng: &mut Rng| {
        let x = rng.log_uniform(1e-8, 1e8);
        if rng.below(2) == 0 {
            x
        } else {
            -x
        }
    };
    let mut triangles = 0;
    while triangles < effort.per_config * 2 / per_triangle {
        let v: Vec<Vec3> = (0..3)
            .map(|_| {
                Vec3::new(
                    coordinate(&mut rng),
                    coordinate(&mut rng),
                    coordinate(&mut rng),
                )
            })
            .collect();
        let Ok(polygon) = Polygon::new(v.clone(), None) else {
            continue;
        };
        triangles += 1;
        let normal = polygon.normal;
        let shape = Shape::Polygon(polygon);
        let (w1, w2) = (rng.range(0.05, 0.9), rng.range(0.0, 1.0));
        let target = v[0] + w1 * ((v[1] - v[0]) + w2 * (v[2] - v[1]));
        let extent = v.iter().map(|p| p.length()).fold(0.0, f64::max);
        let origin = target + extent * rng.hemisphere(normal);
        let ray = ray_through(origin, target);
        let Some(hit) = kernels.intersect(&shape, &ray, f64::INFINITY) else {
            continue;
        };
        let surface = Robust.surface_point(&shape, &ray, &hit);
        for _ in 0..per_triangle {
            let w = rng.unit_vector();
            let spawned = Ray::new(kernels.spawn(&surface, w), w);
            tally.record(kernels.intersect(&shape, &spawned, f64::INFINITY).is_none());
        }
    }
    tally
}

/// T4: rays with `n · d = 0` (exactly, and within an ulp), starting on the polygon's plane
/// or off it: no hit, and never a NaN. On tilted polygons, where a ray can lie in the
/// plane only up to rounding, a grazing hit is allowed but must be finite and on the plane.
pub(super) fn check_t4(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x74);
    let mut tally = Tally::default();
    for _ in 0..effort.per_config {
        let scale = rng.log_uniform(1e-3, 1e4);
        let centre = rng.translation(1e5);
        let plane = floor(centre, scale);
        let phi = rng.range(0.0, std::f64::consts::TAU);
        let tilt = [0.0, f64::EPSILON, -f64::EPSILON][rng.below(3)];
        let d = Vec3::new(phi.cos(), tilt, phi.sin()).normalize();
        let height = [0.0, scale * rng.range(-1.0, 1.0)][rng.below(2)];
        let origin = centre
            + Vec3::new(
                scale * rng.range(-2.0, 2.0),
                height,
                scale * rng.range(-2.0, 2.0),
            )
            - 3.0 * scale * d;
        let origin = Vec3::new(origin.x, centre.y + height, origin.z);
        let ray = Ray::new(origin, d);
        let hit = kernels.intersect(&plane, &ray, f64::INFINITY);
        tally.record(hit.is_none());

        // A tilted polygon and a ray in its plane up to rounding (n · d ≈ u): the rounded
        // ray may graze it, but any hit is at a finite t, on the polygon's plane.
        let Some(quad) = tilted_quad(&mut rng, centre, scale) else {
            continue;
        };
        let n = quad.normal;
        let along = rng.perpendicular(n);
        let ray = Ray::new(centre - 3.0 * scale * along, along);
        let shape = Shape::Polygon(quad);
        let hit = kernels.intersect(&shape, &ray, f64::INFINITY);
        tally.record(hit.is_none_or(|h| {
            let off_plane = (ray.at(h.t) - centre).dot(n).abs();
            h.t.is_finite() && off_plane <= 8.0 * U * (centre.length() + 4.0 * scale)
        }));
    }
    tally
}

/// T5: scenes with collinear, repeated or coincident polygon vertices are rejected when the
/// scene is loaded, with an error that names the object.
pub(super) fn check_t5(_kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x75);
    let mut tally = Tally::default();
    for _ in 0..(effort.per_config / 100).max(10) {
        let scale = rng.log_uniform(1e-4, 1e4);
        let a = rng.translation(1e5);
        let d = rng.unit_vector() * scale;
        let vertices = match rng.below(3) {
            0 => [a, a + d, a + 2.0 * d],
            1 => [a, a, a + d],
            _ => [a, a + d, a + d],
        };
        let v = |p: Vec3| format!("[{:e}, {:e}, {:e}]", p.x, p.y, p.z);
        let json = format!(
            r#"{{"camera": {{"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 4, "height": 4}},
                "materials": {{"m": {{"kd": 1}}}},
                "objects": [{{"name": "sliver", "polygon": {{"vertices": [{}, {}, {}]}}, "material": "m"}}]}}"#,
            v(vertices[0]),
            v(vertices[1]),
            v(vertices[2])
        );
        let rejected = match crate::scene::parse(&json, Path::new("degenerate.json")) {
            Err(e) => e.to_string().contains("sliver") || e.to_string().contains("objects[0]"),
            Ok(_) => false,
        };
        tally.record(rejected);
    }
    tally
}
