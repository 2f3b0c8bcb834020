//! Errors as values: every failure the library can meet, with where it happened.
//!
//! `main` prints an error once, as `error: ...`, and exits with [`Error::exit_code`]:
//! 1 for bad input (a scene, a texture, an output that cannot be written), 2 for bad
//! usage of the command line (a pixel outside the image, an unknown option value).

use std::fmt;
use std::path::PathBuf;

/// One problem found in a scene: where (a JSON path such as `objects[3].sphere.radius`)
/// and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// JSON path of the offending value.
    pub json_path: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.json_path, self.message)
    }
}

/// Everything that can go wrong.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        source: std::io::Error,
    },
    /// The scene is not valid JSON.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Syntax {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser expected.
        message: String,
    },
    /// The JSON does not have the shape of a scene.
    #[error("{}:{line}:{column}: {json_path}: {message}", path.display())]
    Schema {
        /// The scene file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// JSON path of the offending value.
        json_path: String,
        /// What was found and what was expected.
        message: String,
    },
    /// The scene parsed but makes no sense; every problem found is listed.
    #[error("{}: {}", path.display(), problems_text(problems))]
    Invalid {
        /// The scene file.
        path: PathBuf,
        /// All the problems, in file order.
        problems: Vec<Problem>,
    },
    /// An output could not be written.
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The command line asks for something impossible.
    #[error("{0}")]
    Usage(String),
}

fn problems_text(problems: &[Problem]) -> String {
    match problems {
        [one] => one.to_string(),
        many => {
            let lines: Vec<String> = many.iter().map(|p| format!("  {p}")).collect();
            format!("{} problems:\n{}", many.len(), lines.join("\n"))
        }
    }
}

impl Error {
    /// The process exit code for this error: 2 for usage errors, 1 for everything else.
    #[must_use]
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Usage(_) => 2,
            _ => 1,
        }
    }
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
