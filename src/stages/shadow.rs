//! Stage 4: shadows (slides 22-24). A point is lit by a light only if the shadow ray from
//! the point to the light reaches it.
//!
//! Transparent objects do not block a shadow ray; they filter it: each transparent surface
//! it crosses multiplies the light by that surface's `Kt` (a glass ball, crossed twice,
//! passes `Kt²`). The first opaque surface blocks it. This is the "partially transparent
//! objects with more computations" of slide 24, without bending the shadow ray.

use crate::geometry::{KernelChoice, SurfacePoint};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::light::{to_light, PointLight};
use crate::scene::Scene;
use crate::search::{Accel, Blocker, ObjectList, Traversal};
use crate::stages::kernels::Kernels;

/// The fraction of its length a shadow ray covers: it stops just short of the light, so
/// that nothing at the light's own position counts as a blocker.
pub const SHADOW_REACH: f64 = 1.0 - 1e-9;

/// The shadow ray from a surface point towards a light, and the `t` where it stops.
///
/// ```text
/// origin = p (offset off the surface towards the light),  d = L = normalize(light − origin)
/// t_max  = |light − origin| · (1 − 10⁻⁹)
/// ```
/// `None` if the point is at the light.
#[must_use]
pub fn shadow_ray(
    surface: &SurfacePoint,
    light: &PointLight,
    kernels: KernelChoice,
) -> Option<(Ray, f64)> {
    crate::with_kernels!(kernels, |k| shadow_ray_with(surface, light, k))
}

/// [`shadow_ray`] with kernels chosen at compile time.
#[inline]
#[must_use]
pub fn shadow_ray_with<K: Kernels>(
    surface: &SurfacePoint,
    light: &PointLight,
    kernels: &K,
) -> Option<(Ray, f64)> {
    let (towards, _) = to_light(surface.point, light)?;
    let origin = surface.spawn_origin_with(towards, kernels);
    let (direction, distance) = to_light(origin, light)?;
    debug_assert!(
        crate::ground::math::is_finite3(direction) && distance.is_finite(),
        "a shadow ray must be finite"
    );
    Some((Ray::new(origin, direction), distance * SHADOW_REACH))
}

/// What a shadow ray lets through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// 1 when nothing is in the way, 0 when an opaque object blocks, `Π Kt` in between.
    pub transmittance: f64,
    /// The opaque object that blocked the ray, if any.
    pub blocker: Option<usize>,
    /// Intersection tests spent.
    pub tests: u64,
}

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

/// `n · L` for a light direction: no shadow ray is needed when it is ≤ 0, because the light
/// is behind the surface (slide 24 says "negative"; at 0 the light grazes the surface and
/// adds nothing, so it is skipped too).
///
/// ```text
/// n · L
/// n · L ≤ 0: no shadow ray
/// ```
#[must_use]
pub fn faces_light(n: Vec3, l: Vec3) -> bool {
    n.dot(l) > 0.0
}
