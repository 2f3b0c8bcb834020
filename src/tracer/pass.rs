//! One pixel being traced: the recursion of slide 12, each of its steps a call of the
//! stages ([`Stages`]), each search for a hit a call of the accelerator, everything it does
//! told to the recorder.

use crate::geometry::{ShapeHit, SurfacePoint};
use crate::ground::math::{is_finite3, Color, Vec3};
use crate::ground::ray::{Ray, RayKind};
use crate::record::recorder::{HitRecord, Outcome, RayStart, Recorder};
use crate::scene::effects::Effect;
use crate::scene::light::to_light;
use crate::scene::Scene;
use crate::search::closest::Shadow;
use crate::search::{Accel, Blocker, NoTally, Traversal};
use crate::stages::refraction::{MediumStack, Snell};
use crate::stages::shading::LightAtPoint;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// A secondary branch: either a ray to trace or a reason it is not traced.
enum Branch {
    Trace(Ray, RayStart, MediumStack),
    Skip(RayStart, Outcome),
}

/// One pixel being traced: the scene, the stages and the accelerator, and the rays spent.
pub(super) struct Pass<'p, K, A> {
    pub(super) scene: &'p Scene,
    pub(super) kernels: &'p K,
    pub(super) accel: &'p A,
    /// Rays traced so far for this pixel, all kinds.
    pub(super) rays: u64,
    /// For each light, the last opaque object that blocked a shadow ray to it
    /// ([`NO_BLOCKER`] for none yet), kept from pixel to pixel by [`super::Tracer::trace_rows`];
    /// empty when nothing is kept.
    pub(super) last_blockers: &'p mut [u32],
}

/// No blocker kept for a light.
pub(super) const NO_BLOCKER: u32 = u32::MAX;

/// What shading and the secondary rays need to know of a hit.
struct Hit {
    /// The material's index.
    material: usize,
    /// The point, its rounding-error bound and the geometric normal.
    surface: SurfacePoint,
    /// The unit normal that shading uses, facing the incoming ray.
    n: Vec3,
    /// True when the ray met the surface from behind: it was inside the object.
    inside: bool,
    /// True on an open cylinder or cone: a sheet, entered and left at the same point.
    sheet: bool,
    /// The surface colour (the texel when textured).
    color: Color,
}

impl<K: Stages, A: Accel> Pass<'_, K, A> {
    /// The colour of the viewing ray through image position `(sx, sy)` (pixel units).
    pub(super) fn trace_viewing<R: Recorder>(
        &mut self,
        sx: f64,
        sy: f64,
        recorder: &mut R,
    ) -> Color {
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

    /// What the shadow ray to light `light` lets through, as [`Pass::closest_hit`] reports
    /// its work.
    #[inline(always)]
    fn transmittance<R: Recorder>(
        &mut self,
        ray: &Ray,
        t_max: f64,
        light: usize,
        recorder: &mut R,
    ) -> Transmission {
        if !R::COUNTS && !R::NAMES_BLOCKER {
            return self.any_blocker(ray, t_max, light);
        }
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

    /// What the shadow ray to light `light` lets through, for a recorder that neither
    /// counts the work nor looks at the blocker: the last opaque object that blocked a
    /// shadow ray to this light is tested first, and when it is in the way again the light
    /// is blocked without a search. The answer is the search's: any opaque object in the
    /// way lets nothing through, whichever one the search would have named.
    #[inline(always)]
    fn any_blocker(&mut self, ray: &Ray, t_max: f64, light: usize) -> Transmission {
        let (scene, kernels) = (self.scene, self.kernels);
        let last = self.last_blockers.get(light).copied().unwrap_or(NO_BLOCKER);
        if last != NO_BLOCKER {
            let mut again = Shadow::new(Blocker::Any);
            again.test(scene, kernels, ray, t_max, last);
            if again.below() == 0 {
                return Transmission {
                    transmittance: 0.0,
                    blocker: Some(last as usize),
                    tests: 1,
                };
            }
        }
        let passed =
            self.accel
                .transmittance(scene, kernels, ray, t_max, Blocker::Any, &mut NoTally);
        if let (Some(blocker), Some(kept)) = (passed.blocker, self.last_blockers.get_mut(light)) {
            *kept = blocker as u32;
        }
        passed
    }

    /// True once the pixel has traced as many rays as its budget allows.
    #[inline]
    fn over_budget(&self) -> bool {
        self.rays >= self.scene.max_rays
    }

    /// The colour a ray brings back (the lecture's `RayTracing`), with the ray already
    /// spawned: the closest hit, the local intensity there, then the reflection and
    /// refraction rays.
    ///
    /// ```text
    /// no hit: color = background
    /// color = Il + Ks·Is + Kt·It
    /// ```
    fn trace<R: Recorder>(
        &mut self,
        ray: &Ray,
        start: &RayStart,
        media: MediumStack,
        recorder: &mut R,
    ) -> Color {
        self.rays += 1;
        hook!(recorder.enter(start));
        let Some((object, shape_hit)) = self.closest_hit(ray, recorder) else {
            hook!(recorder.leave(Outcome::Missed, self.scene.background));
            return self.scene.background;
        };
        let hit = self.hit(ray, object, &shape_hit, recorder);
        let local = self.local_intensity(ray, &hit, start, recorder);
        let result = self.secondary_rays(ray, start, &hit, local, media, recorder);
        debug_assert!(is_finite3(result), "colour must be finite");
        hook!(recorder.leave(Outcome::Hit, result));
        result
    }

    /// The hit of `ray` on `object`: its surface point, the normal turned to face the ray,
    /// and the surface colour there (the texel, slide 21), reported to the recorder.
    ///
    /// ```text
    /// n = −n if d · n > 0                  (the normal faces the incoming ray)
    /// ```
    fn hit<R: Recorder>(
        &self,
        ray: &Ray,
        object: usize,
        shape_hit: &ShapeHit,
        recorder: &mut R,
    ) -> Hit {
        let (scene, kernels) = (self.scene, self.kernels);
        let shape = &scene.objects[object].shape;
        let material = scene.objects[object].material;
        let surface = kernels.surface_point(shape, ray, shape_hit);
        debug_assert!(is_finite3(surface.point) && is_finite3(surface.outward_normal));

        // A ray from behind the surface is inside. The geometric normal decides; a smooth
        // triangle shades with its interpolated normal, unless that one turns away from
        // the ray.
        let inside = ray.direction.dot(surface.outward_normal) > 0.0;
        let shading = kernels.shading_normal(shape, shape_hit, &surface);
        let n = match if inside { -shading } else { shading } {
            n if n.dot(ray.direction) < 0.0 => n,
            _ if inside => -surface.outward_normal,
            _ => surface.outward_normal,
        };

        // Texture: replaces the surface colour before shading (slide 21).
        let (color, uv) = match &scene.materials[material].texture {
            Some(texture) if scene.effects.is_on(Effect::Textures) => {
                let uv = shape.uv(shape_hit, &surface);
                (texture.color_at(uv), Some(uv))
            }
            _ => (scene.materials[material].color, None),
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
        Hit {
            material,
            surface,
            n,
            inside,
            sheet: shape.is_sheet(),
            color,
        }
    }

    /// The local intensity `Il` at a hit: the ambient term, then each light whose shadow
    /// ray reaches the point.
    ///
    /// ```text
    /// Il = Ia · Kd · Cd  +  Σj Sj · Ij · (Kd · Cd · (n · L) + Ksp · (Rl · V)^α)
    /// Il = ambient + Σj light terms
    /// ```
    fn local_intensity<R: Recorder>(
        &mut self,
        ray: &Ray,
        hit: &Hit,
        start: &RayStart,
        recorder: &mut R,
    ) -> Color {
        let (scene, kernels) = (self.scene, self.kernels);
        let material = &scene.materials[hit.material];
        let v = -ray.direction;
        let ambient = kernels.ambient(scene.ambient, material.kd, hit.color);
        let mut local = ambient;
        if material.kd > 0.0 || material.specular > 0.0 {
            for (index, light) in scene.lights.iter().enumerate() {
                let Some((l, _)) = to_light(hit.surface.point, light) else {
                    continue;
                };
                // No shadow ray when n · L ≤ 0: the light is behind the surface (slide 24).
                if !kernels.shoots_shadow_ray(hit.n, l) {
                    continue;
                }
                let reaching = self.shadow_branch(&hit.surface, index, l, start, recorder);
                let share = if reaching == Color::ZERO {
                    Color::ZERO
                } else {
                    kernels.light_intensity(&LightAtPoint {
                        n: hit.n,
                        l,
                        v,
                        kd: material.kd,
                        color: hit.color,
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
        local
    }

    /// The reflection and refraction rays of a hit, traced, and the recursion's sum.
    ///
    /// ```text
    /// weight' = weight · Ws,  weight · Wt          (Ws = Ks, Wt = Kt; the recursion's unit)
    /// color = Il + Ks·Is + Kt·It
    /// ```
    /// Refraction is decided first: on total internal reflection its share `Kt` goes to
    /// the reflection ray instead (the light that cannot leave is reflected), whose weight
    /// is then `weight · (Ks + Kt)`, and `It` is not traced.
    fn secondary_rays<R: Recorder>(
        &mut self,
        ray: &Ray,
        start: &RayStart,
        hit: &Hit,
        local: Color,
        media: MediumStack,
        recorder: &mut R,
    ) -> Color {
        let (scene, kernels) = (self.scene, self.kernels);
        let material = &scene.materials[hit.material];
        let (mut ws, wt) = if material.ks > 0.0 || material.kt > 0.0 {
            kernels.weights(start.weight, material.ks, material.kt)
        } else {
            (0.0, 0.0)
        };
        let refraction =
            (material.kt > 0.0).then(|| self.refraction_branch(ray, start, hit, wt, media));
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
            let ks = own + material.kt;
            ws = kernels.weights(start.weight, ks, 0.0).0;
            (ks, 0.0)
        } else {
            (material.ks, material.kt)
        };
        let is = if ks > 0.0 {
            let reflection =
                self.reflection_branch(ray, start, &hit.surface, hit.n, ws, total_internal, media);
            self.run(reflection, recorder)
        } else {
            Color::ZERO
        };
        let it = match refraction {
            Some(branch) => self.run(branch, recorder),
            None => Color::ZERO,
        };
        kernels.combine(local, ks, is, kt, it)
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
        let origin = self.kernels.spawn(surface, l);
        let Some((ray, t_max)) = self.kernels.shadow_ray(origin, light) else {
            return light.color;
        };
        self.rays += 1;
        hook!(recorder.enter(&not_traced(ray.origin, ray.direction)));
        let passed = self.transmittance(&ray, t_max, index, recorder);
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
    /// depth' > max_depth: not traced
    /// weight' < MinWeight: not traced
    /// ```
    /// Slide 12 tests the weight first; here the depth is. A branch both too deep and too
    /// light is cut either way and brings back black, so no colour depends on the order,
    /// only the recorded reason (`max_depth`), and `whitted explain` prints the departure
    /// at each such branch. Keeping the order keeps every recorded tree, cuts view and cost
    /// table as they were.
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

    /// The reflection branch of weight `weight` at a hit whose shading normal, facing the
    /// ray, is `n`.
    #[allow(clippy::too_many_arguments)]
    fn reflection_branch(
        &self,
        ray: &Ray,
        parent: &RayStart,
        surface: &SurfacePoint,
        n: Vec3,
        weight: f64,
        total_internal: bool,
        media: MediumStack,
    ) -> Branch {
        let mut child = RayStart {
            kind: RayKind::Reflection,
            depth: parent.depth + 1,
            weight,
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
        child.origin = self.kernels.spawn(surface, direction);
        child.direction = Some(direction);
        Branch::Trace(Ray::new(child.origin, direction), child, media)
    }

    /// The refraction branch of weight `weight` at a hit on a transparent object, for a
    /// ray inside the media `media`.
    ///
    /// ```text
    /// ηi = η(innermost medium the ray is in),   ηt = η(innermost medium after the boundary)
    /// ```
    /// Entering the object adds its medium to the stack; leaving it removes it. The medium
    /// the ray is in is the innermost one still open (Ray Tracing Gems ch. 11): a ray
    /// leaving B while still inside an overlapping C goes from C to C. A ray that leaves an
    /// object it never entered (the eye inside the glass) was in that object's medium. An
    /// open cylinder or cone is a sheet, not a solid: the ray crosses it in the medium it is
    /// in (`ηi = ηt`, no bending, no total internal reflection), from either side. The
    /// refraction unit is given the normal on the outside of the surface, and turns it to
    /// face the ray itself (slides 25-26).
    fn refraction_branch(
        &self,
        ray: &Ray,
        parent: &RayStart,
        hit: &Hit,
        weight: f64,
        media: MediumStack,
    ) -> Branch {
        let materials = &self.scene.materials;
        let material = hit.material;
        let mut child = RayStart {
            kind: RayKind::Refraction,
            depth: parent.depth + 1,
            weight,
            origin: hit.surface.point,
            direction: None,
            light: None,
            snell: None,
        };
        if let Some(reason) = self.cut(Effect::Refraction, &child) {
            return Branch::Skip(child, reason);
        }
        let ior = |m: Option<usize>| m.map_or(1.0, |m| materials[m].ior);
        let (eta_i, eta_t, beyond) = if hit.sheet {
            // An open tube or cone has no inside: the ray enters and leaves it at once.
            let eta = ior(media.innermost());
            (eta, eta, media)
        } else if hit.inside {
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
        child.snell = Some(Snell::new(ray.direction, hit.n, eta_i, eta_t));
        let outside = if hit.inside { -hit.n } else { hit.n };
        let Some(direction) = self.kernels.refract(ray.direction, outside, eta_i, eta_t) else {
            return Branch::Skip(child, Outcome::TotalInternalReflection);
        };
        child.origin = self.kernels.spawn(&hit.surface, direction);
        child.direction = Some(direction);
        Branch::Trace(Ray::new(child.origin, direction), child, beyond)
    }

    /// Traces a branch, or records why it is not traced (it brings back black).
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
