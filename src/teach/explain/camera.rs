//! The camera stage (`--stage camera`): the viewing ray through the pixel, from its point on
//! the image plane (the viewing ray of slides 7 and 11; the camera model itself is this
//! project's addition). Lesson `01-camera-and-viewing-rays.md` goes with it.

use crate::record::raytree::RayNode;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    pub(super) fn camera(&mut self, node: &RayNode, at: &At<'_>) {
        let Some([sx, sy]) = node.sample else {
            return;
        };
        let cam = &self.scene.camera;
        let h = (cam.fov_deg.to_radians() * 0.5).tan();
        let aspect = f64::from(cam.width) / f64::from(cam.height);
        let u = (2.0 * sx / f64::from(cam.width) - 1.0) * h * aspect;
        let v = (1.0 - 2.0 * sy / f64::from(cam.height)) * h;
        let p = cam.image_plane_point(sx, sy);
        // The tracer's form (Camera::viewing_ray): P − e without forming P.
        let d = (cam.forward + u * cam.right + v * cam.up).normalize();
        let f = formula("camera.image_plane");
        let calcs = vec![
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
        ];
        self.push(
            at,
            Stage::Camera,
            Some(f),
            format!("the image plane point of ({}, {})", num(sx), num(sy)),
            calcs,
        );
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
