//! Stage 4: shadows (slides 22-24). A point is lit by a light only if the shadow ray from
//! the point to the light reaches it.
//!
//! Transparent objects do not block a shadow ray; they filter it: each transparent surface
//! it crosses multiplies the light by that surface's `Kt` (a glass ball, crossed twice,
//! passes `Kt²`). The first opaque surface blocks it. This is the "partially transparent
//! objects with more computations" of slide 24, without bending the shadow ray.

use crate::ground::math::{is_finite3, Vec3};
use crate::ground::ray::Ray;
use crate::scene::light::{to_light, PointLight};

/// The fraction of its length a shadow ray covers: it stops just short of the light, so
/// that nothing at the light's own position counts as a blocker.
pub const SHADOW_REACH: f64 = 1.0 - 1e-9;

/// The shadow ray from `origin` towards a light, and the `t` where it stops.
///
/// ```text
/// d = L = normalize(light − origin),   t_max = |light − origin| · (1 − 10⁻⁹)
/// ```
/// `origin` is the hit point `p` moved off the surface towards the light, where the
/// kernels start a secondary ray ([`crate::stages::Spawning::spawn_origin`]).
/// `None` if the origin is at the light: there is nothing in between.
#[inline]
#[must_use]
pub fn shadow_ray_from(origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
    debug_assert!(is_finite3(origin), "spawned origin must be finite");
    let (direction, distance) = to_light(origin, light)?;
    debug_assert!(
        is_finite3(direction) && distance.is_finite(),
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

/// Shadow rays, a unit a course may replace (slides 22-24): whether a shadow ray is shot,
/// where it goes, and how what it crosses filters the light.
pub trait Shadows {
    /// Whether a shadow ray is shot towards a light in direction `l` from a point with the
    /// unit normal `n` facing the incoming ray (slide 24: not when the light is behind the
    /// surface).
    ///
    /// ```text
    /// shoot a shadow ray only if n · L > 0
    /// ```
    /// Reference: [`faces_light`].
    #[inline]
    fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool {
        faces_light(n, l)
    }

    /// The shadow ray from `origin` towards `light`, one for each light, and the `t` where
    /// it stops (slide 23:
    /// "we shoot a shadow ray from the point to every light source"). `origin` is where a
    /// secondary ray leaving the hit point towards the light starts
    /// ([`super::spawning::Spawning`]).
    ///
    /// ```text
    /// d = L = normalize(light − origin),   t_max = |light − origin| · (1 − 10⁻⁹)
    /// ```
    /// `None` when the origin is at the light: nothing is in between, and the light reaches
    /// the point whole. Reference: [`shadow_ray_from`].
    #[inline]
    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        shadow_ray_from(origin, light)
    }

    /// The share of the light that passes one crossing of a surface whose transmission
    /// coefficient is `kt` (slide 24: "you can include partially transparent objects with
    /// more computations").
    ///
    /// ```text
    /// S = Π Kt over the surfaces crossed in (0, t_max);  S = 0 at the first opaque one
    /// ```
    /// (addition: this project's filter, which does not bend the shadow ray.) Reference:
    /// `kt` itself.
    #[inline]
    fn shadow_filter(&self, kt: f64) -> f64 {
        kt
    }
}
