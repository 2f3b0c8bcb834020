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
//! ```
//! Yes/no answers have a band where rounding decides them (a tangent ray, a ray through an
//! edge, the critical angle within an ulp): a case marks such inputs `either`, and then both
//! answers are right as long as the one given is a valid number. A shadow ray is judged by
//! what it must do rather than by its digits: start off the surface, on the light's side, by
//! at least the hit point's rounding error and at most 10⁻³ of the scene's scale; point at
//! light `j`; stop within 10⁻³ of its length before the light. Shooting a shadow ray that
//! the lecture says is not needed (`N · L ≤ 0`) changes no colour: it is a note, not a
//! mistake.

use serde::{Deserialize, Serialize};

use crate::ground::math::{is_finite3, UNIT_ROUNDOFF};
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
            _ => self.direction,
        }
    }
}

/// The quantity a call's answer is: `t`, `normal`, `local`, `color`, `shadow ray` or
/// `direction`.
#[must_use]
pub fn quantity_of(call: &Call) -> &'static str {
    match call {
        Call::IntersectSphere { .. } | Call::IntersectPolygon { .. } => "t",
        Call::SphereNormal { .. } => "normal",
        Call::Ambient { .. } | Call::LightIntensity(_) => "local",
        Call::Combine { .. } => "color",
        Call::ShootsShadowRay { .. } => "shadow ray",
        _ => "direction",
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
    let wrong = |quantity: &str, detail: String| {
        Verdict::Wrong(Wrong {
            quantity: quantity.to_string(),
            yours: yours.text(),
            reference: reference.text(),
            detail,
            hint: hints::hint(call, yours, reference),
        })
    };
    let bound = tolerance.k(quantity) * UNIT_ROUNDOFF * scale(call);
    let within = |d: f64| {
        if d <= bound {
            None
        } else {
            Some(format!(
                "|Δ| = {d:.3e} > tolerance {bound:.3e} ({} u × {:.4})",
                tolerance.k(quantity),
                scale(call)
            ))
        }
    };
    match (yours, reference) {
        (Answer::Hit(a), Answer::Hit(b)) => match (a, b) {
            (Some(a), Some(b)) => match within(if a.is_nan() {
                f64::INFINITY
            } else {
                (a - b).abs()
            }) {
                None => Verdict::Right,
                Some(detail) => wrong(quantity, detail),
            },
            (None, None) => Verdict::Right,
            (Some(a), None) if either && a.is_finite() && *a > 0.0 => Verdict::Right,
            (None, Some(_)) if either => Verdict::Right,
            _ => wrong(quantity, String::new()),
        },
        (Answer::Vector(a), Answer::Vector(b)) | (Answer::Color(a), Answer::Color(b)) => {
            match within(distance(*a, *b)) {
                None => Verdict::Right,
                Some(detail) => wrong(quantity, detail),
            }
        }
        (Answer::Direction(a), Answer::Direction(b)) => match (a, b) {
            (Some(a), Some(b)) => match within(distance(*a, *b)) {
                None => Verdict::Right,
                Some(detail) => wrong(quantity, detail),
            },
            (None, None) => Verdict::Right,
            (Some(a), None) if either && is_finite3(*a) && (a.length() - 1.0).abs() < 1e-9 => {
                Verdict::Right
            }
            (None, Some(_)) if either => Verdict::Right,
            _ => wrong(quantity, String::new()),
        },
        (Answer::Flag(a), Answer::Flag(b)) => match (a, b) {
            _ if a == b || either => Verdict::Right,
            (true, false) => Verdict::Note(format!(
                "{}: a shadow ray is shot although N · L ≤ 0; the light is behind the surface, \
                 so the lecture needs none (slide 24). It changes no colour, but costs a ray.",
                call.short()
            )),
            _ => wrong(quantity, String::new()),
        },
        (Answer::ShadowRay(a), Answer::ShadowRay(b)) => shadow_ray(call, a, b, tolerance, &wrong),
        _ => wrong(quantity, "the answer is of another kind".to_string()),
    }
}

/// A shadow ray judged by what it must do (module documentation).
fn shadow_ray(
    call: &Call,
    yours: &Option<(Ray, f64)>,
    reference: &Option<(Ray, f64)>,
    tolerance: &Tolerance,
    wrong: &dyn Fn(&str, String) -> Verdict,
) -> Verdict {
    let Call::ShadowRay { surface, lights, j } = call else {
        return wrong("shadow ray", String::new());
    };
    let ((ray, t_max), (expected, _)) = match (yours, reference) {
        (None, None) => return Verdict::Right,
        (Some(a), Some(b)) => (a, b),
        _ => return wrong("shadow ray", String::new()),
    };
    let light = lights[*j].position;
    let towards = (light - ray.origin).normalize();
    let bound = tolerance.direction * UNIT_ROUNDOFF;
    let d = distance(ray.direction, towards);
    if d > bound {
        return wrong(
            "direction",
            format!("|Δ| = {d:.3e} from normalize(light {j} − origin), tolerance {bound:.3e}"),
        );
    }
    let p = surface.point;
    let n = surface.outward_normal;
    let side = expected.direction.dot(n).signum();
    let needed = n.abs().dot(surface.error);
    let off = (ray.origin - p).dot(n) * side;
    let far = 1e-3 * 1f64.max(largest(p));
    if !is_finite3(ray.origin) || off < 0.5 * needed || largest(ray.origin - p) > far {
        return wrong(
            "origin",
            format!(
                "the origin is {off:.3e} off the surface on the light's side; it must be at least \
                 the hit point's rounding error ({needed:.3e}) and at most {far:.1e} away"
            ),
        );
    }
    let length = (light - ray.origin).length();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sphere::Sphere;
    use crate::ground::math::{Color, Vec3};
    use crate::stages::kernels::{Kernels, Robust};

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
    fn a_shadow_ray_must_leave_the_surface_and_reach_its_light() {
        use crate::geometry::{Shape, ShapeHit};
        use crate::scene::light::PointLight;
        use crate::stages::intersection::Intersect;
        let sphere = Shape::Sphere(Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        });
        let ray = Ray::new(
            Vec3::new(0.3, 0.2, -5.0),
            Vec3::new(-0.06, -0.04, 1.0).normalize(),
        );
        let hit = crate::stages::choice::KernelChoice::Robust
            .intersect(&sphere, &ray, f64::INFINITY)
            .unwrap();
        let surface = Robust.surface_point(&sphere, &ray, &ShapeHit::at(hit.t));
        let lights = vec![
            PointLight {
                position: Vec3::new(-3.0, 4.0, -5.0),
                color: Color::ONE,
            },
            PointLight {
                position: Vec3::new(3.0, 4.0, -5.0),
                color: Color::ONE,
            },
        ];
        let call = Call::ShadowRay {
            surface,
            lights: lights.clone(),
            j: 1,
        };
        let reference = call.run(&Robust);
        assert_eq!(
            compare(&call, &reference, &reference, false, &Tolerance::default()),
            Verdict::Right
        );
        // Offset by 10⁻⁶ along the normal, as textbook code does: also right.
        let origin = surface.point + 1e-6 * surface.outward_normal;
        let towards = lights[1].position - origin;
        let textbook = Answer::ShadowRay(Some((
            Ray {
                origin,
                direction: towards.normalize(),
            },
            towards.length() * 0.9999,
        )));
        assert_eq!(
            compare(&call, &textbook, &reference, false, &Tolerance::default()),
            Verdict::Right
        );
        // On the surface itself: the origin is wrong.
        let on = surface.point;
        let acne = Answer::ShadowRay(Some((
            Ray {
                origin: on,
                direction: (lights[1].position - on).normalize(),
            },
            1.0,
        )));
        let Verdict::Wrong(wrong) = compare(&call, &acne, &reference, false, &Tolerance::default())
        else {
            panic!("no offset must be wrong");
        };
        assert_eq!(wrong.quantity, "origin");
        // Towards light 0 instead of light 1: the direction is wrong.
        let other = Robust.shadow_ray(&surface, &lights, 0);
        let Verdict::Wrong(wrong) = compare(
            &call,
            &Answer::ShadowRay(other),
            &reference,
            false,
            &Tolerance::default(),
        ) else {
            panic!("the wrong light must be wrong");
        };
        assert_eq!(wrong.quantity, "direction");
    }
}
