//! The polygon stage (`--stage polygon`): the ray-polygon test with one polygon, the
//! intersection with its plane (slide 18), then the side of every edge (slides 19-20), all
//! with the lecture's un-normalised plane normal `np` (the plane's part is in
//! [`super::plane`]); a concave polygon's crossings test is in [`super::crossings`]. Lesson
//! `03-ray-polygon-intersection.md` goes with it; the closest hit is in [`super::hit`].

use crate::geometry::Polygon;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

use super::format::{num, values, vec3};
use super::formulas::{formula, Formula};
use super::plane::{behind, normal_calcs, plane_point, plane_t, PARALLEL};
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The ray-polygon test with polygon `name`: the lecture's edge test for a convex
    /// polygon, the crossings test for a concave one; `traced` is the tracer's `t`.
    pub(super) fn polygon_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        p: &Polygon,
        traced: Option<f64>,
    ) {
        if !p.convex {
            self.concave_polygon_test(at, name, ray, p, traced);
            return;
        }
        let (np, dn, mut calcs) = normal_calcs(p, ray.direction);
        let (verdict, inside_all) = convex_verdict(&mut calcs, p, ray, np, dn, traced);
        let note = watertight_note(inside_all, traced);
        let step = self.push(
            at,
            Stage::Polygon,
            Some(formula("polygon.plane")),
            format!("ray-polygon test with \"{name}\" (convex: the edge test)"),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}

/// The lecture's verdict on the convex polygon `p` (normal `np`, `dn` = `d · np`), its
/// calculations added to `calcs`, and whether the plane's point is inside every edge.
fn convex_verdict(
    calcs: &mut Vec<Calc>,
    p: &Polygon,
    ray: &Ray,
    np: Vec3,
    dn: f64,
    traced: Option<f64>,
) -> (String, bool) {
    let Some(t) = plane_t(calcs, p, ray.origin, np, dn) else {
        return (PARALLEL.to_string(), false);
    };
    if t <= 0.0 {
        return (behind(t), false);
    }
    // A ray leaving this polygon's surface meets its plane again at rounding distance.
    if traced.is_none() && t.abs() < 1e-9 {
        return (
            "t ≈ 0: the ray starts on this polygon: no hit".to_string(),
            false,
        );
    }
    let pt = plane_point(calcs, ray, t);
    match outside_edge(calcs, p, np, pt) {
        None => (format!("inside every edge: hit at t = {}", num(t)), true),
        Some(i) => (format!("outside edge {i}: no hit"), false),
    }
}

/// The edge test of the point `pt` on the plane of `p` (normal `np`), every edge's
/// calculations added to `calcs`: the first edge `pt` is outside of, if any.
///
/// ```text
/// qi = np × (pi+1 − pi)
/// (pt − pi) · qi ≥ 0: inside edge i
/// ```
fn outside_edge(calcs: &mut Vec<Calc>, p: &Polygon, np: Vec3, pt: Vec3) -> Option<usize> {
    let fq = formula("polygon.edge_normal");
    let fside = formula("polygon.edge_test");
    let count = p.vertices.len();
    let mut outside = None;
    for i in 0..count {
        let j = (i + 1) % count;
        let (pi, pj) = (p.vertices[i], p.vertices[j]);
        let qi = np.cross(pj - pi);
        let side = (pt - pi).dot(qi);
        calcs.push(calc(
            fq,
            &Formula::for_edge(fq.text, i, j),
            format!("{} × ({} − {})", vec3(np), vec3(pj), vec3(pi)),
            vec3(qi),
            values(qi),
        ));
        calcs.push(calc(
            fside,
            &Formula::for_edge(fside.text, i, j),
            format!("({} − {}) · {}", vec3(pt), vec3(pi), vec3(qi)),
            format!(
                "{} {}",
                num(side),
                if side >= 0.0 {
                    "≥ 0: inside"
                } else {
                    "< 0: outside"
                }
            ),
            vec![side],
        ));
        if side < 0.0 && outside.is_none() {
            outside = Some(i);
        }
    }
    outside
}

/// Where the tracer's watertight test disagrees with the lecture's edge test: a note
/// saying what the tracer found.
fn watertight_note(inside_all: bool, traced: Option<f64>) -> Option<String> {
    let watertight = formula("polygon.watertight").source;
    match (inside_all, traced) {
        (true, None) => Some(format!(
            "the tracer's watertight test ({watertight}) finds no hit here"
        )),
        (false, Some(t)) => Some(format!(
            "the tracer's watertight test ({watertight}) hits at t = {}",
            num(t)
        )),
        _ => None,
    }
}
