//! A scene case: the scene rendered through the student's stages and through the
//! reference, compared pixel by pixel, then, where a pixel differs, ray by ray.
//!
//! ```text
//! 1. render every pixel both ways, keeping each pixel's colour and number of rays
//! 2. a guard that caught a broken promise (NaN, t ≤ 0, a non-unit direction) is the finding
//! 3. for the pixels whose colours differ (in scan order): diff the two ray trees, take the
//!    first difference, call the method that computed it with the reference's inputs there
//!    (attribute); a wrong answer is the finding, an agreeing one was rounding, amplified
//! 4. no finding: pixels with the same colour but not the same rays depart from the lecture
//!    without changing the picture: the first of them is a note
//! ```

use crate::ground::error::Result;
use crate::ground::math::{Color, UNIT_ROUNDOFF};
use crate::record::raytree::{PixelTree, TreeRecorder};
use crate::record::recorder::{Outcome, RayStart, Recorder};
use crate::search::ObjectList;
use crate::stages::kernels::Robust;

use crate::stages::Stages;
use crate::teach::diff::{diff_trees, Difference, Tolerances};
use crate::teach::explain::formulas::formula;
use crate::tracer::Tracer;

use super::attribute::{attribute, ray_of_call, Blame};
use super::call::Call;
use super::cases::SceneCase;
use super::compare::Tolerance;
use super::finding::{Finding, Status};
use super::guard::Guarded;
use super::hints;

/// The most differing pixels whose trees are compared before the case gives up looking.
pub const MAX_PIXELS_EXAMINED: usize = 64;

/// What a scene case found.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneOutcome {
    /// Passed or failed.
    pub status: Status,
    /// One line.
    pub summary: String,
    /// The first wrong quantity.
    pub finding: Option<Finding>,
    /// Departures that change no colour.
    pub notes: Vec<String>,
}

/// Counts the rays of a pixel (traced or not), and, when it is given somewhere to say so,
/// tells which ray is being traced: its number in the pixel's tree (rays are numbered in
/// the order they start, as [`TreeRecorder`] numbers them) and its path.
#[derive(Default)]
struct Rays<'t> {
    count: u64,
    open: Vec<(u64, String)>,
    tell: Option<&'t dyn Fn(Option<String>)>,
}

impl Rays<'_> {
    fn tell_open(&self) {
        if let Some(tell) = self.tell {
            tell(self.open.last().map(|(id, _)| {
                let path: Vec<&str> = self.open.iter().map(|(_, label)| label.as_str()).collect();
                format!("#{id} {}", path.join(" > "))
            }));
        }
    }
}

impl Recorder for Rays<'_> {
    fn enter(&mut self, ray: &RayStart) {
        self.count += 1;
        if self.tell.is_some() {
            let label = match (ray.kind, ray.light) {
                (crate::ground::ray::RayKind::Shadow, Some(light)) => {
                    format!("shadow (light {light})")
                }
                (kind, _) => kind.name().to_string(),
            };
            self.open.push((self.count, label));
            self.tell_open();
        }
    }
    fn leave(&mut self, _outcome: Outcome, _color: Color) {
        if self.open.pop().is_some() {
            self.tell_open();
        }
    }
    fn not_traced(&mut self, _ray: &RayStart, _reason: Outcome) {
        self.count += 1;
    }
}

/// Who hears of each pixel, and of each ray, as it is traced.
type Tell<'t> = (&'t dyn Fn(u32, u32), &'t dyn Fn(Option<String>));

/// Every pixel's colour and number of rays, row by row; `tell`, when given, hears of each
/// pixel and ray as it is traced.
fn render<K: Stages>(
    tracer: &Tracer<'_>,
    kernels: &K,
    tell: Option<Tell<'_>>,
) -> Vec<(Color, u64)> {
    let camera = &tracer.scene.camera;
    let mut pixels = Vec::with_capacity((camera.width * camera.height) as usize);
    for y in 0..camera.height {
        for x in 0..camera.width {
            if let Some((pixel, _)) = tell {
                pixel(x, y);
            }
            let mut rays = Rays {
                tell: tell.map(|(_, ray)| ray),
                ..Rays::default()
            };
            let color = tracer.trace_pixel_with(kernels, &ObjectList, x, y, &mut rays);
            pixels.push((color, rays.count));
        }
    }
    pixels
}

fn tree<K: Stages>(tracer: &Tracer<'_>, kernels: &K, (x, y): (u32, u32)) -> PixelTree {
    let mut recorder = TreeRecorder::new(tracer.scene);
    tracer.trace_pixel_with(kernels, &ObjectList, x, y, &mut recorder);
    recorder.trees.remove(0)
}

/// A finding for a difference that no call explains: the two values as the trees have them.
fn unexplained(difference: &Difference) -> Finding {
    let formula_id = match difference.quantity.name() {
        "local" => Some("shading.local"),
        "color" => Some("recursion.sum"),
        "weight" => Some("recursion.weight"),
        _ => None,
    };
    Finding {
        ray: Some(difference.ray()),
        quantity: difference.quantity.name().to_string(),
        yours: difference.b.to_string(),
        reference: difference.a.to_string(),
        detail: difference.delta.map_or_else(String::new, |d| {
            format!(
                "|Δ| = {d:.3e} > {:.3e}",
                difference.tolerance.unwrap_or(0.0)
            )
        }),
        formulas: formula_id
            .map(|id| vec![format!("{id}: {}", formula(id).text)])
            .unwrap_or_default(),
        ..Finding::default()
    }
}

/// The ray whose local intensity a light's term belongs to, when the first difference is
/// what a shadow ray's light adds and the call is that term: the shadow ray's parent, with
/// the light, `#1 viewing (light 0)`.
fn light_term_ray(first: &Difference, reference: &PixelTree, call: &Call) -> Option<String> {
    if !matches!(call, Call::LightIntensity(_)) {
        return None;
    }
    let shadow = crate::teach::diff::find(reference, first.a_id?)?;
    let light = shadow.node.light?;
    let parent = shadow.parent?;
    let named = crate::teach::diff::find(reference, parent.id)?;
    Some(format!("#{} {} (light {light})", parent.id, named.path))
}

/// A failed scene case's outcome.
fn failed(finding: Finding, summary: String) -> SceneOutcome {
    SceneOutcome {
        status: Status::Failed,
        summary,
        finding: Some(finding),
        notes: Vec::new(),
    }
}

/// True when the student's colour `b` is not the reference's `a`: apart by more than the
/// tree diff's colour tolerance `color_k`, or not a number at all.
fn colors_differ(a: Color, b: Color, color_k: f64) -> bool {
    let scale = 1f64.max(a.abs().max_element()).max(b.abs().max_element());
    (a - b).abs().max_element() > color_k * UNIT_ROUNDOFF * scale
        || !crate::ground::math::is_finite3(b)
}

/// How far apart two colours of a pixel are, as a picture shows them: the largest
/// difference of their components, each clamped to the picture's range.
///
/// ```text
/// error = max over r, g, b of |clamp(a, 0, 1) − clamp(b, 0, 1)|     (∞ when b is not a number)
/// ```
fn pixel_error(a: Color, b: Color) -> f64 {
    if !crate::ground::math::is_finite3(b) {
        return f64::INFINITY;
    }
    let clamp = |c: Color| c.clamp(Color::ZERO, Color::ONE);
    (clamp(a) - clamp(b)).abs().max_element()
}

/// A pixel's error as a report says it: in 255ths of the picture's range when it shows,
/// as a number when it is smaller than that.
fn error_text(error: f64) -> String {
    if !error.is_finite() {
        "not a number".to_string()
    } else if error * 255.0 >= 0.5 {
        format!("{:.0}/255", error * 255.0)
    } else {
        format!("{error:.1e} (less than 1/255)")
    }
}

/// The order in which differing pixels are looked at: the largest error first, then in
/// scan order.
fn by_error(differing: &[usize], errors: &[f64]) -> Vec<usize> {
    let mut order = differing.to_vec();
    order.sort_by(|&i, &j| errors[j].total_cmp(&errors[i]).then(i.cmp(&j)));
    order
}

/// The summary of a scene case that passed: no mistake was found in the pixels examined,
/// so its `differing` pixels are put down to rounding that the scene made larger.
fn passed_summary(size: &str, differing: usize) -> String {
    if differing > 0 {
        format!(
            "{size}: every pixel agrees with the reference, but for {differing} whose difference is rounding made larger by the scene (every call there answers as the reference does)"
        )
    } else {
        format!("{size}: every pixel agrees with the reference")
    }
}

/// A scene rendered both ways, and what it takes to look closer at one of its pixels.
struct Renders<'a, K: Stages> {
    tracer: Tracer<'a>,
    guard: &'a Guarded<'a, K>,
    student: &'a K,
    tolerance: &'a Tolerance,
    /// The reference's colour and number of rays, pixel by pixel, row by row.
    reference: Vec<(Color, u64)>,
    /// The student's, through the guard.
    yours: Vec<(Color, u64)>,
}

impl<K: Stages> Renders<'_, K> {
    /// The pixel of index `i` in scan order.
    fn pixel_at(&self, i: usize) -> (u32, u32) {
        let width = self.tracer.scene.camera.width as usize;
        ((i % width) as u32, (i / width) as u32)
    }

    /// The reference's and the student's ray trees of `pixel`.
    fn trees(&self, pixel: (u32, u32)) -> (PixelTree, PixelTree) {
        (
            tree(&self.tracer, &Robust, pixel),
            tree(&self.tracer, self.guard, pixel),
        )
    }

    /// The finding when the guard caught a broken promise (NaN, t ≤ 0, a non-unit
    /// direction), and its summary.
    fn broken_promise(&self, size: &str) -> Option<(Finding, String)> {
        let (Some(violation), call) = (self.guard.violation(), self.guard.violation_call()) else {
            return None;
        };
        let (x, y) = violation.pixel.unwrap_or((0, 0));
        let mut finding = Finding {
            pixel: violation.pixel.map(|(x, y)| [x, y]),
            call: Some(violation.call.clone()),
            quantity: violation.quantity.clone(),
            yours: violation.answer.clone(),
            detail: violation.problem.clone(),
            ..Finding::default()
        };
        if let Some(call) = call {
            self.explain_broken_call(&mut finding, &call, (x, y));
        }
        let summary = format!(
            "{size}: your {} returned {} at pixel ({x}, {y}), which the tracer cannot use",
            violation.method, violation.answer
        );
        Some((finding, summary))
    }

    /// Fills in what the guard's finding at `pixel` does not have from the call that broke
    /// the promise: the ray it was made for, the reference's answer, a hint, the inputs and
    /// the formulas.
    fn explain_broken_call(&self, finding: &mut Finding, call: &Call, pixel: (u32, u32)) {
        let reference_answer = call.run(&Robust);
        let tree = tree(&self.tracer, &Robust, pixel);
        finding.ray = ray_of_call(&tree, call).and_then(|node| {
            crate::teach::diff::find(&tree, node.id).map(|f| format!("#{} {}", node.id, f.path))
        });
        let yours_answer = call.run(self.student);
        finding.hint = hints::hint(call, &yours_answer, &reference_answer);
        finding.reference = reference_answer.text();
        let of_call = Finding::for_call(call);
        finding.inputs = of_call.inputs;
        finding.formulas = of_call.formulas;
    }

    /// The pixels whose colours differ, by index in scan order.
    fn differing(&self) -> Vec<usize> {
        let color_k = Tolerances::default().get(crate::teach::diff::Quantity::Color);
        (0..self.reference.len())
            .filter(|&i| colors_differ(self.reference[i].0, self.yours[i].0, color_k))
            .collect()
    }

    /// Each pixel's error ([`pixel_error`]), in scan order.
    fn errors(&self) -> Vec<f64> {
        self.reference
            .iter()
            .zip(&self.yours)
            .map(|(a, b)| pixel_error(a.0, b.0))
            .collect()
    }

    /// The first wrong quantity of the pixel that differs most with a mistake behind it,
    /// among the [`MAX_PIXELS_EXAMINED`] `differing` pixels that differ most, and its pixel
    /// (by index); `None` when each of them differs only by rounding that the scene made
    /// larger.
    fn first_mistake(&self, differing: &[usize], errors: &[f64]) -> Option<(Finding, usize)> {
        by_error(differing, errors)
            .into_iter()
            .take(MAX_PIXELS_EXAMINED)
            .find_map(|i| {
                let pixel = self.pixel_at(i);
                let mut finding = self.mistake_at(pixel)?;
                finding.pixel = Some([pixel.0, pixel.1]);
                Some((finding, i))
            })
    }

    /// The finding at `pixel`, whose colours differ: the first difference of its two ray
    /// trees, blamed on the call that computed it. `None` when there is no difference, or
    /// that call answers as the reference does: rounding, made larger by the scene.
    fn mistake_at(&self, pixel: (u32, u32)) -> Option<Finding> {
        let (a, b) = self.trees(pixel);
        let diff = diff_trees(&a, &b, &Tolerances::default());
        let first = diff.first()?;
        match self.blame(first, &a, &b) {
            Blame::Mistake(call, wrong) => {
                let mut finding = Finding::of_call(&call, &wrong);
                finding.ray = Some(light_term_ray(first, &a, &call).unwrap_or_else(|| first.ray()));
                Some(finding)
            }
            Blame::Amplified | Blame::Note(_) => None,
            Blame::Unexplained => Some(unexplained(first)),
        }
    }

    /// What the first difference of a pixel's two trees, the reference's `a` and the
    /// student's `b`, is put down to.
    fn blame(&self, first: &Difference, a: &PixelTree, b: &PixelTree) -> Blame {
        attribute(first, a, b, self.tracer.scene, self.student, self.tolerance)
    }

    /// True when pixel `i` traces another number of rays than the reference's.
    fn other_rays(&self, i: usize) -> bool {
        self.reference[i].1 != self.yours[i].1
    }

    /// A note on the first pixel that traces other rays than the reference's: rays the
    /// lecture would not shoot (or misses one it would), without changing a colour.
    fn other_rays_note(&self) -> Option<String> {
        let i = (0..self.reference.len()).find(|&i| self.other_rays(i))?;
        let pixel = self.pixel_at(i);
        let (a, b) = self.trees(pixel);
        let diff = diff_trees(&a, &b, &Tolerances::default());
        let first = diff.first()?;
        let text = match self.blame(first, &a, &b) {
            Blame::Note(text) => text,
            _ => format!("{first}"),
        };
        let count = (0..self.reference.len())
            .filter(|&i| self.other_rays(i))
            .count();
        Some(format!(
            "pixel ({}, {}), {}: {text} ({count} pixel(s) trace other rays than the reference, with the same colours)",
            pixel.0,
            pixel.1,
            first.ray()
        ))
    }
}

/// Runs a scene case: `guard` wraps `student` (the caller keeps it, to know the pixel if
/// the student's code panics).
///
/// # Errors
/// If the scene does not load.
pub fn run_scene<K: Stages>(
    guard: &Guarded<'_, K>,
    student: &K,
    case: &SceneCase,
    tolerance: &Tolerance,
) -> Result<SceneOutcome> {
    let scene = case.load()?;
    let tracer = Tracer::new(&scene);
    let (width, height) = (scene.camera.width, scene.camera.height);
    let reference = render(&tracer, &Robust, None);
    let pixel = |x, y| guard.set_pixel(x, y);
    let ray = |ray| guard.set_ray(ray);
    let yours = render(&tracer, guard, Some((&pixel, &ray)));
    let renders = Renders {
        tracer,
        guard,
        student,
        tolerance,
        reference,
        yours,
    };
    let size = format!("{} at {width}×{height}", case.name);
    if let Some((finding, summary)) = renders.broken_promise(&size) {
        return Ok(failed(finding, summary));
    }
    let differing = renders.differing();
    let errors = renders.errors();
    if let Some((finding, i)) = renders.first_mistake(&differing, &errors) {
        let (x, y) = renders.pixel_at(i);
        let visible = differing
            .iter()
            .filter(|&&j| errors[j] * 255.0 >= 0.5)
            .count();
        let summary = format!(
            "{size}: {} of {} pixels differ ({visible} by 1/255 or more); pixel ({x}, {y}) differs by {}, and its first wrong quantity is {}",
            differing.len(),
            renders.reference.len(),
            error_text(errors[i]),
            finding.quantity,
        );
        return Ok(failed(finding, summary));
    }
    Ok(SceneOutcome {
        status: Status::Passed,
        summary: passed_summary(&size, differing.len()),
        finding: None,
        notes: renders.other_rays_note().into_iter().collect(),
    })
}
