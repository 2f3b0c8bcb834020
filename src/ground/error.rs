//! Errors as values: every failure the library can meet, with where it happened.
//!
//! `main` prints an error once, as `error: ...`, and exits with [`Error::exit_code`]:
//! 1 for bad input (a scene, a texture, an output that cannot be written), 2 for bad
//! usage of the command line (a pixel outside the image, an unknown option value).
//!
//! A problem inside a scene file is shown as rustc shows one in a source file: the file,
//! line and column, what is wrong, then the offending line with a caret under the value.

use std::fmt;
use std::path::{Path, PathBuf};

/// One problem found in a scene: where (a JSON path such as `objects[3].sphere.radius`,
/// and the line and column of its value in the file) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// JSON path of the offending value.
    pub json_path: String,
    /// What is wrong and what was expected.
    pub message: String,
    /// 1-based line of the offending value in the file (0 when unknown).
    pub line: usize,
    /// 1-based column, in characters (0 when unknown).
    pub column: usize,
    /// The offending line of the file with a caret under the value (empty when unknown).
    pub snippet: String,
}

impl Problem {
    /// A problem at `json_path`, not yet located in the file.
    #[must_use]
    pub fn new(json_path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            json_path: json_path.into(),
            message: message.into(),
            line: 0,
            column: 0,
            snippet: String::new(),
        }
    }

    /// The problem as printed for `file`: `file:line:column: path: message`, then the
    /// offending line of the file with a caret under the value.
    #[must_use]
    pub fn located_in(&self, file: &Path) -> String {
        let mut text = if self.line > 0 {
            format!("{}:{}:{}: {self}", file.display(), self.line, self.column)
        } else {
            format!("{}: {self}", file.display())
        };
        if !self.snippet.is_empty() {
            text.push('\n');
            text.push_str(&self.snippet);
        }
        text
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.json_path, self.message)
    }
}

/// Everything that can go wrong.
#[derive(Debug)]
pub enum Error {
    /// A file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The scene is not valid JSON.
    Syntax {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column, in characters.
        column: usize,
        /// What the parser expected.
        message: String,
        /// The offending line with a caret under the column (may be empty).
        snippet: String,
    },
    /// The JSON does not have the shape of a scene.
    Schema {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column, in characters.
        column: usize,
        /// JSON path of the offending value.
        json_path: String,
        /// What was found and what was expected.
        message: String,
        /// The offending line with a caret under the value (may be empty).
        snippet: String,
    },
    /// The scene parsed but makes no sense; every problem found is listed.
    Invalid {
        /// The scene file.
        path: PathBuf,
        /// All the problems, in file order.
        problems: Vec<Problem>,
    },
    /// An output could not be written.
    Write {
        /// The output file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The command line asks for something impossible.
    Usage(String),
    /// Not a failure: the command has printed what it found and ends with this exit code
    /// (`whitted diff` with 1 when the two differ, a grader with 1 when a case fails).
    Status(u8),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Read { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            Self::Syntax {
                path,
                line,
                column,
                message,
                snippet,
            } => write!(
                f,
                "{}:{line}:{column}: {message}{}",
                path.display(),
                on_new_line(snippet)
            ),
            Self::Schema {
                path,
                line,
                column,
                json_path,
                message,
                snippet,
            } => write!(
                f,
                "{}:{line}:{column}: {json_path}: {message}{}",
                path.display(),
                on_new_line(snippet)
            ),
            Self::Invalid { path, problems } => f.write_str(&problems_text(path, problems)),
            Self::Write { path, message } => {
                write!(f, "cannot write {}: {message}", path.display())
            }
            Self::Usage(message) => f.write_str(message),
            Self::Status(code) => write!(f, "exit code {code}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

fn on_new_line(snippet: &str) -> String {
    if snippet.is_empty() {
        String::new()
    } else {
        format!("\n{snippet}")
    }
}

fn problems_text(path: &Path, problems: &[Problem]) -> String {
    match problems {
        [one] => one.located_in(path),
        many => {
            let all: Vec<String> = many.iter().map(|p| p.located_in(path)).collect();
            format!(
                "{}: {} problems\n{}",
                path.display(),
                many.len(),
                all.join("\n")
            )
        }
    }
}

impl Error {
    /// The process exit code for this error: 2 for usage errors, the code itself for
    /// [`Error::Status`], 1 for everything else.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Usage(_) => 2,
            Self::Status(code) => *code,
            _ => 1,
        }
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The candidate closest to `word` by edit distance, if it is close enough to be a likely
/// typo (at most a third of the word's length, and at least one, edits away).
#[must_use]
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(word, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// A number as errors and warnings print it: the shortest digits that read back as the
/// same `f64`, in scientific form when that is shorter for very large or very small
/// magnitudes (`1e308`, not 309 digits; `2.5e-7`, not `0.00000025`).
///
/// ```text
/// |x| ≥ 10¹⁶ or 0 < |x| < 10⁻⁵:  d.ddd…e±k;   otherwise d…d.ddd…
/// ```
#[must_use]
pub fn number(x: f64) -> String {
    let magnitude = x.abs();
    if x.is_finite() && (magnitude >= 1e16 || (magnitude > 0.0 && magnitude < 1e-5)) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The widest part of a line a snippet shows, in characters.
const SNIPPET_WIDTH: usize = 100;

/// The `line` of `text` (1-based) with a caret of `length` characters under `column`
/// (1-based, in characters), drawn as rustc draws it:
///
/// ```text
///   |
/// 4 |     {"sphere": {"center": [0, 0, 0], "radius": -1}, "material": "red"}
///   |                                                ^^
/// ```
///
/// A long line is cut to a window around the column; tabs are shown as spaces. Returns an
/// empty string when the line does not exist.
#[must_use]
pub fn snippet(text: &str, line: usize, column: usize, length: usize) -> String {
    let Some(source) = text.lines().nth(line.wrapping_sub(1)) else {
        return String::new();
    };
    let chars: Vec<char> = source
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let column = column.clamp(1, chars.len() + 1) - 1;
    let length = length.clamp(1, (chars.len().saturating_sub(column)).max(1));
    let start = if chars.len() <= SNIPPET_WIDTH {
        0
    } else {
        column.saturating_sub(SNIPPET_WIDTH / 2)
    };
    let end = (start + SNIPPET_WIDTH).min(chars.len());
    let mut shown: String = chars[start..end].iter().collect();
    let mut caret_at = column - start;
    if start > 0 {
        shown.insert_str(0, "...");
        caret_at += 3;
    }
    if end < chars.len() {
        shown.push_str("...");
    }
    let length = length.min(SNIPPET_WIDTH);
    let gutter = " ".repeat(line.to_string().len());
    format!(
        "{gutter} |\n{line} | {}\n{gutter} | {}{}",
        shown.trim_end(),
        " ".repeat(caret_at),
        "^".repeat(length)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_finds_typos_and_ignores_strangers() {
        let fields = ["center", "radius"];
        assert_eq!(closest("radus", fields), Some("radius"));
        assert_eq!(closest("cetner", fields), Some("center"));
        assert_eq!(closest("colour", fields), None);
        assert_eq!(closest("x", ["y"]), Some("y"));
    }

    #[test]
    fn numbers_print_short_and_round_trip() {
        assert_eq!(number(1e308), "1e308");
        assert_eq!(number(f64::MAX), "1.7976931348623157e308");
        assert_eq!(number(-2.5e-7), "-2.5e-7");
        assert_eq!(number(1.5), "1.5");
        assert_eq!(number(0.001), "0.001");
        assert_eq!(number(-4.0), "-4");
        assert_eq!(number(1e15), "1000000000000000");
        assert_eq!(number(0.0), "0");
        for x in [1e308, 1.2345678901234567e-300, 0.1 + 0.2, 123456.789e20] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x, "{x} reads back");
        }
    }

    #[test]
    fn snippet_puts_the_caret_under_the_column() {
        let text = "{\n  \"radius\": -1\n}";
        assert_eq!(
            snippet(text, 2, 13, 2),
            "  |\n2 |   \"radius\": -1\n  |             ^^"
        );
        assert_eq!(snippet(text, 9, 1, 1), "");
    }

    #[test]
    fn snippet_cuts_long_lines_around_the_column() {
        let text = format!("{}é!{}", "a".repeat(300), "b".repeat(300));
        let shown = snippet(&text, 1, 302, 1);
        let lines: Vec<&str> = shown.lines().collect();
        assert!(lines[1].starts_with("1 | ...a"), "{shown}");
        assert!(lines[1].ends_with("b..."), "{shown}");
        let caret = lines[2].chars().position(|c| c == '^').unwrap();
        assert_eq!(lines[1].chars().nth(caret), Some('!'));
    }
}
