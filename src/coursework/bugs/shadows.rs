//! Mistakes in the shadow rays (slide 24: a shadow ray only needs to know if something is hit;
//! partially transparent blockers are the project's addition, lesson 5).

use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::light::PointLight;
use crate::stages::shadow::Shadows;

/// A shadow ray that never stops: it goes on past its light, and what is behind the light
/// shades the point.
pub struct PastTheLight;
impl Shadows for PastTheLight {
    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        let v = light.position - origin;
        (v.length() > 0.0).then(|| (Ray::new(origin, v / v.length()), f64::INFINITY))
    }
}

crate::reference_stages!(
    PastTheLight: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);

/// Filters the light through a blocker by `1 − Kt`: opaque blockers let everything through,
/// clear glass almost nothing.
pub struct OneMinusKt;
impl Shadows for OneMinusKt {
    fn shadow_filter(&self, kt: f64) -> f64 {
        1.0 - kt
    }
}

crate::reference_stages!(
    OneMinusKt: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);

/// Shoots a shadow ray to every light, also to those behind the surface: a departure from
/// the lecture that changes no colour.
pub struct AlwaysShoots;
impl Shadows for AlwaysShoots {
    fn shoots_shadow_ray(&self, _n: Vec3, _l: Vec3) -> bool {
        true
    }
}

crate::reference_stages!(
    AlwaysShoots: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);
