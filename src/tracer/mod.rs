//! The recursive Whitted tracer (slide 12), generic over its kernels, its accelerator and
//! its recorder.
//!
//! The slide's pseudocode, and this tracer's version of it:
//!
//! ```text
//! RayTracing (start, direction, weight, color) {          (slide 12)
//!   if (weight < MinWeight) color = black;
//!   else {
//!     compute the intersection point of the ray with all surfaces;
//!     select the intersection point P closest to start;
//!     if (no intersection point) color = black;
//!     else {
//!       Il, compute local intensity at the intersection point P;
//!       compute reflection direction R;  RayTracing (P, R, weight * Ws, Is);
//!       compute refraction direction T;  RayTracing (P, T, weight * Wt, It);
//!       color = Il + Ks Is + Kt It;
//!     }
//!   }
//! }
//!
//! trace(ray, weight):                                      (this tracer)
//!   find the closest hit P; none: color = background
//!   Il = local intensity at P                  (a shadow ray to each light with n · L > 0)
//!   refraction first: T, or total internal reflection
//!   Is = trace(P, Rs, weight·Ks)               (Ks + Kt on total internal reflection)
//!   It = trace(P, T, weight·Kt)
//!   color = Il + Ks·Is + Kt·It
//!   a child with weight·K < MinWeight or a depth > max_depth is not traced (black)
//! ```
//!
//! Where it departs from the slides, and why:
//! - A ray that hits nothing returns the scene's `background`; the slide says black, and
//!   the default background is black, so a scene that sets none gets the slide's answer.
//! - The recursion weights `Ws` and `Wt` (never defined on the slide) are taken to be `Ks`
//!   and `Kt`, the coefficients of the sum: a child's weight is the product of the
//!   coefficients along its path, its share of the pixel.
//! - On total internal reflection the lecture says only that the square root is imaginary.
//!   This project gives the refraction's share `Kt` to the reflection ray (its weight is
//!   `Ks + Kt`), because the light that cannot leave the medium is all reflected: dropping
//!   it would darken glass at grazing angles for no physical reason.
//! - The weight test is made before a child is spawned, not on entry, so that a branch
//!   that is not traced is recorded with its reason (the colour it brings back is black,
//!   as on the slide).
//! - A shadow ray is skipped when `n · L ≤ 0` (slide 24 says "negative"; at 0 the light
//!   grazes the surface and adds nothing).
//! - A transparent object between a point and a light does not block the shadow ray: each
//!   transparent surface it crosses filters the light by its `Kt`, and the shadow ray is
//!   not bent (slide 24's "more computations" are left open by the lecture).
//!
//! Each stage is a unit of [`crate::stages`]; the recursion (`pass.rs`) only wires them
//! together, calling each wherever the lecture uses that step. Every formula it applies
//! goes through the [`Stages`], every search for a hit through an [`Accel`], and
//! everything it does is reported to a [`Recorder`]; all three are type parameters, so a
//! plain render with the reference kernels and [`crate::record::recorder::NoRecorder`]
//! compiles to the formulas and the search alone. The accelerator (`--accel`) is built
//! once per tracer, on first use. Branches that are not traced (effect off, too deep, too
//! light, over the pixel's ray budget, total internal reflection) are reported to the
//! recorder with their reason.

pub mod budget;
pub mod render;

use std::sync::{Arc, OnceLock};

use crate::ground::math::Color;
use crate::record::recorder::Recorder;
use crate::scene::Scene;
use crate::search::{Accel, AccelChoice, Accelerator, BuildInfo};
use crate::stages::choice::KernelChoice;
use crate::stages::Stages;

use crate::stages::sampling::Sampling;

/// A call to the recorder. The build that measures what these calls cost is made with
/// `--features no-hooks`: there every one of them, and the counting of the searches' work,
/// is compiled out, and a plain render's instruction count must stay the same (README,
/// "What the search and the recorder cost").
macro_rules! hook {
    ($call:expr) => {
        #[cfg(not(feature = "no-hooks"))]
        {
            $call;
        }
        // Compiled but never run, so that the build without hooks sees the same variables
        // used.
        #[cfg(feature = "no-hooks")]
        {
            let _ = || $call;
        }
    };
}

mod pass;

use pass::Pass;

/// How a scene is traced: the kernels, how pixels are sampled, and the search for hits.
///
/// Made with [`Tracer::new`] and changed with the `with_` methods. The accelerator is
/// built for [`Tracer::scene`] the first time it is needed (or by [`Tracer::build`]), once,
/// and shared by the tracer's copies.
#[derive(Clone, Debug)]
pub struct Tracer<'s> {
    /// The scene.
    pub scene: &'s Scene,
    /// Intersection and spawning kernels.
    pub kernels: KernelChoice,
    /// Where each pixel's viewing rays pass.
    pub sampling: Sampling,
    accel: AccelChoice,
    built: Arc<OnceLock<(Accelerator, BuildInfo)>>,
}

/// A tracer's accelerator, shared by [`Tracer::with_shared_accel`].
#[derive(Clone, Debug)]
pub struct SharedAccel(Arc<OnceLock<(Accelerator, BuildInfo)>>, AccelChoice);

impl<'s> Tracer<'s> {
    /// A tracer with robust kernels, one sample per pixel and the BVH.
    #[must_use]
    pub fn new(scene: &'s Scene) -> Self {
        Self {
            scene,
            kernels: KernelChoice::Robust,
            sampling: Sampling::Grid(1),
            accel: AccelChoice::default(),
            built: Arc::default(),
        }
    }

    /// The same tracer with another search for hits. The picture does not change, only
    /// the time it takes.
    #[must_use]
    pub fn with_accel(self, accel: AccelChoice) -> Self {
        if accel == self.accel {
            return self;
        }
        Self {
            accel,
            built: Arc::default(),
            ..self
        }
    }

    /// The same settings for another scene (its accelerator built anew).
    #[must_use]
    pub fn for_scene<'t>(&self, scene: &'t Scene) -> Tracer<'t> {
        Tracer {
            scene,
            kernels: self.kernels,
            sampling: self.sampling,
            accel: self.accel,
            built: Arc::default(),
        }
    }

    /// A handle on this tracer's accelerator (built or not yet), to give to
    /// [`Tracer::with_shared_accel`].
    #[must_use]
    pub fn shared_accel(&self) -> SharedAccel {
        SharedAccel(Arc::clone(&self.built), self.accel)
    }

    /// The same tracer using the accelerator of `shared`, built once for all: for a scene
    /// with the same objects as the one `shared` came from (the same scene with other
    /// limits or effects). A handle of another search is ignored.
    #[must_use]
    pub fn with_shared_accel(self, shared: &SharedAccel) -> Self {
        if shared.1 != self.accel {
            return self;
        }
        Self {
            built: Arc::clone(&shared.0),
            ..self
        }
    }

    /// The search for hits this tracer uses.
    #[must_use]
    pub fn accel(&self) -> AccelChoice {
        self.accel
    }

    /// Builds the accelerator now (if it is not built yet), calling `progress(done, total)`
    /// as the build goes, and says what it made and what it cost.
    pub fn build(&self, progress: &mut dyn FnMut(usize, usize)) -> BuildInfo {
        self.built
            .get_or_init(|| Accelerator::build(self.scene, self.accel, progress))
            .1
    }

    /// The accelerator, built on first use.
    #[must_use]
    pub fn accelerator(&self) -> &Accelerator {
        &self
            .built
            .get_or_init(|| Accelerator::build(self.scene, self.accel, &mut |_, _| {}))
            .0
    }

    /// The same tracer with other kernels.
    #[must_use]
    pub fn with_kernels(self, kernels: KernelChoice) -> Self {
        Self { kernels, ..self }
    }

    /// The same tracer with another sampling of each pixel.
    #[must_use]
    pub fn with_sampling(self, sampling: Sampling) -> Self {
        Self { sampling, ..self }
    }

    /// The colour of pixel `(x, y)`: the mean of its viewing rays (see [`Sampling`]), with
    /// the kernels [`Tracer::kernels`] names and the accelerator [`Tracer::accel`] names.
    pub fn trace_pixel<R: Recorder>(&self, x: u32, y: u32, recorder: &mut R) -> Color {
        let accel = self.accelerator();
        crate::with_kernels!(self.kernels, |k| self
            .trace_pixel_with(k, accel, x, y, recorder))
    }

    /// [`Tracer::trace_pixel`] with the given kernels and accelerator, resolved at compile
    /// time (`self.kernels` and `self.accel` are not used).
    ///
    /// The pixel's rays share one budget, the scene's `max_rays_per_pixel`: once that many
    /// rays are traced, every further shadow, reflection or refraction branch is recorded
    /// as [`crate::record::recorder::Outcome::Budget`] and brings back black. (Each sample's viewing ray is still
    /// traced, so that every part of the pixel has a colour: a pixel traces at most the
    /// budget plus its viewing rays.)
    pub fn trace_pixel_with<K: Stages, A: Accel, R: Recorder>(
        &self,
        kernels: &K,
        accel: &A,
        x: u32,
        y: u32,
        recorder: &mut R,
    ) -> Color {
        let mut pass = Pass {
            scene: self.scene,
            kernels,
            accel,
            rays: 0,
            last_blockers: &mut [],
        };
        self.trace_pixel_in(&mut pass, x, y, recorder)
    }

    /// The colours of the pixels from the start of row `y0` on, `width` to a row, as many
    /// as `colors` holds: what [`Tracer::trace_pixel`] gives each of them. For a recorder
    /// that neither counts work nor names blockers (a plain render), the rows keep, for each
    /// light, the last opaque object that blocked a shadow ray to it, and test it first:
    /// neighbouring pixels' shadow rays mostly meet the same one.
    pub fn trace_rows<R: Recorder>(
        &self,
        y0: u32,
        width: u32,
        colors: &mut [Color],
        recorder: &mut R,
    ) {
        let accel = self.accelerator();
        crate::with_kernels!(self.kernels, |k| {
            let mut last_blockers = vec![pass::NO_BLOCKER; self.scene.lights.len()];
            let mut pass = Pass {
                scene: self.scene,
                kernels: k,
                accel,
                rays: 0,
                last_blockers: &mut last_blockers,
            };
            for (i, color) in colors.iter_mut().enumerate() {
                let (x, y) = (
                    (i % width as usize) as u32,
                    y0 + (i / width as usize) as u32,
                );
                *color = self.trace_pixel_in(&mut pass, x, y, recorder);
            }
        });
    }

    /// One pixel traced with `pass`, which starts it with no rays spent.
    fn trace_pixel_in<K: Stages, A: Accel, R: Recorder>(
        &self,
        pass: &mut Pass<'_, K, A>,
        x: u32,
        y: u32,
        recorder: &mut R,
    ) -> Color {
        pass.rays = 0;
        let color = self
            .sampling
            .pixel_color(x, y, |sx, sy| pass.trace_viewing(sx, sy, recorder));
        hook!(recorder.end_pixel(x, y, color, &self.sampling));
        color
    }
}
