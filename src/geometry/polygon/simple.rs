//! Whether a concave outline is simple: no two of its edges cross. Two parts, each its own
//! function: the exact sign of the orientation of three points ([`orientation`]), and a
//! sweep over the edges that compares only the edges next to each other in the sweep
//! ([`first_crossing`]), `O(n log n)` for `n` edges instead of comparing every pair.
//!
//! An edge *crosses* another when each one's ends lie strictly on both sides of the other's
//! line. Edges that only touch (a vertex on another edge, edges along one line) do not cross:
//! the rounding of the orientation must not turn two edges on one line, far apart, into a
//! crossing, which is why the orientation is exact.

use std::cmp::Ordering;
use std::collections::BTreeSet;

use crate::ground::math::{Vec2, UNIT_ROUNDOFF};

/// The sign of the orientation of `a`, `b`, `c`: `Greater` when `c` is to the left of the
/// line from `a` to `b` (the turn `a → b → c` is counter-clockwise), `Less` to its right,
/// `Equal` on it, computed exactly for any finite coordinates (whose products neither
/// overflow nor fall below `f64`'s normal range).
///
/// ```text
/// orient(a, b, c) = (bx − ax)(cy − ay) − (by − ay)(cx − ax)
///                 = bx cy − bx ay − ax cy − by cx + ax by + ay cx
/// ```
/// Evaluated in floating point first; when the result is within its rounding-error bound
/// `(3 + 16u) u (|(bx − ax)(cy − ay)| + |(by − ay)(cx − ax)|)` of zero, the sign of the six
/// products is taken exactly instead: each product is split into two doubles that add up to
/// it, and the twelve are summed without error (Shewchuk, "Adaptive Precision
/// Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997: the bound of his
/// `orient2d`, his TWO-PRODUCT, TWO-SUM and GROW-EXPANSION).
#[must_use]
pub fn orientation(a: Vec2, b: Vec2, c: Vec2) -> Ordering {
    let left = (b.x - a.x) * (c.y - a.y);
    let right = (b.y - a.y) * (c.x - a.x);
    let estimate = left - right;
    let bound = (3.0 + 16.0 * UNIT_ROUNDOFF) * UNIT_ROUNDOFF * (left.abs() + right.abs());
    if estimate > bound {
        return Ordering::Greater;
    }
    if -estimate > bound {
        return Ordering::Less;
    }
    exact_orientation(a, b, c)
}

/// The product `x · y` as `hi + lo`, exactly (`hi` the rounded product, `lo` its error, from
/// a fused multiply-add).
fn two_product(x: f64, y: f64) -> [f64; 2] {
    let hi = x * y;
    [hi, x.mul_add(y, -hi)]
}

/// The sum `x + y` as `hi + lo`, exactly (Knuth's TWO-SUM).
fn two_sum(x: f64, y: f64) -> (f64, f64) {
    let hi = x + y;
    let virtual_y = hi - x;
    let virtual_x = hi - virtual_y;
    (hi, (x - virtual_x) + (y - virtual_y))
}

/// The sign of [`orientation`]'s six products, summed exactly.
///
/// ```text
/// e ← e + p for each of the 12 parts p of the products   (GROW-EXPANSION: the sum of e's
///                                                          parts stays exactly the sum so far)
/// sign = the sign of e's largest non-zero part
/// ```
fn exact_orientation(a: Vec2, b: Vec2, c: Vec2) -> Ordering {
    let products = [
        two_product(b.x, c.y),
        two_product(-b.x, a.y),
        two_product(-a.x, c.y),
        two_product(-b.y, c.x),
        two_product(a.x, b.y),
        two_product(a.y, c.x),
    ];
    let mut expansion = [0.0_f64; 12];
    let mut len = 0;
    for part in products.into_iter().flatten() {
        let mut q = part;
        for e in expansion.iter_mut().take(len) {
            let (sum, error) = two_sum(q, *e);
            *e = error;
            q = sum;
        }
        expansion[len] = q;
        len += 1;
    }
    // The parts do not overlap and grow in magnitude: the last non-zero one has the sign.
    let top = expansion[..len].iter().rev().find(|&&e| e != 0.0);
    top.map_or(Ordering::Equal, |e| e.total_cmp(&0.0))
}

/// True when the segments `a–b` and `c–d` cross: each one's ends lie strictly on both sides
/// of the other's line.
///
/// ```text
/// orient(a, b, c) · orient(a, b, d) < 0  and  orient(c, d, a) · orient(c, d, b) < 0
/// ```
#[must_use]
pub fn segments_cross(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let opposite = |x: Ordering, y: Ordering| x != Ordering::Equal && y == x.reverse();
    opposite(orientation(a, b, c), orientation(a, b, d))
        && opposite(orientation(c, d, a), orientation(c, d, b))
}

/// An edge as the sweep holds it: its two ends in sweep order (`left` before `right` by
/// `x`, then `y`), and its number in the outline.
#[derive(Clone, Copy, Debug)]
struct Edge {
    left: Vec2,
    right: Vec2,
    index: usize,
}

/// The sweep's order of two points: by `x`, then by `y` (as if the sweep line were turned
/// by an infinitely small angle, so that no edge is parallel to it).
fn sweep_order(p: Vec2, q: Vec2) -> Ordering {
    p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y))
}

impl Edge {
    /// Which of two edges the sweep line meets higher up, both being under the line: seen
    /// from the one of their left ends that comes later, that end against the other edge,
    /// then (when it lies on that edge) the other end, then (when the two lie on one line)
    /// their numbers. Edges that do not cross keep this order as long as they are both under
    /// the sweep line, so it is the same wherever it is asked.
    fn above(&self, other: &Self) -> Ordering {
        if sweep_order(self.left, other.left) == Ordering::Less {
            return other.above(self).reverse();
        }
        orientation(other.left, other.right, self.left)
            .then_with(|| orientation(other.left, other.right, self.right))
            .then(self.index.cmp(&other.index))
    }
}

impl PartialEq for Edge {
    fn eq(&self, other: &Self) -> bool {
        self.index == other.index
    }
}

impl Eq for Edge {}

impl PartialOrd for Edge {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Edge {
    fn cmp(&self, other: &Self) -> Ordering {
        self.above(other)
    }
}

/// The first pair of edges of the closed outline `points` found to cross (edge `i` runs
/// from point `i` to the next, the pair smaller number first), or `None` when none does.
///
/// ```text
/// sweep a line across the plane, stopping at every end of an edge (Shamos and Hoey 1976):
///   at a left end:   put the edge among those under the line, in their order from below;
///                    test it against its neighbours there
///   at a right end:  take it out; test the two edges that become neighbours
/// ```
/// If any edges cross, the first crossing the line would reach is between two edges that
/// were neighbours before it, so it is found: `2n` stops, each with a few tests and a search
/// of the ordered edges, `O(n log n)` (Shamos and Hoey, "Geometric intersection problems",
/// FOCS 1976). Edges without length have no side and are left out.
#[must_use]
pub fn first_crossing(points: &[Vec2]) -> Option<(usize, usize)> {
    let n = points.len();
    let mut stops: Vec<(Vec2, bool, Edge)> = Vec::with_capacity(2 * n);
    for index in 0..n {
        let (p, q) = (points[index], points[(index + 1) % n]);
        let (left, right) = match sweep_order(p, q) {
            Ordering::Less => (p, q),
            Ordering::Greater => (q, p),
            Ordering::Equal => continue,
        };
        let edge = Edge { left, right, index };
        stops.push((left, true, edge));
        stops.push((right, false, edge));
    }
    // At one point, edges end before others start: edges that meet there end to end are
    // never compared.
    stops.sort_by(|a, b| sweep_order(a.0, b.0).then(a.1.cmp(&b.1)));
    let cross = |a: &Edge, b: &Edge| {
        segments_cross(a.left, a.right, b.left, b.right)
            .then(|| (a.index.min(b.index), a.index.max(b.index)))
    };
    let mut under: BTreeSet<Edge> = BTreeSet::new();
    for (_, starts, edge) in stops {
        let below = under.range(..edge).next_back().copied();
        let above = under
            .range((std::ops::Bound::Excluded(edge), std::ops::Bound::Unbounded))
            .next()
            .copied();
        if starts {
            for neighbour in [below, above].iter().flatten() {
                if let Some(pair) = cross(&edge, neighbour) {
                    return Some(pair);
                }
            }
            under.insert(edge);
        } else {
            if !under.remove(&edge) {
                // Only a crossing the sweep has passed can put the order out of step; find it
                // among the edges under the line.
                return under.iter().find_map(|other| cross(&edge, other));
            }
            if let (Some(b), Some(a)) = (below, above) {
                if let Some(pair) = cross(&b, &a) {
                    return Some(pair);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    /// Every pair of edges compared: what the sweep must find.
    fn pairwise(points: &[Vec2]) -> Option<(usize, usize)> {
        let n = points.len();
        (0..n).find_map(|i| {
            (i + 1..n).find_map(|j| {
                let (a, b) = (points[i], points[(i + 1) % n]);
                let (c, d) = (points[j], points[(j + 1) % n]);
                segments_cross(a, b, c, d).then_some((i, j))
            })
        })
    }

    /// The orientation's sign in integers, for points on the grid of `2⁻³⁰`: exact, and
    /// independent of the floating-point evaluation.
    fn integer_orientation(a: Vec2, b: Vec2, c: Vec2) -> Ordering {
        let i = |x: f64| (x * f64::from(1u32 << 30)) as i128;
        let det = (i(b.x) - i(a.x)) * (i(c.y) - i(a.y)) - (i(b.y) - i(a.y)) * (i(c.x) - i(a.x));
        det.cmp(&0)
    }

    #[test]
    fn the_orientation_is_exact_where_the_rounded_one_is_not() {
        let mut rng = crate::ground::rng::Rng::new(3);
        let grid = |x: f64| (x * f64::from(1u32 << 30)).round() / f64::from(1u32 << 30);
        let mut rounded_wrong = 0;
        for _ in 0..20_000 {
            let a = v(grid(rng.range(-1e5, 1e5)), grid(rng.range(-1e5, 1e5)));
            let b = v(grid(rng.range(-1e5, 1e5)), grid(rng.range(-1e5, 1e5)));
            // A point on the line through a and b, moved to the grid: (nearly) collinear.
            let t = rng.range(-3.0, 3.0);
            let c = v(grid(a.x + t * (b.x - a.x)), grid(a.y + t * (b.y - a.y)));
            let exact = integer_orientation(a, b, c);
            assert_eq!(orientation(a, b, c), exact, "{a:?} {b:?} {c:?}");
            assert_eq!(orientation(b, a, c), exact.reverse());
            let naive = ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)).total_cmp(&0.0);
            rounded_wrong += usize::from(naive != exact);
        }
        // The cases are hard: the rounded determinant gets many of them wrong.
        assert!(rounded_wrong > 100, "{rounded_wrong}");
        assert_eq!(
            orientation(v(0.0, 0.0), v(1.0, 0.0), v(0.5, 1e-300)),
            Ordering::Greater
        );
    }

    #[test]
    fn edges_on_one_line_far_apart_do_not_cross() {
        // A concave hexagon whose edges 0 and 3 lie on one line, 1.46 apart, at coordinates
        // that are not exact in binary.
        let hexagon = [
            v(0.13, 0.07),
            v(1.13, 0.37),
            v(1.53, 1.07),
            v(2.59, 0.818),
            v(4.12, 1.277),
            v(2.0, 3.1),
        ];
        assert_eq!(pairwise(&hexagon), None);
        assert_eq!(first_crossing(&hexagon), None);
    }

    #[test]
    fn the_sweep_finds_what_every_pair_finds() {
        let mut rng = crate::ground::rng::Rng::new(7);
        for trial in 0..400 {
            let n = 4 + rng.below(12);
            let points: Vec<Vec2> = (0..n)
                .map(|_| {
                    // A coarse grid makes touching vertices, shared lines and vertical
                    // edges common.
                    let grid = if trial % 2 == 0 { 4.0 } else { 1000.0 };
                    v(
                        (rng.uniform() * grid).floor(),
                        (rng.uniform() * grid).floor(),
                    )
                })
                .collect();
            let found = first_crossing(&points);
            assert_eq!(
                found.is_some(),
                pairwise(&points).is_some(),
                "{points:?}: the sweep found {found:?}"
            );
            if let Some((i, j)) = found {
                let (a, b) = (points[i], points[(i + 1) % n]);
                let (c, d) = (points[j], points[(j + 1) % n]);
                assert!(segments_cross(a, b, c, d), "{points:?}: {i} and {j}");
            }
        }
    }

    #[test]
    fn a_star_crosses_and_a_comb_does_not() {
        let star: Vec<Vec2> = (0..5)
            .map(|k| {
                let a = f64::from(k * 2) * std::f64::consts::TAU / 5.0;
                v(a.cos(), a.sin())
            })
            .collect();
        assert!(first_crossing(&star).is_some());
        // A comb of 20 000 teeth, its gaps along one line y = 0: simple (every pair of
        // its 80 003 edges would be 3.2e9 tests; the sweep makes 160 006 stops).
        let teeth = 20_000;
        let width = f64::from(2 * teeth);
        let mut comb = vec![v(0.0, -1.0), v(width, -1.0), v(width, 0.0)];
        for k in (0..teeth).rev() {
            let x = f64::from(2 * k);
            comb.extend([
                v(x + 1.5, 0.0),
                v(x + 1.5, 10.0),
                v(x + 1.0, 10.0),
                v(x + 1.0, 0.0),
            ]);
        }
        comb.push(v(0.0, 0.0));
        assert_eq!(first_crossing(&comb), None);
        // One tooth bent across its neighbour is found.
        comb[7] = v(comb[7].x - 1.2, comb[7].y);
        assert!(first_crossing(&comb).is_some());
    }
}
