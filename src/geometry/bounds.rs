//! The box around each shape, for the accelerators (`src/search/`): a search tests a shape
//! only when the ray meets a volume holding its box.
//!
//! A box must hold every point the shape's intersection test can report, so each one is
//! the exact box, widened by a bound on the rounding of the numbers it is made of, and
//! rounded one float outwards.

use super::cylinder::AxisFrame;
use crate::geometry::aabb::Aabb;
use crate::ground::math::{gamma, Vec3};

/// The box around an open cylinder or cone: the circle of radius `rb` around the base `b`
/// and the circle of radius `rt` around the top `b + h a`, both across the axis `a` of
/// `frame` (`rb = rt = R` for a cylinder).
///
/// ```text
/// a circle  c + r (cos θ u + sin θ v)  reaches  ci ± r wi  along axis i,  wi = √(ui² + vi²)
/// box = [min(b − rb w, top − rt w), max(b + rb w, top + rt w)]   grown by γ8 (|b| + rb + h)
/// ```
/// The surface is made of the segments joining the two circles; a box is convex, so the box
/// holding both circles holds them all. The growth is the rounding bound of a point put
/// back in world coordinates ([`AxisFrame::to_world`]): it covers every hit point the
/// tests compute. (The circle's extent, the maximum of `r (ui cos θ + vi sin θ)` over `θ`,
/// is a standard result; see pbrt-v4's cylinder bounds for the axis-aligned case.)
#[must_use]
pub fn axial_bounds(frame: &AxisFrame, height: f64, base_radius: f64, top_radius: f64) -> Aabb {
    let (u, v) = (frame.u, frame.v);
    let w = (u * u + v * v).to_array().map(f64::sqrt);
    let w = Vec3::from(w);
    let top = frame.base + height * frame.axis;
    let ends = Aabb {
        min: (frame.base - base_radius * w).min(top - top_radius * w),
        max: (frame.base + base_radius * w).max(top + top_radius * w),
    };
    let growth = gamma(8) * (frame.base.abs() + Vec3::splat(base_radius.max(top_radius) + height));
    Aabb {
        min: ends.min - growth,
        max: ends.max + growth,
    }
    .rounded_out()
}

/// The box around a sphere `(c, R)`: each coordinate of `c ± R` is rounded once, so one
/// float outwards holds the exact sphere.
///
/// ```text
/// [c − R, c + R]
/// ```
#[must_use]
pub fn sphere_bounds(center: Vec3, radius: f64) -> Aabb {
    Aabb {
        min: center - Vec3::splat(radius),
        max: center + Vec3::splat(radius),
    }
    .rounded_out()
}

/// The box around a polygon or triangle: its vertices' box, exact (no arithmetic).
///
/// ```text
/// [min over pi, max over pi]
/// ```
#[must_use]
pub fn vertex_bounds(vertices: &[Vec3]) -> Aabb {
    Aabb::around(vertices.iter().copied())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cone, Cylinder, Polygon, Shape, Sphere, Triangle};

    /// Points on a cylinder's or cone's surface, both ends and between, all round.
    fn surface_points(frame: &AxisFrame, height: f64, rb: f64, rt: f64) -> Vec<Vec3> {
        let mut points = Vec::new();
        for i in 0..=8 {
            let z = height * f64::from(i) / 8.0;
            let r = rb + (rt - rb) * f64::from(i) / 8.0;
            for k in 0..360 {
                let theta = f64::from(k).to_radians();
                let local = Vec3::new(r * theta.cos(), r * theta.sin(), z);
                points.push(frame.to_world(local).0);
            }
        }
        points
    }

    fn holds(b: &Aabb, p: Vec3) -> bool {
        p.cmpge(b.min).all() && p.cmple(b.max).all()
    }

    #[test]
    fn an_upright_cylinder_gets_its_exact_box() {
        let c = Cylinder::new(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 2.0, 7.0), 0.5).unwrap();
        let b = Shape::Cylinder(c).bounds();
        let expected = [0.5, 1.5, 3.0, 1.5, 2.5, 7.0];
        let got = [b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z];
        for (g, e) in got.iter().zip(expected) {
            assert!((g - e).abs() < 1e-14, "{got:?} against {expected:?}");
        }
        assert!(b.min.z < 3.0 && b.max.z > 7.0, "rounded outwards");
    }

    #[test]
    fn tilted_cylinders_and_cones_lie_inside_their_boxes_and_touch_them() {
        let axes = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(-0.3, 2.0, 0.1),
            Vec3::new(5.0, 0.0, -1e-3),
            Vec3::Y,
        ];
        for (i, axis) in axes.into_iter().enumerate() {
            let base = Vec3::new(-3.0, 1e3, 0.25) * (i as f64 + 1.0);
            let top = base + axis.normalize() * 2.5;
            let cylinder = Cylinder::new(base, top, 0.75).unwrap();
            let cone = Cone::new(base, 1.25, top, 0.25 * i as f64).unwrap();
            for (shape, (frame, h, rb, rt)) in [
                (
                    Shape::Cylinder(cylinder),
                    (cylinder.frame, cylinder.height, 0.75, 0.75),
                ),
                (
                    Shape::Cone(cone),
                    (cone.frame, cone.height, cone.base_radius, cone.top_radius),
                ),
            ] {
                let b = shape.bounds();
                let points = surface_points(&frame, h, rb, rt);
                assert!(points.iter().all(|&p| holds(&b, p)), "{shape:?}: {b:?}");
                // Tight: the sampled points come within 1° of arc of every face.
                let seen = Aabb::around(points.iter().copied());
                let slack = (b.extent() - seen.extent()).max_element();
                assert!(
                    slack < 2.0 * rb * (1.0 - 1f64.to_radians().cos()) + 1e-9,
                    "{slack}"
                );
            }
        }
    }

    #[test]
    fn spheres_polygons_and_triangles_lie_inside_their_boxes() {
        let s = Sphere {
            center: Vec3::new(0.1, -7.0, 1e6),
            radius: 0.3,
        };
        let b = Shape::Sphere(s).bounds();
        for d in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ] {
            assert!(holds(&b, s.center + s.radius * d));
        }
        assert!(b.extent().x < 0.6 + 1e-9);
        let vertices = vec![
            Vec3::new(0.0, 0.0, 0.1),
            Vec3::new(4.0, 0.0, 0.3),
            Vec3::new(1.0, 1.0, 0.15),
            Vec3::new(0.0, 4.0, 0.1),
        ];
        let concave = Polygon::with_concave(vertices.clone(), None).unwrap();
        assert!(!concave.convex);
        let b = Shape::Polygon(concave).bounds();
        assert!(vertices.iter().all(|&p| holds(&b, p)));
        assert!((b.extent() - Vec3::new(4.0, 4.0, 0.2)).abs().max_element() < 1e-12);
        let triangle = Triangle::new([vertices[0], vertices[1], vertices[3]], None, None).unwrap();
        let b = Shape::Triangle(triangle).bounds();
        assert!(vertices.iter().all(|&p| p == vertices[2] || holds(&b, p)));
        assert_eq!(b.min.z, 0.1);
    }
}
