impl Shadows for MyStages {
    fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool {
        n.dot(l) > 0.0
    }

    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        let towards = light.position - origin;
        let distance = towards.length();
        if distance == 0.0 {
            return None;
        }
        // Up to the light, not through it.
        Some((Ray::new(origin, towards / distance), distance * (1.0 - 1e-9)))
    }

    fn shadow_filter(&self, kt: f64) -> f64 {
        // A surface lets Kt of the light through: none when it is opaque.
        kt
    }
}

whitted::reference_stages!(
    MyStages: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);
