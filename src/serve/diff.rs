//! The compare view's diff: two trees of one pixel under two settings, compared by
//! [`crate::teach::diff::diff_trees`], the comparison `whitted diff` and the coursework grader use.
//!
//! Rays are matched by their place in the tree (children by kind, shadow rays by light),
//! not by their number: cutting one branch renumbers every ray after it, while a ray's
//! place names the same ray in both trees. The differences come in the order the tracer
//! computes the quantities, so the first one is the likeliest cause of the others.

use serde::Serialize;

use crate::ground::math::Color;
use crate::record::raytree::PixelTree;
use crate::teach::diff::{diff_trees, Difference, Quantity, Tolerances, Value};

/// The most differences one answer lists (the count says how many there are in all).
pub const MAX_LISTED: usize = 500;

/// One quantity that differs, as the page shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Shown {
    /// The ray: `#4 viewing > refraction` (with B's number when it differs).
    pub ray: String,
    /// Its number in tree A (`None` when only B has it).
    pub a_id: Option<u32>,
    /// Its number in tree B (`None` when only A has it).
    pub b_id: Option<u32>,
    /// Where the ray is: `viewing > refraction`.
    pub path: String,
    /// What differs (`direction`, `t`, `rays` for a ray only one tree has, ...).
    pub quantity: Quantity,
    /// Its value in A (`null` when A has no such value).
    pub a: Value,
    /// Its value in B.
    pub b: Value,
    /// `|a − b|` for numbers.
    pub delta: Option<f64>,
    /// The whole difference as one line.
    pub text: String,
}

impl Shown {
    fn of(d: &Difference) -> Self {
        Self {
            ray: d.ray(),
            a_id: d.a_id,
            b_id: d.b_id,
            path: d.path.clone(),
            quantity: d.quantity,
            a: d.a.clone(),
            b: d.b.clone(),
            delta: d.delta,
            text: d.to_string(),
        }
    }
}

/// The difference of two trees of one pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareDiff {
    /// The pixel's colour in each.
    pub colors: [Color; 2],
    /// The number of rays in each.
    pub nodes: [usize; 2],
    /// Rays found in both trees and compared.
    pub rays_compared: usize,
    /// How many quantities differ.
    pub count: usize,
    /// The first that differs, if any.
    pub first: Option<Shown>,
    /// The differences in the order of the walk, at most [`MAX_LISTED`].
    pub differences: Vec<Shown>,
}

/// How tree `b` differs from tree `a` (two traces of one pixel), with the shared diff's
/// default tolerances.
#[must_use]
pub fn compare_trees(a: &PixelTree, b: &PixelTree) -> CompareDiff {
    let diff = diff_trees(a, b, &Tolerances::default());
    CompareDiff {
        colors: [a.color, b.color],
        nodes: [a.nodes().count(), b.nodes().count()],
        rays_compared: diff.rays_compared,
        count: diff.differences.len(),
        first: diff.first().map(Shown::of),
        differences: diff
            .differences
            .iter()
            .take(MAX_LISTED)
            .map(Shown::of)
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::recorder::Outcome;
    use crate::tracer::render::trace_pixels;
    use crate::tracer::Tracer;

    fn tree(max_depth: u32) -> PixelTree {
        let mut scene = crate::scene::load(std::path::Path::new("scenes/glass-cube.json")).unwrap();
        scene.max_depth = max_depth;
        trace_pixels(&Tracer::new(&scene), &[(160, 60)]).remove(0)
    }

    #[test]
    fn a_tree_does_not_differ_from_itself() {
        let t = tree(8);
        let diff = compare_trees(&t, &t);
        assert_eq!(diff.count, 0);
        assert!(diff.first.is_none());
        assert_eq!(diff.rays_compared, t.nodes().count());
    }

    #[test]
    fn a_shallower_limit_cuts_branches_first_where_max_depth_stops_them() {
        let (deep, shallow) = (tree(8), tree(3));
        let diff = compare_trees(&deep, &shallow);
        assert_eq!(diff.nodes, [deep.nodes().count(), shallow.nodes().count()]);
        assert!(diff.nodes[1] < diff.nodes[0]);
        // Every ray of the shallow tree is in the deep one; only the deep one's rays below
        // the cut go unmatched.
        assert_eq!(diff.rays_compared, shallow.nodes().count());
        // The first difference is at a ray the shallow tree cut: one of depth 4 whose
        // direction it never computed, its outcome max_depth.
        let first = diff.first.as_ref().unwrap();
        let cut: Vec<_> = shallow
            .nodes()
            .filter(|n| n.outcome == Outcome::MaxDepth)
            .collect();
        assert!(!cut.is_empty());
        assert!(cut.iter().any(|n| first.b_id == Some(n.id)), "{first:?}");
        assert_eq!(first.path.matches(" > ").count(), 3, "{first:?}");
        // The colour of the viewing ray above them changes too, and is listed later.
        assert!(diff
            .differences
            .iter()
            .any(|d| d.path == "viewing" && d.quantity == Quantity::Color));
        assert_eq!(diff.count, diff.differences.len());
    }
}
