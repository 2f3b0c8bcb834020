//! The shadow stage (`--stage shadow`): for each light, the direction to it, `n · L`, and
//! the shadow ray with what it lets through, `S` (slides 22-24). Lesson `05-shadows.md`
//! goes with it.

use crate::geometry::NAIVE_T_MIN;
use crate::ground::math::Vec3;
use crate::ground::ray::{Ray, RayKind};
use crate::record::raytree::{HitNode, RayNode};
use crate::record::recorder::Outcome;
use crate::scene::light::PointLight;
use crate::stages::choice::KernelChoice;

use super::format::{num, readable, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

/// Slide 24 says nothing of the light that grazes the surface.
const GRAZING_DEPARTURE: &str = "slide 24 skips the shadow ray when n · L is negative; at n · L = \
    0 it is skipped too, as the light grazes the surface and adds nothing";

/// Slide 24 leaves open how a shadow ray crosses a transparent surface.
const FILTERED_DEPARTURE: &str = "the shadow ray is not bent by the transparent surfaces it \
    crosses; each only filters it by its Kt (slide 24 leaves its 'more computations' open)";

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
        let calcs = light_calcs(&self.scene.lights[index], hit, l, nl);
        if nl <= 0.0 {
            let step = self.push(
                at,
                Stage::Shadow,
                Some(formula("shadow.facing")),
                format!("light {index}"),
                calcs,
            );
            step.verdict =
                Some("no shadow ray: n · L ≤ 0, the light is behind the surface".to_string());
            if nl == 0.0 {
                step.departure = Some(GRAZING_DEPARTURE.to_string());
            }
            return None;
        }
        let shadow = node
            .children
            .iter()
            .find(|ch| ch.kind == RayKind::Shadow && ch.light == Some(index));
        let (s, verdict, departure) = match shadow {
            Some(sh) => self.shadow_ray(sh, l),
            None => (1.0, "S = 1".to_string(), None),
        };
        let note = shadow.and_then(|sh| self.crossings_note(sh, &self.scene.lights[index]));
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
        step.note = note;
        step.departure = departure;
        Some(s)
    }

    /// Where the shadow ray `sh` crosses surfaces before `light`, as the reference's exact
    /// tests find them, when it crosses any: what blocked or filtered it, and how far from
    /// its start. With the naive kernels, a crossing closer than their `ε` is one they
    /// ignore, and the note says so (a ball smaller than `ε` lets the light through).
    fn crossings_note(&self, sh: &RayNode, light: &PointLight) -> Option<String> {
        let direction = sh.direction?;
        if sh.outcome.is_not_traced() {
            return None;
        }
        let ray = Ray::new(sh.origin, direction);
        let t_max = (light.position - sh.origin).length();
        let mut met = Vec::new();
        for object in &self.scene.objects {
            let mut ts = Vec::new();
            KernelChoice::Robust.crossings(&object.shape, &ray, t_max, |t| ts.push(t));
            if !ts.is_empty() {
                let ts: Vec<String> = ts.into_iter().map(readable).collect();
                met.push(format!("\"{}\" at t = {}", object.name, ts.join(" and ")));
            }
        }
        if met.is_empty() {
            return None;
        }
        let naive = matches!(self.kernels, KernelChoice::Naive | KernelChoice::NaiveF32);
        let ignored = if naive && sh.outcome == Outcome::Lit {
            format!(
                "; the naive kernels ignore every hit closer than ε = {}, so they met none of them",
                readable(NAIVE_T_MIN)
            )
        } else {
            String::new()
        };
        Some(format!(
            "the exact tests cross {} before the light (t = {}){ignored}",
            met.join(", "),
            readable(t_max)
        ))
    }

    /// What the traced shadow ray `sh` (towards `l`, unless it has its own direction) lets
    /// through, `S`; the verdict saying where it went and what it met; and the departure
    /// from the slides, if it crossed transparent surfaces.
    fn shadow_ray(&self, sh: &RayNode, l: Vec3) -> (f64, String, Option<String>) {
        if sh.outcome == Outcome::EffectOff {
            return (
                1.0,
                "shadows are off: no shadow ray, S = 1".to_string(),
                None,
            );
        }
        let s = if sh.outcome == Outcome::Budget {
            0.0
        } else {
            sh.transmittance.unwrap_or(1.0)
        };
        let mut departure = None;
        let what = match sh.outcome {
            Outcome::Blocked => format!(
                "blocked by \"{}\": S = 0",
                sh.blocker.as_deref().unwrap_or("?")
            ),
            Outcome::Filtered => {
                departure = Some(FILTERED_DEPARTURE.to_string());
                format!("filtered by transparent surfaces: S = Π Kt = {}", num(s))
            }
            Outcome::Budget => format!(
                "not traced: the pixel has traced its budget of max_rays_per_pixel = {} \
                 rays (raise it with --max-rays-per-pixel); the light is left out, S = 0",
                self.scene.max_rays
            ),
            _ => "met nothing before the light: S = 1".to_string(),
        };
        let dir = sh.direction.unwrap_or(l);
        let verdict = format!("from {} along {}: {what}", vec3(sh.origin), vec3(dir));
        (s, verdict, departure)
    }
}

/// The direction to `light` from the hit point and whether the surface faces it.
///
/// ```text
/// L = (light − p) / |light − p|
/// n · L ≤ 0: no shadow ray
/// ```
fn light_calcs(light: &PointLight, hit: &HitNode, l: Vec3, nl: f64) -> Vec<Calc> {
    let fl = formula("light.direction");
    let facing = formula("shadow.facing");
    vec![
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
            format!("{} · {}", vec3(hit.normal), vec3(l)),
            num(nl),
            vec![nl],
        ),
    ]
}
