impl Refraction for MyStages {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        // Inside the object the normal points the way the ray goes: turn it to face the ray.
        let n = if d.dot(n) > 0.0 { -n } else { n };
        let i = -d;
        let eta_r = eta_i / eta_t;
        let cos_i = n.dot(i);
        // The radicand once, for both the test and the square root.
        let k = 1.0 - eta_r * eta_r * (1.0 - cos_i * cos_i);
        if k < 0.0 {
            return None; // total internal reflection
        }
        let t = (eta_r * cos_i - k.sqrt()) * n - eta_r * i;
        Some(t.normalize())
    }
}

whitted::reference_stages!(
    MyStages: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);
