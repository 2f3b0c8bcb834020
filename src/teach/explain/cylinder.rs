//! The cylinder and cone stages (`--stage cylinder`, `--stage cone`): the ray substituted
//! into the tube's equation, the quadratic's coefficients, its roots, which roots lie
//! between the ends, and on a capped shape the crossings of its end discs. The same steps as the sphere's (slides 15-16); the closest hit
//! and its normal are in [`super::hit`].

use crate::geometry::axial::Outline;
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
/// ends (`z(t)` between 0 and `h`); the first in front of the ray that is between them, or
/// why there is none (`Err`: no real root, or the ray parallel to the surface).
fn roots_between_ends(
    calcs: &mut Vec<Calc>,
    f: &'static Formula,
    (a, b, c): (f64, f64, f64),
    z: impl Fn(f64) -> f64,
    height: f64,
) -> Result<Option<f64>, &'static str> {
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
    if a == 0.0 {
        return Err("A = 0: the ray runs parallel to the surface: no hit");
    }
    if disc < 0.0 {
        return Err("B² − 4AC < 0: the ray's line misses the surface");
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
            "beyond an end: not on the wall"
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
    Ok(kept)
}

/// A capped shape's end discs, crossed where the plane formula puts them (the ray from its
/// own origin `e` along `d`, in the shape's frame): a calculation for each disc, and the
/// nearest crossing in front of the ray.
fn cap_calcs(calcs: &mut Vec<Calc>, outline: &Outline, e: Vec3, d: Vec3) -> Option<f64> {
    let f = formula("axial.cap");
    let mut nearest: Option<f64> = None;
    for (name, z, radius) in [
        ("base", 0.0, outline.rb),
        ("top", outline.height, outline.rt),
    ] {
        if radius <= 0.0 {
            continue;
        }
        if d.z == 0.0 {
            calcs.push(calc(
                f,
                f.line("t = "),
                format!("{name} disc at z = {}: dz = 0", num(z)),
                "the ray runs parallel to the disc".to_string(),
                Vec::new(),
            ));
            continue;
        }
        let t = (z - e.z) / d.z;
        let (x, y) = (e.x + t * d.x, e.y + t * d.y);
        let inside = x * x + y * y <= radius * radius;
        calcs.push(calc(
            f,
            f.line("t = "),
            format!(
                "{name} disc: ({} − {}) / {};  ρ² = {} against r² = {}",
                num(z),
                signed_term(e.z),
                signed_term(d.z),
                num(x * x + y * y),
                num(radius * radius)
            ),
            format!(
                "t = {}: {}",
                num(t),
                match (inside, t > 0.0) {
                    (true, true) => "on the disc",
                    (true, false) => "on the disc, but behind the ray's origin",
                    (false, _) => "outside the disc",
                }
            ),
            vec![t],
        ));
        if inside && t > 0.0 && nearest.is_none_or(|n| t < n) {
            nearest = Some(t);
        }
    }
    nearest
}

/// The verdict and the note of a cylinder's or cone's test: what the lecture's formulas
/// keep (`kept`, or why nothing), against the tracer's robust `t` (`traced`); when the
/// formulas keep a root the tracer does not, the tracer's own reason (`why_not`).
fn axial_verdict(
    kept: Result<Option<f64>, &'static str>,
    traced: Option<f64>,
    why_not: impl FnOnce() -> String,
) -> (String, Option<String>) {
    let robust = |t: f64| format!("the tracer's robust test hits at t = {}", num(t));
    match (kept, traced) {
        (Err(why), traced) => (why.to_string(), traced.map(robust)),
        (Ok(kept), Some(t)) => {
            let note = match kept {
                Some(lecture) if lecture != t => Some(format!(
                    "the tracer's stable roots give t = {t:.12}, {:.1e} from the formula above",
                    t - lecture
                )),
                Some(_) => None,
                None => Some(robust(t)),
            };
            (format!("hit at t = {}", num(t)), note)
        }
        (Ok(Some(_)), None) => (format!("no hit: {}", why_not()), None),
        (Ok(None), None) => (
            "no root between the ends in front of the ray: no hit".to_string(),
            None,
        ),
    }
}

/// Why the tracer's robust test finds no hit where the lecture's formulas keep a root: the
/// bounding sphere it tests first, its discriminant from the ray's point nearest the surface,
/// its roots beyond the ends, or a root too close to the ray's origin to tell from 0.
fn robust_miss(shape: &Shape, ray: &Ray) -> String {
    let (misses, solved, t_min, outline) = match shape {
        Shape::Cylinder(c) => (
            c.sphere.misses(ray, c.frame.base, c.top(), c.radius),
            crate::geometry::cylinder::solve_cylinder(ray, c),
            crate::geometry::cylinder::cylinder_t_min(ray, c),
            c.outline(),
        ),
        Shape::Cone(c) => (
            c.sphere.misses(ray, c.frame.base, c.top(), c.base_radius),
            crate::geometry::cone::solve_cone(ray, c),
            crate::geometry::cone::cone_t_min(ray, c),
            c.outline(),
        ),
        _ => return "the tracer's test finds no hit".to_string(),
    };
    if misses {
        return "the tracer's line passes outside the sphere around the shape (its first test), \
                so the root above is the rounding of the formula from the ray's origin"
            .to_string();
    }
    let mut roots = Vec::new();
    crate::geometry::axial::emit(&solved, &outline, |t| roots.push(t));
    if solved.roots.is_none() && roots.is_empty() {
        return format!(
            "from the ray's point nearest the surface (t = {}), the tracer's discriminant \
             b² − AC = {} < 0: the line misses, and the root above is the rounding of the \
             formula from the ray's origin",
            num(solved.t0),
            num(solved.discriminant)
        );
    }
    match roots.iter().copied().filter(|&t| t > 0.0).reduce(f64::min) {
        Some(t) if t <= t_min => format!(
            "the tracer's root t = {} is within t_min = {} of the ray's origin, too close to \
             tell from 0 (a ray that starts on the surface)",
            num(t),
            num(t_min)
        ),
        Some(t) => format!("the tracer's root t = {} is not taken", num(t)),
        None => "the tracer's roots, from the ray's point nearest the surface, lie beyond the \
                 ends or behind the ray"
            .to_string(),
    }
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
        let mut kept = roots_between_ends(&mut calcs, froots, (a, b, c), z, cylinder.height);
        if cylinder.capped {
            let (e, d) = (
                cylinder.frame.to_local(ray.origin),
                cylinder.frame.direction_to_local(ray.direction),
            );
            let cap = cap_calcs(&mut calcs, &cylinder.outline(), e, d);
            kept = Ok(nearer(kept.unwrap_or(None), cap));
        }
        let shape = Shape::Cylinder(*cylinder);
        let (verdict, note) = axial_verdict(kept, traced, || robust_miss(&shape, ray));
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
        let mut kept = roots_between_ends(&mut calcs, froots, (a, b, c), z, cone.height);
        if cone.capped {
            let cap = cap_calcs(&mut calcs, &cone.outline(), e, d);
            kept = Ok(nearer(kept.unwrap_or(None), cap));
        }
        let shape = Shape::Cone(*cone);
        let (verdict, note) = axial_verdict(kept, traced, || robust_miss(&shape, ray));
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

/// The nearer of two crossings in front of the ray.
fn nearer(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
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
