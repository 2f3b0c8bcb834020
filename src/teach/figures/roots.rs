//! Slides 15-16 drawn: the ray `e + t d` and a sphere, in the plane that holds the ray and
//! the sphere's centre, with the quadratic's two roots marked on the ray: both ahead (the
//! nearer is the hit), one behind the ray's origin (a ray that starts inside keeps `t1`),
//! or none (the line passes farther than `R` from the centre).

use crate::geometry::sphere::{sphere_roots, Sphere, SphereQuadratic};
use crate::ground::ray::Ray;

use super::svg::{Canvas, BLUE, GREEN, GREY, INK, RED};

/// A panel's size in pixels.
const PANEL: (f64, f64) = (350.0, 290.0);

/// One case: a ray, a sphere, and what the tracer's formulas give for them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// The ray.
    pub ray: Ray,
    /// The sphere.
    pub sphere: Sphere,
    /// The lecture's `A`, `B`, `C`.
    pub quadratic: SphereQuadratic,
    /// `t0 ≤ t1`, from the tracer's stable roots; `None` when the ray misses.
    pub roots: Option<(f64, f64)>,
    /// Where the centre is in the ray's plane: `t` of its foot on the line, and its
    /// distance from the line.
    pub centre: (f64, f64),
}

impl Case {
    /// The case of `ray` and `sphere`.
    #[must_use]
    pub fn new(ray: Ray, sphere: Sphere) -> Self {
        let d = ray.direction;
        let f = sphere.center - ray.origin;
        let along = f.dot(d) / d.dot(d);
        Self {
            ray,
            sphere,
            quadratic: SphereQuadratic::new(&ray, &sphere),
            roots: sphere_roots(&ray, &sphere),
            centre: (along, (f - along * d).length()),
        }
    }
}

/// Four decimals, with a real minus sign.
fn num(x: f64) -> String {
    let s = format!("{x:.4}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        return s.trim_start_matches('-').to_string();
    }
    s.replace('-', "−")
}

/// One panel, its top-left corner at `left`.
fn panel(canvas: &mut Canvas, left: f64, case: &Case, title: &str) {
    canvas.title((left + 12.0, 22.0), title);
    let r = case.sphere.radius;
    let (tc, dc) = case.centre;
    // The world's extent along the ray, from the origin to past the sphere, fitted to the
    // panel with a margin.
    let t_lo = (tc - r).min(0.0) - 0.4 * r;
    let t_hi = (tc + r).max(0.0) + 0.6 * r;
    let axis = 150.0;
    // As large as fits: along the ray, and above the axis for the circle.
    // On the left, room for the label of a root behind the origin.
    let pad = (90.0, 20.0);
    let scale = ((PANEL.0 - pad.0 - pad.1) / (t_hi - t_lo)).min((axis - 40.0) / (dc + r));
    let x = |t: f64| left + pad.0 + (t - t_lo) * scale;
    let centre = (x(tc), axis - dc * scale);
    canvas.circle(centre, r * scale, GREY, false);
    canvas.circle(centre, 2.5, GREY, true);
    canvas.text((centre.0 + 6.0, centre.1 - 6.0), "c", GREY, "start");
    // The ray's line: behind the origin dashed, ahead an arrow.
    canvas.line((x(t_lo), axis), (x(0.0), axis), GREY, true);
    canvas.arrow((x(0.0), axis), (x(t_hi), axis), INK, false);
    canvas.circle((x(0.0), axis), 3.5, INK, true);
    canvas.text((x(0.0), axis + 44.0), "e (t = 0)", INK, "middle");
    canvas.text((x(t_hi) - 4.0, axis - 8.0), "d", INK, "end");
    let q = case.quadratic;
    let mut lines = vec![format!(
        "B = {},  C = {},  B² − 4C = {}",
        num(q.b),
        num(q.c),
        num(q.discriminant())
    )];
    match case.roots {
        Some((t0, t1)) => {
            // The hit is the smallest root ahead of the origin (slide 16).
            let hit = [t0, t1].into_iter().find(|&t| t > 0.0);
            // t0 labelled above and to its left, t1 below and to its right.
            for (name, t, at, anchor) in [
                ("t0", t0, (-6.0, -12.0), "end"),
                ("t1", t1, (6.0, 22.0), "start"),
            ] {
                let color = if hit == Some(t) { GREEN } else { RED };
                canvas.circle((x(t), axis), 5.0, color, true);
                let label = format!("{name} = {}", num(t));
                canvas.text((x(t) + at.0, axis + at.1), &label, color, anchor);
            }
            let verdict = if t0 > 0.0 {
                "both ahead: t0, the nearer, is the hit"
            } else if t1 > 0.0 {
                "t0 < 0 is behind e: t1 is the hit"
            } else {
                "both behind e: no hit"
            };
            lines.push(verdict.to_string());
        }
        None => {
            // The distance from the centre to the line, longer than R.
            canvas.line(centre, (x(tc), axis), RED, true);
            canvas.text(
                (x(tc) + 6.0, (centre.1 + axis) / 2.0),
                &format!("{} > R", num(dc)),
                RED,
                "start",
            );
            lines.push("B² − 4C < 0: no real root, a miss".to_string());
        }
    }
    canvas.text((left + 12.0, 250.0), &lines[0], BLUE, "start");
    canvas.text((left + 12.0, 270.0), &lines[1], INK, "start");
}

/// The figure of lesson 2's ball (`c = (0, 0, 0)`, `R = 1`): the viewing ray of pixel
/// `(80, 60)` from the eye `(0, 0, −5)`, a ray that starts inside the ball, and one that
/// passes above it.
#[must_use]
pub fn figure(sphere: Sphere, hit: Ray, inside: Ray, miss: Ray) -> String {
    let mut canvas = Canvas::new(
        (3.0 * PANEL.0) as u32,
        PANEL.1 as u32,
        "Slides 15-16: the roots of the ray-sphere quadratic, on the ray",
    );
    let cases = [
        (hit, "from the eye: two roots ahead"),
        (inside, "from inside: one root behind"),
        (miss, "passing by: no root"),
    ];
    for (k, (ray, title)) in cases.into_iter().enumerate() {
        panel(
            &mut canvas,
            k as f64 * PANEL.0,
            &Case::new(ray, sphere),
            title,
        );
    }
    canvas.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;

    fn ball() -> Sphere {
        Sphere {
            center: Vec3::ZERO,
            radius: 1.0,
        }
    }

    /// The roots drawn are where the ray is `R` from the centre, worked out from the
    /// centre's foot on the line (Pythagoras), apart from the quadratic.
    #[test]
    fn the_roots_are_where_the_ray_meets_the_circle() {
        let ray = Ray::new(
            Vec3::new(0.0, 0.0, -5.0),
            Vec3::new(0.0, 0.15, 1.0).normalize(),
        );
        let case = Case::new(ray, ball());
        let (tc, dc) = case.centre;
        let half = (1.0 - dc * dc).sqrt();
        let (t0, t1) = case.roots.unwrap();
        assert!((t0 - (tc - half)).abs() < 1e-12 && (t1 - (tc + half)).abs() < 1e-12);
        let inside = Case::new(Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Z), ball());
        let (t0, t1) = inside.roots.unwrap();
        assert!((t0 + 0.75f64.sqrt()).abs() < 1e-12 && (t1 - 0.75f64.sqrt()).abs() < 1e-12);
        let miss = Case::new(Ray::new(Vec3::new(0.0, 1.2, -5.0), Vec3::Z), ball());
        assert!(miss.roots.is_none() && miss.quadratic.discriminant() < 0.0);
        assert!((miss.centre.1 - 1.2).abs() < 1e-12);
    }

    #[test]
    fn the_figure_marks_each_root_kept_or_rejected() {
        let svg = figure(
            ball(),
            Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z),
            Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Z),
            Ray::new(Vec3::new(0.0, 1.2, -5.0), Vec3::Z),
        );
        assert!(svg.contains(">t0 = 4.0000</text>"), "{svg}");
        assert!(
            svg.contains(&format!("fill=\"{RED}\" text-anchor=\"end\">t0 = −0.8660")),
            "{svg}"
        );
        assert!(svg.contains(">1.2000 &gt; R</text>"), "{svg}");
        assert!(
            svg.contains("B = −10.0000,  C = 24.0000,  B² − 4C = 4.0000"),
            "{svg}"
        );
    }
}
