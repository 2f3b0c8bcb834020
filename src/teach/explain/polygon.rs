//! The polygon stage (`--stage polygon`): the ray-polygon test with one polygon, the
//! intersection with its plane (slide 18), then the side of every edge (slides 19-20), all
//! with the lecture's un-normalised plane normal `np`; a concave polygon's crossings test is
//! in [`super::crossings`]. Lesson
//! `03-ray-polygon-intersection.md` goes with it; the closest hit is in [`super::hit`].

use crate::ground::ray::Ray;

use super::format::{num, signed_term, values, vec3};
use super::formulas::{formula, Formula};
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    pub(super) fn polygon_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        p: &crate::geometry::Polygon,
        traced: Option<f64>,
    ) {
        if !p.convex {
            self.concave_polygon_test(at, name, ray, p, traced);
            return;
        }
        let (e, d) = (ray.origin, ray.direction);
        let np = p.lecture_normal();
        let dn = d.dot(np);
        let fnormal = formula("polygon.normal");
        let fplane = formula("polygon.plane");
        let mut calcs = vec![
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
        let mut inside_all = false;
        let verdict;
        if dn == 0.0 {
            verdict = "d · np = 0: the ray is parallel to the plane: no hit".to_string();
        } else {
            let t = (p.vertices[0] - e).dot(np) / dn;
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
            if t <= 0.0 || traced.is_none() && t.abs() < 1e-9 {
                verdict = if t <= 0.0 {
                    format!(
                        "t = {} ≤ 0: the plane is behind the ray's origin: no hit",
                        num(t)
                    )
                } else {
                    "t ≈ 0: the ray starts on this polygon: no hit".to_string()
                };
            } else {
                let pt = e + t * d;
                calcs.push(calc(
                    fplane,
                    fplane.line("pt = "),
                    format!("{} + {}·{}", vec3(e), signed_term(t), vec3(d)),
                    vec3(pt),
                    values(pt),
                ));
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
                inside_all = outside.is_none();
                verdict = match outside {
                    None => format!("inside every edge: hit at t = {}", num(t)),
                    Some(i) => format!("outside edge {i}: no hit"),
                };
            }
        }
        let watertight = formula("polygon.watertight").source;
        let note = match (inside_all, traced) {
            (true, None) => Some(format!(
                "the tracer's watertight test ({watertight}) finds no hit here"
            )),
            (false, Some(t)) => Some(format!(
                "the tracer's watertight test ({watertight}) hits at t = {}",
                num(t)
            )),
            _ => None,
        };
        let step = self.push(
            at,
            Stage::Polygon,
            Some(fplane),
            format!("ray-polygon test with \"{name}\" (convex: the edge test)"),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}
