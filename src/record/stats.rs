//! Render statistics, in the manner of POV-Ray's: how many rays of each kind, how many
//! intersection tests, and why branches ended.

use serde::Serialize;

use crate::ground::math::Color;
use crate::ground::ray::RayKind;
use crate::record::recorder::{MergeRecorder, Outcome, RayStart, Recorder};
use crate::stages::sampling::Sampling;

/// Rays traced, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RayCounts {
    /// Viewing rays (one per sample).
    pub viewing: u64,
    /// Shadow rays.
    pub shadow: u64,
    /// Reflection rays.
    pub reflection: u64,
    /// Refraction rays.
    pub refraction: u64,
}

impl RayCounts {
    /// The count for `kind`.
    #[must_use]
    pub fn get(&self, kind: RayKind) -> u64 {
        match kind {
            RayKind::Viewing => self.viewing,
            RayKind::Shadow => self.shadow,
            RayKind::Reflection => self.reflection,
            RayKind::Refraction => self.refraction,
        }
    }

    fn get_mut(&mut self, kind: RayKind) -> &mut u64 {
        match kind {
            RayKind::Viewing => &mut self.viewing,
            RayKind::Shadow => &mut self.shadow,
            RayKind::Reflection => &mut self.reflection,
            RayKind::Refraction => &mut self.refraction,
        }
    }

    /// All rays.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.viewing + self.shadow + self.reflection + self.refraction
    }
}

/// Why branches of the ray tree ended (slide 10), and branches not traced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Terminations {
    /// Rays that hit nothing.
    pub missed: u64,
    /// Branches cut because their weight fell below `min_weight`.
    pub below_min_weight: u64,
    /// Branches cut because they would go deeper than `max_depth`.
    pub max_depth: u64,
    /// Refraction branches that could not happen (total internal reflection).
    pub total_internal_reflection: u64,
    /// Branches of effects that are off.
    pub effect_off: u64,
    /// Branches not traced because their pixel had used up its ray budget.
    pub budget: u64,
}

/// What shadow rays found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ShadowCounts {
    /// Reached their light unobstructed.
    pub lit: u64,
    /// Stopped by an opaque object.
    pub blocked: u64,
    /// Dimmed by transparent objects.
    pub filtered: u64,
}

/// Counts gathered during a render; a [`Recorder`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Stats {
    /// Rays traced, by kind.
    pub rays: RayCounts,
    /// Ray-object intersection tests.
    pub intersection_tests: u64,
    /// Ends of branches.
    pub terminated: Terminations,
    /// Shadow-ray outcomes.
    pub shadow_rays: ShadowCounts,
    /// The deepest viewing, reflection or refraction ray traced (at most `max_depth`).
    pub max_depth_reached: u32,
    /// Pixels that used up their ray budget (`max_rays_per_pixel`) and lost branches to it.
    pub pixels_over_budget: u64,
    /// Nodes of the acceleration structure visited (0 without one).
    pub nodes_visited: u64,
    /// Whether the pixel being traced has lost a branch to the budget.
    #[serde(skip)]
    pixel_over_budget: bool,
}

impl Recorder for Stats {
    // The counts are those of a plain render: its shadow rays stop at the first opaque
    // object they meet.
    const NAMES_BLOCKER: bool = false;

    #[inline]
    fn enter(&mut self, ray: &RayStart) {
        *self.rays.get_mut(ray.kind) += 1;
        // Shadow rays sit one level below the hit they light but are not limited by max_depth.
        if ray.kind != RayKind::Shadow {
            self.max_depth_reached = self.max_depth_reached.max(ray.depth);
        }
    }

    #[inline]
    fn intersection_tests(&mut self, count: u64) {
        self.intersection_tests += count;
    }

    #[inline]
    fn nodes_visited(&mut self, count: u64) {
        self.nodes_visited += count;
    }

    #[inline]
    fn leave(&mut self, outcome: Outcome, _color: Color) {
        match outcome {
            Outcome::Missed => self.terminated.missed += 1,
            Outcome::Lit => self.shadow_rays.lit += 1,
            Outcome::Blocked => self.shadow_rays.blocked += 1,
            Outcome::Filtered => self.shadow_rays.filtered += 1,
            _ => {}
        }
    }

    #[inline]
    fn not_traced(&mut self, _ray: &RayStart, reason: Outcome) {
        let counter = match reason {
            Outcome::BelowMinWeight => &mut self.terminated.below_min_weight,
            Outcome::MaxDepth => &mut self.terminated.max_depth,
            Outcome::TotalInternalReflection => &mut self.terminated.total_internal_reflection,
            Outcome::Budget => {
                self.pixel_over_budget = true;
                &mut self.terminated.budget
            }
            _ => &mut self.terminated.effect_off,
        };
        *counter += 1;
    }

    #[inline]
    fn end_pixel(&mut self, _x: u32, _y: u32, _color: Color, _sampling: &Sampling) {
        if self.pixel_over_budget {
            self.pixels_over_budget += 1;
            self.pixel_over_budget = false;
        }
    }
}

impl MergeRecorder for Stats {
    fn merge(&mut self, other: Self) {
        for kind in RayKind::ALL {
            *self.rays.get_mut(kind) += other.rays.get(kind);
        }
        self.intersection_tests += other.intersection_tests;
        let (t, o) = (&mut self.terminated, other.terminated);
        t.missed += o.missed;
        t.below_min_weight += o.below_min_weight;
        t.max_depth += o.max_depth;
        t.total_internal_reflection += o.total_internal_reflection;
        t.effect_off += o.effect_off;
        t.budget += o.budget;
        let (s, o) = (&mut self.shadow_rays, other.shadow_rays);
        s.lit += o.lit;
        s.blocked += o.blocked;
        s.filtered += o.filtered;
        self.max_depth_reached = self.max_depth_reached.max(other.max_depth_reached);
        self.pixels_over_budget += other.pixels_over_budget;
        self.nodes_visited += other.nodes_visited;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;

    fn start(kind: RayKind, depth: u32) -> RayStart {
        RayStart {
            kind,
            depth,
            weight: 1.0,
            origin: Vec3::ZERO,
            direction: None,
            light: None,
            snell: None,
        }
    }

    #[test]
    fn counts_rays_and_merges() {
        let mut a = Stats::default();
        a.enter(&start(RayKind::Viewing, 1));
        a.enter(&start(RayKind::Reflection, 2));
        a.leave(Outcome::Missed, Color::ZERO);
        a.not_traced(&start(RayKind::Refraction, 3), Outcome::MaxDepth);
        let mut b = Stats::default();
        b.enter(&start(RayKind::Shadow, 4));
        b.leave(Outcome::Blocked, Color::ZERO);
        a.merge(b);
        assert_eq!(
            a.rays,
            RayCounts {
                viewing: 1,
                shadow: 1,
                reflection: 1,
                refraction: 0
            }
        );
        assert_eq!(a.terminated.max_depth, 1);
        assert_eq!(a.terminated.missed, 1);
        assert_eq!(a.shadow_rays.blocked, 1);
        assert_eq!(
            a.max_depth_reached, 2,
            "shadow rays do not count towards the depth"
        );
    }
}
