//! The lecture's bounding spheres (slide 14): objects grouped with their neighbours, a
//! sphere around each group, and a group's objects tested only when the ray meets its
//! sphere. One level, as the lecture has it; the BVH ([`super::Bvh`]) is the same idea
//! nested.
//!
//! ```text
//! for each group g:  if the ray misses g's sphere: skip g
//!                    else: test every object of g
//! ```
//! A ray then costs `G` sphere tests plus the objects of the groups it meets. With `N`
//! objects in groups of `s`, that is `N/s + k·s` for `k` groups met, least at
//! `s = √(N/k)`; the groups here have about `√N` objects each. A group is formed by
//! cutting the objects in half along the longest side of the box of their centres until
//! each part is small enough: a mesh, a ring of cylinders or a cluster of balls ends up
//! in groups of neighbours, whatever order the scene lists them in. A group of a single
//! sphere gets no bounding sphere (it would be the sphere itself); a single object of any
//! other shape gets one, a cheap test in front of a dearer one.

use super::closest::{Closest, Shadow};
use super::{Accel, AccelChoice, Blocker, BuildInfo, Tally};
use crate::geometry::aabb::Aabb;
use crate::geometry::{Shape, ShapeHit};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::Scene;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// A group of objects and the sphere around them.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Group {
    /// Centre of the bounding sphere.
    center: Vec3,
    /// Its radius; 0 for a group tested without one (a single sphere).
    radius: f64,
    /// The group's objects: `members[start..start + count]`, in index order.
    start: u32,
    count: u32,
}

/// Bounding spheres around groups of neighbouring objects.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundingSpheres {
    /// In the order of their lowest object index.
    groups: Vec<Group>,
    members: Vec<u32>,
}

/// Does the ray `e + t·d` come within the sphere `(c, R)` for some `t` in `[0, t_max]`?
///
/// ```text
/// f = c − e,  b = f · d                         (t of the closest approach to c)
/// miss if  |f − b·d|² > R²   (the line passes farther than R from c)
///      or  b + R < 0          (the sphere is behind the ray)
///      or  b − R > t_max      (it starts beyond t_max)
/// ```
/// The distance is taken from `f − b·d` (Hearn and Baker's form, as the sphere test), not
/// from `|f|² − b²`, which cancels for a far sphere. The groups' radii include the
/// scene's slack, far more than this test's rounding, so no sphere the ray meets is
/// missed.
#[inline]
#[must_use]
pub fn ray_meets_sphere(ray: &Ray, center: Vec3, radius: f64, t_max: f64) -> bool {
    let f = center - ray.origin;
    let b = f.dot(ray.direction);
    let across = f - b * ray.direction;
    across.length_squared() <= radius * radius && b + radius >= 0.0 && b - radius <= t_max
}

impl BoundingSpheres {
    /// Groups `scene`'s objects and puts a sphere around each group.
    #[must_use]
    pub fn build(scene: &Scene) -> Self {
        let slack = super::slack(scene);
        let mut items: Vec<(Aabb, u32)> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| (o.shape.bounds(), u32::try_from(i).unwrap_or(u32::MAX)))
            .collect();
        let size = (items.len() as f64).sqrt().round().max(1.0) as usize;
        let mut parts = Vec::new();
        cut(&mut items, size, &mut parts);
        let mut spheres = Self {
            groups: Vec::with_capacity(parts.len()),
            members: Vec::with_capacity(items.len()),
        };
        let mut groups: Vec<Vec<u32>> = parts
            .into_iter()
            .map(|range| {
                let mut g: Vec<u32> = items[range].iter().map(|&(_, i)| i).collect();
                g.sort_unstable();
                g
            })
            .collect();
        groups.sort_unstable_by_key(|g| g[0]);
        for members in groups {
            let (center, radius) = if let [only] = members[..] {
                match &scene.objects[only as usize].shape {
                    Shape::Sphere(_) => (Vec3::ZERO, 0.0),
                    shape => enclosing(std::iter::once(shape), slack),
                }
            } else {
                enclosing(
                    members.iter().map(|&i| &scene.objects[i as usize].shape),
                    slack,
                )
            };
            spheres.groups.push(Group {
                center,
                radius,
                start: spheres.members.len() as u32,
                count: members.len() as u32,
            });
            spheres.members.extend(members);
        }
        spheres
    }

    /// What the build made.
    #[must_use]
    pub fn info(&self) -> BuildInfo {
        BuildInfo {
            accel: AccelChoice::Spheres,
            objects: self.members.len(),
            volumes: self.groups.iter().filter(|g| g.radius > 0.0).count(),
            leaves: self.groups.len(),
            depth: 1,
            bytes: std::mem::size_of::<Self>()
                + self.groups.len() * std::mem::size_of::<Group>()
                + self.members.len() * std::mem::size_of::<u32>(),
            seconds: 0.0,
        }
    }

    /// The bounding spheres, as `(centre, radius, objects)`, in the order they are tested
    /// (the groups without one left out).
    pub fn spheres(&self) -> impl Iterator<Item = (Vec3, f64, &[u32])> + '_ {
        self.groups
            .iter()
            .filter(|g| g.radius > 0.0)
            .map(|g| (g.center, g.radius, self.objects(g)))
    }

    fn objects(&self, group: &Group) -> &[u32] {
        &self.members[group.start as usize..(group.start + group.count) as usize]
    }
}

/// Cuts `items` in half along the longest side of their centres' box until each part has
/// at most `size` objects; pushes the parts' ranges.
fn cut(items: &mut [(Aabb, u32)], size: usize, parts: &mut Vec<std::ops::Range<usize>>) {
    fn go(
        items: &mut [(Aabb, u32)],
        at: usize,
        size: usize,
        parts: &mut Vec<std::ops::Range<usize>>,
    ) {
        if items.len() <= size {
            if !items.is_empty() {
                parts.push(at..at + items.len());
            }
            return;
        }
        let centers = Aabb::around(items.iter().map(|(b, _)| b.center()));
        let axis = centers.longest_axis();
        let half = items.len() / 2;
        items.select_nth_unstable_by(half, |a, b| {
            a.0.center()[axis]
                .total_cmp(&b.0.center()[axis])
                .then(a.1.cmp(&b.1))
        });
        let (left, right) = items.split_at_mut(half);
        go(left, at, size, parts);
        go(right, at + half, size, parts);
    }
    go(items, 0, size, parts);
}

/// A sphere holding every shape: centred on their box, reaching the farthest point of any
/// (a sphere's far side, or the farthest corner of another shape's box), plus `slack`.
///
/// ```text
/// c = centre of the shapes' box,   R = max over shapes of (|ci − c| + Ri  or  max |corner − c|) + slack
/// ```
fn enclosing<'a>(shapes: impl Iterator<Item = &'a Shape> + Clone, slack: f64) -> (Vec3, f64) {
    let center = shapes
        .clone()
        .fold(Aabb::EMPTY, |b, s| b.union(s.bounds()))
        .center();
    let reach = shapes
        .map(|shape| match shape {
            Shape::Sphere(s) => (s.center - center).length() + s.radius,
            other => {
                let b = other.bounds();
                let far = (b.min - center).abs().max((b.max - center).abs());
                far.length()
            }
        })
        .fold(0.0, f64::max);
    // The rounding of the sums above is far below the slack.
    (center, reach + slack)
}

impl Accel for BoundingSpheres {
    /// ```text
    /// skip group g if the ray misses its sphere: |f − (f · d) d| > R,  f = e − c
    /// tests = the objects of the groups whose sphere the ray meets
    /// ```
    /// A sphere that starts beyond the best hit so far is skipped too.
    fn closest_hit<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)> {
        let mut closest = Closest::default();
        for group in &self.groups {
            if group.radius > 0.0 {
                if !ray_meets_sphere(ray, group.center, group.radius, closest.limit()) {
                    cost.missed(1);
                    continue;
                }
                cost.node();
            }
            let objects = self.objects(group);
            cost.tests(objects.len() as u64);
            for &index in objects {
                closest.test(scene, kernels, ray, index);
            }
        }
        closest.finish(scene, kernels, ray, cost)
    }

    fn transmittance<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        blocker: Blocker,
        cost: &mut C,
    ) -> Transmission {
        let mut shadow = Shadow::new(blocker);
        for group in &self.groups {
            let objects = self.objects(group);
            // Groups come in the order of their lowest index: past the blocker, none matters.
            if objects[0] >= shadow.below() {
                break;
            }
            if group.radius > 0.0 {
                if !ray_meets_sphere(ray, group.center, group.radius, t_max) {
                    cost.missed(1);
                    continue;
                }
                cost.node();
            }
            for &index in objects {
                if index >= shadow.below() {
                    break;
                }
                shadow.test(scene, kernels, ray, t_max, index);
            }
        }
        shadow.finish(scene, kernels, ray, t_max, cost)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::testing::{rays, scattered};
    use crate::search::{Blocker, ObjectList, Traversal};
    use crate::stages::kernels::Robust;

    #[test]
    fn the_sphere_test_is_the_closest_approach() {
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        // Passing at distance 1 from the centre.
        assert!(ray_meets_sphere(
            &ray,
            Vec3::new(1.0, 0.0, 5.0),
            1.0,
            f64::INFINITY
        ));
        assert!(!ray_meets_sphere(
            &ray,
            Vec3::new(1.0, 0.0, 5.0),
            0.999,
            f64::INFINITY
        ));
        // Behind the ray, and beyond t_max.
        assert!(!ray_meets_sphere(
            &ray,
            Vec3::new(0.0, 0.0, -5.0),
            1.0,
            f64::INFINITY
        ));
        assert!(!ray_meets_sphere(&ray, Vec3::new(0.0, 0.0, 5.0), 1.0, 3.9));
        assert!(ray_meets_sphere(&ray, Vec3::new(0.0, 0.0, 5.0), 1.0, 4.1));
        // The origin inside.
        assert!(ray_meets_sphere(&ray, Vec3::new(0.0, 0.5, -0.5), 1.0, 0.1));
    }

    /// Points around both end circles of a cylinder or cone.
    fn rim(frame: &crate::geometry::cylinder::AxisFrame, h: f64, rb: f64, rt: f64) -> Vec<Vec3> {
        (0..72)
            .flat_map(|k| {
                let theta = f64::from(k * 5).to_radians();
                let (c, s) = (theta.cos(), theta.sin());
                [
                    frame.to_world(Vec3::new(rb * c, rb * s, 0.0)).0,
                    frame.to_world(Vec3::new(rt * c, rt * s, h)).0,
                ]
            })
            .collect()
    }

    /// About √N objects a group, each object in one group, and every point of every
    /// object inside its group's sphere.
    #[test]
    fn groups_of_neighbours_inside_their_spheres() {
        let scene = scattered(200, 3);
        let spheres = BoundingSpheres::build(&scene);
        let mut seen = vec![0; scene.objects.len()];
        for group in &spheres.groups {
            let objects = spheres.objects(group);
            assert!(objects.len() <= 25 && objects.windows(2).all(|w| w[0] < w[1]));
            for &i in objects {
                seen[i as usize] += 1;
                let points: Vec<Vec3> = match &scene.objects[i as usize].shape {
                    Shape::Sphere(s) => [
                        Vec3::X,
                        Vec3::NEG_X,
                        Vec3::Y,
                        Vec3::NEG_Y,
                        Vec3::Z,
                        Vec3::NEG_Z,
                    ]
                    .map(|d| s.center + s.radius * d)
                    .to_vec(),
                    Shape::Polygon(p) => p.vertices.clone(),
                    Shape::Triangle(t) => t.vertices.to_vec(),
                    Shape::Cylinder(c) => rim(&c.frame, c.height, c.radius, c.radius),
                    Shape::Cone(c) => rim(&c.frame, c.height, c.base_radius, c.top_radius),
                };
                if group.radius > 0.0 {
                    for p in points {
                        assert!((p - group.center).length() <= group.radius);
                    }
                }
            }
        }
        assert!(seen.iter().all(|&n| n == 1));
        let lowest: Vec<u32> = spheres
            .groups
            .iter()
            .map(|g| spheres.objects(g)[0])
            .collect();
        assert!(
            lowest.windows(2).all(|w| w[0] < w[1]),
            "groups by lowest index"
        );
        assert_eq!(spheres.info().leaves, spheres.groups.len());
    }

    #[test]
    fn the_spheres_find_what_the_list_finds_with_fewer_tests() {
        let scene = scattered(400, 13);
        let spheres = BoundingSpheres::build(&scene);
        let (mut list_tests, mut sphere_tests) = (Traversal::default(), Traversal::default());
        for ray in rays(1000, 9) {
            let expected = ObjectList.closest_hit(&scene, &Robust, &ray, &mut list_tests);
            assert_eq!(
                spheres.closest_hit(&scene, &Robust, &ray, &mut sphere_tests),
                expected
            );
            let l = ObjectList.transmittance(
                &scene,
                &Robust,
                &ray,
                25.0,
                Blocker::Lowest,
                &mut Traversal::default(),
            );
            let s = spheres.transmittance(
                &scene,
                &Robust,
                &ray,
                25.0,
                Blocker::Lowest,
                &mut Traversal::default(),
            );
            assert_eq!(
                s,
                Transmission {
                    tests: s.tests,
                    ..l
                }
            );
        }
        assert!(sphere_tests.tests * 3 < list_tests.tests);
        assert!(
            sphere_tests.missed > sphere_tests.nodes,
            "most spheres are missed"
        );
    }
}
