//! Building the BVH: the objects' boxes split in two, again and again, where the surface
//! area heuristic expects the fewest tests.
//!
//! ```text
//! cost(split) = C_node + (N_left · A_left + N_right · A_right) / A        (A: surface areas)
//! cost(leaf)  = N
//! ```
//! A ray that crosses a box crosses a smaller box inside it with a probability of about
//! the ratio of their surface areas (MacDonald and Booth, "Heuristics for ray tracing
//! using space subdivision", 1990), so the sum estimates the tests a ray crossing the box
//! will run. The candidate splits are the borders of 16 equal bins of the objects'
//! centres along the box's longest axis ("binned SAH", Wald 2007; pbrt-v4 §7.3.2): each
//! object goes to the side its centre is on, and the split of least cost wins, unless
//! keeping the objects together in a leaf costs less.

use super::{Bvh, Link, Node};
use crate::geometry::aabb::Aabb;
use crate::ground::math::Vec3;
use crate::scene::Scene;

/// The cost of visiting one node (testing two boxes), relative to one object test.
pub const NODE_COST: f64 = 1.0;

/// The most objects a leaf holds.
pub const MAX_LEAF: usize = 4;

/// Bins of the binned SAH.
const BINS: usize = 16;

/// Below this depth the split is the surface area heuristic's; deeper, the median,
/// which halves the objects at each level and so bounds the tree's depth (and the
/// traversal's stack) whatever the scene.
const SAH_DEPTH: usize = 32;

/// One object as the build sees it.
#[derive(Clone, Copy, Debug)]
struct Item {
    bounds: Aabb,
    center: Vec3,
    index: u32,
}

/// The state of a build.
struct Builder<'p> {
    nodes: Vec<Node>,
    order: Vec<u32>,
    depth: usize,
    leaves: usize,
    total: usize,
    reported: usize,
    progress: &'p mut dyn FnMut(usize, usize),
}

/// What a subtree is: the link to it, its box and its lowest object index.
struct Subtree {
    link: Link,
    bounds: Aabb,
    lowest: u32,
}

/// Builds the BVH of `scene`'s objects, each box grown by `slack` on every side.
pub(super) fn build(scene: &Scene, slack: f64, progress: &mut dyn FnMut(usize, usize)) -> Bvh {
    let mut items: Vec<Item> = scene
        .objects
        .iter()
        .enumerate()
        .map(|(index, object)| {
            let bounds = object.shape.bounds().padded(slack);
            Item {
                bounds,
                center: bounds.center(),
                index: u32::try_from(index).unwrap_or(u32::MAX),
            }
        })
        .collect();
    let total = items.len();
    let mut builder = Builder {
        nodes: Vec::with_capacity(total.saturating_sub(1)),
        order: Vec::with_capacity(total),
        depth: 0,
        leaves: 0,
        total,
        reported: 0,
        progress,
    };
    let root = if items.is_empty() {
        None
    } else {
        Some(builder.subtree(&mut items, 0))
    };
    (builder.progress)(total, total);
    let (root, bounds) = root.map_or((Link::EMPTY, Aabb::EMPTY), |r| (r.link, r.bounds));
    Bvh {
        nodes: builder.nodes,
        order: builder.order,
        root,
        root_min: bounds.min.to_array(),
        root_max: bounds.max.to_array(),
        depth: builder.depth,
        leaves: builder.leaves,
        slack,
    }
}

impl Builder<'_> {
    fn subtree(&mut self, items: &mut [Item], depth: usize) -> Subtree {
        self.depth = self.depth.max(depth);
        let bounds = items.iter().fold(Aabb::EMPTY, |b, i| b.union(i.bounds));
        let Some(split) = self.split(items, &bounds, depth) else {
            return self.leaf(items, bounds);
        };
        let (left, right) = items.split_at_mut(split);
        // The node is placed before its subtrees: a depth-first layout.
        let at = self.nodes.len();
        self.nodes.push(Node::default());
        let a = self.subtree(left, depth + 1);
        let b = self.subtree(right, depth + 1);
        self.nodes[at] = Node::new([&a, &b].map(|s| (s.link, s.bounds, s.lowest)));
        Subtree {
            link: Link::node(at),
            bounds,
            lowest: a.lowest.min(b.lowest),
        }
    }

    /// Where to split `items` (reordered so that the left part comes first), or `None`
    /// for a leaf.
    fn split(&self, items: &mut [Item], bounds: &Aabb, depth: usize) -> Option<usize> {
        let n = items.len();
        if n == 1 {
            return None;
        }
        let centers = Aabb::around(items.iter().map(|i| i.center));
        let axis = centers.longest_axis();
        let (low, width) = (centers.min[axis], centers.extent()[axis]);
        if width <= 0.0 || depth >= SAH_DEPTH {
            // All centres in one place (no split separates them) or deep: halves.
            if n <= MAX_LEAF && width <= 0.0 {
                return None;
            }
            let half = n / 2;
            items.select_nth_unstable_by(half, |a, b| {
                a.center[axis]
                    .total_cmp(&b.center[axis])
                    .then(a.index.cmp(&b.index))
            });
            return Some(half);
        }
        let bin_of = |item: &Item| {
            let x = (item.center[axis] - low) / width * BINS as f64;
            (x as usize).min(BINS - 1)
        };
        let mut counts = [0usize; BINS];
        let mut boxes = [Aabb::EMPTY; BINS];
        for item in items.iter() {
            let b = bin_of(item);
            counts[b] += 1;
            boxes[b] = boxes[b].union(item.bounds);
        }
        // Areas and counts left of each border, then right of it.
        let mut left = [(0usize, 0.0f64); BINS];
        let (mut count, mut area_box) = (0, Aabb::EMPTY);
        for border in 1..BINS {
            count += counts[border - 1];
            area_box = area_box.union(boxes[border - 1]);
            left[border] = (count, area_box.surface_area());
        }
        let (mut best, mut best_cost) = (0, f64::INFINITY);
        let (mut count, mut area_box) = (0, Aabb::EMPTY);
        let area = bounds.surface_area().max(f64::MIN_POSITIVE);
        for border in (1..BINS).rev() {
            count += counts[border];
            area_box = area_box.union(boxes[border]);
            let (left_count, left_area) = left[border];
            if left_count == 0 || count == 0 {
                continue;
            }
            let cost = NODE_COST
                + (left_count as f64 * left_area + count as f64 * area_box.surface_area()) / area;
            if cost < best_cost {
                (best, best_cost) = (border, cost);
            }
        }
        if best == 0 {
            // Every centre fell in one bin: halves.
            let half = n / 2;
            items.select_nth_unstable_by(half, |a, b| {
                a.center[axis]
                    .total_cmp(&b.center[axis])
                    .then(a.index.cmp(&b.index))
            });
            return Some(half);
        }
        if n <= MAX_LEAF && n as f64 <= best_cost {
            return None;
        }
        // Partition: the items left of the border first.
        let mut at = 0;
        for i in 0..n {
            if bin_of(&items[i]) < best {
                items.swap(i, at);
                at += 1;
            }
        }
        Some(at)
    }

    fn leaf(&mut self, items: &mut [Item], bounds: Aabb) -> Subtree {
        // By index, so that a shadow ray can stop in a leaf at the list's blocker.
        items.sort_unstable_by_key(|i| i.index);
        let start = self.order.len();
        self.order.extend(items.iter().map(|i| i.index));
        self.leaves += 1;
        if self.order.len() >= self.reported + 4096 {
            self.reported = self.order.len();
            (self.progress)(self.reported, self.total);
        }
        Subtree {
            link: Link::leaf(start, items.len()),
            bounds,
            lowest: items[0].index,
        }
    }
}
