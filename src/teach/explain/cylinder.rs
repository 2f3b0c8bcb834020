//! The cylinder and cone stages (`--stage cylinder`, `--stage cone`): the ray substituted
//! into the tube's equation, the quadratic's coefficients, its roots, and which roots lie
//! between the open ends. The same steps as the sphere's (slides 15-16); the closest hit
//! and its normal are in [`super::hit`].

use crate::geometry::cone::{cone_quadratic, Cone};
use crate::geometry::cylinder::{cylinder_quadratic, Cylinder};
use crate::geometry::Shape;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

use super::format::{num, signed_term, values, vec3};
use super::formulas::{formula, Formula};
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

/// The roots of `A t² + B t + C = 0` as the lecture solves them, each checked against the
/// ends (`z(t)` between 0 and `h`), and the verdict and note; `traced` is the tracer's `t`.
fn roots_between_ends(
    calcs: &mut Vec<Calc>,
    f: &'static Formula,
    (a, b, c): (f64, f64, f64),
    z: impl Fn(f64) -> f64,
    height: f64,
    traced: Option<f64>,
) -> (String, Option<String>) {
    let disc = b * b - 4.0 * a * c;
    calcs.push(calc(
        f,
        f.line("B² − 4AC"),
        format!(
            "{}² − 4·{}·{}",
            signed_term(b),
            signed_term(a),
            signed_term(c)
        ),
        num(disc),
        vec![disc],
    ));
    let robust = |t: f64| format!("the tracer's robust test hits at t = {}", num(t));
    if a == 0.0 || disc < 0.0 {
        let verdict = if a == 0.0 {
            "A = 0: the ray runs parallel to the surface: no hit"
        } else {
            "B² − 4AC < 0: the ray's line misses the surface"
        };
        return (verdict.to_string(), traced.map(robust));
    }
    let root = disc.sqrt();
    let (t0, t1) = ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a));
    let (t0, t1) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    calcs.push(calc(
        f,
        f.line("t = "),
        format!("({} ∓ √{}) / {}", num(-b), num(disc), signed_term(2.0 * a)),
        format!("t0 = {}, t1 = {}", num(t0), num(t1)),
        vec![t0, t1],
    ));
    let mut kept = None;
    for (i, t) in [t0, t1].into_iter().enumerate() {
        let zt = z(t);
        let between = (0.0..=height).contains(&zt);
        let verdict = if !between {
            "beyond an open end: not on the surface"
        } else if t <= 0.0 {
            "between the ends, but behind the ray's origin"
        } else {
            "between the ends"
        };
        calcs.push(calc(
            f,
            f.line("0 ≤ z(t) ≤ h"),
            format!("t{i}: z = {}, h = {}", num(zt), num(height)),
            verdict.to_string(),
            vec![zt],
        ));
        if between && t > 0.0 && kept.is_none() {
            kept = Some(t);
        }
    }
    let verdict = match (kept, traced) {
        (_, Some(t)) => format!("hit at t = {}", num(t)),
        (Some(_), None) => "the root is too close to the ray's origin to count: no hit".into(),
        (None, None) => "no root between the ends in front of the ray: no hit".into(),
    };
    let note = match (kept, traced) {
        (Some(lecture), Some(t)) if lecture != t => Some(format!(
            "the tracer's stable roots give t = {t:.12}, {:.1e} from the formula above",
            t - lecture
        )),
        (None, Some(t)) => Some(robust(t)),
        _ => None,
    };
    (verdict, note)
}

impl Walker<'_> {
    pub(super) fn cylinder_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        cylinder: &Cylinder,
        traced: Option<f64>,
    ) {
        let (e, d) = (ray.origin, ray.direction);
        let axis = cylinder.frame.axis;
        let f = e - cylinder.frame.base;
        let d_across = d - d.dot(axis) * axis;
        let f_across = f - f.dot(axis) * axis;
        let (a, b, c) = cylinder_quadratic(ray, cylinder);
        let fq = formula("cylinder.quadratic");
        let mut calcs = vec![
            calc(
                fq,
                fq.line("d⊥ = "),
                format!("{} − {}·{}", vec3(d), signed_term(d.dot(axis)), vec3(axis)),
                vec3(d_across),
                values(d_across),
            ),
            calc(
                fq,
                fq.line("f⊥ = "),
                format!("{} − {}·{}", vec3(f), signed_term(f.dot(axis)), vec3(axis)),
                vec3(f_across),
                values(f_across),
            ),
            calc(
                fq,
                fq.line("A = "),
                format!("{} · {}", vec3(d_across), vec3(d_across)),
                num(a),
                vec![a],
            ),
            calc(
                fq,
                fq.line("B = "),
                format!("2 {} · {}", vec3(d_across), vec3(f_across)),
                num(b),
                vec![b],
            ),
            calc(
                fq,
                fq.line("C = "),
                format!(
                    "{} · {} − {}²",
                    vec3(f_across),
                    vec3(f_across),
                    signed_term(cylinder.radius)
                ),
                num(c),
                vec![c],
            ),
        ];
        let z = |t: f64| (ray.at(t) - cylinder.frame.base).dot(axis);
        let froots = formula("cylinder.roots");
        let (verdict, note) =
            roots_between_ends(&mut calcs, froots, (a, b, c), z, cylinder.height, traced);
        let step = self.push(
            at,
            Stage::Cylinder,
            Some(fq),
            format!("ray-cylinder test with \"{name}\""),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }

    /// The ray-cone test with cone `name`, in the cone's frame: the quadratic, its roots
    /// and which lie between the ends; `traced` is the tracer's `t`.
    pub(super) fn cone_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        cone: &Cone,
        traced: Option<f64>,
    ) {
        let frame = &cone.frame;
        let e = frame.to_local(ray.origin);
        let d = frame.direction_to_local(ray.direction);
        let (a, b, c) = cone_quadratic(e, d, cone);
        let mut calcs = cone_calcs(cone, e, d, (a, b, c));
        let z = |t: f64| e.z + t * d.z;
        let froots = formula("cone.roots");
        let (verdict, note) =
            roots_between_ends(&mut calcs, froots, (a, b, c), z, cone.height, traced);
        let step = self.push(
            at,
            Stage::Cone,
            Some(formula("cone.quadratic")),
            format!("ray-cone test with \"{name}\""),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}

/// The slope and the quadratic's coefficients `(a, b, c)` of the ray from `e` along `d`
/// (both in the cone's frame) and `cone`.
///
/// ```text
/// k = (rb − rt) / h
/// A = dx² + dy² − k² dz²
/// B = 2 (ex dx + ey dy + k dz (rb − k ez))
/// C = ex² + ey² − (rb − k ez)²
/// ```
fn cone_calcs(cone: &Cone, e: Vec3, d: Vec3, (a, b, c): (f64, f64, f64)) -> Vec<Calc> {
    let k = cone.slope();
    // The radius at the height of the ray's origin.
    let r_e = cone.base_radius - k * e.z;
    let fq = formula("cone.quadratic");
    vec![
        calc(
            fq,
            fq.line("k = "),
            format!(
                "({} − {}) / {};   in the cone's frame e = {}, d = {}",
                num(cone.base_radius),
                num(cone.top_radius),
                num(cone.height),
                vec3(e),
                vec3(d)
            ),
            num(k),
            vec![k],
        ),
        calc(
            fq,
            fq.line("A = "),
            format!(
                "{}² + {}² − {}²·{}²",
                signed_term(d.x),
                signed_term(d.y),
                num(k),
                signed_term(d.z)
            ),
            num(a),
            vec![a],
        ),
        calc(
            fq,
            fq.line("B = "),
            format!(
                "2 ({}·{} + {}·{} + {}·{}·{})",
                signed_term(e.x),
                signed_term(d.x),
                signed_term(e.y),
                signed_term(d.y),
                num(k),
                signed_term(d.z),
                signed_term(r_e)
            ),
            num(b),
            vec![b],
        ),
        calc(
            fq,
            fq.line("C = "),
            format!(
                "{}² + {}² − {}²",
                signed_term(e.x),
                signed_term(e.y),
                signed_term(r_e)
            ),
            num(c),
            vec![c],
        ),
    ]
}

/// The normal step of a cylinder's or cone's closest hit: `n` at the hit point `p`.
pub(super) fn axial_normal_calc(shape: &Shape, p: Vec3) -> Option<Calc> {
    match shape {
        Shape::Cylinder(c) => {
            let n = crate::geometry::cylinder::cylinder_normal(c, p);
            let f = formula("cylinder.normal");
            Some(calc(
                f,
                f.text,
                format!(
                    "({} − {} − {}·{}) / {}",
                    vec3(p),
                    vec3(c.frame.base),
                    signed_term((p - c.frame.base).dot(c.frame.axis)),
                    vec3(c.frame.axis),
                    num(c.radius)
                ),
                vec3(n),
                values(n),
            ))
        }
        Shape::Cone(c) => {
            let n = crate::geometry::cone::cone_normal(c, p);
            let f = p - c.frame.base;
            let across = f - f.dot(c.frame.axis) * c.frame.axis;
            let fnormal = formula("cone.normal");
            Some(calc(
                fnormal,
                fnormal.line("n = "),
                format!(
                    "p⊥ = {}, k = {}, a = {}",
                    vec3(across),
                    num(c.slope()),
                    vec3(c.frame.axis)
                ),
                vec3(n),
                values(n),
            ))
        }
        _ => None,
    }
}
