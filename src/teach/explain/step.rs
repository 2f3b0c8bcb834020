//! The explanation as data: a [`Step`] per calculation, grouped by [`Stage`] (the values of
//! `--stage`), each holding its [`Calc`]s, the formula as the lecture writes it with the
//! numbers put in; an [`Explanation`] holds one pixel's steps in the order the tracer took
//! them. The stage modules beside this one fill them in; the printers only read them.

use serde::Serialize;

use crate::ground::math::Color;

use super::formulas::Formula;

/// The stages a step can belong to (`--stage`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The viewing ray through the pixel.
    Camera,
    /// Ray-sphere tests, the closest sphere hit and its normal.
    Sphere,
    /// Ray-polygon and ray-triangle tests and the closest polygon or triangle hit.
    Polygon,
    /// Ray-cylinder tests and the closest cylinder hit.
    Cylinder,
    /// Ray-cone tests and the closest cone hit.
    Cone,
    /// Local intensity: ambient, diffuse and highlight terms.
    Shading,
    /// Shadow rays.
    Shadow,
    /// Reflection rays.
    Reflection,
    /// Refraction rays and total internal reflection.
    Refraction,
    /// Texture lookups.
    Texture,
    /// What each ray brings back, and the pixel's colour.
    Sum,
    /// How the accelerator found each hit: nodes visited, volumes missed, objects tested
    /// (only when asked for: [`super::explain_with_search`]).
    Search,
}

/// One calculation: the formula, with numbers, and what comes out.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calc {
    /// A line of its catalogue entry (for a polygon edge, with the edge's numbers).
    pub formula: String,
    /// The catalogue entry ([`super::formulas::Formula::id`]).
    pub formula_id: &'static str,
    /// Where the formula comes from: `slide 15`, or `addition: Phong 1975`.
    pub source: String,
    /// The same with the numbers put in (empty when there is nothing to substitute).
    pub numbers: String,
    /// The result, as printed.
    pub result: String,
    /// The result as numbers (full precision), for programs; empty for a verdict.
    pub value: Vec<f64>,
}

/// One step of the explanation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    /// Which stage it belongs to.
    pub stage: Stage,
    /// The ray it explains: its number in the tree ([`crate::record::raytree::RayNode::id`]), or
    /// `None` for the pixel's own step.
    pub id: Option<u32>,
    /// That ray's depth in the tree (1 for a viewing ray, 0 for the pixel).
    pub depth: u32,
    /// Which ray: its path from the viewing ray, e.g. `viewing > reflection`.
    pub ray: String,
    /// The ray this step spawns or declines, when it is about one (a shadow, reflection or
    /// refraction ray of `id`): its number.
    pub about: Option<u32>,
    /// The catalogue id of its formula, if it has one.
    pub formula: Option<&'static str>,
    /// What the step is about.
    pub title: String,
    /// The calculations, in order.
    pub calcs: Vec<Calc>,
    /// The conclusion (which root is kept, why a ray stops, ...).
    pub verdict: Option<String>,
    /// Where the tracer's kernels differ from the lecture's formula, or other remarks.
    pub note: Option<String>,
    /// Where this step departs from the slides' pseudocode, and why.
    pub departure: Option<String>,
}

impl Step {
    /// The heading of its ray: `#4 viewing > refraction`, or `pixel`.
    #[must_use]
    pub fn heading(&self) -> String {
        match self.id {
            Some(id) => format!("#{id} {}", self.ray),
            None => self.ray.clone(),
        }
    }
}

/// The explanation of one pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Explanation {
    /// The scene file.
    pub scene: String,
    /// `[x, y]`.
    pub pixel: [u32; 2],
    /// The pixel's colour, as the tracer computed it.
    pub color: Color,
    /// How many rays the pixel's tree has (`#1` to `#rays`).
    pub rays: u32,
    /// What is explained when not every ray is: the ray chosen and its ancestors, or the
    /// rays left out below a depth (printed under the header).
    pub context: Vec<String>,
    /// The steps, in the order the tracer took them.
    pub steps: Vec<Step>,
}

impl Explanation {
    /// Only the steps of these stages (all when `stages` is empty).
    #[must_use]
    pub fn only(mut self, stages: &[Stage]) -> Self {
        if !stages.is_empty() {
            self.steps.retain(|s| stages.contains(&s.stage));
        }
        self
    }
}

/// A calculation with the formula `line` of catalogue entry `f`, cited where that line comes
/// from ([`Formula::source_of`]; non-finite numbers are left out of `value`).
pub(super) fn calc(
    f: &Formula,
    line: &str,
    numbers: String,
    result: String,
    value: Vec<f64>,
) -> Calc {
    Calc {
        formula: line.to_string(),
        formula_id: f.id,
        source: f.source_of(line).to_string(),
        numbers,
        result,
        value: value.into_iter().filter(|v| v.is_finite()).collect(),
    }
}
