//! More stages with a mistake, each built as a student builds theirs (in debug, with the
//! library's constructors).

use whitted::coursework::prelude::*;

/// Builds its shadow ray with `Ray::new` towards the light, but without normalising the
/// direction: the guard must name the direction, not the library panic on it.
pub struct ShadowNotUnit;
impl Shadows for ShadowNotUnit {
    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        let to_light = light.position - origin;
        let distance = to_light.length();
        (distance > 0.0).then(|| (Ray::new(origin, to_light), distance * (1.0 - 1e-9)))
    }
}

whitted::reference_stages!(
    ShadowNotUnit: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);
