//! Running one case in this process: the unit case's calls or the scene case's renders,
//! with a panic in the student's code caught and reported as the case's result.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::stages::kernels::Robust;

use crate::stages::Stages;

use super::cases::{Case, CaseKind, Visibility};
use super::catch::{catching, hint_asking};
use super::compare::{compare, Verdict};
use super::finding::{Finding, Status};
use super::guard::{Guarded, SharedPlace};
use super::scene_case::run_scene;

/// What one case gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case's name.
    pub name: String,
    /// Its file (`builtin:NAME` or a path) and version.
    pub file: String,
    /// The version of its file.
    pub version: String,
    /// `unit` or `scene`.
    pub kind: String,
    /// A numerically hard case.
    pub hard: bool,
    /// Who sees it on Gradescope.
    pub visibility: Visibility,
    /// What it is worth.
    pub points: f64,
    /// What it earned: all its points or none.
    pub score: f64,
    /// How it ended.
    pub status: Status,
    /// One line about it.
    pub summary: String,
    /// The first wrong quantity.
    pub finding: Option<Finding>,
    /// Departures from the lecture that change no colour.
    pub notes: Vec<String>,
    /// How long it took, in seconds.
    pub seconds: f64,
}

impl CaseResult {
    /// A result for `case` that earned nothing, with `status` and `summary`.
    #[must_use]
    pub fn failed(case: &Case, status: Status, summary: String, seconds: f64) -> Self {
        Self {
            name: case.name.clone(),
            file: case.origin.file.clone(),
            version: case.version.clone(),
            kind: match case.kind {
                CaseKind::Unit(_) => "unit".into(),
                CaseKind::Scene(_) => "scene".into(),
            },
            hard: case.hard,
            visibility: case.visibility,
            points: case.points,
            score: 0.0,
            status,
            summary,
            finding: None,
            notes: Vec::new(),
            seconds,
        }
    }
}

/// Runs `case` on `student` in this process. A panic in the student's code ends the case
/// (and only the case) as [`Status::Panicked`]; there is no time limit here (the grader's
/// child processes have one).
pub fn run_case<K: Stages>(student: &K, case: &Case) -> CaseResult {
    run_case_watched(student, case, &SharedPlace::default())
}

/// [`run_case`], keeping in `place` where the case is (the input called, or the pixel, ray
/// and method), for whoever watches it run.
pub fn run_case_watched<K: Stages>(student: &K, case: &Case, place: &SharedPlace) -> CaseResult {
    let started = Instant::now();
    let mut result = match &case.kind {
        CaseKind::Unit(inputs) => {
            let mut result = CaseResult::failed(case, Status::Passed, String::new(), 0.0);
            for (index, input) in inputs.iter().enumerate() {
                let expected = input.expect.unwrap_or_else(|| input.call.run(&Robust));
                let at = format!("{} of {}", index + 1, inputs.len());
                if let Ok(mut place) = place.lock() {
                    place.input = Some(format!("input {at}: {}", input.call.short()));
                }
                let yours = match catching(|| input.call.run(student)) {
                    Ok(yours) => yours,
                    Err(panic) => {
                        result.status = Status::Panicked;
                        result.summary =
                            format!("your code {panic} (input {at}: {})", input.call.short());
                        break;
                    }
                };
                match compare(
                    &input.call,
                    &yours,
                    &expected,
                    input.either,
                    &case.tolerance,
                ) {
                    Verdict::Right => {}
                    Verdict::Note(text) => result.notes.push(text),
                    Verdict::Wrong(mut wrong) => {
                        wrong.hint = hint_asking(&input.call, &yours, &expected, student);
                        result.status = Status::Failed;
                        result.summary = format!("input {at}: the {} is wrong", wrong.quantity);
                        result.finding = Some(Finding {
                            input: Some(at),
                            ..Finding::of_call(&input.call, &wrong)
                        });
                        break;
                    }
                }
            }
            if result.status == Status::Passed {
                result.summary = format!("{} input(s) right", inputs.len());
            }
            result
        }
        CaseKind::Scene(scene) => {
            let guard = Guarded::watched(student, place.clone());
            match catching(|| run_scene(&guard, student, scene, &case.tolerance)) {
                Ok(Ok(outcome)) => {
                    let mut result = CaseResult::failed(case, outcome.status, outcome.summary, 0.0);
                    result.finding = outcome.finding;
                    result.notes = outcome.notes;
                    result
                }
                Ok(Err(error)) => CaseResult::failed(case, Status::Invalid, error.to_string(), 0.0),
                Err(panic) => {
                    let at = guard.place().text();
                    CaseResult::failed(
                        case,
                        Status::Panicked,
                        format!("your code {panic}{at}"),
                        0.0,
                    )
                }
            }
        }
    };
    if result.status == Status::Passed {
        result.score = case.points;
    }
    result.seconds = started.elapsed().as_secs_f64();
    result
}
