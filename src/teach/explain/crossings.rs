//! The concave polygon's test (`--stage polygon`): the hit on the polygon's plane as for
//! any polygon's plane (slide 18), then Haines' crossings test instead of the lecture's
//! edge test, which holds only for convex polygons (Haines, "Point in Polygon Strategies",
//! Graphics Gems IV). The step's title says which test ran.

use crate::geometry::crossings::crossings;
use crate::geometry::polygon::dominant_plane;
use crate::geometry::Polygon;
use crate::ground::math::Vec2;
use crate::ground::ray::Ray;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

/// The axis names, for saying onto which plane the polygon is projected.
const AXES: [&str; 3] = ["x", "y", "z"];

impl Walker<'_> {
    pub(super) fn concave_polygon_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        p: &Polygon,
        traced: Option<f64>,
    ) {
        let (e, d) = (ray.origin, ray.direction);
        let np = p.lecture_normal();
        let dn = d.dot(np);
        let fnormal = formula("polygon.normal");
        let fplane = formula("polygon.plane");
        let fcross = formula("polygon.crossings");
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
        let mut lecture_hit = false;
        let verdict = if dn == 0.0 {
            "d · np = 0: the ray is parallel to the plane: no hit".to_string()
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
            if t <= 0.0 {
                format!(
                    "t = {} ≤ 0: the plane is behind the ray's origin: no hit",
                    num(t)
                )
            } else {
                let pt = e + t * d;
                calcs.push(calc(
                    fplane,
                    fplane.line("pt = "),
                    format!("{} + {}·{}", vec3(e), signed_term(t), vec3(d)),
                    vec3(pt),
                    values(pt),
                ));
                let (i, j) = dominant_plane(np);
                let dropped = 3 - i - j;
                let points: Vec<Vec2> = p.vertices.iter().map(|v| Vec2::new(v[i], v[j])).collect();
                let q = Vec2::new(pt[i], pt[j]);
                calcs.push(calc(
                    fcross,
                    fcross.line("project "),
                    format!(
                        "np is largest along {}: (u, v) = ({}, {})",
                        AXES[dropped], AXES[i], AXES[j]
                    ),
                    format!("pt → ({}, {})", num(q.x), num(q.y)),
                    vec![q.x, q.y],
                ));
                let count = points.len();
                for k in 0..count {
                    let from = (k + count - 1) % count;
                    let (a, b) = (points[from], points[k]);
                    if (a.y >= q.y) != (b.y >= q.y) {
                        let u = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
                        let crossed = if u > q.x {
                            format!("crossed at u = {} > {}", num(u), num(q.x))
                        } else {
                            format!("not crossed: u = {} ≤ {}", num(u), num(q.x))
                        };
                        calcs.push(calc(
                            fcross,
                            fcross.line("edge "),
                            format!("edge p{from} → p{k} spans v = {}", num(q.y)),
                            crossed,
                            vec![u],
                        ));
                    }
                }
                let crossed = crossings(&points, q);
                lecture_hit = crossed % 2 == 1;
                calcs.push(calc(
                    fcross,
                    fcross.line("inside "),
                    format!("{crossed} edges crossed"),
                    if lecture_hit {
                        "odd: inside"
                    } else {
                        "even: outside"
                    }
                    .to_string(),
                    vec![crossed as f64],
                ));
                if lecture_hit {
                    format!("inside the outline: hit at t = {}", num(t))
                } else {
                    "outside the outline: no hit".to_string()
                }
            }
        };
        let note = match (lecture_hit, traced) {
            (true, None) => {
                Some("the tracer's crossings test in the ray's frame finds no hit here".to_string())
            }
            (false, Some(t)) => Some(format!(
                "the tracer's crossings test in the ray's frame hits at t = {}",
                num(t)
            )),
            _ => None,
        };
        let step = self.push(
            at,
            Stage::Polygon,
            Some(fcross),
            format!("ray-polygon test with \"{name}\" (concave: the crossings test)"),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}
