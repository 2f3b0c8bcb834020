//! Test-only: every kernel written out by hand in each precision, line by line, sharing
//! nothing with the generic kernels but `crate::ground::math`'s helpers: `f64` on glam's `DVec3`,
//! `f32` on glam's `Vec3`. The tests in
//! [`super`] check that the generic kernels, instantiated for `f64` and `f32`, give the same
//! bits as these on a seeded set of rays, so that a change to a generic kernel that moves
//! a result in either precision is seen.

use glam::Vec3 as Vec3f;

use crate::geometry::polygon::{Polygon, PolygonHit, NAIVE_PARALLEL_EPSILON};
use crate::geometry::sphere::Sphere;
use crate::ground::math::{gamma, max_axis, permute, Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::Ray;

pub fn sphere_roots(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    let d = ray.direction;
    let f = ray.origin - sphere.center;
    let a = d.dot(d);
    let b = d.dot(f);
    let c = f.dot(f) - sphere.radius * sphere.radius;
    let perpendicular = f - (b / a) * d;
    let delta = sphere.radius * sphere.radius - perpendicular.dot(perpendicular);
    if delta < 0.0 {
        return None;
    }
    let root = (a * delta).sqrt();
    let q = -(b + root.copysign(b));
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

pub fn sphere_t_min(ray: &Ray, sphere: &Sphere) -> f64 {
    let f = (ray.origin - sphere.center).abs();
    8.0 * UNIT_ROUNDOFF * (f.x + f.y + f.z + sphere.radius)
}

pub fn intersect_sphere(ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
    let f = ray.origin - sphere.center;
    if ray.direction.dot(f) > 0.0 && f.dot(f) > sphere.radius * sphere.radius {
        return None;
    }
    let (t0, t1) = sphere_roots(ray, sphere)?;
    let t_min = sphere_t_min(ray, sphere);
    [t0, t1].into_iter().find(|&t| t > t_min && t < t_max)
}

pub fn sphere_roots_naive(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    let f = ray.origin - sphere.center;
    let a = ray.direction.dot(ray.direction);
    let b = 2.0 * ray.direction.dot(f);
    let c = f.dot(f) - sphere.radius * sphere.radius;
    let discriminant = b * b - 4.0 * a * c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    let two_a = 2.0 * a;
    Some(((-b - root) / two_a, (-b + root) / two_a))
}

pub fn intersect_sphere_naive(ray: &Ray, sphere: &Sphere, t_min: f64, t_max: f64) -> Option<f64> {
    let (t0, t1) = sphere_roots_naive(ray, sphere)?;
    [t0, t1].into_iter().find(|&t| t > t_min && t < t_max)
}

pub fn intersect_triangle(ray: &Ray, triangle: [Vec3; 3], t_max: f64) -> Option<(f64, [f64; 3])> {
    let kz = max_axis(ray.direction);
    let kx = (kz + 1) % 3;
    let ky = (kx + 1) % 3;
    let d = permute(ray.direction, kx, ky, kz);
    let shear = Vec3::new(-d.x / d.z, -d.y / d.z, 1.0 / d.z);
    let [p0, p1, p2] = triangle.map(|p| {
        let mut q = permute(p - ray.origin, kx, ky, kz);
        q.x += shear.x * q.z;
        q.y += shear.y * q.z;
        q.z *= shear.z;
        q
    });
    let e0 = p1.x * p2.y - p1.y * p2.x;
    let e1 = p2.x * p0.y - p2.y * p0.x;
    let e2 = p0.x * p1.y - p0.y * p1.x;
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    let t_scaled = e0 * p0.z + e1 * p1.z + e2 * p2.z;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    let max_z = Vec3::new(p0.z, p1.z, p2.z).abs().max_element();
    let max_x = Vec3::new(p0.x, p1.x, p2.x).abs().max_element();
    let max_y = Vec3::new(p0.y, p1.y, p2.y).abs().max_element();
    let delta_z = gamma(3) * max_z;
    let delta_x = gamma(5) * (max_x + max_z);
    let delta_y = gamma(5) * (max_y + max_z);
    let delta_e = 2.0 * (gamma(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
    let max_e = Vec3::new(e0, e1, e2).abs().max_element();
    let delta_t =
        3.0 * (gamma(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) * inv_det.abs();
    if t <= delta_t {
        return None;
    }
    Some((t, [e0 * inv_det, e1 * inv_det, e2 * inv_det]))
}

pub fn intersect_polygon(ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<PolygonHit> {
    let mut best: Option<PolygonHit> = None;
    for fan in 0..polygon.fan_len() {
        let limit = best.map_or(t_max, |b| b.t);
        if let Some((t, barycentric)) = intersect_triangle(ray, polygon.fan_triangle(fan), limit) {
            best = Some(PolygonHit {
                t,
                fan,
                barycentric,
            });
        }
    }
    best
}

pub fn intersect_polygon_naive(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let v = &polygon.vertices;
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let d_dot_n = ray.direction.dot(n);
    if d_dot_n.abs() < NAIVE_PARALLEL_EPSILON {
        return None;
    }
    let t = (v[0] - ray.origin).dot(n) / d_dot_n;
    if !(t > t_min && t < t_max) {
        return None;
    }
    let pt = ray.at(t);
    let count = v.len();
    let inside = (0..count).all(|i| {
        let (pi, pj) = (v[i], v[(i + 1) % count]);
        (pt - pi).dot(n.cross(pj - pi)) >= 0.0
    });
    inside.then_some(t)
}

const U32: f32 = f32::EPSILON * 0.5;

fn gamma32(n: u32) -> f32 {
    let nu = n as f32 * U32;
    nu / (1.0 - nu)
}

fn ray32(ray: &Ray) -> (Vec3f, Vec3f) {
    (ray.origin.as_vec3(), ray.direction.as_vec3())
}

pub fn sphere_roots_f32(ray: &Ray, sphere: &Sphere) -> Option<(f32, f32)> {
    let (origin, d) = ray32(ray);
    let radius = sphere.radius as f32;
    let f = origin - sphere.center.as_vec3();
    let a = d.dot(d);
    let b = d.dot(f);
    let c = f.dot(f) - radius * radius;
    let distance = (f - (b / a) * d).length();
    let delta = (radius + distance) * (radius - distance);
    if delta < 0.0 {
        return None;
    }
    let root = (a * delta).sqrt();
    let q = -(b + root.copysign(b));
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

pub fn sphere_t_min_f32(ray: &Ray, sphere: &Sphere) -> f32 {
    let f = ray.origin.as_vec3() - sphere.center.as_vec3();
    8.0 * U32 * (f.length() + sphere.radius as f32)
}

pub fn intersect_sphere_f32(ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
    let (t0, t1) = sphere_roots_f32(ray, sphere)?;
    let t_min = sphere_t_min_f32(ray, sphere);
    [t0, t1]
        .into_iter()
        .find(|&t| t > t_min && f64::from(t) < t_max)
        .map(f64::from)
}

pub fn sphere_roots_naive_f32(ray: &Ray, sphere: &Sphere) -> Option<(f32, f32)> {
    let (origin, d) = ray32(ray);
    let f = origin - sphere.center.as_vec3();
    let radius = sphere.radius as f32;
    let a = d.dot(d);
    let b = 2.0 * d.dot(f);
    let c = f.dot(f) - radius * radius;
    let discriminant = b * b - 4.0 * a * c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    Some(((-b - root) / (2.0 * a), (-b + root) / (2.0 * a)))
}

pub fn intersect_sphere_naive_f32(
    ray: &Ray,
    sphere: &Sphere,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let (t0, t1) = sphere_roots_naive_f32(ray, sphere)?;
    [t0, t1]
        .into_iter()
        .map(f64::from)
        .find(|&t| t > t_min && t < t_max)
}

fn permute32(v: Vec3f, x: usize, y: usize, z: usize) -> Vec3f {
    Vec3f::new(v[x], v[y], v[z])
}

pub fn intersect_triangle_f32(
    ray: &Ray,
    triangle: [Vec3; 3],
    t_max: f64,
) -> Option<(f64, [f64; 3])> {
    let (origin, direction) = ray32(ray);
    let kz = max_axis(direction.as_dvec3());
    let kx = (kz + 1) % 3;
    let ky = (kx + 1) % 3;
    let d = permute32(direction, kx, ky, kz);
    let mut p0 = permute32(triangle[0].as_vec3() - origin, kx, ky, kz);
    let mut p1 = permute32(triangle[1].as_vec3() - origin, kx, ky, kz);
    let mut p2 = permute32(triangle[2].as_vec3() - origin, kx, ky, kz);
    let shear_x = -d.x / d.z;
    let shear_y = -d.y / d.z;
    let shear_z = 1.0 / d.z;
    for p in [&mut p0, &mut p1, &mut p2] {
        p.x += shear_x * p.z;
        p.y += shear_y * p.z;
    }
    let e0 = p1.x * p2.y - p1.y * p2.x;
    let e1 = p2.x * p0.y - p2.y * p0.x;
    let e2 = p0.x * p1.y - p0.y * p1.x;
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    p0.z *= shear_z;
    p1.z *= shear_z;
    p2.z *= shear_z;
    let t_scaled = e0 * p0.z + e1 * p1.z + e2 * p2.z;
    let (t_scaled64, det64) = (f64::from(t_scaled), f64::from(det));
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled64 < t_max * det64) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled64 > t_max * det64) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    let max_z = Vec3f::new(p0.z, p1.z, p2.z).abs().max_element();
    let max_x = Vec3f::new(p0.x, p1.x, p2.x).abs().max_element();
    let max_y = Vec3f::new(p0.y, p1.y, p2.y).abs().max_element();
    let delta_z = gamma32(3) * max_z;
    let delta_x = gamma32(5) * (max_x + max_z);
    let delta_y = gamma32(5) * (max_y + max_z);
    let delta_e = 2.0 * (gamma32(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
    let max_e = Vec3f::new(e0, e1, e2).abs().max_element();
    let delta_t =
        3.0 * (gamma32(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) * inv_det.abs();
    if t.is_nan() || t <= delta_t {
        return None;
    }
    Some((
        f64::from(t),
        [
            f64::from(e0 * inv_det),
            f64::from(e1 * inv_det),
            f64::from(e2 * inv_det),
        ],
    ))
}

pub fn intersect_polygon_f32(ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<PolygonHit> {
    let mut best: Option<PolygonHit> = None;
    for fan in 0..polygon.fan_len() {
        let limit = best.map_or(t_max, |b| b.t);
        if let Some((t, barycentric)) =
            intersect_triangle_f32(ray, polygon.fan_triangle(fan), limit)
        {
            best = Some(PolygonHit {
                t,
                fan,
                barycentric,
            });
        }
    }
    best
}

pub fn intersect_polygon_naive_f32(
    ray: &Ray,
    polygon: &Polygon,
    t_min: f64,
    t_max: f64,
) -> Option<f64> {
    let (origin, d) = ray32(ray);
    let vertices: Vec<Vec3f> = polygon.vertices.iter().map(|v| v.as_vec3()).collect();
    let n = (vertices[1] - vertices[0]).cross(vertices[2] - vertices[0]);
    let d_dot_n = d.dot(n);
    if f64::from(d_dot_n.abs()) < NAIVE_PARALLEL_EPSILON {
        return None;
    }
    let t = (vertices[0] - origin).dot(n) / d_dot_n;
    let t64 = f64::from(t);
    if !(t64 > t_min && t64 < t_max) {
        return None;
    }
    let pt = origin + t * d;
    let count = vertices.len();
    let inside = (0..count).all(|i| {
        let (pi, pj) = (vertices[i], vertices[(i + 1) % count]);
        (pt - pi).dot(n.cross(pj - pi)) >= 0.0
    });
    inside.then_some(t64)
}
