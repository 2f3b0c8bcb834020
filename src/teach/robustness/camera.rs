//! The camera case C1: viewing rays from an eye far from the origin, in a scene scaled up
//! with it (a room of size 10ᵏ seen from 10ᵏ away), where the lecture's `P = e + forward +
//! u·right + v·up` is rounded to the eye's magnitude before `e` is subtracted again.

use super::oracle::Dd;
use super::trial::Effort;
use super::trial::Tally;
use super::U;
use crate::ground::math::Vec3;
use crate::ground::rng::Rng;
use crate::scene::camera::Camera;
use crate::stages::choice::KernelChoice;
use crate::stages::Viewing;

/// The exact `forward + u·right + v·up` of the camera's own (rounded) basis and of the
/// rounded `u`, `v`, evaluated in double-double and rounded once to `f64`.
fn offset_oracle(camera: &Camera, sx: f64, sy: f64) -> Vec3 {
    let h = (camera.fov_deg.to_radians() * 0.5).tan();
    let aspect = f64::from(camera.width) / f64::from(camera.height);
    let u = (2.0 * sx / f64::from(camera.width) - 1.0) * h * aspect;
    let v = (1.0 - 2.0 * sy / f64::from(camera.height)) * h;
    let d = Dd::from_f64;
    let axis = |f: f64, r: f64, p: f64| (d(f) + d(u) * d(r) + d(v) * d(p)).to_f64();
    let (f, r, p) = (camera.forward, camera.right, camera.up);
    Vec3::new(
        axis(f.x, r.x, p.x),
        axis(f.y, r.y, p.y),
        axis(f.z, r.z, p.z),
    )
}

/// C1: scenes scaled by 10⁰ … 10²⁹, each seen by a camera whose eye is a few scene units
/// from the origin (so `|e|` is of the scene's size and its unit in the last place is
/// `u·|e|`). For random image positions, the viewing ray's direction must be the exact
/// `normalize(forward + u·right + v·up)` of the camera's basis within `8u`. The naive
/// variant is the lecture's `normalize(P − e)` ([`Camera::viewing_ray_through_plane`],
/// which the tracer never calls): `P` is rounded to `u·|e|`, an error that the unit
/// distance of the image plane turns into an angle of `u·|e|`, all of the offset once
/// `|e| ≳ 10¹⁶`. The robust variant is the kernels' own viewing ray.
pub(super) fn check_c1(kernels: KernelChoice, effort: Effort) -> Tally {
    let mut rng = Rng::new(0xC1);
    let mut tally = Tally::default();
    for k in 0..30 {
        let scale = 10f64.powi(k);
        for _ in 0..(effort.per_config / 100).max(10) {
            let eye = scale * rng.log_uniform(1.0, 10.0) * rng.unit_vector();
            let look_at = scale * rng.range(0.0, 0.5) * rng.unit_vector();
            let up = rng.unit_vector();
            let fov = rng.range(10.0, 120.0);
            let (width, height) = (1 + rng.below(1024) as u32, 1 + rng.below(1024) as u32);
            let Some(camera) = Camera::look_at(eye, look_at, up, fov, width, height) else {
                continue;
            };
            let sx = rng.range(0.0, f64::from(width));
            let sy = rng.range(0.0, f64::from(height));
            let exact = offset_oracle(&camera, sx, sy).normalize();
            let direction = match kernels {
                KernelChoice::Naive | KernelChoice::NaiveF32 => camera
                    .viewing_ray_through_plane(sx, sy)
                    .map(|ray| ray.direction),
                _ => Some(crate::with_kernels!(kernels, |kn| kn
                    .viewing_ray(&camera, sx, sy)
                    .direction)),
            };
            tally.record(direction.is_some_and(|d| {
                crate::ground::math::is_finite3(d) && (d - exact).length() <= 8.0 * U
            }));
        }
    }
    tally
}
