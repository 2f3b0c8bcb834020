//! The concave polygon's test (`--stage polygon`): the hit on the polygon's plane as for
//! any polygon's plane (slide 18), then Haines' crossings test instead of the lecture's
//! edge test, which holds only for convex polygons (Haines, "Point in Polygon Strategies",
//! Graphics Gems IV). The step's title says which test ran.

use crate::geometry::crossings::crossings;
use crate::geometry::polygon::dominant_plane;
use crate::geometry::Polygon;
use crate::ground::math::{Vec2, Vec3};
use crate::ground::ray::Ray;

use super::format::num;
use super::formulas::formula;
use super::plane::{behind, normal_calcs, plane_point, plane_t, PARALLEL};
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

/// The axis names, for saying onto which plane the polygon is projected.
const AXES: [&str; 3] = ["x", "y", "z"];

impl Walker<'_> {
    /// The ray-polygon test with the concave polygon `name`: its plane, then the crossings
    /// test; `traced` is the tracer's `t`.
    pub(super) fn concave_polygon_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        p: &Polygon,
        traced: Option<f64>,
    ) {
        let (np, dn, mut calcs) = normal_calcs(p, ray.direction);
        let (verdict, lecture_hit) = concave_verdict(&mut calcs, p, ray, np, dn);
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
            Some(formula("polygon.crossings")),
            format!("ray-polygon test with \"{name}\" (concave: the crossings test)"),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}

/// The lecture's verdict on the concave polygon `p` (normal `np`, `dn` = `d · np`), its
/// calculations added to `calcs`, and whether the plane's point is inside the outline.
fn concave_verdict(
    calcs: &mut Vec<Calc>,
    p: &Polygon,
    ray: &Ray,
    np: Vec3,
    dn: f64,
) -> (String, bool) {
    let Some(t) = plane_t(calcs, p, ray.origin, np, dn) else {
        return (PARALLEL.to_string(), false);
    };
    if t <= 0.0 {
        return (behind(t), false);
    }
    let pt = plane_point(calcs, ray, t);
    if inside_outline(calcs, p, np, pt) {
        (format!("inside the outline: hit at t = {}", num(t)), true)
    } else {
        ("outside the outline: no hit".to_string(), false)
    }
}

/// Haines' crossings test of the point `pt` on the plane of `p` (normal `np`), its
/// calculations added to `calcs`: the projection, each edge that spans the point's
/// height, and the count.
///
/// ```text
/// edge (a, b) is crossed iff (a_v ≥ p_v) ≠ (b_v ≥ p_v)  and  a_u + (p_v − a_v)(b_u − a_u)/(b_v − a_v) > p_u
/// inside iff the number of crossed edges is odd
/// ```
fn inside_outline(calcs: &mut Vec<Calc>, p: &Polygon, np: Vec3, pt: Vec3) -> bool {
    let fcross = formula("polygon.crossings");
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
        calcs.extend(edge_crossing(&points, from, k, q));
    }
    let crossed = crossings(&points, q);
    let inside = crossed % 2 == 1;
    calcs.push(calc(
        fcross,
        fcross.line("inside "),
        format!("{crossed} edges crossed"),
        if inside {
            "odd: inside"
        } else {
            "even: outside"
        }
        .to_string(),
        vec![crossed as f64],
    ));
    inside
}

/// Whether the half-line from `q` along `+u` crosses the projected edge from vertex `from`
/// to vertex `k`: `None` when the edge does not span `q`'s height.
///
/// ```text
/// u = a_u + (p_v − a_v)(b_u − a_u)/(b_v − a_v) > p_u: crossed
/// ```
fn edge_crossing(points: &[Vec2], from: usize, k: usize, q: Vec2) -> Option<Calc> {
    let (a, b) = (points[from], points[k]);
    if (a.y >= q.y) == (b.y >= q.y) {
        return None;
    }
    let u = a.x + (q.y - a.y) * (b.x - a.x) / (b.y - a.y);
    let crossed = if u > q.x {
        format!("crossed at u = {} > {}", num(u), num(q.x))
    } else {
        format!("not crossed: u = {} ≤ {}", num(u), num(q.x))
    };
    let fcross = formula("polygon.crossings");
    Some(calc(
        fcross,
        fcross.line("edge "),
        format!("edge p{from} → p{k} spans v = {}", num(q.y)),
        crossed,
        vec![u],
    ))
}
