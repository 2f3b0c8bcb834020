//! The sum stage (`--stage sum`): what each ray brings back, `color = Il + Ks·Is + Kt·It`
//! (slides 8 and 12), the background for a ray that hits nothing (slide 10), and the pixel's
//! colour from its viewing rays. Where the project departs from the slide-12 pseudocode
//! (the background instead of black, `Ws`/`Wt` taken as `Ks`/`Kt`, total internal
//! reflection), the step says so. Lesson `08-recursion-and-the-ray-tree.md` goes with it.

use crate::ground::math::Color;
use crate::record::raytree::{PixelTree, RayNode};
use crate::stages::sampling::Sampling;

use super::format::{signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Step};
use super::walk::{At, Walker};
use super::Stage;

/// Slide 12 returns black for a ray that hits nothing.
const MISS_DEPARTURE: &str = "slide 12 returns black for a ray that hits nothing; this \
    project returns the scene's background, which is black unless the scene sets one";

/// Slide 12 weights the recursive calls by `Ws` and `Wt` without defining them.
const WEIGHT_DEPARTURE: &str = "slide 12 weights the recursive calls by Ws and Wt; this \
    project takes Ws = Ks and Wt = Kt, the coefficients of the sum";

/// The lecture is silent on where the refracted share goes on total internal reflection.
const TIR_DEPARTURE: &str = "on total internal reflection (where the slides only say the \
    square root is imaginary) this project adds Kt to the reflection's Ks and traces no \
    refraction ray (It is not traced, so there is no Kt·It), because the light that cannot \
    leave is all reflected: none is lost at the boundary";

impl Walker<'_> {
    /// A ray that hits nothing: it brings back the background.
    pub(super) fn missed(&mut self, node: &RayNode, at: &At<'_>) {
        let step = self.push(
            at,
            Stage::Sum,
            None,
            "what the ray brings back".to_string(),
            Vec::new(),
        );
        step.verdict = Some(format!(
            "missed: it returns the background {}",
            vec3(node.color)
        ));
        step.departure = Some(MISS_DEPARTURE.to_string());
    }

    /// What a ray that hit brings back, from its children's colours; `split` is the
    /// material's own `(Ks, Kt)` on total internal reflection, where `ks` is their sum and
    /// `kt` is 0.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn sum(
        &mut self,
        node: &RayNode,
        at: &At<'_>,
        reflection: Option<&RayNode>,
        refraction: Option<&RayNode>,
        ks: f64,
        kt: f64,
        split: Option<(f64, f64)>,
    ) {
        let tir = split.is_some();
        let is = reflection.map_or(Color::ZERO, |c| c.color);
        let it = refraction.map_or(Color::ZERO, |c| c.color);
        let il = node.local.unwrap_or(Color::ZERO);
        let mut color = il;
        if ks > 0.0 {
            color += ks * is;
        }
        if refraction.is_some() {
            color += kt * it;
        }
        let f = formula("recursion.sum");
        let note =
            (color != node.color).then(|| format!("the tracer's colour: {}", vec3(node.color)));
        let calcs = vec![match split {
            Some((own, moved)) => calc(
                f,
                f.line("color = Il + (Ks + Kt)·Is"),
                format!(
                    "{} + ({} + {})·{}",
                    vec3(il),
                    signed_term(own),
                    signed_term(moved),
                    vec3(is)
                ),
                vec3(color),
                values(color),
            ),
            None => calc(
                f,
                f.line("color = Il + Ks·Is + Kt·It"),
                format!(
                    "{} + {}·{} + {}·{}",
                    vec3(il),
                    signed_term(ks),
                    vec3(is),
                    signed_term(kt),
                    vec3(it)
                ),
                vec3(color),
                values(color),
            ),
        }];
        let step = self.push(
            at,
            Stage::Sum,
            Some(f),
            "what the ray brings back".to_string(),
            calcs,
        );
        step.note = note;
        step.departure = match (tir, reflection.is_some() || refraction.is_some()) {
            (true, _) => Some(format!("{WEIGHT_DEPARTURE}; {TIR_DEPARTURE}")),
            (false, true) => Some(WEIGHT_DEPARTURE.to_string()),
            (false, false) => None,
        };
    }

    /// The pixel's colour, from its viewing rays' colours and their shares of the pixel.
    pub(super) fn pixel(&mut self, tree: &PixelTree) {
        let colors: Vec<Color> = tree.samples.iter().map(|s| s.color).collect();
        let weights = self.sampling.sample_weights(&colors);
        // A grid's mean is computed as the tracer computes it: the sum over the count.
        let color: Color = match self.sampling {
            Sampling::Grid(_) => colors.iter().copied().sum::<Color>() / colors.len() as f64,
            Sampling::Adaptive { .. } => colors.iter().zip(&weights).map(|(&c, &w)| w * c).sum(),
        };
        let note = (color != tree.color)
            .then(|| format!("the tracer's pixel colour: {}", vec3(tree.color)));
        let calc = if colors.len() == 1 {
            let f = formula("pixel.one");
            calc(f, f.text, String::new(), vec3(color), values(color))
        } else {
            let f = formula("pixel.mean");
            let terms: Vec<String> = colors
                .iter()
                .zip(&weights)
                .map(|(&c, &w)| format!("{}·{}", signed_term(w), vec3(c)))
                .collect();
            calc(f, f.text, terms.join(" + "), vec3(color), values(color))
        };
        self.steps.push(Step {
            stage: Stage::Sum,
            id: None,
            depth: 0,
            ray: "pixel".to_string(),
            about: None,
            formula: None,
            title: "the pixel's colour".to_string(),
            calcs: vec![calc],
            verdict: None,
            note,
            departure: None,
        });
    }
}
