//! The shading stage (`--stage shading`): the local intensity `Il`, its ambient term and,
//! light by light, the diffuse and highlight terms scaled by what the shadow ray lets
//! through (the local light intensity of slide 8, part 1, in the Phong model that the
//! project adds). Lesson `04-local-illumination.md` goes with it; the shadow rays themselves
//! are in [`super::shadow`].

use crate::ground::math::{Color, Vec3};
use crate::record::raytree::{HitNode, RayNode};
use crate::scene::light::to_light;
use crate::scene::material::Material;
use crate::stages::reflection::reflect;
use crate::stages::shading::{ambient, diffuse, phong_highlight};

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The local intensity of `node`'s hit: the ambient term, then light by light the
    /// shadow ray and the diffuse and highlight terms, then their sum `Il`.
    pub(super) fn local(&mut self, node: &RayNode, at: &At<'_>, material: &Material) {
        let Some(hit) = &node.hit else { return };
        let Some(d) = node.direction else { return };
        let amb = self.ambient_step(at, material, hit.surface_color);
        let mut il = amb;
        let mut sum_terms = vec![vec3(amb)];
        if material.kd > 0.0 || material.specular > 0.0 {
            for index in 0..self.scene.lights.len() {
                if let Some(term) = self.light_term(node, hit, at, material, index, -d) {
                    il += term;
                    sum_terms.push(vec3(term));
                }
            }
        } else if !self.scene.lights.is_empty() {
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
        self.local_sum_step(node, at, il, &sum_terms);
    }

    /// The ambient term's step, and the term.
    ///
    /// ```text
    /// ambient = Ia · Kd · Cd
    /// ```
    fn ambient_step(&mut self, at: &At<'_>, material: &Material, cd: Color) -> Color {
        let fa = formula("shading.ambient");
        let amb = ambient(self.scene.ambient, material.kd, cd);
        let calcs = vec![calc(
            fa,
            fa.text,
            format!(
                "{} · {} · {}",
                vec3(self.scene.ambient),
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
        amb
    }

    /// Light `index`'s term of the local intensity seen along `v`, after its shadow ray
    /// (whose steps come first): `None` when the light adds nothing, being behind the
    /// surface or shut out by the shadow ray.
    ///
    /// ```text
    /// Sj · Ij · (diffuse + highlight)
    /// ```
    fn light_term(
        &mut self,
        node: &RayNode,
        hit: &HitNode,
        at: &At<'_>,
        material: &Material,
        index: usize,
        v: Vec3,
    ) -> Option<Color> {
        let light = &self.scene.lights[index];
        let (l, _) = to_light(hit.point, light)?;
        let n = hit.normal;
        let nl = n.dot(l);
        let s = self.shadow(node, hit, at, index, l, nl)?;
        let reaching = light.color * s;
        if reaching == Color::ZERO {
            let step = self.push(
                at,
                Stage::Shading,
                Some(formula("shading.local")),
                format!("light {index}"),
                Vec::new(),
            );
            step.verdict = Some("no light reaches the point: only the ambient term is left".into());
            return None;
        }
        let rl = reflect(-l, n);
        let terms = LightTerms {
            n,
            l,
            nl,
            rl,
            rv: rl.dot(v),
            diffuse: diffuse(material.kd, hit.surface_color, nl),
            highlight: phong_highlight(material.specular, material.shininess, n, l, v),
            s,
            color: light.color,
        };
        let term = reaching * (terms.diffuse + Color::splat(terms.highlight));
        let calcs = light_calcs(material, hit.surface_color, &terms, term);
        self.push(
            at,
            Stage::Shading,
            Some(formula("shading.diffuse")),
            format!("light {index}: diffuse and highlight"),
            calcs,
        );
        Some(term)
    }

    /// The local intensity's step: the ambient term and each light's term added up, with a
    /// note where the tracer's `Il` differs.
    ///
    /// ```text
    /// Il = ambient + Σj light terms
    /// ```
    fn local_sum_step(&mut self, node: &RayNode, at: &At<'_>, il: Color, sum_terms: &[String]) {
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

/// What one light brings to a point: the directions, the two terms, and what the shadow
/// ray lets through.
struct LightTerms {
    /// The normal at the point.
    n: Vec3,
    /// The unit vector to the light.
    l: Vec3,
    /// `n · L`.
    nl: f64,
    /// `L` mirrored about `n`.
    rl: Vec3,
    /// `Rl · V`.
    rv: f64,
    /// Lambert's term.
    diffuse: Color,
    /// Phong's highlight.
    highlight: f64,
    /// What the shadow ray lets through, `Sj`.
    s: f64,
    /// The light's colour, `Ij`.
    color: Color,
}

/// The diffuse, highlight and light-term calculations of one light whose term is `term`,
/// on a surface of colour `cd`.
///
/// ```text
/// diffuse = Kd · Cd · (n · L)
/// Rl = 2 (n · L) n − L,  highlight = Ksp · (Rl · V)^α
/// term = Sj · Ij · (diffuse + highlight)
/// ```
fn light_calcs(material: &Material, cd: Color, t: &LightTerms, term: Color) -> Vec<Calc> {
    let fd = formula("shading.diffuse");
    let fh = formula("shading.highlight");
    let fl = formula("shading.light");
    vec![
        calc(
            fd,
            fd.text,
            format!(
                "{} · {} · {}",
                num(material.kd),
                vec3(cd),
                signed_term(t.nl)
            ),
            vec3(t.diffuse),
            values(t.diffuse),
        ),
        calc(
            fh,
            fh.line("Rl = "),
            format!("2·{}·{} − {}", signed_term(t.nl), vec3(t.n), vec3(t.l)),
            format!("Rl = {}, Rl · V = {}", vec3(t.rl), num(t.rv)),
            vec![t.rl.x, t.rl.y, t.rl.z, t.rv],
        ),
        calc(
            fh,
            fh.line("highlight = "),
            highlight_numbers(material, t.rv),
            num(t.highlight),
            vec![t.highlight],
        ),
        calc(
            fl,
            fl.text,
            format!(
                "{} · {} · ({} + {})",
                num(t.s),
                vec3(t.color),
                vec3(t.diffuse),
                signed_term(t.highlight)
            ),
            vec3(term),
            values(term),
        ),
    ]
}

/// The highlight's formula with the numbers put in, or why it is zero: no specular
/// coefficient, or the mirrored light pointing away from the eye (`Rl · V ≤ 0`).
fn highlight_numbers(material: &Material, rv: f64) -> String {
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
    }
}
