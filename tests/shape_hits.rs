//! Every hit a shape's test reports is a point of the ray and of the shape, within the error
//! bound the hit point comes with, for random rays and shapes made to be hard: flat and
//! needle-thin cones, long thin tubes, tiny and huge spheres, slivers of triangles, shapes
//! far from the origin. And scenes of such shapes look the same with each search
//! (`--accel none`, `spheres`, `bvh`).
//!
//! The distances are measured by formulas of their own (the point's distance from the ray's
//! line; from the sphere, the tube, the cone's slanted line in the plane through the axis,
//! the polygon's plane), not by the kernels under test.

mod same_picture;

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use whitted::geometry::{Cone, Cylinder, Polygon, Shape, Sphere};
use whitted::ground::math::Vec3;
use whitted::ground::ray::Ray;
use whitted::stages::choice::KernelChoice;

/// Distance from `p` to the line of `ray`.
fn off_ray(p: Vec3, ray: &Ray) -> f64 {
    let f = p - ray.origin;
    (f - f.dot(ray.direction) * ray.direction).length()
}

/// Distance from the point `(x, y)` to the segment from `a` to `b`, in a plane.
fn to_segment(x: f64, y: f64, a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let s = (((x - a.0) * dx + (y - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (x - a.0 - s * dx).hypot(y - a.1 - s * dy)
}

/// Distance from `p` to the surface of an axial shape: radius `rb` at the base `base`,
/// `rt` at `base + h·axis`, with its end discs when `capped`; measured in the plane through
/// the axis and `p`, where the wall is a segment and each cap another.
fn to_axial(p: Vec3, base: Vec3, axis: Vec3, h: f64, (rb, rt): (f64, f64), capped: bool) -> f64 {
    let f = p - base;
    let z = f.dot(axis);
    let rho = (f - z * axis).length();
    let wall = to_segment(rho, z, (rb, 0.0), (rt, h));
    if !capped {
        return wall;
    }
    let caps = to_segment(rho, z, (0.0, 0.0), (rb, 0.0)).min(to_segment(rho, z, (0.0, h), (rt, h)));
    wall.min(caps)
}

/// Distance from `p` to the shape.
fn to_shape(p: Vec3, shape: &Shape) -> f64 {
    match shape {
        Shape::Sphere(s) => ((p - s.center).length() - s.radius).abs(),
        Shape::Cylinder(c) => to_axial(
            p,
            c.frame.base,
            c.frame.axis,
            c.height,
            (c.radius, c.radius),
            c.capped,
        ),
        Shape::Cone(c) => to_axial(
            p,
            c.frame.base,
            c.frame.axis,
            c.height,
            (c.base_radius, c.top_radius),
            c.capped,
        ),
        Shape::Polygon(poly) => {
            // The plane, and the outline's edges in it (inside: 0 beyond the plane).
            let n = poly.normal;
            let plane = (p - poly.vertices[0]).dot(n).abs();
            let k = poly.vertices.len();
            let inside = (0..k).all(|i| {
                let (a, b) = (poly.vertices[i], poly.vertices[(i + 1) % k]);
                (b - a).cross(p - a).dot(n) >= -1e-9 * (b - a).length() * (p - a).length()
            });
            let edge = (0..k)
                .map(|i| {
                    let (a, b) = (poly.vertices[i], poly.vertices[(i + 1) % k]);
                    let s = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                    (p - a - s * (b - a)).length()
                })
                .fold(f64::INFINITY, f64::min);
            if inside {
                plane
            } else {
                edge
            }
        }
        Shape::Triangle(t) => {
            let poly = Polygon::new(t.vertices.to_vec(), None).expect("a triangle");
            to_shape(p, &Shape::Polygon(poly))
        }
    }
}

/// A size of the problem, for the rounding allowed beyond the hit's own bound: the
/// magnitudes of the ray's origin, the hit point and the shape.
fn scale(ray: &Ray, p: Vec3, shape: &Shape) -> f64 {
    let b = shape.bounds();
    ray.origin.abs().max_element()
        + p.abs().max_element()
        + b.magnitude()
        + (b.max - b.min).length()
}

/// The checks on one ray: each hit (by the robust kernels) on the ray and on the shape.
fn check_hit(shape: &Shape, ray: &Ray) -> Result<(), TestCaseError> {
    let Some(hit) = KernelChoice::Robust.intersect(shape, ray, f64::INFINITY) else {
        return Ok(());
    };
    prop_assert!(hit.t.is_finite() && hit.t > 0.0, "t = {}", hit.t);
    let (p, error) = shape.hit_point(ray, &hit);
    let allowed = 4.0 * error.length() + 1e-12 * scale(ray, p, shape);
    let (from_ray, from_shape) = (off_ray(p, ray), to_shape(p, shape));
    prop_assert!(
        from_ray <= allowed,
        "{shape:?}\n{ray:?}: the hit at t = {} is {from_ray:e} off the ray (allowed {allowed:e})",
        hit.t
    );
    prop_assert!(
        from_shape <= allowed,
        "{shape:?}\n{ray:?}: the hit at t = {} is {from_shape:e} off the shape (allowed {allowed:e})",
        hit.t
    );
    Ok(())
}

/// `cases` cases from a fixed seed, nothing written to disk: every run tries the same rays.
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64).prop_filter_map("a direction", |(x, y, z)| {
        Vec3::new(x, y, z).try_normalize()
    })
}

/// A magnitude from `10^lo` to `10^hi`, spread evenly in its exponent.
fn magnitude(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e: f64| 10f64.powf(e))
}

/// Shapes made to be hard: of every size from 10⁻⁶ to 10⁴, at up to 10⁶ from the origin,
/// flat and needle cones, long tubes, capped and open.
fn shape() -> impl Strategy<Value = Shape> {
    let centre = || (unit(), magnitude(-3.0, 6.0)).prop_map(|(d, r)| d * r);
    let sphere = (centre(), magnitude(-6.0, 4.0))
        .prop_map(|(center, radius)| Shape::Sphere(Sphere { center, radius }));
    let cylinder = (
        centre(),
        unit(),
        magnitude(-6.0, 4.0),
        magnitude(-5.0, 3.0),
        any::<bool>(),
    )
        .prop_map(|(base, axis, length, radius, capped)| {
            let c = Cylinder::new(base, base + length * axis, radius).expect("a cylinder");
            Shape::Cylinder(if capped { c.with_caps() } else { c })
        });
    // Flat cones (heights down to 10⁻¹⁰ of their radius) as often as the others.
    let cone = (
        centre(),
        unit(),
        prop_oneof![magnitude(-10.0, -5.0), magnitude(-3.0, 4.0)],
        magnitude(-5.0, 3.0),
        prop_oneof![Just(0.0), 0.0..1.0f64],
        any::<bool>(),
    )
        .prop_map(|(base, axis, height, radius, top, capped)| {
            let c = Cone::new(base, radius, base + height * axis, radius * top).expect("a cone");
            Shape::Cone(if capped { c.with_caps() } else { c })
        });
    let triangle = (
        centre(),
        unit(),
        unit(),
        magnitude(-6.0, 4.0),
        magnitude(-6.0, 0.0),
    )
        .prop_filter_map("a triangle", |(c, u, w, size, thin)| {
            let v = u.cross(w).try_normalize()?.cross(u);
            let vertices = [c, c + size * u, c + size * (0.5 * u + thin * v)];
            whitted::geometry::Triangle::new(vertices, None, None)
                .ok()
                .map(Shape::Triangle)
        });
    prop_oneof![sphere, cylinder, cone, triangle]
}

/// A ray from around the shape towards a point near it, and rays grazing it: aimed at
/// points of the shape's box, some of them a little beyond it.
fn ray_at(shape: &Shape, (from, distance): (Vec3, f64), aim: (f64, f64, f64)) -> Option<Ray> {
    let b = shape.bounds();
    let size = (b.max - b.min).length().max(1e-300);
    let middle = 0.5 * (b.min + b.max);
    let target = middle + 0.6 * (b.max - b.min) * Vec3::new(aim.0, aim.1, aim.2);
    let origin = middle + from * size * distance;
    (target - origin)
        .try_normalize()
        .map(|d| Ray::new(origin, d))
}

proptest! {
    #![proptest_config(config(3000))]

    #[test]
    fn every_hit_is_on_the_ray_and_on_the_shape(
        shape in shape(),
        from in (unit(), magnitude(0.0, 3.0)),
        aim in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
    ) {
        if let Some(ray) = ray_at(&shape, from, aim) {
            check_hit(&shape, &ray)?;
        }
    }
}

/// A ray through the point at angle `phi` and height `z` (a fraction of the axis) of an
/// axial shape's wall, in the plane that touches the wall there (`slant` mixes the direction
/// round the axis with the one along the wall), starting `distance` sizes away: a tangent ray.
fn tangent_ray(shape: &Shape, phi: f64, z: f64, slant: f64, distance: f64) -> Option<Ray> {
    let (frame, h, rb, rt) = match shape {
        Shape::Cylinder(c) => (c.frame, c.height, c.radius, c.radius),
        Shape::Cone(c) => (c.frame, c.height, c.base_radius, c.top_radius),
        _ => return None,
    };
    let radial = phi.cos() * frame.u + phi.sin() * frame.v;
    let around = frame.axis.cross(radial);
    let height = z * h;
    let point = frame.base + height * frame.axis + (rb + (rt - rb) * z) * radial;
    let along = ((rt - rb) * radial + h * frame.axis).normalize();
    let direction = (slant.cos() * around + slant.sin() * along).normalize();
    let size = h.hypot(rb);
    Some(Ray::new(point - distance * size * direction, direction))
}

proptest! {
    #![proptest_config(config(2000))]

    #[test]
    fn every_hit_of_a_tangent_ray_is_on_the_ray_and_on_the_shape(
        shape in shape(),
        phi in 0.0..std::f64::consts::TAU,
        z in 0.0..1.0f64,
        slant in -1.5..1.5f64,
        distance in magnitude(-2.0, 2.0),
    ) {
        if let Some(ray) = tangent_ray(&shape, phi, z, slant, distance) {
            check_hit(&shape, &ray)?;
        }
    }
}

/// The tangent rays of the report: a ray that touches a long cone's wall, along the wall
/// partly, is a hit at the point it touches, whatever the cone's length (lengths 10, 50,
/// 100, 1000 gave hit, miss, hit, miss).
#[test]
fn a_ray_tangent_to_a_long_cone_touches_it() {
    let mut lost = Vec::new();
    for length in [10.0, 50.0, 100.0, 1000.0, 1e4] {
        let cone = Cone::new(Vec3::ZERO, 1.0, Vec3::new(0.0, 0.0, length), 0.25).expect("a cone");
        let shape = Shape::Cone(cone);
        for (phi, z, slant) in [
            (0.3, 0.1, 0.6),
            (1.7, 0.02, 1.2),
            (4.0, 0.9, -0.8),
            (2.5, 0.5, 0.3),
        ] {
            let ray = tangent_ray(&shape, phi, z, slant, 3.0).expect("a ray");
            let touch = 3.0 * length.hypot(1.0);
            match KernelChoice::Robust.intersect(&shape, &ray, f64::INFINITY) {
                Some(hit) if (hit.t - touch).abs() <= 1e-6 * touch => {
                    check_hit(&shape, &ray).unwrap();
                }
                other => lost.push((length, phi, z, slant, other.map(|h| h.t))),
            }
        }
    }
    assert!(
        lost.is_empty(),
        "tangent rays lost (length, φ, z, slant, t): {lost:?}"
    );
}

/// The flat cone of the report: radius 1, height 10⁻⁸, pointed; no hit off the cone, and
/// the same picture with every search.
#[test]
fn a_flat_cone_is_hit_on_the_cone_only() {
    let cone =
        Shape::Cone(Cone::new(Vec3::ZERO, 1.0, Vec3::new(0.0, 1e-8, 0.0), 0.0).expect("a cone"));
    let mut rng = whitted::ground::rng::Rng::new(11);
    for _ in 0..20_000 {
        let origin = rng.unit_vector() * 5.0;
        let target = Vec3::new(
            rng.range(-1.2, 1.2),
            rng.range(-1e-7, 1e-7),
            rng.range(-1.2, 1.2),
        );
        let ray = Ray::new(origin, (target - origin).normalize());
        check_hit(&cone, &ray).unwrap();
    }
    let scene = same_picture::generated(
        [0.3, 3.0, -4.0],
        [0.0, 0.0, 0.0],
        &[
            r#"{"cone": {"base": [0, 0, 0], "base_radius": 1, "top": [0, 1e-8, 0], "top_radius": 0}, "material": "red"}"#.to_string(),
            same_picture::sphere([0.0, -1.0, 0.0], 0.5, "mirror"),
        ],
    );
    same_picture::assert_same(
        "a flat cone",
        &scene.with_size(16, 16),
        &[KernelChoice::Robust],
    );
}

/// Scenes of random hard shapes: the three searches give the same picture, bit for bit.
#[test]
fn scenes_of_hard_shapes_look_the_same_with_every_search() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = proptest::collection::vec(shape(), 3..8);
    let materials = ["red", "blue", "mirror", "glass"];
    for trial in 0..24 {
        let shapes = strategy.new_tree(&mut runner).expect("shapes").current();
        let objects: Vec<String> = shapes
            .iter()
            .enumerate()
            .map(|(i, s)| json_object(s, materials[i % materials.len()]))
            .collect();
        // The camera looks at the first shape from a few of its sizes away.
        let b = shapes[0].bounds();
        let middle = 0.5 * (b.min + b.max);
        let size = (b.max - b.min).length();
        let eye = middle + Vec3::new(0.3, 0.5, -2.5) * size;
        let scene = same_picture::generated(eye.to_array(), middle.to_array(), &objects);
        same_picture::assert_same(
            &format!("scene {trial}"),
            &scene.with_size(12, 12),
            &[KernelChoice::Robust],
        );
    }
}

/// The shape as a scene file's object.
fn json_object(shape: &Shape, material: &str) -> String {
    let body = match shape {
        Shape::Sphere(s) => format!(
            r#""sphere": {{"center": {:?}, "radius": {:?}}}"#,
            s.center.to_array(),
            s.radius
        ),
        Shape::Cylinder(c) => format!(
            r#""cylinder": {{"base": {:?}, "top": {:?}, "radius": {:?}, "capped": {}}}"#,
            c.frame.base.to_array(),
            c.top().to_array(),
            c.radius,
            c.capped
        ),
        Shape::Cone(c) => format!(
            r#""cone": {{"base": {:?}, "base_radius": {:?}, "top": {:?}, "top_radius": {:?}, "capped": {}}}"#,
            c.frame.base.to_array(),
            c.base_radius,
            c.top().to_array(),
            c.top_radius,
            c.capped
        ),
        Shape::Triangle(t) => format!(
            r#""triangle": {{"vertices": {:?}}}"#,
            t.vertices.map(|v| v.to_array())
        ),
        Shape::Polygon(p) => format!(
            r#""polygon": {{"vertices": {:?}}}"#,
            p.vertices.iter().map(|v| v.to_array()).collect::<Vec<_>>()
        ),
    };
    format!(r#"{{{body}, "material": "{material}"}}"#)
}
