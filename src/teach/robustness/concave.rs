//! The concave-polygon case T7: rays aimed at the edges and the vertex that a concave
//! polygon shares with the convex one filling its notch. Each trial runs
//! `Shape::intersect` on both with the kernels under test.

use super::setup::ray_through;
use super::trial::Effort;
use super::trial::Tally;
use crate::geometry::{Polygon, Shape};
use crate::ground::math::Vec3;
use crate::ground::rng::Rng;
use crate::stages::choice::KernelChoice;

/// T7: an L-shaped concave polygon and the square in its notch, together the square
/// [0, 2]², scaled by 10⁻³ … 10³, turned and moved up to 10⁴ (each shared vertex computed
/// once, so both polygons have the same numbers): a ray aimed at a point of the shared
/// edges or at the shared reflex vertex, from either side, must hit at least one of them.
pub(super) fn check_t7(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0x76);
    let mut tally = Tally::default();
    for exponent in -3..=3 {
        let scale = 10f64.powi(exponent);
        for _ in 0..effort.per_config / 2 {
            let (u, v) = {
                let u = rng.unit_vector();
                (u, rng.perpendicular(u))
            };
            let offset = rng.translation(1e4);
            let at = |x: f64, y: f64| offset + scale * (x * u + y * v);
            let p = [
                at(0.0, 0.0),
                at(2.0, 0.0),
                at(2.0, 1.0),
                at(1.0, 1.0),
                at(1.0, 2.0),
                at(0.0, 2.0),
                at(2.0, 2.0),
            ];
            let l = Polygon::with_concave(vec![p[0], p[1], p[2], p[3], p[4], p[5]], None);
            let notch = Polygon::new(vec![p[3], p[2], p[6], p[4]], None);
            let (Ok(l), Ok(notch)) = (l, notch) else {
                continue;
            };
            let normal = l.normal;
            let (l, notch) = (Shape::Polygon(l), Shape::Polygon(notch));
            // A point of edge (1,1)-(1,2), of edge (1,1)-(2,1), or the vertex (1,1).
            let s = rng.uniform();
            let target = match rng.below(3) {
                0 => p[3] + s * (p[4] - p[3]),
                1 => p[3] + s * (p[2] - p[3]),
                _ => p[3],
            };
            let side = if rng.below(2) == 0 { 1.0 } else { -1.0 };
            let w: Vec3 = rng.hemisphere(side * normal);
            let origin = target + scale * rng.log_uniform(0.1, 100.0) * w;
            let ray = ray_through(origin, target);
            let hits = [&l, &notch]
                .iter()
                .filter(|shape| kernels.intersect(shape, &ray, f64::INFINITY).is_some())
                .count();
            tally.record(hits >= 1);
        }
    }
    tally
}
