//! The common mistakes of each stage, as the hints' rules see them: for a call, either the
//! answer a mistake would give (with the hint that names it), or whether the student's
//! answer shows a plain fault. [`super::hints::RULES`] names each.

use crate::ground::math::{Color, Vec3};
use crate::stages::reflection::reflect;
use crate::stages::refraction::{refract, refraction_radicand};
use crate::stages::shading::phong_highlight;

use super::call::{digits, Answer, Call};
use super::measure::distance;

/// `A`, `B`, `C` of the lecture's quadratic, its discriminant and the scale of `t`.
pub(super) fn quadratic(call: &Call) -> Option<(f64, f64, f64, f64, f64)> {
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

pub(super) fn sphere_far_root(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn sphere_without_a(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn negative_t(_: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    matches!(yours, Answer::Hit(Some(t)) if *t < 0.0).then(|| {
        "t < 0 accepted: a root behind the ray's start is no hit (slide 16: if t < 0 the \
         intersection point is invalid)"
            .into()
    })
}

pub(super) fn sphere_own_start(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (_, _, _, _, scale) = quadratic(call)?;
    matches!(yours, Answer::Hit(Some(t)) if t.abs() <= 1e-9 * scale).then(|| {
        "a root within rounding error of 0 is the ray's own start point, not a hit: a ray that \
         starts on the surface finds it again (shadow acne). Reject roots that small, or start \
         secondary rays just off the surface (spawn_origin; lesson 10)"
            .into()
    })
}

pub(super) fn sphere_starts_inside(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
) -> Option<String> {
    let (_, _, c, _, _) = quadratic(call)?;
    matches!((yours, reference), (Answer::Hit(None), Answer::Hit(Some(_))) if c < 0.0).then(|| {
        "the ray starts inside the sphere: its near root is negative and the far root is the hit"
            .into()
    })
}

pub(super) fn sphere_miss(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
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

pub(super) fn sphere_extra_hit(_: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    matches!((yours, reference), (Answer::Hit(Some(t)), Answer::Hit(None)) if t.is_finite()).then(
        || {
            "a hit where the reference has none: check t_max (hits beyond it are not wanted) and \
             that both roots are > 0"
                .into()
        },
    )
}

pub(super) fn normal_inward(call: &Call) -> Option<(Answer, String)> {
    let Call::SphereNormal { sphere, p } = call else {
        return None;
    };
    let outward = (*p - sphere.center) / sphere.radius;
    Some((
        Answer::Vector(-outward),
        "the normal points into the sphere: n = (p − c) / R".into(),
    ))
}

pub(super) fn normal_not_divided(call: &Call) -> Option<(Answer, String)> {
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
pub(super) fn spawn_offset(call: &Call, yours: &Answer) -> Option<(f64, f64, f64)> {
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

pub(super) fn spawn_below(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (off, needed, _) = spawn_offset(call, yours)?;
    (off < -0.5 * needed).then(|| {
        "the ray starts behind the surface, on the side it does not leave on: move its start \
         along the normal towards the side the direction goes (the sign of direction · n)"
            .into()
    })
}

pub(super) fn spawn_too_far(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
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

pub(super) fn polygon_plane(call: &Call) -> Option<(f64, f64)> {
    let Call::IntersectPolygon { ray, polygon, .. } = call else {
        return None;
    };
    let n = polygon.lecture_normal();
    let d_dot_n = ray.direction.dot(n);
    Some((d_dot_n, (polygon.vertices[0] - ray.origin).dot(n) / d_dot_n))
}

pub(super) fn polygon_parallel(call: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    let (d_dot_n, _) = polygon_plane(call)?;
    matches!((yours, reference), (Answer::Hit(Some(_)), Answer::Hit(None)) if d_dot_n == 0.0).then(
        || {
            "d · n = 0: the ray is parallel to the plane, there is no intersection (slide 18)"
                .into()
        },
    )
}

pub(super) fn polygon_rejected_inside(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
) -> Option<String> {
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

pub(super) fn polygon_accepted_outside(
    _: &Call,
    yours: &Answer,
    reference: &Answer,
) -> Option<String> {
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

pub(super) fn ambient_parts(call: &Call) -> Option<(Color, f64, Color)> {
    match call {
        Call::Ambient { ia, kd, color } => Some((*ia, *kd, *color)),
        _ => None,
    }
}

pub(super) fn ambient_missing(call: &Call) -> Option<(Answer, String)> {
    ambient_parts(call)?;
    Some((
        Answer::Color(Color::ZERO),
        "the ambient term is missing: Ia · Kd · Cd".into(),
    ))
}

pub(super) fn ambient_without_kd(call: &Call) -> Option<(Answer, String)> {
    let (ia, _, color) = ambient_parts(call)?;
    Some((
        Answer::Color(ia * color),
        "Kd missing: ambient = Ia · Kd · Cd".into(),
    ))
}

pub(super) fn ambient_without_color(call: &Call) -> Option<(Answer, String)> {
    let (ia, kd, _) = ambient_parts(call)?;
    Some((
        Answer::Color(ia * kd),
        "the surface colour Cd missing: ambient = Ia · Kd · Cd".into(),
    ))
}

/// One light's diffuse term and highlight, as the reference computes them.
pub(super) fn light_terms(
    call: &Call,
) -> Option<(&crate::stages::shading::LightAtPoint, Color, Color)> {
    let Call::LightIntensity(at) = call else {
        return None;
    };
    let diffuse = at.kd * at.color * at.n.dot(at.l).max(0.0);
    let highlight = Color::splat(phong_highlight(at.specular, at.shininess, at.n, at.l, at.v));
    Some((at, diffuse, highlight))
}

/// The highlight `Ksp · x^α` for the mirror direction `r`, clamped at `r · V ≤ 0` or not.
pub(super) fn highlight_along(
    at: &crate::stages::shading::LightAtPoint,
    r: Vec3,
    clamped: bool,
) -> Color {
    let rv = r.dot(at.v);
    Color::splat(if clamped && rv <= 0.0 {
        0.0
    } else {
        at.specular * rv.powf(at.shininess)
    })
}

pub(super) fn light_without_reaching(call: &Call) -> Option<(Answer, String)> {
    let (_, diffuse, highlight) = light_terms(call)?;
    Some((
        Answer::Color(diffuse + highlight),
        "Sj · Ij missing: each light's term is multiplied by the light's colour and what its \
         shadow ray let through"
            .into(),
    ))
}

pub(super) fn light_without_highlight(call: &Call) -> Option<(Answer, String)> {
    let (at, diffuse, _) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * diffuse),
        "the highlight Ksp · (Rl · V)^α is missing".into(),
    ))
}

pub(super) fn light_without_diffuse(call: &Call) -> Option<(Answer, String)> {
    let (at, _, highlight) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * highlight),
        "the diffuse term Kd · Cd · (n · L) is missing".into(),
    ))
}

pub(super) fn light_wrong_mirror(call: &Call) -> Option<(Answer, String)> {
    let (at, diffuse, _) = light_terms(call)?;
    let wrong = highlight_along(at, reflect(at.l, at.n), true);
    Some((
        Answer::Color(at.reaching * (diffuse + wrong)),
        "Rl is the mirror of L about n: Rl = 2 (n · L) n − L".into(),
    ))
}

pub(super) fn light_unclamped(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn light_without_kd(call: &Call) -> Option<(Answer, String)> {
    let (at, _, highlight) = light_terms(call)?;
    Some((
        Answer::Color(at.reaching * (at.color * at.n.dot(at.l).max(0.0) + highlight)),
        "Kd missing from the diffuse term Kd · Cd · (n · L)".into(),
    ))
}

// Shadow rays (slides 22-24).

pub(super) fn shadow_skipped(_: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    matches!(yours, Answer::Flag(false)).then(|| {
        "a light in front of the surface (n · L > 0) needs a shadow ray; only n · L ≤ 0 skips \
         it (slide 24)"
            .into()
    })
}

/// The shadow ray's origin and light, and the student's ray.
pub(super) fn shadow_parts(
    call: &Call,
    yours: &Answer,
) -> Option<(Vec3, Vec3, crate::ground::ray::Ray, f64)> {
    let (Call::ShadowRay { origin, light }, Answer::ShadowRay(Some((ray, t_max)))) = (call, yours)
    else {
        return None;
    };
    Some((*origin, *light, *ray, *t_max))
}

pub(super) fn shadow_unnormalised(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn shadow_moved(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, _, ray, _) = shadow_parts(call, yours)?;
    (ray.origin != origin).then(|| {
        "the shadow ray must start at the origin it is given: where a secondary ray starts, \
         just off the surface, is already decided (spawn_origin)"
            .into()
    })
}

pub(super) fn shadow_away(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, light, ray, _) = shadow_parts(call, yours)?;
    (distance(ray.direction, -(light - origin).normalize()) < 1e-9).then(|| {
        "the shadow ray points away from the light: d = L = normalize(light − origin)".into()
    })
}

pub(super) fn shadow_past_light(call: &Call, yours: &Answer, _: &Answer) -> Option<String> {
    let (origin, light, _, t_max) = shadow_parts(call, yours)?;
    (t_max > (light - origin).length()).then(|| {
        "the shadow ray goes past its light: it must stop at the light, t_max ≤ |light − origin| \
         (an object behind the light does not shade the point)"
            .into()
    })
}

pub(super) fn shadow_none(_: &Call, yours: &Answer, reference: &Answer) -> Option<String> {
    matches!(
        (yours, reference),
        (Answer::ShadowRay(None), Answer::ShadowRay(Some(_)))
    )
    .then(|| "there is a shadow ray to every light that is not at the point (slide 23)".into())
}

pub(super) fn filter_kt(call: &Call) -> Option<f64> {
    match call {
        Call::ShadowFilter { kt } => Some(*kt),
        _ => None,
    }
}

pub(super) fn filter_complement(call: &Call) -> Option<(Answer, String)> {
    let kt = filter_kt(call)?;
    Some((
        Answer::Number(1.0 - kt),
        "filtered by (1 − Kt): Kt is the share a surface lets through, S = Π Kt, so an opaque \
         surface (Kt = 0) blocks the light and clear glass lets most of it through"
            .into(),
    ))
}

pub(super) fn filter_missing(call: &Call) -> Option<(Answer, String)> {
    filter_kt(call)?;
    Some((
        Answer::Number(1.0),
        "the surface lets all the light through: a crossing of a surface lets Kt of it through, \
         and none where Kt = 0"
            .into(),
    ))
}

pub(super) fn filter_blocks(call: &Call) -> Option<(Answer, String)> {
    filter_kt(call)?;
    Some((
        Answer::Number(0.0),
        "a transparent surface blocks all the light: \
         a partially transparent object lets Kt of the light through (slide 24)"
            .into(),
    ))
}

// Reflection: the pseudocode's reflection direction (slide 12).

pub(super) fn reflect_parts(call: &Call) -> Option<(Vec3, Vec3)> {
    match call {
        Call::Reflect { d, n } => Some((*d, *n)),
        _ => None,
    }
}

pub(super) fn reflect_flipped(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(-(d - 2.0 * d.dot(n) * n)),
        "the sign is flipped: R = d − 2 (d · n) n".into(),
    ))
}

pub(super) fn reflect_plus(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(d + 2.0 * d.dot(n) * n),
        "the sign of the 2 (d · n) n term: R = d − 2 (d · n) n".into(),
    ))
}

pub(super) fn reflect_half(call: &Call) -> Option<(Answer, String)> {
    let (d, n) = reflect_parts(call)?;
    Some((
        Answer::Vector(d - d.dot(n) * n),
        "the factor 2 is missing: R = d − 2 (d · n) n".into(),
    ))
}

// Refraction (slides 25-26).

/// `d`, the normal turned to face it, `ηr`, `cos θi` and the radicand.
pub(super) fn snell_parts(call: &Call) -> Option<(Vec3, Vec3, f64, f64, f64)> {
    let Call::Refract { d, n, eta_i, eta_t } = call else {
        return None;
    };
    let n = crate::stages::refraction::facing(*d, *n);
    let eta_r = eta_i / eta_t;
    let cos_i = (-*d).dot(n);
    Some((*d, n, eta_r, cos_i, refraction_radicand(cos_i, eta_r)))
}

pub(super) fn refract_inverted(call: &Call) -> Option<(Answer, String)> {
    let (d, n, eta_r, _, _) = snell_parts(call)?;
    Some((
        Answer::Direction(refract(d, n, 1.0 / eta_r)),
        "η inverted: ηr = ηi / ηt, the index of the medium the light leaves over the one it \
         enters"
            .into(),
    ))
}

pub(super) fn refract_unturned(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn refract_straight(call: &Call) -> Option<(Answer, String)> {
    let (d, ..) = snell_parts(call)?;
    Some((
        Answer::Direction(Some(d)),
        "the ray goes straight through: T bends by Snell's law".into(),
    ))
}

pub(super) fn refract_reversed(call: &Call) -> Option<(Answer, String)> {
    let (d, n, eta_r, ..) = snell_parts(call)?;
    let t = refract(d, n, eta_r)?;
    Some((
        Answer::Direction(Some(-t)),
        "the direction is reversed: T goes on into the other medium".into(),
    ))
}

pub(super) fn refract_with_d(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn refract_total_internal(
    call: &Call,
    yours: &Answer,
    reference: &Answer,
) -> Option<String> {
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

pub(super) fn weights_parts(call: &Call) -> Option<(f64, f64, f64)> {
    match call {
        Call::Weights { weight, ks, kt } => Some((*weight, *ks, *kt)),
        _ => None,
    }
}

pub(super) fn weights_both_ks(call: &Call) -> Option<(Answer, String)> {
    let (w, ks, _) = weights_parts(call)?;
    Some((
        Answer::Weights(w * ks, w * ks),
        "both branches weighted by Ks: the refraction ray's weight is weight · Kt (Wt = Kt)".into(),
    ))
}

pub(super) fn weights_swapped(call: &Call) -> Option<(Answer, String)> {
    let (w, ks, kt) = weights_parts(call)?;
    Some((
        Answer::Weights(w * kt, w * ks),
        "Ks and Kt swapped: the reflection ray carries weight · Ks, the refraction ray weight · Kt"
            .into(),
    ))
}

pub(super) fn weights_without_weight(call: &Call) -> Option<(Answer, String)> {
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

pub(super) fn weights_without_coefficients(call: &Call) -> Option<(Answer, String)> {
    let (w, ..) = weights_parts(call)?;
    Some((
        Answer::Weights(w, w),
        "Ks and Kt missing: the children's weights are weight · Ks and weight · Kt".into(),
    ))
}

/// `Il`, `Ks`, `Is`, `Kt`, `It` of a combine call.
pub(super) fn sum_parts(call: &Call) -> Option<(Color, f64, Color, f64, Color)> {
    match call {
        Call::Combine { il, ks, is, kt, it } => Some((*il, *ks, *is, *kt, *it)),
        _ => None,
    }
}

pub(super) fn combine_multiplied(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il * (ks * is) * (kt * it)),
        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It".into(),
    ))
}

pub(super) fn combine_partly_multiplied(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il * ks * is + kt * it),
        "weights multiplied instead of added: color = Il + Ks·Is + Kt·It".into(),
    ))
}

pub(super) fn combine_unweighted(call: &Call) -> Option<(Answer, String)> {
    let (il, _, is, _, it) = sum_parts(call)?;
    Some((
        Answer::Color(il + is + it),
        "Ks and Kt missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}

pub(super) fn combine_swapped(call: &Call) -> Option<(Answer, String)> {
    let (il, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(il + kt * is + ks * it),
        "Ks and Kt swapped: Ks weighs the reflection, Kt the refraction".into(),
    ))
}

pub(super) fn combine_without_local(call: &Call) -> Option<(Answer, String)> {
    let (_, ks, is, kt, it) = sum_parts(call)?;
    Some((
        Answer::Color(ks * is + kt * it),
        "Il missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}

pub(super) fn combine_local_only(call: &Call) -> Option<(Answer, String)> {
    let (il, ..) = sum_parts(call)?;
    Some((
        Answer::Color(il),
        "Is and It missing: color = Il + Ks·Is + Kt·It".into(),
    ))
}
