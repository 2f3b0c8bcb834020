//! Where each part of an NFF scene came from: the token positions of every record, and the
//! map from the JSON paths that the checks name back to those tokens and to NFF's words for
//! them (`` `s` radius ``, `` `p` vertex 3 ``).

use super::lexer::Pos;
use crate::ground::error::Problem;

/// One record's tokens: the keyword and the numbers after it.
#[derive(Clone, Debug, Default)]
pub(super) struct Record {
    pub(super) keyword: Pos,
    pub(super) numbers: Vec<Pos>,
}

/// What the reader remembers of where things are, to locate the checks' problems.
#[derive(Debug, Default)]
pub(super) struct Spots {
    pub(super) view: Option<Record>,
    pub(super) background: Option<Record>,
    pub(super) lights: Vec<Record>,
    pub(super) materials: Vec<Record>,
    pub(super) records: Vec<Record>,
    /// For each object of the scene file: its record and, for a triangle of a `pp` patch,
    /// which of the patch's vertices it has.
    pub(super) objects: Vec<(usize, [usize; 3])>,
}

/// A record's number `i` (0 = the first after the keyword), or its keyword.
pub(super) fn number(record: &Record, i: usize) -> Pos {
    record.numbers.get(i).copied().unwrap_or(record.keyword)
}

/// `"objects[12].sphere.radius"` → `(12, "sphere.radius")`.
fn indexed<'p>(path: &'p str, list: &str) -> Option<(usize, &'p str)> {
    let rest = path.strip_prefix(list)?.strip_prefix('[')?;
    let close = rest.find(']')?;
    let index = rest[..close].parse().ok()?;
    Some((index, rest[close + 1..].trim_start_matches('.')))
}

/// The index in brackets at the end of a field such as `vertices[3]`.
fn field_index(field: &str) -> Option<usize> {
    field.split_once('[')?.1.strip_suffix(']')?.parse().ok()
}

impl Spots {
    /// Where the value at `json_path` came from, and how to name it in NFF's terms.
    fn find(&self, json_path: &str) -> Option<(Pos, String)> {
        if let Some(field) = json_path.strip_prefix("camera") {
            let v = self.view.as_ref()?;
            let (i, what) = match field.trim_start_matches('.') {
                "eye" => (0, "`v` from"),
                "look_at" => (3, "`v` at"),
                "up" => (6, "`v` up"),
                "fov_deg" => (9, "`v` angle"),
                "width" => (11, "`v` resolution"),
                "height" => (12, "`v` resolution"),
                _ => return Some((v.keyword, "`v`".into())),
            };
            return Some((number(v, i), what.into()));
        }
        if json_path.starts_with("background") {
            let b = self.background.as_ref().or(self.view.as_ref())?;
            return Some((number(b, 0), "`b`".into()));
        }
        if let Some((i, field)) = indexed(json_path, "lights") {
            let l = self.lights.get(i)?;
            return Some(match field {
                "color" => (number(l, 3), "`l` colour".into()),
                _ => (number(l, 0), "`l` position".into()),
            });
        }
        if let Some(rest) = json_path.strip_prefix("materials.") {
            let (name, field) = rest.split_once('.').unwrap_or((rest, ""));
            let k: usize = name.strip_prefix('f')?.parse().ok()?;
            let f = self.materials.get(k.checked_sub(1)?)?;
            let (i, what) = match field {
                "color" => (0, "`f` colour"),
                "kd" => (3, "`f` Kd"),
                "ks" | "specular" => (4, "`f` Ks"),
                "shininess" => (5, "`f` Shine"),
                "kt" => (6, "`f` T"),
                "ior" => (7, "`f` ior"),
                _ => return Some((f.keyword, "`f`".into())),
            };
            return Some((number(f, i), what.into()));
        }
        let (i, field) = indexed(json_path, "objects")?;
        let &(record, corners) = self.objects.get(i)?;
        let r = self.records.get(record)?;
        let (shape, field) = field.split_once('.').unwrap_or((field, ""));
        let keyword = match shape {
            "sphere" => "s",
            "polygon" => "p",
            "triangle" => "pp",
            "cylinder" | "cone" => "c",
            _ => return Some((r.keyword, "the object".into())),
        };
        let vertex = field_index(field);
        let found = match (shape, field.split('[').next().unwrap_or("")) {
            ("sphere", "center") => Some((0, "centre".to_string())),
            ("sphere", "radius") => Some((3, "radius".to_string())),
            ("polygon", "vertices") => vertex.map(|k| (1 + 3 * k, format!("vertex {k}"))),
            ("triangle", "vertices") => vertex.map(|k| {
                let v = corners[k.min(2)];
                (1 + 6 * v, format!("vertex {v}"))
            }),
            ("triangle", "normals") => vertex.map(|k| {
                let v = corners[k.min(2)];
                (4 + 6 * v, format!("normal {v}"))
            }),
            (_, "base") => Some((0, "base".to_string())),
            (_, "radius" | "base_radius") => Some((3, "base radius".to_string())),
            (_, "top") => Some((4, "apex".to_string())),
            (_, "top_radius") => Some((7, "apex radius".to_string())),
            _ => None,
        };
        Some(match found {
            Some((n, what)) => (number(r, n), format!("`{keyword}` {what}")),
            None => (r.keyword, format!("`{keyword}`")),
        })
    }

    /// Gives each problem the position and the NFF name of what it is about.
    pub(super) fn locate(&self, mut problems: Vec<Problem>, text: &str) -> Vec<Problem> {
        for problem in &mut problems {
            if let Some((pos, label)) = self.find(&problem.json_path) {
                problem.line = pos.line;
                problem.column = pos.column;
                problem.snippet =
                    crate::ground::error::snippet(text, pos.line, pos.column, pos.length);
                problem.json_path = label;
            }
        }
        problems.sort_by_key(|p| (p.line == 0, p.line, p.column));
        problems
    }
}
