//! The reflection stage (`--stage reflection`): the reflection ray's weight and mirror
//! direction `Rs`, or why it is not traced (reflection rays weighted by `Ks`, slide 8; the
//! slides name the reflection direction without its formula, which is this project's
//! addition). Lesson `06-reflection.md` goes with it.

use crate::ground::math::Vec3;
use crate::record::raytree::{HitNode, RayNode};
use crate::stages::reflection::reflect;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The reflection ray `reflection` of `node`, weighted by `ks` (which holds `Kt` too
    /// when `tir`, total internal reflection).
    pub(super) fn reflection(
        &mut self,
        node: &RayNode,
        hit: &HitNode,
        reflection: Option<&RayNode>,
        at: &At<'_>,
        ks: f64,
        tir: bool,
    ) {
        let d = node.direction.unwrap_or(Vec3::Z);
        let n = hit.normal;
        let Some(child) = reflection else {
            let step = self.push(
                at,
                Stage::Reflection,
                None,
                "reflection".to_string(),
                Vec::new(),
            );
            step.verdict = Some("Ks = 0: not a mirror, no reflection ray".to_string());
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
        let step = self.push(
            at,
            Stage::Reflection,
            Some(fr),
            format!("the reflection ray #{}", child.id),
            calcs,
        );
        step.about = Some(child.id);
        step.verdict = Some(verdict);
    }
}
