//! Slides 19-20 drawn: a convex polygon in its own plane, seen from its front, each edge
//! with its inward perpendicular `qi = np × (pi+1 − pi)`, and the points `pt` where rays
//! meet the plane, with the sign of `(pt − pi) · qi` for every edge: a point is inside
//! when no sign is negative.

use crate::geometry::polygon::Polygon;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

use super::svg::{Canvas, BLUE, GREEN, GREY, INK, RED};

/// The figure's size in pixels.
const SIZE: (f64, f64) = (620.0, 425.0);

/// Where a ray meets the polygon's plane, and the edge tests there.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeTests {
    /// `pt = e + t d`, `t = ((p0 − e) · np) / (d · np)`; `None` when `d · np = 0`.
    pub pt: Option<Vec3>,
    /// `(pt − pi) · qi` for each edge `i`.
    pub signs: Vec<f64>,
}

/// `qi = np × (pi+1 − pi)`, for each edge of `polygon`.
fn perpendiculars(polygon: &Polygon) -> Vec<Vec3> {
    let np = polygon.lecture_normal();
    let p = &polygon.vertices;
    (0..p.len())
        .map(|i| np.cross(p[(i + 1) % p.len()] - p[i]))
        .collect()
}

impl EdgeTests {
    /// The lecture's test of `ray` against `polygon` (slides 18-20).
    #[must_use]
    pub fn new(ray: &Ray, polygon: &Polygon) -> Self {
        let np = polygon.lecture_normal();
        let p = &polygon.vertices;
        let dn = ray.direction.dot(np);
        let pt = (dn != 0.0).then(|| {
            let t = (p[0] - ray.origin).dot(np) / dn;
            ray.origin + t * ray.direction
        });
        let signs = pt.map_or_else(Vec::new, |pt| {
            perpendiculars(polygon)
                .iter()
                .zip(p)
                .map(|(q, pi)| (pt - *pi).dot(*q))
                .collect()
        });
        Self { pt, signs }
    }

    /// True when every edge test is non-negative.
    #[must_use]
    pub fn inside(&self) -> bool {
        self.pt.is_some() && self.signs.iter().all(|&s| s >= 0.0)
    }
}

/// Four decimals, with a real minus sign.
fn num(x: f64) -> String {
    format!("{x:.4}").replace('-', "−")
}

/// The polygon's plane as drawn: a point of it, to the picture's pixels.
struct View {
    /// The plane's own frame, seen from its front: a point, `right` and `up`.
    origin: Vec3,
    right: Vec3,
    up: Vec3,
    /// Where `origin` goes in the picture, and pixels per unit.
    centre: (f64, f64),
    scale: f64,
}

impl View {
    fn at(&self, q: Vec3) -> (f64, f64) {
        let d = q - self.origin;
        (
            self.centre.0 + d.dot(self.right) * self.scale,
            self.centre.1 - d.dot(self.up) * self.scale,
        )
    }
}

/// The edges, their `qi` and the points of `tests`, in `view`.
fn draw(c: &mut Canvas, view: &View, polygon: &Polygon, tests: &[(String, EdgeTests)]) {
    let p = &polygon.vertices;
    let centroid = p.iter().copied().sum::<Vec3>() / p.len() as f64;
    let px = 1.0 / view.scale;
    for (i, q) in perpendiculars(polygon).iter().enumerate() {
        let (a, b) = (p[i], p[(i + 1) % p.len()]);
        c.line(view.at(a), view.at(b), INK, false);
        // The vertex's name, pushed away from the centre.
        let out = (a - centroid).normalize() * (18.0 * px);
        c.text(view.at(a + out), &format!("p{i}"), INK, "middle");
        // qi at the edge's middle, 28 pixels long.
        let mid = (a + b) / 2.0;
        c.arrow(
            view.at(mid),
            view.at(mid + q.normalize() * (28.0 * px)),
            BLUE,
            false,
        );
        let label = mid + q.normalize() * (42.0 * px);
        c.text(view.at(label), &format!("q{i}"), BLUE, "middle");
    }
    for (name, t) in tests {
        let Some(pt) = t.pt else { continue };
        let color = if t.inside() { GREEN } else { RED };
        for (i, &s) in t.signs.iter().enumerate() {
            if s < 0.0 {
                c.line(view.at(p[i]), view.at(pt), GREY, true);
            }
        }
        let spot = view.at(pt);
        c.circle(spot, 4.0, color, true);
        // A point inside is named below itself, clear of the edges' qi.
        let below = if t.inside() { 20.0 } else { -6.0 };
        c.text((spot.0 + 8.0, spot.1 + below), name, color, "start");
    }
}

/// The figure of `polygon` with the points of `rays`, each named (`pixel (103, 15)`): the
/// whole polygon on the left, and on the right the neighbourhood of `p0`, eight times as
/// large. The plane is seen from its front, `up` the world's `y` laid into the plane.
#[must_use]
pub fn figure(polygon: &Polygon, rays: &[(String, Ray)]) -> String {
    let mut c = Canvas::new(
        SIZE.0 as u32,
        SIZE.1 as u32,
        "Slides 19-20: the edge tests of a convex polygon",
    );
    c.title(
        (12.0, 22.0),
        "the polygon's plane, seen from its front: inside when every (pt − pi) · qi ≥ 0",
    );
    let p = &polygon.vertices;
    let n = polygon.lecture_normal().normalize();
    let up = (Vec3::Y - Vec3::Y.dot(n) * n).normalize();
    let right = up.cross(n);
    let tests: Vec<(String, EdgeTests)> = rays
        .iter()
        .map(|(name, ray)| (name.clone(), EdgeTests::new(ray, polygon)))
        .collect();
    let centroid = p.iter().copied().sum::<Vec3>() / p.len() as f64;
    let whole = View {
        origin: centroid,
        right,
        up,
        centre: (160.0, 175.0),
        scale: 80.0,
    };
    draw(&mut c, &whole, polygon, &tests);
    let corner = (330.0, 40.0);
    let size = (270.0, 250.0);
    c.begin_clip("near-p0", corner, size);
    let near = View {
        origin: p[0],
        centre: (corner.0 + size.0 / 2.0, corner.1 + size.1 / 2.0 + 30.0),
        scale: 640.0,
        ..whole
    };
    draw(&mut c, &near, polygon, &tests);
    c.end_clip();
    c.text(
        (corner.0 + 6.0, corner.1 + size.1 + 16.0),
        "around p0, eight times as large",
        GREY,
        "start",
    );
    let mut y = 335.0;
    for (name, t) in &tests {
        let color = if t.inside() { GREEN } else { RED };
        let signs: Vec<String> = t
            .signs
            .iter()
            .enumerate()
            .map(|(i, &s)| format!("(pt − p{i}) · q{i} = {}", num(s)))
            .collect();
        let verdict = if t.inside() { "inside" } else { "outside" };
        c.text(
            (12.0, y),
            &format!("{name}: {}: {verdict}", signs.join(", ")),
            color,
            "start",
        );
        y += 20.0;
    }
    c.text(
        (12.0, y + 6.0),
        "dashed: from pi to a point outside edge i; one negative sign is enough",
        GREY,
        "start",
    );
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> Polygon {
        Polygon::new(
            vec![
                Vec3::new(-0.7, 1.3, 0.0),
                Vec3::new(0.8, -1.0, 0.0),
                Vec3::new(-2.2, -1.0, 0.5),
            ],
            None,
        )
        .unwrap()
    }

    /// The centroid is inside every edge; a point beyond vertex p0, away from the centroid,
    /// is outside the two edges that meet at p0 (0 and 2) and inside the third.
    #[test]
    fn a_point_beyond_a_vertex_fails_the_two_edges_that_meet_there() {
        let tri = triangle();
        let p = &tri.vertices;
        let centroid = (p[0] + p[1] + p[2]) / 3.0;
        let normal = tri.lecture_normal();
        let through = |q: Vec3| Ray::new(q - normal, normal.normalize());
        assert!(EdgeTests::new(&through(centroid), &tri).inside());
        let beyond = p[0] + 0.2 * (p[0] - centroid);
        let tests = EdgeTests::new(&through(beyond), &tri);
        assert!(!tests.inside());
        assert!(tests.signs[0] < 0.0 && tests.signs[1] > 0.0 && tests.signs[2] < 0.0);
        assert!((tests.pt.unwrap() - beyond).length() < 1e-12);
        let svg = figure(&tri, &[("beyond p0".to_string(), through(beyond))]);
        assert!(
            svg.contains("fill=\"#c0392b\" text-anchor=\"start\">beyond p0: (pt − p0) · q0 = −")
        );
    }
}
