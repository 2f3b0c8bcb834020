//! Axis-aligned bounding boxes, and the ray-box test that never misses a box the ray
//! crosses.
//!
//! A box is the region between three pairs of planes ("slabs") perpendicular to the axes.
//! A ray `p(t) = e + t·d` is inside the slab of axis `i` for `t` between the two values where
//! it crosses the slab's planes; it is inside the box where it is inside all three slabs
//! (Kay and Kajiya, "Ray Tracing Complex Scenes", SIGGRAPH 1986). In floating point each
//! crossing `t` is rounded, and a ray that grazes a box's edge can be found to miss it,
//! losing every object inside. The test here widens the far end of each interval by the
//! worst case of that rounding, as Ize showed ("Robust BVH Ray Traversal", JCGT 2013) and
//! pbrt-v4 does (`Bounds3::IntersectP`): it may visit a box the ray just misses, never the
//! other way round.

use crate::ground::math::{Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::Ray;

/// An axis-aligned box `[min, max]`; empty when `min > max` on some axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The corner with the smallest coordinates.
    pub min: Vec3,
    /// The corner with the largest coordinates.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box: the union with it changes nothing.
    pub const EMPTY: Self = Self {
        min: Vec3::splat(f64::INFINITY),
        max: Vec3::splat(f64::NEG_INFINITY),
    };

    /// The smallest box holding every point.
    #[must_use]
    pub fn around(points: impl IntoIterator<Item = Vec3>) -> Self {
        points.into_iter().fold(Self::EMPTY, Self::grown)
    }

    /// The smallest box holding this box and the point `p`.
    #[must_use]
    pub fn grown(self, p: Vec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The smallest box holding both boxes.
    #[must_use]
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// True when the box holds no point.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// The box's centre.
    #[must_use]
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// The box's edge lengths (0 for an empty box).
    #[must_use]
    pub fn extent(&self) -> Vec3 {
        (self.max - self.min).max(Vec3::ZERO)
    }

    /// The area of the box's surface, `2 (xy + yz + zx)`: the chance that a random ray
    /// crossing a larger box also crosses this one is proportional to it (MacDonald and
    /// Booth 1990, the surface area heuristic).
    #[must_use]
    pub fn surface_area(&self) -> f64 {
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// The box grown by `by` on every side.
    #[must_use]
    pub fn padded(self, by: f64) -> Self {
        Self {
            min: self.min - Vec3::splat(by),
            max: self.max + Vec3::splat(by),
        }
    }

    /// The box with each coordinate moved one float outwards: it holds every point whose
    /// coordinates were rounded to the nearest float to give `min` or `max`.
    #[must_use]
    pub fn rounded_out(self) -> Self {
        Self {
            min: self.min.to_array().map(f64::next_down).into(),
            max: self.max.to_array().map(f64::next_up).into(),
        }
    }

    /// The axis along which the box is longest (0, 1, 2 for x, y, z).
    #[must_use]
    pub fn longest_axis(&self) -> usize {
        let e = self.extent();
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    /// The largest absolute value of any coordinate of the box (0 for an empty box).
    #[must_use]
    pub fn magnitude(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.min.abs().max(self.max.abs()).max_element()
        }
    }

    /// True when `p` is in the box (its boundary included).
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// A ray made ready for many box tests: its origin, the reciprocal of each direction
/// component and which components are negative, computed once per ray (pbrt-v4's
/// `invDir` and `dirIsNeg`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxRay {
    /// The ray's origin `e`.
    pub origin: [f64; 3],
    /// Per axis, which side of a slab the ray meets first: 1 (the `max` side) where `d`
    /// is negative, else 0.
    pub first: [usize; 3],
    /// `1 / d` per axis (±∞ for a zero component).
    pub inverse: [f64; 3],
    /// True where `d` is negative (or −0): the ray meets that slab's `max` plane first.
    pub negative: [bool; 3],
}

/// How much the far end of each slab interval is widened, and the limit with it.
///
/// ```text
/// each t = (b − e) · (1/d) is three roundings from the exact t:  |t − t*| ≤ γ3 |t*|
/// near ≤ t*_near + γ3|t*_near|,  far ≥ t*_far − γ3|t*_far|
/// so  t*_near ≤ t*_far  ⇒  near ≤ far · (1 + γ3)/(1 − γ3) ≤ far · (1 + 3γ3)   (rounding of the product included)
/// ```
/// pbrt-v4 uses `1 + 2γ3`; the extra `γ3` covers the second-order term and the rounding of
/// the product itself.
pub const FAR_WIDENING: f64 = 1.0 + 3.0 * GAMMA_3;

/// `γ3 = 3u / (1 − 3u)` ([`crate::ground::math::gamma`]`(3)`), as a constant.
const GAMMA_3: f64 = 3.0 * UNIT_ROUNDOFF / (1.0 - 3.0 * UNIT_ROUNDOFF);

impl BoxRay {
    /// Prepares `ray` for box tests.
    #[must_use]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.direction;
        let inverse = [1.0 / d.x, 1.0 / d.y, 1.0 / d.z];
        let negative = [
            inverse[0].is_sign_negative(),
            inverse[1].is_sign_negative(),
            inverse[2].is_sign_negative(),
        ];
        Self {
            origin: ray.origin.to_array(),
            first: negative.map(usize::from),
            inverse,
            negative,
        }
    }

    /// Where the ray enters `aabb` within `[0, t_max]`: `None` when it surely misses it.
    ///
    /// ```text
    /// near_i = (slab i's first plane − e_i) / d_i,   far_i = (its second plane − e_i) / d_i
    /// hit  iff  max(0, near_x, near_y, near_z) ≤ (1 + 3γ3) · min(t_max, far_x, far_y, far_z)
    /// ```
    /// The returned entry is `max(0, near_i)`. A zero direction component gives infinite
    /// crossings; where the origin lies on that slab's plane the product `0 · ∞` is NaN,
    /// and a NaN crossing is skipped, so the ray counts as inside that slab (a visit too
    /// many, never one too few).
    #[inline]
    #[must_use]
    pub fn entry(&self, aabb: &Aabb, t_max: f64) -> Option<f64> {
        self.entry_between(aabb.min.to_array(), aabb.max.to_array(), t_max)
    }

    /// [`BoxRay::entry`] for the box with corners `lo` and `hi`.
    #[inline(always)]
    #[must_use]
    pub fn entry_between(&self, lo: [f64; 3], hi: [f64; 3], t_max: f64) -> Option<f64> {
        let mut t0 = 0.0_f64;
        let mut t1 = t_max;
        for axis in 0..3 {
            let (first, second) = if self.negative[axis] {
                (hi[axis], lo[axis])
            } else {
                (lo[axis], hi[axis])
            };
            let near = (first - self.origin[axis]) * self.inverse[axis];
            let far = (second - self.origin[axis]) * self.inverse[axis];
            // Written as comparisons so that a NaN leaves the interval as it was.
            if near > t0 {
                t0 = near;
            }
            if far < t1 {
                t1 = far;
            }
        }
        (t0 <= t1 * FAR_WIDENING).then_some(t0)
    }
}

impl BoxRay {
    /// [`BoxRay::entry`] for two boxes at once, given as `corners[side][axis][box]`
    /// (`side` 0 the `min` corner, 1 the `max` corner) with `f32` coordinates: the layout
    /// of a BVH node. The same formula, computed for both boxes side by side.
    #[inline(always)]
    #[must_use]
    pub fn entry_pair(&self, corners: &[[[f32; 2]; 3]; 2], t_max: f64) -> [Option<f64>; 2] {
        let mut t0 = [0.0_f64; 2];
        let mut t1 = [t_max; 2];
        for axis in 0..3 {
            let first = &corners[self.first[axis]][axis];
            let second = &corners[1 - self.first[axis]][axis];
            let (o, inv) = (self.origin[axis], self.inverse[axis]);
            for b in 0..2 {
                let near = (f64::from(first[b]) - o) * inv;
                let far = (f64::from(second[b]) - o) * inv;
                t0[b] = if near > t0[b] { near } else { t0[b] };
                t1[b] = if far < t1[b] { far } else { t1[b] };
            }
        }
        [
            (t0[0] <= t1[0] * FAR_WIDENING).then_some(t0[0]),
            (t0[1] <= t1[1] * FAR_WIDENING).then_some(t0[1]),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::gamma;

    #[test]
    fn the_widening_is_gamma_3() {
        assert_eq!(GAMMA_3, gamma(3));
        assert!(FAR_WIDENING > 1.0 + 2.0 * gamma(3));
    }

    fn unit_box() -> Aabb {
        Aabb {
            min: Vec3::ZERO,
            max: Vec3::ONE,
        }
    }

    #[test]
    fn union_area_and_axis() {
        let a = Aabb::around([Vec3::ZERO, Vec3::new(2.0, 1.0, 3.0)]);
        assert_eq!(a.surface_area(), 2.0 * (2.0 + 3.0 + 6.0));
        assert_eq!(a.longest_axis(), 2);
        assert!(Aabb::EMPTY.is_empty());
        assert_eq!(Aabb::EMPTY.surface_area(), 0.0);
        assert_eq!(Aabb::EMPTY.union(a), a);
        assert_eq!(a.center(), Vec3::new(1.0, 0.5, 1.5));
    }

    #[test]
    fn rays_through_and_past_a_box() {
        let b = unit_box();
        let towards = |o: Vec3, d: Vec3| BoxRay::new(&Ray::new(o, d.normalize()));
        // Straight through the middle: enters at t = 1.
        let r = towards(Vec3::new(0.5, 0.5, -1.0), Vec3::Z);
        assert_eq!(r.entry(&b, f64::INFINITY), Some(1.0));
        // Too short to reach it.
        assert_eq!(r.entry(&b, 0.5), None);
        // Pointing away, and passing beside.
        assert_eq!(
            towards(Vec3::new(0.5, 0.5, -1.0), -Vec3::Z).entry(&b, f64::INFINITY),
            None
        );
        assert_eq!(
            towards(Vec3::new(1.5, 0.5, -1.0), Vec3::Z).entry(&b, f64::INFINITY),
            None
        );
        // From inside: entry 0.
        assert_eq!(
            towards(Vec3::splat(0.5), Vec3::new(1.0, 2.0, 3.0)).entry(&b, f64::INFINITY),
            Some(0.0)
        );
    }

    #[test]
    fn a_ray_in_a_face_plane_is_not_lost() {
        // The ray runs inside the plane x = 0 (direction component 0, 0·∞ = NaN).
        let r = BoxRay::new(&Ray::new(Vec3::new(0.0, 0.5, -1.0), Vec3::Z));
        assert_eq!(r.entry(&unit_box(), f64::INFINITY), Some(1.0));
        // And one beside the box in the same direction misses.
        let r = BoxRay::new(&Ray::new(Vec3::new(-1e-300, 0.5, -1.0), Vec3::Z));
        assert_eq!(r.entry(&unit_box(), f64::INFINITY), None);
    }

    /// Rays through a box's corner or along its edge, built from whole numbers so that the
    /// exact test calls each a hit (the ray touches the box at `t = k`): the computed
    /// crossings round either way, and the widening must keep every one of them a hit.
    #[test]
    fn rays_through_edges_and_corners_always_hit() {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut next = |n: i64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 33) as i64 % n
        };
        let mut unwidened_misses = 0;
        for _ in 0..20_000 {
            let origin = [0; 3].map(|_| (next(2001) - 1000) as f64);
            let direction = [0; 3].map(|_| {
                let c = next(199) - 99;
                (if c == 0 { 7 } else { c }) as f64
            });
            let k = (1 + next(1000)) as f64;
            let touch: [f64; 3] = std::array::from_fn(|i| origin[i] + k * direction[i]);
            // Each axis: the touching point at the box's min or max, or (one axis, for an
            // edge) strictly inside.
            let inside_axis = next(4);
            let mut min = [0.0; 3];
            let mut max = [0.0; 3];
            for axis in 0..3 {
                let size = (1 + next(50)) as f64;
                if inside_axis == axis as i64 {
                    min[axis] = touch[axis] - size;
                    max[axis] = touch[axis] + size;
                } else if next(2) == 0 {
                    (min[axis], max[axis]) = (touch[axis], touch[axis] + size);
                } else {
                    (min[axis], max[axis]) = (touch[axis] - size, touch[axis]);
                }
            }
            let b = Aabb {
                min: Vec3::from(min),
                max: Vec3::from(max),
            };
            let ray = Ray {
                origin: Vec3::from(origin),
                direction: Vec3::from(direction),
            };
            let r = BoxRay::new(&ray);
            assert!(
                r.entry(&b, f64::INFINITY).is_some(),
                "{ray:?} touching {b:?} at t = {k} missed"
            );
            // Without the widening some of these are lost (so the test can fail).
            let mut t0 = 0.0_f64;
            let mut t1 = f64::INFINITY;
            for axis in 0..3 {
                let (f, s) = if r.negative[axis] {
                    (max[axis], min[axis])
                } else {
                    (min[axis], max[axis])
                };
                t0 = t0.max((f - r.origin[axis]) * r.inverse[axis]);
                t1 = t1.min((s - r.origin[axis]) * r.inverse[axis]);
            }
            if t0 > t1 {
                unwidened_misses += 1;
            }
        }
        assert!(unwidened_misses > 100, "only {unwidened_misses} hard cases");
    }

    /// The two-box test of the BVH's nodes gives what the one-box test gives for each
    /// box, on random boxes and rays (through them, past them, from inside them).
    #[test]
    fn the_pair_test_is_the_single_test_twice() {
        let mut state = 99_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..5000 {
            let mut corners = [[[0.0f32; 2]; 3]; 2];
            let (low, high) = corners.split_at_mut(1);
            for (lo, hi) in low[0]
                .iter_mut()
                .flatten()
                .zip(high[0].iter_mut().flatten())
            {
                let (x, y) = (next() as f32, next() as f32);
                (*lo, *hi) = (x.min(y), x.max(y));
            }
            let from = Vec3::new(next(), next(), next()) * 3.0;
            let Some(d) = Vec3::new(next(), next(), next()).try_normalize() else {
                continue;
            };
            let ray = BoxRay::new(&Ray::new(from, d));
            let t_max = next().abs() * 5.0;
            let pair = ray.entry_pair(&corners, t_max);
            for b in 0..2 {
                let lo = [0, 1, 2].map(|a| f64::from(corners[0][a][b]));
                let hi = [0, 1, 2].map(|a| f64::from(corners[1][a][b]));
                assert_eq!(pair[b], ray.entry_between(lo, hi, t_max));
            }
        }
    }
}
