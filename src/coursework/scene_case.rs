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

/// Counts the rays of a pixel (traced or not).
#[derive(Default)]
struct Rays(u64);

impl Recorder for Rays {
    fn enter(&mut self, _ray: &RayStart) {
        self.0 += 1;
    }
    fn not_traced(&mut self, _ray: &RayStart, _reason: Outcome) {
        self.0 += 1;
    }
}

/// Every pixel's colour and number of rays, row by row.
fn render<K: Stages>(
    tracer: &Tracer<'_>,
    kernels: &K,
    guard_pixel: impl Fn(u32, u32),
) -> Vec<(Color, u64)> {
    let camera = &tracer.scene.camera;
    let mut pixels = Vec::with_capacity((camera.width * camera.height) as usize);
    for y in 0..camera.height {
        for x in 0..camera.width {
            guard_pixel(x, y);
            let mut rays = Rays::default();
            let color = tracer.trace_pixel_with(kernels, &ObjectList, x, y, &mut rays);
            pixels.push((color, rays.0));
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
    let reference = render(&tracer, &Robust, |_, _| {});
    let yours = render(&tracer, guard, |x, y| guard.set_pixel(x, y));
    let size = format!("{} at {width}×{height}", case.name);
    let failed = |finding: Finding, summary: String| SceneOutcome {
        status: Status::Failed,
        summary,
        finding: Some(finding),
        notes: Vec::new(),
    };

    // A broken promise: the guard has the call.
    if let (Some(violation), call) = (guard.violation(), guard.violation_call()) {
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
            let reference_answer = call.run(&Robust);
            let tree = tree(&tracer, &Robust, (x, y));
            finding.ray = ray_of_call(&tree, &call).and_then(|node| {
                crate::teach::diff::find(&tree, node.id).map(|f| format!("#{} {}", node.id, f.path))
            });
            let yours_answer = call.run(student);
            finding.hint = hints::hint(&call, &yours_answer, &reference_answer);
            finding.reference = reference_answer.text();
            let of_call = Finding::for_call(&call);
            finding.inputs = of_call.inputs;
            finding.formulas = of_call.formulas;
        }
        let summary = format!(
            "{size}: your {} returned {} at pixel ({x}, {y}), which the tracer cannot use",
            violation.method, violation.answer
        );
        return Ok(failed(finding, summary));
    }

    // The pixels whose colours differ, and the rays of each.
    let color_k = Tolerances::default().get(crate::teach::diff::Quantity::Color);
    let differs = |a: Color, b: Color| {
        let scale = 1f64.max(a.abs().max_element()).max(b.abs().max_element());
        (a - b).abs().max_element() > color_k * UNIT_ROUNDOFF * scale
            || !crate::ground::math::is_finite3(b)
    };
    let pixel_at = |i: usize| ((i % width as usize) as u32, (i / width as usize) as u32);
    let differing: Vec<usize> = (0..reference.len())
        .filter(|&i| differs(reference[i].0, yours[i].0))
        .collect();
    let mut amplified = 0;
    for &i in differing.iter().take(MAX_PIXELS_EXAMINED) {
        let pixel = pixel_at(i);
        let a = tree(&tracer, &Robust, pixel);
        let b = tree(&tracer, guard, pixel);
        let diff = diff_trees(&a, &b, &Tolerances::default());
        let Some(first) = diff.first() else {
            amplified += 1;
            continue;
        };
        let mut finding = match attribute(first, &a, &b, &scene, student, tolerance) {
            Blame::Mistake(call, wrong) => {
                let mut finding = Finding::of_call(&call, &wrong);
                finding.ray = Some(first.ray());
                finding
            }
            Blame::Amplified | Blame::Note(_) => {
                amplified += 1;
                continue;
            }
            Blame::Unexplained => unexplained(first),
        };
        finding.pixel = Some([pixel.0, pixel.1]);
        let summary = format!(
            "{size}: {} of {} pixels differ; the first wrong quantity is {} at pixel ({}, {})",
            differing.len(),
            reference.len(),
            finding.quantity,
            pixel.0,
            pixel.1
        );
        return Ok(failed(finding, summary));
    }

    // No mistake: notes for rays the lecture would not shoot.
    let mut notes = Vec::new();
    if let Some(i) = (0..reference.len()).find(|&i| reference[i].1 != yours[i].1) {
        let pixel = pixel_at(i);
        let (a, b) = (tree(&tracer, &Robust, pixel), tree(&tracer, guard, pixel));
        if let Some(first) = diff_trees(&a, &b, &Tolerances::default()).first() {
            let text = match attribute(first, &a, &b, &scene, student, tolerance) {
                Blame::Note(text) => text,
                _ => format!("{first}"),
            };
            let count = (0..reference.len())
                .filter(|&i| reference[i].1 != yours[i].1)
                .count();
            notes.push(format!(
                "pixel ({}, {}), {}: {text} ({count} pixel(s) trace other rays than the reference, with the same colours)",
                pixel.0,
                pixel.1,
                first.ray()
            ));
        }
    }
    let mut summary = format!("{size}: every pixel agrees with the reference");
    if amplified > 0 {
        summary = format!(
            "{size}: every pixel agrees with the reference, but for {} whose difference is rounding made larger by the scene (every call there answers as the reference does)",
            differing.len()
        );
    }
    Ok(SceneOutcome {
        status: Status::Passed,
        summary,
        finding: None,
        notes,
    })
}
