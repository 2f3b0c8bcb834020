//! The shading stage (`--stage shading`): the local intensity `Il`, its ambient term and,
//! light by light, the diffuse and highlight terms scaled by what the shadow ray lets
//! through (the local light intensity of slide 8, part 1, in the Phong model that the
//! project adds). Lesson `04-local-illumination.md` goes with it; the shadow rays themselves
//! are in [`super::shadow`].

use crate::ground::math::Color;
use crate::record::raytree::RayNode;
use crate::scene::light::to_light;
use crate::scene::material::Material;
use crate::stages::reflection::reflect;
use crate::stages::shading::{ambient, diffuse, phong_highlight};

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    pub(super) fn local(&mut self, node: &RayNode, at: &At<'_>, material: &Material) {
        let Some(hit) = &node.hit else { return };
        let Some(d) = node.direction else { return };
        let scene = self.scene;
        let cd = hit.surface_color;
        let n = hit.normal;
        let v = -d;
        let fa = formula("shading.ambient");
        let amb = ambient(scene.ambient, material.kd, cd);
        let calcs = vec![calc(
            fa,
            fa.text,
            format!(
                "{} · {} · {}",
                vec3(scene.ambient),
                signed_term(material.kd),
                vec3(cd)
            ),
            vec3(amb),
            values(amb),
        )];
        self.push(
            at,
            Stage::Shading,
            Some(fa),
            "the ambient term".to_string(),
            calcs,
        );
        let mut il = amb;
        let mut sum_terms = vec![vec3(amb)];
        if material.kd > 0.0 || material.specular > 0.0 {
            for (index, light) in scene.lights.iter().enumerate() {
                let Some((l, _)) = to_light(hit.point, light) else {
                    continue;
                };
                let nl = n.dot(l);
                let Some(s) = self.shadow(node, hit, at, index, l, nl) else {
                    continue;
                };
                let reaching = light.color * s;
                if reaching == Color::ZERO {
                    let step = self.push(
                        at,
                        Stage::Shading,
                        Some(formula("shading.local")),
                        format!("light {index}"),
                        Vec::new(),
                    );
                    step.verdict =
                        Some("no light reaches the point: only the ambient term is left".into());
                    continue;
                }
                let diff = diffuse(material.kd, cd, nl);
                let rl = reflect(-l, n);
                let rv = rl.dot(v);
                let high = phong_highlight(material.specular, material.shininess, n, l, v);
                let term = reaching * (diff + Color::splat(high));
                il += term;
                sum_terms.push(vec3(term));
                let fd = formula("shading.diffuse");
                let fh = formula("shading.highlight");
                let fl = formula("shading.light");
                let calcs = vec![
                    calc(
                        fd,
                        fd.text,
                        format!("{} · {} · {}", num(material.kd), vec3(cd), signed_term(nl)),
                        vec3(diff),
                        values(diff),
                    ),
                    calc(
                        fh,
                        fh.line("Rl = "),
                        format!("2·{}·{} − {}", signed_term(nl), vec3(n), vec3(l)),
                        format!("Rl = {}, Rl · V = {}", vec3(rl), num(rv)),
                        vec![rl.x, rl.y, rl.z, rv],
                    ),
                    calc(
                        fh,
                        fh.line("highlight = "),
                        if material.specular == 0.0 {
                            "Ksp = 0".to_string()
                        } else if rv <= 0.0 {
                            format!("Rl · V = {} ≤ 0", num(rv))
                        } else {
                            format!(
                                "{} · {}^{}",
                                num(material.specular),
                                signed_term(rv),
                                num(material.shininess)
                            )
                        },
                        num(high),
                        vec![high],
                    ),
                    calc(
                        fl,
                        fl.text,
                        format!(
                            "{} · {} · ({} + {})",
                            num(s),
                            vec3(light.color),
                            vec3(diff),
                            signed_term(high)
                        ),
                        vec3(term),
                        values(term),
                    ),
                ];
                self.push(
                    at,
                    Stage::Shading,
                    Some(fd),
                    format!("light {index}: diffuse and highlight"),
                    calcs,
                );
            }
        } else if !scene.lights.is_empty() {
            let step = self.push(
                at,
                Stage::Shading,
                None,
                "the lights".to_string(),
                Vec::new(),
            );
            step.verdict =
                Some("Kd = 0 and Ksp = 0: no light can add anything, no shadow ray".to_string());
        }
        let fl = formula("shading.local");
        let note = node
            .local
            .filter(|&traced| traced != il)
            .map(|traced| format!("the tracer's Il = {}", vec3(traced)));
        let calcs = vec![calc(
            fl,
            fl.line("Il = ambient"),
            sum_terms.join(" + "),
            vec3(il),
            values(il),
        )];
        let step = self.push(
            at,
            Stage::Shading,
            Some(fl),
            "the local intensity".to_string(),
            calcs,
        );
        step.note = note;
    }
}
