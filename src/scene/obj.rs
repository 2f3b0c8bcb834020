//! Reading a Wavefront OBJ file's geometry: the vertex positions (`v`), texture
//! coordinates (`vt`), normals (`vn`) and faces (`f`), every number checked finite and every
//! mistake named by its line and column in the OBJ file.
//!
//! A face corner is `v`, `v/vt`, `v//vn` or `v/vt/vn`: three indices into three separate
//! lists, counted from 1 (or, negative, back from the last one defined so far). Each corner
//! keeps its own three indices, so a file that mixes faces with normals and faces without
//! them gives each face its own normals. A face of `n` corners is split into the fan of
//! `n − 2` triangles `(c0, ci, ci+1)`. Everything else the format has (groups, materials,
//! smoothing groups, lines, points, curves) is not geometry the tracer draws and is skipped.
//! Source of the format: Wavefront's "Object Files (.obj)", Appendix B1 of the Advanced
//! Visualizer manual.

use crate::ground::math::{Vec2, Vec3};

/// One corner of a face: 0-based indices into the positions, texture coordinates and
/// normals (`u32::MAX` where the corner gives none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Corner {
    pub(super) v: u32,
    pub(super) vt: u32,
    pub(super) vn: u32,
}

/// What a corner has not got.
pub(super) const NONE: u32 = u32::MAX;

/// The geometry of an OBJ file, faces already split into triangles.
#[derive(Debug, Default)]
pub(super) struct Obj {
    pub(super) positions: Vec<Vec3>,
    pub(super) uvs: Vec<Vec2>,
    pub(super) normals: Vec<Vec3>,
    /// The triangles, each with the line of the face it came from.
    pub(super) triangles: Vec<([Corner; 3], u32)>,
}

/// A mistake in an OBJ file: where, and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct ObjError {
    pub(super) line: usize,
    pub(super) column: usize,
    pub(super) message: String,
}

/// The place of `token` in `line` as a 1-based column in characters: where the slice
/// lies when it is a piece of `line`, else where its text first appears (else column 1).
fn column_of(line: &str, token: &str) -> usize {
    let offset = (token.as_ptr() as usize)
        .checked_sub(line.as_ptr() as usize)
        .filter(|&o| o + token.len() <= line.len() && line.is_char_boundary(o))
        .or_else(|| line.find(token))
        .unwrap_or(0);
    line[..offset].chars().count() + 1
}

/// Parses the text of an OBJ file; `capacity` is the number of triangles expected.
///
/// # Errors
/// The first mistake: a number that is not a finite number, a statement with too few or
/// too many numbers, a face corner that is not an index or names an element the file does
/// not have.
pub(super) fn parse(text: &str, capacity: usize) -> Result<Obj, ObjError> {
    let mut obj = Obj {
        triangles: Vec::with_capacity(capacity),
        ..Obj::default()
    };
    for (index, raw) in text.lines().enumerate() {
        let line_number = index + 1;
        let line = raw.split('#').next().unwrap_or("");
        let mut tokens = line.split_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let at = |token: &str, message: String| ObjError {
            line: line_number,
            column: column_of(raw, token),
            message,
        };
        let rest: Vec<&str> = tokens.collect();
        match keyword {
            "v" => {
                let p = numbers(keyword, &rest, (3, 7), at)?;
                obj.positions.push(Vec3::new(p[0], p[1], p[2]));
            }
            "vt" => {
                let t = numbers(keyword, &rest, (1, 3), at)?;
                obj.uvs
                    .push(Vec2::new(t[0], t.get(1).copied().unwrap_or(0.0)));
            }
            "vn" => {
                let n = numbers(keyword, &rest, (3, 3), at)?;
                obj.normals.push(Vec3::new(n[0], n[1], n[2]));
            }
            "f" => face(&mut obj, &rest, line_number, at)?,
            _ => {}
        }
    }
    check_references(&obj, text)?;
    Ok(obj)
}

/// The numbers of a `v`, `vt` or `vn` statement: from `least` to `most` of them, each a
/// finite number.
fn numbers(
    keyword: &str,
    tokens: &[&str],
    (least, most): (usize, usize),
    at: impl Fn(&str, String) -> ObjError,
) -> Result<Vec<f64>, ObjError> {
    let expected = if least == most {
        format!("{least}")
    } else {
        format!("{least} to {most}")
    };
    if tokens.len() < least || tokens.len() > most {
        let place = tokens
            .get(most)
            .or(tokens.first())
            .copied()
            .unwrap_or(keyword);
        return Err(at(
            place,
            format!(
                "`{keyword}` has {} numbers; expected {expected}",
                tokens.len()
            ),
        ));
    }
    tokens
        .iter()
        .map(|token| match token.parse::<f64>() {
            Ok(x) if x.is_finite() && is_numeral(token) => Ok(x),
            _ => Err(at(
                token,
                format!("`{keyword}`: expected a finite number, found `{token}`"),
            )),
        })
        .collect()
}

/// True for a token written as a number (digits, sign, point, exponent), not a word that
/// Rust's parser would also take (`inf`, `nan`).
fn is_numeral(text: &str) -> bool {
    text.bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'))
}

/// A face: its corners, split into the fan of triangles around the first.
fn face(
    obj: &mut Obj,
    tokens: &[&str],
    line: usize,
    at: impl Fn(&str, String) -> ObjError,
) -> Result<(), ObjError> {
    if tokens.len() < 3 {
        let place = tokens.first().copied().unwrap_or("f");
        return Err(at(
            place,
            format!("`f` has {} corners; a face needs at least 3", tokens.len()),
        ));
    }
    let counts = [obj.positions.len(), obj.uvs.len(), obj.normals.len()];
    let mut corners = Vec::with_capacity(tokens.len());
    for token in tokens {
        corners.push(corner(token, counts).map_err(|why| at(token, why))?);
    }
    let line = u32::try_from(line).unwrap_or(u32::MAX);
    for k in 1..corners.len() - 1 {
        obj.triangles
            .push(([corners[0], corners[k], corners[k + 1]], line));
    }
    Ok(())
}

/// One face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, its indices made 0-based; `counts`
/// are the positions, texture coordinates and normals defined so far (what a negative
/// index counts back from).
fn corner(token: &str, counts: [usize; 3]) -> Result<Corner, String> {
    let parts: Vec<&str> = token.split('/').collect();
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(format!(
            "`{token}` is not a face corner; expected v, v/vt, v//vn or v/vt/vn (whole numbers from 1)"
        ));
    }
    let names = ["vertex", "texture coordinate", "normal"];
    let mut out = [NONE; 3];
    for (k, part) in parts.iter().enumerate() {
        if part.is_empty() {
            continue;
        }
        let index: i64 = part.parse().map_err(|_| {
            format!(
                "`{token}`: the {} index `{part}` is not a whole number",
                names[k]
            )
        })?;
        let count = i64::try_from(counts[k]).unwrap_or(i64::MAX);
        let zero_based = match index {
            0 => return Err(format!("`{token}`: indices count from 1, not 0")),
            i if i > 0 => i - 1,
            i => count + i,
        };
        if zero_based < 0 || zero_based >= i64::from(NONE) {
            return Err(format!(
                "`{token}`: {} index {index} is before the first {} ({count} defined so far)",
                names[k], names[k]
            ));
        }
        out[k] = u32::try_from(zero_based).unwrap_or(NONE);
    }
    Ok(Corner {
        v: out[0],
        vt: out[1],
        vn: out[2],
    })
}

/// Checks that every corner names a position, texture coordinate and normal the file has
/// (an index may refer to one defined further down).
fn check_references(obj: &Obj, text: &str) -> Result<(), ObjError> {
    let lists = [
        ("vertex", "v", obj.positions.len()),
        ("texture coordinate", "vt", obj.uvs.len()),
        ("normal", "vn", obj.normals.len()),
    ];
    for (corners, line) in &obj.triangles {
        for c in corners {
            for (k, index) in [c.v, c.vt, c.vn].into_iter().enumerate() {
                let (name, keyword, count) = lists[k];
                if index != NONE && index as usize >= count {
                    let line = *line as usize;
                    let raw = text.lines().nth(line - 1).unwrap_or("");
                    let column = raw.find(|c: char| !c.is_whitespace()).unwrap_or(0) + 1;
                    return Err(ObjError {
                        line,
                        column,
                        message: format!(
                            "a face refers to {name} {} but the file has {count} (`{keyword}` lines)",
                            index as u64 + 1
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// The number of triangles the faces of an OBJ text make once split into fans (a face of
/// `n` corners gives `n − 2`), counted without parsing anything else.
#[must_use]
pub(super) fn count_triangles(text: &str) -> u64 {
    text.lines()
        .map(|line| line.split('#').next().unwrap_or(""))
        .filter_map(|line| {
            let mut tokens = line.split_whitespace();
            (tokens.next() == Some("f")).then(|| (tokens.count() as u64).saturating_sub(2))
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_keep_their_own_indices_and_faces_split_into_fans() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0.5 0.25\n\
                    f 1 2 3 4\nf -4/1/-1 2//1 3/1/1 # a comment\n";
        let obj = parse(text, 0).unwrap();
        assert_eq!(obj.triangles.len(), 3);
        let [a, b, c] = obj.triangles[0].0;
        assert_eq!((a.v, b.v, c.v, a.vn), (0, 1, 2, NONE));
        let [_, _, d] = obj.triangles[1].0;
        assert_eq!(d.v, 3);
        let (last, line) = obj.triangles[2];
        assert_eq!(line, 8);
        assert_eq!(
            last,
            [
                Corner { v: 0, vt: 0, vn: 0 },
                Corner {
                    v: 1,
                    vt: NONE,
                    vn: 0
                },
                Corner { v: 2, vt: 0, vn: 0 }
            ]
        );
        assert_eq!(obj.uvs, vec![Vec2::new(0.5, 0.25)]);
        assert_eq!(count_triangles(text), 3);
    }

    #[test]
    fn every_mistake_is_named_at_its_line_and_column() {
        let error = |text: &str| parse(text, 0).unwrap_err();
        let e = error("v 0 0 0\nvt nan inf\n");
        assert_eq!((e.line, e.column), (2, 4));
        assert!(
            e.message.contains("expected a finite number, found `nan`"),
            "{e:?}"
        );
        let e = error("v 1e400 0 0\n");
        assert_eq!((e.line, e.column), (1, 3), "{e:?}");
        let e = error("v 0 0\n");
        assert!(
            e.message.contains("has 2 numbers; expected 3 to 7"),
            "{e:?}"
        );
        let e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n");
        assert_eq!((e.line, e.column), (4, 7));
        assert!(e.message.contains("count from 1"), "{e:?}");
        let e = error("v 0 0 0\nv 1 0 0\nv 0 1 0\n  f 1 2 4\n");
        assert_eq!((e.line, e.column), (4, 3));
        assert!(e.message.contains("vertex 4 but the file has 3"), "{e:?}");
        let e = error("v 0 0 0\n  f\n");
        assert_eq!((e.line, e.column), (2, 3), "{e:?}");
        let e = error("v 0 0 0\nf 1 2\n");
        assert!(e.message.contains("at least 3"), "{e:?}");
        let e = error("f 1/x/2 1 1\n");
        assert!(e.message.contains("texture coordinate index `x`"), "{e:?}");
    }

    #[test]
    fn triangles_are_counted_before_parsing() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n  f 1 2 3\n# f 1 2 3\nfoo\n";
        assert_eq!(count_triangles(text), 3);
    }
}
