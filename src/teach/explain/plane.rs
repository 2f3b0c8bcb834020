//! The polygon's plane (`--stage polygon`), the first half of both polygon tests: the
//! lecture's un-normalised normal `np`, `d · np`, and where the ray meets the plane
//! (slide 18). The convex polygon's edge test ([`super::polygon`]) and the concave
//! polygon's crossings test ([`super::crossings`]) then ask whether that point is inside.

use crate::geometry::Polygon;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};

/// The verdict on a ray parallel to the polygon's plane.
pub(super) const PARALLEL: &str = "d · np = 0: the ray is parallel to the plane: no hit";

/// The verdict on a plane met at `t ≤ 0`.
pub(super) fn behind(t: f64) -> String {
    format!(
        "t = {} ≤ 0: the plane is behind the ray's origin: no hit",
        num(t)
    )
}

/// The normal `np` of `p`'s plane, from its first three vertices, and `d · np`, with their
/// calculations.
///
/// ```text
/// np = (p1 − p0) × (p2 − p0)
/// ```
pub(super) fn normal_calcs(p: &Polygon, d: Vec3) -> (Vec3, f64, Vec<Calc>) {
    let np = p.lecture_normal();
    let dn = d.dot(np);
    let fnormal = formula("polygon.normal");
    let fplane = formula("polygon.plane");
    let calcs = vec![
        calc(
            fnormal,
            fnormal.text,
            format!(
                "({} − {}) × ({} − {})",
                vec3(p.vertices[1]),
                vec3(p.vertices[0]),
                vec3(p.vertices[2]),
                vec3(p.vertices[0])
            ),
            vec3(np),
            values(np),
        ),
        calc(
            fplane,
            fplane.line("d · np"),
            format!("{} · {}", vec3(d), vec3(np)),
            num(dn),
            vec![dn],
        ),
    ];
    (np, dn, calcs)
}

/// Where the ray from `e` meets the plane of `p` (normal `np`, `dn` = `d · np`), its
/// calculation added to `calcs`; `None` when the ray is parallel to the plane.
///
/// ```text
/// t = ((p0 − e) · np) / (d · np)
/// ```
pub(super) fn plane_t(
    calcs: &mut Vec<Calc>,
    p: &Polygon,
    e: Vec3,
    np: Vec3,
    dn: f64,
) -> Option<f64> {
    if dn == 0.0 {
        return None;
    }
    let t = (p.vertices[0] - e).dot(np) / dn;
    let fplane = formula("polygon.plane");
    calcs.push(calc(
        fplane,
        fplane.line("t = "),
        format!(
            "(({} − {}) · {}) / {}",
            vec3(p.vertices[0]),
            vec3(e),
            vec3(np),
            signed_term(dn)
        ),
        num(t),
        vec![t],
    ));
    Some(t)
}

/// The point of `ray` at `t`, its calculation added to `calcs`.
///
/// ```text
/// pt = e + t d
/// ```
pub(super) fn plane_point(calcs: &mut Vec<Calc>, ray: &Ray, t: f64) -> Vec3 {
    let (e, d) = (ray.origin, ray.direction);
    let pt = e + t * d;
    let fplane = formula("polygon.plane");
    calcs.push(calc(
        fplane,
        fplane.line("pt = "),
        format!("{} + {}·{}", vec3(e), signed_term(t), vec3(d)),
        vec3(pt),
        values(pt),
    ));
    pt
}
