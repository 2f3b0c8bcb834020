//! The sphere stage (`--stage sphere`): the ray-sphere test with one sphere, the lecture's
//! quadratic (its coefficients in the slide's components, then as vectors), its discriminant
//! and its roots, and which root is kept (slides 14-16). Lesson
//! `02-ray-sphere-intersection.md` goes with it; the closest hit and its normal are in
//! [`super::hit`].

use crate::geometry::{Sphere, SphereQuadratic};
use crate::ground::ray::Ray;

use super::format::{num, signed_term};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The ray-sphere test with sphere `name`: the quadratic, its discriminant and roots,
    /// and which root is kept; `traced` is the tracer's `t`.
    pub(super) fn sphere_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        s: &Sphere,
        traced: Option<f64>,
    ) {
        let q = SphereQuadratic::new(ray, s);
        let disc = q.b * q.b - 4.0 * q.c;
        let mut calcs = quadratic_calcs(ray, s, &q, disc);
        let case = discriminant_case(disc);
        let verdict = if disc >= 0.0 {
            roots_verdict(&mut calcs, &q, disc, case, traced)
        } else {
            case.to_string()
        };
        let note = traced.and_then(|t| stable_roots_note(&q, disc, t));
        let step = self.push(
            at,
            Stage::Sphere,
            Some(formula("sphere.quadratic")),
            format!("ray-sphere test with \"{name}\""),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}

/// The coefficients of the quadratic, in the slide's components, and its discriminant
/// `disc`.
///
/// ```text
/// A = xd² + yd² + zd²
/// B = 2[xd(x0 − xc) + yd(y0 − yc) + zd(z0 − zc)]
/// C = (x0 − xc)² + (y0 − yc)² + (z0 − zc)² − R²
/// B² − 4C
/// ```
fn quadratic_calcs(ray: &Ray, s: &Sphere, q: &SphereQuadratic, disc: f64) -> Vec<Calc> {
    let quad = formula("sphere.quadratic");
    let fd = formula("sphere.discriminant");
    // The slide's components: (x0, y0, z0) = e, (xd, yd, zd) = d, (xc, yc, zc) = c.
    let (e, d, c) = (ray.origin, ray.direction, s.center);
    let (e, d, c) = ([e.x, e.y, e.z], [d.x, d.y, d.z], [c.x, c.y, c.z]);
    let squares: Vec<String> = d.iter().map(|&x| format!("{}²", signed_term(x))).collect();
    let offset = |i: usize| format!("({} − {})", num(e[i]), signed_term(c[i]));
    let products: Vec<String> = (0..3)
        .map(|i| format!("{}·{}", signed_term(d[i]), offset(i)))
        .collect();
    let offsets: Vec<String> = (0..3).map(|i| format!("{}²", offset(i))).collect();
    vec![
        calc(
            quad,
            quad.line("A = "),
            squares.join(" + "),
            num(q.a),
            vec![q.a],
        ),
        calc(
            quad,
            quad.line("B = "),
            format!("2[{}]", products.join(" + ")),
            num(q.b),
            vec![q.b],
        ),
        calc(
            quad,
            quad.line("C = "),
            format!("{} − {}²", offsets.join(" + "), signed_term(s.radius)),
            num(q.c),
            vec![q.c],
        ),
        calc(
            fd,
            fd.text,
            format!("{}² − 4·{}", signed_term(q.b), signed_term(q.c)),
            num(disc),
            vec![disc],
        ),
    ]
}

/// What the discriminant `disc` says of the ray's line and the sphere.
fn discriminant_case(disc: f64) -> &'static str {
    if disc < 0.0 {
        "B² − 4C < 0: the ray misses the sphere"
    } else if disc == 0.0 {
        "B² − 4C = 0: the ray is tangent to the sphere"
    } else {
        "B² − 4C > 0: the line meets the sphere twice"
    }
}

/// The roots of a line that meets the sphere (`disc` ≥ 0, what it says being `case`), their
/// calculation added to `calcs`, and which one is kept, given the tracer's `traced`.
///
/// ```text
/// t = (−B ∓ √(B² − 4C)) / 2
/// ```
fn roots_verdict(
    calcs: &mut Vec<Calc>,
    q: &SphereQuadratic,
    disc: f64,
    case: &str,
    traced: Option<f64>,
) -> String {
    let root = disc.sqrt();
    let (t0, t1) = ((-q.b - root) / 2.0, (-q.b + root) / 2.0);
    let fr = formula("sphere.roots");
    calcs.push(calc(
        fr,
        fr.text,
        format!("({} ∓ √{}) / 2", num(-q.b), num(disc)),
        format!("t0 = {}, t1 = {}", num(t0), num(t1)),
        vec![t0, t1],
    ));
    match traced {
        Some(t) if (t - t0).abs() <= (t - t1).abs() => {
            format!("{case}; t0 = {} > 0 is kept: the nearer hit", num(t0))
        }
        // A root that prints as 0 is the ray's own start, whatever its sign in the last bits.
        Some(_) if t0 < 0.0 && num(t0) != num(0.0) => format!(
            "{case}; t0 = {} < 0 is behind the ray's origin and rejected; t1 = {} is kept (the ray starts inside)",
            num(t0),
            num(t1)
        ),
        Some(_) => format!(
            "{case}; t0 = {} is the ray's own starting point (at the origin, not in front of it) and rejected; t1 = {} is kept",
            num(t0),
            num(t1)
        ),
        None if t1 < 0.0 => {
            format!("{case}; both roots are < 0, behind the ray's origin: no hit")
        }
        None => format!("{case}; no root is far enough from the ray's origin to count: no hit"),
    }
}

/// Where the tracer's `t`, from its stable roots, is not the lecture's nearest root: a note
/// saying how far apart they are.
fn stable_roots_note(q: &SphereQuadratic, disc: f64, t: f64) -> Option<String> {
    let root = disc.max(0.0).sqrt();
    let lecture = [(-q.b - root) / 2.0, (-q.b + root) / 2.0];
    let nearest = if (t - lecture[0]).abs() <= (t - lecture[1]).abs() {
        lecture[0]
    } else {
        lecture[1]
    };
    (t != nearest).then(|| {
        format!(
            "the tracer's stable roots ({}) give t = {t:.12}, {:.1e} from the formula above",
            formula("sphere.stable_roots").source,
            t - nearest
        )
    })
}
