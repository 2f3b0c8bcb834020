//! Lesson 1's camera seen from above: the eye, `forward`, the image plane one unit ahead,
//! the viewing rays of the leftmost and rightmost pixel of the middle row, and the world's
//! axes, so that the picture shows what trips students: the image's right is the world's
//! `−x` when the camera looks along `+z` with `y` up.

use crate::ground::ray::Ray;
use crate::scene::camera::Camera;

use super::svg::{Canvas, BLUE, GREEN, GREY, INK, RED};

/// The figure's size in pixels.
const SIZE: (f64, f64) = (640.0, 400.0);

/// The two viewing rays drawn: the leftmost and the rightmost pixel of the middle row,
/// through their centres.
#[must_use]
pub fn edge_rays(camera: &Camera) -> [(u32, u32, Ray); 2] {
    let row = camera.height / 2;
    let last = camera.width.saturating_sub(1);
    let ray = |x: u32| camera.viewing_ray(f64::from(x) + 0.5, f64::from(row) + 0.5);
    [(0, row, ray(0)), (last, row, ray(last))]
}

/// Four decimals, with a real minus sign and an explicit plus; `0` for what rounds to zero.
fn signed(x: f64) -> String {
    if x.abs() < 5e-5 {
        return "0".to_string();
    }
    format!("{x:+.4}").replace('-', "−")
}

/// The figure for `camera`, drawn in the plane `y = eye.y`, seen from above (`+y` towards
/// the reader): world `z` up the page, so world `+x` points to the page's left.
#[must_use]
pub fn figure(camera: &Camera) -> String {
    let mut c = Canvas::new(
        SIZE.0 as u32,
        SIZE.1 as u32,
        "Lesson 1: the camera seen from above",
    );
    let e = camera.eye;
    let scale = 45.0;
    // The eye near the bottom, the page's right the world's −x.
    let origin = (SIZE.0 / 2.0, SIZE.1 - 70.0);
    let at = |x: f64, z: f64| (origin.0 - (x - e.x) * scale, origin.1 - (z - e.z) * scale);
    c.title(
        (12.0, 22.0),
        "seen from above (+y towards you): the image's right is −x",
    );
    // The world's axes, at the page's bottom-left.
    let axes = (70.0, SIZE.1 - 50.0);
    c.arrow(axes, (axes.0 - 50.0, axes.1), INK, false);
    c.text((axes.0 - 56.0, axes.1 + 4.0), "+x", INK, "end");
    c.arrow(axes, (axes.0, axes.1 - 50.0), INK, false);
    c.text((axes.0, axes.1 - 56.0), "+z", INK, "middle");
    c.circle(axes, 4.0, INK, false);
    c.text(
        (axes.0 + 8.0, axes.1 + 16.0),
        "+y (up, towards you)",
        INK,
        "start",
    );
    // The image plane, one unit ahead, as wide as the field of view makes it.
    let half = (camera.fov_deg.to_radians() / 2.0).tan() * f64::from(camera.width)
        / f64::from(camera.height);
    let p = e + camera.forward;
    let left_end = p - half * camera.right;
    let right_end = p + half * camera.right;
    c.line(
        at(left_end.x, left_end.z),
        at(right_end.x, right_end.z),
        GREY,
        false,
    );
    c.text(
        (at(right_end.x, right_end.z).0 + 8.0, at(p.x, p.z).1 + 4.0),
        "image plane",
        GREY,
        "start",
    );
    c.arrow(at(e.x, e.z), at(p.x, p.z), BLUE, false);
    c.text(
        (at(p.x, p.z).0 + 6.0, at(p.x, p.z).1 + 26.0),
        "forward",
        BLUE,
        "start",
    );
    let r = e + camera.right;
    c.arrow(at(e.x, e.z), at(r.x, r.z), BLUE, false);
    c.text(
        (at(r.x, r.z).0 + 6.0, at(r.x, r.z).1 + 4.0),
        &format!(
            "right = ({}, {}, {})",
            signed(camera.right.x),
            signed(camera.right.y),
            signed(camera.right.z)
        ),
        BLUE,
        "start",
    );
    c.circle(at(e.x, e.z), 4.0, INK, true);
    c.text((at(e.x, e.z).0, at(e.x, e.z).1 + 22.0), "e", INK, "middle");
    // The two rays, to 5.5 units.
    for (k, (x, y, ray)) in edge_rays(camera).into_iter().enumerate() {
        let end = ray.origin + 5.5 * ray.direction;
        let color = if k == 0 { GREEN } else { RED };
        c.arrow(at(e.x, e.z), at(end.x, end.z), color, false);
        let side = if k == 0 { "left" } else { "right" };
        let anchor = if k == 0 { "end" } else { "start" };
        let label = at(end.x, end.z);
        c.text(
            (label.0, label.1 - 24.0),
            &format!("pixel ({x}, {y}), the image's {side}:"),
            color,
            anchor,
        );
        c.text(
            (label.0, label.1 - 8.0),
            &format!("d.x = {}", signed(ray.direction.x)),
            color,
            anchor,
        );
    }
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;

    fn camera() -> Camera {
        Camera::look_at(Vec3::new(0.0, 0.0, -5.0), Vec3::ZERO, Vec3::Y, 40.0, 16, 12).unwrap()
    }

    /// The leftmost pixel looks towards +x and the rightmost towards −x, by as much:
    /// `d.x = ±u / |(u, v, 1)|` with `u = (1 − 1/16) · tan 20° · 16/12`.
    #[test]
    fn the_left_pixel_looks_towards_plus_x() {
        let [(_, _, left), (_, _, right)] = edge_rays(&camera());
        let h = 20f64.to_radians().tan();
        let u = (1.0 - 1.0 / 16.0) * h * 16.0 / 12.0;
        let v = (1.0 - 2.0 * 6.5 / 12.0) * h;
        let expected = u / (u * u + v * v + 1.0).sqrt();
        assert!((left.direction.x - expected).abs() < 1e-12, "{left:?}");
        assert!((right.direction.x + expected).abs() < 1e-12, "{right:?}");
        let svg = figure(&camera());
        assert!(svg.contains("right = (−1.0000, 0, 0)"), "{svg}");
        assert!(svg.contains(&format!("d.x = +{expected:.4}")), "{svg}");
    }
}
