//! The walk over one ray tree, in the order the tracer built it (slide 12): for each ray the
//! camera (a viewing ray), the intersections, the texture, the local intensity with its
//! shadow rays, the refraction and reflection rays, the children, then the sum. The
//! branches the tracer did not follow are explained by the termination criteria of slide 10.
//! Lesson `08-recursion-and-the-ray-tree.md` goes with it; each stage's steps are made in
//! the module named after the stage.

use crate::ground::ray::RayKind;
use crate::record::raytree::RayNode;
use crate::record::recorder::Outcome;
use crate::scene::effects::Effect;
use crate::scene::Scene;
use crate::search::{AccelChoice, Accelerator};
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::Sampling;

use super::format::{num, signed_term};
use super::formulas::Formula;
use super::step::{Calc, Step};
use super::Stage;

/// A child ray's name in a path such as `viewing > reflection`.
fn ray_label(kind: RayKind) -> &'static str {
    kind.name()
}

/// The ray a step explains: its number and depth in the tree and its path from the
/// viewing ray.
pub(super) struct At<'p> {
    pub(super) id: u32,
    pub(super) depth: u32,
    pub(super) path: &'p str,
}

impl<'p> At<'p> {
    pub(super) fn of(node: &RayNode, path: &'p str) -> Self {
        Self {
            id: node.id,
            depth: node.depth,
            path,
        }
    }
}

/// What the walk has seen so far: the scene, its kernels and the steps made.
pub(super) struct Walker<'a> {
    pub(super) scene: &'a Scene,
    pub(super) kernels: KernelChoice,
    pub(super) accel: &'a Accelerator,
    pub(super) accel_choice: AccelChoice,
    /// Whether to explain the accelerator's searches too.
    pub(super) search: bool,
    pub(super) sampling: Sampling,
    /// How many tests of objects a ray missed to write out (`None`: all); the others are
    /// counted in one step.
    pub(super) listed_misses: Option<usize>,
    pub(super) steps: Vec<Step>,
}

impl Walker<'_> {
    /// Adds one step for the ray `at`; the caller fills in its verdict, note, departure and
    /// the ray it is about.
    pub(super) fn push(
        &mut self,
        at: &At<'_>,
        stage: Stage,
        formula: Option<&'static Formula>,
        title: String,
        calcs: Vec<Calc>,
    ) -> &mut Step {
        self.steps.push(Step {
            stage,
            id: Some(at.id),
            depth: at.depth,
            ray: at.path.to_string(),
            about: None,
            formula: formula.map(|f| f.id),
            title,
            calcs,
            verdict: None,
            note: None,
            departure: None,
        });
        self.steps.last_mut().expect("just pushed")
    }

    /// Why `child`, weighted by `coefficient` = `k`, was not traced (the termination
    /// criteria of slide 10), or how it ended.
    pub(super) fn cut_reason(
        &self,
        child: &RayNode,
        coefficient: &str,
        k: f64,
        parent_weight: f64,
    ) -> String {
        match child.outcome {
            Outcome::EffectOff => "not traced: the effect is off".to_string(),
            Outcome::MaxDepth => format!(
                "not traced: its depth {} > max_depth = {}",
                child.depth, self.scene.max_depth
            ),
            Outcome::BelowMinWeight => format!(
                "not traced: weight · {coefficient} = {} · {} = {} < MinWeight = {}",
                signed_term(parent_weight),
                num(k),
                signed_term(child.weight),
                num(self.scene.min_weight)
            ),
            Outcome::TotalInternalReflection => "not traced: total internal reflection".to_string(),
            Outcome::Budget => format!(
                "not traced: the pixel has traced its budget of max_rays_per_pixel = {} rays \
                 (raise it with --max-rays-per-pixel)",
                self.scene.max_rays
            ),
            other => format!("ended: {}", other.name()),
        }
    }

    /// Where the cut of `child` departs from slide 12, if it does: the slide tests the weight
    /// on entry, before anything else, and this tracer tests the depth first (slide 10's
    /// criterion 4 before criterion 3), so a branch too deep and too light at once is
    /// reported as cut by `max_depth`. No colour depends on it: either way the branch is
    /// not traced and brings back black.
    pub(super) fn cut_departure(&self, child: &RayNode) -> Option<String> {
        (child.outcome == Outcome::MaxDepth && child.weight < self.scene.min_weight).then(|| {
            format!(
                "slide 12 tests the weight first, on entry, and this ray's weight {} < MinWeight = {} \
                 would stop it there; this project tests the depth first (slide 10's criterion 4 \
                 before 3), so the tree says max_depth: either way it is not traced and brings back black",
                signed_term(child.weight),
                num(self.scene.min_weight)
            )
        })
    }

    /// Explains the ray `node`, then, depth first, the rays it spawned.
    pub(super) fn node(&mut self, node: &RayNode, path: &str) {
        let at = At::of(node, path);
        if node.kind == RayKind::Viewing {
            self.camera(node, &at);
        }
        self.intersections(node, &at);
        self.search(node, &at);
        let Some(hit) = &node.hit else {
            self.missed(node, &at);
            return;
        };
        let material = self.scene.material_of(hit.object_index).clone();
        self.texture(node, &at, &material);
        self.local(node, &at, &material);

        let refraction = node.children.iter().find(|c| c.kind == RayKind::Refraction);
        let reflection = node.children.iter().find(|c| c.kind == RayKind::Reflection);
        let tir = refraction.is_some_and(|c| c.outcome == Outcome::TotalInternalReflection);
        let own = if self.scene.effects.is_on(Effect::Reflection) {
            material.ks
        } else {
            0.0
        };
        let ks = if tir { own + material.kt } else { material.ks };
        let kt = if tir { 0.0 } else { material.kt };

        // Refraction first: its outcome decides the reflection's weight.
        self.refraction(node, refraction, &at, &material);
        self.reflection(node, hit, [reflection, refraction], &at, ks, tir);

        // Recurse in the tracer's order: reflection, then refraction.
        for child in [reflection, refraction].into_iter().flatten() {
            if !child.outcome.is_not_traced() {
                let child_path = format!("{path} > {}", ray_label(child.kind));
                self.node(child, &child_path);
            }
        }

        let split = tir.then_some((own, material.kt));
        self.sum(node, &at, reflection, refraction, ks, kt, split);
    }
}
