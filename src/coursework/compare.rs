//! Is an answer right? A student's answer against the reference's, quantity by quantity,
//! each with its own tolerance.
//!
//! ```text
//! |yours − reference| ≤ k · u · scale        u = 2⁻⁵³, k per quantity (Tolerance), scale:
//!   t (intersect_sphere)       (|e − c| + R) / |d|
//!   t (intersect_polygon)      (|e − p0| + max |pi − p0|) / |d|
//!   normal, direction          1                       (vectors: the largest component)
//!   direction (refract)        1 + ηr / √max(k, u)     (T is that sensitive near the critical angle)
//!   local (ambient)            max(1, |Ia|·Kd·|Cd|)
//!   local (a light's term)     max(1, |Sj·Ij|) · (Kd·|Cd| + Ksp·max(1, α))
//!   color (combine)            max(1, |Il| + Ks·|Is| + Kt·|It|)
//!   weight (weights), share (shadow_filter)   max(1, |answer|)
//! ```
//! Yes/no answers have a band where rounding decides them (a tangent ray, a ray through an
//! edge, the critical angle within an ulp): a case marks such inputs `either`, and then both
//! answers are right as long as the one given is a valid number. Where a secondary ray
//! starts is judged by what it must do rather than by its digits: on the surface or off it
//! on the side the ray leaves on, and at most 10⁻³ of the scene's scale away (a start on
//! the surface is right with a test that rejects roots within rounding error of 0; the
//! scene cases tell whether the two together give shadow acne). A shadow ray must start
//! where it is given, point at its light and stop within 10⁻³ of its length before it.
//! Shooting a shadow ray that the lecture says is not needed (`N · L ≤ 0`) changes no
//! colour: it is a note, not a mistake.

use serde::{Deserialize, Serialize};

use crate::ground::math::{is_finite3, Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::Ray;

use super::call::{Answer, Call};
use super::hints;
use super::measure::{distance, largest};

/// The `k` of each quantity's tolerance `k · u · scale` (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tolerance {
    /// An intersection's `t`.
    pub t: f64,
    /// A sphere's normal.
    pub normal: f64,
    /// A reflected, refracted or shadow ray's direction.
    pub direction: f64,
    /// A term of the local intensity.
    pub local: f64,
    /// A ray's colour.
    pub color: f64,
    /// A child ray's weight, and the share of light a surface lets through.
    pub weight: f64,
}

impl Default for Tolerance {
    /// Wide enough for any sound way of computing the formula (a different order of the
    /// operations, another algebraic form), far too narrow for a mistake.
    fn default() -> Self {
        Self {
            t: 256.0,
            normal: 64.0,
            direction: 64.0,
            local: 1024.0,
            color: 64.0,
            weight: 64.0,
        }
    }
}

/// How an answer compares with the reference's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Verdict {
    /// Within the tolerance (or an equally valid answer inside a band).
    Right,
    /// Right in every colour, but not what the lecture does; the text says what.
    Note(String),
    /// Wrong.
    Wrong(Wrong),
}

/// A wrong answer: which quantity, both values, by how much, and a hint when the answer
/// matches a common mistake.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wrong {
    /// The quantity: `t`, `normal`, `direction`, `local`, `color`, `origin`, `t_max`, `shadow ray`.
    pub quantity: String,
    /// The student's value.
    pub yours: String,
    /// The reference's value.
    pub reference: String,
    /// By how much, against which tolerance (empty for a yes/no answer).
    pub detail: String,
    /// What the mistake looks like, when it is a common one.
    pub hint: Option<String>,
}

/// The scale of the answer's quantity for these inputs (module documentation).
fn scale(call: &Call) -> f64 {
    match call {
        Call::IntersectSphere { ray, sphere, .. } => {
            ((ray.origin - sphere.center).length() + sphere.radius) / ray.direction.length()
        }
        Call::IntersectPolygon { ray, polygon, .. } => {
            let p0 = polygon.vertices[0];
            let size = polygon
                .vertices
                .iter()
                .map(|p| (*p - p0).length())
                .fold(0.0, f64::max);
            ((ray.origin - p0).length() + size) / ray.direction.length()
        }
        Call::Refract { d, n, eta_i, eta_t } => {
            let eta_r = eta_i / eta_t;
            let cos_i = (-*d).dot(*n);
            let k = crate::stages::refraction::refraction_radicand(cos_i, eta_r);
            1.0 + eta_r / k.max(UNIT_ROUNDOFF).sqrt()
        }
        Call::Ambient { ia, kd, color } => 1f64.max(largest(*ia) * kd * largest(*color)),
        Call::LightIntensity(at) => {
            1f64.max(largest(at.reaching))
                * (at.kd * largest(at.color) + at.specular * at.shininess.max(1.0))
        }
        Call::Combine { il, ks, is, kt, it } => {
            1f64.max(largest(*il) + ks.abs() * largest(*is) + kt.abs() * largest(*it))
        }
        Call::Weights { weight, ks, kt } => 1f64.max(weight.abs() * (ks.abs() + kt.abs())),
        _ => 1.0,
    }
}

impl Tolerance {
    fn k(&self, quantity: &str) -> f64 {
        match quantity {
            "t" => self.t,
            "normal" => self.normal,
            "local" => self.local,
            "color" => self.color,
            "weight" | "transmittance" => self.weight,
            _ => self.direction,
        }
    }
}

/// The quantity a call's answer is: `t`, `normal`, `origin`, `local`, `color`, `shadow
/// ray`, `transmittance`, `weight` or `direction`.
#[must_use]
pub fn quantity_of(call: &Call) -> &'static str {
    match call {
        Call::IntersectSphere { .. } | Call::IntersectPolygon { .. } => "t",
        Call::SphereNormal { .. } => "normal",
        Call::Ambient { .. } | Call::LightIntensity(_) => "local",
        Call::Combine { .. } => "color",
        Call::ShootsShadowRay { .. } => "shadow ray",
        Call::SpawnOrigin { .. } => "origin",
        Call::ShadowFilter { .. } => "transmittance",
        Call::Weights { .. } => "weight",
        _ => "direction",
    }
}

/// One answer judged against the reference's: the call, both answers, whether the inputs
/// are inside the band where rounding decides a yes/no answer, and the tolerance of the
/// answer's quantity.
struct Judge<'a> {
    call: &'a Call,
    yours: &'a Answer,
    reference: &'a Answer,
    either: bool,
    /// The quantity the answer is.
    quantity: &'static str,
    /// The `k` of its tolerance.
    k: f64,
    /// Its scale for the call's inputs.
    scale: f64,
}

impl Judge<'_> {
    /// Wrong in `quantity` (by `detail`), with a hint when the answer is a common mistake's.
    fn wrong(&self, quantity: &str, detail: String) -> Verdict {
        Verdict::Wrong(Wrong {
            quantity: quantity.to_string(),
            yours: self.yours.text(),
            reference: self.reference.text(),
            detail,
            hint: hints::hint(self.call, self.yours, self.reference),
        })
    }

    /// By how much a difference `d` is past the tolerance `k · u · scale`, as a report says
    /// it; `None` within the tolerance.
    fn past_tolerance(&self, d: f64) -> Option<String> {
        let bound = self.k * UNIT_ROUNDOFF * self.scale;
        if d <= bound {
            None
        } else {
            Some(format!(
                "|Δ| = {d:.3e} > tolerance {bound:.3e} ({} u × {:.4})",
                self.k, self.scale
            ))
        }
    }

    /// Right when the difference `d` is within the tolerance, else wrong by it.
    fn within(&self, d: f64) -> Verdict {
        self.past_tolerance(d)
            .map_or(Verdict::Right, |detail| self.wrong(self.quantity, detail))
    }

    /// Right when the answer is `valid` (a number) and the difference `d` is within the
    /// tolerance.
    fn valid_within(&self, valid: bool, d: f64) -> Verdict {
        match self.past_tolerance(d) {
            None if valid => Verdict::Right,
            None => self.wrong(self.quantity, String::new()),
            Some(detail) => self.wrong(self.quantity, detail),
        }
    }

    /// An answer that may be none (a miss, no refracted ray): two values are right within
    /// the tolerance of their `difference`; none against a value, or a `valid` value
    /// against none, is right inside the band only.
    fn optional<T: Copy>(
        &self,
        yours: Option<T>,
        reference: Option<T>,
        valid: impl Fn(T) -> bool,
        difference: impl Fn(T, T) -> f64,
    ) -> Verdict {
        match (yours, reference) {
            (Some(a), Some(b)) => self.within(difference(a, b)),
            (None, None) => Verdict::Right,
            (Some(a), None) if self.either && valid(a) => Verdict::Right,
            (None, Some(_)) if self.either => Verdict::Right,
            _ => self.wrong(self.quantity, String::new()),
        }
    }

    /// A yes/no answer: the reference's, or either inside the band; a shadow ray shot where
    /// the lecture needs none is a note.
    fn decision(&self, yours: bool, reference: bool) -> Verdict {
        match (yours, reference) {
            _ if yours == reference || self.either => Verdict::Right,
            (true, false) => Verdict::Note(format!(
                "{}: a shadow ray is shot although N · L ≤ 0; the light is behind the surface, \
                 so the lecture needs none (slide 24). It changes no colour, but costs a ray.",
                self.call.short()
            )),
            _ => self.wrong(self.quantity, String::new()),
        }
    }
}

/// Compares `yours` with `reference`, the answers to `call`; `either` marks inputs inside
/// the band where a yes/no answer is rounding's to decide.
#[must_use]
pub fn compare(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
    either: bool,
    tolerance: &Tolerance,
) -> Verdict {
    let quantity = quantity_of(call);
    let judge = Judge {
        call,
        yours,
        reference,
        either,
        quantity,
        k: tolerance.k(quantity),
        scale: scale(call),
    };
    let wrong = |quantity: &str, detail: String| judge.wrong(quantity, detail);
    match (yours, reference) {
        (Answer::Hit(a), Answer::Hit(b)) => judge.optional(
            *a,
            *b,
            |t| t.is_finite() && t > 0.0,
            // A NaN is as far from the reference's t as can be.
            |a, b| {
                if a.is_nan() {
                    f64::INFINITY
                } else {
                    (a - b).abs()
                }
            },
        ),
        (Answer::Vector(a), Answer::Vector(b)) | (Answer::Color(a), Answer::Color(b)) => {
            judge.within(distance(*a, *b))
        }
        (Answer::Direction(a), Answer::Direction(b)) => judge.optional(
            *a,
            *b,
            |d| is_finite3(d) && (d.length() - 1.0).abs() < 1e-9,
            distance,
        ),
        (Answer::Flag(a), Answer::Flag(b)) => judge.decision(*a, *b),
        (Answer::ShadowRay(a), Answer::ShadowRay(b)) => shadow_ray(call, a, b, tolerance, &wrong),
        (Answer::Point(origin), Answer::Point(_)) => spawn_origin(call, *origin, &wrong),
        (Answer::Number(a), Answer::Number(b)) => judge.valid_within(a.is_finite(), (a - b).abs()),
        (Answer::Weights(a, b), Answer::Weights(c, d)) => judge.valid_within(
            a.is_finite() && b.is_finite(),
            (a - c).abs().max((b - d).abs()),
        ),
        _ => wrong(quantity, "the answer is of another kind".to_string()),
    }
}

/// A shadow ray judged by what it must do (module documentation): start where it is
/// given, point at its light, stop just before it.
fn shadow_ray(
    call: &Call,
    yours: &Option<(Ray, f64)>,
    reference: &Option<(Ray, f64)>,
    tolerance: &Tolerance,
    wrong: &dyn Fn(&str, String) -> Verdict,
) -> Verdict {
    let Call::ShadowRay { origin, light } = call else {
        return wrong("shadow ray", String::new());
    };
    let (ray, t_max) = match (yours, reference) {
        (None, None) => return Verdict::Right,
        (Some(a), Some(_)) => a,
        _ => return wrong("shadow ray", String::new()),
    };
    if ray.origin != *origin {
        return wrong(
            "origin",
            format!(
                "the shadow ray starts {:.3e} from the origin it is given",
                (ray.origin - *origin).length()
            ),
        );
    }
    let towards = (*light - *origin).normalize();
    let bound = tolerance.direction * UNIT_ROUNDOFF;
    let d = distance(ray.direction, towards);
    if d > bound {
        return wrong(
            "direction",
            format!("|Δ| = {d:.3e} from normalize(light − origin), tolerance {bound:.3e}"),
        );
    }
    let length = (*light - *origin).length();
    if !(t_max.is_finite()
        && *t_max >= length * (1.0 - 1e-3)
        && *t_max <= length * (1.0 + 4.0 * UNIT_ROUNDOFF))
    {
        return wrong(
            "t_max",
            format!("the light is {length} away: t_max must be at most that and within 10⁻³ of it"),
        );
    }
    Verdict::Right
}

/// Where a secondary ray starts, judged by what it must do (module documentation): on the
/// surface, or off it on the side the ray leaves on, and near the hit point.
fn spawn_origin(call: &Call, origin: Vec3, wrong: &dyn Fn(&str, String) -> Verdict) -> Verdict {
    let Call::SpawnOrigin { surface, direction } = call else {
        return wrong("origin", String::new());
    };
    let (p, n) = (surface.point, surface.outward_normal);
    let side = direction.dot(n).signum();
    let needed = n.abs().dot(surface.error);
    let off = (origin - p).dot(n) * side;
    let far = 1e-3 * 1f64.max(largest(p));
    if !is_finite3(origin) || off < -0.5 * needed || largest(origin - p) > far {
        return wrong(
            "origin",
            format!(
                "the origin is {off:.3e} off the surface on the side the ray leaves on; it must \
                 be on the surface or past it (p's rounding error is {needed:.3e}) and at most \
                 {far:.1e} away"
            ),
        );
    }
    Verdict::Right
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sphere::Sphere;
    use crate::ground::math::Vec3;
    use crate::stages::kernels::Robust;

    use crate::stages::Stages;

    fn sphere_call(d: Vec3) -> Call {
        Call::IntersectSphere {
            ray: Ray {
                origin: Vec3::new(0.0, 0.0, -5.0),
                direction: d,
            },
            sphere: Sphere {
                center: Vec3::ZERO,
                radius: 1.0,
            },
            t_max: f64::INFINITY,
        }
    }

    #[test]
    fn a_few_ulps_are_right_and_a_far_root_is_wrong() {
        let call = sphere_call(Vec3::Z);
        let reference = call.run(&Robust);
        assert_eq!(reference, Answer::Hit(Some(4.0)));
        let close = Answer::Hit(Some(4.0 + 8.0 * f64::EPSILON));
        assert_eq!(
            compare(&call, &close, &reference, false, &Tolerance::default()),
            Verdict::Right
        );
        let far = Answer::Hit(Some(6.0));
        let Verdict::Wrong(wrong) = compare(&call, &far, &reference, false, &Tolerance::default())
        else {
            panic!("the far root must be wrong");
        };
        assert_eq!(wrong.quantity, "t");
        // Scale (|e − c| + R)/|d| = 6: the tolerance is 256 u · 6.
        assert!(wrong.detail.contains("256 u × 6.0000"), "{}", wrong.detail);
        assert!(wrong.hint.unwrap().contains("far root"));
    }

    #[test]
    fn inside_the_band_both_answers_are_right_if_valid() {
        let call = sphere_call(Vec3::Z);
        let miss = Answer::Hit(None);
        let hit = Answer::Hit(Some(4.0));
        assert_eq!(
            compare(&call, &miss, &hit, true, &Tolerance::default()),
            Verdict::Right
        );
        assert_eq!(
            compare(&call, &hit, &miss, true, &Tolerance::default()),
            Verdict::Right
        );
        let nan = Answer::Hit(Some(f64::NAN));
        assert!(matches!(
            compare(&call, &nan, &miss, true, &Tolerance::default()),
            Verdict::Wrong(_)
        ));
    }

    #[test]
    fn an_unneeded_shadow_ray_is_a_note() {
        let call = Call::ShootsShadowRay {
            n: Vec3::Y,
            l: Vec3::NEG_Y,
        };
        let reference = call.run(&Robust);
        assert_eq!(reference, Answer::Flag(false));
        assert!(matches!(
            compare(
                &call,
                &Answer::Flag(true),
                &reference,
                false,
                &Tolerance::default()
            ),
            Verdict::Note(_)
        ));
        let lit = Call::ShootsShadowRay {
            n: Vec3::Y,
            l: Vec3::Y,
        };
        assert!(matches!(
            compare(
                &lit,
                &Answer::Flag(false),
                &Answer::Flag(true),
                false,
                &Tolerance::default()
            ),
            Verdict::Wrong(_)
        ));
    }

    #[test]
    fn a_secondary_ray_starts_on_or_off_the_surface_on_its_side() {
        use crate::geometry::{Shape, ShapeHit};
        let sphere = Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        });
        let ray = Ray::new(
            Vec3::new(0.3, 0.2, -5.0),
            Vec3::new(-0.06, -0.04, 1.0).normalize(),
        );
        let hit = Robust.intersect(&sphere, &ray, f64::INFINITY).unwrap();
        let surface = Robust.surface_point(&sphere, &ray, &ShapeHit::at(hit.t));
        let towards = (Vec3::new(3.0, 4.0, -5.0) - surface.point).normalize();
        let call = Call::SpawnOrigin {
            surface,
            direction: towards,
        };
        let judge = |origin: Vec3| {
            compare(
                &call,
                &Answer::Point(origin),
                &call.run(&Robust),
                false,
                &Tolerance::default(),
            )
        };
        let n = surface.outward_normal;
        let Answer::Point(reference) = call.run(&Robust) else {
            panic!("spawn_origin answers a point");
        };
        assert_eq!(judge(reference), Verdict::Right);
        // On the surface (with a test that rejects roots near 0), and 10⁻⁶ off it as
        // textbook code does: both right.
        assert_eq!(judge(surface.point), Verdict::Right);
        assert_eq!(judge(surface.point + 1e-6 * n), Verdict::Right);
        // Behind the surface, or far from it: wrong.
        for origin in [surface.point - 1e-6 * n, surface.point + 0.1 * n] {
            let Verdict::Wrong(wrong) = judge(origin) else {
                panic!("{origin} must be wrong");
            };
            assert_eq!(wrong.quantity, "origin");
        }
    }

    #[test]
    fn a_shadow_ray_starts_where_it_is_given_and_stops_at_its_light() {
        let (origin, light) = (Vec3::new(0.1, 1.0, -0.2), Vec3::new(3.0, 4.0, -5.0));
        let call = Call::ShadowRay { origin, light };
        let reference = call.run(&Robust);
        let judge = |answer: &Answer| match compare(
            &call,
            answer,
            &reference,
            false,
            &Tolerance::default(),
        ) {
            Verdict::Wrong(wrong) => Some(wrong.quantity),
            _ => None,
        };
        assert_eq!(judge(&reference), None);
        let towards = light - origin;
        let ray = |o: Vec3, d: Vec3, t: f64| {
            Answer::ShadowRay(Some((
                Ray {
                    origin: o,
                    direction: d,
                },
                t,
            )))
        };
        assert_eq!(
            judge(&ray(origin, towards.normalize(), towards.length() * 0.9999)),
            None
        );
        assert_eq!(
            judge(&ray(
                origin + 1e-6 * Vec3::Y,
                towards.normalize(),
                towards.length()
            ))
            .as_deref(),
            Some("origin")
        );
        assert_eq!(
            judge(&ray(origin, -towards.normalize(), towards.length())).as_deref(),
            Some("direction")
        );
        assert_eq!(
            judge(&ray(origin, towards.normalize(), f64::INFINITY)).as_deref(),
            Some("t_max")
        );
    }
}
