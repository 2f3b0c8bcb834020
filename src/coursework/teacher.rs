//! The teacher's side of the coursework, as `whitted coursework` runs it: a student
//! project written for an assignment, a case file's answers filled in by the reference,
//! and a class graded, each with what it says when it is done. The repository a project
//! depends on is found here too: a folder given, made absolute, or the one this program
//! was built from.

use std::path::{Path, PathBuf};

use super::assignment::Assignment;
use super::class::{grade_submissions, Graded};
use super::template::{write_project, Dependency};
use crate::ground::error::{Error, Result};

/// whitted as a project's dependency: the repository in `folder` (made absolute, since a
/// project may be built from anywhere), or else the one this program was built from.
///
/// # Errors
/// A folder that cannot be read; [`Error::Usage`] when there is no folder and this
/// program's repository is gone.
pub fn repository(folder: Option<&Path>) -> Result<Dependency> {
    Ok(Dependency::Path(match folder {
        Some(path) => absolute(path)?,
        None => this_repository()?,
    }))
}

/// Writes the student project for `assignment` into `folder`, getting whitted from
/// `dependency` (a folder must hold the repository's `Cargo.toml`), and says what it
/// wrote and what to do next.
///
/// # Errors
/// [`Error::Usage`] for a folder that is not the repository, or a project folder that is
/// not empty without `force`; files that cannot be written.
pub fn new_project(
    folder: &Path,
    assignment: Assignment,
    dependency: &Dependency,
    force: bool,
) -> Result<String> {
    if let Dependency::Path(path) = dependency {
        if !path.join("Cargo.toml").is_file() {
            return Err(Error::Usage(format!(
                "{} holds no Cargo.toml: it is not the whitted repository",
                path.display()
            )));
        }
    }
    let written = write_project(folder, assignment, dependency, force)?;
    let mut text = format!(
        "wrote the {} assignment ({}) to {}, depending on whitted by {}:\n",
        assignment,
        assignment.title(),
        folder.display(),
        dependency.toml()
    );
    for path in written {
        text.push_str(&format!("  {}\n", path.display()));
    }
    text.push_str(&format!(
        "next: cd {} && cargo run -- check    (cargo run -- help lists every command)\n",
        folder.display()
    ));
    Ok(text)
}

/// The case file at `file` with the reference's answer (`expect`) filled in for every
/// unit input.
///
/// # Errors
/// A file that cannot be read or is not a case file.
pub fn answered(file: &Path) -> Result<String> {
    super::answers::answered_within(file, super::answers::MAX_CASE_FILE_BYTES)
}

/// A class graded: how each submission went, and the folder its reports are in.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassGrades {
    /// Each submission's grade, in the order given.
    pub graded: Vec<Graded>,
    /// The folder of the projects, reports, results and `grades.csv` (absolute).
    pub out: PathBuf,
}

/// Grades `submissions` for `assignment` with the built-in cases and those in the folders
/// `cases`, each built against `dependency`, into the folder `out` (created if missing).
///
/// # Errors
/// When `out` cannot be written or cargo cannot be run at all.
pub fn grade_class(
    submissions: &[PathBuf],
    assignment: Assignment,
    cases: &[PathBuf],
    dependency: &Dependency,
    out: &Path,
) -> Result<ClassGrades> {
    let out = absolute_or_new(out)?;
    let graded = grade_submissions(submissions, assignment, cases, dependency, &out)?;
    Ok(ClassGrades { graded, out })
}

impl ClassGrades {
    /// One line per submission (its name, score, cases passed, time and status), then
    /// where `grades.csv` is.
    #[must_use]
    pub fn table(&self) -> String {
        let mut text = String::new();
        for g in &self.graded {
            text.push_str(&format!(
                "{:30} {:>5}/{:<5} {:>3}/{:<3} cases {:6.1} s  {}\n",
                g.name, g.score, g.max_score, g.passed.0, g.passed.1, g.seconds, g.status
            ));
        }
        text.push_str(&format!(
            "grades: {}\n",
            self.out.join("grades.csv").display()
        ));
        text
    }

    /// For a class of one, copies its Gradescope results to `path`; for more, nothing.
    ///
    /// # Errors
    /// The results cannot be read, or `path` cannot be written.
    pub fn write_results(&self, path: &Path) -> Result<()> {
        if let [one] = self.graded.as_slice() {
            let results =
                std::fs::read(self.out.join(format!("{}.json", one.name))).map_err(|source| {
                    Error::Read {
                        path: self.out.clone(),
                        source,
                    }
                })?;
            crate::output::atomic::write_atomic(path, &results)?;
        }
        Ok(())
    }
}

/// The repository this program was built from, if it is still there.
fn this_repository() -> Result<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if here.join("Cargo.toml").is_file() {
        Ok(here)
    } else {
        Err(Error::Usage(format!(
            "the repository this program was built from ({}) is gone; pass --path DIR or --git URL",
            here.display()
        )))
    }
}

/// A folder to write into, made absolute (created if missing).
fn absolute_or_new(path: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(path).map_err(|e| Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    absolute(path)
}

/// `path` made absolute (a project may be built from anywhere).
fn absolute(path: &Path) -> Result<PathBuf> {
    path.canonicalize().map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })
}
