//! The refraction cases F1–F5: total internal reflection at the critical angle, Snell's
//! invariant and refracting back, a thousand chained bounces, the light that total
//! internal reflection hands to the reflection ray, and radial rays through a hollow
//! glass sphere traced by the tracer itself, with the medium stack it keeps.

use std::path::Path;

use super::oracle::radicand_oracle;
use super::trial::Effort;
use super::trial::Tally;
use super::U;
use crate::ground::math::{is_finite3, Vec3};
use crate::ground::ray::RayKind;
use crate::ground::rng::Rng;
use crate::record::recorder::Outcome;
use crate::stages::choice::KernelChoice;
use crate::stages::reflection::reflect;
use crate::stages::refraction::{refract, refract_naive};
use crate::tracer::render::trace_pixels;
use crate::tracer::Tracer;

/// The critical angle `θc = asin(ηt / ηi)` for going from `eta_i` to `eta_t < eta_i`.
#[must_use]
pub fn critical_angle(eta_i: f64, eta_t: f64) -> f64 {
    (eta_t / eta_i).asin()
}

/// F1: glass (η = 1.5) to air at `θc ± 10⁻ᵏ` rad (k = 2 … 14): total internal reflection
/// exactly when `θ > θc` (and when the exact radicand of the rounded inputs is negative),
/// otherwise a unit refracted direction (within `4u`); and inside the ambiguous band,
/// `|θ − θc| ≤ 10⁻¹⁴`, either outcome but never a NaN.
pub(super) fn check_f1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x81);
    let mut tally = Tally::default();
    let eta_r = 1.5;
    let theta_c = critical_angle(1.5, 1.0);
    let one = |rng: &mut Rng, theta: f64, intended: Option<bool>, tally: &mut Tally| {
        let n = rng.unit_vector();
        let tangent = rng.perpendicular(n);
        let d = (theta.sin() * tangent - theta.cos() * n).normalize();
        let t = match kernels {
            // Refraction is computed in f64 whatever the intersection precision.
            KernelChoice::Robust | KernelChoice::RobustF32 => refract(d, n, eta_r),
            KernelChoice::Naive | KernelChoice::NaiveF32 => refract_naive(d, n, eta_r),
        };
        let exact_tir = radicand_oracle(d, n, eta_r) < 0.0;
        let ok = match t {
            None => exact_tir && intended != Some(false),
            Some(t) => {
                crate::ground::math::is_finite3(t)
                    && (t.length() - 1.0).abs() <= 4.0 * U
                    && t.dot(n) < 0.0
                    && !exact_tir
                    && intended != Some(true)
            }
        };
        tally.record(ok);
    };
    for k in 2..=14 {
        for _ in 0..effort.per_config / 20 {
            let side = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            one(
                &mut rng,
                theta_c + side * 10f64.powi(-k),
                Some(side > 0.0),
                &mut tally,
            );
        }
    }
    // Inside the ambiguous band, 2001 angles 10⁻¹⁷ rad apart around θc, where either
    // outcome is right: only a finite, unit direction is asked for.
    for j in -1000..=1000 {
        let theta = theta_c + f64::from(j) * 1e-17;
        let n = rng.unit_vector();
        let d = (theta.sin() * rng.perpendicular(n) - theta.cos() * n).normalize();
        let t = match kernels {
            // Refraction is computed in f64 whatever the intersection precision.
            KernelChoice::Robust | KernelChoice::RobustF32 => refract(d, n, eta_r),
            KernelChoice::Naive | KernelChoice::NaiveF32 => refract_naive(d, n, eta_r),
        };
        tally.record(t.is_none_or(|t| {
            crate::ground::math::is_finite3(t) && (t.length() - 1.0).abs() <= 4.0 * U
        }));
    }
    tally
}

/// F2: Snell's invariant `ηi sin θi = ηt sin θt` within `8u·max(ηi, ηt)` on 10⁶ random cases
/// entering (ηi = 1) and leaving (ηt = 1) media of index 1.0 … 2.5; the refracted ray on
/// the far side; and refracting it back returns the incident direction within
/// `32u / cos θi` (the back-refraction's conditioning).
pub(super) fn check_f2(_kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x82);
    let mut tally = Tally::default();
    while tally.trials < effort.per_config as u64 * 10 {
        let eta = rng.range(1.0, 2.5);
        let (eta_i, eta_t) = if rng.below(2) == 0 {
            (1.0, eta)
        } else {
            (eta, 1.0)
        };
        let n = rng.unit_vector();
        let d = -rng.hemisphere(n);
        let Some(t) = refract(d, n, eta_i / eta_t) else {
            continue;
        };
        let sin_i = n.cross(d).length();
        let sin_t = n.cross(t).length();
        let invariant = (eta_i * sin_i - eta_t * sin_t).abs() <= 8.0 * U * eta_i.max(eta_t);
        let far_side = t.dot(n) < 0.0;
        let back = refract(-t, -n, eta_t / eta_i);
        // Going back, the radicand k = cos² θi carries a few u of error, and √k turns it
        // into an error of about u / cos θi in the direction: grazing rays are sensitive.
        let cos_i = d.dot(n).abs();
        let reversible = back.is_some_and(|b| (b + d).length() <= 32.0 * U / cos_i);
        tally.record(invariant && far_side && reversible);
    }
    tally
}

/// F3: 1000 chained events, reflection or refraction (η 1.0 … 2.5 either way, total
/// internal reflection falling back to reflection) about random normals: the direction
/// stays unit within `1000 · 4u`, and each reflection keeps the angle to the normal within
/// `8u`.
pub(super) fn check_f3(_kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x83);
    let mut tally = Tally::default();
    let events = 1000;
    for _ in 0..(effort.per_config / 100).max(10) {
        let mut d = rng.unit_vector();
        let mut ok = true;
        for _ in 0..events {
            let n = rng.hemisphere(-d);
            let refracted = if rng.below(2) == 0 {
                let eta = rng.range(1.0, 2.5);
                refract(d, n, if rng.below(2) == 0 { eta } else { 1.0 / eta })
            } else {
                None
            };
            d = match refracted {
                Some(t) => t,
                None => {
                    let r = reflect(d, n);
                    ok &= (r.dot(n) + d.dot(n)).abs() <= 8.0 * U;
                    r
                }
            };
        }
        ok &= (d.length() - 1.0).abs() <= f64::from(events) * 4.0 * U;
        tally.record(ok);
    }
    tally
}

/// The scene of F4: a glass ball (`Ks = 0.08`, `Kt = 0.9`, η = 1.5) of radius `radius`
/// around `centre`, seen from `eye` inside it along `look_at − eye`; a 1×1 image, so that
/// the one viewing ray is the camera's axis.
fn glass_ball_seen_from_inside(centre: Vec3, radius: f64, eye: Vec3, look_at: Vec3) -> String {
    let up = (look_at - eye).any_orthonormal_vector();
    format!(
        r#"{{"camera": {{"eye": [{}, {}, {}], "look_at": [{}, {}, {}], "up": [{}, {}, {}], "fov_deg": 30, "width": 1, "height": 1}},
            "materials": {{"glass": {{"ks": {F4_KS}, "kt": {F4_KT}, "ior": 1.5}}}},
            "objects": [{{"name": "glass ball", "sphere": {{"center": [{}, {}, {}], "radius": {radius}}}, "material": "glass"}}]}}"#,
        eye.x,
        eye.y,
        eye.z,
        look_at.x,
        look_at.y,
        look_at.z,
        up.x,
        up.y,
        up.z,
        centre.x,
        centre.y,
        centre.z
    )
}

const F4_KS: f64 = 0.08;
const F4_KT: f64 = 0.9;

/// F4, the part of the catalogue's Fresnel case that applies to this tracer: total
/// internal reflection loses no light. The tracer weights reflection and refraction by
/// the constants `Ks` and `Kt` (slide 8), with no Fresnel term, so the catalogue's `R(0)`,
/// `R + T = 1` and Schlick criteria have nothing to test; what remains is its failure
/// "TIR treated as absorption". An eye inside a glass ball (random centre, radius
/// 0.1 … 10) looks at its surface at `θc ± 10⁻ᵏ` rad (k = 2 … 12) from the normal; the
/// tracer itself traces the pixel. Below `θc` the refraction ray must be traced with weight
/// `Kt` and the reflection with `Ks`; beyond it, the refraction must be recorded as a total
/// internal reflection and the reflection ray must carry `Ks + Kt`; the colour is finite.
pub(super) fn check_f4(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x84);
    let mut tally = Tally::default();
    let theta_c = critical_angle(1.5, 1.0);
    for k in 2..=12 {
        for _ in 0..(effort.per_config / 200).max(4) {
            let beyond = rng.below(2) == 0;
            let theta = if beyond {
                theta_c + 10f64.powi(-k)
            } else {
                theta_c - 10f64.powi(-k)
            };
            let radius = rng.log_uniform(0.1, 10.0);
            let centre = Vec3::new(
                rng.range(-10.0, 10.0),
                rng.range(-10.0, 10.0),
                rng.range(-10.0, 10.0),
            );
            // The axis passes the centre at sin θ · radius: it meets the surface at θ.
            let axis = rng.unit_vector();
            let eye = centre + theta.sin() * radius * rng.perpendicular(axis);
            let json = glass_ball_seen_from_inside(centre, radius, eye, eye + axis);
            let Ok(scene) = crate::scene::parse(&json, Path::new("glass-ball.json")) else {
                tally.record(false);
                continue;
            };
            let tracer = Tracer::new(&scene).with_kernels(kernels);
            let tree = &trace_pixels(&tracer, &[(0, 0)])[0];
            let viewing = &tree.samples[0];
            let child = |kind| viewing.children.iter().find(|c| c.kind == kind);
            let ok = match (child(RayKind::Reflection), child(RayKind::Refraction)) {
                (Some(reflection), Some(refraction)) => {
                    let total = refraction.outcome == Outcome::TotalInternalReflection;
                    let weights = if total {
                        reflection.weight == F4_KS + F4_KT
                    } else {
                        reflection.weight == F4_KS
                            && refraction.weight == F4_KT
                            && refraction.direction.is_some()
                    };
                    total == beyond && weights && viewing.hit.is_some() && is_finite3(tree.color)
                }
                _ => false,
            };
            tally.record(ok);
        }
    }
    tally
}

/// The scene of F5: a hollow glass sphere (outer radius 2, glass η 1.5) around a sphere
/// of air (radius 1.5), seen from `eye` along `look_at − eye`; a 1×1 image, so that the one
/// viewing ray is the camera's axis.
#[must_use]
pub fn hollow_glass_scene(eye: Vec3, look_at: Vec3) -> String {
    format!(
        r#"{{"camera": {{"eye": [{}, {}, {}], "look_at": [{}, {}, {}], "up": [0.3, 1, 0.2], "fov_deg": 30, "width": 1, "height": 1}},
            "max_depth": 12, "min_weight": 0,
            "materials": {{
              "glass": {{"kt": 1, "ior": 1.5}},
              "air": {{"kt": 1, "ior": 1}}
            }},
            "objects": [
              {{"name": "glass shell", "sphere": {{"center": [0, 0, 0], "radius": 2}}, "material": "glass"}},
              {{"name": "air inside", "sphere": {{"center": [0, 0, 0], "radius": 1.5}}, "material": "air"}}
            ]}}"#,
        eye.x, eye.y, eye.z, look_at.x, look_at.y, look_at.z
    )
}

/// The chain of refraction rays of a traced pixel: the viewing ray, then each refraction
/// child in turn, with (ηi, ηt) at each boundary.
#[must_use]
pub fn refraction_chain(
    tree: &crate::record::raytree::PixelTree,
) -> Vec<&crate::record::raytree::RayNode> {
    let mut chain = Vec::new();
    let mut node = tree.samples.first();
    while let Some(n) = node {
        chain.push(n);
        node = n.children.iter().find(|c| c.kind == RayKind::Refraction);
    }
    chain
}

/// F5: radial rays from random directions through the centre of a hollow glass sphere,
/// traced by the tracer: four refractions with (ηi, ηt) = (1, 1.5), (1.5, 1), (1, 1.5),
/// (1.5, 1) (the medium stack), every direction within `32u` of the first (plus the bending
/// that a miss of the centre by `8u|e|`, the rounding of the viewing ray's direction,
/// allows), and the last ray leaves into air and misses.
pub(super) fn check_f5(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x85);
    let mut tally = Tally::default();
    for _ in 0..(effort.per_config / 100).max(10) {
        let eye = rng.log_uniform(3.0, 1e3) * rng.unit_vector();
        let json = hollow_glass_scene(eye, Vec3::ZERO);
        let Ok(scene) = crate::scene::parse(&json, Path::new("hollow.json")) else {
            tally.record(false);
            continue;
        };
        let mut tracer = Tracer::new(&scene);
        tracer.kernels = kernels;
        let trees = trace_pixels(&tracer, &[(0, 0)]);
        let chain = refraction_chain(&trees[0]);
        let first = chain[0].direction.unwrap_or(Vec3::ZERO);
        let etas: Vec<(f64, f64)> = chain
            .iter()
            .filter_map(|n| n.snell.map(|s| (s.eta_i, s.eta_t)))
            .collect();
        // The viewing ray is aimed at the centre from the eye e; forming its direction rounds
        // it by a few u, so it passes the centre at a distance b ≤ 8 u |e| (a bound fixed
        // before tracing, not taken from the traced ray). Each boundary, of radius 1.5 or
        // more, may bend it by at most b / 1.5, and four boundaries by 4 b / 1.5.
        let b = 8.0 * U * eye.length();
        let allowed = 32.0 * U + 4.0 * b / 1.5;
        let straight = chain
            .iter()
            .all(|n| n.direction.is_some_and(|d| (d - first).length() <= allowed));
        let ends_in_air = chain.last().is_some_and(|n| n.hit.is_none());
        tally.record(
            chain.len() == 5
                && straight
                && ends_in_air
                && etas == [(1.0, 1.5), (1.5, 1.0), (1.0, 1.5), (1.5, 1.0)],
        );
    }
    tally
}
