//! `whitted explain`: one pixel's ray tree, worked out step by step with the lecture's
//! formulas.
//!
//! [`explain`] walks a [`PixelTree`] in the order the tracer built it and, for each ray
//! (headed by its number in the tree and its path, `#4 viewing > refraction`), recomputes
//! every stage with the formulas of [`formulas::CATALOGUE`]: the viewing ray,
//! one intersection test per object, the closest hit and its normal, the texture lookup,
//! the local intensity light by light with its shadow rays, the reflection and refraction
//! rays (or why they were not traced), and the sum `color = Il + Ks·Is + Kt·It`. Each
//! [`Step`] holds the formula as the lecture writes it, the same formula with the numbers
//! put in, and the result; each formula says where it comes from (the slide, or the paper
//! or book of one of the project's additions). Where the tracer's robust kernels give a
//! different number than the lecture's formula (a root next to zero, a hit the textbook
//! test would miss), the step says so in a note, and where the project departs from the
//! slides' pseudocode, in a departure. [`Explanation::ray`] and [`Explanation::down_to`]
//! keep one ray, or the rays down to a depth, of a tree too deep to read whole.
//!
//! Data flows one way: the tree and the scene in, an [`Explanation`] out; [`to_text`],
//! [`to_markdown`] and [`to_json`] only print it.
//!
//! Each stage of `--stage` has its file, named after the stage: `camera`, `sphere`,
//! `polygon` (with `plane` for the polygon's plane, where both polygon tests start,
//! `crossings` for concave polygons and `triangle`), `cylinder` (cylinders and cones),
//! `hit` (the closest hit they share), `texture`, `shading`, `shadow`, `reflection`,
//! `refraction` and `sum`. `walk` visits the tree in the tracer's order and calls them;
//! `step` holds the data they make, `focus` picks one ray or a depth, `format` how numbers
//! are printed, `print` the printers, and `slides` the lecture's slide numbers and titles
//! that every citation is checked against.

mod camera;
mod crossings;
mod cylinder;
mod focus;
mod format;
pub mod formulas;
mod hit;
#[cfg(doctest)]
mod lesson_answers;
mod plane;
mod polygon;
mod print;
mod reflection;
mod refraction;
mod search;
mod shading;
mod shadow;
pub mod slides;
mod sphere;
mod step;
mod sum;
mod texture;
mod triangle;
mod walk;

use crate::record::raytree::PixelTree;
use crate::tracer::Tracer;

pub use format::{num, signed_term, vec3};
pub use print::{to_json, to_markdown, to_text};
pub use step::{Calc, Explanation, Stage, Step};

use walk::Walker;

/// Explains `tree`, a pixel of `tracer`'s scene (from [`crate::tracer::render::trace_pixels`]).
#[must_use]
pub fn explain(tracer: &Tracer<'_>, tree: &PixelTree) -> Explanation {
    explain_walk(tracer, tree, false, None)
}

/// [`explain`] with the tests of the objects a ray misses folded: each ray's tests of
/// the objects it meets are written out, with the first `listed_misses` of those it
/// misses; the others are counted in one step ("7380 other objects missed"). A scene of
/// thousands of objects then costs a few steps per ray, not thousands.
#[must_use]
pub fn explain_folded(tracer: &Tracer<'_>, tree: &PixelTree, listed_misses: usize) -> Explanation {
    explain_walk(tracer, tree, false, Some(listed_misses))
}

/// [`explain`], with a step for each search the accelerator made ([`Stage::Search`]: the
/// nodes it visited, the volumes it found missed, the objects it tested).
#[must_use]
pub fn explain_with_search(tracer: &Tracer<'_>, tree: &PixelTree) -> Explanation {
    explain_walk(tracer, tree, true, None)
}

fn explain_walk(
    tracer: &Tracer<'_>,
    tree: &PixelTree,
    search: bool,
    listed_misses: Option<usize>,
) -> Explanation {
    let mut walker = Walker {
        scene: tracer.scene,
        kernels: tracer.kernels,
        accel: tracer.accelerator(),
        accel_choice: tracer.accel(),
        search,
        sampling: tracer.sampling,
        listed_misses,
        steps: Vec::new(),
    };
    let many = tree.samples.len() > 1;
    for (index, sample) in tree.samples.iter().enumerate() {
        let path = if many {
            format!("viewing {}", index + 1)
        } else {
            "viewing".to_string()
        };
        walker.node(sample, &path);
    }
    walker.pixel(tree);
    Explanation {
        scene: tree.scene.clone(),
        pixel: tree.pixel,
        color: tree.color,
        rays: u32::try_from(tree.nodes().count()).unwrap_or(u32::MAX),
        context: Vec::new(),
        steps: walker.steps,
    }
}
