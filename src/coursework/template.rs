//! The student project `whitted coursework new` writes, from the templates in
//! `lessons/coursework/template/`: `Cargo.toml` (depending on this library by path or git,
//! without its command line), `src/lib.rs` with the methods to write (their documentation
//! quotes the formula catalogue; their bodies are placeholders that compile), `src/main.rs`
//! handing them to [`super::main`], a `README.md`, a `.gitignore` and the `Cargo.lock` this
//! library is tested with.

use std::path::{Path, PathBuf};

use crate::ground::error::{Error, Result};
use crate::teach::explain::formulas::formula;

use super::assignment::Assignment;

const CARGO_TOML: &str = include_str!("../../lessons/coursework/template/Cargo.toml.in");
const MAIN_RS: &str = include_str!("../../lessons/coursework/template/main.rs.in");
const README: &str = include_str!("../../lessons/coursework/template/README.md.in");
const GITIGNORE: &str = include_str!("../../lessons/coursework/template/gitignore");
const HEADER: &str = include_str!("../../lessons/coursework/template/lib/header.rs.in");
const CARGO_LOCK: &str = include_str!("../../Cargo.lock");

/// The methods of each assignment's `src/lib.rs`.
fn methods_template(assignment: Assignment) -> &'static str {
    match assignment {
        Assignment::Sphere => include_str!("../../lessons/coursework/template/lib/sphere.rs.in"),
        Assignment::Polygon => include_str!("../../lessons/coursework/template/lib/polygon.rs.in"),
        Assignment::Shading => include_str!("../../lessons/coursework/template/lib/shading.rs.in"),
        Assignment::Shadows => include_str!("../../lessons/coursework/template/lib/shadows.rs.in"),
        Assignment::Reflection => {
            include_str!("../../lessons/coursework/template/lib/reflection.rs.in")
        }
        Assignment::Refraction => {
            include_str!("../../lessons/coursework/template/lib/refraction.rs.in")
        }
        Assignment::Recursion => {
            include_str!("../../lessons/coursework/template/lib/recursion.rs.in")
        }
    }
}

/// Where the student's project gets this library from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Dependency {
    /// A folder holding the repository.
    Path(PathBuf),
    /// A git repository, at a commit, tag or branch if given.
    Git {
        /// Its URL.
        url: String,
        /// A commit, tag or branch (`rev = "..."`), or the default branch.
        rev: Option<String>,
    },
}

impl Dependency {
    /// The dependency as `Cargo.toml` writes it, inside `{ … }`.
    #[must_use]
    pub fn toml(&self) -> String {
        let quoted = |s: &str| format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""));
        match self {
            Self::Path(path) => format!("path = {}", quoted(&path.display().to_string())),
            Self::Git { url, rev: None } => format!("git = {}", quoted(url)),
            Self::Git {
                url,
                rev: Some(rev),
            } => format!("git = {}, rev = {}", quoted(url), quoted(rev)),
        }
    }
}

/// `{{formula:ID}}` replaced by the catalogue's text; a formula of several lines continues
/// each line with what stands before the placeholder on its own (`    /// `).
fn fill_formulas(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let mut rest = line.to_string();
        while let Some(start) = rest.find("{{formula:") {
            let Some(end) = rest[start..].find("}}").map(|e| start + e) else {
                break;
            };
            let id = &rest[start + "{{formula:".len()..end];
            let prefix: String = line
                .chars()
                .take_while(|c| c.is_whitespace() || *c == '/')
                .collect();
            let body = formula(id).text.replace('\n', &format!("\n{prefix}"));
            rest = format!("{}{body}{}", &rest[..start], &rest[end + 2..]);
        }
        out.push_str(&rest);
        out.push('\n');
    }
    out
}

/// The words for an assignment's methods: "method `reflect`", "methods `a` and `b`".
fn methods_words(assignment: Assignment) -> String {
    let names: Vec<String> = assignment
        .methods()
        .iter()
        .map(|m| format!("`{m}`"))
        .collect();
    match names.as_slice() {
        [one] => format!("method {one}"),
        [init @ .., last] => format!("methods {} and {last}", init.join(", ")),
        [] => String::new(),
    }
}

/// The name of the student's package and of its library crate.
#[must_use]
pub fn package_name(assignment: Assignment) -> (String, String) {
    (
        format!("{}-stages", assignment.name()),
        format!("{}_stages", assignment.name()),
    )
}

fn fill(text: &str, assignment: Assignment, dependency: &Dependency) -> String {
    let (package, krate) = package_name(assignment);
    let variant = {
        let name = assignment.name();
        let mut chars = name.chars();
        chars
            .next()
            .map(|c| c.to_ascii_uppercase().to_string() + chars.as_str())
            .unwrap_or_default()
    };
    fill_formulas(text)
        .replace("{{title}}", assignment.title())
        .replace("{{lesson}}", assignment.lesson())
        .replace("{{methods}}", &methods_words(assignment))
        .replace("{{package}}", &package)
        .replace("{{crate}}", &krate)
        .replace("{{Assignment}}", &variant)
        .replace("{{assignment}}", assignment.name())
        .replace("{{scene}}", assignment.scene())
        .replace("{{dependency}}", &dependency.toml())
}

/// The student's `src/lib.rs` for `assignment`: the methods to write, with placeholders.
#[must_use]
pub fn lib_rs(assignment: Assignment) -> String {
    let dependency = Dependency::Path(PathBuf::new());
    fill(HEADER, assignment, &dependency)
        + "\n"
        + &fill(methods_template(assignment), assignment, &dependency)
}

/// `lib_rs` with everything from its first `impl` block on replaced by `block` (what a
/// student does who pastes a whole answer in).
#[must_use]
pub fn with_methods(lib_rs: &str, block: &str) -> String {
    let start = lib_rs.find("\nimpl ").map_or(lib_rs.len(), |i| i + 1);
    format!("{}{}", &lib_rs[..start], block)
}

/// Every file of the project, as `(path within it, text)`.
#[must_use]
pub fn project_files(assignment: Assignment, dependency: &Dependency) -> Vec<(PathBuf, String)> {
    vec![
        (
            PathBuf::from("Cargo.toml"),
            fill(CARGO_TOML, assignment, dependency),
        ),
        (PathBuf::from("Cargo.lock"), CARGO_LOCK.to_string()),
        (
            PathBuf::from("README.md"),
            fill(README, assignment, dependency),
        ),
        (PathBuf::from(".gitignore"), GITIGNORE.to_string()),
        (
            PathBuf::from("src/main.rs"),
            fill(MAIN_RS, assignment, dependency),
        ),
        (PathBuf::from("src/lib.rs"), lib_rs(assignment)),
    ]
}

/// Writes the project into `folder` (created if missing). A folder that already holds
/// something is refused unless `force`, so that a student's work is never overwritten by
/// accident.
///
/// # Errors
/// [`Error::Usage`] for a folder that is not empty; [`Error::Write`] when a file cannot be
/// written.
pub fn write_project(
    folder: &Path,
    assignment: Assignment,
    dependency: &Dependency,
    force: bool,
) -> Result<Vec<PathBuf>> {
    let not_empty = std::fs::read_dir(folder).is_ok_and(|mut entries| entries.next().is_some());
    if not_empty && !force {
        return Err(Error::Usage(format!(
            "{} is not empty; choose a new folder (or pass --force to write over the project's files)",
            folder.display()
        )));
    }
    if folder.exists() && !folder.is_dir() {
        return Err(Error::Usage(format!(
            "{} is a file, not a folder",
            folder.display()
        )));
    }
    let files = project_files(assignment, dependency);
    for (relative, _) in &files {
        no_link_out(folder, relative)?;
    }
    let mut written = Vec::new();
    for (relative, text) in files {
        let path = folder.join(&relative);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::Write {
                path: parent.to_path_buf(),
                message: e.to_string(),
            })?;
        }
        crate::output::atomic::write_atomic(&path, text.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// Checks that writing `relative` inside `folder` follows no symbolic link out of it: each
/// of its folders and the file itself, where they exist, are in `folder` once links are
/// resolved.
///
/// # Errors
/// [`Error::Usage`] naming the link and where it leads.
fn no_link_out(folder: &Path, relative: &Path) -> Result<()> {
    let Ok(inside) = folder.canonicalize() else {
        return Ok(());
    };
    let mut path = folder.to_path_buf();
    for part in relative.components() {
        path.push(part);
        let is_link = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink());
        if !is_link {
            continue;
        }
        let target = path.canonicalize();
        if !target.as_ref().is_ok_and(|t| t.starts_with(&inside)) {
            let leads = target.map_or_else(
                |_| "nowhere that exists".to_string(),
                |t| t.display().to_string(),
            );
            return Err(Error::Usage(format!(
                "{} is a symbolic link to {leads}, out of {}: the project is not written through it (remove the link, or choose a new folder)",
                path.display(),
                folder.display()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_placeholder_is_filled_and_formulas_are_quoted() {
        for assignment in Assignment::ALL {
            let dependency = Dependency::Git {
                url: "https://example.org/whitted.git".into(),
                rev: Some("v1".into()),
            };
            for (path, text) in project_files(assignment, &dependency) {
                assert!(
                    !text.contains("{{"),
                    "{assignment}: {} has a placeholder left",
                    path.display()
                );
            }
            let lib = lib_rs(assignment);
            for method in assignment.methods() {
                assert!(
                    lib.contains(&format!("fn {}(", method.name())),
                    "{assignment}: {method}"
                );
                let quoted = method
                    .formulas()
                    .iter()
                    .filter(|id| lib.contains(formula(id).text.lines().next().unwrap()));
                assert!(
                    quoted.count() > 0,
                    "{assignment}: {method} quotes no formula"
                );
            }
        }
        let lib = lib_rs(Assignment::Sphere);
        // A formula of three lines keeps the doc comment's prefix on each.
        assert!(
            lib.contains("    /// A = xd² + yd² + zd² = d · d\n    /// B = 2[xd"),
            "{lib}"
        );
    }

    #[test]
    fn dependencies_are_written_as_cargo_reads_them() {
        assert_eq!(
            Dependency::Path(PathBuf::from("/src/whitted")).toml(),
            "path = \"/src/whitted\""
        );
        let git = Dependency::Git {
            url: "https://example.org/w.git".into(),
            rev: None,
        };
        assert_eq!(git.toml(), "git = \"https://example.org/w.git\"");
    }

    #[test]
    fn pasting_methods_replaces_the_placeholders() {
        let lib = lib_rs(Assignment::Reflection);
        let answer = include_str!("../../lessons/coursework/answers/reflection.rs");
        let pasted = with_methods(&lib, answer);
        assert!(pasted.contains("d - 2.0 * d.dot(n) * n"));
        assert!(!pasted.contains("placeholder"));
        assert!(pasted.starts_with("//! Assignment: the mirror direction"));
        assert!(
            pasted.ends_with(");\n"),
            "the answer ends with the reference's units"
        );
    }
}
