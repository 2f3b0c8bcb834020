//! The shadow stage (`--stage shadow`): for each light, the direction to it, `n · L`, and
//! the shadow ray with what it lets through, `S` (slides 22-24). Lesson `05-shadows.md`
//! goes with it.

use crate::ground::math::Vec3;
use crate::ground::ray::RayKind;
use crate::record::raytree::{HitNode, RayNode};
use crate::record::recorder::Outcome;

use super::format::{num, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The shadow ray towards light `index` (`l` the unit vector to it, `nl` = `n · L`), or
    /// why there is none: `S`, what reaches the point of the light's colour, or `None` when
    /// the light is behind the surface.
    pub(super) fn shadow(
        &mut self,
        node: &RayNode,
        hit: &HitNode,
        at: &At<'_>,
        index: usize,
        l: Vec3,
        nl: f64,
    ) -> Option<f64> {
        let scene = self.scene;
        let light = &scene.lights[index];
        let n = hit.normal;
        let fl = formula("light.direction");
        let facing = formula("shadow.facing");
        let calcs = vec![
            calc(
                fl,
                fl.text,
                format!("({} − {}) / |…|", vec3(light.position), vec3(hit.point)),
                vec3(l),
                values(l),
            ),
            calc(
                facing,
                facing.line("n · L"),
                format!("{} · {}", vec3(n), vec3(l)),
                num(nl),
                vec![nl],
            ),
        ];
        if nl <= 0.0 {
            let step = self.push(
                at,
                Stage::Shadow,
                Some(facing),
                format!("light {index}"),
                calcs,
            );
            step.verdict =
                Some("no shadow ray: n · L ≤ 0, the light is behind the surface".to_string());
            if nl == 0.0 {
                step.departure = Some(
                    "slide 24 skips the shadow ray when n · L is negative; at n · L = 0 it is \
                     skipped too, as the light grazes the surface and adds nothing"
                        .to_string(),
                );
            }
            return None;
        }
        let shadow = node
            .children
            .iter()
            .find(|ch| ch.kind == RayKind::Shadow && ch.light == Some(index));
        let mut departure = None;
        let (s, verdict) = match shadow {
            Some(sh) if sh.outcome == Outcome::EffectOff => {
                (1.0, "shadows are off: no shadow ray, S = 1".to_string())
            }
            Some(sh) => {
                let s = if sh.outcome == Outcome::Budget {
                    0.0
                } else {
                    sh.transmittance.unwrap_or(1.0)
                };
                let what = match sh.outcome {
                    Outcome::Blocked => format!(
                        "blocked by \"{}\": S = 0",
                        sh.blocker.as_deref().unwrap_or("?")
                    ),
                    Outcome::Filtered => {
                        departure = Some(
                            "the shadow ray is not bent by the transparent surfaces it crosses; \
                             each only filters it by its Kt (slide 24 leaves the computation open)"
                                .to_string(),
                        );
                        format!("filtered by transparent surfaces: S = Π Kt = {}", num(s))
                    }
                    Outcome::Budget => format!(
                        "not traced: the pixel has traced its budget of max_rays_per_pixel = {} \
                         rays (raise it with --max-rays-per-pixel); the light is left out, S = 0",
                        self.scene.max_rays
                    ),
                    _ => "met nothing before the light: S = 1".to_string(),
                };
                let from = sh.origin;
                let dir = sh.direction.unwrap_or(l);
                (
                    s,
                    format!("from {} along {}: {what}", vec3(from), vec3(dir)),
                )
            }
            None => (1.0, "S = 1".to_string()),
        };
        let title = match shadow {
            Some(sh) => format!("light {index}: the shadow ray #{}", sh.id),
            None => format!("light {index}: the shadow ray"),
        };
        let step = self.push(
            at,
            Stage::Shadow,
            Some(formula("shadow.transmittance")),
            title,
            calcs,
        );
        step.about = shadow.map(|sh| sh.id);
        step.verdict = Some(verdict);
        step.departure = departure;
        Some(s)
    }
}
