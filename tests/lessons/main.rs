//! Every command shown in a lesson is run, and its output must match what the lesson shows:
//! a lesson can never go stale.
//!
//! A lesson shows a command and its output in a fenced block marked `console`:
//!
//! ````text
//! ```console
//! $ whitted trace scenes/lessons/02-sphere.json --pixel 80,60
//! pixel (80, 60) of scenes/lessons/02-sphere.json: color (...)
//! ```
//! ````
//!
//! Each line starting with `$ whitted` is run (in a scratch folder where `scenes/` is the
//! shipped scenes, so outputs never land in the repository); the lines after it, up to the
//! next `$` or the end of the block, are its expected output: stdout, then stderr. In an
//! expected line, `[..]` matches any text (for timings); a line `...` matches any number of
//! lines. A command that should fail shows `? N` (its exit code) as its last line.
//!
//! A command written in a sentence or a caption (`` `whitted stages scenes/x.json -o
//! images/x.png` ``) is run too, and must succeed: the figure beside it is compared like
//! the others. Only a span that names a scene is such a command; `whitted explain SCENE
//! --pixel X,Y` is the form of one.
//!
//! After a change to the tracer's output, `LESSONS_BLESS=1 cargo test --test lessons`
//! rewrites every shown output that differs and has no `[..]` or `...` in it (those are
//! reported, to be edited by hand); read the diff before committing it.
//!
//! The answers (`lessons/answers/`) are checked too: every answer either shows a
//! `console` block, has a `rust` block (compiled and run as a doctest), carries a check,
//! or says why it has none. A check is an HTML comment beside the sentence it backs:
//!
//! ````text
//! <!-- check: whitted trace scenes/lessons/01-camera.json --pixel 0,0
//!      with: camera.fov_deg = 15
//!      expect: hit "ball" -->
//! <!-- no check: a derivation on paper -->
//! ````
//!
//! A lesson may carry checks too, beside the numbers its text states (there "the answer's
//! text" is the section around the check).
//!
//! The command is run (each `with:` first sets a field of a copy of the scene, for the
//! "change the scene" exercises); each `expect:` must occur in a line of its output
//! (spaces collapsed, `[..]` for any text), and every number in an `expect:` or `with:`
//! that has a decimal point or three digits must also be written in the answer's own
//! text, so that the sentence and the program cannot drift apart. Checks are not blessed:
//! when one fails, read the answer again and correct both.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex, OnceLock};

mod answers;
mod figures;
mod notation;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Markdown files under `lessons/`, recursively, sorted.
fn lesson_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "md") {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(&root().join("lessons"), &mut files);
    files.sort();
    files
}

/// A shown command: where it is, its arguments, and the output the lesson shows.
#[derive(Debug)]
struct Shown {
    file: PathBuf,
    line: usize,
    args: Vec<String>,
    expected: Vec<String>,
    exit_code: i32,
    /// The last line (1-based) of the shown output, `line` itself when there is none.
    last_line: usize,
}

/// Splits a command line into words, honouring double and single quotes.
fn split_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut word = String::new();
    let mut quote = None;
    let mut in_word = false;
    for c in line.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '"' | '\'') => {
                quote = Some(c);
                in_word = true;
            }
            (None, c) if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (None, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        words.push(word);
    }
    words
}

fn shown_commands(file: &Path) -> Vec<Shown> {
    let text = std::fs::read_to_string(file).unwrap();
    let mut shown: Vec<Shown> = Vec::new();
    let mut in_console = false;
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim_end();
        if !in_console {
            in_console = trimmed == "```console";
            continue;
        }
        if trimmed == "```" {
            in_console = false;
        } else if let Some(command) = trimmed.strip_prefix("$ ") {
            let words = split_words(command);
            assert_eq!(
                words.first().map(String::as_str),
                Some("whitted"),
                "{}:{}: only whitted commands can be checked",
                file.display(),
                index + 1
            );
            shown.push(Shown {
                file: file.to_path_buf(),
                line: index + 1,
                args: words[1..].to_vec(),
                expected: Vec::new(),
                exit_code: 0,
                last_line: index + 1,
            });
        } else if let Some(current) = shown.last_mut() {
            current.last_line = index + 1;
            match trimmed.strip_prefix("? ").and_then(|c| c.parse().ok()) {
                Some(code) => current.exit_code = code,
                None => current.expected.push(trimmed.to_string()),
            }
        } else {
            panic!(
                "{}:{}: output before any `$ whitted` command",
                file.display(),
                index + 1
            );
        }
    }
    shown
}

/// A command written in a sentence or a caption: `` `whitted stages scenes/x.json -o
/// images/x.png` ``. Only a span that names a file under `scenes/` is a command to run; one
/// with a word in capitals (`SCENE`, `X,Y`, `DIR`) or without a scene is the form of a
/// command, or its name.
#[derive(Debug)]
struct Inline {
    file: PathBuf,
    line: usize,
    args: Vec<String>,
}

/// The commands written in the sentences and captions of `file` (outside fenced blocks); a
/// span may run over two lines.
fn inline_commands(file: &Path) -> Vec<Inline> {
    let text = std::fs::read_to_string(file).unwrap();
    // The prose, with each fenced block blanked out (its lines kept, for the numbering).
    let mut prose = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            prose += line;
        }
        prose.push('\n');
    }
    let mut found = Vec::new();
    let mut at = 0;
    for (i, piece) in prose.split('`').enumerate() {
        let line = prose[..at].matches('\n').count() + 1;
        at += piece.len() + 1;
        let Some(rest) = piece.strip_prefix("whitted ").filter(|_| i % 2 == 1) else {
            continue;
        };
        let words = split_words(rest);
        let placeholder = words.iter().any(|w| {
            w.chars().any(|c| c.is_ascii_uppercase())
                && w.chars()
                    .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == ',')
        });
        if placeholder || !words.iter().any(|w| w.starts_with("scenes/")) {
            continue;
        }
        found.push(Inline {
            file: file.to_path_buf(),
            line,
            args: words,
        });
    }
    found
}

/// Runs every command written in a sentence or caption of the lessons and their answers:
/// each must succeed, and a figure it writes to `images/` is compared with the committed
/// one like those of the shown commands. `whitted serve` never ends, and is run by the
/// serve tests instead; no lesson may write it as a command to run here.
fn run_inline_commands(folder: &Path) -> (usize, Vec<String>) {
    let mut failures = Vec::new();
    let mut count = 0;
    for file in lesson_files() {
        for inline in inline_commands(&file) {
            let place = format!(
                "{}:{}",
                inline
                    .file
                    .strip_prefix(root())
                    .unwrap_or(&inline.file)
                    .display(),
                inline.line
            );
            if inline.args.first().map(String::as_str) == Some("serve") {
                failures.push(format!("{place}: `whitted serve` cannot be run here"));
                continue;
            }
            count += 1;
            let (lines, code) = run_whitted_once(&inline.args, folder);
            if code != 0 {
                failures.push(format!(
                    "{place}: `whitted {}` exits {code}:\n{}",
                    inline.args.join(" "),
                    lines.join("\n")
                ));
            }
        }
    }
    (count, failures)
}

/// True when `actual` matches `pattern`, where `[..]` stands for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let parts: Vec<&str> = pattern.split("[..]").collect();
    if parts.len() == 1 {
        return pattern == actual;
    }
    let Some(mut rest) = actual.strip_prefix(parts[0]) else {
        return false;
    };
    for (i, part) in parts.iter().enumerate().skip(1) {
        if i == parts.len() - 1 {
            return rest.ends_with(part);
        }
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    true
}

/// True when the actual lines match the expected ones (with `...` lines skipping any).
fn lines_match(expected: &[String], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if first == "..." => {
            (0..=actual.len()).any(|skip| lines_match(rest, &actual[skip..]))
        }
        Some((first, rest)) => {
            actual.first().is_some_and(|a| line_matches(first, a))
                && lines_match(rest, &actual[1..])
        }
    }
}

fn scratch_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whitted-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let link = dir.join("scenes");
    if !link.exists() {
        #[cfg(unix)]
        std::os::unix::fs::symlink(root().join("scenes"), &link).unwrap();
    }
    dir
}

/// What a command printed (stdout, then stderr, line by line) and its exit code.
type Printed = (Vec<String>, i32);

/// Runs `whitted ARGS` in `folder`.
fn run_whitted(args: &[String], folder: &Path) -> Printed {
    let output = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(folder)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let lines = stdout
        .lines()
        .chain(stderr.lines())
        .map(|l| l.trim_end().to_string())
        .collect();
    (lines, output.status.code().unwrap_or(-1))
}

/// [`run_whitted`], run once per argument list for the whole test binary: a lesson's
/// command and an answer's check of the same command share one run (the tests run in
/// parallel, so the second waits for the first). Every folder it runs in sees the same
/// `scenes/`, so the output does not depend on which folder ran it.
fn run_whitted_once(args: &[String], folder: &Path) -> Printed {
    type Runs = Mutex<HashMap<Vec<String>, Arc<OnceLock<Printed>>>>;
    static RUNS: OnceLock<Runs> = OnceLock::new();
    let slot = RUNS
        .get_or_init(Runs::default)
        .lock()
        .unwrap()
        .entry(args.to_vec())
        .or_default()
        .clone();
    slot.get_or_init(|| run_whitted(args, folder)).clone()
}

/// The output lines a command prints today (stdout, then stderr) and its exit code.
fn shown_output(shown: &Shown, folder: &Path) -> Printed {
    run_whitted_once(&shown.args, folder)
}

/// Replaces the shown output of `shown` in its file by what the command prints today.
/// Refuses (returns false) when the shown output has wildcards, which only a person can keep.
fn bless(shown: &Shown, folder: &Path) -> bool {
    if shown
        .expected
        .iter()
        .any(|l| l == "..." || l.contains("[..]"))
    {
        return false;
    }
    let (mut lines, code) = shown_output(shown, folder);
    if code != 0 {
        lines.push(format!("? {code}"));
    }
    let text = std::fs::read_to_string(&shown.file).unwrap();
    let mut file_lines: Vec<String> = text.lines().map(String::from).collect();
    file_lines.splice(shown.line..shown.last_line, lines);
    std::fs::write(&shown.file, file_lines.join("\n") + "\n").unwrap();
    true
}

fn run(shown: &Shown, folder: &Path) -> Result<(), String> {
    let (lines, code) = shown_output(shown, folder);
    let actual: Vec<&str> = lines.iter().map(String::as_str).collect();
    if code != shown.exit_code || !lines_match(&shown.expected, &actual) {
        return Err(format!(
            "{}:{}: `whitted {}` (exit {code}, lesson expects {}) printed:\n{}\n--- the lesson shows:\n{}",
            shown.file.strip_prefix(root()).unwrap_or(&shown.file).display(),
            shown.line,
            shown.args.join(" "),
            shown.exit_code,
            actual.join("\n"),
            shown.expected.join("\n")
        ));
    }
    Ok(())
}

/// The figures the lessons' commands wrote into `images/` of the scratch folder, each
/// compared with the committed `lessons/images/` file of its name: a figure made by a shown
/// command is what that command makes today, byte for byte.
fn stale_figures(folder: &Path) -> Vec<String> {
    let mut stale = Vec::new();
    for entry in std::fs::read_dir(folder.join("images")).unwrap() {
        let made = entry.unwrap().path();
        let name = made.file_name().unwrap().to_string_lossy().into_owned();
        let committed = root().join("lessons/images").join(&name);
        if std::fs::read(&committed).ok() != Some(std::fs::read(&made).unwrap()) {
            stale.push(format!(
                "lessons/images/{name} is not what the lesson's command makes today: run it \
                 from lessons/ (where images/ is) and commit the new figure"
            ));
        }
    }
    stale
}

#[test]
fn every_command_in_the_lessons_prints_what_the_lesson_shows() {
    let folder = scratch_folder("lessons");
    // Commands that draw a figure write it to images/, as from the lessons' folder.
    std::fs::create_dir_all(folder.join("images")).unwrap();
    let mut failures = Vec::new();
    let mut count = 0;
    let blessing = std::env::var_os("LESSONS_BLESS").is_some();
    for file in lesson_files() {
        // Bottom-up, so that rewriting one output leaves the line numbers above it valid.
        for shown in shown_commands(&file).iter().rev() {
            count += 1;
            if let Err(failure) = run(shown, &folder) {
                if !(blessing && bless(shown, &folder)) {
                    failures.push(failure);
                }
            }
        }
    }
    let (inline, inline_failures) = run_inline_commands(&folder);
    failures.extend(inline_failures);
    failures.extend(stale_figures(&folder));
    let _ = std::fs::remove_dir_all(&folder);
    assert!(
        count > 0 || lesson_files().is_empty(),
        "lessons/ has lesson files but not one checked command: a ```console block with `$ whitted ...` lines is what makes a lesson checkable"
    );
    assert!(
        failures.is_empty(),
        "{} of {count} lesson commands (and {inline} written in sentences) differ:\n\n{}",
        failures.len(),
        failures.join("\n\n")
    );
}

#[test]
fn commands_in_sentences_are_found_and_forms_are_not() {
    let file = std::env::temp_dir().join(format!("whitted-inline-{}.md", std::process::id()));
    std::fs::write(
        &file,
        "Run `whitted stages scenes/a.json -o images/a.png`, or `whitted explain SCENE --pixel X,Y`;\n\
         `whitted trace` and `whitted trace --pixel X,60` are names.\n\
         ```console\n$ whitted trace scenes/b.json --pixel 1,2\n```\n\
         Then `whitted trace scenes/c.json\n  --effects none` over two lines.\n",
    )
    .unwrap();
    let found = inline_commands(&file);
    let _ = std::fs::remove_file(&file);
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!(
        found[0].args,
        ["stages", "scenes/a.json", "-o", "images/a.png"]
    );
    assert_eq!(found[0].line, 1);
    assert_eq!(
        found[1].args,
        ["trace", "scenes/c.json", "--effects", "none"]
    );
    assert_eq!(found[1].line, 6);
}

#[test]
fn the_matcher_can_fail() {
    let expected: Vec<String> = ["a [..] c", "...", "z"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert!(lines_match(&expected, &["a b c", "x", "y", "z"]));
    assert!(lines_match(&expected, &["a  c", "z"]));
    assert!(!lines_match(&expected, &["a b d", "z"]));
    assert!(!lines_match(&expected, &["a b c", "x"]));
    assert!(!line_matches("t = 4.0000", "t = 4.0001"));
    assert_eq!(
        split_words("trace 'a b' --pixel 1,2"),
        ["trace", "a b", "--pixel", "1,2"]
    );
}
