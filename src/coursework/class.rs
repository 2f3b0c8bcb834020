//! Grading many submissions: each student's `src/lib.rs` put into a project made from the
//! template, built with cargo (every project shares one target folder, so only the
//! student's own file is compiled after the first), and graded by its own `check`.
//! Gradescope's `run_autograder` grades one submission this way.
//!
//! ```text
//! OUT/projects/NAME/     the project of submission NAME (its src/lib.rs is the student's)
//! OUT/target/            the build, shared
//! OUT/NAME.json          Gradescope's results for NAME (a build that fails scores 0)
//! OUT/NAME.md            the report, as markdown
//! OUT/grades.csv         name, score, max_score, cases passed, cases, seconds, status
//! ```

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

use crate::ground::error::{Error, Result};
use crate::output::atomic::write_atomic;

use super::assignment::Assignment;
use super::template::{package_name, write_project, Dependency};

/// How one submission went.
#[derive(Clone, Debug, PartialEq)]
pub struct Graded {
    /// The submission's name (its folder's or file's).
    pub name: String,
    /// Points earned.
    pub score: f64,
    /// Points there were (0 when it did not build).
    pub max_score: f64,
    /// Cases passed, and cases run.
    pub passed: (usize, usize),
    /// Building and grading, in seconds.
    pub seconds: f64,
    /// `graded`, or `did not build`, or `no src/lib.rs`.
    pub status: String,
}

/// The student's `lib.rs` in a submission: `SUBMISSION/src/lib.rs`, `SUBMISSION/lib.rs`,
/// the first `lib.rs` below it, or the submission itself when it is a `.rs` file.
#[must_use]
pub fn find_lib_rs(submission: &Path) -> Option<PathBuf> {
    if submission.is_file() {
        return (submission.extension().is_some_and(|e| e == "rs"))
            .then(|| submission.to_path_buf());
    }
    for candidate in [submission.join("src/lib.rs"), submission.join("lib.rs")] {
        if candidate.is_file() {
            return Some(candidate);
        }
    }
    let mut stack = vec![submission.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        entries.sort();
        for path in entries {
            if path.is_dir() && !path.ends_with("target") {
                stack.push(path);
            } else if path.file_name().is_some_and(|n| n == "lib.rs") {
                return Some(path);
            }
        }
    }
    None
}

/// The results file of a submission that scored nothing, saying why (Gradescope's form).
fn zero_results(why: &str, output: &str) -> String {
    let value = serde_json::json!({
        "score": 0.0,
        "output": format!("{why}\n\n{output}"),
        "tests": [],
    });
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

/// The last `n` lines of `text`.
fn last_lines(text: &str, n: usize) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(n)..].join("\n")
}

/// The error of a file or folder under `OUT` that cannot be written.
fn write_error(path: &Path, e: &std::io::Error) -> Error {
    Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// The name of a submission: its folder's or file's, without an extension.
fn submission_name(submission: &Path) -> String {
    submission
        .file_stem()
        .map_or_else(|| "submission".into(), |s| s.to_string_lossy().into_owned())
}

/// Fills in `row` from Gradescope's results file at `results` (written by the
/// submission's `check`, whose error output is `stderr`): the score, the points there were,
/// the cases passed, and whether it was graded at all.
fn read_results(row: &mut Graded, results: &Path, stderr: &[u8]) {
    let parsed: serde_json::Value = std::fs::read_to_string(results)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    let tests = parsed["tests"].as_array().cloned().unwrap_or_default();
    row.score = parsed["score"].as_f64().unwrap_or(0.0);
    row.max_score = tests.iter().filter_map(|t| t["max_score"].as_f64()).sum();
    row.passed = (
        tests.iter().filter(|t| t["status"] == "passed").count(),
        tests.len(),
    );
    row.status = if tests.is_empty() {
        format!(
            "not graded: {}",
            last_lines(&String::from_utf8_lossy(stderr), 1)
        )
    } else {
        "graded".into()
    };
}

/// `grades.csv`: a line per submission (commas in a name or a status become spaces).
fn grades_csv(graded: &[Graded]) -> String {
    let mut csv = String::from("name,score,max_score,passed,cases,seconds,status\n");
    for g in graded {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{:.1},{}",
            g.name.replace(',', " "),
            g.score,
            g.max_score,
            g.passed.0,
            g.passed.1,
            g.seconds,
            g.status.replace(',', " ")
        );
    }
    csv
}

/// What grading each submission of a class shares: the assignment, the case folders, the
/// dependency, and where the projects, the build and the results go.
struct Class<'a> {
    assignment: Assignment,
    cases: &'a [PathBuf],
    dependency: &'a Dependency,
    out: &'a Path,
    cargo: String,
    target: PathBuf,
}

impl Class<'_> {
    /// Grades one submission: finds its `lib.rs`, builds its project and runs its `check`,
    /// writing its results and report into `OUT`.
    fn grade(&self, submission: &Path) -> Result<Graded> {
        let started = Instant::now();
        let name = submission_name(submission);
        let results = self.out.join(format!("{name}.json"));
        let mut row = Graded {
            name: name.clone(),
            score: 0.0,
            max_score: 0.0,
            passed: (0, 0),
            seconds: 0.0,
            status: String::new(),
        };
        let Some(lib) = find_lib_rs(submission) else {
            row.status = "no src/lib.rs".into();
            write_atomic(
                &results,
                zero_results("No src/lib.rs was found in the submission.", "").as_bytes(),
            )?;
            return Ok(row);
        };
        let build = self.build(&name, &lib)?;
        if !build.status.success() {
            let log = String::from_utf8_lossy(&build.stderr);
            row.status = "did not build".into();
            write_atomic(
                &results,
                zero_results("The submission does not build:", &last_lines(&log, 60)).as_bytes(),
            )?;
            row.seconds = started.elapsed().as_secs_f64();
            return Ok(row);
        }
        let report = self.check(&results)?;
        write_atomic(&self.out.join(format!("{name}.md")), &report.stdout)?;
        read_results(&mut row, &results, &report.stderr);
        row.seconds = started.elapsed().as_secs_f64();
        Ok(row)
    }

    /// Writes the project of submission `name` with the student's `lib` in it, and builds it
    /// in the shared target folder.
    fn build(&self, name: &str, lib: &Path) -> Result<Output> {
        let project = self.out.join("projects").join(name);
        write_project(&project, self.assignment, self.dependency, true)?;
        std::fs::copy(lib, project.join("src/lib.rs")).map_err(|e| write_error(&project, &e))?;
        Command::new(&self.cargo)
            .args(["build", "--offline", "--quiet"])
            .env("CARGO_TARGET_DIR", &self.target)
            .current_dir(&project)
            .output()
            .map_err(|e| Error::Usage(format!("cannot run {}: {e}", self.cargo)))
    }

    /// Runs the built program's `check`, with the class's case folders, writing Gradescope's
    /// results to `results`; its output is the report, as markdown.
    fn check(&self, results: &Path) -> Result<Output> {
        let program = self
            .target
            .join("debug")
            .join(package_name(self.assignment).0);
        let mut check = Command::new(&program);
        check
            .args(["check", "--format", "markdown", "--results"])
            .arg(results);
        for folder in self.cases {
            check.arg("--cases").arg(folder);
        }
        check
            .output()
            .map_err(|e| Error::Usage(format!("cannot run {}: {e}", program.display())))
    }
}

/// Grades `submissions` for `assignment` into `out` (see the module documentation);
/// `cases` are folders of more case files, `dependency` where the projects get whitted.
///
/// # Errors
/// When `out` cannot be written or cargo cannot be run at all; a submission that does not
/// build is a result, not an error.
pub fn grade_submissions(
    submissions: &[PathBuf],
    assignment: Assignment,
    cases: &[PathBuf],
    dependency: &Dependency,
    out: &Path,
) -> Result<Vec<Graded>> {
    std::fs::create_dir_all(out).map_err(|e| write_error(out, &e))?;
    let class = Class {
        assignment,
        cases,
        dependency,
        out,
        cargo: std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()),
        target: out.join("target"),
    };
    let graded = submissions
        .iter()
        .map(|submission| class.grade(submission))
        .collect::<Result<Vec<_>>>()?;
    write_atomic(&out.join("grades.csv"), grades_csv(&graded).as_bytes())?;
    Ok(graded)
}
