//! Where each value of a scene file is: a map from JSON paths (`objects[3].sphere.radius`,
//! the same spelling the error messages use) to byte ranges of the text, so that a problem
//! found after parsing can point at the line and column of the value it is about.

use std::collections::HashMap;
use std::ops::Range;

/// Where a value is in the text, and where its key is when it is an object member.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// Byte range of the key, quotes included (members of objects only).
    pub key: Option<Range<usize>>,
    /// Byte range of the value.
    pub value: Range<usize>,
}

/// The positions of every value of a JSON text, by JSON path.
#[derive(Clone, Debug, Default)]
pub struct Spans {
    by_path: HashMap<String, Span>,
}

/// Deeper nesting than this is not indexed (the JSON parser refuses it anyway).
const MAX_NESTING: usize = 128;

impl Spans {
    /// Indexes `text`. Malformed JSON is indexed up to the first mistake.
    #[must_use]
    pub fn scan(text: &str) -> Self {
        let mut scanner = Scanner {
            bytes: text.as_bytes(),
            text,
            at: 0,
            spans: HashMap::new(),
        };
        scanner.skip_space();
        let _ = scanner.value(String::new(), None, 0);
        Self {
            by_path: scanner.spans,
        }
    }

    /// The span of the value at `json_path`, or of its closest ancestor present in the text
    /// (a field left to its default is reported at the object that lacks it).
    #[must_use]
    pub fn find(&self, json_path: &str) -> Option<&Span> {
        let mut path = json_path;
        loop {
            if let Some(span) = self.by_path.get(path) {
                return Some(span);
            }
            let cut = path.rfind(['.', '['])?;
            path = &path[..cut];
        }
    }

    /// The span of exactly `json_path`, without falling back to an ancestor.
    #[must_use]
    pub fn get(&self, json_path: &str) -> Option<&Span> {
        self.by_path.get(json_path)
    }
}

struct Scanner<'t> {
    bytes: &'t [u8],
    text: &'t str,
    at: usize,
    spans: HashMap<String, Span>,
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

impl Scanner<'_> {
    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }

    fn skip_space(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t' | b'\n' | b'\r')) {
            self.at += 1;
        }
    }

    /// Scans one value starting at `self.at` and records it under `path`.
    fn value(&mut self, path: String, key: Option<Range<usize>>, depth: usize) -> Option<()> {
        if depth > MAX_NESTING {
            return None;
        }
        let start = self.at;
        match self.peek()? {
            b'{' => self.object(&path, depth)?,
            b'[' => self.array(&path, depth)?,
            b'"' => self.string()?,
            _ => self.literal()?,
        }
        // A repeated key keeps its first place: that is the one the parser reads first.
        self.spans.entry(path).or_insert(Span {
            key,
            value: start..self.at,
        });
        Some(())
    }

    /// Scans an object `{"key": value, ...}` at `self.at`, recording each member under
    /// `path.key`.
    fn object(&mut self, path: &str, depth: usize) -> Option<()> {
        self.at += 1;
        self.skip_space();
        if self.peek()? == b'}' {
            self.at += 1;
            return Some(());
        }
        loop {
            self.skip_space();
            let key_start = self.at;
            self.string()?;
            let key_range = key_start..self.at;
            let name: String = serde_json::from_str(self.text.get(key_range.clone())?).ok()?;
            self.skip_space();
            if self.peek()? != b':' {
                return None;
            }
            self.at += 1;
            self.skip_space();
            self.value(join(path, &name), Some(key_range), depth + 1)?;
            self.skip_space();
            match self.peek()? {
                b',' => self.at += 1,
                b'}' => {
                    self.at += 1;
                    return Some(());
                }
                _ => return None,
            }
        }
    }

    /// Scans an array `[value, ...]` at `self.at`, recording each element under
    /// `path[index]`.
    fn array(&mut self, path: &str, depth: usize) -> Option<()> {
        self.at += 1;
        self.skip_space();
        if self.peek()? == b']' {
            self.at += 1;
            return Some(());
        }
        let mut index = 0;
        loop {
            self.skip_space();
            self.value(format!("{path}[{index}]"), None, depth + 1)?;
            index += 1;
            self.skip_space();
            match self.peek()? {
                b',' => self.at += 1,
                b']' => {
                    self.at += 1;
                    return Some(());
                }
                _ => return None,
            }
        }
    }

    /// Skips a number or a literal (`true`, `null`): everything up to the next delimiter;
    /// `None` if there is nothing before it.
    fn literal(&mut self) -> Option<()> {
        let start = self.at;
        while let Some(b) = self.peek() {
            if matches!(b, b',' | b'}' | b']' | b' ' | b'\t' | b'\n' | b'\r') {
                break;
            }
            self.at += 1;
        }
        (self.at != start).then_some(())
    }

    /// Skips a string, quotes included.
    fn string(&mut self) -> Option<()> {
        if self.peek()? != b'"' {
            return None;
        }
        self.at += 1;
        loop {
            match self.peek()? {
                b'"' => {
                    self.at += 1;
                    return Some(());
                }
                b'\\' => self.at += 2,
                _ => self.at += 1,
            }
        }
    }
}

/// The 1-based line and column (in characters) of byte `offset` of `text`.
#[must_use]
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The byte offset of 1-based `line` and byte `column` as the JSON parser reports them
/// (the column of the last byte it read; 0 at the start of a line).
#[must_use]
pub fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let line_start = if line <= 1 {
        0
    } else {
        text.match_indices('\n')
            .nth(line - 2)
            .map_or(text.len(), |(i, _)| i + 1)
    };
    (line_start + column.saturating_sub(1)).min(text.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str =
        "{\n  \"objects\": [\n    {\"sphere\": {\"radius\": -1}, \"na\\u006de\": \"é\"}\n  ]\n}";

    #[test]
    fn values_are_found_by_their_json_path() {
        let spans = Spans::scan(TEXT);
        let radius = spans.get("objects[0].sphere.radius").unwrap();
        assert_eq!(&TEXT[radius.value.clone()], "-1");
        assert_eq!(&TEXT[radius.key.clone().unwrap()], "\"radius\"");
        assert_eq!(line_column(TEXT, radius.value.start), (3, 27));
        // Escaped keys are decoded, as the parser decodes them.
        let name = spans.get("objects[0].name").unwrap();
        assert_eq!(&TEXT[name.value.clone()], "\"é\"");
        assert_eq!(
            &TEXT[spans.get("objects[0]").unwrap().value.clone()],
            "{\"sphere\": {\"radius\": -1}, \"na\\u006de\": \"é\"}"
        );
    }

    #[test]
    fn a_missing_value_falls_back_to_its_closest_ancestor() {
        let spans = Spans::scan(TEXT);
        let found = spans.find("objects[0].sphere.center").unwrap();
        assert_eq!(&TEXT[found.value.clone()], "{\"radius\": -1}");
        assert!(spans.find("camera.eye").is_none());
    }

    #[test]
    fn malformed_text_is_indexed_up_to_the_mistake() {
        let spans = Spans::scan("{\"a\": [1, 2], \"b\": [3,, 4]}");
        assert!(spans.get("a[1]").is_some());
        assert!(spans.get("b[0]").is_some());
        assert!(spans.get("b[1]").is_none());
        assert!(Spans::scan("").find("a").is_none());
        assert!(Spans::scan("\"abc\\").find("a").is_none());
    }

    #[test]
    fn parser_positions_become_offsets() {
        let text = "ab\ncdé\nf";
        assert_eq!(offset_of(text, 1, 1), 0);
        assert_eq!(offset_of(text, 2, 2), 4);
        assert_eq!(offset_of(text, 3, 0), 8);
        assert_eq!(offset_of(text, 9, 9), text.len());
        assert_eq!(line_column(text, 8), (3, 1));
        // Inside the two bytes of é: the character's own column.
        assert_eq!(line_column(text, 6), (2, 3));
    }
}
