//! The printers: an [`Explanation`] as text for the terminal, as markdown for a lesson page
//! (each formula in TeX from the catalogue) and as JSON. Each ray's steps are headed by its
//! number and path (`#4 viewing > refraction`), and each formula by where it comes from
//! (`[slide 15]`, `[addition: Phong 1975]`). They only read the steps; every number was
//! formatted when the step was made.

use std::fmt::Write;

use super::format::vec3;
use super::formulas::formula;
use super::step::{Explanation, Stage};

fn header(explanation: &Explanation) -> String {
    format!(
        "pixel ({}, {}) of {}: color {}",
        explanation.pixel[0],
        explanation.pixel[1],
        explanation.scene,
        vec3(explanation.color)
    )
}

/// The explanation as text for the terminal.
#[must_use]
pub fn to_text(explanation: &Explanation) -> String {
    let mut out = header(explanation);
    out.push('\n');
    for line in &explanation.context {
        let _ = writeln!(out, "{line}");
    }
    let mut ray = String::new();
    for step in &explanation.steps {
        let heading = step.heading();
        if heading != ray {
            let _ = write!(out, "\n{heading}\n");
            ray = heading;
        }
        let _ = writeln!(out, "  [{}] {}", stage_name(step.stage), step.title);
        for c in &step.calcs {
            let mut lines = c.formula.lines();
            let first = lines.next().unwrap_or("");
            if c.numbers.is_empty() {
                let _ = writeln!(out, "    {first} = {}   [{}]", c.result, c.source);
            } else {
                let _ = writeln!(out, "    {first}   [{}]", c.source);
                for more in lines {
                    let _ = writeln!(out, "    {more}");
                }
                let _ = writeln!(out, "      = {}", c.numbers);
                let _ = writeln!(out, "      = {}", c.result);
            }
        }
        if let Some(v) = &step.verdict {
            let _ = writeln!(out, "    → {v}");
        }
        if let Some(n) = &step.note {
            let _ = writeln!(out, "    note: {n}");
        }
        if let Some(d) = &step.departure {
            let _ = writeln!(out, "    departure: {d}");
        }
    }
    out
}

fn stage_name(stage: Stage) -> &'static str {
    match stage {
        Stage::Camera => "camera",
        Stage::Sphere => "sphere",
        Stage::Polygon => "polygon",
        Stage::Cylinder => "cylinder",
        Stage::Cone => "cone",
        Stage::Shading => "shading",
        Stage::Shadow => "shadow",
        Stage::Reflection => "reflection",
        Stage::Refraction => "refraction",
        Stage::Texture => "texture",
        Stage::Sum => "sum",
        Stage::Search => "search",
    }
}

/// The explanation as markdown for a lesson page: each formula in TeX, then its numbers.
#[must_use]
pub fn to_markdown(explanation: &Explanation) -> String {
    let mut out = format!("**{}**\n", header(explanation));
    for line in &explanation.context {
        let _ = write!(out, "\n*{line}*\n");
    }
    let mut ray = String::new();
    for step in &explanation.steps {
        let heading = step.heading();
        if heading != ray {
            let _ = write!(out, "\n### {heading}\n");
            ray = heading;
        }
        let _ = write!(out, "\n**{}** ({})", step.title, stage_name(step.stage));
        if let Some(f) = step.formula.map(formula) {
            let _ = write!(
                out,
                ", `{}` ({})\n\n$$ {} $$\n\n",
                f.function, f.source, f.tex
            );
        } else {
            out.push_str("\n\n");
        }
        for c in &step.calcs {
            let formula = c.formula.replace('\n', "; ");
            if c.numbers.is_empty() {
                let _ = writeln!(out, "- `{formula}` = `{}` *[{}]*", c.result, c.source);
            } else {
                let _ = writeln!(
                    out,
                    "- `{formula}` = `{}` = **`{}`** *[{}]*",
                    c.numbers, c.result, c.source
                );
            }
        }
        if let Some(v) = &step.verdict {
            let _ = writeln!(out, "- {v}");
        }
        if let Some(n) = &step.note {
            let _ = writeln!(out, "- *note: {n}*");
        }
        if let Some(d) = &step.departure {
            let _ = writeln!(out, "- *departure: {d}*");
        }
    }
    out
}

/// The explanation as JSON: the same steps as data.
///
/// # Errors
/// Only if serialisation fails (it does not for finite numbers).
pub fn to_json(explanation: &Explanation) -> crate::ground::error::Result<String> {
    crate::output::json::to_pretty(explanation).map(|s| s + "\n")
}
