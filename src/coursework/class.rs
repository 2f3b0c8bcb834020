//! Grading many submissions: each student's `src/lib.rs` put into a project made from the
//! template, built with cargo (every project shares one target folder, so only the
//! student's own file is compiled after the first), and graded by its own `check`.
//! Gradescope's `run_autograder` grades one submission this way.
//!
//! ```text
//! OUT/projects/ID/       the project of submission ID (its src/lib.rs is the student's)
//! OUT/target/            the build, shared
//! OUT/ID.json            Gradescope's results for ID (a build that fails scores 0 of all)
//! OUT/ID.md              the report, as markdown
//! OUT/grades.csv         id, score, max_score, cases passed, cases, seconds, status
//! ```
//!
//! A submission's ID is its path relative to the folder that holds every submission given
//! (`grade subs/*` names them by their folders' names; `grade subs/heckbert sec2/heckbert`
//! as `subs/heckbert` and `sec2/heckbert`), so no result is written over another's; a
//! submission given twice is refused.

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

use crate::ground::error::{Error, Result};
use crate::output::atomic::write_atomic;

use super::assignment::Assignment;
use super::cases::Case;
use super::commands::{cases_for, CheckOptions};
use super::template::{package_name, write_project, Dependency};

/// How one submission went.
#[derive(Clone, Debug, PartialEq)]
pub struct Graded {
    /// The submission's id (its path relative to the folder of every submission given).
    pub name: String,
    /// Points earned.
    pub score: f64,
    /// Points there were: every case's, also when it did not build.
    pub max_score: f64,
    /// Cases passed, and cases run.
    pub passed: (usize, usize),
    /// Building and grading, in seconds.
    pub seconds: f64,
    /// `graded`, or `did not build: ` and the compiler's first error, or `no src/lib.rs`.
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

/// The results file of a submission that scored nothing, saying why (Gradescope's form):
/// every case of `cases` with score 0, so that the points there were are all there.
fn zero_results(why: &str, output: &str, cases: &[Case]) -> String {
    let value = super::report::not_run(cases, &format!("{why}\n\n{output}"));
    serde_json::to_string_pretty(&value).unwrap_or_default() + "\n"
}

/// The compiler's first error in cargo's output `log`: its `error` line and the line that
/// says where (`--> src/lib.rs:12:5`), or the log's last line when there is none.
fn first_error(log: &str) -> String {
    let lines: Vec<&str> = log.lines().collect();
    let Some(at) = lines.iter().position(|l| l.starts_with("error")) else {
        return last_lines(log, 1);
    };
    let place = lines[at + 1..]
        .iter()
        .take(3)
        .find(|l| l.trim_start().starts_with("-->"))
        .map(|l| format!(" {}", l.trim_start().trim_start_matches("-->").trim()));
    format!("{}{}", lines[at].trim(), place.unwrap_or_default())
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

/// `path` made absolute, and its links resolved when it exists.
fn full_path(path: &Path) -> PathBuf {
    path.canonicalize()
        .or_else(|_| std::path::absolute(path))
        .unwrap_or_else(|_| path.to_path_buf())
}

/// The deepest folder that holds every one of `paths`.
fn common_folder(paths: &[PathBuf]) -> PathBuf {
    let mut common: Option<PathBuf> = None;
    for path in paths {
        let parent = path.parent().unwrap_or(path);
        common = Some(match common {
            None => parent.to_path_buf(),
            Some(c) => c
                .components()
                .zip(parent.components())
                .take_while(|(a, b)| a == b)
                .map(|(a, _)| a)
                .collect(),
        });
    }
    common.unwrap_or_default()
}

/// Each submission's id: its path relative to the deepest folder holding them all (a
/// `.rs` file's without the extension, `/` between folders).
///
/// # Errors
/// [`Error::Usage`] when a submission is given twice, or two have the same id (`x` and
/// `x.rs`).
pub fn submission_ids(submissions: &[PathBuf]) -> Result<Vec<String>> {
    let full: Vec<PathBuf> = submissions.iter().map(|p| full_path(p)).collect();
    let base = common_folder(&full);
    let mut ids: Vec<String> = Vec::new();
    for (i, path) in full.iter().enumerate() {
        let relative = path.strip_prefix(&base).unwrap_or(path);
        let relative = if relative.extension().is_some_and(|e| e == "rs") {
            relative.with_extension("")
        } else {
            relative.to_path_buf()
        };
        let id = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        let id = if id.is_empty() {
            "submission".into()
        } else {
            id
        };
        if let Some(j) = ids.iter().position(|other| *other == id) {
            let how = if full[j] == *path {
                "is given twice"
            } else {
                "has the same id as another"
            };
            return Err(Error::Usage(format!(
                "the submission {} {how} ({}, id {id}): give each submission once, under a name of its own",
                submissions[i].display(),
                submissions[j].display()
            )));
        }
        ids.push(id);
    }
    Ok(ids)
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
    if !tests.is_empty() {
        row.max_score = tests.iter().filter_map(|t| t["max_score"].as_f64()).sum();
        row.passed = (
            tests.iter().filter(|t| t["status"] == "passed").count(),
            tests.len(),
        );
    }
    row.status = if tests.is_empty() {
        format!(
            "not graded: {}",
            last_lines(&String::from_utf8_lossy(stderr), 1)
        )
    } else {
        "graded".into()
    };
}

/// `grades.csv`: a line per submission (commas in an id or a status become spaces).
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
    /// Every case a submission's `check` runs (the built-in ones and the folders').
    all_cases: Vec<Case>,
    dependency: &'a Dependency,
    out: &'a Path,
    cargo: String,
    target: PathBuf,
}

impl Class<'_> {
    /// Grades one submission: finds its `lib.rs`, builds its project and runs its `check`,
    /// writing its results and report into `OUT`.
    fn grade(&self, submission: &Path, name: &str) -> Result<Graded> {
        let started = Instant::now();
        let results = self.out.join(format!("{name}.json"));
        if let Some(parent) = results.parent() {
            std::fs::create_dir_all(parent).map_err(|e| write_error(parent, &e))?;
        }
        let mut row = Graded {
            name: name.to_string(),
            score: 0.0,
            max_score: self.all_cases.iter().map(|c| c.points).sum(),
            passed: (0, self.all_cases.len()),
            seconds: 0.0,
            status: String::new(),
        };
        let Some(lib) = find_lib_rs(submission) else {
            row.status = "no src/lib.rs".into();
            let why = "No src/lib.rs was found in the submission.";
            write_atomic(&results, zero_results(why, "", &self.all_cases).as_bytes())?;
            return Ok(row);
        };
        let build = self.build(name, &lib)?;
        if !build.status.success() {
            let log = String::from_utf8_lossy(&build.stderr);
            let first = first_error(&log);
            row.status = format!("did not build: {first}");
            let why = format!("The submission does not build: {first}");
            let output = last_lines(&log, 60);
            write_atomic(
                &results,
                zero_results(&why, &output, &self.all_cases).as_bytes(),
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
    let ids = submission_ids(submissions)?;
    let options = CheckOptions {
        case_dirs: cases.to_vec(),
        ..CheckOptions::default()
    };
    let all_cases = cases_for(assignment, &options)?.cases;
    std::fs::create_dir_all(out).map_err(|e| write_error(out, &e))?;
    let class = Class {
        assignment,
        cases,
        all_cases,
        dependency,
        out,
        cargo: std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()),
        target: out.join("target"),
    };
    let graded = submissions
        .iter()
        .zip(&ids)
        .map(|(submission, id)| class.grade(submission, id))
        .collect::<Result<Vec<_>>>()?;
    write_atomic(&out.join("grades.csv"), grades_csv(&graded).as_bytes())?;
    Ok(graded)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("whitted-class-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn two_submissions_of_one_name_in_two_folders_have_two_ids() {
        let dir = scratch("ids");
        for folder in ["subs/heckbert", "subs/ada", "sec2/heckbert"] {
            std::fs::create_dir_all(dir.join(folder)).unwrap();
        }
        std::fs::write(dir.join("subs/bob.rs"), "").unwrap();
        let ids = submission_ids(&[dir.join("subs/heckbert"), dir.join("sec2/heckbert")]).unwrap();
        assert_eq!(ids, ["subs/heckbert", "sec2/heckbert"]);
        // A folder of submissions names them by their own names; a file without `.rs`.
        let ids = submission_ids(&[
            dir.join("subs/ada"),
            dir.join("subs/bob.rs"),
            dir.join("subs/heckbert"),
        ])
        .unwrap();
        assert_eq!(ids, ["ada", "bob", "heckbert"]);
        assert_eq!(
            submission_ids(&[dir.join("sec2/heckbert")]).unwrap(),
            ["heckbert"]
        );
    }

    #[test]
    fn a_submission_given_twice_is_refused() {
        let dir = scratch("twice");
        std::fs::create_dir_all(dir.join("subs/ada")).unwrap();
        std::fs::write(dir.join("subs/ada.rs"), "").unwrap();
        let twice = submission_ids(&[dir.join("subs/ada"), dir.join("subs/../subs/ada")]);
        let message = twice.unwrap_err().to_string();
        assert!(message.contains("is given twice"), "{message}");
        let same = submission_ids(&[dir.join("subs/ada"), dir.join("subs/ada.rs")]);
        let message = same.unwrap_err().to_string();
        assert!(message.contains("has the same id as another"), "{message}");
        assert!(message.contains("id ada"), "{message}");
    }

    #[test]
    fn the_first_error_is_the_compilers_with_its_place() {
        let log = "   Compiling x v0.1.0\nwarning: unused\nerror[E0308]: mismatched types\n  --> src/lib.rs:12:5\n   |\nerror: aborting\n";
        assert_eq!(
            first_error(log),
            "error[E0308]: mismatched types src/lib.rs:12:5"
        );
        assert_eq!(first_error("no errors here\nlast"), "last");
    }
}
