//! Hints: a wrong answer held against the common mistakes, each a named rule of [`RULES`].
//!
//! A rule either predicts the answer its mistake gives for the call's inputs (the far root,
//! `1 − Kt`, both branches weighted by `Ks`, ...), or tells a plain fault of the answer
//! itself (`t < 0`, a shadow ray that goes past its light). The hint is the rule whose
//! predicted answer is nearest to the student's, when one is near it; otherwise the first
//! rule that tells a fault. An answer that is not a number gets that hint alone.

use crate::ground::math::{is_finite3, Color, Vec3};
use crate::stages::reflection::reflect;
use crate::stages::refraction::{refract, refraction_radicand};
use crate::stages::shading::phong_highlight;

use super::assignment::Method;
use super::call::{digits, Answer, Call};
use super::measure::distance;

/// What a rule looks at.
#[derive(Clone, Copy)]
enum Test {
    /// The answer the mistake gives for these inputs, and the hint's text; `None` when the
    /// mistake would give the right answer here (or none at all).
    Predicts(fn(&Call) -> Option<(Answer, String)>),
    /// A fault of the student's answer (against the reference's), and the hint's text.
    Tells(fn(&Call, &Answer, &Answer) -> Option<String>),
}

/// A common mistake of one method.
#[derive(Clone, Copy)]
pub struct Rule {
    /// The method it is a mistake of.
    pub method: Method,
    /// Its name, for the tests and for whoever reads the table.
    pub name: &'static str,
    test: Test,
}

impl Rule {
    /// True for a rule that predicts its mistake's answer (false: it tells a fault).
    #[must_use]
    pub fn is_prediction(&self) -> bool {
        matches!(self.test, Test::Predicts(_))
    }

    /// The answer this rule's mistake gives for `call`, and its hint; `None` for a rule
    /// that tells a fault rather than predicting an answer, or whose mistake gives no
    /// answer here.
    #[must_use]
    pub fn prediction(&self, call: &Call) -> Option<(Answer, String)> {
        match self.test {
            Test::Predicts(f) => f(call),
            Test::Tells(_) => None,
        }
    }
}

const fn predicts(
    method: Method,
    name: &'static str,
    f: fn(&Call) -> Option<(Answer, String)>,
) -> Rule {
    Rule {
        method,
        name,
        test: Test::Predicts(f),
    }
}

const fn tells(
    method: Method,
    name: &'static str,
    f: fn(&Call, &Answer, &Answer) -> Option<String>,
) -> Rule {
    Rule {
        method,
        name,
        test: Test::Tells(f),
    }
}

/// Every rule, method by method.
pub const RULES: &[Rule] = &[
    predicts(Method::IntersectSphere, "far root", sphere_far_root),
    predicts(Method::IntersectSphere, "A forgotten", sphere_without_a),
    tells(Method::IntersectSphere, "t < 0 accepted", negative_t),
    tells(Method::IntersectSphere, "own start point", sphere_own_start),
    tells(
        Method::IntersectSphere,
        "starts inside",
        sphere_starts_inside,
    ),
    tells(Method::IntersectSphere, "miss", sphere_miss),
    tells(Method::IntersectSphere, "extra hit", sphere_extra_hit),
    predicts(Method::SphereNormal, "inward normal", normal_inward),
    predicts(Method::SphereNormal, "not divided by R", normal_not_divided),
    tells(Method::SpawnOrigin, "below the surface", spawn_below),
    tells(Method::SpawnOrigin, "too far", spawn_too_far),
    tells(Method::IntersectPolygon, "t < 0 accepted", negative_t),
    tells(Method::IntersectPolygon, "parallel", polygon_parallel),
    tells(
        Method::IntersectPolygon,
        "edges reversed",
        polygon_rejected_inside,
    ),
    tells(
        Method::IntersectPolygon,
        "outside accepted",
        polygon_accepted_outside,
    ),
    predicts(Method::Ambient, "ambient missing", ambient_missing),
    predicts(Method::Ambient, "Kd missing", ambient_without_kd),
    predicts(Method::Ambient, "Cd missing", ambient_without_color),
    predicts(
        Method::LightIntensity,
        "Sj·Ij missing",
        light_without_reaching,
    ),
    predicts(
        Method::LightIntensity,
        "highlight missing",
        light_without_highlight,
    ),
    predicts(
        Method::LightIntensity,
        "diffuse missing",
        light_without_diffuse,
    ),
    predicts(
        Method::LightIntensity,
        "Rl mirrored wrong",
        light_wrong_mirror,
    ),
    predicts(Method::LightIntensity, "R·V unclamped", light_unclamped),
    predicts(Method::LightIntensity, "Kd missing", light_without_kd),
    tells(
        Method::ShootsShadowRay,
        "light in front skipped",
        shadow_skipped,
    ),
    predicts(Method::ShadowRay, "not normalised", shadow_unnormalised),
    tells(Method::ShadowRay, "moved start", shadow_moved),
    tells(Method::ShadowRay, "away from the light", shadow_away),
    tells(Method::ShadowRay, "past the light", shadow_past_light),
    tells(Method::ShadowRay, "no shadow ray", shadow_none),
    predicts(Method::ShadowFilter, "1 − Kt", filter_complement),
    predicts(Method::ShadowFilter, "filter missing", filter_missing),
    predicts(Method::ShadowFilter, "all blocked", filter_blocks),
    predicts(Method::Reflect, "sign flipped", reflect_flipped),
    predicts(Method::Reflect, "sign of 2 (d · n) n", reflect_plus),
    predicts(Method::Reflect, "factor 2 missing", reflect_half),
    predicts(Method::Refract, "η inverted", refract_inverted),
    predicts(Method::Refract, "normal not turned", refract_unturned),
    predicts(Method::Refract, "straight through", refract_straight),
    predicts(Method::Refract, "reversed", refract_reversed),
    predicts(Method::Refract, "I = d", refract_with_d),
    tells(
        Method::Refract,
        "total internal reflection",
        refract_total_internal,
    ),
    predicts(Method::Weights, "both by Ks", weights_both_ks),
    predicts(Method::Weights, "Ks and Kt swapped", weights_swapped),
    predicts(Method::Weights, "weight missing", weights_without_weight),
    predicts(
        Method::Weights,
        "Ks and Kt missing",
        weights_without_coefficients,
    ),
    predicts(Method::Combine, "multiplied", combine_multiplied),
    predicts(Method::Combine, "multiplied", combine_partly_multiplied),
    predicts(Method::Combine, "Ks and Kt missing", combine_unweighted),
    predicts(Method::Combine, "Ks and Kt swapped", combine_swapped),
    predicts(Method::Combine, "Il missing", combine_without_local),
    predicts(Method::Combine, "Is and It missing", combine_local_only),
];

/// The common mistake that gives `yours`, if one does; or what else is plainly wrong with it.
#[must_use]
pub fn hint(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    named_hint(call, yours, reference).map(|(_, text)| text)
}

/// [`hint`], with the name of the rule that gives it (`"not a number"` for that hint).
#[must_use]
pub fn named_hint(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
) -> Option<(&'static str, String)> {
    named_hint_asking(call, yours, reference, &|_| None)
}

/// [`hint`], able to ask the student's method about other inputs: when two mistakes
/// predict the student's answer for `call` (a highlight missing, or mirrored the wrong
/// way where the wrong mirror gives none), each is held against the student's answers
/// (`ask`) for the inputs of [`probes`], where they differ, and the one that predicts the
/// most of them wins.
#[must_use]
pub fn hint_asking(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
    ask: &dyn Fn(&Call) -> Option<Answer>,
) -> Option<String> {
    named_hint_asking(call, yours, reference, ask).map(|(_, text)| text)
}

/// [`hint_asking`], with the name of the rule that gives it.
#[must_use]
pub fn named_hint_asking(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
    ask: &dyn Fn(&Call) -> Option<Answer>,
) -> Option<(&'static str, String)> {
    if let Some(text) = not_a_number(call, yours) {
        return Some(("not a number", text));
    }
    let method = call.method();
    let rules = RULES.iter().filter(|r| r.method == method);
    let near: Vec<(f64, &Rule, String)> = rules
        .clone()
        .filter_map(|rule| {
            rule.prediction(call)
                .map(|(predicted, text)| (apart(&predicted, yours), rule, text))
        })
        .filter(|(d, ..)| *d <= closeness(yours))
        .collect();
    let asked: Vec<(Call, Answer, Answer)> = if near.len() > 1 {
        probes(call)
            .into_iter()
            .filter_map(|probe| {
                let theirs = ask(&probe)?;
                let reference = probe.run(&crate::stages::kernels::Robust);
                Some((probe, theirs, reference))
            })
            .collect()
    } else {
        Vec::new()
    };
    // The most probes predicted, then the nearest, then the first in the table.
    let score = |rule: &Rule| {
        asked
            .iter()
            .filter(|(probe, theirs, reference)| {
                let predicted = rule.prediction(probe).map_or(*reference, |(a, _)| a);
                apart(&predicted, theirs) <= closeness(theirs)
            })
            .count()
    };
    let best = near
        .into_iter()
        .map(|(d, rule, text)| (score(rule), d, rule.name, text))
        .fold(
            None,
            |best: Option<(usize, f64, &'static str, String)>, next| match best {
                Some(b) if b.0 > next.0 || (b.0 == next.0 && b.1 <= next.1) => Some(b),
                _ => Some(next),
            },
        );
    if let Some((_, _, name, text)) = best {
        return Some((name, text));
    }
    rules.into_iter().find_map(|rule| match rule.test {
        Test::Tells(f) => f(call, yours, reference).map(|text| (rule.name, text)),
        Test::Predicts(_) => None,
    })
}

/// Other inputs of `call`'s method on which its common mistakes give answers apart from
/// each other (and from the reference's), to tell apart two mistakes that predict the same
/// answer for `call`.
///
/// ```text
/// light_intensity   V = Rl, and V = −Rl with α = 1      Rl = 2 (n · L) n − L
/// weights           weight 0.5, Ks 0.3, Kt 0.6
/// combine           Il, Is, It of different sizes, Ks 0.3, Kt 0.6
/// ```
#[must_use]
pub fn probes(call: &Call) -> Vec<Call> {
    match call {
        Call::LightIntensity(at) => {
            let rl = reflect(-at.l, at.n).normalize_or_zero();
            let specular = if at.specular > 0.0 { at.specular } else { 0.5 };
            let peak = crate::stages::shading::LightAtPoint {
                v: rl,
                specular,
                ..*at
            };
            let opposite = crate::stages::shading::LightAtPoint {
                v: -rl,
                specular,
                shininess: 1.0,
                ..*at
            };
            vec![Call::LightIntensity(peak), Call::LightIntensity(opposite)]
        }
        Call::Weights { .. } => vec![Call::Weights {
            weight: 0.5,
            ks: 0.3,
            kt: 0.6,
        }],
        Call::Combine { .. } => vec![Call::Combine {
            il: Color::new(0.1, 0.2, 0.3),
            ks: 0.3,
            is: Color::new(0.5, 0.4, 0.2),
            kt: 0.6,
            it: Color::new(0.7, 0.1, 0.9),
        }],
        _ => Vec::new(),
    }
}

/// How far apart two answers are: the largest difference of their components (infinite
/// for answers of different kinds, or one missing where the other is given).
pub(super) fn apart(a: &Answer, b: &Answer) -> f64 {
    match (a, b) {
        (Answer::Hit(Some(a)), Answer::Hit(Some(b))) | (Answer::Number(a), Answer::Number(b)) => {
            (a - b).abs()
        }
        (Answer::Vector(a), Answer::Vector(b))
        | (Answer::Color(a), Answer::Color(b))
        | (Answer::Point(a), Answer::Point(b))
        | (Answer::Direction(Some(a)), Answer::Direction(Some(b))) => distance(*a, *b),
        (Answer::Weights(a, b), Answer::Weights(c, d)) => (a - c).abs().max((b - d).abs()),
        (Answer::ShadowRay(Some((a, _))), Answer::ShadowRay(Some((b, _)))) => {
            distance(a.direction, b.direction)
        }
        (Answer::Hit(None), Answer::Hit(None))
        | (Answer::Direction(None), Answer::Direction(None)) => 0.0,
        (Answer::Flag(a), Answer::Flag(b)) if a == b => 0.0,
        _ => f64::INFINITY,
    }
}

/// How near a predicted answer must be to be the student's: a millionth of a millionth of
/// its size, far wider than rounding, far narrower than any other mistake.
pub(super) fn closeness(answer: &Answer) -> f64 {
    let size = match answer {
        Answer::Hit(Some(t)) | Answer::Number(t) => t.abs(),
        Answer::Vector(v) | Answer::Color(v) | Answer::Point(v) | Answer::Direction(Some(v)) => {
            v.abs().max_element()
        }
        Answer::Weights(a, b) => a.abs().max(b.abs()),
        _ => 1.0,
    };
    1e-9 * size.max(1.0)
}

/// A hint for an answer that is not a number at all; a shadow ray with an infinite `t_max`
/// is another mistake ([`shadow_past_light`]).
fn not_a_number(call: &Call, answer: &Answer) -> Option<String> {
    let bad = match answer {
        Answer::Hit(Some(t)) | Answer::Number(t) => !t.is_finite(),
        Answer::Vector(v) | Answer::Color(v) | Answer::Point(v) | Answer::Direction(Some(v)) => {
            !is_finite3(*v)
        }
        Answer::Weights(a, b) => !(a.is_finite() && b.is_finite()),
        Answer::ShadowRay(Some((ray, t_max))) => {
            !(is_finite3(ray.origin) && is_finite3(ray.direction)) || t_max.is_nan()
        }
        _ => false,
    };
    let excluded = match call {
        Call::IntersectSphere { .. } => "B² − 4C < 0",
        Call::IntersectPolygon { .. } => "d · n = 0",
        Call::Refract { .. } => "k < 0, total internal reflection",
        _ => "a zero length, a zero denominator",
    };
    bad.then(|| {
        format!(
            "not a number (NaN or infinity): a division by zero or the square root of a \
             negative number; check the case the formula excludes ({excluded})"
        )
    })
}

// The sphere (slides 14-16).

/// `A`, `B`, `C` of the lecture's quadratic, its discriminant and the scale of `t`.
fn quadratic(call: &Call) -> Option<(f64, f64, f64, f64, f64)> {
    let Call::IntersectSphere { ray, sphere, .. } = call else {
        return None;
    };
    let d = ray.direction;
    let f = ray.origin - sphere.center;
    let (a, b, c) = (
        d.dot(d),
        2.0 * d.dot(f),
        f.dot(f) - sphere.radius * sphere.radius,
    );
    Some((
        a,
        b,
        c,
        b * b - 4.0 * a * c,
        (f.length() + sphere.radius) / d.length(),
    ))
}

fn sphere_far_root(call: &Call) -> Option<(Answer, String)> {
    let Call::IntersectSphere { t_max, .. } = call else {
        return None;
    };
    let (a, b, _, disc, _) = quadratic(call)?;
    let (near, far) = (
        (-b - disc.sqrt()) / (2.0 * a),
        (-b + disc.sqrt()) / (2.0 * a),
    );
    (disc > 0.0 && near > 0.0 && far < *t_max).then(|| {
        (
            Answer::Hit(Some(far)),
            "the far root taken: the hit is the smallest t > 0, t = (−B − √(B² − 4C)) / 2 when \
             it is positive"
                .into(),
        )
    })
}

fn sphere_without_a(call: &Call) -> Option<(Answer, String)> {
    let Call::IntersectSphere { ray, t_max, .. } = call else {
        return None;
    };
    let (a, b, c, _, _) = quadratic(call)?;
    let disc = b * b - 4.0 * c;
    if (a - 1.0).abs() <= 1e-6 || disc < 0.0 {
        return None;
    }
    let t = [(-b - disc.sqrt()) / 2.0, (-b + disc.sqrt()) / 2.0]
        .into_iter()
        .find(|&t| t > 0.0 && t < *t_max)?;
    Some((
        Answer::Hit(Some(t)),
        format!(
            "A forgotten: A = d · d, which is 1 only for a unit direction; here |d| = {}",
            ray.direction.length()
        ),
    ))
}

fn negative_t(_: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    matches!(yours, Answer::Hit(Some(t)) if *t < 0.0).then(|| {
        "t < 0 accepted: a root behind the ray's start is no hit (slide 16: if t < 0 the \
         intersection point is invalid)"
            .into()
    })
}

fn sphere_own_start(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (_, _, _, _, scale) = quadratic(call)?;
    matches!(yours, Answer::Hit(Some(t)) if t.abs() <= 1e-9 * scale).then(|| {
        "a root within rounding error of 0 is the ray's own start point, not a hit: a ray that \
         starts on the surface finds it again (shadow acne). Reject roots that small, or start \
         secondary rays just off the surface (spawn_origin; lesson 10)"
            .into()
    })
}

fn sphere_starts_inside(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let (_, _, c, _, _) = quadratic(call)?;
    matches!((yours, reference), (Answer::Hit(None), Answer::Hit(Some(_))) if c < 0.0).then(|| {
        "the ray starts inside the sphere: its near root is negative and the far root is the hit"
            .into()
    })
}

fn sphere_miss(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let Call::IntersectSphere { ray, .. } = call else {
        return None;
    };
    let (a, _, _, disc, _) = quadratic(call)?;
    match (yours, reference) {
        (Answer::Hit(None), Answer::Hit(Some(_))) if (a - 1.0).abs() > 1e-6 => Some(format!(
            "a miss where there is a hit: the lecture's B² − 4C takes a unit direction (A = d · d \
             = 1); here |d| = {}, and the discriminant is B² − 4AC",
            ray.direction.length()
        )),
        (Answer::Hit(Some(_)), Answer::Hit(None)) if disc < 0.0 => {
            Some("B² − 4C < 0: the ray misses the sphere (slide 16)".into())
        }
        _ => None,
    }
}

fn sphere_extra_hit(_: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    matches!((yours, reference), (Answer::Hit(Some(t)), Answer::Hit(None)) if t.is_finite()).then(
        || {
            "a hit where the reference has none: check t_max (hits beyond it are not wanted) and \
             that both roots are > 0"
                .into()
        },
    )
}

fn normal_inward(call: &Call) -> Option<(Answer, String)> {
    let Call::SphereNormal { sphere, p } = call else {
        return None;
    };
    let outward = (*p - sphere.center) / sphere.radius;
    Some((
        Answer::Vector(-outward),
        "the normal points into the sphere: n = (p − c) / R".into(),
    ))
}

fn normal_not_divided(call: &Call) -> Option<(Answer, String)> {
    let Call::SphereNormal { sphere, p } = call else {
        return None;
    };
    (sphere.radius != 1.0).then(|| {
        (
            Answer::Vector(*p - sphere.center),
            "not divided by R: the normal must be unit, n = (p − c) / R".into(),
        )
    })
}

// Where a secondary ray starts.

/// How far the answer's origin is off the surface, on the side `direction` leaves on.
fn spawn_offset(call: &Call, yours: &Answer) -> Option<(f64, f64, f64)> {
    let (Call::SpawnOrigin { surface, direction }, Answer::Point(origin)) = (call, yours) else {
        return None;
    };
    let n = surface.outward_normal;
    let side = direction.dot(n).signum();
    let off = (*origin - surface.point).dot(n) * side;
    let needed = n.abs().dot(surface.error);
    let far = 1e-3 * 1f64.max(surface.point.abs().max_element());
    Some((off, needed, far))
}

fn spawn_below(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (off, needed, _) = spawn_offset(call, yours)?;
    (off < -0.5 * needed).then(|| {
        "the ray starts behind the surface, on the side it does not leave on: move its start \
         along the normal towards the side the direction goes (the sign of direction · n)"
            .into()
    })
}

fn spawn_too_far(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (Call::SpawnOrigin { surface, .. }, Answer::Point(origin)) = (call, yours) else {
        return None;
    };
    let (_, _, far) = spawn_offset(call, yours)?;
    ((*origin - surface.point).abs().max_element() > far).then(|| {
        format!(
            "the ray starts {:.3e} from the hit point: an offset that large skips what is near \
             the surface; it need only be past p's rounding error",
            (*origin - surface.point).length()
        )
    })
}

// The polygon (slides 17-20).

fn polygon_plane(call: &Call) -> Option<(f64, f64)> {
    let Call::IntersectPolygon { ray, polygon, .. } = call else {
        return None;
    };
    let n = polygon.lecture_normal();
    let d_dot_n = ray.direction.dot(n);
    Some((d_dot_n, (polygon.vertices[0] - ray.origin).dot(n) / d_dot_n))
}

fn polygon_parallel(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let (d_dot_n, _) = polygon_plane(call)?;
    matches!((yours, reference), (Answer::Hit(Some(_)), Answer::Hit(None)) if d_dot_n == 0.0).then(
        || {
            "d · n = 0: the ray is parallel to the plane, there is no intersection (slide 18)"
                .into()
        },
    )
}

fn polygon_rejected_inside(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let (_, plane_t) = polygon_plane(call)?;
    matches!((yours, reference), (Answer::Hit(None), Answer::Hit(Some(e)))
        if (plane_t - e).abs() <= 1e-6 * e.abs().max(1.0))
    .then(|| {
        "the point where the ray meets the plane is inside, but it was rejected: qi = n × (pi+1 \
         − pi) points into the polygon, and inside means (pt − pi) · qi ≥ 0 for every edge (≥, \
         so that an edge counts as inside)"
            .into()
    })
}

fn polygon_accepted_outside(_: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    matches!(
        (yours, reference),
        (Answer::Hit(Some(_)), Answer::Hit(None))
    )
    .then(|| {
        "a point outside the polygon accepted: it must be on the inner side of every edge, \
         (pt − pi) · qi ≥ 0 for all i"
            .into()
    })
}

// The local intensity (slide 8).

fn ambient_parts(call: &Call) -> Option<(Color, f64, Color)> {
    match call {
        Call::Ambient { ia, kd, color } => Some((*ia, *kd, *color)),
        _ => None,
    }
}

fn ambient_missing(call: &Call) -> Option<(Answer, String)> {
    ambient_parts(call)?;
    Some((
        Answer::Color(Color::ZERO),
        "the ambient term is missing: Ia · Kd · Cd".into(),
    ))
}

fn ambient_without_kd(call: &Call) -> Option<(Answer, String)> {
    let (ia, _, color) = ambient_parts(call)?;
    Some((
        Answer::Color(ia * color),
        "Kd missing: ambient = Ia · Kd · Cd".into(),
    ))
}

fn ambient_without_color(call: &Call) -> Option<(Answer, String)> {
    let (ia, kd, _) = ambient_parts(call)?;
    Some((
        Answer::Color(ia * kd),
        "the surface colour Cd missing: ambient = Ia · Kd · Cd".into(),
    ))
}

/// One light's diffuse term and highlight, as the reference computes them.
fn light_terms(call: &Call) -> Option<(&crate::stages::shading::LightAtPoint, Color, Color)> {
    let Call::LightIntensity(at) = call else {
        return None;
    };
    let diffuse = at.kd * at.color * at.n.dot(at.l).max(0.0);
    let highlight = Color::splat(phong_highlight(at.specular, at.shininess, at.n, at.l, at.v));
    Some((at, diffuse, highlight))
}

/// The highlight `Ksp · x^α` for the mirror direction `r`, clamped at `r · V ≤ 0` or not.
fn highlight_along(at: &crate::stages::shading::LightAtPoint, r: Vec3, clamped: bool) -> Color {
    let rv = r.dot(at.v);
    Color::splat(if clamped && rv <= 0.0 {
        0.0
    } else {
        at.specular * rv.powf(at.shininess)
    })
}

fn light_without_reaching(call: &Call) -> Option<(Answer, String)> {
    let (_, diffuse, highlight) = light_terms(call)?;
    Some((
        Answer::Color(diffuse + highlight),
        "Sj · Ij missing: each light's term is multiplied by the light's colour and what its \
         shadow ray let through"
            .into(),
    ))
}

fn light_without_highlight(call: &Call) -> Option<(Answer, String)> {
    let (at, diffuse, _) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * diffuse),
        "the highlight Ksp · (Rl · V)^α is missing".into(),
    ))
}

fn light_without_diffuse(call: &Call) -> Option<(Answer, String)> {
    let (at, _, highlight) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * highlight),
        "the diffuse term Kd · Cd · (n · L) is missing".into(),
    ))
}

fn light_wrong_mirror(call: &Call) -> Option<(Answer, String)> {
    let (at, diffuse, _) = light_terms(call)?;
    let wrong = highlight_along(at, reflect(at.l, at.n), true);
    Some((
        Answer::Color(at.reaching * (diffuse + wrong)),
        "Rl is the mirror of L about n: Rl = 2 (n · L) n − L".into(),
    ))
}

fn light_unclamped(call: &Call) -> Option<(Answer, String)> {
    let (at, diffuse, _) = light_terms(call)?;
    let rl = reflect(-at.l, at.n);
    (rl.dot(at.v) < 0.0 && at.specular > 0.0).then(|| {
        (
            Answer::Color(at.reaching * (diffuse + highlight_along(at, rl, false))),
            "(Rl · V)^α taken for Rl · V < 0: the viewer is away from the mirror direction and \
             there is no highlight (0 when Rl · V ≤ 0)"
                .into(),
        )
    })
}

fn light_without_kd(call: &Call) -> Option<(Answer, String)> {
    let (at, _, highlight) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * (at.color * at.n.dot(at.l).max(0.0) + highlight)),
        "Kd missing from the diffuse term Kd · Cd · (n · L)".into(),
    ))
}

// Shadow rays (slides 22-24).

fn shadow_skipped(_: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    matches!(yours, Answer::Flag(false)).then(|| {
        "a light in front of the surface (n · L > 0) needs a shadow ray; only n · L ≤ 0 skips \
         it (slide 24)"
            .into()
    })
}

/// The shadow ray's origin and light, and the student's ray.
fn shadow_parts(call: &Call, yours: &Answer) -> Option<(Vec3, Vec3, crate::ground::ray::Ray, f64)> {
    let (Call::ShadowRay { origin, light }, Answer::ShadowRay(Some((ray, t_max)))) = (call, yours)
    else {
        return None;
    };
    Some((*origin, *light, *ray, *t_max))
}

fn shadow_unnormalised(call: &Call) -> Option<(Answer, String)> {
    let Call::ShadowRay { origin, light } = call else {
        return None;
    };
    let towards = *light - *origin;
    let ray = crate::ground::ray::Ray {
        origin: *origin,
        direction: towards,
    };
    ((towards.length() - 1.0).abs() > 1e-9).then(|| {
        (
            Answer::ShadowRay(Some((ray, towards.length()))),
            "the direction is not normalised: d = L = normalize(light − origin)".into(),
        )
    })
}

fn shadow_moved(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, _, ray, _) = shadow_parts(call, yours)?;
    (ray.origin != origin).then(|| {
        "the shadow ray must start at the origin it is given: where a secondary ray starts, \
         just off the surface, is already decided (spawn_origin)"
            .into()
    })
}

fn shadow_away(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, light, ray, _) = shadow_parts(call, yours)?;
    (distance(ray.direction, -(light - origin).normalize()) < 1e-9).then(|| {
        "the shadow ray points away from the light: d = L = normalize(light − origin)".into()
    })
}

fn shadow_past_light(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, light, _, t_max) = shadow_parts(call, yours)?;
    (t_max > (light - origin).length()).then(|| {
        "the shadow ray goes past its light: it must stop at the light, t_max ≤ |light − origin| \
         (an object behind the light does not shade the point)"
            .into()
    })
}

fn shadow_none(_: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    matches!(
        (yours, reference),
        (Answer::ShadowRay(None), Answer::ShadowRay(Some(_)))
    )
    .then(|| "there is a shadow ray to every light that is not at the point (slide 23)".into())
}

fn filter_kt(call: &Call) -> Option<f64> {
    match call {
        Call::ShadowFilter { kt } => Some(*kt),
        _ => None,
    }
}

fn filter_complement(call: &Call) -> Option<(Answer, String)> {
    let kt = filter_kt(call)?;
    Some((
        Answer::Number(1.0 - kt),
        "filtered by (1 − Kt): Kt is the share a surface lets through, S = Π Kt, so an opaque \
         surface (Kt = 0) blocks the light and clear glass lets most of it through"
            .into(),
    ))
}

fn filter_missing(call: &Call) -> Option<(Answer, String)> {
    filter_kt(call)?;
    Some((
        Answer::Number(1.0),
        "the surface lets all the light through: a crossing of a surface lets Kt of it through, \
         and none where Kt = 0"
            .into(),
    ))
}

fn filter_blocks(call: &Call) -> Option<(Answer, String)> {
    filter_kt(call)?;
    Some((
        Answer::Number(0.0),
        "a transparent surface blocks all the light: \
         a partially transparent object lets Kt of the light through (slide 24)"
            .into(),
    ))
}

// Reflection: the pseudocode's reflection direction (slide 12).

fn reflect_parts(call: &Call) -> Option<(Vec3, Vec3)> {
    match call {
        Call::Reflect { d, n } => Some((*d, *n)),
        _ => None,
    }
}

fn reflect_flipped(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(-(d - 2.0 * d.dot(n) * n)),
        "the sign is flipped: R = d − 2 (d · n) n".into(),
    ))
}

fn reflect_plus(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(d + 2.0 * d.dot(n) * n),
        "the sign of the 2 (d · n) n term: R = d − 2 (d · n) n".into(),
    ))
}

fn reflect_half(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(d - d.dot(n) * n),
        "the factor 2 is missing: R = d − 2 (d · n) n".into(),
    ))
}

// Refraction (slides 25-26).

/// `d`, the normal turned to face it, `ηr`, `cos θi` and the radicand.
fn snell_parts(call: &Call) -> Option<(Vec3, Vec3, f64, f64, f64)> {
    let Call::Refract { d, n, eta_i, eta_t } = call else {
        return None;
    };
    let n = crate::stages::refraction::facing(*d, *n);
    let eta_r = eta_i / eta_t;
    let cos_i = (-*d).dot(n);
    Some((*d, n, eta_r, cos_i, refraction_radicand(cos_i, eta_r)))
}

fn refract_inverted(call: &Call) -> Option<(Answer, String)> {
    let (d, n, eta_r, _, _) = snell_parts(call)?;
    Some((
        Answer::Direction(refract(d, n, 1.0 / eta_r)),
        "η inverted: ηr = ηi / ηt, the index of the medium the light leaves over the one it \
         enters"
            .into(),
    ))
}

fn refract_unturned(call: &Call) -> Option<(Answer, String)> {
    let Call::Refract { d, n, eta_i, eta_t } = call else {
        return None;
    };
    (d.dot(*n) > 0.0).then(|| {
        (
            Answer::Direction(refract(*d, *n, eta_i / eta_t)),
            "inside the object the normal points the way the ray goes: turn it to face the ray \
             (n' = −n when d · n > 0) before using Snell's law"
                .into(),
        )
    })
}

fn refract_straight(call: &Call) -> Option<(Answer, String)> {
    let (d, ..) = snell_parts(call)?;
    Some((
        Answer::Direction(Some(d)),
        "the ray goes straight through: T bends by Snell's law".into(),
    ))
}

fn refract_reversed(call: &Call) -> Option<(Answer, String)> {
    let (d, n, eta_r, ..) = snell_parts(call)?;
    let t = refract(d, n, eta_r)?;
    Some((
        Answer::Direction(Some(-t)),
        "the direction is reversed: T goes on into the other medium".into(),
    ))
}

fn refract_with_d(call: &Call) -> Option<(Answer, String)> {
    let (d, n, eta_r, ..) = snell_parts(call)?;
    let (cos_d, k_d) = (n.dot(d), refraction_radicand(n.dot(d), eta_r));
    (k_d >= 0.0).then(|| {
        (
            Answer::Direction(Some(
                ((eta_r * cos_d - k_d.sqrt()) * n - eta_r * d).normalize(),
            )),
            "I = −d, the way back along the incoming ray: cos θi = n · I is positive".into(),
        )
    })
}

fn refract_total_internal(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let (.., k) = snell_parts(call)?;
    match (yours, reference) {
        (Answer::Direction(Some(_)), Answer::Direction(None)) => Some(format!(
            "total internal reflection ignored: 1 − ηr² (1 − cos² θi) = {} < 0, the square \
             root is imaginary and there is no refracted ray (return None)",
            digits(k)
        )),
        (Answer::Direction(None), Answer::Direction(Some(_))) => Some(format!(
            "None where the light gets through: total internal reflection only when \
             1 − ηr² (1 − cos² θi) < 0, and here it is {}",
            digits(k)
        )),
        _ => None,
    }
}

// The recursion (slide 12).

fn weights_parts(call: &Call) -> Option<(f64, f64, f64)> {
    match call {
        Call::Weights { weight, ks, kt } => Some((*weight, *ks, *kt)),
        _ => None,
    }
}

fn weights_both_ks(call: &Call) -> Option<(Answer, String)> {
    let (w, ks, _) = weights_parts(call)?;
    Some((
        Answer::Weights(w * ks, w * ks),
        "both branches weighted by Ks: the refraction ray's weight is weight · Kt (Wt = Kt)".into(),
    ))
}

fn weights_swapped(call: &Call) -> Option<(Answer, String)> {
    let (w, ks, kt) = weights_parts(call)?;
    Some((
        Answer::Weights(w * kt, w * ks),
        "Ks and Kt swapped: the reflection ray carries weight · Ks, the refraction ray weight · Kt"
            .into(),
    ))
}

fn weights_without_weight(call: &Call) -> Option<(Answer, String)> {
    let (w, ks, kt) = weights_parts(call)?;
    (w != 1.0).then(|| {
        (
            Answer::Weights(ks, kt),
            "the parent's weight is missing: a child's weight is its share of the pixel, \
             weight · Ks and weight · Kt"
                .into(),
        )
    })
}

fn weights_without_coefficients(call: &Call) -> Option<(Answer, String)> {
    let (w, ..) = weights_parts(call)?;
    Some((
        Answer::Weights(w, w),
        "Ks and Kt missing: the children's weights are weight · Ks and weight · Kt".into(),
    ))
}

/// `Il`, `Ks`, `Is`, `Kt`, `It` of a combine call.
fn sum_parts(call: &Call) -> Option<(Color, f64, Color, f64, Color)> {
    match call {
        Call::Combine { il, ks, is, kt, it } => Some((*il, *ks, *is, *kt, *it)),
        _ => None,
    }
}

fn combine_multiplied(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il * (ks * is) * (kt * it)),
        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It".into(),
    ))
}

fn combine_partly_multiplied(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il * ks * is + kt * it),
        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It".into(),
    ))
}

fn combine_unweighted(call: &Call) -> Option<(Answer, String)> {
    let (il, _, is, _, it) = sum_parts(call)?;
    Some((
        Answer::Color(il + is + it),
        "Ks and Kt missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}

fn combine_swapped(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il + kt * is + ks * it),
        "Ks and Kt swapped: Ks weighs the reflection, Kt the refraction".into(),
    ))
}

fn combine_without_local(call: &Call) -> Option<(Answer, String)> {
    let (_, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(ks * is + kt * it),
        "Il missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}

fn combine_local_only(call: &Call) -> Option<(Answer, String)> {
    let (il, ..) = sum_parts(call)?;
    Some((
        Answer::Color(il),
        "Is and It missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::kernels::Robust;

    /// The rule of `name` that predicts answers to light_intensity.
    fn light_rule(name: &str) -> &'static Rule {
        RULES
            .iter()
            .find(|r| r.method == Method::LightIntensity && r.name == name)
            .unwrap()
    }

    #[test]
    fn two_mistakes_with_one_answer_are_told_apart_by_asking_the_student() {
        // The viewer at the mirror direction: the highlight missing and the highlight
        // mirrored the wrong way (none there) give the same answer, the diffuse term.
        let l = Vec3::new(0.6, 0.8, 0.0);
        let at = crate::stages::shading::LightAtPoint {
            n: Vec3::Y,
            l,
            v: Vec3::new(-0.6, 0.8, 0.0),
            kd: 0.5,
            color: Color::ONE,
            specular: 0.5,
            shininess: 10.0,
            reaching: Color::ONE,
        };
        let call = Call::LightIntensity(at);
        let reference = call.run(&Robust);
        let missing = light_rule("highlight missing");
        let mirrored = light_rule("Rl mirrored wrong");
        let yours = missing.prediction(&call).unwrap().0;
        assert_eq!(
            apart(&yours, &mirrored.prediction(&call).unwrap().0),
            0.0,
            "both mistakes give this answer"
        );
        for rule in [missing, mirrored] {
            let ask = |probe: &Call| rule.prediction(probe).map(|(a, _)| a);
            let (name, _) = named_hint_asking(&call, &yours, &reference, &ask).unwrap();
            assert_eq!(name, rule.name);
        }
    }

    #[test]
    fn the_sphere_hints_write_the_discriminant_as_its_formula_does() {
        let discriminant = crate::teach::explain::formulas::formula("sphere.discriminant").text;
        assert_eq!(discriminant, "B² − 4C");
        let ray = |d: Vec3| crate::ground::ray::Ray {
            origin: Vec3::new(0.0, 0.0, -5.0),
            direction: d,
        };
        let sphere = crate::geometry::sphere::Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let mut texts = Vec::new();
        for (d, yours) in [
            (Vec3::new(0.0, 0.0, 2.0), Answer::Hit(None)),
            (Vec3::new(0.0, 1.0, 0.0), Answer::Hit(Some(1.0))),
            (Vec3::Z, Answer::Hit(Some(f64::NAN))),
            (Vec3::Z, Answer::Hit(Some(6.0))),
        ] {
            let call = Call::IntersectSphere {
                ray: ray(d),
                sphere,
                t_max: f64::INFINITY,
            };
            texts.push(hint(&call, &yours, &call.run(&Robust)).unwrap());
        }
        for text in &texts {
            assert!(
                !text.contains("4AC") || text.contains(discriminant),
                "{text} names B² − 4AC without the formula's {discriminant}"
            );
        }
        assert!(texts[0].contains("B² − 4AC") && texts[0].contains(discriminant));
    }

    #[test]
    fn a_number_that_is_not_one_gets_that_hint_alone() {
        let call = Call::Refract {
            d: Vec3::new(0.0, -1.0, 0.0),
            n: Vec3::Y,
            eta_i: 1.0,
            eta_t: 1.5,
        };
        let yours = Answer::Direction(Some(Vec3::splat(f64::NAN)));
        let (name, text) = named_hint(&call, &yours, &call.run(&Robust)).unwrap();
        assert_eq!(name, "not a number");
        assert!(!text.contains("normalize"), "{text}");
    }
}
