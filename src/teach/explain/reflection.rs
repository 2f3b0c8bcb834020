//! The reflection stage (`--stage reflection`): the reflection ray's weight and mirror
//! direction `Rs`, or why it is not traced (reflection rays weighted by `Ks`, slide 8; the
//! slides name the reflection direction without its formula, which is this project's
//! addition). Lesson `06-reflection.md` goes with it.

use crate::ground::math::Vec3;
use crate::record::raytree::{HitNode, RayNode};
use crate::record::recorder::Outcome;
use crate::stages::reflection::reflect;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

/// Slide 12 spawns both rays at every hit.
const NO_REFLECTION_DEPARTURE: &str =
    "the pseudocode of slide 12 traces a reflection ray at every hit; this \
    project traces none when Ks = 0: it would add Ks·Is = 0, and its weight, weight · 0, is \
    below any MinWeight > 0 (with MinWeight = 0 the slide would trace it for nothing)";

/// On total internal reflection the reflection ray takes the refraction's share.
const TIR_WEIGHT_DEPARTURE: &str = "slide 12 gives the reflection ray weight · Ws; on total \
    internal reflection this project gives it weight · (Ks + Kt), the share of the refraction \
    ray that does not exist (slide 26 only says the square root is imaginary)";

impl Walker<'_> {
    /// The reflection ray of `node` (the first of `children`, beside its refraction ray),
    /// weighted by `ks` (which holds `Kt` too when `tir`, total internal reflection).
    pub(super) fn reflection(
        &mut self,
        node: &RayNode,
        hit: &HitNode,
        children: [Option<&RayNode>; 2],
        at: &At<'_>,
        ks: f64,
        tir: bool,
    ) {
        let d = node.direction.unwrap_or(Vec3::Z);
        let n = hit.normal;
        let [reflection, refraction] = children;
        let Some(child) = reflection else {
            let step = self.push(
                at,
                Stage::Reflection,
                None,
                "reflection".to_string(),
                Vec::new(),
            );
            step.verdict = Some("Ks = 0: not a mirror, no reflection ray".to_string());
            step.departure = Some(NO_REFLECTION_DEPARTURE.to_string());
            return;
        };
        let fr = formula("reflection.direction");
        let fw = formula("recursion.weight");
        let rs = reflect(d, n);
        let dn = d.dot(n);
        let (weight_line, ks_text) = if tir {
            (
                fw.line("weight' = weight · (Ks + Kt)"),
                format!("Ks + Kt = {}", num(ks)),
            )
        } else {
            (
                fw.line("weight' = weight · Ks"),
                format!("Ks = {}", num(ks)),
            )
        };
        let mut calcs = vec![calc(
            fw,
            weight_line,
            format!("{} · {}", num(node.weight), signed_term(ks)),
            num(child.weight),
            vec![child.weight],
        )];
        let verdict = if child.outcome.is_not_traced() {
            let coefficient = if tir { "(Ks + Kt)" } else { "Ks" };
            self.cut_reason(child, coefficient, ks, node.weight)
        } else {
            calcs.insert(
                0,
                calc(
                    fr,
                    fr.text,
                    format!("{} − 2·({})·{}", vec3(d), num(dn), vec3(n)),
                    vec3(rs),
                    values(rs),
                ),
            );
            format!(
                "traced with {ks_text}{}",
                if tir {
                    ": total internal reflection sends the refracted share along the reflection"
                } else {
                    ""
                }
            )
        };
        let departures: Vec<String> = [
            tir.then(|| TIR_WEIGHT_DEPARTURE.to_string()),
            refraction
                .filter(|_| child.outcome != Outcome::EffectOff)
                .and_then(|r| unknown_tir(r, ks)),
            self.cut_departure(child),
        ]
        .into_iter()
        .flatten()
        .collect();
        let step = self.push(
            at,
            Stage::Reflection,
            Some(fr),
            format!("the reflection ray #{}", child.id),
            calcs,
        );
        step.about = Some(child.id);
        step.verdict = Some(verdict);
        step.departure = (!departures.is_empty()).then(|| departures.join("; "));
    }
}

/// When the refraction ray beside a reflection ray was cut before Snell's law was worked
/// out (by `max_depth`, `min_weight` or the budget), whether it would have met total
/// internal reflection is not known, so the reflection keeps `weight · Ks`: said, since the
/// same reflection carries `weight · (Ks + Kt)` where the refraction is traced and is
/// totally reflected.
fn unknown_tir(refraction: &RayNode, ks: f64) -> Option<String> {
    let cut_early = refraction.snell.is_none()
        && refraction.outcome.is_not_traced()
        && refraction.outcome != Outcome::EffectOff;
    cut_early.then(|| {
        format!(
            "the refraction ray #{} was cut ({}) before Snell's law was worked out, so whether \
             it meets total internal reflection is not known and this ray keeps weight · Ks \
             (Ks = {}); traced and totally reflected, the refraction would give it weight · (Ks + Kt)",
            refraction.id,
            refraction.outcome.name(),
            num(ks)
        )
    })
}
