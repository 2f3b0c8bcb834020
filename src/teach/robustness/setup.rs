//! Scene pieces that checks of more than one family build: a ray through a point, a floor
//! square, and a random tilted quadrilateral.

use crate::geometry::{Polygon, Shape};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::ground::rng::Rng;

/// The ray from `origin` through `target`.
pub(super) fn ray_through(origin: Vec3, target: Vec3) -> Ray {
    Ray::new(origin, (target - origin).normalize())
}

/// A square floor of side `2·half` in the plane `y = centre.y`, facing up.
pub(super) fn floor(centre: Vec3, half: f64) -> Shape {
    Shape::Polygon(Polygon::new(floor_vertices(centre, half), None).expect("a square is a polygon"))
}

/// The corners of [`floor`], in the order that makes it face up (`+y`).
pub(super) fn floor_vertices(centre: Vec3, half: f64) -> Vec<Vec3> {
    let (x, y, z) = (centre.x, centre.y, centre.z);
    vec![
        Vec3::new(x - half, y, z + half),
        Vec3::new(x + half, y, z + half),
        Vec3::new(x + half, y, z - half),
        Vec3::new(x - half, y, z - half),
    ]
}

/// A random planar quadrilateral with a non-axis normal, of size `size` around `centre`.
pub(super) fn tilted_quad(rng: &mut Rng, centre: Vec3, size: f64) -> Option<Polygon> {
    let n = rng.unit_vector();
    let u = rng.perpendicular(n);
    let v = n.cross(u);
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let vertices = corners
        .iter()
        .map(|&(a, b)| centre + size * (a * rng.range(0.6, 1.0) * u + b * rng.range(0.6, 1.0) * v))
        .collect();
    Polygon::new(vertices, None).ok()
}
