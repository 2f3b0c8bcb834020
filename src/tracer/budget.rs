//! The ray budget: how many rays the termination settings of slide 10 can let one pixel
//! trace, estimated before the render, and how large a pixel's ray tree really is.
//!
//! `max_depth` and `min_weight` bound a ray tree, but within their legal ranges the bound
//! can be astronomical: with `min_weight = 0` every hit on glass spawns two rays, and 64
//! levels of that are 2⁶⁴. The tracer therefore also stops a pixel after
//! `max_rays_per_pixel` rays ([`crate::record::recorder::Outcome::Budget`]); this module says up
//! front when a scene's settings allow more than that ([`worst_case`]), and counts a
//! pixel's tree before it is recorded ([`tree_nodes`]), so that a command can refuse to
//! write a tree over its size limit before building it.

use std::collections::HashMap;

use crate::ground::math::Color;
use crate::record::recorder::{MergeRecorder, Outcome, RayStart, Recorder};
use crate::record::stats::Stats;
use crate::scene::effects::Effect;
use crate::scene::Scene;
use crate::stages::sampling::Sampling;
use crate::tracer::Tracer;

/// The default limit on the nodes of a ray tree that `trace`, `explain` or `render
/// --trace` record and write (`--max-tree-nodes`): at most 50 MB of JSON
/// ([`TREE_JSON_BYTES_PER_NODE`]), far more than any shipped scene's largest tree (a few
/// hundred nodes, a few thousand at 16×16 samples).
pub const DEFAULT_MAX_TREE_NODES: u64 = 20_000;

/// The most bytes one node takes in a tree's pretty JSON (`trace --json`, `render
/// --tree-json`), at any depth, since the JSON's indentation stops growing 16 levels deep
/// (`tests/tree_outputs.rs` checks it at depths 4 and 64); the memory a recorded tree
/// takes while it is written is of the same order.
pub const TREE_JSON_BYTES_PER_NODE: u64 = 2_500;

/// The most a tree can hold: rays traced, and nodes (rays traced plus branches cut).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorstCase {
    /// Rays traced, of every kind.
    pub rays: f64,
    /// Nodes of the ray tree: the rays traced and the branches not traced.
    pub nodes: f64,
}

/// What bounds the tree of one viewing ray: the largest coefficients of the materials the
/// objects use (for the effects that are on) and the number of lights.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Growth {
    /// Shadow rays per hit: the number of lights (0 with shadows off).
    pub shadow_rays: f64,
    /// Shadow nodes per hit, traced or not: the number of lights.
    pub lights: f64,
    /// Whether a reflection branch can be cut for its effect being off (a node, no ray).
    pub reflection_off: bool,
    /// Whether a refraction branch can be cut for its effect being off.
    pub refraction_off: bool,
    /// The largest `Ks` (0 with reflection off).
    pub ks: f64,
    /// The largest `Kt` (0 with refraction off).
    pub kt: f64,
    /// The largest `Ks + Kt`: the weight of the reflection ray on total internal reflection.
    pub ks_kt: f64,
}

impl Growth {
    /// The scene's growth factors.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let reflection = scene.effects.is_on(Effect::Reflection);
        let refraction = scene.effects.is_on(Effect::Refraction);
        let lights = scene.lights.len() as f64;
        let mut growth = Self {
            shadow_rays: if scene.effects.is_on(Effect::Shadows) {
                lights
            } else {
                0.0
            },
            lights,
            reflection_off: false,
            refraction_off: false,
            ks: 0.0,
            kt: 0.0,
            ks_kt: 0.0,
        };
        for object in &scene.objects {
            let m = &scene.materials[object.material];
            growth.reflection_off |= !reflection && m.ks > 0.0;
            growth.refraction_off |= !refraction && m.kt > 0.0;
            let ks = if reflection { m.ks } else { 0.0 };
            let kt = if refraction { m.kt } else { 0.0 };
            growth.ks = growth.ks.max(ks);
            growth.kt = growth.kt.max(kt);
            if kt > 0.0 {
                growth.ks_kt = growth.ks_kt.max(ks + kt);
            }
        }
        growth
    }
}

/// The largest tree one viewing ray can grow in `scene`: every ray hits, every hit sends a
/// shadow ray to each light, a reflection ray of weight `w·Ks` and a refraction ray of
/// weight `w·Kt` (or, on total internal reflection, one reflection ray of weight
/// `w·(Ks + Kt)`), with the scene's largest coefficients, until a branch is cut by
/// `max_depth` or `min_weight` (a cut branch is a node but not a ray).
///
/// ```text
/// N(w, depth) = 1 + lights + max(C(w·Ks) + C(w·Kt),  C(w·(Ks + Kt)) + 1)
/// C(w') = N(w', depth + 1)  if depth + 1 ≤ max_depth and w' ≥ min_weight,  else 1 (cut)
/// ```
/// Counted once as rays and once as nodes (an effect that is off cuts its branches: nodes,
/// not rays); an upper bound, not an estimate of the average.
/// The weights along a path are `Ks^a · Kt^b · (Ks + Kt)^c`, so the recursion is evaluated
/// once per `(depth, a, b, c)`: at most about 45 000 states for `max_depth = 64`.
#[must_use]
pub fn worst_case(scene: &Scene) -> WorstCase {
    let growth = Growth::of(scene);
    let mut memo = HashMap::new();
    let (rays, nodes) = tree(scene, &growth, 1, (0, 0, 0), &mut memo);
    WorstCase { rays, nodes }
}

/// `(rays, nodes)` of the worst tree of a traced ray at `depth` whose weight is
/// `Ks^a · Kt^b · (Ks + Kt)^c`.
fn tree(
    scene: &Scene,
    g: &Growth,
    depth: u32,
    (a, b, c): (i32, i32, i32),
    memo: &mut HashMap<(u32, i32, i32, i32), (f64, f64)>,
) -> (f64, f64) {
    if let Some(&known) = memo.get(&(depth, a, b, c)) {
        return known;
    }
    let weight = g.ks.powi(a) * g.kt.powi(b) * g.ks_kt.powi(c);
    let mut child = |k: f64, off: bool, step: (i32, i32, i32)| -> (f64, f64) {
        if k <= 0.0 {
            return (0.0, if off { 1.0 } else { 0.0 });
        }
        if depth + 1 > scene.max_depth || weight * k < scene.min_weight {
            return (0.0, 1.0);
        }
        tree(
            scene,
            g,
            depth + 1,
            (a + step.0, b + step.1, c + step.2),
            memo,
        )
    };
    let reflection = child(g.ks, g.reflection_off, (1, 0, 0));
    let refraction = child(g.kt, g.refraction_off, (0, 1, 0));
    let total_internal = child(g.ks_kt, false, (0, 0, 1));
    let both = (reflection.0 + refraction.0, reflection.1 + refraction.1);
    let tir = if g.ks_kt > 0.0 {
        (total_internal.0, total_internal.1 + 1.0)
    } else {
        (0.0, 0.0)
    };
    let result = (
        1.0 + g.shadow_rays + both.0.max(tir.0),
        1.0 + g.lights + both.1.max(tir.1),
    );
    memo.insert((depth, a, b, c), result);
    result
}

/// The worst case of one pixel: [`worst_case`] for each of its viewing rays (at most
/// [`Sampling::max_rays_per_pixel`]), and never more than the budget lets it trace (the
/// budget's rays, each with at most `lights + 2` branches cut below it).
#[must_use]
pub fn worst_case_per_pixel(scene: &Scene, sampling: Sampling) -> WorstCase {
    let viewing = sampling.max_rays_per_pixel() as f64;
    let one = worst_case(scene);
    let budget = scene.max_rays as f64 + viewing;
    let lights = scene.lights.len() as f64;
    WorstCase {
        rays: (viewing * one.rays).min(budget),
        nodes: (viewing * one.nodes).min(budget * (lights + 3.0)),
    }
}

/// The up-front warning when the scene's termination settings allow a pixel more rays
/// than its budget, with the estimate and the settings that change it; `None` otherwise.
#[must_use]
pub fn budget_warning(scene: &Scene, sampling: Sampling) -> Option<String> {
    let one = worst_case(scene);
    let viewing = sampling.max_rays_per_pixel() as f64;
    if viewing * one.rays <= scene.max_rays as f64 {
        return None;
    }
    let g = Growth::of(scene);
    let per_pixel = if viewing > 1.0 {
        format!(
            ", {} per pixel of {viewing} viewing rays",
            count(viewing * one.rays)
        )
    } else {
        String::new()
    };
    Some(format!(
        "max_depth {} and min_weight {} allow up to {} rays per viewing ray{per_pixel} \
         ({} light(s), largest ks {}, kt {}, ks + kt {}), more than max_rays_per_pixel = {}: \
         a pixel that needs more keeps what it traced and cuts the rest (outcome `budget`); \
         lower max_depth (--max-depth), raise min_weight (--min-weight), or raise the budget \
         (--max-rays-per-pixel, or max_rays_per_pixel in the scene)",
        scene.max_depth,
        crate::ground::error::number(scene.min_weight),
        count(one.rays),
        g.lights,
        crate::ground::error::number(g.ks),
        crate::ground::error::number(g.kt),
        crate::ground::error::number(g.ks_kt),
        scene.max_rays
    ))
}

/// A count as printed in a message: whole up to a million, then `1.6e7`.
fn count(n: f64) -> String {
    if n < 1e6 {
        format!("{n:.0}")
    } else {
        format!("{n:.1e}")
    }
}

/// The warning after a render when `pixels` of `total` pixels used up their ray budget.
#[must_use]
pub fn over_budget_warning(scene: &Scene, pixels: u64, total: u64) -> Option<String> {
    (pixels > 0).then(|| {
        format!(
            "{pixels} of {total} pixels used up their budget of {} rays and left branches \
             untraced (outcome `budget`): their colours lack those branches' light; raise \
             --max-rays-per-pixel (or max_rays_per_pixel in the scene), or lower max_depth \
             / raise min_weight",
            scene.max_rays
        )
    })
}

/// A recorder that counts only the pixels that used up their ray budget: what a plain
/// render needs to warn about them, at the cost of one test per branch not traced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OverBudget {
    /// Pixels that lost a branch to the budget.
    pub pixels: u64,
    current: bool,
}

impl Recorder for OverBudget {
    /// A plain render reports no work done, so the searches count nothing for it.
    const COUNTS: bool = false;
    /// No blocker is named either: a shadow ray's search may stop at the first opaque
    /// object it meets ([`crate::search::Blocker::Any`]), which lets the same light through.
    const NAMES_BLOCKER: bool = false;

    #[inline]
    fn not_traced(&mut self, _ray: &RayStart, reason: Outcome) {
        self.current |= reason == Outcome::Budget;
    }

    #[inline]
    fn end_pixel(&mut self, _x: u32, _y: u32, _color: Color, _sampling: &Sampling) {
        self.pixels += u64::from(self.current);
        self.current = false;
    }
}

impl MergeRecorder for OverBudget {
    fn merge(&mut self, other: Self) {
        self.pixels += other.pixels;
    }
}

/// The nodes of pixel `(x, y)`'s ray tree (its rays and its branches not traced), counted
/// without recording the tree.
#[must_use]
pub fn tree_nodes(tracer: &Tracer<'_>, x: u32, y: u32) -> u64 {
    let mut stats = Stats::default();
    tracer.trace_pixel(x, y, &mut stats);
    let t = &stats.terminated;
    stats.rays.total()
        + t.below_min_weight
        + t.max_depth
        + t.total_internal_reflection
        + t.effect_off
        + t.budget
}

/// Checks, before any tree is recorded, that the tree of each pixel has at most `limit`
/// nodes. A pixel is traced once to count its tree only when the scene's worst case is
/// over the limit.
///
/// # Errors
/// [`crate::ground::error::Error::Usage`] naming the first pixel over the limit, its size and the flag that
/// raises the limit.
pub fn check_tree_sizes(
    tracer: &Tracer<'_>,
    pixels: impl IntoIterator<Item = (u32, u32)>,
    limit: u64,
) -> crate::ground::error::Result<()> {
    if worst_case_per_pixel(tracer.scene, tracer.sampling).nodes <= limit as f64 {
        return Ok(());
    }
    for (x, y) in pixels {
        let nodes = tree_nodes(tracer, x, y);
        if nodes > limit {
            return Err(crate::ground::error::Error::Usage(format!(
                "the ray tree of pixel {x},{y} has {nodes} nodes, more than the limit of \
                 {limit} for a tree that is recorded and written; raise it with \
                 --max-tree-nodes {nodes} (its JSON is at most {} MB), or make the tree \
                 smaller (--max-depth, --min-weight, --max-rays-per-pixel)",
                (nodes * TREE_JSON_BYTES_PER_NODE).div_ceil(1_000_000)
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn scene(materials: &str, lights: usize, depth: u32, min_weight: f64) -> Scene {
        let lights: Vec<String> = (0..lights)
            .map(|i| format!(r#"{{"position": [{i}, 5, -5]}}"#))
            .collect();
        let json = format!(
            r#"{{"camera": {{"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 1, "height": 1}},
                "max_depth": {depth}, "min_weight": {min_weight}, "lights": [{}],
                "materials": {{"m": {materials}}},
                "objects": [{{"sphere": {{"center": [0, 0, 0], "radius": 1}}, "material": "m"}}]}}"#,
            lights.join(", ")
        );
        crate::scene::parse(&json, Path::new("s.json")).unwrap()
    }

    #[test]
    #[allow(clippy::assertions_on_constants)]
    fn the_plain_render_asks_its_searches_for_no_counts_and_no_blocker_name() {
        // What `render` runs under: anything it asks for beyond the budget flag is work
        // the plain render pays for and never reports.
        assert!(!<OverBudget as Recorder>::COUNTS);
        assert!(!<OverBudget as Recorder>::NAMES_BLOCKER);
    }

    #[test]
    fn a_mirror_chain_is_one_ray_per_level_plus_its_shadow_rays() {
        // Ks = 0.5, no Kt: one reflection per level, two shadow rays per hit; depth 4 is
        // 4 traced rays of 3 each, and the fifth level's reflection is cut (a node).
        let s = scene(r#"{"kd": 0.5, "ks": 0.5}"#, 2, 4, 0.0);
        let w = worst_case(&s);
        assert_eq!(w.rays, 12.0);
        assert_eq!(w.nodes, 13.0);
        // min_weight 0.2 cuts the third reflection (weight 0.125): 2 levels, 1 cut.
        let s = scene(r#"{"kd": 0.5, "ks": 0.5}"#, 2, 4, 0.2);
        assert_eq!(worst_case(&s).rays, 9.0);
    }

    #[test]
    fn glass_doubles_per_level() {
        // Ks = Kt = 1, no light: a full binary tree 3 levels deep, 7 rays, 8 cut leaves.
        let s = scene(r#"{"ks": 1, "kt": 1, "ior": 1.5}"#, 0, 3, 0.0);
        let w = worst_case(&s);
        assert_eq!((w.rays, w.nodes), (7.0, 15.0));
        // 64 levels: 2⁶⁴ − 1 rays, far over the budget, without tracing a ray.
        let deep = scene(r#"{"ks": 1, "kt": 1, "ior": 1.5}"#, 0, 64, 0.0);
        assert_eq!(worst_case(&deep).rays, 2f64.powi(64) - 1.0);
        assert!(budget_warning(&deep, Sampling::Grid(1)).is_some());
        assert!(budget_warning(&s, Sampling::Grid(1)).is_none());
        let per_pixel = worst_case_per_pixel(&deep, Sampling::Grid(2));
        assert_eq!(
            per_pixel.rays,
            deep.max_rays as f64 + 4.0,
            "capped by the budget"
        );
    }

    #[test]
    fn total_internal_reflection_can_be_the_worst_case() {
        // Ks = Kt = 0.5 at min_weight 0.6: both branches of a split are cut at once, but
        // total internal reflection sends one ray of weight Ks + Kt = 1 down all 5 levels,
        // each level with the refraction's TIR leaf beside it and two cut leaves at the end.
        let s = scene(r#"{"ks": 0.5, "kt": 0.5, "ior": 1.5}"#, 0, 5, 0.6);
        let w = worst_case(&s);
        assert_eq!((w.rays, w.nodes), (5.0, 11.0));
    }

    #[test]
    fn effects_that_are_off_spawn_nothing() {
        let mut s = scene(r#"{"kd": 1, "ks": 1, "kt": 1, "ior": 1.5}"#, 2, 3, 0.0);
        s.effects = s
            .effects
            .clone()
            .narrowed(crate::scene::effects::Effects::NONE);
        // The viewing ray alone; its two shadow rays and two branches are cut leaves.
        assert_eq!(
            worst_case(&s),
            WorstCase {
                rays: 1.0,
                nodes: 5.0
            }
        );
    }
}
