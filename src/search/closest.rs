//! How an accelerator that tests objects out of order still gives the list's answer, bit
//! for bit.
//!
//! The list (slide 12) tests every object in index order, each with the best `t` so far as
//! its limit, and keeps a hit whenever the test returns one. Its answer is the hit with
//! the smallest `t`, ties to the lower index, except where two hits are so close that the
//! test's own rounding decides (the watertight triangle test compares `t` scaled by its
//! determinant, so of two hits an ulp apart on a shared edge the second may still be
//! taken). An accelerator meets the objects in another order, so:
//!
//! - [`Closest`] keeps every hit within a small relative margin of the best one, and asks
//!   each object for hits up to a little beyond the best, so that no such near-tie is
//!   lost; when only one hit is that close, it is the list's answer; when several are, the
//!   list's own comparisons are replayed on them in index order.
//! - [`Shadow`] keeps the lowest-numbered opaque object in the way (the one the list stops
//!   at) and the transparent ones the ray crosses, and multiplies their `Kt` in index
//!   order, as the list does.
//!
//! Both fall back on the list itself in the cases their fixed-size buffers cannot hold.

use super::{Blocker, ObjectList, Tally};
use crate::geometry::ShapeHit;
use crate::ground::ray::Ray;
use crate::scene::Scene;
use crate::search::Accel;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// The relative margin `m` within which two hits count as a near-tie: `2⁻²⁰`.
///
/// It must be far larger than the kernels' rounding in comparing a hit with `t_max`
/// (about `2⁻⁵²` in double and `2⁻²³` in single precision), and small enough that real
/// near-ties stay rare.
pub const TIE_MARGIN: f64 = 1.0 / (1u64 << 20) as f64;

/// Hits kept at once; more near-ties than this fall back on the list.
const KEPT: usize = 4;

/// The closest hit of a search that meets objects in any order.
#[derive(Clone, Debug)]
pub struct Closest {
    best: f64,
    hits: [(u32, ShapeHit); KEPT],
    len: usize,
    overflow: bool,
}

impl Default for Closest {
    fn default() -> Self {
        Self {
            best: f64::INFINITY,
            hits: [(0, ShapeHit::at(0.0)); KEPT],
            len: 0,
            overflow: false,
        }
    }
}

impl Closest {
    /// The `t_max` to test the next object with, and the farthest a bounding volume may
    /// start to be worth entering:
    ///
    /// ```text
    /// limit = t_best · (1 + 4m)       (∞ before the first hit)
    /// ```
    #[inline(always)]
    #[must_use]
    pub fn limit(&self) -> f64 {
        self.best * (1.0 + 4.0 * TIE_MARGIN)
    }

    /// True once some object was hit.
    #[must_use]
    pub fn found(&self) -> bool {
        self.len > 0 || self.overflow
    }

    /// Tests object `index` with the current limit and keeps its hit.
    #[inline(always)]
    pub fn test<K: Stages>(&mut self, scene: &Scene, kernels: &K, ray: &Ray, index: u32) {
        let limit = self.limit();
        if let Some(hit) = kernels.intersect(&scene.objects[index as usize].shape, ray, limit) {
            self.offer(index, hit);
        }
    }

    /// Keeps the hit `hit` of object `index` (found with `t_max` no smaller than
    /// [`Closest::limit`]).
    #[inline]
    pub fn offer(&mut self, index: u32, hit: ShapeHit) {
        if hit.t < self.best {
            self.best = hit.t;
            // Hits now beyond the limit can no longer matter.
            let limit = self.limit();
            let mut kept = 0;
            for i in 0..self.len {
                if self.hits[i].1.t <= limit {
                    self.hits[kept] = self.hits[i];
                    kept += 1;
                }
            }
            self.len = kept;
        }
        if self.len == KEPT {
            self.overflow = true;
        } else {
            self.hits[self.len] = (index, hit);
            self.len += 1;
        }
    }

    /// The list's answer.
    ///
    /// ```text
    /// sort the kept hits by t; S = the first, and each next one within (1 + m) of the last in S
    /// |S| = 1: that hit;  otherwise: the list's loop over S in index order
    /// ```
    /// Every hit beyond `S` is more than `m` away from all of `S`, so the list's limit
    /// when it reaches the first of `S` (∞, or the `t` of a farther object) makes no
    /// difference to that object's answer. When `S` reaches past `t_best · (1 + 2m)` (a
    /// chain of near-ties, where objects beyond the limit might belong to it), or more
    /// hits were found than can be kept, the list runs instead.
    pub fn finish<K: Stages, C: Tally>(
        &mut self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)> {
        if self.overflow {
            return ObjectList.closest_hit(scene, kernels, ray, cost);
        }
        let hits = &mut self.hits[..self.len];
        match hits.len() {
            0 => return None,
            1 => return Some((hits[0].0 as usize, hits[0].1)),
            _ => {}
        }
        hits.sort_unstable_by(|a, b| a.1.t.total_cmp(&b.1.t).then(a.0.cmp(&b.0)));
        let mut size = 1;
        while size < hits.len() && hits[size].1.t <= hits[size - 1].1.t * (1.0 + TIE_MARGIN) {
            size += 1;
        }
        if size == 1 {
            return Some((hits[0].0 as usize, hits[0].1));
        }
        if hits[size - 1].1.t > self.best * (1.0 + 2.0 * TIE_MARGIN) {
            return ObjectList.closest_hit(scene, kernels, ray, cost);
        }
        let near = &mut hits[..size];
        near.sort_unstable_by_key(|h| h.0);
        let (mut index, mut hit) = near[0];
        for &(other, _) in &near[1..] {
            cost.tests(1);
            if let Some(h) = kernels.intersect(&scene.objects[other as usize].shape, ray, hit.t) {
                (index, hit) = (other, h);
            }
        }
        Some((index as usize, hit))
    }
}

/// Transparent objects a shadow ray may cross before the list falls back on itself.
const FILTERS: usize = 8;

/// What a shadow ray meets, gathered in any order.
#[derive(Clone, Debug)]
pub struct Shadow {
    rule: Blocker,
    blocker: u32,
    below: u32,
    filters: [(u32, f64, i32); FILTERS],
    len: usize,
    overflow: bool,
    tests: u64,
}

impl Shadow {
    /// A search that names its blocker by `rule`.
    #[must_use]
    pub fn new(rule: Blocker) -> Self {
        Self {
            rule,
            blocker: u32::MAX,
            below: u32::MAX,
            filters: [(0, 0.0, 0); FILTERS],
            len: 0,
            overflow: false,
            tests: 0,
        }
    }

    /// Objects from this index on need not be tested: an opaque object with a lower
    /// index is already in the way, and the list stops there (0 once any opaque object is
    /// found, for [`Blocker::Any`]: nothing more needs testing).
    #[inline(always)]
    #[must_use]
    pub fn below(&self) -> u32 {
        self.below
    }

    /// Tests object `index` (below [`Shadow::below`]) for crossings in `(0, t_max)`.
    #[inline(always)]
    pub fn test<K: Stages>(
        &mut self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        index: u32,
    ) {
        let object = &scene.objects[index as usize];
        self.tests += 1;
        let mut crossings = 0;
        kernels.crossings(&object.shape, ray, t_max, |_| crossings += 1);
        if crossings > 0 {
            let share = kernels.shadow_filter(scene.materials[object.material].kt);
            if share == 0.0 {
                self.blocker = self.blocker.min(index);
                self.below = match self.rule {
                    Blocker::Any => 0,
                    Blocker::Lowest => self.blocker,
                };
            } else if self.len == FILTERS {
                self.overflow = true;
            } else {
                self.filters[self.len] = (index, share, crossings);
                self.len += 1;
            }
        }
    }

    /// The list's answer.
    ///
    /// ```text
    /// blocked: S = 0, the blocker is the lowest-numbered opaque object crossed (the first met, for Blocker::Any)
    /// otherwise: S = Π Kt^crossings over the transparent objects crossed, in index order
    /// ```
    pub fn finish<K: Stages, C: Tally>(
        &mut self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        cost: &mut C,
    ) -> Transmission {
        cost.tests(self.tests);
        if self.blocker != u32::MAX {
            return Transmission {
                transmittance: 0.0,
                blocker: Some(self.blocker as usize),
                tests: self.tests,
            };
        }
        if self.overflow {
            let mut result = ObjectList.transmittance(scene, kernels, ray, t_max, self.rule, cost);
            result.tests += self.tests;
            return result;
        }
        let filters = &mut self.filters[..self.len];
        filters.sort_unstable_by_key(|f| f.0);
        let mut transmittance = 1.0;
        for &(_, share, crossings) in filters.iter() {
            transmittance *= share.powi(crossings);
        }
        Transmission {
            transmittance,
            blocker: None,
            tests: self.tests,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;
    use crate::search::testing::scattered;
    use crate::stages::kernels::Robust;

    #[test]
    fn hits_beyond_the_limit_are_dropped() {
        let mut c = Closest::default();
        assert_eq!(c.limit(), f64::INFINITY);
        c.offer(3, ShapeHit::at(10.0));
        c.offer(1, ShapeHit::at(5.0));
        assert_eq!(c.len, 1, "10 is far beyond 5 · (1 + 4m)");
        c.offer(2, ShapeHit::at(5.0 * (1.0 + TIE_MARGIN)));
        assert_eq!(c.len, 2, "a near-tie is kept");
        assert!(c.limit() > 5.0 && c.limit() < 5.0001);
    }

    /// Two hits within the margin are settled by the list's comparisons, in index order:
    /// here object 1 is offered first but object 0 has the same `t`.
    #[test]
    fn a_near_tie_is_replayed_in_index_order() {
        let scene = scattered(2, 1);
        let ray = Ray::new(Vec3::new(0.0, 0.0, -20.0), Vec3::Z);
        // A made-up near-tie: the same hit offered for two objects (which the ray may
        // miss); the replay tests the second with the first's t, as the list would.
        let mut c = Closest::default();
        c.offer(1, ShapeHit::at(12.0));
        c.offer(0, ShapeHit::at(12.0));
        let mut cost = crate::search::Traversal::default();
        let answer = c.finish(&scene, &Robust, &ray, &mut cost);
        assert_eq!(cost.tests, 1, "the second of the pair is tested again");
        let expected = Robust
            .intersect(&scene.objects[1].shape, &ray, 12.0)
            .map_or((0, ShapeHit::at(12.0)), |h| (1, h));
        assert_eq!(answer, Some(expected));
    }

    #[test]
    fn the_product_is_taken_in_index_order() {
        let scene = scattered(3, 2);
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        let mut s = Shadow::new(Blocker::Lowest);
        for (index, kt, crossings) in [(9, 0.3, 1), (2, 0.77, 2), (5, 0.613, 1)] {
            s.filters[s.len] = (index, kt, crossings);
            s.len += 1;
        }
        let passed = s.finish(&scene, &Robust, &ray, 1.0, &mut crate::search::NoTally);
        assert_eq!(passed.transmittance, 1.0 * 0.77f64.powi(2) * 0.613 * 0.3);
        assert_eq!(passed.blocker, None);
    }
}
