//! `whitted coursework`: a student project for an assignment, and the reference's answers
//! for a teacher's case file.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};

use crate::coursework::cases::builtin;
use crate::coursework::teacher::{grade_class, new_project, repository};
use crate::coursework::template::Dependency;
use crate::coursework::Assignment;
use crate::ground::error::{Error, Result};
use crate::output;

/// `whitted coursework`.
#[derive(Debug, Args)]
pub struct CourseworkArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: CourseworkCommand,
}

/// The subcommands of `whitted coursework`.
#[derive(Debug, Subcommand)]
pub enum CourseworkCommand {
    /// Write a student project: Cargo.toml, src/lib.rs with the methods to write, src/main.rs.
    ///
    /// Example: whitted coursework new /tmp/s --assignment refraction
    New(NewArgs),
    /// Fill in the reference's answer (`expect`) of every unit input of a case file.
    ///
    /// Example: whitted coursework answers hidden/refraction.json --in-place
    Answers(AnswersArgs),
    /// Grade submissions: each one's src/lib.rs built in a project of its own (one shared
    /// target folder) and graded by its check; reports, Gradescope results and grades.csv
    /// in --out.
    ///
    /// Example: whitted coursework grade submissions/* --assignment refraction --cases hidden
    Grade(GradeArgs),
    /// Print an assignment's built-in case file, a starting point for hidden cases.
    ///
    /// Example: whitted coursework cases --assignment sphere
    Cases(CasesArgs),
    /// Lesson 14's gallery: each classic mistake rendered beside the reference, as
    /// 14-NAME.png in --out, with the grader's finding printed under each name.
    ///
    /// Example: whitted coursework bugs -o images
    Bugs(BugsArgs),
}

/// `whitted coursework bugs`.
#[derive(Debug, Args)]
pub struct BugsArgs {
    /// The folder to write the pictures into (it must exist).
    #[arg(short, long)]
    pub out: PathBuf,
    /// Only this mistake (its picture's name without `14-` and `.png`: no-offset, ...).
    #[arg(long)]
    pub only: Option<String>,
}

/// `whitted coursework new`.
#[derive(Debug, Args)]
pub struct NewArgs {
    /// The folder to write the project into (created; it must be empty).
    pub folder: PathBuf,
    /// The assignment: sphere, polygon, shading, shadows, reflection, refraction or recursion.
    #[arg(long, value_parser = parse_assignment)]
    pub assignment: Assignment,
    /// Depend on the whitted repository in this folder (default: the one this program was
    /// built from).
    #[arg(long, conflicts_with = "git")]
    pub path: Option<PathBuf>,
    /// Depend on the whitted repository at this git URL instead.
    #[arg(long)]
    pub git: Option<String>,
    /// With --git: the commit, tag or branch to use.
    #[arg(long, requires = "git")]
    pub rev: Option<String>,
    /// Write into a folder that is not empty, replacing the project's files.
    #[arg(long)]
    pub force: bool,
}

/// `whitted coursework grade`.
#[derive(Debug, Args)]
pub struct GradeArgs {
    /// The submissions: folders (holding src/lib.rs, or a lib.rs somewhere) or .rs files.
    #[arg(required = true)]
    pub submissions: Vec<PathBuf>,
    /// The assignment.
    #[arg(long, value_parser = parse_assignment)]
    pub assignment: Assignment,
    /// A folder of more case files, such as hidden ones (repeatable).
    #[arg(long = "cases")]
    pub cases: Vec<PathBuf>,
    /// Where the projects, reports, results and grades.csv go.
    #[arg(long, default_value = "grades")]
    pub out: PathBuf,
    /// Depend on the whitted repository in this folder (default: the one this program was
    /// built from).
    #[arg(long)]
    pub path: Option<PathBuf>,
    /// With one submission: also write its Gradescope results to this file.
    #[arg(long)]
    pub results: Option<PathBuf>,
}

/// `whitted coursework answers`.
#[derive(Debug, Args)]
pub struct AnswersArgs {
    /// The case file.
    pub file: PathBuf,
    /// Where to write the file with the answers (default: print it); never the case file
    /// itself (that is --in-place).
    #[arg(short, long, conflicts_with = "in_place")]
    pub output: Option<PathBuf>,
    /// The largest case file read, in bytes (default 67108864 = 64 MiB), checked from its
    /// size before it is read.
    #[arg(long, default_value_t = crate::coursework::answers::MAX_CASE_FILE_BYTES,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub max_input_bytes: u64,
    /// Fill in the answers in the case file itself (written all at once).
    #[arg(short, long)]
    pub in_place: bool,
}

/// `whitted coursework cases`.
#[derive(Debug, Args)]
pub struct CasesArgs {
    /// The assignment.
    #[arg(long, value_parser = parse_assignment)]
    pub assignment: Assignment,
}

fn parse_assignment(text: &str) -> std::result::Result<Assignment, String> {
    Assignment::from_name(text).ok_or_else(|| {
        let names: Vec<&str> = Assignment::ALL.iter().map(|a| a.name()).collect();
        format!(
            "unknown assignment \"{text}\"; expected one of {}",
            names.join(", ")
        )
    })
}

/// Runs `whitted coursework`.
///
/// # Errors
/// A folder that is not empty, files that cannot be read or written, a bad case file.
pub fn run(args: &CourseworkArgs) -> Result<()> {
    match &args.command {
        CourseworkCommand::New(new) => {
            let dependency = match &new.git {
                Some(url) => Dependency::Git {
                    url: url.clone(),
                    rev: new.rev.clone(),
                },
                None => repository(new.path.as_deref())?,
            };
            if let Dependency::Path(repository) = &dependency {
                check_not_the_repository(&new.folder, repository)?;
            }
            let said = new_project(&new.folder, new.assignment, &dependency, new.force)?;
            if !super::QUIET.load(std::sync::atomic::Ordering::Relaxed) {
                super::print_stderr(&said);
            }
        }
        CourseworkCommand::Answers(answers) => {
            if let Some(path) = &answers.output {
                super::check_not_the_input(path, &answers.file).map_err(|_| {
                    Error::Usage(format!(
                        "{} is the case file being read; give the output another name, or \
                         fill in the file itself with --in-place",
                        path.display()
                    ))
                })?;
            }
            let filled = crate::coursework::answers::answered_within(
                &answers.file,
                answers.max_input_bytes,
            )?;
            let output = answers
                .output
                .as_ref()
                .or(answers.in_place.then_some(&answers.file));
            match output {
                Some(path) => output::atomic::write_atomic(path, filled.as_bytes())?,
                None => crate::output::write_stdout(&filled)?,
            }
        }
        CourseworkCommand::Cases(cases) => crate::output::write_stdout(builtin(cases.assignment))?,
        CourseworkCommand::Bugs(bugs) => {
            crate::output::write_stdout(&crate::coursework::bugs::gallery::write_gallery(
                &bugs.out,
                bugs.only.as_deref(),
            )?)?;
        }
        CourseworkCommand::Grade(grade) => {
            if grade.results.is_some() && grade.submissions.len() != 1 {
                return Err(Error::Usage("--results takes one submission".into()));
            }
            check_grade_outputs(grade)?;
            let dependency = repository(grade.path.as_deref())?;
            let class = grade_class(
                &grade.submissions,
                grade.assignment,
                &grade.cases,
                &dependency,
                &grade.out,
            )?;
            crate::output::write_stdout(&class.table())?;
            if let Some(path) = &grade.results {
                class.write_results(path)?;
            }
        }
    }
    Ok(())
}

/// Refuses a project folder that is the whitted repository it would depend on: the
/// project's `Cargo.toml` and `src/` would replace the repository's.
fn check_not_the_repository(folder: &Path, repository: &Path) -> Result<()> {
    if super::same_file(folder, repository) {
        return Err(Error::Usage(format!(
            "{} is the whitted repository the project depends on; write the project to \
             another folder",
            folder.display()
        )));
    }
    Ok(())
}

/// Refuses a grading folder (`--out`) or results file (`--results`) that would write over
/// what is graded: inside a submission or a folder of cases, or a submission's own file.
fn check_grade_outputs(grade: &GradeArgs) -> Result<()> {
    let inputs = grade
        .submissions
        .iter()
        .map(|s| (s, "a submission"))
        .chain(grade.cases.iter().map(|c| (c, "a folder of cases")));
    for (input, what) in inputs {
        let refuse = |flag: &str, output: &Path| {
            Err(Error::Usage(format!(
                "{flag} {} would write into {} ({what}); give {flag} a folder of its own",
                output.display(),
                input.display()
            )))
        };
        if super::is_within(&grade.out, input) {
            return refuse("--out", &grade.out);
        }
        if let Some(results) = &grade.results {
            if super::is_within(results, input) || super::same_file(results, input) {
                return refuse("--results", results);
            }
        }
    }
    Ok(())
}
