//! Case files: what the grader checks, and how many points each check is worth.
//!
//! A case file is JSON, one per assignment, versioned by `format` (the layout, today
//! [`FORMAT`]) and `version` (the set of cases, chosen by whoever writes them; every report
//! names it):
//!
//! ```text
//! {"format": 1, "assignment": "refraction", "version": "2025-1",
//!  "tolerance": {"direction": 64},                 (optional: k per quantity, see compare)
//!  "time_limit_s": 5,                              (optional: per case, default 5 unit / 10 scene)
//!  "cases": [
//!    {"name": "air to glass", "points": 1, "method": "refract",
//!     "inputs": [{"d": [0.6, -0.8, 0], "n": [0, 1, 0], "eta_i": 1, "eta_t": 1.5,
//!                 "expect": [0.4, -0.9165, 0]}, ...]},
//!    {"name": "the refraction scene", "points": 3,
//!     "scene": "scenes/lessons/07-refraction.json", "width": 64, "height": 48}]}
//! ```
//! A unit case calls one method with each of its inputs and compares the answer with
//! `expect` (the reference's answer, written by `whitted coursework answers FILE`; computed
//! on the spot when absent); `"either": true` marks an input inside the band where rounding
//! decides a yes/no answer. A scene case renders the scene through the student's stages and
//! through the reference and compares them pixel by pixel, then ray by ray. A case may also
//! have `hard` (a numerically hard case), `visibility` (as Gradescope has it), its own
//! `tolerance` and `time_limit_s`, and a `description`.
//!
//! A scene is one of the scenes built into the library ([`SCENES`], named by their path in
//! the repository) or a file, relative to the case file.

use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::ground::error::{Error, Result};
use crate::scene::{self, LoadOptions, Scene};

use super::assignment::{Assignment, Method};
use super::call::{Answer, Call};
use super::compare::Tolerance;

/// The layout version of case files this library reads.
pub const FORMAT: u32 = 1;

/// The default time limit of a unit case.
pub const UNIT_TIME_LIMIT: Duration = Duration::from_secs(5);

/// The default time limit of a scene case.
pub const SCENE_TIME_LIMIT: Duration = Duration::from_secs(10);

/// The scenes built into the library, by their path in the repository.
pub const SCENES: &[(&str, &str)] = &[
    (
        "scenes/coursework/spheres.json",
        include_str!("../../scenes/coursework/spheres.json"),
    ),
    (
        "scenes/lessons/02-sphere.json",
        include_str!("../../scenes/lessons/02-sphere.json"),
    ),
    (
        "scenes/lessons/03-polygon.json",
        include_str!("../../scenes/lessons/03-polygon.json"),
    ),
    (
        "scenes/lessons/04-local.json",
        include_str!("../../scenes/lessons/04-local.json"),
    ),
    (
        "scenes/lessons/05-shadows.json",
        include_str!("../../scenes/lessons/05-shadows.json"),
    ),
    (
        "scenes/lessons/06-reflection.json",
        include_str!("../../scenes/lessons/06-reflection.json"),
    ),
    (
        "scenes/lessons/07-refraction.json",
        include_str!("../../scenes/lessons/07-refraction.json"),
    ),
    (
        "scenes/lessons/07-glass-cube.json",
        include_str!("../../scenes/lessons/07-glass-cube.json"),
    ),
    (
        "scenes/lessons/07-eye-in-glass.json",
        include_str!("../../scenes/lessons/07-eye-in-glass.json"),
    ),
    (
        "scenes/lessons/08-recursion.json",
        include_str!("../../scenes/lessons/08-recursion.json"),
    ),
    (
        "scenes/shadows.json",
        include_str!("../../scenes/shadows.json"),
    ),
    (
        "scenes/cornell.json",
        include_str!("../../scenes/cornell.json"),
    ),
];

/// The built-in case file of each assignment.
#[must_use]
pub fn builtin(assignment: Assignment) -> &'static str {
    match assignment {
        Assignment::Sphere => include_str!("../../lessons/coursework/cases/sphere.json"),
        Assignment::Polygon => include_str!("../../lessons/coursework/cases/polygon.json"),
        Assignment::Shading => include_str!("../../lessons/coursework/cases/shading.json"),
        Assignment::Shadows => include_str!("../../lessons/coursework/cases/shadows.json"),
        Assignment::Reflection => include_str!("../../lessons/coursework/cases/reflection.json"),
        Assignment::Refraction => include_str!("../../lessons/coursework/cases/refraction.json"),
        Assignment::Recursion => include_str!("../../lessons/coursework/cases/recursion.json"),
    }
}

/// Who sees a case's result on Gradescope.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Visibility {
    /// Always.
    #[default]
    Visible,
    /// Never (the teacher only).
    Hidden,
    /// Once the due date has passed.
    AfterDueDate,
    /// Once the grades are published.
    AfterPublished,
}

/// A case file as written (see the module documentation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// The layout version, [`FORMAT`].
    pub format: u32,
    /// The assignment its cases are for.
    pub assignment: Assignment,
    /// The version of the set of cases.
    pub version: String,
    /// Tolerances for every case of the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Tolerance>,
    /// Time limit of every case, in seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
    /// The cases.
    pub cases: Vec<CaseSpec>,
}

/// One case as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Its name in reports.
    pub name: String,
    /// What it is worth.
    pub points: f64,
    /// What it checks, in a sentence.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// A numerically hard case.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub hard: bool,
    /// Who sees its result.
    #[serde(default, skip_serializing_if = "is_visible")]
    pub visibility: Visibility,
    /// Its time limit, in seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_limit_s: Option<f64>,
    /// Its tolerances.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<Tolerance>,
    /// A unit case: the method called.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<Method>,
    /// A unit case: the inputs, each with `expect` (and `either`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<Value>,
    /// A scene case: the scene.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<String>,
    /// A scene case: the image width (default: the scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<u32>,
    /// A scene case: the image height (default: the scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<u32>,
}

fn is_visible(v: &Visibility) -> bool {
    *v == Visibility::Visible
}

/// Where a case comes from: a built-in file or a file on disk, and its index there.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Origin {
    /// `builtin:NAME` or the file's path.
    pub file: String,
    /// The case's index in the file.
    pub index: usize,
}

/// One input of a unit case.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitInput {
    /// The call.
    pub call: Call,
    /// The reference's answer, if the file has it.
    pub expect: Option<Answer>,
    /// Inside the band where rounding decides a yes/no answer.
    pub either: bool,
}

/// What a case checks.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseKind {
    /// Calls of one method.
    Unit(Vec<UnitInput>),
    /// A scene rendered both ways.
    Scene(SceneCase),
}

/// A scene case's scene, ready to load.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneCase {
    /// The scene's name as the case file gives it.
    pub name: String,
    /// Its JSON.
    pub text: String,
    /// Its path (real or as built in), for errors and textures.
    pub path: PathBuf,
    /// The image size to render, if not the scene's.
    pub size: Option<(u32, u32)>,
}

impl SceneCase {
    /// The scene, at the case's size.
    ///
    /// # Errors
    /// As [`scene::parse_with`].
    pub fn load(&self) -> Result<Scene> {
        let options = LoadOptions {
            width: self.size.map(|s| s.0),
            height: self.size.map(|s| s.1),
            ..LoadOptions::default()
        };
        let scene = scene::parse_with(&self.text, &self.path, &options)?;
        Ok(match self.size {
            Some((w, h)) => scene.with_size(w, h),
            None => scene,
        })
    }
}

/// A case, checked and ready to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Where it comes from.
    pub origin: Origin,
    /// The version of its file.
    pub version: String,
    /// Its name.
    pub name: String,
    /// What it is worth.
    pub points: f64,
    /// What it checks.
    pub description: Option<String>,
    /// A numerically hard case.
    pub hard: bool,
    /// Who sees its result.
    pub visibility: Visibility,
    /// How long it may take.
    pub time_limit: Duration,
    /// Its tolerances.
    pub tolerance: Tolerance,
    /// What it checks.
    pub kind: CaseKind,
}

/// A built-in scene by name, or a scene file relative to `folder`.
///
/// # Errors
/// [`Error::Read`] when it is neither.
pub fn scene_text(name: &str, folder: Option<&Path>) -> Result<(String, PathBuf)> {
    if let Some((_, text)) = SCENES.iter().find(|(n, _)| *n == name) {
        return Ok(((*text).to_string(), PathBuf::from(name)));
    }
    let path = folder.map_or_else(|| PathBuf::from(name), |f| f.join(name));
    let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
        path: path.clone(),
        source,
    })?;
    Ok((text, path))
}

fn invalid(file: &str, place: String, message: String) -> Error {
    Error::Usage(format!("{file}: {place}: {message}"))
}

/// Where a case is in its file, so that an error can name the file, the case and the key.
struct CaseAt<'a> {
    file: &'a str,
    index: usize,
    name: &'a str,
}

impl CaseAt<'_> {
    /// The error `message` about the key `what` of the case (`.points`, `.inputs[2]`; empty
    /// for the case as a whole).
    fn invalid(&self, what: &str, message: impl Into<String>) -> Error {
        invalid(
            self.file,
            format!("cases[{}] (\"{}\"){what}", self.index, self.name),
            message.into(),
        )
    }
}

/// Reads a case file's text; `file` names it (`builtin:NAME` or a path) and `folder` is
/// where its scene files are.
///
/// # Errors
/// [`Error::Usage`] naming the file, the case and the input for anything that does not
/// read: JSON, layout version, an unknown method, a bad input, a missing scene.
pub fn parse_cases(text: &str, file: &str, folder: Option<&Path>) -> Result<(CaseFile, Vec<Case>)> {
    let parsed = read_case_file(text, file)?;
    let cases = parsed
        .cases
        .iter()
        .enumerate()
        .map(|(index, spec)| {
            let at = CaseAt {
                file,
                index,
                name: &spec.name,
            };
            read_case(&parsed, spec, &at, folder)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((parsed, cases))
}

/// The case file as written, if it is JSON of the layout this grader reads.
fn read_case_file(text: &str, file: &str) -> Result<CaseFile> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let parsed: CaseFile = serde_path_to_error::deserialize(&mut deserializer).map_err(|e| {
        let place = e.path().to_string();
        let inner = e.into_inner();
        invalid(
            file,
            format!("{}:{} {place}", inner.line(), inner.column()),
            inner.to_string(),
        )
    })?;
    if parsed.format != FORMAT {
        return Err(invalid(
            file,
            "format".into(),
            format!(
                "layout version {} is not the {FORMAT} this grader reads",
                parsed.format
            ),
        ));
    }
    Ok(parsed)
}

/// The case `spec` of the file `parsed`, checked: its points, what it checks, and its time
/// limit and tolerances (the file's where the case has none).
fn read_case(
    parsed: &CaseFile,
    spec: &CaseSpec,
    at: &CaseAt<'_>,
    folder: Option<&Path>,
) -> Result<Case> {
    if !(spec.points.is_finite() && spec.points >= 0.0) {
        return Err(at.invalid(".points", "must be a number ≥ 0"));
    }
    let kind = match (&spec.method, &spec.scene) {
        (Some(method), None) => CaseKind::Unit(unit_inputs(*method, &spec.inputs, at)?),
        (None, Some(name)) => CaseKind::Scene(scene_case(name, spec, at, folder)?),
        _ => {
            return Err(at.invalid("", "a case has either a method and inputs or a scene"));
        }
    };
    let time_limit = time_limit(spec.time_limit_s.or(parsed.time_limit_s), &kind, at)?;
    Ok(Case {
        origin: Origin {
            file: at.file.to_string(),
            index: at.index,
        },
        version: parsed.version.clone(),
        name: spec.name.clone(),
        points: spec.points,
        description: spec.description.clone(),
        hard: spec.hard,
        visibility: spec.visibility,
        time_limit,
        tolerance: spec.tolerance.or(parsed.tolerance).unwrap_or_default(),
        kind,
    })
}

/// A unit case's inputs, each read as a call of `method` (there must be at least one).
fn unit_inputs(method: Method, values: &[Value], at: &CaseAt<'_>) -> Result<Vec<UnitInput>> {
    if values.is_empty() {
        return Err(at.invalid(".inputs", "a unit case needs at least one input"));
    }
    values
        .iter()
        .enumerate()
        .map(|(i, value)| unit_input(method, value, at, &format!(".inputs[{i}]")))
        .collect()
}

/// One input of a unit case, the input `what` of the case at `at`: the call's keys, and
/// `expect`, `either` and `note` besides; any other key is a mistake.
fn unit_input(method: Method, value: &Value, at: &CaseAt<'_>, what: &str) -> Result<UnitInput> {
    let object = value
        .as_object()
        .ok_or_else(|| at.invalid(what, "an input is an object"))?;
    if let Some(key) = object.keys().find(|k| {
        !Call::keys(method).contains(&k.as_str())
            && !["expect", "either", "note"].contains(&k.as_str())
    }) {
        return Err(at.invalid(
            what,
            format!(
                "unknown key \"{key}\"; {} takes {}",
                method,
                Call::keys(method).join(", ")
            ),
        ));
    }
    let call = Call::from_json(method, object).map_err(|e| at.invalid(what, e))?;
    let expect = match object.get("expect") {
        None => None,
        Some(v) => Some(Answer::from_json(method, v).map_err(|e| at.invalid(what, e))?),
    };
    let either = object
        .get("either")
        .and_then(Value::as_bool)
        .unwrap_or(false);
    Ok(UnitInput {
        call,
        expect,
        either,
    })
}

/// A scene case's scene `name`, found (built in, or in `folder`) and loaded once at its
/// size, so that a scene that does not load is an error of the case file.
fn scene_case(
    name: &str,
    spec: &CaseSpec,
    at: &CaseAt<'_>,
    folder: Option<&Path>,
) -> Result<SceneCase> {
    let (scene_text, path) =
        scene_text(name, folder).map_err(|e| at.invalid(".scene", e.to_string()))?;
    let size = match (spec.width, spec.height) {
        (Some(w), Some(h)) => Some((w, h)),
        (None, None) => None,
        _ => return Err(at.invalid("", "give both width and height, or neither")),
    };
    let case = SceneCase {
        name: name.to_string(),
        text: scene_text,
        path,
        size,
    };
    case.load()
        .map_err(|e| at.invalid(".scene", e.to_string()))?;
    Ok(case)
}

/// A case's time limit: `limit` in seconds if given (it must be > 0), else the default of
/// its kind.
fn time_limit(limit: Option<f64>, kind: &CaseKind, at: &CaseAt<'_>) -> Result<Duration> {
    match (limit, kind) {
        (Some(s), _) if s.is_finite() && s > 0.0 => Ok(Duration::from_secs_f64(s)),
        (Some(_), _) => Err(at.invalid(".time_limit_s", "must be a number of seconds > 0")),
        (None, CaseKind::Unit(_)) => Ok(UNIT_TIME_LIMIT),
        (None, CaseKind::Scene(_)) => Ok(SCENE_TIME_LIMIT),
    }
}

/// The built-in cases of `assignment`.
///
/// # Errors
/// Only if the built-in file were broken (a test reads every one).
pub fn builtin_cases(assignment: Assignment) -> Result<Vec<Case>> {
    let file = format!("builtin:{}", assignment.name());
    Ok(parse_cases(builtin(assignment), &file, None)?.1)
}

/// Every case file of `assignment` in `folder` (`*.json`, in name order); files for other
/// assignments are listed apart, to be reported as skipped.
///
/// # Errors
/// [`Error::Read`] if the folder cannot be read; as [`parse_cases`] for a bad file.
pub fn folder_cases(folder: &Path, assignment: Assignment) -> Result<(Vec<Case>, Vec<PathBuf>)> {
    let read_error = |source| Error::Read {
        path: folder.to_path_buf(),
        source,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map_err(read_error)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    let mut cases = Vec::new();
    let mut skipped = Vec::new();
    for path in files {
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Read {
            path: path.clone(),
            source,
        })?;
        let name = path.display().to_string();
        let (file, parsed) = parse_cases(&text, &name, path.parent())?;
        if file.assignment == assignment {
            cases.extend(parsed);
        } else {
            skipped.push(path);
        }
    }
    Ok((cases, skipped))
}

/// The case at `origin` (for a grader's child process).
///
/// # Errors
/// As [`parse_cases`]; [`Error::Usage`] if there is no such case.
pub fn case_at(origin: &Origin) -> Result<Case> {
    let cases = match origin.file.strip_prefix("builtin:") {
        Some(name) => {
            let assignment = Assignment::from_name(name)
                .ok_or_else(|| Error::Usage(format!("no built-in cases named {name}")))?;
            builtin_cases(assignment)?
        }
        None => {
            let path = Path::new(&origin.file);
            let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
                path: path.to_path_buf(),
                source,
            })?;
            parse_cases(&text, &origin.file, path.parent())?.1
        }
    };
    cases
        .into_iter()
        .nth(origin.index)
        .ok_or_else(|| Error::Usage(format!("{}: no case {}", origin.file, origin.index)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::coursework::hints;
    use crate::stages::kernels::Robust;

    /// Every unit input of the built-in cases.
    fn calls() -> Vec<Call> {
        let mut calls = Vec::new();
        for assignment in Assignment::ALL {
            for case in builtin_cases(assignment).unwrap() {
                if let CaseKind::Unit(inputs) = &case.kind {
                    calls.extend(inputs.iter().map(|i| i.call.clone()));
                }
            }
        }
        calls
    }

    /// Every hint that predicts a mistake's answer is named, on some built-in input, for
    /// the answer that mistake gives there: the cases tell every common mistake from the
    /// right answer and from every other.
    #[test]
    fn each_predicting_hint_names_its_own_mistake_on_some_input() {
        let calls = calls();
        for rule in hints::RULES.iter().filter(|r| r.is_prediction()) {
            let mut named = Vec::new();
            let mut predicts = false;
            for call in calls.iter().filter(|c| c.method() == rule.method) {
                let Some((predicted, _)) = rule.prediction(call) else {
                    continue;
                };
                predicts = true;
                let reference = call.run(&Robust);
                if hints::apart(&predicted, &reference) > hints::closeness(&reference) {
                    named.push(hints::named_hint(call, &predicted, &reference).map(|(n, _)| n));
                }
            }
            assert!(
                predicts,
                "{} of {}: no built-in input where it predicts an answer",
                rule.name, rule.method
            );
            assert!(
                named.contains(&Some(rule.name)),
                "{} of {}: named {named:?}",
                rule.name,
                rule.method
            );
        }
    }
}
