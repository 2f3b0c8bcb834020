//! Coursework: a student writes one stage of the algorithm, runs it inside the reference
//! tracer, and a grader names the first quantity it gets wrong.
//!
//! A student's stages implement every unit of [`crate::stages`]: the unit (or two) of one
//! [`Assignment`] whole, with the student's code, and every other unit as the reference
//! ([`crate::reference_stages`]), so that a mistake shows in one stage only; the tracer
//! calls the student's unit wherever the lecture uses that step (the sphere test answers
//! shadow rays too, and where a secondary ray starts is the student's). `whitted coursework new DIR --assignment NAME` writes a small cargo
//! project whose `main` hands the stages to [`main`]; the student then has
//!
//! ```text
//! cargo run -- render                        the assignment's scene through their stages
//! cargo run -- trace --pixel X,Y --diff      one pixel's rays, and what differs from the reference
//! cargo run -- explain --pixel X,Y           one pixel worked out formula by formula
//! cargo run -- check                         the grader
//! ```
//!
//! The grader runs each case of the assignment's case files ([`cases`]) in a child process
//! with a time limit ([`grade`]): a unit case calls the student's method on chosen inputs
//! (ordinary and numerically hard ones) and compares each answer with the reference's, with
//! a tolerance per quantity ([`compare`]); a scene case renders a scene both ways, and where
//! a pixel differs it compares the two ray trees ([`crate::teach::diff`]) and calls the method that
//! computed the first differing quantity again, with the reference's inputs there, so that a
//! rounding difference the scene makes larger is told from a mistake ([`attribute`]). A
//! student's answer that breaks a method's promise (NaN, `t ≤ 0`, a direction that is not
//! unit) is caught by a guard ([`guard::Guarded`]) before the tracer uses it.
//!
//! Grading in this process, for code that is known to end:
//!
//! ```
//! use whitted::coursework::{check, Assignment, CheckOptions};
//! use whitted::coursework::prelude::*;
//!
//! /// A student's reflection: the lecture's formula.
//! struct Mine;
//! impl Reflection for Mine {
//!     fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
//!         d - 2.0 * d.dot(n) * n
//!     }
//! }
//! whitted::reference_stages!(
//!     Mine: Viewing, SphereIntersection, PolygonIntersection, ShapeIntersection, Spawning,
//!     Shading, Shadows, Refraction, Recursion
//! );
//!
//! let report = check(Assignment::Reflection, &Mine, &CheckOptions::default()).unwrap();
//! assert!(report.all_passed(), "{}", report.to_text());
//! assert_eq!(report.score(), report.max_score());
//! ```
//!
//! and a mistake, found where it is made:
//!
//! ```
//! use whitted::coursework::{check, Assignment, CheckOptions};
//! use whitted::coursework::prelude::*;
//!
//! /// The sign of the 2 (d · n) n term flipped.
//! struct Flipped;
//! impl Reflection for Flipped {
//!     fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
//!         d + 2.0 * d.dot(n) * n
//!     }
//! }
//! whitted::reference_stages!(
//!     Flipped: Viewing, SphereIntersection, PolygonIntersection, ShapeIntersection, Spawning,
//!     Shading, Shadows, Refraction, Recursion
//! );
//!
//! let report = check(Assignment::Reflection, &Flipped, &CheckOptions::default()).unwrap();
//! assert_eq!(report.score(), 0.0);
//! let scene = report.results.iter().find(|r| r.kind == "scene").unwrap();
//! let finding = scene.finding.as_ref().unwrap();
//! assert_eq!(finding.quantity, "direction");
//! assert!(finding.ray.as_deref().unwrap().ends_with("viewing > reflection"));
//! assert!(finding.hint.as_deref().unwrap().contains("sign"));
//! ```

pub mod answers;
pub mod args;
pub mod assignment;
pub mod attribute;
pub mod bugs;
pub mod call;
pub mod cases;
pub mod catch;
pub mod class;
pub mod commands;
pub mod compare;
pub mod finding;
pub mod grade;
pub mod guard;
pub mod hints;
pub mod measure;
mod mistakes;
pub mod report;
pub mod run;
pub mod scene_case;
pub mod teacher;
pub mod template;

use std::process::ExitCode;

use crate::ground::error::{Error, Result};
use crate::stages::Stages;

pub use args::{Format, Request};
pub use assignment::{Assignment, Method};
pub use call::{Answer, Call};
pub use cases::{Case, CaseFile, Visibility};
pub use commands::{check, CheckOptions, SceneChoice};
pub use compare::{Tolerance, Verdict, Wrong};
pub use finding::{Finding, Status};
pub use grade::Runner;
pub use guard::Guarded;
pub use report::Report;
pub use run::{run_case, CaseResult};

/// What a student's `src/lib.rs` needs: the units' traits and the types their methods take.
pub mod prelude {
    pub use crate::geometry::cone::Cone;
    pub use crate::geometry::cylinder::Cylinder;
    pub use crate::geometry::polygon::Polygon;
    pub use crate::geometry::sphere::Sphere;
    pub use crate::geometry::triangle::Triangle;
    pub use crate::geometry::{ShapeHit, SurfacePoint};
    pub use crate::ground::math::{Color, Vec3};
    pub use crate::ground::ray::Ray;
    pub use crate::scene::camera::Camera;
    pub use crate::scene::light::PointLight;
    pub use crate::stages::shading::LightAtPoint;
    pub use crate::stages::{
        PolygonIntersection, Recursion, Reflection, Refraction, Shading, Shadows,
        ShapeIntersection, Spawning, SphereIntersection, Stages, Viewing,
    };
}

/// The student's program: reads the command line (see [`args::help`]) and runs it with
/// `stages`, the student's implementation of `assignment`. Returns the exit code: 0 on
/// success and when every case passes, 1 when a case fails or an input is bad, 2 for a
/// mistake on the command line.
pub fn main<K: Stages>(assignment: Assignment, stages: &K) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(assignment, stages, &args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Error::Status(code)) => ExitCode::from(code),
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::from(error.exit_code())
        }
    }
}

/// [`main`] with the arguments given (without the program's name).
///
/// # Errors
/// What went wrong; [`Error::Status`]`(1)` when `check` finds a case that fails.
pub fn run<K: Stages>(assignment: Assignment, stages: &K, args: &[String]) -> Result<()> {
    let request =
        args::parse(args).map_err(|e| Error::Usage(format!("{e} (see `cargo run -- help`)")))?;
    match request {
        Request::Help => print!("{}", args::help(assignment)),
        Request::Scenes => {
            for (name, _) in cases::SCENES {
                println!("{name}");
            }
        }
        Request::Render {
            scene,
            output,
            reference,
        } => {
            commands::render(assignment, stages, &scene, &output, reference)?;
        }
        Request::Trace {
            scene,
            pixel,
            json,
            diff,
        } => {
            print!(
                "{}",
                commands::trace(assignment, stages, &scene, pixel, json.as_deref(), diff)?
            );
        }
        Request::Explain {
            scene,
            pixel,
            stages: only,
        } => {
            print!(
                "{}",
                commands::explain_pixel(assignment, stages, &scene, pixel, &only)?
            );
        }
        Request::Case { file, index } => child_main(stages, &file, index)?,
        Request::Check {
            mut options,
            format,
            results,
        } => {
            options.runner = Runner::this_program().map_err(|e| {
                Error::Usage(format!("cannot find this program to run the cases: {e}"))
            })?;
            if let Some(path) = &results {
                crate::output::atomic::check_writable(path)?;
            }
            let report = check(assignment, stages, &options)?;
            match format {
                Format::Text => print!("{}", report.to_text()),
                Format::Markdown => print!("{}", report.to_markdown()),
            }
            if let Some(path) = &results {
                let json = crate::output::json::to_pretty(&report.to_gradescope())? + "\n";
                crate::output::atomic::write_atomic(path, json.as_bytes())?;
            }
            if !report.all_passed() {
                return Err(Error::Status(1));
            }
        }
    }
    Ok(())
}

/// The grader's child: runs the case `index` of `file` on `stages` and prints its result
/// as one line, `RESULT_PREFIX` then JSON. While the case runs, a watcher prints where it
/// is (`PLACE_PREFIX` then JSON, each time that changes, at most ten times a second), so
/// that a case stopped at its time limit can be told where it was.
///
/// # Errors
/// A case that cannot be read.
pub fn child_main<K: Stages>(stages: &K, file: &str, index: usize) -> Result<()> {
    let case = cases::case_at(&cases::Origin {
        file: file.to_string(),
        index,
    })?;
    let place = guard::SharedPlace::default();
    let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let watcher = {
        let (place, done) = (place.clone(), done.clone());
        std::thread::spawn(move || watch(&place, &done))
    };
    let result = run::run_case_watched(stages, &case, &place);
    done.store(true, std::sync::atomic::Ordering::SeqCst);
    let _ = watcher.join();
    let json = serde_json::to_string(&result).map_err(|e| Error::Write {
        path: "<stdout>".into(),
        message: e.to_string(),
    })?;
    println!("{}{json}", grade::RESULT_PREFIX);
    Ok(())
}

/// Prints `place` (`PLACE_PREFIX` then JSON) each time it changes, every 100 ms, until
/// `done`.
fn watch(place: &guard::SharedPlace, done: &std::sync::atomic::AtomicBool) {
    let mut told = guard::Place::default();
    while !done.load(std::sync::atomic::Ordering::SeqCst) {
        std::thread::sleep(std::time::Duration::from_millis(100));
        let now = place.lock().map(|p| p.clone()).unwrap_or_default();
        if now != told {
            if let Ok(json) = serde_json::to_string(&now) {
                println!("{}{json}", grade::PLACE_PREFIX);
            }
            told = now;
        }
    }
}
