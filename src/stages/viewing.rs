//! Stage 1 as a unit: the viewing ray through a point of the image, "a ray issued from the
//! view point V through a pixel (x, y)" (slide 6). The camera and its formula are
//! the scene's ([`Camera::viewing_ray`]); which pixel positions are traced is
//! [`super::sampling`]'s.

use crate::ground::ray::Ray;
use crate::scene::camera::Camera;

/// The viewing ray, a unit a course may replace.
pub trait Viewing {
    /// The viewing ray through image position `(sx, sy)` (pixel units).
    ///
    /// ```text
    /// P = e + forward + u·right + v·up,   d = normalize(P − e)
    /// ```
    /// Reference: [`Camera::viewing_ray`], which computes `P − e` as
    /// `forward + u·right + v·up` without forming `P` (exact at any distance of the eye).
    #[inline]
    fn viewing_ray(&self, camera: &Camera, sx: f64, sy: f64) -> Ray {
        camera.viewing_ray(sx, sy)
    }
}
