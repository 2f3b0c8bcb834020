//! What the tracer tells an observer while it works: the [`Recorder`] trait.
//!
//! The tracer is generic over its recorder. [`NoRecorder`] does nothing and, once the
//! compiler has inlined its empty methods, costs nothing: a plain render pays for no
//! recording. [`crate::record::stats::Stats`] counts rays; [`crate::record::raytree::TreeRecorder`] keeps
//! every ray of a pixel as a tree. A pair `(A, B)` of recorders records into both.

use serde::{Deserialize, Serialize};

use crate::ground::math::{Color, Vec2, Vec3};
use crate::ground::ray::RayKind;
use crate::stages::refraction::Snell;
use crate::stages::sampling::Sampling;

/// How a ray (or a branch that was not traced) ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// It hit an object (and returns the colour computed there).
    Hit,
    /// It hit nothing and returns the background (slide 10, criteria 1 and 2).
    Missed,
    /// A shadow ray that reached its light unobstructed.
    Lit,
    /// A shadow ray stopped by an opaque object.
    Blocked,
    /// A shadow ray that reached its light through transparent objects, dimmed by their `Kt`.
    Filtered,
    /// Not traced: its weight is below `min_weight` (slide 10, criterion 3).
    BelowMinWeight,
    /// Not traced: its depth would exceed `max_depth` (slide 10, criterion 4).
    MaxDepth,
    /// Not traced: a refraction ray beyond the critical angle; the light is reflected.
    TotalInternalReflection,
    /// Not traced: the effect it belongs to is off.
    EffectOff,
    /// Not traced: the pixel has used up its ray budget (`max_rays_per_pixel`).
    Budget,
}

impl Outcome {
    /// The snake_case name used in JSON and text trees.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Hit => "hit",
            Self::Missed => "missed",
            Self::Lit => "lit",
            Self::Blocked => "blocked",
            Self::Filtered => "filtered",
            Self::BelowMinWeight => "below_min_weight",
            Self::MaxDepth => "max_depth",
            Self::TotalInternalReflection => "total_internal_reflection",
            Self::EffectOff => "effect_off",
            Self::Budget => "budget",
        }
    }

    /// True for the outcomes of branches that were not traced.
    #[must_use]
    pub fn is_not_traced(self) -> bool {
        matches!(
            self,
            Self::BelowMinWeight
                | Self::MaxDepth
                | Self::TotalInternalReflection
                | Self::EffectOff
                | Self::Budget
        )
    }
}

/// A ray as it is spawned: what it is for, where it starts and goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayStart {
    /// Viewing, shadow, reflection or refraction.
    pub kind: RayKind,
    /// Depth in the ray tree: the viewing ray is 1, each child one more.
    pub depth: u32,
    /// The product of the coefficients (`Ks`, `Kt`) along the path from the eye.
    pub weight: f64,
    /// Start point.
    pub origin: Vec3,
    /// Unit direction; `None` for a branch that was not traced and whose direction was
    /// never computed.
    pub direction: Option<Vec3>,
    /// Index of the light, for shadow rays.
    pub light: Option<usize>,
    /// Snell's law at the boundary, for refraction rays (and total internal reflection).
    pub snell: Option<Snell>,
}

/// Where a ray hit, as shading saw it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HitRecord {
    /// Index of the object hit.
    pub object: usize,
    /// Ray parameter of the hit.
    pub t: f64,
    /// The hit point.
    pub point: Vec3,
    /// Unit normal, turned to face the incoming ray.
    pub normal: Vec3,
    /// True when the ray hit the back of the surface (it was inside the object).
    pub inside: bool,
    /// Texture coordinates, when a texture was looked up.
    pub uv: Option<Vec2>,
    /// The surface colour used for shading (the texel when textured).
    pub color: Color,
}

/// An observer of the tracer. Every method has an empty default.
///
/// Calls nest like the rays: `enter`, then for that ray `intersection_tests` (and
/// `nodes_visited`), `hit`, the children's calls, `local`, and finally `leave`. A branch that
/// is not traced gets a single `not_traced`. After each shadow ray (traced or not),
/// `light_share` gives its light's term of the local intensity.
pub trait Recorder {
    /// False for a recorder that keeps nothing: the tracer then does not count the work of
    /// its searches (intersection tests, nodes visited), so a plain render pays for no
    /// counting either.
    const COUNTS: bool = true;

    /// False for a recorder that does not look at which object blocked a shadow ray
    /// ([`Recorder::shadow`]): the search may then stop at the first opaque object it
    /// meets instead of finding the one the list would name.
    const NAMES_BLOCKER: bool = true;

    /// A new viewing ray of the pixel is about to be traced through image position `(sx, sy)`.
    #[inline(always)]
    fn begin_sample(&mut self, _sx: f64, _sy: f64) {}
    /// A ray is about to be traced.
    #[inline(always)]
    fn enter(&mut self, _ray: &RayStart) {}
    /// `count` ray-object intersection tests were run for the current ray.
    #[inline(always)]
    fn intersection_tests(&mut self, _count: u64) {}
    /// `count` nodes of an acceleration structure were visited for the current ray.
    #[inline(always)]
    fn nodes_visited(&mut self, _count: u64) {}
    /// The current ray hit an object.
    #[inline(always)]
    fn hit(&mut self, _hit: &HitRecord) {}
    /// The local intensity `Il` at the current ray's hit, and its ambient term `Ia·Kd·Cd`.
    #[inline(always)]
    fn local(&mut self, _ambient: Color, _il: Color) {}
    /// The term of the local intensity that the light of the shadow ray just recorded adds
    /// (0 when it was blocked): `Sj·Ij·(Kd·Cd·(n·L) + Ksp·(Rl·V)^α)`.
    #[inline(always)]
    fn light_share(&mut self, _share: Color) {}
    /// What the current shadow ray let through (1 lit, 0 blocked) and what blocked it.
    #[inline(always)]
    fn shadow(&mut self, _transmittance: f64, _blocker: Option<usize>) {}
    /// The current ray is finished: how it ended and the colour it returns to its parent.
    #[inline(always)]
    fn leave(&mut self, _outcome: Outcome, _color: Color) {}
    /// A branch was not traced, for `reason`.
    #[inline(always)]
    fn not_traced(&mut self, _ray: &RayStart, _reason: Outcome) {}
    /// The pixel is finished; `color` is the mean of its samples, weighted as `sampling`
    /// weighs them ([`Sampling::sample_weights`]).
    #[inline(always)]
    fn end_pixel(&mut self, _x: u32, _y: u32, _color: Color, _sampling: &Sampling) {}
}

/// The recorder that records nothing; the compiler removes it entirely.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoRecorder;

impl Recorder for NoRecorder {
    const COUNTS: bool = false;
    const NAMES_BLOCKER: bool = false;
}

/// A recorder that can be split over threads: each row gets a fresh one, and the rows'
/// recorders are merged in order afterwards.
pub trait MergeRecorder: Recorder + Default + Send {
    /// Adds what `other` recorded.
    fn merge(&mut self, other: Self);
}

impl MergeRecorder for NoRecorder {
    #[inline(always)]
    fn merge(&mut self, _other: Self) {}
}

impl<A: Recorder, B: Recorder> Recorder for (A, B) {
    const COUNTS: bool = A::COUNTS || B::COUNTS;
    const NAMES_BLOCKER: bool = A::NAMES_BLOCKER || B::NAMES_BLOCKER;

    fn begin_sample(&mut self, sx: f64, sy: f64) {
        self.0.begin_sample(sx, sy);
        self.1.begin_sample(sx, sy);
    }
    fn enter(&mut self, ray: &RayStart) {
        self.0.enter(ray);
        self.1.enter(ray);
    }
    fn intersection_tests(&mut self, count: u64) {
        self.0.intersection_tests(count);
        self.1.intersection_tests(count);
    }
    fn hit(&mut self, hit: &HitRecord) {
        self.0.hit(hit);
        self.1.hit(hit);
    }
    fn nodes_visited(&mut self, count: u64) {
        self.0.nodes_visited(count);
        self.1.nodes_visited(count);
    }
    fn local(&mut self, ambient: Color, il: Color) {
        self.0.local(ambient, il);
        self.1.local(ambient, il);
    }
    fn light_share(&mut self, share: Color) {
        self.0.light_share(share);
        self.1.light_share(share);
    }
    fn shadow(&mut self, transmittance: f64, blocker: Option<usize>) {
        self.0.shadow(transmittance, blocker);
        self.1.shadow(transmittance, blocker);
    }
    fn leave(&mut self, outcome: Outcome, color: Color) {
        self.0.leave(outcome, color);
        self.1.leave(outcome, color);
    }
    fn not_traced(&mut self, ray: &RayStart, reason: Outcome) {
        self.0.not_traced(ray, reason);
        self.1.not_traced(ray, reason);
    }
    fn end_pixel(&mut self, x: u32, y: u32, color: Color, sampling: &Sampling) {
        self.0.end_pixel(x, y, color, sampling);
        self.1.end_pixel(x, y, color, sampling);
    }
}
