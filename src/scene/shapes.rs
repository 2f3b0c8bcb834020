//! Building the shapes beyond the lecture's sphere and polygon: triangles (with vertex
//! normals), cylinders and cones (open, or capped). Each value is checked as it is built, with the
//! JSON path of what is wrong.

use super::check::{Checker, MAX_COORDINATE};
use super::file::{ConeFile, CylinderFile, ObjectFile, TriangleFile};
use crate::geometry::{AxialError, Cone, Cylinder, Shape, Triangle, TriangleError};
use crate::ground::math::{Vec2, Vec3};

/// The shape of an object that has a `triangle`, `cylinder` or `cone` field.
pub(super) fn build_other(o: &ObjectFile, at: &str, check: &mut Checker) -> Option<Shape> {
    if let Some(t) = &o.triangle {
        build_triangle(t, at, check)
    } else if let Some(c) = &o.cylinder {
        build_cylinder(c, at, check)
    } else {
        o.cone.as_ref().and_then(|c| build_cone(c, at, check))
    }
}

fn build_triangle(t: &TriangleFile, at: &str, check: &mut Checker) -> Option<Shape> {
    let mut finite = true;
    for (k, v) in t.vertices.iter().enumerate() {
        finite &= check.finite(&format!("{at}.triangle.vertices[{k}]"), v);
    }
    for (k, n) in t.normals.iter().flatten().enumerate() {
        finite &= check.finite(&format!("{at}.triangle.normals[{k}]"), n);
    }
    for (k, uv) in t.uv.iter().flatten().enumerate() {
        finite &= check.finite(&format!("{at}.triangle.uv[{k}]"), uv);
    }
    if !finite {
        return None;
    }
    let normals = t.normals.map(|n| n.map(Vec3::from_array));
    let uvs = t.uv.map(|uv| uv.map(|[u, v]| Vec2::new(u, v)));
    match Triangle::new(t.vertices.map(Vec3::from_array), normals, uvs) {
        Ok(triangle) => Some(Shape::Triangle(triangle)),
        Err(why) => {
            let path = match why {
                TriangleError::Degenerate => format!("{at}.triangle.vertices"),
                TriangleError::BadNormal(k) => format!("{at}.triangle.normals[{k}]"),
            };
            check.fail(path, why.to_string());
            None
        }
    }
}

/// A radius in `0 < r ≤` [`MAX_COORDINATE`] (or `0 ≤ r` where `zero` is allowed).
fn radius_ok(check: &mut Checker, path: String, r: f64, zero: bool) -> bool {
    let low_ok = if zero { r >= 0.0 } else { r > 0.0 };
    let ok = low_ok && r.is_finite() && r <= MAX_COORDINATE;
    if !ok {
        let low = if zero { "0 ≤" } else { "0 <" };
        check.fail(
            path,
            format!("{r} is not a valid radius; expected {low} radius ≤ {MAX_COORDINATE:e}"),
        );
    }
    ok
}

fn no_axis(check: &mut Checker, at: &str, kind: &str, why: AxialError) {
    check.fail(
        format!("{at}.{kind}.top"),
        format!("{why}; expected top ≠ base"),
    );
}

fn build_cylinder(c: &CylinderFile, at: &str, check: &mut Checker) -> Option<Shape> {
    let ends = check.finite(&format!("{at}.cylinder.base"), &c.base)
        & check.finite(&format!("{at}.cylinder.top"), &c.top);
    let radius = radius_ok(check, format!("{at}.cylinder.radius"), c.radius, false);
    if !(ends && radius) {
        return None;
    }
    match Cylinder::new(Vec3::from_array(c.base), Vec3::from_array(c.top), c.radius) {
        Ok(cylinder) if c.capped => Some(Shape::Cylinder(cylinder.with_caps())),
        Ok(cylinder) => Some(Shape::Cylinder(cylinder)),
        Err(why) => {
            no_axis(check, at, "cylinder", why);
            None
        }
    }
}

fn build_cone(c: &ConeFile, at: &str, check: &mut Checker) -> Option<Shape> {
    let ends = check.finite(&format!("{at}.cone.base"), &c.base)
        & check.finite(&format!("{at}.cone.top"), &c.top);
    let radii = radius_ok(check, format!("{at}.cone.base_radius"), c.base_radius, true)
        & radius_ok(check, format!("{at}.cone.top_radius"), c.top_radius, true);
    if !(ends && radii) {
        return None;
    }
    if c.base_radius == 0.0 && c.top_radius == 0.0 {
        check.fail(
            format!("{at}.cone.base_radius"),
            "both radii are 0: the cone is a line; expected at least one radius > 0",
        );
        return None;
    }
    match Cone::new(
        Vec3::from_array(c.base),
        c.base_radius,
        Vec3::from_array(c.top),
        c.top_radius,
    ) {
        Ok(cone) if c.capped => Some(Shape::Cone(cone.with_caps())),
        Ok(cone) => Some(Shape::Cone(cone)),
        Err(why) => {
            no_axis(check, at, "cone", why);
            None
        }
    }
}
