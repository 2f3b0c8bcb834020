//! The sphere stage (`--stage sphere`): the ray-sphere test with one sphere, the lecture's
//! quadratic (its coefficients in the slide's components, then as vectors), its discriminant
//! and its roots, and which root is kept (slides 14-16). Lesson
//! `02-ray-sphere-intersection.md` goes with it; the closest hit and its normal are in
//! [`super::hit`].

use crate::ground::ray::Ray;

use super::format::{num, signed_term};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    pub(super) fn sphere_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        s: &crate::geometry::Sphere,
        traced: Option<f64>,
    ) {
        let q = crate::geometry::SphereQuadratic::new(ray, s);
        let (e, d, c) = (ray.origin, ray.direction, s.center);
        let quad = formula("sphere.quadratic");
        let disc = q.b * q.b - 4.0 * q.c;
        // The slide's components: (x0, y0, z0) = e, (xd, yd, zd) = d, (xc, yc, zc) = c.
        let (e, d, c) = ([e.x, e.y, e.z], [d.x, d.y, d.z], [c.x, c.y, c.z]);
        let squares: Vec<String> = d.iter().map(|&x| format!("{}²", signed_term(x))).collect();
        let offset = |i: usize| format!("({} − {})", num(e[i]), signed_term(c[i]));
        let products: Vec<String> = (0..3)
            .map(|i| format!("{}·{}", signed_term(d[i]), offset(i)))
            .collect();
        let offsets: Vec<String> = (0..3).map(|i| format!("{}²", offset(i))).collect();
        let fd = formula("sphere.discriminant");
        let mut calcs = vec![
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
        ];
        let case = if disc < 0.0 {
            "B² − 4C < 0: the ray misses the sphere"
        } else if disc == 0.0 {
            "B² − 4C = 0: the ray is tangent to the sphere"
        } else {
            "B² − 4C > 0: the line meets the sphere twice"
        };
        let mut verdict = case.to_string();
        if disc >= 0.0 {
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
            verdict = match traced {
                Some(t) if (t - t0).abs() <= (t - t1).abs() => {
                    format!("{case}; t0 = {} > 0 is kept: the nearer hit", num(t0))
                }
                Some(_) if t0 < 0.0 => format!(
                    "{case}; t0 = {} < 0 is behind the ray's origin and rejected; t1 = {} is kept (the ray starts inside)",
                    num(t0),
                    num(t1)
                ),
                Some(_) => format!(
                    "{case}; t0 = {} is the ray's own starting point and rejected; t1 = {} is kept",
                    num(t0),
                    num(t1)
                ),
                None if t1 < 0.0 => {
                    format!("{case}; both roots are < 0, behind the ray's origin: no hit")
                }
                None => format!(
                    "{case}; no root is far enough from the ray's origin to count: no hit"
                ),
            };
        }
        let kept = traced.map(|t| {
            let root = disc.max(0.0).sqrt();
            let lecture = [(-q.b - root) / 2.0, (-q.b + root) / 2.0];
            (t, lecture)
        });
        let note = kept.and_then(|(t, lecture)| {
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
        });
        let step = self.push(
            at,
            Stage::Sphere,
            Some(quad),
            format!("ray-sphere test with \"{name}\""),
            calcs,
        );
        step.verdict = Some(verdict);
        step.note = note;
    }
}
