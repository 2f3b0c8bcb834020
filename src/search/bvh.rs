//! A bounding volume hierarchy: boxes holding two smaller boxes, down to leaves of a few
//! objects.
//!
//! ```text
//! closest hit:  visit(root):  for the node's two boxes the ray enters before the best t so far,
//!                             nearer first: a leaf tests its objects, a node visits its boxes
//! shadow ray:   the same, in any order, stopping at an opaque object
//! ```
//! A ray that misses a box skips everything inside it, so a ray tests the few objects near
//! its path instead of all of them: the work grows with the logarithm of the number of
//! objects rather than with the number itself. Visiting the nearer box first finds a close
//! hit early, and every box beyond it is then skipped.
//!
//! The layout is compact: each node holds the boxes of its two children (in `f32`,
//! rounded outwards so that they still hold what they bound), the links to them and the
//! lowest object index below each, 64 bytes, one cache line; the tree is stored depth
//! first. The box test is the robust slab test of [`crate::geometry::aabb`]. The build is in
//! `accel/bvh/build.rs`.

mod build;

pub use build::{MAX_LEAF, NODE_COST};

use super::closest::{Closest, Shadow};
use super::{Accel, Blocker, BuildInfo, Tally};
use crate::geometry::aabb::{self, Aabb, BoxRay};
use crate::geometry::ShapeHit;
use crate::ground::ray::Ray;
use crate::scene::Scene;
use crate::search::AccelChoice;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// The deepest a traversal's stack can grow: the build keeps the tree shallower.
const STACK: usize = 64;

/// A link to a child: a node's index, or a leaf's run of objects in [`Bvh::order`].
///
/// ```text
/// node:  index                      (bit 31 clear)
/// leaf:  1 · 2³¹ + (count − 1) · 2²⁷ + start
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Link(u32);

const LEAF_BIT: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const START_MASK: u32 = (1 << COUNT_SHIFT) - 1;

/// The most objects a BVH can hold (a leaf's start has 27 bits).
pub const MAX_OBJECTS: usize = 1 << COUNT_SHIFT;

impl Link {
    /// A tree with no objects: a leaf of none.
    const EMPTY: Self = Self(LEAF_BIT);

    fn node(index: usize) -> Self {
        debug_assert!(index < LEAF_BIT as usize);
        Self(index as u32)
    }

    fn leaf(start: usize, count: usize) -> Self {
        debug_assert!((1..=16).contains(&count) && start <= START_MASK as usize);
        Self(LEAF_BIT | ((count as u32 - 1) << COUNT_SHIFT) | start as u32)
    }

    #[inline(always)]
    fn is_leaf(self) -> bool {
        self.0 & LEAF_BIT != 0
    }

    /// The leaf's objects: a range of [`Bvh::order`].
    #[inline(always)]
    fn objects(self) -> std::ops::Range<usize> {
        let start = (self.0 & START_MASK) as usize;
        let count = ((self.0 >> COUNT_SHIFT) & 0xf) as usize + 1;
        start..start + count
    }
}

/// A node: the boxes of its two children, the links to them, and the lowest object index
/// in each.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Node {
    /// `corners[0][axis][child]`: the children's `min` corners, rounded down to `f32`;
    /// `corners[1][axis][child]`: their `max` corners, rounded up.
    corners: [[[f32; 2]; 3]; 2],
    link: [Link; 2],
    lowest: [u32; 2],
}

/// The largest `f32` at most `x`.
fn f32_down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` at least `x`.
fn f32_up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        f.next_up()
    } else {
        f
    }
}

impl Node {
    fn new(children: [(Link, Aabb, u32); 2]) -> Self {
        let mut node = Self::default();
        for (c, (link, bounds, lowest)) in children.into_iter().enumerate() {
            for axis in 0..3 {
                node.corners[0][axis][c] = f32_down(bounds.min[axis]);
                node.corners[1][axis][c] = f32_up(bounds.max[axis]);
            }
            node.link[c] = link;
            node.lowest[c] = lowest;
        }
        node
    }

    /// Where the ray enters each child's box before `t_max` ([`BoxRay::entry_pair`]).
    #[inline(always)]
    fn entries(&self, ray: &BoxRay, t_max: f64) -> [Option<f64>; 2] {
        ray.entry_pair(&self.corners, t_max)
    }
}

/// A bounding volume hierarchy over a scene's objects.
#[derive(Clone, Debug, PartialEq)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Object indices in leaf order.
    order: Vec<u32>,
    root: Link,
    root_min: [f64; 3],
    root_max: [f64; 3],
    depth: usize,
    leaves: usize,
    slack: f64,
}

impl Bvh {
    /// Builds the hierarchy of `scene`'s objects, calling `progress(done, total)` as
    /// objects reach their leaves. A scene of more than [`MAX_OBJECTS`] objects gets a
    /// single leaf over the first ones only — the caller must not ask for that
    /// ([`super::Accelerator::build`] uses the list instead).
    #[must_use]
    pub fn build(scene: &Scene, progress: &mut dyn FnMut(usize, usize)) -> Self {
        build::build(scene, super::slack(scene), progress)
    }

    /// What the build made.
    #[must_use]
    pub fn info(&self) -> BuildInfo {
        BuildInfo {
            accel: AccelChoice::Bvh,
            objects: self.order.len(),
            volumes: if self.order.is_empty() {
                0
            } else {
                2 * self.nodes.len() + 1
            },
            leaves: self.leaves,
            depth: self.depth,
            bytes: std::mem::size_of::<Self>()
                + self.nodes.len() * std::mem::size_of::<Node>()
                + self.order.len() * std::mem::size_of::<u32>(),
            seconds: 0.0,
        }
    }

    /// How far each box reaches past its objects ([`super::slack`]).
    #[must_use]
    pub fn slack(&self) -> f64 {
        self.slack
    }

    #[inline(always)]
    fn root_entry(&self, ray: &BoxRay, t_max: f64) -> Option<f64> {
        if self.order.is_empty() {
            return None;
        }
        ray.entry_between(self.root_min, self.root_max, t_max)
    }
}

impl Accel for Bvh {
    /// ```text
    /// skip a box the ray misses, or enters beyond the best t so far
    /// leaf: test its objects;  node: its two boxes, the nearer first
    /// tests = the objects of the leaves reached
    /// ```
    /// The farther box the ray enters waits on a stack while the nearer one is visited; when
    /// it comes off the stack it is skipped if it starts beyond the best hit found since.
    fn closest_hit<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)> {
        let boxes = BoxRay::new(ray);
        let mut closest = Closest::default();
        if self.root_entry(&boxes, f64::INFINITY).is_none() {
            cost.missed(1);
            return None;
        }
        let mut stack = [(Link::EMPTY, 0.0_f32); STACK];
        let mut size = 0;
        let mut link = self.root;
        loop {
            cost.node();
            if link.is_leaf() {
                let objects = link.objects();
                cost.tests(objects.len() as u64);
                for &index in &self.order[objects] {
                    closest.test(scene, kernels, ray, index);
                }
            } else {
                let node = &self.nodes[link.0 as usize];
                match node.entries(&boxes, closest.limit()) {
                    [Some(a), Some(b)] => {
                        let (near, far, far_entry) = if a <= b {
                            (node.link[0], node.link[1], b)
                        } else {
                            (node.link[1], node.link[0], a)
                        };
                        // Rounded down: a box is never skipped for the rounding.
                        stack[size] = (far, f32_down(far_entry));
                        size += 1;
                        link = near;
                        continue;
                    }
                    [Some(_), None] => {
                        cost.missed(1);
                        link = node.link[0];
                        continue;
                    }
                    [None, Some(_)] => {
                        cost.missed(1);
                        link = node.link[1];
                        continue;
                    }
                    [None, None] => cost.missed(2),
                }
            }
            // The next box on the stack that still starts before the best hit.
            loop {
                if size == 0 {
                    return closest.finish(scene, kernels, ray, cost);
                }
                size -= 1;
                let (next, entry) = stack[size];
                if f64::from(entry) <= closest.limit() * aabb::FAR_WIDENING {
                    link = next;
                    break;
                }
            }
        }
    }

    /// ```text
    /// the same walk, for hits in (0, t_max); an opaque object ends the search,
    /// except among objects numbered lower than it (the list's blocker is the lowest)
    /// ```
    fn transmittance<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        blocker: Blocker,
        cost: &mut C,
    ) -> Transmission {
        let boxes = BoxRay::new(ray);
        let mut shadow = Shadow::new(blocker);
        if self.root_entry(&boxes, t_max).is_some() {
            let mut stack = [(Link::EMPTY, 0_u32); STACK];
            let mut size = 0;
            let mut link = self.root;
            loop {
                cost.node();
                if link.is_leaf() {
                    // A leaf's objects are in index order.
                    for &index in &self.order[link.objects()] {
                        if index >= shadow.below() {
                            break;
                        }
                        shadow.test(scene, kernels, ray, t_max, index);
                    }
                } else {
                    let node = &self.nodes[link.0 as usize];
                    let [a, b] = node.entries(&boxes, t_max);
                    let below = shadow.below();
                    let wanted =
                        |entry: Option<f64>, c: usize| entry.filter(|_| node.lowest[c] < below);
                    match (wanted(a, 0), wanted(b, 1)) {
                        (Some(a), Some(b)) => {
                            let (near, far) = if a <= b { (0, 1) } else { (1, 0) };
                            stack[size] = (node.link[far], node.lowest[far]);
                            size += 1;
                            link = node.link[near];
                            continue;
                        }
                        (Some(_), None) => {
                            cost.missed(u64::from(b.is_none()));
                            link = node.link[0];
                            continue;
                        }
                        (None, Some(_)) => {
                            cost.missed(u64::from(a.is_none()));
                            link = node.link[1];
                            continue;
                        }
                        (None, None) => {
                            cost.missed(u64::from(a.is_none()) + u64::from(b.is_none()));
                        }
                    }
                }
                // The next box on the stack that may still hold a lower-numbered blocker.
                loop {
                    if size == 0 {
                        return shadow.finish(scene, kernels, ray, t_max, cost);
                    }
                    size -= 1;
                    if stack[size].1 < shadow.below() {
                        link = stack[size].0;
                        break;
                    }
                }
            }
        } else {
            cost.missed(1);
        }
        shadow.finish(scene, kernels, ray, t_max, cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::aabb::Aabb;
    use crate::search::testing::{rays, scattered};
    use crate::search::{Blocker, ObjectList, Traversal};
    use crate::stages::kernels::Robust;

    #[test]
    fn links_keep_their_leaf_runs() {
        let leaf = Link::leaf(12_345, 7);
        assert!(leaf.is_leaf());
        assert_eq!(leaf.objects(), 12_345..12_352);
        assert_eq!(Link::leaf(START_MASK as usize, 16).objects().len(), 16);
        assert!(!Link::node(99).is_leaf());
    }

    #[test]
    fn f32_corners_hold_the_f64_ones() {
        for x in [
            0.1,
            -0.1,
            1e-40,
            -1e-40,
            3.0,
            1e30,
            -7.25,
            0.0,
            16_777_217.0,
        ] {
            assert!(f64::from(f32_down(x)) <= x, "{x}");
            assert!(f64::from(f32_up(x)) >= x, "{x}");
        }
        assert_eq!(f32_down(0.5), 0.5);
    }

    /// Every object is in exactly one leaf, every box holds what is below it, and each
    /// child's lowest index is the lowest in its subtree.
    #[test]
    fn the_tree_holds_every_object_once_inside_its_boxes() {
        let scene = scattered(300, 7);
        let bvh = Bvh::build(&scene, &mut |_, _| {});
        let mut seen = vec![0; scene.objects.len()];
        fn walk(
            bvh: &Bvh,
            scene: &crate::scene::Scene,
            link: Link,
            bounds: Aabb,
            seen: &mut [u32],
        ) -> u32 {
            if link.is_leaf() {
                let objects = &bvh.order[link.objects()];
                assert!(
                    objects.windows(2).all(|w| w[0] < w[1]),
                    "a leaf is in index order"
                );
                for &i in objects {
                    seen[i as usize] += 1;
                    let b = scene.objects[i as usize].shape.bounds();
                    assert!(bounds.contains(b.min) && bounds.contains(b.max));
                }
                return objects[0];
            }
            let node = &bvh.nodes[link.0 as usize];
            let mut lowest = u32::MAX;
            for c in 0..2 {
                let child = Aabb {
                    min: [0, 1, 2].map(|a| f64::from(node.corners[0][a][c])).into(),
                    max: [0, 1, 2].map(|a| f64::from(node.corners[1][a][c])).into(),
                };
                assert!(bounds.contains(child.min) && bounds.contains(child.max));
                let low = walk(bvh, scene, node.link[c], child, seen);
                assert_eq!(low, node.lowest[c]);
                lowest = lowest.min(low);
            }
            lowest
        }
        // The children's boxes are rounded out to f32; so is the box they are held in.
        let root = Aabb {
            min: bvh.root_min.map(|x| f64::from(f32_down(x))).into(),
            max: bvh.root_max.map(|x| f64::from(f32_up(x))).into(),
        };
        walk(&bvh, &scene, bvh.root, root, &mut seen);
        assert!(seen.iter().all(|&n| n == 1));
        let info = bvh.info();
        assert_eq!(info.objects, scene.objects.len());
        assert!(info.depth < STACK && info.leaves >= scene.objects.len() / MAX_LEAF);
    }

    /// Objects stacked in one place (no split separates their centres) and a long row
    /// of ever smaller spheres (which the heuristic would split one at a time) still make
    /// a tree shallow enough for the traversal's stack.
    #[test]
    fn degenerate_scenes_stay_shallow() {
        let mut objects = Vec::new();
        for i in 0..2000 {
            let x = if i < 1000 { 0.0 } else { 2f64.powi(-(i % 60)) };
            objects.push(format!(
                r#"{{"sphere": {{"center": [{x}, 0, 0], "radius": {}}}, "material": "m"}}"#,
                1e-3 + 2f64.powi(-(i % 50))
            ));
        }
        let text = format!(
            r#"{{"camera": {{"eye": [0, 0, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40, "width": 4, "height": 4}},
  "materials": {{"m": {{"color": [1, 1, 1], "kd": 1}}}}, "objects": [{}]}}"#,
            objects.join(",")
        );
        let scene = crate::scene::parse(&text, std::path::Path::new("s.json")).unwrap();
        let bvh = Bvh::build(&scene, &mut |_, _| {});
        assert!(bvh.depth < STACK, "depth {}", bvh.depth);
        for ray in rays(200, 3) {
            let list = ObjectList.closest_hit(&scene, &Robust, &ray, &mut Traversal::default());
            assert_eq!(
                bvh.closest_hit(&scene, &Robust, &ray, &mut Traversal::default()),
                list
            );
        }
    }

    #[test]
    fn the_tree_finds_what_the_list_finds_with_fewer_tests() {
        let scene = scattered(400, 11);
        let bvh = Bvh::build(&scene, &mut |_, _| {});
        let (mut list_tests, mut bvh_tests) = (Traversal::default(), Traversal::default());
        let mut hits = 0;
        for ray in rays(2000, 5) {
            let expected = ObjectList.closest_hit(&scene, &Robust, &ray, &mut list_tests);
            assert_eq!(
                bvh.closest_hit(&scene, &Robust, &ray, &mut bvh_tests),
                expected
            );
            hits += usize::from(expected.is_some());
            for t_max in [1.0, 20.0, f64::INFINITY] {
                let l = ObjectList.transmittance(
                    &scene,
                    &Robust,
                    &ray,
                    t_max,
                    Blocker::Lowest,
                    &mut Traversal::default(),
                );
                let b = bvh.transmittance(
                    &scene,
                    &Robust,
                    &ray,
                    t_max,
                    Blocker::Lowest,
                    &mut Traversal::default(),
                );
                assert_eq!(
                    b,
                    Transmission {
                        tests: b.tests,
                        ..l
                    }
                );
            }
        }
        assert!(hits > 500, "the rays must hit: {hits}");
        assert!(bvh_tests.tests * 10 < list_tests.tests);
        assert!(bvh_tests.nodes > 0 && bvh_tests.missed > 0);
    }

    #[test]
    fn an_empty_scene_has_an_empty_tree() {
        let mut scene = scattered(1, 1);
        scene.objects.clear();
        let bvh = Bvh::build(&scene, &mut |_, _| {});
        let ray = Ray::new(
            crate::ground::math::Vec3::ZERO,
            crate::ground::math::Vec3::Z,
        );
        assert_eq!(
            bvh.closest_hit(&scene, &Robust, &ray, &mut Traversal::default()),
            None
        );
        let passed = bvh.transmittance(
            &scene,
            &Robust,
            &ray,
            10.0,
            Blocker::Any,
            &mut Traversal::default(),
        );
        assert_eq!(passed.transmittance, 1.0);
        assert_eq!(bvh.info().volumes, 0);
    }
}
