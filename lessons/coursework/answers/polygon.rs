impl PolygonIntersection for MyStages {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let (e, d) = (ray.origin, ray.direction);
        // The plane (slide 18): n = (p1 − p0) × (p2 − p0); none when d · n = 0.
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let d_dot_n = d.dot(n);
        if d_dot_n == 0.0 {
            return None;
        }
        let t = (p[0] - e).dot(n) / d_dot_n;
        // A t within rounding of 0 is the plane the ray starts on.
        let t_min = 1e-9 * (1.0 + e.abs().max_element());
        if !(t > t_min && t < t_max) {
            return None;
        }
        // Inside when on the inner side of every edge (slides 19-20); an edge counts as inside.
        let pt = e + t * d;
        let inside = (0..p.len()).all(|i| {
            let (pi, next) = (p[i], p[(i + 1) % p.len()]);
            let q = n.cross(next - pi);
            (pt - pi).dot(q) >= 0.0
        });
        inside.then(|| ShapeHit::at(t))
    }
}

whitted::reference_stages!(
    MyStages: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);
