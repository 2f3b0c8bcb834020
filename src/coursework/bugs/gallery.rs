//! The gallery of lesson 14: each classic mistake's picture beside the reference's, and
//! what the grader finds (`whitted coursework bugs -o DIR`).
//!
//! ```text
//! for each mistake:
//!   left   the scene through the reference's stages
//!   right  the same scene through the mistake's stages, pixel by pixel behind the grader's
//!          guard: a pixel where the mistake broke a promise the tracer relies on (t ≤ 0, a
//!          normal that is not unit) is painted magenta, since the tracer refuses to go on
//!          with such an answer
//!   both   a frame around the pixel of the grader's finding
//!   text   the finding of the grader's scene case on that scene: pixel and ray, the
//!          quantity (the mistake's value and the reference's), the hint
//! ```

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::ground::error::{Error, Result};
use crate::ground::math::Color;
use crate::output;
use crate::record::recorder::NoRecorder;
use crate::scene::Scene;
use crate::search::ObjectList;
use crate::stages::kernels::Robust;
use crate::stages::Stages;
use crate::teach::strip::contact_sheet;
use crate::tracer::render::Image;
use crate::tracer::Tracer;

use super::super::assignment::Assignment;
use super::super::cases::{scene_text, SceneCase};
use super::super::compare::Tolerance;
use super::super::finding::Finding;
use super::super::guard::Guarded;
use super::super::scene_case::run_scene;
use super::bounce::{EtaInverted, NormalNotTurned};
use super::intersection::{NegativeT, NoOffset, NormalNotUnit};
use super::recursion::BothByKs;
use super::shading::MirroredWrongSign;
use super::shadows::OneMinusKt;

/// One mistake of the gallery.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bug {
    /// The image's name: `14-{slug}.png`.
    pub slug: &'static str,
    /// The label over its panel (the font has capitals, digits and `+-().,:/`).
    pub label: &'static str,
    /// What the mistake is, in the lecture's symbols.
    pub title: &'static str,
    /// The assignment whose method it gets wrong.
    pub assignment: Assignment,
    /// The built-in scene that shows it ([`super::super::cases::SCENES`]).
    pub scene: &'static str,
}

/// The gallery, in the lesson's order.
pub const GALLERY: [Bug; 8] = [
    Bug {
        slug: "no-offset",
        label: "NO OFFSET",
        title: "shadow acne: no offset, any root t > 0 taken",
        assignment: Assignment::Sphere,
        scene: "scenes/lessons/02-sphere.json",
    },
    Bug {
        slug: "eta-inverted",
        label: "ETA I/ETA T INVERTED",
        title: "ηr = ηt / ηi, upside down",
        assignment: Assignment::Refraction,
        scene: "scenes/lessons/07-refraction.json",
    },
    Bug {
        slug: "normal-not-turned",
        label: "NORMAL NOT TURNED",
        title: "the normal not turned to face the ray inside the glass",
        assignment: Assignment::Refraction,
        scene: "scenes/lessons/07-refraction.json",
    },
    Bug {
        slug: "normal-not-unit",
        label: "N NOT DIVIDED BY R",
        title: "n = p − c, not divided by R: not unit",
        assignment: Assignment::Sphere,
        scene: "scenes/coursework/spheres.json",
    },
    Bug {
        slug: "phong-sign",
        label: "RL MIRRORED THE WRONG WAY",
        title: "Rl = L − 2 (n · L) n, the sign of Phong's R wrong",
        assignment: Assignment::Shading,
        scene: "scenes/lessons/04-local.json",
    },
    Bug {
        slug: "one-minus-kt",
        label: "FILTERED BY 1 - KT",
        title: "the shadow ray filtered by (1 − Kt)",
        assignment: Assignment::Shadows,
        scene: "scenes/cornell.json",
    },
    Bug {
        slug: "both-by-ks",
        label: "BOTH BRANCHES BY KS",
        title: "both branches weighted by Ks",
        assignment: Assignment::Recursion,
        scene: "scenes/lessons/08-recursion.json",
    },
    Bug {
        slug: "negative-t",
        label: "NEGATIVE T0 TAKEN",
        title: "t0 taken when t0 < 0",
        assignment: Assignment::Sphere,
        scene: "scenes/coursework/spheres.json",
    },
];

/// A mistake shown: its contact sheet and the grader's verdict.
#[derive(Clone, Debug)]
pub struct Shown {
    /// The mistake.
    pub bug: Bug,
    /// The reference's picture and the mistake's, side by side.
    pub sheet: Image,
    /// How many pixels the guard painted magenta.
    pub caught: usize,
    /// The grader's one-line summary of the scene case.
    pub summary: String,
    /// The grader's first wrong quantity; `None` when the case passes.
    pub finding: Option<Finding>,
}

/// The colour of a pixel whose answer the guard refused.
const CAUGHT: Color = Color::new(1.0, 0.0, 1.0);

/// Renders `bug` beside the reference and grades it on its scene.
///
/// # Errors
/// A built-in scene that does not load.
pub fn show(bug: Bug) -> Result<Shown> {
    match bug.slug {
        "no-offset" => show_with(bug, &NoOffset),
        "eta-inverted" => show_with(bug, &EtaInverted),
        "normal-not-turned" => show_with(bug, &NormalNotTurned),
        "normal-not-unit" => show_with(bug, &NormalNotUnit),
        "phong-sign" => show_with(bug, &MirroredWrongSign),
        "one-minus-kt" => show_with(bug, &OneMinusKt),
        "both-by-ks" => show_with(bug, &BothByKs),
        _ => show_with(bug, &NegativeT),
    }
}

fn show_with<K: Stages>(bug: Bug, stages: &K) -> Result<Shown> {
    let (text, path) = scene_text(bug.scene, None)?;
    let case = SceneCase {
        name: bug.scene.to_string(),
        text,
        path,
        size: None,
    };
    let scene = case.load()?;
    let outcome = run_scene(&Guarded::new(stages), stages, &case, &Tolerance::default())?;
    let mut reference = render(&scene, &Robust).0;
    let (mut wrong, caught) = render(&scene, stages);
    if let Some([x, y]) = outcome.finding.as_ref().and_then(|f| f.pixel) {
        frame(&mut reference, x, y);
        frame(&mut wrong, x, y);
    }
    let sheet = contact_sheet(&[
        ("REFERENCE".to_string(), reference),
        (bug.label.to_string(), wrong),
    ]);
    Ok(Shown {
        bug,
        sheet,
        caught,
        summary: outcome.summary,
        finding: outcome.finding,
    })
}

/// Every pixel of `scene` through `stages`, each behind a guard of its own; a pixel whose
/// guard caught a broken promise is [`CAUGHT`]. Returns the image and how many such
/// pixels there are.
fn render<K: Stages>(scene: &Scene, stages: &K) -> (Image, usize) {
    let tracer = Tracer::new(scene);
    let (width, height) = (scene.camera.width, scene.camera.height);
    let mut pixels = Vec::with_capacity(width as usize * height as usize);
    let mut caught = 0;
    for y in 0..height {
        for x in 0..width {
            let guard = Guarded::new(stages);
            let color = tracer.trace_pixel_with(&guard, &ObjectList, x, y, &mut NoRecorder);
            if guard.violation().is_some() {
                caught += 1;
                pixels.push(CAUGHT);
            } else {
                pixels.push(color);
            }
        }
    }
    (
        Image {
            width,
            height,
            pixels,
        },
        caught,
    )
}

/// Draws a square frame around pixel `(x, y)`: white 5 pixels from it, black 6, wide
/// enough to leave a small highlight inside it visible; clipped at the image's edges.
fn frame(image: &mut Image, x: u32, y: u32) {
    for dy in -6i64..=6 {
        for dx in -6i64..=6 {
            let color = match dx.abs().max(dy.abs()) {
                5 => Color::ONE,
                6 => Color::ZERO,
                _ => continue,
            };
            let (px, py) = (i64::from(x) + dx, i64::from(y) + dy);
            if px >= 0 && py >= 0 && px < i64::from(image.width) && py < i64::from(image.height) {
                image.pixels[(py * i64::from(image.width) + px) as usize] = color;
            }
        }
    }
}

/// What the gallery prints under one picture: the grader's summary and the first lines of
/// its finding (pixel and ray, the quantity, the hint).
#[must_use]
pub fn finding_text(shown: &Shown, image: &Path) -> String {
    let mut text = format!(
        "{}: {}, graded as the {} assignment\n",
        image.display(),
        shown.bug.title,
        shown.bug.assignment
    );
    let _ = writeln!(text, "  {}", shown.summary);
    if shown.caught > 0 {
        let _ = writeln!(
            text,
            "  magenta: {} pixel(s) where the guard refused an answer",
            shown.caught
        );
    }
    if let Some(f) = &shown.finding {
        let mut place = Vec::new();
        if let Some([x, y]) = f.pixel {
            place.push(format!("pixel ({x}, {y})"));
        }
        if let Some(ray) = &f.ray {
            place.push(format!("ray {ray}"));
        }
        let _ = writeln!(text, "  first: {}", place.join(", "));
        if f.ray.as_deref().is_some_and(|r| r.contains("(B: #")) {
            let _ = writeln!(
                text,
                "  (a ray's number is its place in the reference's tree; B: # is the same ray's in yours)"
            );
        }
        let _ = writeln!(text, "  {}: yours {}", f.quantity, f.yours);
        if !f.reference.is_empty() {
            let pad = " ".repeat(f.quantity.chars().count());
            let _ = writeln!(text, "  {pad}  reference {}", f.reference);
        }
        if let Some(hint) = &f.hint {
            let _ = writeln!(text, "  hint: {hint}");
        }
    }
    text
}

/// Writes `14-{slug}.png` of every mistake (or only of the one named `only`) into
/// `folder` and returns what the gallery prints: each image's name with its
/// [`finding_text`].
///
/// # Errors
/// [`Error::Usage`] for an `only` that names no mistake; a scene that does not load, an
/// image that cannot be written.
pub fn write_gallery(folder: &Path, only: Option<&str>) -> Result<String> {
    if let Some(name) = only.filter(|n| !GALLERY.iter().any(|b| b.slug == *n)) {
        let names: Vec<&str> = GALLERY.iter().map(|b| b.slug).collect();
        return Err(Error::Usage(format!(
            "--only {name:?} names no mistake of the gallery; expected one of {}",
            names.join(", ")
        )));
    }
    let mut text = String::new();
    let chosen = GALLERY
        .into_iter()
        .filter(|b| only.is_none_or(|n| n == b.slug));
    for (i, bug) in chosen.enumerate() {
        let shown = show(bug)?;
        let path: PathBuf = folder.join(format!("14-{}.png", bug.slug));
        output::atomic::check_writable(&path)?;
        output::png::write_png(&shown.sheet, &path, false)?;
        if i > 0 {
            text.push('\n');
        }
        text.push_str(&finding_text(&shown, &path));
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_mistake_differs_from_the_reference_and_the_grader_names_it() {
        for bug in GALLERY {
            let shown = show(bug).unwrap();
            let finding = shown.finding.as_ref().unwrap_or_else(|| {
                panic!("{}: the grader finds nothing: {}", bug.slug, shown.summary)
            });
            assert!(finding.pixel.is_some(), "{}: {finding:?}", bug.slug);
            assert!(finding.hint.is_some(), "{}: {finding:?}", bug.slug);
            let text = finding_text(&shown, Path::new("x.png"));
            assert!(
                text.contains(bug.title) && text.contains("hint: "),
                "{text}"
            );
        }
    }

    #[test]
    fn a_broken_promise_is_painted_and_a_wrong_colour_is_not() {
        let unit = show(GALLERY[3]).unwrap();
        assert_eq!(unit.bug.slug, "normal-not-unit");
        assert!(unit.caught > 0);
        assert!(unit.sheet.pixels.contains(&CAUGHT));
        let kt = show(GALLERY[5]).unwrap();
        assert_eq!((kt.bug.slug, kt.caught), ("one-minus-kt", 0));
    }

    #[test]
    fn only_a_mistake_of_the_gallery_can_be_chosen() {
        let error = write_gallery(Path::new("."), Some("no-such")).unwrap_err();
        assert!(error
            .to_string()
            .contains("expected one of no-offset, eta-inverted"));
    }

    #[test]
    fn the_frame_is_clipped_at_the_edges() {
        let mut image = Image {
            width: 8,
            height: 8,
            pixels: vec![Color::splat(0.5); 64],
        };
        frame(&mut image, 0, 0);
        assert_eq!(image.get(5, 0), Color::ONE);
        assert_eq!(image.get(6, 6), Color::ZERO);
        assert_eq!(image.get(4, 4), Color::splat(0.5));
        assert_eq!(image.get(0, 0), Color::splat(0.5));
    }
}
