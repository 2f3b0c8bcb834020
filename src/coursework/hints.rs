//! Hints: a wrong answer compared with what the common mistakes would have given for the
//! same inputs. The first mistake that reproduces the answer names it.

use crate::ground::math::{is_finite3, Color, Vec3};
use crate::stages::refraction::{refract, refraction_radicand};

use super::call::{Answer, Call};
use super::measure::near;

/// The common mistake that gives `yours`, if one does; or what else is plainly wrong with it.
#[must_use]
pub fn hint(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    if let Some(text) = not_a_number(yours) {
        return Some(text);
    }
    match call {
        Call::IntersectSphere { ray, sphere, .. } => {
            let Answer::Hit(yours) = yours else {
                return None;
            };
            let Answer::Hit(expected) = reference else {
                return None;
            };
            let d = ray.direction;
            let f = ray.origin - sphere.center;
            let (a, b, c) = (
                d.dot(d),
                2.0 * d.dot(f),
                f.dot(f) - sphere.radius * sphere.radius,
            );
            let disc = b * b - 4.0 * a * c;
            let roots = |a: f64| {
                let s = disc.max(0.0).sqrt();
                [(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)]
            };
            let scale = (f.length() + sphere.radius) / d.length();
            let same = |x: f64, y: f64| (x - y).abs() <= 1e-9 * scale.max(1.0);
            match (*yours, *expected) {
                (Some(t), _) if t < 0.0 => Some(
                    "t < 0 accepted: a root behind the ray's start is no hit (slide 16: \
                     if t < 0 the intersection point is invalid)"
                        .into(),
                ),
                (Some(t), _) if t.abs() <= 1e-9 * scale => Some(
                    "a root within rounding error of 0 is the ray's own start point, not a hit: \
                     the ray starts on the surface (lesson 10)"
                        .into(),
                ),
                (Some(t), Some(e)) if disc >= 0.0 && same(t, roots(a)[1]) && !same(t, e) => Some(
                    "the far root taken: the hit is the smallest t > 0, t = (−B − √(B² − 4AC)) / 2A \
                     when it is positive"
                        .into(),
                ),
                (Some(t), _) if (a - 1.0).abs() > 1e-6 && {
                    let disc1 = b * b - 4.0 * c;
                    let s = disc1.max(0.0).sqrt();
                    [(-b - s) / 2.0, (-b + s) / 2.0].iter().any(|r| same(t, *r))
                } =>
                {
                    Some(format!(
                        "A forgotten: A = d · d, which is 1 only for a unit direction; here |d| = {}",
                        d.length()
                    ))
                }
                (None, Some(_)) if c < 0.0 => Some(
                    "the ray starts inside the sphere: its near root is negative and the far root \
                     is the hit"
                        .into(),
                ),
                (None, Some(_)) if (a - 1.0).abs() > 1e-6 => Some(format!(
                    "a miss where there is a hit: with a non-unit direction (|d| = {}) the \
                     discriminant is B² − 4AC, with A = d · d",
                    d.length()
                )),
                (Some(_), None) if disc < 0.0 => Some(
                    "B² − 4AC < 0: the ray misses the sphere (slide 16)".into(),
                ),
                (Some(t), None) if t.is_finite() => Some(
                    "a hit where the reference has none: check t_max (hits beyond it are not \
                     wanted) and that both roots are > 0"
                        .into(),
                ),
                _ => None,
            }
        }
        Call::SphereNormal { sphere, p } => {
            let Answer::Vector(v) = yours else {
                return None;
            };
            let outward = (*p - sphere.center) / sphere.radius;
            if near(*v, -outward, 1.0) {
                Some("the normal points into the sphere: n = (p − c) / R".into())
            } else if near(*v, *p - sphere.center, 1.0) {
                Some("not divided by R: the normal must be unit, n = (p − c) / R".into())
            } else {
                None
            }
        }
        Call::IntersectPolygon { ray, polygon, .. } => {
            let Answer::Hit(yours) = yours else {
                return None;
            };
            let Answer::Hit(expected) = reference else {
                return None;
            };
            let n = polygon.lecture_normal();
            let d_dot_n = ray.direction.dot(n);
            let plane_t = (polygon.vertices[0] - ray.origin).dot(n) / d_dot_n;
            match (*yours, *expected) {
                (Some(t), _) if t < 0.0 => Some(
                    "t < 0 accepted: the plane is behind the ray's start".into(),
                ),
                (Some(_), None) if d_dot_n == 0.0 => Some(
                    "d · n = 0: the ray is parallel to the plane, there is no intersection (slide 18)".into(),
                ),
                (None, Some(e)) if (plane_t - e).abs() <= 1e-6 * e.abs().max(1.0) => Some(
                    "the point where the ray meets the plane is inside, but it was rejected: \
                     qi = n × (pi+1 − pi) points into the polygon, and inside means \
                     (pt − pi) · qi ≥ 0 for every edge (≥, so that an edge counts as inside)"
                        .into(),
                ),
                (Some(_), None) => Some(
                    "a point outside the polygon accepted: it must be on the inner side of every \
                     edge, (pt − pi) · qi ≥ 0 for all i"
                        .into(),
                ),
                _ => None,
            }
        }
        Call::Ambient { ia, kd, color } => {
            let Answer::Color(c) = yours else { return None };
            candidates(
                *c,
                1.0,
                &[
                    (Color::ZERO, "the ambient term is missing: Ia · Kd · Cd"),
                    (*ia * *color, "Kd missing: ambient = Ia · Kd · Cd"),
                    (
                        *ia * *kd,
                        "the surface colour Cd missing: ambient = Ia · Kd · Cd",
                    ),
                ],
            )
        }
        Call::LightIntensity(at) => {
            let Answer::Color(c) = yours else { return None };
            let n_dot_l = at.n.dot(at.l).max(0.0);
            let diffuse = at.kd * at.color * n_dot_l;
            let highlight = Color::splat(crate::stages::shading::phong_highlight(
                at.specular,
                at.shininess,
                at.n,
                at.l,
                at.v,
            ));
            let wrong_r = {
                let r = crate::stages::reflection::reflect(at.l, at.n);
                let rv = r.dot(at.v);
                Color::splat(if rv > 0.0 {
                    at.specular * rv.powf(at.shininess)
                } else {
                    0.0
                })
            };
            let scale = 1f64.max(at.reaching.abs().max_element());
            candidates(
                *c,
                scale,
                &[
                    (
                        diffuse + highlight,
                        "Sj · Ij missing: each light's term is multiplied by the light's colour \
                         and what its shadow ray let through",
                    ),
                    (
                        at.reaching * diffuse,
                        "the highlight Ksp · (Rl · V)^α is missing",
                    ),
                    (
                        at.reaching * highlight,
                        "the diffuse term Kd · Cd · (n · L) is missing",
                    ),
                    (
                        at.reaching * (diffuse + wrong_r),
                        "Rl is the mirror of L about n: Rl = 2 (n · L) n − L",
                    ),
                    (
                        at.reaching * (at.color * n_dot_l + highlight),
                        "Kd missing from the diffuse term Kd · Cd · (n · L)",
                    ),
                ],
            )
        }
        Call::ShootsShadowRay { .. } => Some(
            "a light in front of the surface (n · L > 0) needs a shadow ray; only n · L ≤ 0 \
             skips it (slide 24)"
                .into(),
        ),
        Call::ShadowRay { surface, lights, j } => {
            let Answer::ShadowRay(Some((ray, t_max))) = yours else {
                return Some("there is a shadow ray to every light (slide 23)".into());
            };
            let p = surface.point;
            if ray.origin == p {
                return Some(
                    "the shadow ray starts on the surface itself: rounding puts p a little below \
                     the surface about half the time, and the ray then hits the surface it starts \
                     on (shadow acne). Start it just off the surface, on the light's side."
                        .into(),
                );
            }
            for (k, light) in lights.iter().enumerate() {
                let towards = (light.position - ray.origin).normalize();
                if k != *j && near(ray.direction, towards, 1.0) {
                    return Some(format!(
                        "the shadow ray goes towards light {k}, not light {j}: one shadow ray to \
                         each light, each to its own"
                    ));
                }
            }
            let towards = (lights[*j].position - ray.origin).normalize();
            if near(ray.direction, -towards, 1.0) {
                return Some(
                    "the shadow ray points away from the light: d = L = normalize(light − p)"
                        .into(),
                );
            }
            let length = (lights[*j].position - ray.origin).length();
            if *t_max > length {
                return Some("the shadow ray goes past its light: it must stop at the light, t_max ≤ |light − origin|".into());
            }
            None
        }
        Call::Reflect { d, n } => {
            let Answer::Vector(v) = yours else {
                return None;
            };
            let r = *d - 2.0 * d.dot(*n) * *n;
            candidates(
                *v,
                1.0,
                &[
                    (-r, "the sign is flipped: R = d − 2 (d · n) n"),
                    (
                        *d + 2.0 * d.dot(*n) * *n,
                        "the sign of the 2 (d · n) n term: R = d − 2 (d · n) n",
                    ),
                    (
                        *d - d.dot(*n) * *n,
                        "the factor 2 is missing: R = d − 2 (d · n) n",
                    ),
                ],
            )
        }
        Call::Refract { d, n, eta_i, eta_t } => {
            let eta_r = eta_i / eta_t;
            let cos_i = (-*d).dot(*n);
            let k = refraction_radicand(cos_i, eta_r);
            let inverted = refract(*d, *n, 1.0 / eta_r);
            match (yours, reference) {
                (Answer::Direction(None), Answer::Direction(Some(_))) if inverted.is_none() => Some(
                    "η inverted: ηr = ηi / ηt, the index of the medium the light leaves over the one \
                     it enters; upside down, the radicand here is negative"
                        .into(),
                ),
                (Answer::Direction(Some(_)), Answer::Direction(None)) => Some(format!(
                    "total internal reflection ignored: 1 − ηr² (1 − cos² θi) = {k:.4} < 0, the \
                     square root is imaginary and there is no refracted ray (return None)"
                )),
                (Answer::Direction(None), Answer::Direction(Some(_))) => Some(format!(
                    "None where the light gets through: total internal reflection only when \
                     1 − ηr² (1 − cos² θi) < 0, and here it is {k:.4}"
                )),
                (Answer::Direction(Some(v)), Answer::Direction(Some(t))) => {
                    let unnormalised = (eta_r * cos_i - k.max(0.0).sqrt()) * *n - eta_r * (-*d);
                    let mut list = vec![
                        (unnormalised, "not normalised: \"don't forget to normalize!\" (slide 26)"),
                        (*d, "the ray goes straight through: T bends by Snell's law"),
                        (-*t, "the direction is reversed: T goes on into the other medium"),
                    ];
                    if let Some(inverted) = inverted {
                        list.insert(0, (inverted, "η inverted: ηr = ηi / ηt, the index of the medium the light leaves over the one it enters"));
                    }
                    let (cos_d, k_d) = (n.dot(*d), refraction_radicand(n.dot(*d), eta_r));
                    if k_d >= 0.0 {
                        let with_d = ((eta_r * cos_d - k_d.sqrt()) * *n - eta_r * *d).normalize();
                        list.push((with_d, "I = −d, the way back along the incoming ray: cos θi = n · I is positive"));
                    }
                    if let Some(flipped) = refract(*d, -*n, eta_r) {
                        list.push((flipped, "the normal must face the incoming ray (n · d < 0)"));
                    }
                    candidates(*v, 1.0, &list)
                }
                _ => None,
            }
        }
        Call::Combine { il, ks, is, kt, it } => {
            let Answer::Color(c) = yours else { return None };
            let s =
                1f64.max(il.abs().max_element() + is.abs().max_element() + it.abs().max_element());
            candidates(
                *c,
                s,
                &[
                    (
                        *il * (*ks * *is) * (*kt * *it),
                        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It",
                    ),
                    (
                        *il * *ks * *is + *kt * *it,
                        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It",
                    ),
                    (
                        *il + *is + *it,
                        "Ks and Kt missing: color = Il + Ks·Is + Kt·It",
                    ),
                    (
                        *il + *kt * *is + *ks * *it,
                        "Ks and Kt swapped: Ks weighs the reflection, Kt the refraction",
                    ),
                    (
                        *ks * *is + *kt * *it,
                        "Il missing: color = Il + Ks·Is + Kt·It",
                    ),
                    (*il, "Is and It missing: color = Il + Ks·Is + Kt·It"),
                ],
            )
        }
    }
}

/// The text of the first candidate whose value is `value`.
fn candidates(value: Vec3, scale: f64, list: &[(Vec3, &str)]) -> Option<String> {
    list.iter()
        .find(|(candidate, _)| near(value, *candidate, scale))
        .map(|(_, text)| (*text).to_string())
}

/// A hint for an answer that is not a number at all.
fn not_a_number(answer: &Answer) -> Option<String> {
    let bad = match answer {
        Answer::Hit(Some(t)) => !t.is_finite(),
        Answer::Vector(v) | Answer::Color(v) | Answer::Direction(Some(v)) => !is_finite3(*v),
        Answer::ShadowRay(Some((ray, t_max))) => {
            !(is_finite3(ray.origin) && is_finite3(ray.direction) && t_max.is_finite())
        }
        _ => false,
    };
    bad.then(|| {
        "not a number (NaN or infinity): a division by zero or the square root of a negative \
         number; check the cases the formula excludes (d · n = 0, B² − 4AC < 0, k < 0)"
            .to_string()
    })
}
