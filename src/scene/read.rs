//! Reading a scene: the file's bytes to text (UTF-8 or an error at the first bad byte),
//! the text to the serde types of `file`, and those to a checked [`Scene`] by `build`.
//! Whatever goes wrong is located in the file: a parser error becomes a syntax or schema
//! error at its line and column, with serde's wording put in the file's terms (and the
//! closest known name for a misspelt one); each problem and warning from the checks gets
//! the line, column and snippet of the value its JSON path names.

use std::path::Path;

use super::build::build;
use super::check::LoadOptions;
use super::file::SceneFile;
use super::spans::{self, Spans};
use super::Scene;
use crate::ground::error::{Error, Problem, Result};

/// Reads and checks the scene file at `path`: JSON, or NFF when its name ends in `.nff`
/// ([`super::nff`]).
///
/// # Errors
/// [`Error::Read`] if the file cannot be read, [`Error::Syntax`] for malformed JSON,
/// [`Error::Schema`] for JSON that is not a scene (with the JSON path), and
/// [`Error::Invalid`] listing every semantic problem found.
pub fn load(path: &Path) -> Result<Scene> {
    load_with(path, &LoadOptions::default())
}

/// [`load`] with other limits or an image size that replaces the file's.
///
/// # Errors
/// As [`load`].
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Scene> {
    let text = read_text(path, options.max_scene_bytes)?;
    if super::nff::is_nff(path) {
        return super::nff::parse_with(&text, path, options);
    }
    parse_with(&text, path, options)
}

/// The text of the scene file at `path` (JSON or NFF), if it has at most `limit` bytes
/// (a file's size is checked before it is read) and is UTF-8; a leading byte-order mark
/// is left out.
///
/// # Errors
/// [`Error::Read`] for a folder, an unreadable or too large file; [`Error::Syntax`] at the
/// first byte that is not UTF-8.
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    read_text_limited(path, limit, "a scene file", "--max-scene-bytes")
}

/// [`read_text`] for any text input: `what` names it (`"a scene file"`, `"a case file"`) and
/// `flag` is the option that raises `limit`, both for the error.
///
/// # Errors
/// As [`read_text`].
pub fn read_text_limited(path: &Path, limit: u64, what: &str, flag: &str) -> Result<String> {
    let read_error = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    if path.is_dir() {
        return Err(read_error(std::io::Error::other(format!(
            "it is a folder, not {what}"
        ))));
    }
    let mut bytes = read_limited(path, limit, what, flag).map_err(read_error)?;
    // A byte-order mark (some editors save UTF-8 with one) is no part of the scene.
    if bytes.starts_with("\u{feff}".as_bytes()) {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let lossy = String::from_utf8_lossy(e.as_bytes());
        let (line, column) = spans::line_column(&lossy, offset);
        Error::Syntax {
            path: path.to_path_buf(),
            line,
            column,
            message: "the file is not UTF-8 text; save it as UTF-8".into(),
            snippet: crate::ground::error::snippet(&lossy, line, column, 1),
        }
    })
}

/// The bytes of the file at `path`, if there are at most `limit` of them: a regular file's
/// size is checked before it is read, and no more than `limit + 1` bytes are read from
/// anything else (a pipe, a device), so a huge or endless input costs no memory. `what`
/// names the input (`"a scene"`) and `flag` is the option that raises its limit, both for
/// the error.
///
/// # Errors
/// The operating system's, or one that gives the size, the limit and the flag.
pub fn read_limited(path: &Path, limit: u64, what: &str, flag: &str) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let too_large = |size: String| {
        std::io::Error::other(format!(
            "{size}, more than the limit of {limit} bytes for {what}; pass {flag} to read a \
             larger one"
        ))
    };
    let file = std::fs::File::open(path)?;
    let metadata = file.metadata()?;
    if metadata.is_file() && metadata.len() > limit {
        return Err(too_large(format!("the file is {} bytes", metadata.len())));
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(format!("it gives more than {limit} bytes")));
    }
    Ok(bytes)
}

/// Parses and checks scene JSON; `path` names the file in errors and anchors relative
/// texture paths.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, path: &Path) -> Result<Scene> {
    parse_with(text, path, &LoadOptions::default())
}

/// [`parse`] with other limits or an image size that replaces the file's.
///
/// # Errors
/// As [`load`].
pub fn parse_with(text: &str, path: &Path, options: &LoadOptions) -> Result<Scene> {
    // A byte-order mark (some editors save UTF-8 with one) is not part of the JSON; lines
    // and columns are then counted as an editor shows them, after it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let file: SceneFile = match serde_path_to_error::deserialize(&mut deserializer) {
        Ok(file) => file,
        Err(err) => {
            let json_path = err.path().to_string();
            return Err(describe(&err.into_inner(), json_path, text, path));
        }
    };
    if let Err(err) = deserializer.end() {
        return Err(describe(&err, ".".into(), text, path));
    }
    let spans = Spans::scan(text);
    build(file, path, options)
        .map_err(|problems| Error::Invalid {
            path: path.to_path_buf(),
            problems: locate(problems, text, &spans),
        })
        .map(|mut scene| {
            scene.warnings = locate(std::mem::take(&mut scene.warnings), text, &spans);
            scene
        })
}

/// Gives each problem the line, column and snippet of the value its JSON path names, and
/// sorts them in file order.
fn locate(mut problems: Vec<Problem>, text: &str, spans: &Spans) -> Vec<Problem> {
    for problem in &mut problems {
        if let Some(span) = spans.find(&problem.json_path) {
            let (line, column) = spans::line_column(text, span.value.start);
            problem.line = line;
            problem.column = column;
            problem.snippet =
                crate::ground::error::snippet(text, line, column, char_len(text, &span.value));
        }
    }
    problems.sort_by_key(|p| (p.line == 0, p.line, p.column));
    problems
}

/// Length in characters of a byte range of `text` (0 if it is not a valid range).
fn char_len(text: &str, range: &std::ops::Range<usize>) -> usize {
    text.get(range.clone()).map_or(0, |s| s.chars().count())
}

/// Turns a parser error into a located [`Error::Syntax`] or [`Error::Schema`].
fn describe(err: &serde_json::Error, json_path: String, text: &str, path: &Path) -> Error {
    let raw = strip_position(&err.to_string());
    let parser_offset = spans::offset_of(text, err.line(), err.column());
    // A value of the wrong kind where an enum is expected is reported as a syntax error,
    // though the JSON is well formed.
    let well_formed = || serde_json::from_str::<serde::de::IgnoredAny>(text).is_ok();
    let syntax = (err.is_syntax() || err.is_eof()) && (json_path == "." || !well_formed());
    let first = text.trim_start();
    if !first.starts_with('{') && !first.is_empty() && well_formed() {
        let message = "a scene is a JSON object {...} (see scenes/README.md)".into();
        return syntax_at(path, text, text.len() - first.len(), message);
    }
    if raw.starts_with("missing field") && json_path == "." {
        return missing_scene_field(&raw, text, path);
    }
    if json_path == "." || (syntax && raw != "number out of range") {
        let offset = syntax_offset(err, &raw, text, parser_offset);
        let message = syntax_message(err, raw, text, offset);
        return syntax_at(path, text, offset, message);
    }
    let (offset, length, message) = schema_place(raw, &json_path, text, parser_offset);
    let (line, column) = spans::line_column(text, offset);
    Error::Schema {
        path: path.to_path_buf(),
        line,
        column,
        json_path,
        message,
        snippet: crate::ground::error::snippet(text, line, column, length),
    }
}

/// An [`Error::Syntax`] at byte `offset` of `text`, its snippet one character wide.
fn syntax_at(path: &Path, text: &str, offset: usize, message: String) -> Error {
    let (line, column) = spans::line_column(text, offset);
    Error::Syntax {
        path: path.to_path_buf(),
        line,
        column,
        message,
        snippet: crate::ground::error::snippet(text, line, column, 1),
    }
}

/// A field the whole scene lacks (`raw` is serde's "missing field `camera`").
fn missing_scene_field(raw: &str, text: &str, path: &Path) -> Error {
    // At the top-level object's opening brace, not at the end of the file where the
    // parser noticed.
    let offset = text.len() - text.trim_start().len();
    let field = raw.split('`').nth(1).unwrap_or("?");
    let message = format!(
        "{raw}: the scene has no \"{field}\"; add it to this object (see scenes/README.md)"
    );
    syntax_at(path, text, offset, message)
}

/// Where a syntax error is in the text: where the parser stopped, except at the end of
/// the file and after a trailing comma.
fn syntax_offset(err: &serde_json::Error, raw: &str, text: &str, parser_offset: usize) -> usize {
    // At the end of the file, point just past its last character.
    if err.is_eof() {
        text.trim_end().len()
    } else if raw == "trailing comma" {
        // The parser stops at the `}` or `]` after the comma; the comma is the mistake.
        text.get(..parser_offset)
            .and_then(|before| before.rfind(','))
            .unwrap_or(parser_offset)
    } else {
        parser_offset
    }
}

/// What a syntax error at byte `offset` says: serde's words `raw`, or what is most likely
/// wrong there (two commas in a row, an empty file, a file that ends too soon, a missing
/// comma).
fn syntax_message(err: &serde_json::Error, raw: String, text: &str, offset: usize) -> String {
    let doubled = text.get(offset..).is_some_and(|rest| rest.starts_with(','))
        && text[..offset].trim_end().ends_with(',');
    if doubled {
        "two commas in a row: remove one (or put the missing value between them)".to_string()
    } else if text.trim().is_empty() {
        "the file is empty; a scene is a JSON object (see scenes/README.md)".to_string()
    } else if err.is_eof() {
        format!("{raw}: the file ends before the JSON is complete (a missing `}}` or `]`?)")
    } else if raw.starts_with("expected `,`") {
        format!("{raw}: is a `,` missing before this?")
    } else {
        raw
    }
}

/// Where a schema error is, in bytes, how many characters it covers, and what it says:
/// at the value of `json_path` (or its closest ancestor), at the key of an unknown name.
fn schema_place(
    raw: String,
    json_path: &str,
    text: &str,
    parser_offset: usize,
) -> (usize, usize, String) {
    let spans = Spans::scan(text);
    let span = spans.find(json_path);
    if raw == "number out of range" {
        let value = spans.get(json_path).map(|s| s.value.clone());
        let number = value
            .as_ref()
            .and_then(|v| text.get(v.clone()))
            .unwrap_or("the number");
        (
            value.as_ref().map_or(parser_offset, |v| v.start),
            value.as_ref().map_or(1, |v| char_len(text, v)),
            format!("{number} is out of range: every number must be finite (at most about 1.8e308 in size)"),
        )
    } else if raw.starts_with("unknown field") || raw.starts_with("unknown variant") {
        let at = unknown_name(&raw, json_path, &spans);
        (
            at.as_ref().map_or(parser_offset, |r| r.start),
            at.as_ref().map_or(1, |r| char_len(text, r)),
            suggest(&raw),
        )
    } else if raw.starts_with("duplicate field") {
        (
            parser_offset,
            1,
            format!("{raw}: each field may appear only once"),
        )
    } else if raw.starts_with("missing field") {
        (span.map_or(parser_offset, |s| s.value.start), 1, raw)
    } else {
        let message = if json_path.ends_with(".texture") && raw == "expected value" {
            "expected {\"checker\": {...}} or {\"image\": {...}}".to_string()
        } else {
            plain_types(&raw)
        };
        (
            span.map_or(parser_offset, |s| s.value.start),
            span.map_or(1, |s| char_len(text, &s.value)),
            message,
        )
    }
}

/// Where the unknown name of an "unknown field" or "unknown variant" error is: a field's
/// key, an enum's key inside the value, or else the value (a string) at `json_path`.
fn unknown_name(raw: &str, json_path: &str, spans: &Spans) -> Option<std::ops::Range<usize>> {
    let word = raw.split('`').nth(1).unwrap_or_default();
    spans
        .get(&format!("{json_path}.{word}"))
        .filter(|_| raw.starts_with("unknown variant"))
        .or_else(|| spans.get(json_path))
        .and_then(|s| s.key.clone())
        .or_else(|| spans.find(json_path).map(|s| s.value.clone()))
}

/// "unknown field `radus`, expected `center` or `radius`" becomes "unknown field `radus`,
/// did you mean `radius`?" when one of the expected names is close.
fn suggest(message: &str) -> String {
    let quoted: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    match quoted.split_first() {
        Some((word, known)) => {
            let what = message.split(" `").next().unwrap_or("unknown name");
            match crate::ground::error::closest(word, known.iter().copied()) {
                Some(best) => format!("{what} `{word}`, did you mean `{best}`?"),
                None => message.to_string(),
            }
        }
        None => message.to_string(),
    }
}

/// serde's Rust type names, in words.
fn plain_types(message: &str) -> String {
    let message = message
        .replace("expected f64", "expected a number")
        .replace("expected u32", "expected a whole number ≥ 0")
        .replace("expected u64", "expected a whole number ≥ 0")
        .replace("expected a sequence", "expected a list [...]")
        .replace("expected a map", "expected an object {...}");
    if let Some(i) = message.find("expected enum TextureFile") {
        return format!(
            "{}expected {{\"checker\": {{...}}}} or {{\"image\": {{...}}}}",
            &message[..i]
        );
    }
    match message.find("expected struct ") {
        Some(i) => format!("{}expected an object {{...}}", &message[..i]),
        None => message,
    }
}

/// serde_json appends " at line L column C"; the error reports those itself.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::file::MINIMAL;
    use super::*;
    use crate::scene::effects::Effects;

    // The scene is built as it is read ([`super::super::build`]): what the checks find.
    #[test]
    fn a_minimal_scene_loads_with_defaults() {
        let scene = parse(MINIMAL, Path::new("mem.json")).unwrap();
        assert_eq!(scene.max_depth, 5);
        assert_eq!(scene.min_weight, 0.001);
        assert_eq!(scene.objects[0].name, "sphere 0");
        assert_eq!(scene.materials[0].specular, 0.0);
        // No light, no ks, no kt, no texture: nothing but local shading runs.
        assert_eq!(scene.effects.active, Effects::NONE);
    }

    #[test]
    fn semantic_problems_are_all_reported() {
        let text = MINIMAL
            .replace("\"radius\": 1", "\"radius\": -1")
            .replace("\"fov_deg\": 40", "\"fov_deg\": 180");
        match parse(&text, Path::new("s.json")) {
            Err(Error::Invalid { problems, .. }) => {
                let paths: Vec<&str> = problems.iter().map(|p| p.json_path.as_str()).collect();
                assert_eq!(paths, ["camera.fov_deg", "objects[0].sphere.radius"]);
            }
            other => panic!("expected invalid, got {other:?}"),
        }
    }

    #[test]
    fn a_size_given_by_the_caller_replaces_the_files() {
        let text = MINIMAL.replace("\"width\": 4", "\"width\": 0");
        assert!(parse(&text, Path::new("s.json")).is_err());
        let options = LoadOptions {
            width: Some(10),
            ..LoadOptions::default()
        };
        let scene = parse_with(&text, Path::new("s.json"), &options).unwrap();
        assert_eq!((scene.camera.width, scene.camera.height), (10, 3));
        let small = LoadOptions {
            max_pixels: 11,
            ..LoadOptions::default()
        };
        match parse_with(MINIMAL, Path::new("s.json"), &small) {
            Err(Error::Invalid { problems, .. }) => {
                assert_eq!(problems[0].json_path, "camera.width");
                assert!(problems[0].message.contains("--max-pixels 12"));
            }
            other => panic!("expected invalid, got {other:?}"),
        }
    }

    #[test]
    fn suspicious_values_are_warnings_not_errors() {
        let text = MINIMAL.replace("\"kd\": 0.8", "\"kd\": 0.8, \"ks\": 0.5");
        let scene = parse(&text, Path::new("s.json")).unwrap();
        let paths: Vec<&str> = scene
            .warnings
            .iter()
            .map(|w| w.json_path.as_str())
            .collect();
        // The minimal scene has no light and no ambient light: a black picture, said too.
        assert_eq!(paths, ["materials.red", "objects"]);
        assert_eq!(scene.warnings[0].line, 3);
        assert!(scene.warnings[1]
            .message
            .contains("no lights and no ambient light"));
    }

    #[test]
    fn a_file_is_read_only_within_its_limit() {
        let path = std::env::temp_dir().join(format!("whitted-read-{}.json", std::process::id()));
        std::fs::write(&path, "0123456789").unwrap();
        assert_eq!(
            read_limited(&path, 10, "a scene file", "--max-scene-bytes").unwrap(),
            b"0123456789"
        );
        let error = read_limited(&path, 9, "a scene file", "--max-scene-bytes")
            .unwrap_err()
            .to_string();
        assert!(
            error.starts_with("the file is 10 bytes, more than the limit of 9 bytes"),
            "{error}"
        );
        std::fs::remove_file(&path).unwrap();
        // Something that is not a file is read no further than the limit.
        #[cfg(unix)]
        {
            let error = read_limited(
                Path::new("/dev/zero"),
                100,
                "a scene file",
                "--max-scene-bytes",
            )
            .unwrap_err();
            assert!(error
                .to_string()
                .starts_with("it gives more than 100 bytes"));
        }
    }

    #[test]
    fn unknown_fields_are_rejected_with_their_path() {
        let text = MINIMAL.replace("\"radius\": 1", "\"radus\": 1");
        match parse(&text, Path::new("s.json")) {
            Err(Error::Schema {
                json_path,
                message,
                line,
                ..
            }) => {
                assert_eq!(json_path, "objects[0].sphere.radus");
                assert!(message.contains("radus"), "{message}");
                assert_eq!(line, 4);
            }
            other => panic!("expected a schema error, got {other:?}"),
        }
    }

    #[test]
    fn syntax_errors_have_line_and_column() {
        match parse("{\n  \"camera\": ,\n}", Path::new("s.json")) {
            Err(Error::Syntax { line, column, .. }) => assert_eq!((line, column), (2, 13)),
            other => panic!("expected a syntax error, got {other:?}"),
        }
    }

    #[test]
    fn suggestions_name_the_closest_expected_name() {
        assert_eq!(
            suggest("unknown field `radus`, expected `center` or `radius`"),
            "unknown field `radus`, did you mean `radius`?"
        );
        assert_eq!(
            suggest("unknown variant `image2`, expected `checker` or `image`"),
            "unknown variant `image2`, did you mean `image`?"
        );
        let far = "unknown field `zzz`, expected `center` or `radius`";
        assert_eq!(suggest(far), far);
    }

    #[test]
    fn problems_are_located_at_their_values() {
        let text = MINIMAL.replace("\"radius\": 1", "\"radius\": -1");
        match parse(&text, Path::new("s.json")) {
            Err(Error::Invalid { problems, .. }) => {
                let p = &problems[0];
                assert_eq!((p.line, p.column), (4, 64));
                let line = text.lines().nth(3).unwrap();
                assert_eq!(&line[63..65], "-1");
                assert!(p.snippet.ends_with("^^"), "{}", p.snippet);
            }
            other => panic!("expected invalid, got {other:?}"),
        }
    }

    #[test]
    fn a_file_that_is_not_an_object_says_what_a_scene_is() {
        for text in ["[1, 2]", "\n  3", "\"scene\""] {
            match parse(text, Path::new("s.json")) {
                Err(Error::Syntax { message, line, .. }) => {
                    assert!(message.starts_with("a scene is a JSON object"), "{message}");
                    assert_eq!(line, if text.starts_with('\n') { 2 } else { 1 });
                }
                other => panic!("expected a syntax error, got {other:?}"),
            }
        }
    }
}
