//! What a student's program does: `render`, `trace` and `explain` through the student's
//! stages (behind the [`Guarded`] guard), and `check`, the grader.

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use crate::ground::error::{Error, Result};
use crate::ground::math::Color;
use crate::output;
use crate::record::raytree::{PixelTree, TreeRecorder};
use crate::record::recorder::NoRecorder;
use crate::scene::{self, LoadOptions, Scene};
use crate::search::ObjectList;
use crate::stages::kernels::Robust;

use crate::stages::Stages;
use crate::teach::diff::{diff_trees, to_text as diff_text, Tolerances};
use crate::teach::explain::{explain, to_text as explain_text, Stage};
use crate::tracer::render::Image;
use crate::tracer::Tracer;

use super::assignment::Assignment;
use super::cases::{builtin_cases, folder_cases, scene_text, Case};
use super::grade::{grade, Runner};
use super::guard::Guarded;
use super::report::Report;

/// Which scene to trace, and at what size.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SceneChoice {
    /// A scene file, or a built-in scene's name ([`super::cases::SCENES`]); `None` for the
    /// assignment's own scene.
    pub scene: Option<String>,
    /// The image width, if not the scene's.
    pub width: Option<u32>,
    /// The image height, if not the scene's.
    pub height: Option<u32>,
}

impl SceneChoice {
    /// Loads the chosen scene (a file first, then a built-in scene of that name).
    ///
    /// # Errors
    /// As [`scene::parse_with`], or [`Error::Read`] when there is no such file or scene.
    pub fn load(&self, assignment: Assignment) -> Result<Scene> {
        let name = self.scene.as_deref().unwrap_or(assignment.scene());
        let (text, path) = if Path::new(name).is_file() {
            let path = PathBuf::from(name);
            let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
                path: path.clone(),
                source,
            })?;
            (text, path)
        } else {
            scene_text(name, None)?
        };
        let options = LoadOptions {
            width: self.width,
            height: self.height,
            ..LoadOptions::default()
        };
        let mut scene = scene::parse_with(&text, &path, &options)?;
        let (w, h) = (
            self.width.unwrap_or(scene.camera.width),
            self.height.unwrap_or(scene.camera.height),
        );
        if w == 0 || h == 0 {
            return Err(Error::Usage(format!(
                "--width and --height must be at least 1, not {w}×{h}"
            )));
        }
        scene = scene.with_size(w, h);
        Ok(scene)
    }
}

/// Prints the guard's first broken promise, if any, as a warning.
fn warn_violation<K: Stages>(guard: &Guarded<'_, K>) {
    if let Some(v) = guard.violation() {
        let at = v
            .pixel
            .map_or_else(String::new, |(x, y)| format!(" at pixel ({x}, {y})"));
        eprintln!(
            "warning: your {}{at} returned {}: {}; the reference's answer was used instead ({})",
            v.method, v.answer, v.problem, v.call
        );
    }
}

/// Renders `scene` through `kernels`, rows in parallel.
fn render_image<K: Stages>(scene: &Scene, kernels: &K) -> Image {
    let tracer = Tracer::new(scene);
    let (width, height) = (scene.camera.width, scene.camera.height);
    let rows: Vec<Vec<Color>> = (0..height)
        .into_par_iter()
        .map(|y| {
            (0..width)
                .map(|x| tracer.trace_pixel_with(kernels, &ObjectList, x, y, &mut NoRecorder))
                .collect()
        })
        .collect();
    Image {
        width,
        height,
        pixels: rows.concat(),
    }
}

/// `render`: the scene through the student's stages (or the reference's), to a PNG.
///
/// # Errors
/// A scene that does not load, an output that cannot be written.
pub fn render<K: Stages>(
    assignment: Assignment,
    student: &K,
    choice: &SceneChoice,
    output: &Path,
    reference: bool,
) -> Result<()> {
    let scene = choice.load(assignment)?;
    output::atomic::check_writable(output)?;
    let guard = Guarded::new(student);
    let image = if reference {
        render_image(&scene, &Robust)
    } else {
        render_image(&scene, &guard)
    };
    output::png::write_png(&image, output, false)?;
    warn_violation(&guard);
    println!(
        "{}: {}×{} through {} stages, written to {}",
        scene
            .path
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string()),
        image.width,
        image.height,
        if reference { "the reference's" } else { "your" },
        output.display()
    );
    Ok(())
}

fn tree_of<K: Stages>(scene: &Scene, kernels: &K, (x, y): (u32, u32)) -> PixelTree {
    let mut recorder = TreeRecorder::new(scene);
    Tracer::new(scene).trace_pixel_with(kernels, &ObjectList, x, y, &mut recorder);
    recorder.trees.remove(0)
}

/// `trace`: one pixel's ray tree through the student's stages, as text (and JSON); with
/// `diff`, what differs from the reference's tree.
///
/// # Errors
/// A scene that does not load, a pixel outside the image, a JSON file that cannot be written.
pub fn trace<K: Stages>(
    assignment: Assignment,
    student: &K,
    choice: &SceneChoice,
    pixel: (u32, u32),
    json: Option<&Path>,
    diff: bool,
) -> Result<String> {
    let scene = choice.load(assignment)?;
    scene.check_pixel(pixel)?;
    let guard = Guarded::new(student);
    let tree = tree_of(&scene, &guard, pixel);
    if let Some(path) = json {
        output::atomic::write_atomic(path, output::json::to_pretty(&tree)?.as_bytes())?;
    }
    warn_violation(&guard);
    let mut text = output::text::tree_text(&tree);
    if diff {
        let reference = tree_of(&scene, &Robust, pixel);
        text.push_str("\nagainst the reference (A = the reference, B = yours):\n");
        text.push_str(&diff_text(&diff_trees(
            &reference,
            &tree,
            &Tolerances::default(),
        )));
    }
    Ok(text)
}

/// `explain`: one pixel's tree through the student's stages, worked out with the lecture's
/// formulas (the numbers are the reference's formulas applied to the student's rays).
///
/// # Errors
/// A scene that does not load, a pixel outside the image.
pub fn explain_pixel<K: Stages>(
    assignment: Assignment,
    student: &K,
    choice: &SceneChoice,
    pixel: (u32, u32),
    stages: &[Stage],
) -> Result<String> {
    let scene = choice.load(assignment)?;
    scene.check_pixel(pixel)?;
    let guard = Guarded::new(student);
    let tree = tree_of(&scene, &guard, pixel);
    warn_violation(&guard);
    let explanation = explain(&Tracer::new(&scene), &tree).only(stages);
    Ok(explain_text(&explanation))
}

/// How `check` runs.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckOptions {
    /// Folders of more case files (the teacher's hidden cases).
    pub case_dirs: Vec<PathBuf>,
    /// Run the built-in cases too.
    pub builtin: bool,
    /// Only the cases whose name contains this.
    pub only: Option<String>,
    /// How to run each case.
    pub runner: Runner,
    /// Cases run at once.
    pub jobs: usize,
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self {
            case_dirs: Vec::new(),
            builtin: true,
            only: None,
            runner: Runner::InProcess,
            jobs: std::thread::available_parallelism().map_or(1, usize::from),
        }
    }
}

/// The cases `check` runs, the files they come from and the files skipped.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSet {
    /// The cases, built-in first.
    pub cases: Vec<Case>,
    /// Each case file read, with its version.
    pub files: Vec<(String, String)>,
    /// Files of the `--cases` folders that are for another assignment.
    pub skipped: Vec<String>,
}

/// The cases `check` runs (see [`CaseSet`]).
///
/// # Errors
/// A case file or folder that does not read.
pub fn cases_for(assignment: Assignment, options: &CheckOptions) -> Result<CaseSet> {
    let mut cases = Vec::new();
    let mut skipped = Vec::new();
    if options.builtin {
        cases.extend(builtin_cases(assignment)?);
    }
    for folder in &options.case_dirs {
        let (found, other) = folder_cases(folder, assignment)?;
        cases.extend(found);
        skipped.extend(other.iter().map(|p| p.display().to_string()));
    }
    if let Some(only) = &options.only {
        cases.retain(|c| c.name.contains(only.as_str()));
    }
    let mut files: Vec<(String, String)> = Vec::new();
    for case in &cases {
        let entry = (case.origin.file.clone(), case.version.clone());
        if !files.contains(&entry) {
            files.push(entry);
        }
    }
    Ok(CaseSet {
        cases,
        files,
        skipped,
    })
}

/// `check`: every case of `assignment`, graded.
///
/// # Errors
/// A case file that does not read; [`Error::Usage`] when no case is left to run.
pub fn check<K: Stages>(
    assignment: Assignment,
    student: &K,
    options: &CheckOptions,
) -> Result<Report> {
    let started = Instant::now();
    let CaseSet {
        cases,
        files,
        skipped,
    } = cases_for(assignment, options)?;
    if cases.is_empty() {
        return Err(Error::Usage(format!(
            "no case of the {assignment} assignment to run"
        )));
    }
    let results = grade(student, &cases, &options.runner, options.jobs);
    Ok(Report {
        assignment,
        files,
        skipped,
        results,
        seconds: started.elapsed().as_secs_f64(),
    })
}
