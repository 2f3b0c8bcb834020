//! Finding what a ray hits: the closest hit of a viewing, reflection or refraction ray, and
//! what a shadow ray lets through, behind one trait, [`Accel`].
//!
//! The lecture's algorithm tests the ray against every object and keeps the closest hit
//! (slide 12: "compute the intersection point of the ray with all surfaces; select the
//! intersection point P closest to start"); [`ObjectList`] does exactly that. Intersection
//! is the core cost of ray tracing (slide 13), and an accelerator answers the same two
//! questions while testing fewer objects: [`BoundingSpheres`] (the lecture's bounding
//! spheres, slide 14: a group's objects are tested only when the ray hits the sphere
//! around the group) and [`Bvh`] (a hierarchy of boxes, each holding two smaller ones).
//!
//! Every accelerator gives the same answers as the list, to the bit: the same closest hit
//! (ties and near-ties in `t` settled by the list's own comparisons, see [`closest`]), the same shadow transmittance (the product of the `Kt`
//! taken in the list's order) and the same blocker (the lowest-numbered opaque object in
//! the way). So `--accel` changes the time, never the picture.
//!
//! The tracer is generic over its accelerator, as it is over its kernels and its recorder.

pub mod bvh;
pub mod closest;

mod list;
pub mod spheres;

pub use bvh::Bvh;
pub use list::ObjectList;
pub use spheres::BoundingSpheres;

use serde::Serialize;

use crate::geometry::ShapeHit;
use crate::ground::ray::Ray;
use crate::scene::Scene;
use crate::stages::choice::KernelChoice;
use crate::stages::shadow::Transmission;
use crate::stages::Stages;

/// What a search cost: the work the statistics, the ray tree and `explain` report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Traversal {
    /// Ray-object intersection tests run.
    pub tests: u64,
    /// Nodes of the acceleration structure visited: boxes of the BVH or bounding spheres
    /// whose contents were looked at (0 for the list).
    pub nodes: u64,
    /// Bounding volumes tested and found to be missed (their contents skipped).
    pub missed: u64,
}

/// Where a search reports its work. [`Traversal`] counts it; [`NoTally`] does nothing and
/// compiles to nothing, so a plain render pays no counting.
pub trait Tally {
    /// `count` ray-object tests were run.
    fn tests(&mut self, count: u64);
    /// A node was visited.
    fn node(&mut self);
    /// `count` bounding volumes were found to be missed.
    fn missed(&mut self, count: u64);
}

impl Tally for Traversal {
    #[inline(always)]
    fn tests(&mut self, count: u64) {
        self.tests += count;
    }
    #[inline(always)]
    fn node(&mut self) {
        self.nodes += 1;
    }
    #[inline(always)]
    fn missed(&mut self, count: u64) {
        self.missed += count;
    }
}

/// The tally that counts nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTally;

impl Tally for NoTally {
    #[inline(always)]
    fn tests(&mut self, _count: u64) {}
    #[inline(always)]
    fn node(&mut self) {}
    #[inline(always)]
    fn missed(&mut self, _count: u64) {}
}

/// The two questions a tracer asks about a ray.
///
/// An accelerator relies on one property of the kernels: an intersection test's answer
/// does not depend on `t_max` other than through the cut-off (a hit well inside `t_max`
/// is the same hit for any larger `t_max`; a hit well beyond it is `None`). Every kernel
/// shipped has it.
pub trait Accel: Sync {
    /// The closest object the ray hits in `(0, ∞)`: its index in `scene.objects` and where.
    /// Ties in `t` are settled as the list settles them (the lower index, for spheres).
    fn closest_hit<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)>;

    /// What a shadow ray lets through up to `t_max` (see [`transmittance`]):
    /// `Π Kt` over the transparent surfaces it crosses, 0 at an opaque one; `blocker` says
    /// which opaque object to name when several are in the way.
    fn transmittance<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        blocker: Blocker,
        cost: &mut C,
    ) -> Transmission;
}

/// Which opaque object a shadow search names when several are in the way. The light that
/// passes is 0 either way; only the name differs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Blocker {
    /// The first one the search meets: it stops there (a plain render needs no more).
    Any,
    /// The lowest-numbered one: the one the list, testing in index order, stops at (what
    /// the ray tree and `explain` show).
    #[default]
    Lowest,
}

/// Which search the tracer uses (`--accel`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum AccelChoice {
    /// The lecture's loop over every object ([`ObjectList`]).
    None,
    /// A bounding sphere around each group of neighbouring objects, one level
    /// ([`BoundingSpheres`]).
    Spheres,
    /// A bounding volume hierarchy of boxes, built by the surface area heuristic ([`Bvh`]).
    #[default]
    Bvh,
}

impl AccelChoice {
    /// Every choice, from the lecture's loop to the hierarchy.
    pub const ALL: [Self; 3] = [Self::None, Self::Spheres, Self::Bvh];

    /// The name on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Spheres => "spheres",
            Self::Bvh => "bvh",
        }
    }
}

/// What building an accelerator made, and what it cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct BuildInfo {
    /// The accelerator built.
    pub accel: AccelChoice,
    /// Objects in the scene.
    pub objects: usize,
    /// Bounding volumes: boxes of the BVH (leaves included), or bounding spheres.
    pub volumes: usize,
    /// Leaves of the BVH, or groups with a bounding sphere.
    pub leaves: usize,
    /// Levels of the BVH below its root box (1 for the bounding spheres, 0 for the list).
    pub depth: usize,
    /// Memory the structure takes, in bytes.
    pub bytes: usize,
    /// Time the build took, in seconds.
    pub seconds: f64,
}

/// An accelerator of any kind, built for one scene: what the tracer holds.
#[derive(Clone, Debug)]
pub enum Accelerator {
    /// The lecture's loop.
    List,
    /// Bounding spheres.
    Spheres(BoundingSpheres),
    /// A BVH.
    Bvh(Bvh),
}

impl Accelerator {
    /// Builds `choice` for `scene`, calling `progress(done, total)` now and then while it
    /// sorts the objects into the structure.
    #[must_use]
    pub fn build(
        scene: &Scene,
        choice: AccelChoice,
        progress: &mut dyn FnMut(usize, usize),
    ) -> (Self, BuildInfo) {
        let started = std::time::Instant::now();
        let (accel, mut info) = match choice {
            AccelChoice::None => (
                Self::List,
                BuildInfo {
                    accel: choice,
                    objects: scene.objects.len(),
                    ..BuildInfo::default()
                },
            ),
            AccelChoice::Spheres => {
                let s = BoundingSpheres::build(scene);
                let info = s.info();
                (Self::Spheres(s), info)
            }
            AccelChoice::Bvh => {
                let b = Bvh::build(scene, progress);
                let info = b.info();
                (Self::Bvh(b), info)
            }
        };
        info.seconds = started.elapsed().as_secs_f64();
        (accel, info)
    }
}

impl Accel for Accelerator {
    #[inline]
    fn closest_hit<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        cost: &mut C,
    ) -> Option<(usize, ShapeHit)> {
        match self {
            Self::List => ObjectList.closest_hit(scene, kernels, ray, cost),
            Self::Spheres(s) => s.closest_hit(scene, kernels, ray, cost),
            Self::Bvh(b) => b.closest_hit(scene, kernels, ray, cost),
        }
    }

    #[inline]
    fn transmittance<K: Stages, C: Tally>(
        &self,
        scene: &Scene,
        kernels: &K,
        ray: &Ray,
        t_max: f64,
        blocker: Blocker,
        cost: &mut C,
    ) -> Transmission {
        match self {
            Self::List => ObjectList.transmittance(scene, kernels, ray, t_max, blocker, cost),
            Self::Spheres(s) => s.transmittance(scene, kernels, ray, t_max, blocker, cost),
            Self::Bvh(b) => b.transmittance(scene, kernels, ray, t_max, blocker, cost),
        }
    }
}

/// How far every bounding volume reaches past the objects it holds, for a scene: `2⁻²⁰`
/// of the scene's size (the largest coordinate of any object or of the eye).
///
/// ```text
/// slack = 2⁻²⁰ · max(|coordinate| of every object's box, |e|)
/// ```
/// The exact test of a bounding volume would be enough for the exact intersection tests;
/// the kernels round, and a kernel may report a hit a rounding error outside the object
/// (a ray grazing a sphere where it touches its box; the single-precision kernels, whose
/// rays and objects are rounded to `f32`, about `2⁻²⁴` of the coordinates off). The slack
/// keeps such hits inside the volume, so the accelerated search finds every hit the list
/// finds.
#[must_use]
pub fn slack(scene: &Scene) -> f64 {
    let eye = scene.camera.eye.abs().max_element();
    let objects = scene
        .objects
        .iter()
        .map(|o| o.shape.bounds().magnitude())
        .fold(0.0, f64::max);
    objects.max(eye) * SLACK_FRACTION
}

/// The slack as a fraction of the scene's size (see [`slack`]).
pub const SLACK_FRACTION: f64 = 1.0 / (1u64 << 20) as f64;

/// The light that passes along `ray` up to `t_max` (see the module documentation), each
/// object tested in turn ([`ObjectList`]).
///
/// ```text
/// S = Π Kt over the surfaces crossed in (0, t_max);  S = 0 at the first opaque one
/// ```
/// (addition: this project's filter; slide 24 only says that partially transparent objects
/// take "more computations").
/// Stops at the first opaque surface: a shadow ray only needs to know whether something is
/// hit, not which hit is closest (slide 24).
#[must_use]
pub fn transmittance(scene: &Scene, ray: &Ray, t_max: f64, kernels: KernelChoice) -> Transmission {
    crate::with_kernels!(kernels, |k| ObjectList.transmittance(
        scene,
        k,
        ray,
        t_max,
        Blocker::Lowest,
        &mut Traversal::default()
    ))
}

#[cfg(test)]
pub(crate) mod testing {
    //! Scenes for the accelerators' unit tests.

    use crate::ground::math::Vec3;
    use crate::scene::Scene;

    /// A scene of `n` spheres and `n` polygon triangles scattered by a fixed seed, with
    /// `n/2` cylinders, cones and triangles among them, some of them glass, seen by a camera outside them all.
    pub fn scattered(n: usize, seed: u64) -> Scene {
        let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut objects = Vec::new();
        for i in 0..n {
            let c = Vec3::new(
                next() * 10.0 - 5.0,
                next() * 10.0 - 5.0,
                next() * 10.0 - 5.0,
            );
            let material = if i % 5 == 0 { "glass" } else { "paint" };
            objects.push(format!(
                r#"{{"sphere": {{"center": [{}, {}, {}], "radius": {}}}, "material": "{material}"}}"#,
                c.x,
                c.y,
                c.z,
                0.05 + next() * 0.6
            ));
            let p = |next: &mut dyn FnMut() -> f64| {
                format!(
                    "[{}, {}, {}]",
                    c.x + next() * 2.0 - 1.0,
                    c.y + next() * 2.0 - 1.0,
                    c.z + next() * 2.0 - 1.0
                )
            };
            let (a, b, d) = (p(&mut next), p(&mut next), p(&mut next));
            objects.push(format!(
                r#"{{"polygon": {{"vertices": [{a}, {b}, {d}]}}, "material": "paint"}}"#
            ));
            // Every other centre also gets a cylinder, a cone or a triangle.
            let (a, b, d) = (p(&mut next), p(&mut next), p(&mut next));
            let r = 0.05 + next() * 0.3;
            match i % 6 {
                1 => objects.push(format!(
                    r#"{{"cylinder": {{"base": {a}, "top": {b}, "radius": {r}}}, "material": "paint"}}"#
                )),
                3 => objects.push(format!(
                    r#"{{"cone": {{"base": {a}, "base_radius": {r}, "top": {b}, "top_radius": {}}}, "material": "glass"}}"#,
                    r * 0.3
                )),
                5 => objects.push(format!(
                    r#"{{"triangle": {{"vertices": [{a}, {b}, {d}]}}, "material": "paint"}}"#
                )),
                _ => {}
            }
        }
        let text = format!(
            r#"{{"camera": {{"eye": [0, 1, -30], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40, "width": 16, "height": 16}},
  "lights": [{{"position": [20, 30, -20], "color": [1, 1, 1]}}],
  "materials": {{"paint": {{"color": [1, 0.5, 0.2], "kd": 0.8}}, "glass": {{"color": [1, 1, 1], "kd": 0.1, "kt": 0.7, "ior": 1.4}}}},
  "objects": [{}]}}"#,
            objects.join(",\n")
        );
        crate::scene::parse(&text, std::path::Path::new("scattered.json"))
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// Rays from points around the scene towards points in it, by a fixed seed.
    pub fn rays(count: usize, seed: u64) -> Vec<crate::ground::ray::Ray> {
        let mut state = seed.wrapping_mul(0x2545_f491_4f6c_dd1d) | 1;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..count)
            .filter_map(|_| {
                let from = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 30.0;
                let to = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 8.0;
                (to - from)
                    .try_normalize()
                    .map(|d| crate::ground::ray::Ray::new(from, d))
            })
            .collect()
    }
}
