//! The lecture's search: every object tested, the closest hit kept (slide 12).

use super::{Accel, Blocker, Tally};
use crate::geometry::ShapeHit;
use crate::ground::ray::Ray;
use crate::scene::Scene;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// No acceleration: the scene's objects in their order, each tested once per ray.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ObjectList;

impl Accel for ObjectList {
    /// ```text
    /// for each object i: t_i = intersect(ray, object i);  P = the hit with the smallest t_i
    /// tests = N
    /// ```
    /// Each test only looks for hits up to the best so far: a sphere at the same `t` as an
    /// earlier object does not replace it (the tie goes to the lower index); the watertight
    /// polygon test, which compares `t` scaled by its determinant, may take an equal one.
    /// The accelerators reproduce exactly these comparisons ([`super::closest`]).
    #[inline]
    fn closest_hit<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)> {
        let mut closest = None;
        let mut t_max = f64::INFINITY;
        for (index, object) in scene.objects.iter().enumerate() {
            if let Some(hit) = kernels.intersect(&object.shape, ray, t_max) {
                t_max = hit.t;
                closest = Some((index, hit));
            }
        }
        cost.tests(scene.objects.len() as u64);
        closest
    }

    /// ```text
    /// S = Π Kt over the surfaces crossed in (0, t_max);  S = 0 at the first opaque one
    /// ```
    /// Each crossing filters the light by the stages' [`crate::stages::Shadows::shadow_filter`]
    /// of its `Kt` (the reference: `Kt` itself); a surface that lets none through is opaque.
    /// Stops at the first opaque surface: a shadow ray only needs to know whether something
    /// is hit, not which hit is closest (slide 24). In index order, the first one met is the
    /// lowest-numbered, whichever [`Blocker`] is asked for.
    #[inline]
    fn transmittance<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        _blocker: Blocker,
        cost: &mut C,
    ) -> Transmission {
        let mut result = Transmission {
            transmittance: 1.0,
            blocker: None,
            tests: 0,
        };
        for (index, object) in scene.objects.iter().enumerate() {
            result.tests += 1;
            let mut crossings = 0;
            kernels.crossings(&object.shape, ray, t_max, |_| crossings += 1);
            if crossings > 0 {
                let share = kernels.shadow_filter(scene.materials[object.material].kt);
                if share == 0.0 {
                    result.transmittance = 0.0;
                    result.blocker = Some(index);
                    break;
                }
                result.transmittance *= share.powi(crossings);
            }
        }
        cost.tests(result.tests);
        result
    }
}
