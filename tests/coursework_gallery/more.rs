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

/// Never returns for a reflection at a middling angle, which only a scene's rays meet: the
/// time-out must name the pixel and the ray.
pub struct LoopsInAScene;
impl Reflection for LoopsInAScene {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        let mut r = d - 2.0 * d.dot(n) * n;
        // "Refine" a reflection between 53° and 73° from the normal until it settles: it
        // never does.
        while (0.3..0.6).contains(&r.dot(n)) {
            r = (r + 0.0 * n).normalize();
        }
        r
    }
}

whitted::reference_stages!(
    LoopsInAScene: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Refraction,
    Recursion
);
