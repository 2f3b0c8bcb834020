impl Recursion for MyStages {
    fn weights(&self, weight: f64, ks: f64, kt: f64) -> (f64, f64) {
        // A child's weight is its share of the pixel: Ws = Ks, Wt = Kt.
        (weight * ks, weight * kt)
    }

    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        il + ks * is + kt * it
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
    Refraction
);
