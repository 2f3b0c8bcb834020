//! The cylinder and cone cases Q1–Q2: far thin tubes seen across their axis, and rays that
//! cross a thin tube from the wall they start on. Each trial runs `Shape::intersect` with
//! the kernels under test.

use super::trial::Effort;
use super::trial::Tally;
use super::U;
use crate::geometry::{Cone, Cylinder, Shape};
use crate::ground::math::{permute, Vec3};
use crate::ground::ray::Ray;
use crate::ground::rng::Rng;
use crate::stages::choice::KernelChoice;
use crate::stages::kernels::Robust;
use crate::stages::Stages;

/// Q1's band around the silhouette, as a fraction of the radius: inside it either answer
/// is right.
pub const Q1_BAND: f64 = 1e-6;

/// A tube of radius `r` (a cylinder, or a cone whose radius is `r` half way) across the
/// `z` axis at distance `d`, its axis along `x` at height `b`; the coordinates permuted by
/// `axes` and mirrored by `flip` (exact operations, so the distances stay exact).
fn tube(cone: bool, d: f64, b: f64, r: f64, axes: (usize, usize, usize), flip: Vec3) -> Shape {
    let place = |p: Vec3| permute(p * flip, axes.0, axes.1, axes.2);
    let h = 4.0 * r;
    let (base, top) = (place(Vec3::new(-h, b, d)), place(Vec3::new(h, b, d)));
    if cone {
        Shape::Cone(Cone::new(base, 1.5 * r, top, 0.5 * r).expect("a valid cone"))
    } else {
        Shape::Cylinder(Cylinder::new(base, top, r).expect("a valid cylinder"))
    }
}

/// Q1: a cylinder or cone of radius `r` = 10⁻⁴ (at the crossing) at distance `D` = 10² …
/// 10⁷, seen along the `z` axis (in a random axis order): a ray whose distance `b` from the
/// tube's axis is at most (1 − 10⁻⁶) r must hit at `t = D − √(r² − b²)` within
/// `16 u (D + r)`, one at (1 + 10⁻⁶) r or more must miss.
pub(super) fn check_q1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x51);
    let mut tally = Tally::default();
    let r = 1e-4;
    for exponent in 2..=7 {
        let d = 10f64.powi(exponent);
        for trial in 0..effort.per_config {
            let cone = trial % 2 == 1;
            let axes = [(0, 1, 2), (1, 2, 0), (2, 0, 1)][rng.below(3)];
            let flip = Vec3::new(
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
                if rng.below(2) == 0 { 1.0 } else { -1.0 },
            );
            let impact = rng.range(0.0, 2.0);
            if (impact - 1.0).abs() <= Q1_BAND {
                continue;
            }
            let b = impact * r;
            let shape = tube(cone, d, b, r, axes, flip);
            let direction = permute(Vec3::Z * flip, axes.0, axes.1, axes.2);
            let ray = Ray::new(Vec3::ZERO, direction);
            let hit = kernels.intersect(&shape, &ray, f64::INFINITY);
            let ok = if impact < 1.0 {
                let exact = d - (r * r - b * b).sqrt();
                hit.is_some_and(|h| (h.t - exact).abs() <= 16.0 * U * (d + r))
            } else {
                hit.is_none()
            };
            tally.record(ok);
        }
    }
    tally
}

/// Q2: a tall cylinder of radius `R` = 10⁻⁶ … 10², moved up to 10⁵ from the origin: a ray
/// spawned inwards from a point of its wall must hit the opposite wall, at the chord's
/// length `t = 2R (−w · n) / |w⊥|²` (`w⊥`: the part of the direction across the axis)
/// within `10⁻⁶ t + (64 u (|c| + R) + 2 δ) / (|w⊥| |w · n|)`: the rounding of the wall's
/// position at the cylinder's distance `|c|` from the origin, and the spawned origin's
/// offset `δ` off the wall, each move a grazing chord by `1/|w · n|` times as much.
pub(super) fn check_q2(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x52);
    let mut tally = Tally::default();
    for exponent in -6..=2 {
        let radius = 10f64.powi(exponent);
        for _ in 0..effort.per_config / 2 {
            let centre = rng.translation(1e5);
            let axis = rng.unit_vector();
            let height = 1e3 * radius;
            let base = centre - 0.5 * height * axis;
            let Ok(cylinder) = Cylinder::new(base, base + height * axis, radius) else {
                continue;
            };
            let shape = Shape::Cylinder(cylinder);
            // Aim at the wall from outside, then spawn inwards from the hit.
            let across = rng.perpendicular(axis);
            let target = centre + radius * across;
            let ray = Ray::new(target + 10.0 * radius * across, -across);
            let Some(hit) = kernels.intersect(&shape, &ray, f64::INFINITY) else {
                tally.record(false);
                continue;
            };
            let surface = Robust.surface_point(&shape, &ray, &hit);
            let n = surface.outward_normal;
            let w = {
                let w = rng.hemisphere(-n);
                // Keep the chord short of the open ends.
                (w - 0.9 * w.dot(axis) * axis).normalize()
            };
            let w_across = w - w.dot(axis) * axis;
            let chord = 2.0 * radius * (-w.dot(n)) / w_across.length_squared();
            if chord < 1e-3 * radius || chord * w.dot(axis).abs() > 400.0 * radius {
                continue;
            }
            let spawned = Ray::new(kernels.spawn(&surface, w), w);
            let again = kernels.intersect(&shape, &spawned, f64::INFINITY);
            let offset = (spawned.origin - surface.point).length();
            let tolerance = 1e-6 * chord
                + (64.0 * U * (centre.length() + radius) + 2.0 * offset)
                    / (w_across.length() * w.dot(n).abs());
            tally.record(again.is_some_and(|h| (h.t - chord).abs() <= tolerance));
        }
    }
    tally
}
