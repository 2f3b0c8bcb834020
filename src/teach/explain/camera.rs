//! The camera stage (`--stage camera`): the viewing ray through the pixel, from its point on
//! the image plane (the viewing ray of slides 7 and 11; the camera model itself is this
//! project's addition). Lesson `01-camera-and-viewing-rays.md` goes with it.

use crate::ground::math::Vec3;
use crate::record::raytree::RayNode;
use crate::scene::camera::Camera;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The viewing ray `node`: the point of its sample on the image plane, then the ray
    /// from the eye through it.
    pub(super) fn camera(&mut self, node: &RayNode, at: &At<'_>) {
        let Some([sx, sy]) = node.sample else {
            return;
        };
        let cam = &self.scene.camera;
        let plane = ImagePlane::of(cam, sx, sy);
        let calcs = plane.calcs(cam);
        self.push(
            at,
            Stage::Camera,
            Some(formula("camera.image_plane")),
            format!("the image plane point of ({}, {})", num(sx), num(sy)),
            calcs,
        );
        self.viewing_ray_step(node, at, &plane);
    }

    /// The viewing ray's direction through the image plane's point, with a note on how the
    /// tracer computes it (and its own `d`, where that differs).
    ///
    /// ```text
    /// d = normalize(P − e)
    /// ```
    fn viewing_ray_step(&mut self, node: &RayNode, at: &At<'_>, plane: &ImagePlane) {
        let cam = &self.scene.camera;
        let (u, v) = (plane.u, plane.v);
        // The tracer's form (Camera::viewing_ray): P − e without forming P.
        let d = (cam.forward + u * cam.right + v * cam.up).normalize();
        let f = formula("camera.viewing_ray");
        let mut note = "the tracer computes P − e as forward + u·right + v·up, without forming \
                        P: far from the origin, P would round the offset away (lesson 10)"
            .to_string();
        if let Some(traced) = node.direction.filter(|&traced| traced != d) {
            note.push_str(&format!("; the tracer's d = {}", vec3(traced)));
        }
        let calcs = vec![calc(
            f,
            f.text,
            format!(
                "normalize({} + {}·{} + {}·{})",
                vec3(cam.forward),
                signed_term(u),
                vec3(cam.right),
                signed_term(v),
                vec3(cam.up)
            ),
            vec3(d),
            values(d),
        )];
        let step = self.push(
            at,
            Stage::Camera,
            Some(f),
            "the viewing ray".to_string(),
            calcs,
        );
        step.verdict = Some(format!(
            "the viewing ray e + t d starts at the eye e = {}",
            vec3(cam.eye)
        ));
        step.note = Some(note);
    }
}

/// A sample's point on the image plane, and the numbers that place it.
struct ImagePlane {
    /// The sample's column, in pixels from the image's left edge.
    sx: f64,
    /// The sample's row, in pixels from the image's top edge.
    sy: f64,
    /// Half the image plane's height, at distance 1 from the eye.
    h: f64,
    /// The aspect ratio, width / height.
    aspect: f64,
    /// The point's offset along `right`.
    u: f64,
    /// The point's offset along `up`.
    v: f64,
    /// The point.
    p: Vec3,
}

impl ImagePlane {
    /// The point of sample `(sx, sy)` on `cam`'s image plane.
    ///
    /// ```text
    /// h = tan(fov / 2),  a = width / height
    /// u = (2·sx / width − 1) · h · a
    /// v = (1 − 2·sy / height) · h
    /// P = e + forward + u·right + v·up
    /// ```
    fn of(cam: &Camera, sx: f64, sy: f64) -> Self {
        let h = (cam.fov_deg.to_radians() * 0.5).tan();
        let aspect = f64::from(cam.width) / f64::from(cam.height);
        Self {
            sx,
            sy,
            h,
            aspect,
            u: (2.0 * sx / f64::from(cam.width) - 1.0) * h * aspect,
            v: (1.0 - 2.0 * sy / f64::from(cam.height)) * h,
            p: cam.image_plane_point(sx, sy),
        }
    }

    /// The calculations of `h` and `a`, `u`, `v` and the point, on `cam`'s image plane.
    fn calcs(&self, cam: &Camera) -> Vec<Calc> {
        let Self {
            sx,
            sy,
            h,
            aspect,
            u,
            v,
            p,
        } = *self;
        let f = formula("camera.image_plane");
        vec![
            calc(
                f,
                f.line("h = "),
                format!(
                    "tan({} / 2),  {} / {}",
                    num(cam.fov_deg),
                    cam.width,
                    cam.height
                ),
                format!("h = {}, a = {}", num(h), num(aspect)),
                vec![h, aspect],
            ),
            calc(
                f,
                f.line("u = "),
                format!(
                    "(2·{} / {} − 1) · {} · {}",
                    signed_term(sx),
                    cam.width,
                    signed_term(h),
                    num(aspect)
                ),
                num(u),
                vec![u],
            ),
            calc(
                f,
                f.line("v = "),
                format!(
                    "(1 − 2·{} / {}) · {}",
                    signed_term(sy),
                    cam.height,
                    signed_term(h)
                ),
                num(v),
                vec![v],
            ),
            calc(
                f,
                f.line("P = "),
                format!(
                    "{} + {} + {}·{} + {}·{}",
                    vec3(cam.eye),
                    vec3(cam.forward),
                    signed_term(u),
                    vec3(cam.right),
                    signed_term(v),
                    vec3(cam.up)
                ),
                vec3(p),
                values(p),
            ),
        ]
    }
}
