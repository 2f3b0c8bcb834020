impl Shading for MyStages {
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        ia * kd * color
    }

    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l);
        let diffuse = at.kd * at.color * n_dot_l.max(0.0);
        // Phong's highlight: L mirrored about n, compared with the way back to the viewer.
        let rl = 2.0 * n_dot_l * at.n - at.l;
        let rl_dot_v = rl.dot(at.v);
        let highlight = if at.specular > 0.0 && rl_dot_v > 0.0 {
            at.specular * rl_dot_v.powf(at.shininess)
        } else {
            0.0
        };
        at.reaching * (diffuse + Color::splat(highlight))
    }
}

whitted::reference_stages!(
    MyStages: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);
