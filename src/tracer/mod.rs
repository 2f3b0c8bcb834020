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
//! Each stage lives in its own module; this one only wires them together. Every formula it
//! applies goes through a [`Kernels`] implementation, every search for a hit through an
//! [`Accel`], and everything it does is reported to a [`Recorder`]; all three are type
//! parameters, so a plain render with the reference kernels and [`crate::record::recorder::NoRecorder`]
//! compiles to the formulas and the search alone. The accelerator (`--accel`) is built
//! once per tracer, on first use. Branches that are not traced
//! (effect off, too deep, too light, over the pixel's ray budget, total internal reflection)
//! are reported to the recorder with their reason.

pub mod budget;
pub mod render;

use std::sync::{Arc, OnceLock};

use crate::geometry::ShapeHit;
use crate::geometry::SurfacePoint;
use crate::ground::math::{is_finite3, Color, Vec3};
use crate::ground::ray::{Ray, RayKind};
use crate::record::recorder::{HitRecord, Outcome, RayStart, Recorder};
use crate::scene::effects::Effect;
use crate::scene::light::to_light;
use crate::scene::Scene;
use crate::search::{Accel, AccelChoice, Accelerator, Blocker, BuildInfo, NoTally, Traversal};
use crate::stages::choice::KernelChoice;
use crate::stages::intersection::Intersect;
use crate::stages::kernels::{Kernels, LightAtPoint};
use crate::stages::refraction::{MediumStack, Snell};
use crate::stages::sampling::Sampling;
use crate::stages::shadow::Transmission;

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

/// A secondary branch: either a ray to trace or a reason it is not traced.
enum Branch {
    Trace(Ray, RayStart, MediumStack),
    Skip(RayStart, Outcome),
}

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
    /// as [`Outcome::Budget`] and brings back black. (Each sample's viewing ray is still
    /// traced, so that every part of the pixel has a colour: a pixel traces at most the
    /// budget plus its viewing rays.)
    pub fn trace_pixel_with<K: Kernels, A: Accel, R: Recorder>(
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
        };
        let color = self
            .sampling
            .pixel_color(x, y, |sx, sy| pass.trace_viewing(sx, sy, recorder));
        hook!(recorder.end_pixel(x, y, color, &self.sampling));
        color
    }
}

/// One pixel being traced: the scene, the kernels and the accelerator, and the rays spent.
struct Pass<'p, K, A> {
    scene: &'p Scene,
    kernels: &'p K,
    accel: &'p A,
    /// Rays traced so far for this pixel, all kinds.
    rays: u64,
}

impl<K: Kernels, A: Accel> Pass<'_, K, A> {
    /// The colour of the viewing ray through image position `(sx, sy)` (pixel units).
    fn trace_viewing<R: Recorder>(&mut self, sx: f64, sy: f64, recorder: &mut R) -> Color {
        hook!(recorder.begin_sample(sx, sy));
        let ray = self.kernels.viewing_ray(&self.scene.camera, sx, sy);
        let start = RayStart {
            kind: RayKind::Viewing,
            depth: 1,
            weight: 1.0,
            origin: ray.origin,
            direction: Some(ray.direction),
            light: None,
            snell: None,
        };
        self.trace(&ray, &start, MediumStack::default(), recorder)
    }

    /// The accelerator's closest hit, its work reported to the recorder (and not counted
    /// at all for a recorder that keeps nothing).
    #[inline(always)]
    fn closest_hit<R: Recorder>(&self, ray: &Ray, recorder: &mut R) -> Option<(usize, ShapeHit)> {
        if !R::COUNTS || cfg!(feature = "no-hooks") {
            return self
                .accel
                .closest_hit(self.scene, self.kernels, ray, &mut NoTally);
        }
        let mut search = Traversal::default();
        let closest = self
            .accel
            .closest_hit(self.scene, self.kernels, ray, &mut search);
        hook!(recorder.intersection_tests(search.tests));
        if search.nodes > 0 {
            hook!(recorder.nodes_visited(search.nodes));
        }
        closest
    }

    /// What the shadow ray lets through, as [`Pass::closest_hit`] reports its work.
    #[inline(always)]
    fn transmittance<R: Recorder>(&self, ray: &Ray, t_max: f64, recorder: &mut R) -> Transmission {
        let blocker = if R::NAMES_BLOCKER {
            Blocker::Lowest
        } else {
            Blocker::Any
        };
        let (scene, kernels) = (self.scene, self.kernels);
        if !R::COUNTS || cfg!(feature = "no-hooks") {
            return self
                .accel
                .transmittance(scene, kernels, ray, t_max, blocker, &mut NoTally);
        }
        let mut search = Traversal::default();
        let passed = self
            .accel
            .transmittance(scene, kernels, ray, t_max, blocker, &mut search);
        hook!(recorder.intersection_tests(search.tests));
        if search.nodes > 0 {
            hook!(recorder.nodes_visited(search.nodes));
        }
        passed
    }

    /// True once the pixel has traced as many rays as its budget allows.
    #[inline]
    fn over_budget(&self) -> bool {
        self.rays >= self.scene.max_rays
    }

    /// The colour a ray brings back (the lecture's `RayTracing`), with the ray already spawned.
    ///
    /// ```text
    /// n = −n if d · n > 0                  (the normal faces the incoming ray)
    /// Il = Ia · Kd · Cd  +  Σj Sj · Ij · (Kd · Cd · (n · L) + Ksp · (Rl · V)^α)
    /// Il = ambient + Σj light terms
    /// color = Il + Ks·Is + Kt·It
    /// ```
    /// On total internal reflection the reflection ray carries `Ks + Kt` and `It` is not traced.
    fn trace<R: Recorder>(
        &mut self,
        ray: &Ray,
        start: &RayStart,
        media: MediumStack,
        recorder: &mut R,
    ) -> Color {
        let scene = self.scene;
        let kernels = self.kernels;
        self.rays += 1;
        hook!(recorder.enter(start));

        // Intersection: the closest object along the ray.
        let Some((object, shape_hit)) = self.closest_hit(ray, recorder) else {
            hook!(recorder.leave(Outcome::Missed, scene.background));
            return scene.background;
        };
        let shape = &scene.objects[object].shape;
        let material_index = scene.objects[object].material;
        let material = &scene.materials[material_index];
        let surface = kernels.surface_point(&shape, ray, &shape_hit);
        debug_assert!(is_finite3(surface.point) && is_finite3(surface.outward_normal));

        // The normal faces the incoming ray; a ray from behind the surface is inside. The
        // geometric normal decides; a smooth triangle shades with its interpolated normal,
        // unless that one turns away from the ray.
        let inside = ray.direction.dot(surface.outward_normal) > 0.0;
        let shading = kernels.shading_normal(&shape, &shape_hit, &surface);
        let n = match if inside { -shading } else { shading } {
            n if n.dot(ray.direction) < 0.0 => n,
            _ if inside => -surface.outward_normal,
            _ => surface.outward_normal,
        };

        // Texture: replaces the surface colour before shading (slide 21).
        let (color, uv) = match &material.texture {
            Some(texture) if scene.effects.is_on(Effect::Textures) => {
                let uv = shape.uv(&shape_hit, &surface);
                (texture.color_at(uv), Some(uv))
            }
            _ => (material.color, None),
        };
        hook!(recorder.hit(&HitRecord {
            object,
            t: shape_hit.t,
            point: surface.point,
            normal: n,
            inside,
            uv,
            color,
        }));

        // Local intensity Il: ambient, then each light the shadow ray reaches.
        let v = -ray.direction;
        let ambient = kernels.ambient(scene.ambient, material.kd, color);
        let mut local = ambient;
        if material.kd > 0.0 || material.specular > 0.0 {
            for (index, light) in scene.lights.iter().enumerate() {
                let Some((l, _)) = to_light(surface.point, light) else {
                    continue;
                };
                // No shadow ray when n · L ≤ 0: the light is behind the surface (slide 24).
                if !kernels.shoots_shadow_ray(n, l) {
                    continue;
                }
                let reaching = self.shadow_branch(&surface, index, l, start, recorder);
                let share = if reaching == Color::ZERO {
                    Color::ZERO
                } else {
                    kernels.light_intensity(&LightAtPoint {
                        n,
                        l,
                        v,
                        kd: material.kd,
                        color,
                        specular: material.specular,
                        shininess: material.shininess,
                        reaching,
                    })
                };
                hook!(recorder.light_share(share));
                local += share;
            }
        }
        debug_assert!(is_finite3(local), "the local intensity must be finite");
        hook!(recorder.local(ambient, local));

        // Refraction is decided first: on total internal reflection its share Kt goes to the
        // reflection ray instead (the light that cannot leave is reflected).
        let refraction = (material.kt > 0.0).then(|| {
            self.refraction_branch(ray, start, &surface, n, inside, material_index, media)
        });
        let total_internal = matches!(
            refraction,
            Some(Branch::Skip(_, Outcome::TotalInternalReflection))
        );
        let (ks, kt) = if total_internal {
            let own = if scene.effects.is_on(Effect::Reflection) {
                material.ks
            } else {
                0.0
            };
            (own + material.kt, 0.0)
        } else {
            (material.ks, material.kt)
        };

        let is = if ks > 0.0 {
            let reflection =
                self.reflection_branch(ray, start, &surface, n, ks, total_internal, media);
            self.run(reflection, recorder)
        } else {
            Color::ZERO
        };
        let it = match refraction {
            Some(branch) => self.run(branch, recorder),
            None => Color::ZERO,
        };
        let result = kernels.combine(local, ks, is, kt, it);
        debug_assert!(is_finite3(result), "colour must be finite");
        hook!(recorder.leave(Outcome::Hit, result));
        result
    }

    /// The light of light `index` that reaches the surface point: its colour times what the
    /// shadow ray lets through, or all of it when shadows are off.
    fn shadow_branch<R: Recorder>(
        &mut self,
        surface: &SurfacePoint,
        index: usize,
        l: Vec3,
        parent: &RayStart,
        recorder: &mut R,
    ) -> Color {
        let scene = self.scene;
        let light = &scene.lights[index];
        let not_traced = |origin: Vec3, direction: Vec3| RayStart {
            kind: RayKind::Shadow,
            depth: parent.depth + 1,
            weight: parent.weight,
            origin,
            direction: Some(direction),
            light: Some(index),
            snell: None,
        };
        if !scene.effects.is_on(Effect::Shadows) {
            hook!(recorder.not_traced(&not_traced(surface.point, l), Outcome::EffectOff));
            return light.color;
        }
        if self.over_budget() {
            hook!(recorder.not_traced(&not_traced(surface.point, l), Outcome::Budget));
            return Color::ZERO;
        }
        let Some((ray, t_max)) = self.kernels.shadow_ray(surface, &scene.lights, index) else {
            return light.color;
        };
        self.rays += 1;
        hook!(recorder.enter(&not_traced(ray.origin, ray.direction)));
        let passed = self.transmittance(&ray, t_max, recorder);
        hook!(recorder.shadow(passed.transmittance, passed.blocker));
        let outcome = if passed.transmittance == 1.0 {
            Outcome::Lit
        } else if passed.transmittance == 0.0 {
            Outcome::Blocked
        } else {
            Outcome::Filtered
        };
        let reaching = light.color * passed.transmittance;
        hook!(recorder.leave(outcome, reaching));
        reaching
    }

    /// The termination tests shared by reflection and refraction (slide 10), in order:
    /// effect off, too deep, too light, then the pixel's ray budget. `None` when the branch
    /// may be traced.
    ///
    /// ```text
    /// weight' = weight · Ks               (reflection; the slide's Ws)
    /// weight' = weight · (Ks + Kt)        (reflection on total internal reflection)
    /// weight' = weight · Kt               (refraction; the slide's Wt)
    /// weight' < MinWeight or depth' > max_depth: not traced
    /// ```
    fn cut(&self, effect: Effect, child: &RayStart) -> Option<Outcome> {
        let scene = self.scene;
        if !scene.effects.is_on(effect) {
            Some(Outcome::EffectOff)
        } else if child.depth > scene.max_depth {
            Some(Outcome::MaxDepth)
        } else if child.weight < scene.min_weight {
            Some(Outcome::BelowMinWeight)
        } else if self.over_budget() {
            Some(Outcome::Budget)
        } else {
            None
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn reflection_branch(
        &self,
        ray: &Ray,
        parent: &RayStart,
        surface: &SurfacePoint,
        n: Vec3,
        ks: f64,
        total_internal: bool,
        media: MediumStack,
    ) -> Branch {
        let mut child = RayStart {
            kind: RayKind::Reflection,
            depth: parent.depth + 1,
            weight: parent.weight * ks,
            origin: surface.point,
            direction: None,
            light: None,
            snell: None,
        };
        // The reflection of a total internal reflection belongs to refraction.
        let effect = if total_internal && !self.scene.effects.is_on(Effect::Reflection) {
            Effect::Refraction
        } else {
            Effect::Reflection
        };
        if let Some(reason) = self.cut(effect, &child) {
            return Branch::Skip(child, reason);
        }
        let mut direction = self.kernels.reflect(ray.direction, n);
        // A smooth triangle's normal can send the reflection below the actual surface; it
        // is then reflected about the geometric normal instead.
        let geometric = if ray.direction.dot(surface.outward_normal) > 0.0 {
            -surface.outward_normal
        } else {
            surface.outward_normal
        };
        if n != geometric && direction.dot(geometric) <= 0.0 {
            direction = self.kernels.reflect(ray.direction, geometric);
        }
        child.origin = self.kernels.spawn(&surface, direction);
        child.direction = Some(direction);
        Branch::Trace(Ray::new(child.origin, direction), child, media)
    }

    /// The refraction branch at a boundary of the transparent object whose material is
    /// `material`, for a ray inside the media `media`.
    ///
    /// ```text
    /// ηi = η(innermost medium the ray is in),   ηt = η(innermost medium after the boundary)
    /// ```
    /// Entering the object adds its medium to the stack; leaving it removes it. The medium
    /// the ray is in is the innermost one still open (Ray Tracing Gems ch. 11): a ray
    /// leaving B while still inside an overlapping C goes from C to C. A ray that leaves an
    /// object it never entered (the eye inside the glass) was in that object's medium.
    #[allow(clippy::too_many_arguments)]
    fn refraction_branch(
        &self,
        ray: &Ray,
        parent: &RayStart,
        surface: &SurfacePoint,
        n: Vec3,
        inside: bool,
        material: usize,
        media: MediumStack,
    ) -> Branch {
        let materials = &self.scene.materials;
        let mut child = RayStart {
            kind: RayKind::Refraction,
            depth: parent.depth + 1,
            weight: parent.weight * materials[material].kt,
            origin: surface.point,
            direction: None,
            light: None,
            snell: None,
        };
        if let Some(reason) = self.cut(Effect::Refraction, &child) {
            return Branch::Skip(child, reason);
        }
        let ior = |m: Option<usize>| m.map_or(1.0, |m| materials[m].ior);
        let (eta_i, eta_t, beyond) = if inside {
            let beyond = media.left(material);
            let eta_i = if media.contains(material) {
                ior(media.innermost())
            } else {
                materials[material].ior
            };
            (eta_i, ior(beyond.innermost()), beyond)
        } else {
            let beyond = media.entered(material);
            (ior(media.innermost()), ior(beyond.innermost()), beyond)
        };
        child.snell = Some(Snell::new(ray.direction, n, eta_i, eta_t));
        let Some(direction) = self.kernels.refract(ray.direction, n, eta_i, eta_t) else {
            return Branch::Skip(child, Outcome::TotalInternalReflection);
        };
        child.origin = self.kernels.spawn(&surface, direction);
        child.direction = Some(direction);
        Branch::Trace(Ray::new(child.origin, direction), child, beyond)
    }

    fn run<R: Recorder>(&mut self, branch: Branch, recorder: &mut R) -> Color {
        match branch {
            // A refraction branch is decided before the reflection subtree runs; that
            // subtree may have used up the budget in the meantime.
            Branch::Trace(_, start, _) if self.over_budget() => {
                recorder.not_traced(&start, Outcome::Budget);
                Color::ZERO
            }
            Branch::Trace(ray, start, media) => self.trace(&ray, &start, media, recorder),
            Branch::Skip(start, reason) => {
                hook!(recorder.not_traced(&start, reason));
                Color::ZERO
            }
        }
    }
}
