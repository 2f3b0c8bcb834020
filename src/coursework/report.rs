//! The grader's report: for the terminal, as markdown, and as Gradescope's `results.json`.

use std::fmt::Write;

use serde::Serialize;
use serde_json::{json, Value};

use super::assignment::Assignment;
use super::cases::Visibility;
use super::finding::{Finding, Status};
use super::run::CaseResult;

/// Every case's result, with what was graded.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The assignment.
    pub assignment: Assignment,
    /// The case files read, each with its version.
    pub files: Vec<(String, String)>,
    /// Case files in `--cases` folders that are for another assignment.
    pub skipped: Vec<String>,
    /// The results, in the order of the cases.
    pub results: Vec<CaseResult>,
    /// How long grading took, in seconds.
    pub seconds: f64,
}

fn points(x: f64) -> String {
    if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

/// What a report has already printed: each set of formulas once, each mistake (a quantity
/// with its hint) once, and what the ray numbers mean the first time a ray has two.
#[derive(Default)]
struct Seen {
    formulas: Vec<Vec<String>>,
    /// Each mistake's quantity and hint, with the case that showed it first.
    mistakes: Vec<((String, Option<String>), String)>,
    numbering: bool,
}

/// The lines that explain a finding, each starting with `indent`.
fn finding_lines(finding: &Finding, indent: &str, seen: &mut Seen) -> Vec<String> {
    let mut lines = Vec::new();
    let mut place = Vec::new();
    if let Some([x, y]) = finding.pixel {
        place.push(format!("pixel ({x}, {y})"));
    }
    if let Some(ray) = &finding.ray {
        place.push(format!("ray {ray}"));
    }
    if !place.is_empty() {
        lines.push(format!("first: {}", place.join(", ")));
    }
    if let Some(call) = &finding.call {
        lines.push(format!("call: {call}"));
    }
    lines.push(format!("{}: yours {}", finding.quantity, finding.yours));
    if !finding.reference.is_empty() {
        lines.push(format!(
            "{}  reference {}",
            " ".repeat(finding.quantity.chars().count()),
            finding.reference
        ));
    }
    if !finding.detail.is_empty() {
        lines.push(finding.detail.clone());
    }
    if finding.call.is_none() && !finding.inputs.is_empty() {
        let inputs: Vec<String> = finding
            .inputs
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        lines.push(format!("inputs: {}", inputs.join("; ")));
    }
    if seen.formulas.contains(&finding.formulas) {
        lines.push("formulas: as above".to_string());
    } else {
        for formula in &finding.formulas {
            lines.push(format!("formula {formula}"));
        }
        seen.formulas.push(finding.formulas.clone());
    }
    if let Some(hint) = &finding.hint {
        lines.push(format!("hint: {hint}"));
    }
    lines.into_iter().map(|l| format!("{indent}{l}")).collect()
}

/// What a case's result says, beyond its line in the table; a mistake already shown (the
/// same quantity wrong, with the same hint) is one line that names the case that showed it.
fn case_details(result: &CaseResult, indent: &str, seen: &mut Seen) -> Vec<String> {
    let mut lines = vec![format!("{indent}{}", result.summary)];
    let repeated = result.finding.as_ref().and_then(|finding| {
        let key = (
            finding.quantity.clone(),
            finding.hint.as_deref().map(without_numbers),
        );
        seen.mistakes
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, first)| (finding, first))
    });
    if let Some((finding, first)) = repeated {
        lines[0] = format!(
            "{indent}{}: the same mistake as in “{first}” above (yours {}, reference {})",
            result.summary,
            clip(&finding.yours),
            clip(&finding.reference)
        );
    } else if let Some(finding) = &result.finding {
        let key = (
            finding.quantity.clone(),
            finding.hint.as_deref().map(without_numbers),
        );
        seen.mistakes.push((key, result.name.clone()));
        lines.extend(finding_lines(finding, indent, seen));
    }
    for note in &result.notes {
        lines.push(format!("{indent}note: {note}"));
    }
    explain_numbering(&mut lines, indent, seen);
    lines
}

/// After the first line that numbers a ray of the student's tree (`(B: #7)`), a line that
/// says what the numbers are.
fn explain_numbering(lines: &mut Vec<String>, indent: &str, seen: &mut Seen) {
    if seen.numbering {
        return;
    }
    if let Some(at) = lines.iter().position(|l| l.contains("(B: #")) {
        lines.insert(
            at + 1,
            format!(
                "{indent}(a ray's number is its place in the reference's tree; B: # is the \
                 same ray's in yours, where the rays traced before it differ)"
            ),
        );
        seen.numbering = true;
    }
}

/// A hint with each number in it left out: the same mistake's hint at other inputs.
fn without_numbers(hint: &str) -> String {
    let mut text = String::with_capacity(hint.len());
    let mut in_number = false;
    for c in hint.chars() {
        let numeric = c.is_ascii_digit() || (in_number && matches!(c, '.' | 'e' | '-'));
        if numeric && !in_number {
            text.push('#');
        }
        if !numeric {
            text.push(c);
        }
        in_number = numeric;
    }
    text
}

/// A value cut to a length a one-line summary can hold.
fn clip(text: &str) -> String {
    const MOST: usize = 60;
    if text.chars().count() <= MOST {
        text.to_string()
    } else {
        text.chars().take(MOST).collect::<String>() + "…"
    }
}

impl Report {
    /// The points earned.
    #[must_use]
    pub fn score(&self) -> f64 {
        self.results.iter().map(|r| r.score).sum()
    }

    /// The points there are.
    #[must_use]
    pub fn max_score(&self) -> f64 {
        self.results.iter().map(|r| r.points).sum()
    }

    /// True when every case passed.
    #[must_use]
    pub fn all_passed(&self) -> bool {
        self.results.iter().all(|r| r.status == Status::Passed)
    }

    fn passed_count(&self) -> usize {
        self.results
            .iter()
            .filter(|r| r.status == Status::Passed)
            .count()
    }

    fn header(&self) -> Vec<String> {
        let files: Vec<String> = self
            .files
            .iter()
            .map(|(f, v)| format!("{f} (version {v})"))
            .collect();
        let mut lines = vec![
            format!(
                "whitted check: {}, {}",
                self.assignment,
                self.assignment.title()
            ),
            format!("cases: {}", files.join(", ")),
        ];
        for skipped in &self.skipped {
            lines.push(format!("skipped {skipped}: it is for another assignment"));
        }
        lines
    }

    /// The last line: `score 7/12: 5 of 8 cases passed (3.1 s)`.
    #[must_use]
    pub fn score_line(&self) -> String {
        format!(
            "score {}/{}: {} of {} cases passed ({:.1} s)",
            points(self.score()),
            points(self.max_score()),
            self.passed_count(),
            self.results.len(),
            self.seconds
        )
    }

    /// For the terminal: a line per case, the details of each that failed, the score.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut text = self.header().join("\n") + "\n\n";
        let mut seen = Seen::default();
        let width = self
            .results
            .iter()
            .map(|r| r.name.chars().count())
            .max()
            .unwrap_or(0);
        for result in &self.results {
            let mark = if result.status == Status::Passed {
                "✓"
            } else {
                "✗"
            };
            let status = if result.status == Status::Passed || result.status == Status::Failed {
                String::new()
            } else {
                format!("  ({})", result.status.name())
            };
            let _ = writeln!(
                text,
                "  {mark} {:width$}  {:>5}  {:6.2} s{status}",
                result.name,
                format!("{}/{}", points(result.score), points(result.points)),
                result.seconds,
            );
            if result.status != Status::Passed || !result.notes.is_empty() {
                let details = if result.status == Status::Passed {
                    let mut lines = result
                        .notes
                        .iter()
                        .map(|n| format!("      note: {n}"))
                        .collect();
                    explain_numbering(&mut lines, "      ", &mut seen);
                    lines
                } else {
                    case_details(result, "      ", &mut seen)
                };
                for line in details {
                    let _ = writeln!(text, "{line}");
                }
            }
        }
        let _ = writeln!(text, "\n{}", self.score_line());
        text
    }

    /// As markdown: a table of the cases, then the details of each that failed.
    #[must_use]
    pub fn to_markdown(&self) -> String {
        let header = self.header();
        let mut text = format!("## {}\n\n", header[0]);
        for line in &header[1..] {
            let _ = writeln!(text, "{line}  ");
        }
        text.push_str("\n| case | points | time | result |\n|---|---:|---:|---|\n");
        for r in &self.results {
            let _ = writeln!(
                text,
                "| {} | {}/{} | {:.2} s | {} |",
                r.name.replace('|', "\\|"),
                points(r.score),
                points(r.points),
                r.seconds,
                r.status.name()
            );
        }
        let _ = writeln!(text, "\n**{}**", self.score_line());
        let mut seen = Seen::default();
        for r in self
            .results
            .iter()
            .filter(|r| r.status != Status::Passed || !r.notes.is_empty())
        {
            let _ = writeln!(text, "\n### {}\n\n```text", r.name);
            for line in case_details(r, "", &mut seen) {
                let _ = writeln!(text, "{line}");
            }
            text.push_str("```\n");
        }
        text
    }

    /// Gradescope's `results.json`: `score`, `execution_time`, `output` and one test per
    /// case with `name`, `score`, `max_score`, `status`, `output` and `visibility`.
    ///
    /// The student reads it: a case that is not `visible` says how it ended and which
    /// quantity was wrong, never its inputs, answers or scene, and the top-level output names
    /// the built-in case files only (the teacher's are counted, not named). The report of
    /// `check` shows everything, for the teacher.
    #[must_use]
    pub fn to_gradescope(&self) -> Value {
        let tests: Vec<Value> = self
            .results
            .iter()
            .map(|r| {
                let output = if r.visibility == Visibility::Visible {
                    case_details(r, "", &mut Seen::default()).join("\n")
                } else {
                    hidden_output(r)
                };
                json!({
                    "name": r.name,
                    "score": r.score,
                    "max_score": r.points,
                    "status": if r.status == Status::Passed { "passed" } else { "failed" },
                    "output": format!("{:.2} s\n{output}", r.seconds),
                    "visibility": visibility_name(r.visibility),
                })
            })
            .collect();
        let builtin: Vec<String> = self
            .files
            .iter()
            .filter(|(f, _)| f.starts_with("builtin:"))
            .map(|(f, v)| format!("{f} (version {v})"))
            .collect();
        let others = self.files.len() - builtin.len();
        let mut cases = format!("cases: {}", builtin.join(", "));
        if others > 0 {
            let _ = write!(cases, " and {others} case file(s) of the teacher's");
        }
        let title = format!(
            "whitted check: {}, {}",
            self.assignment,
            self.assignment.title()
        );
        json!({
            "score": self.score(),
            "execution_time": self.seconds,
            "output": format!("{title}\n{cases}\n{}", self.score_line()),
            "tests": tests,
        })
    }
}

/// Gradescope's name of a visibility.
fn visibility_name(visibility: Visibility) -> &'static str {
    match visibility {
        Visibility::Visible => "visible",
        Visibility::Hidden => "hidden",
        Visibility::AfterDueDate => "after_due_date",
        Visibility::AfterPublished => "after_published",
    }
}

/// What a case that is not `visible` tells the student: how it ended, and the quantity that
/// was wrong, but none of its inputs, answers or files.
fn hidden_output(result: &CaseResult) -> String {
    let how = match (&result.status, &result.finding) {
        (Status::Passed, _) => "passed".to_string(),
        (Status::Failed, Some(finding)) => format!("failed: the {} is wrong", finding.quantity),
        (status, _) => format!("failed: {}", status.name()),
    };
    format!("{how} (the teacher's case: its inputs are not shown)")
}

/// Gradescope's `results.json` for a submission whose cases could not run (it does not
/// build): score 0, `output` saying why, and every one of `cases` failed with 0 of its
/// points and its visibility, so that the points there were are all there.
#[must_use]
pub fn not_run(cases: &[super::cases::Case], output: &str) -> Value {
    let tests: Vec<Value> = cases
        .iter()
        .map(|c| {
            json!({
                "name": c.name,
                "score": 0.0,
                "max_score": c.points,
                "status": "failed",
                "output": "not run: the submission did not build",
                "visibility": visibility_name(c.visibility),
            })
        })
        .collect();
    json!({
        "score": 0.0,
        "output": output,
        "tests": tests,
    })
}
