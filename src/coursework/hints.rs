//! Hints: a wrong answer held against the common mistakes, each a named rule of [`RULES`].
//!
//! A rule either predicts the answer its mistake gives for the call's inputs (the far root,
//! `1 − Kt`, both branches weighted by `Ks`, ...), or tells a plain fault of the answer
//! itself (`t < 0`, a shadow ray that goes past its light). The hint is the rule whose
//! predicted answer is nearest to the student's, when one is near it; otherwise the first
//! rule that tells a fault. An answer that is not a number gets that hint alone.

use crate::ground::math::{is_finite3, Color};
use crate::stages::reflection::reflect;

use super::assignment::Method;
use super::call::{Answer, Call};
use super::measure::distance;
use super::mistakes::*;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;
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
