impl Reflection for MyStages {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        d - 2.0 * d.dot(n) * n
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
    Refraction,
    Recursion
);
