//! Stage 1: the camera and its viewing rays.
//!
//! A pinhole at the eye `e`. The image plane sits one unit in front of it, along the
//! viewing direction; `fov_deg` is the full vertical angle it spans. Pixel `(0, 0)` is the
//! top-left one, `x` grows to the right and `y` downwards.

use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

/// A pinhole camera: the eye and an orthonormal basis looking from it.
#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// The eye `e` (the lecture's view point, slide 6), where every viewing ray starts.
    pub eye: Vec3,
    /// Unit vector from the eye towards `look_at`.
    pub forward: Vec3,
    /// Unit vector pointing to the right of the image.
    pub right: Vec3,
    /// Unit vector pointing to the top of the image (perpendicular to `forward`).
    pub up: Vec3,
    /// Full vertical field of view, degrees.
    pub fov_deg: f64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl Camera {
    /// The camera at `eye` looking at `look_at`, with `up` giving the image's upward side.
    ///
    /// ```text
    /// forward = normalize(look_at − eye)
    /// right   = normalize(forward × up)      (right-handed, y up)
    /// up'     = right × forward
    /// ```
    /// Returns `None` when `eye == look_at` or `up` is parallel to the viewing direction
    /// (the basis would be undefined).
    #[must_use]
    pub fn look_at(
        eye: Vec3,
        look_at: Vec3,
        up: Vec3,
        fov_deg: f64,
        width: u32,
        height: u32,
    ) -> Option<Self> {
        let forward = (look_at - eye).try_normalize()?;
        let right = forward.cross(up).try_normalize()?;
        let up = right.cross(forward);
        Some(Self {
            eye,
            forward,
            right,
            up,
            fov_deg,
            width,
            height,
        })
    }

    /// The point on the image plane (one unit in front of the eye) for the image position
    /// `(sx, sy)` in pixel units, where `(x + 0.5, y + 0.5)` is the centre of pixel `(x, y)`.
    ///
    /// ```text
    /// h = tan(fov / 2),  a = width / height
    /// u = (2·sx / width − 1) · h · a          (right)
    /// v = (1 − 2·sy / height) · h             (up)
    /// P = e + forward + u·right + v·up
    /// ```
    #[must_use]
    pub fn image_plane_point(&self, sx: f64, sy: f64) -> Vec3 {
        let (u, v) = self.image_plane_offsets(sx, sy);
        self.eye + self.forward + u * self.right + v * self.up
    }

    /// The viewing ray through image position `(sx, sy)` (pixel units, see
    /// [`Camera::image_plane_point`]).
    ///
    /// ```text
    /// d = normalize(P − e) = normalize(forward + u·right + v·up)
    /// ```
    /// The direction is formed from the offset `forward + u·right + v·up` itself, never by
    /// building the point `P` and subtracting `e` again: far from the origin, `e + forward`
    /// rounds to a multiple of `ulp(|e|)` and the subtraction would give back that rounding
    /// instead of the offset.
    #[must_use]
    pub fn viewing_ray(&self, sx: f64, sy: f64) -> Ray {
        let (u, v) = self.image_plane_offsets(sx, sy);
        let direction = (self.forward + u * self.right + v * self.up).normalize();
        Ray::new(self.eye, direction)
    }

    /// The viewing ray as the lecture writes it, through the point `P` on the image plane:
    /// `d = normalize(P − e)` with `P` formed first. Exact on paper and equal to
    /// [`Camera::viewing_ray`] near the origin, but `P` is rounded to the eye's magnitude:
    /// the direction is off by about `u·|e|` in angle (the unit roundoff times the eye's
    /// distance from the origin, in units of the plane's distance 1), and it is `None` once
    /// `P − e` rounds to zero. The tracer never calls it; the hard case C1 compares it with
    /// [`Camera::viewing_ray`].
    ///
    /// ```text
    /// d = normalize(P − e)
    /// ```
    #[must_use]
    pub fn viewing_ray_through_plane(&self, sx: f64, sy: f64) -> Option<Ray> {
        let direction = (self.image_plane_point(sx, sy) - self.eye).try_normalize()?;
        Some(Ray::new(self.eye, direction))
    }

    /// The image-plane coordinates `(u, v)` of image position `(sx, sy)`.
    ///
    /// ```text
    /// h = tan(fov / 2),  a = width / height
    /// u = (2·sx / width − 1) · h · a,   v = (1 − 2·sy / height) · h
    /// ```
    #[must_use]
    pub fn image_plane_offsets(&self, sx: f64, sy: f64) -> (f64, f64) {
        let h = (self.fov_deg.to_radians() * 0.5).tan();
        let aspect = f64::from(self.width) / f64::from(self.height);
        let u = (2.0 * sx / f64::from(self.width) - 1.0) * h * aspect;
        let v = (1.0 - 2.0 * sy / f64::from(self.height)) * h;
        (u, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::look_at(
            Vec3::new(0.0, 0.0, -5.0),
            Vec3::ZERO,
            Vec3::Y,
            90.0,
            200,
            100,
        )
        .unwrap()
    }

    #[test]
    fn centre_of_the_image_looks_straight_ahead() {
        let cam = camera();
        let ray = cam.viewing_ray(100.0, 50.0);
        assert!((ray.direction - Vec3::Z).length() < 1e-15);
    }

    #[test]
    fn basis_is_right_handed_with_y_up() {
        // Looking along +z with y up, the image's right is -x in a right-handed frame.
        let cam = camera();
        assert!((cam.right - Vec3::NEG_X).length() < 1e-15);
        assert!((cam.up - Vec3::Y).length() < 1e-15);
    }

    #[test]
    fn fov_spans_the_full_vertical_angle() {
        // fov 90°: the top edge of the image is 45° above the axis.
        let cam = camera();
        let top = cam.viewing_ray(100.0, 0.0).direction;
        assert!((top.angle_between(Vec3::Z).to_degrees() - 45.0).abs() < 1e-12);
        assert!(
            top.y > 0.0,
            "y grows downwards in the image, so row 0 is at the top"
        );
        let left = cam.viewing_ray(0.0, 50.0).direction;
        // The aspect ratio is 2: the left edge is at atan(2) from the axis, on the +x side.
        assert!((left.angle_between(Vec3::Z) - 2f64.atan()).abs() < 1e-12);
        assert!(left.x > 0.0);
    }

    #[test]
    fn a_far_eye_keeps_its_viewing_directions() {
        // 10¹⁵ from the origin, e + forward rounds to a multiple of 0.125: the directions
        // of neighbouring pixels must still differ and match the camera at the origin.
        let near = camera();
        let far = Camera {
            eye: Vec3::splat(1e15),
            ..near.clone()
        };
        for (sx, sy) in [(0.5, 0.5), (100.0, 50.0), (199.5, 99.5)] {
            let (a, b) = (near.viewing_ray(sx, sy), far.viewing_ray(sx, sy));
            assert_eq!(a.direction, b.direction, "pixel ({sx}, {sy})");
        }
    }

    #[test]
    fn the_lectures_form_loses_the_offset_far_from_the_origin() {
        // 10¹⁷ from the origin an ulp is 16: P = e + forward + ... is e again, and
        // normalize(P − e) has nothing to normalise; the tracer's form is unaffected.
        let near = camera();
        let far = Camera {
            eye: Vec3::new(1e17, 1e17, -1e17),
            ..near.clone()
        };
        for (sx, sy) in [(0.5, 0.5), (100.0, 50.0), (199.5, 12.25)] {
            assert!(far.viewing_ray_through_plane(sx, sy).is_none());
            assert_eq!(
                far.viewing_ray(sx, sy),
                Ray::new(far.eye, near.viewing_ray(sx, sy).direction)
            );
        }
        // Near the origin both forms agree to the last bits.
        let lecture = near.viewing_ray_through_plane(3.0, 7.0).unwrap().direction;
        assert!((lecture - near.viewing_ray(3.0, 7.0).direction).length() < 1e-15);
    }

    #[test]
    fn degenerate_bases_are_rejected() {
        assert!(Camera::look_at(Vec3::ZERO, Vec3::ZERO, Vec3::Y, 40.0, 1, 1).is_none());
        assert!(Camera::look_at(Vec3::ZERO, Vec3::Y, Vec3::Y, 40.0, 1, 1).is_none());
    }
}
