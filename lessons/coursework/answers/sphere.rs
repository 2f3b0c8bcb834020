impl SphereIntersection for MyStages {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        // The lecture's coefficients, written out by components (slide 15); b is B / 2.
        let (fx, fy, fz) = (
            ray.origin.x - sphere.center.x,
            ray.origin.y - sphere.center.y,
            ray.origin.z - sphere.center.z,
        );
        let (xd, yd, zd) = (ray.direction.x, ray.direction.y, ray.direction.z);
        let r2 = sphere.radius * sphere.radius;
        let a = xd * xd + yd * yd + zd * zd;
        let b = xd * fx + yd * fy + zd * fz;
        let c = fx * fx + fy * fy + fz * fz - r2;
        // B² − 4AC = 4A (R² − |f − (b/A) d|²): the same number, without subtracting two
        // nearly equal ones when the sphere is small or far (lesson 10).
        let (px, py, pz) = (fx - b / a * xd, fy - b / a * yd, fz - b / a * zd);
        let delta = r2 - (px * px + py * py + pz * pz);
        if delta < 0.0 {
            return None; // B² − 4AC < 0: no intersection
        }
        // One root adds two numbers of the same sign; the other follows from t0 · t1 = C/A.
        let q = -(b + (a * delta).sqrt().copysign(b));
        let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
        let (near, far) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
        // A root closer to 0 than rounding can tell is the ray's own start point.
        let t_min = 4.0 * f64::EPSILON * (fx.abs() + fy.abs() + fz.abs() + sphere.radius);
        [near, far].into_iter().find(|&t| t > t_min && t < t_max)
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        (p - sphere.center) / sphere.radius
    }
}

impl Spawning for MyStages {
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        // Off the surface by twice the point's rounding error, on the side the ray leaves
        // on, so that it cannot meet the surface it starts on (no shadow acne).
        let n = surface.outward_normal;
        let side = if direction.dot(n) >= 0.0 { 1.0 } else { -1.0 };
        surface.point + side * 2.0 * n.abs().dot(surface.error) * n
    }
}

whitted::reference_stages!(
    MyStages: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);
