//! One ray's steps of `explain`: the steps the command line prints, from the same
//! catalogue, for the node the page selected.
//!
//! A ray's steps are those `whitted explain --ray N` prints ([`Explanation::ray`]): the
//! parent's step that spawned it, then its own. The tree is explained pruned to the ray's
//! ancestors, their children and its own children, so that a deep tree costs no more than
//! the rays around the one asked for. [`ray_paths`] gives every node its path from the
//! viewing ray as `explain` and the tree diff name it (`viewing > refraction`).

use std::collections::HashSet;

use crate::record::raytree::{PixelTree, RayNode};
use crate::teach::diff::ray_label;
use crate::teach::explain::{explain, explain_folded, Explanation};
use crate::tracer::Tracer;

/// Where a node stands: its path as `explain` names it, and its parent's.
#[derive(Clone, Debug, PartialEq)]
pub struct Place<'t> {
    /// The node.
    pub node: &'t RayNode,
    /// `explain`'s name for it (`viewing > reflection`; a shadow ray has its parent's
    /// path with `> shadow (light J)` added, as the tree diff names it).
    pub path: String,
    /// The parent's path, `None` for a viewing ray.
    pub parent: Option<String>,
    /// The ids of its ancestors, the viewing ray first.
    pub ancestors: Vec<u32>,
}

/// Every node of `tree` with its place, in pre-order (the order of the ids).
#[must_use]
pub fn ray_paths(tree: &PixelTree) -> Vec<Place<'_>> {
    fn visit<'t>(
        node: &'t RayNode,
        path: String,
        parent: Option<String>,
        ancestors: Vec<u32>,
        out: &mut Vec<Place<'t>>,
    ) {
        let mut below = ancestors.clone();
        below.push(node.id);
        out.push(Place {
            node,
            path: path.clone(),
            parent,
            ancestors,
        });
        for child in &node.children {
            let child_path = format!("{path} > {}", ray_label(child));
            visit(child, child_path, Some(path.clone()), below.clone(), out);
        }
    }
    let many = tree.samples.len() > 1;
    let mut out = Vec::new();
    for (i, sample) in tree.samples.iter().enumerate() {
        let path = if many {
            format!("viewing {}", i + 1)
        } else {
            "viewing".to_string()
        };
        visit(sample, path, None, Vec::new(), &mut out);
    }
    out
}

/// A copy of `tree` with only what the steps of node `id` need: its ancestors and their
/// children, and its own children, without their subtrees.
fn pruned(tree: &PixelTree, keep: &HashSet<u32>, id: u32) -> PixelTree {
    fn cut(node: &mut RayNode, keep: &HashSet<u32>, id: u32) {
        if node.id == id {
            for child in &mut node.children {
                child.children.clear();
            }
        } else if keep.contains(&node.id) {
            for child in &mut node.children {
                cut(child, keep, id);
            }
        } else {
            node.children.clear();
        }
    }
    let mut out = tree.clone();
    for sample in &mut out.samples {
        cut(sample, keep, id);
    }
    out
}

/// Scenes of at most this many objects have every test written out, as `whitted
/// explain` does; in larger ones the tests of the objects a ray misses are folded.
pub const FOLD_ABOVE: usize = 8;
/// The most tests of missed objects listed on demand ([`Misses::Listed`]).
pub const MAX_LISTED_MISSES: usize = 300;

/// How a ray's tests of the objects it misses are shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Misses {
    /// Counted in one step ("7380 other objects missed"), in scenes of more than
    /// [`FOLD_ABOVE`] objects; the tests of the objects it meets come first.
    Folded,
    /// Listed, up to [`MAX_LISTED_MISSES`].
    Listed,
}

/// The steps of node `id` of `tree` (a pixel of `tracer`'s scene), as `whitted explain
/// --ray ID` prints them (the missed tests as `misses` says), or `None` if the tree has no
/// such node.
#[must_use]
pub fn node_steps(
    tracer: &Tracer<'_>,
    tree: &PixelTree,
    id: u32,
    misses: Misses,
) -> Option<Explanation> {
    let places = ray_paths(tree);
    let place = places.iter().find(|p| p.node.id == id)?;
    let mut keep: HashSet<u32> = place.ancestors.iter().copied().collect();
    keep.insert(id);
    let pruned = pruned(tree, &keep, id);
    let mut explanation = match misses {
        _ if tracer.scene.objects.len() <= FOLD_ABOVE => explain(tracer, &pruned),
        Misses::Folded => explain_folded(tracer, &pruned, 0),
        Misses::Listed => explain_folded(tracer, &pruned, MAX_LISTED_MISSES),
    };
    // The ray count of the whole tree, not of the pruned one.
    explanation.rays = u32::try_from(places.len()).unwrap_or(u32::MAX);
    explanation.ray(tree, id).ok()
}

/// Every node of `tree` with its steps, folded, for the file `whitted trace --html`
/// writes: the first `most` rays (in the order of their ids).
#[must_use]
pub fn all_steps(tracer: &Tracer<'_>, tree: &PixelTree, most: usize) -> Vec<(u32, String)> {
    let whole = if tracer.scene.objects.len() <= FOLD_ABOVE {
        explain(tracer, tree)
    } else {
        explain_folded(tracer, tree, 0)
    };
    tree.nodes()
        .take(most)
        .filter_map(|n| {
            let one = whole.clone().ray(tree, n.id).ok()?;
            Some((n.id, crate::teach::explain::to_text(&one)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracer::render::trace_pixels;

    fn glass_pixel() -> (crate::scene::Scene, PixelTree) {
        let scene = crate::scene::load(std::path::Path::new("scenes/glass-cube.json")).unwrap();
        let tree = trace_pixels(&Tracer::new(&scene), &[(160, 60)]).remove(0);
        (scene, tree)
    }

    #[test]
    fn paths_follow_explains_names_in_id_order() {
        let (_, tree) = glass_pixel();
        let places = ray_paths(&tree);
        assert_eq!(places.len(), tree.nodes().count());
        for (i, place) in places.iter().enumerate() {
            assert_eq!(place.node.id as usize, i + 1);
        }
        assert_eq!(places[0].path, "viewing");
        assert_eq!(places[1].path, "viewing > shadow (light 0)");
        assert_eq!(places[3].path, "viewing > refraction");
        assert_eq!(places[3].parent.as_deref(), Some("viewing"));
        assert_eq!(places[5].ancestors, vec![1, 4]);
    }

    #[test]
    fn the_steps_of_a_node_are_those_of_explain_ray_on_the_whole_tree() {
        // Pruning the tree changes nothing in the steps of the ray asked for.
        let (scene, tree) = glass_pixel();
        let tracer = Tracer::new(&scene);
        for place in ray_paths(&tree) {
            let id = place.node.id;
            let steps = node_steps(&tracer, &tree, id, Misses::Folded).unwrap();
            let full = explain(&tracer, &tree).ray(&tree, id).unwrap();
            assert!(!steps.steps.is_empty(), "#{id} has steps");
            assert_eq!(
                crate::teach::explain::to_text(&steps),
                crate::teach::explain::to_text(&full),
                "#{id}"
            );
        }
        assert!(node_steps(&tracer, &tree, 99, Misses::Folded).is_none());
    }

    #[test]
    fn in_a_large_scene_the_missed_tests_are_counted_and_listed_on_demand() {
        let scene = crate::scene::load(std::path::Path::new("scenes/spd/balls3.nff")).unwrap();
        let tracer = Tracer::new(&scene);
        let tree = trace_pixels(&tracer, &[(256, 256)]).remove(0);
        let n = scene.objects.len();
        let folded =
            crate::teach::explain::to_text(&node_steps(&tracer, &tree, 1, Misses::Folded).unwrap());
        let hit = tree.samples[0]
            .hit
            .as_ref()
            .expect("the middle of balls3 hits a ball");
        assert!(folded.contains(&format!("\"{}\"", hit.object)), "{folded}");
        let missed = folded
            .lines()
            .find_map(|l| {
                l.split_once(" other objects missed")
                    .map(|(a, _)| a.trim().to_string())
            })
            .expect("a count of the missed objects");
        let count: usize = missed.rsplit(' ').next().unwrap().parse().unwrap();
        assert!(count > 0 && count < n, "{count} of {n}");
        let listed =
            crate::teach::explain::to_text(&node_steps(&tracer, &tree, 1, Misses::Listed).unwrap());
        assert!(listed.len() > folded.len() * 2);
        assert!(listed.contains(&format!(
            "{} other objects missed",
            count - MAX_LISTED_MISSES
        )));
    }
}
