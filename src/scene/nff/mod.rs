//! Reading NFF, the Neutral File Format of Eric Haines' Standard Procedural Databases
//! (SPD, 1987–2005; the format described in `scenes/spd/README.md` and `scenes/README.md`).
//!
//! An NFF file is a stream of tokens separated by any white space, `#` starting a comment
//! to the end of its line; each record starts with a keyword (`v`, `b`, `l`, `f`, `c`, `s`,
//! `p`, `pp`) and has a fixed number of fields after it, except `l`, whose colour is
//! optional (the next token is a number or the next keyword), and `p` / `pp`, which give
//! their vertex count. SPD writes records on one line or several: only the tokens count.
//!
//! The reader turns the records into the scene file's serde types, the same that a JSON
//! file gives, with the choices that NFF leaves open written into the scene's `notes`
//! (light and ambient intensity, `Ks` as mirror and highlight weight, `ior` without
//! transmission, `angle` to `fov_deg`); `build` then checks and builds the scene as for
//! JSON. Every error names the file, the line and column, the keyword and what was
//! expected; so does every problem the checks find, through a map from the JSON paths of
//! the built file back to the tokens they came from.
//!
//! The token stream is in `lexer`, the record positions and that map in `spots`, the
//! choices and the notes that state them in `mapping`; this module reads the records.

use crate::ground::math::Vec3;
use std::collections::BTreeMap;
use std::path::Path;

mod lexer;
mod mapping;
mod spots;
#[cfg(test)]
mod tests;

use super::build::build;
use super::check::LoadOptions;
use super::file::{
    CameraFile, ConeFile, CylinderFile, LightFile, MaterialFile, ObjectFile, PolygonFile,
    SceneFile, SphereFile, TriangleFile,
};
use super::Scene;
use crate::ground::error::{Error, Problem, Result};

/// The keywords of NFF, in the order the format lists them.
pub const KEYWORDS: [&str; 8] = ["v", "b", "l", "f", "c", "s", "p", "pp"];

/// The name of the material that objects get before the file's first `f`.
pub const DEFAULT_MATERIAL: &str = "default";

use lexer::{Lexer, Pos};
pub use mapping::{edge_to_edge_fov, light_intensity, AMBIENT, SPD_MAX_DEPTH};
use mapping::{is_numeral, mapping_notes};
use spots::{number, Record, Spots};

/// What a record's fields are called in errors, in order.
const VIEW_FIELDS: [(&str, &str, usize); 6] = [
    ("from", "the eye position", 3),
    ("at", "the point at the image centre", 3),
    ("up", "the up direction", 3),
    ("angle", "the field of view in degrees", 1),
    ("hither", "the near-plane distance", 1),
    ("resolution", "the image width and height", 2),
];

/// Reads NFF records into the scene file's types.
struct Reader<'t> {
    path: &'t Path,
    text: &'t str,
    lex: Lexer<'t>,
    options: &'t LoadOptions,
    spots: Spots,
    warnings: Vec<Problem>,
    view: Option<CameraFile>,
    background: [f64; 3],
    lights: Vec<([f64; 3], Option<[f64; 3]>)>,
    materials: BTreeMap<String, MaterialFile>,
    material: String,
    objects: Vec<ObjectFile>,
}

impl<'t> Reader<'t> {
    fn error(&self, pos: Pos, message: String) -> Error {
        Error::Syntax {
            path: self.path.to_path_buf(),
            line: pos.line,
            column: pos.column,
            message,
            snippet: crate::ground::error::snippet(self.text, pos.line, pos.column, pos.length),
        }
    }

    fn warn(&mut self, pos: Pos, label: &str, message: String) {
        let mut problem = Problem::new(label, message);
        problem.line = pos.line;
        problem.column = pos.column;
        problem.snippet =
            crate::ground::error::snippet(self.text, pos.line, pos.column, pos.length);
        self.warnings.push(problem);
    }

    /// The next token, which must be a finite number: `what` of record `keyword`.
    fn number(
        &mut self,
        record: &mut Record,
        keyword: &str,
        what: impl std::fmt::Display,
    ) -> Result<f64> {
        let Some(token) = self.lex.next() else {
            let at = if record.keyword.line > 0 {
                record.keyword
            } else {
                self.lex.end()
            };
            return Err(self.error(
                at,
                format!("`{keyword}` is cut short: the file ends before {what} (a number)"),
            ));
        };
        match token.text.parse::<f64>() {
            Ok(x) if x.is_finite() && is_numeral(token.text) => {
                record.numbers.push(token.pos);
                Ok(x)
            }
            _ => Err(self.error(
                token.pos,
                format!(
                    "`{keyword}`: expected {what} (a number), found `{}`",
                    token.text
                ),
            )),
        }
    }

    fn numbers<const N: usize>(
        &mut self,
        record: &mut Record,
        keyword: &str,
        what: impl std::fmt::Display,
    ) -> Result<[f64; N]> {
        let mut out = [0.0; N];
        for (i, x) in out.iter_mut().enumerate() {
            let part = Part {
                what: &what,
                i,
                of: N,
            };
            *x = self.number(record, keyword, part)?;
        }
        Ok(out)
    }

    /// A vertex count: a whole number from `least` to the polygon limit.
    fn count(&mut self, record: &mut Record, keyword: &str) -> Result<usize> {
        let Some(token) = self.lex.next() else {
            return Err(self.error(
                record.keyword,
                format!("`{keyword}` is cut short: the file ends before the number of vertices"),
            ));
        };
        let limit = self.options.max_polygon_vertices;
        match token.text.parse::<u64>() {
            Ok(n) if n >= 3 && n <= limit => {
                record.numbers.push(token.pos);
                usize::try_from(n).map_err(|_| self.error(token.pos, "too many vertices".into()))
            }
            Ok(n) if n >= 3 => Err(self.error(
                token.pos,
                format!(
                    "`{keyword}`: {n} vertices, more than the limit of {limit}; pass --max-polygon-vertices {n} to allow it"
                ),
            )),
            _ => Err(self.error(
                token.pos,
                format!(
                    "`{keyword}`: expected the number of vertices (a whole number ≥ 3), found `{}`",
                    token.text
                ),
            )),
        }
    }

    fn read(&mut self) -> Result<()> {
        while let Some(token) = self.lex.next() {
            let mut record = Record {
                keyword: token.pos,
                numbers: Vec::new(),
            };
            match token.text {
                "v" => self.view(&mut record)?,
                "b" => {
                    self.background = self.numbers(&mut record, "b", "the background colour")?;
                    self.spots.background = Some(record);
                }
                "l" => self.light(record)?,
                "f" => self.material(record)?,
                "s" | "c" | "p" | "pp" => self.object(token.text, record)?,
                other => {
                    let known = KEYWORDS
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>();
                    let hint = match crate::ground::error::closest(other, KEYWORDS) {
                        Some(best) => format!(", did you mean `{best}`?"),
                        None => String::new(),
                    };
                    let message = if other.parse::<f64>().is_ok() {
                        format!(
                            "a number where a record should start: the record before has more fields than it should; expected one of {}",
                            known.join(", ")
                        )
                    } else {
                        format!(
                            "unknown keyword `{other}`{hint}; NFF's records start with {} (and `#` starts a comment)",
                            known.join(", ")
                        )
                    };
                    return Err(self.error(token.pos, message));
                }
            }
        }
        Ok(())
    }

    fn view(&mut self, record: &mut Record) -> Result<()> {
        if self.view.is_some() {
            return Err(self.error(
                record.keyword,
                "a second `v`: an NFF file has one view".into(),
            ));
        }
        if !self.objects.is_empty() {
            self.warn(
                record.keyword,
                "`v`",
                "the view comes after objects; NFF wants it before them (read anyway)".into(),
            );
        }
        let mut values = Vec::new();
        for (label, what, count) in VIEW_FIELDS {
            let token = self.lex.next();
            match token {
                Some(t) if t.text == label => {}
                Some(t) => {
                    let hint = match crate::ground::error::closest(t.text, [label]) {
                        Some(_) => ", a misspelling of it?",
                        None => "",
                    };
                    return Err(self.error(
                        t.pos,
                        format!(
                            "`v`: expected `{label}` ({what}), found `{}`{hint}; the view's fields are from, at, up, angle, hither and resolution, in that order",
                            t.text
                        ),
                    ));
                }
                None => {
                    return Err(self.error(
                        record.keyword,
                        format!("`v` is cut short: the file ends before `{label}` ({what})"),
                    ))
                }
            }
            for i in 0..count {
                let part = if count == 1 {
                    format!("`{label}`, {what}")
                } else {
                    format!("`{label}` ({} of {count}), {what}", i + 1)
                };
                if label == "resolution" {
                    values.push(self.whole(record, &part)?);
                } else {
                    values.push(self.number(record, "v", &part)?);
                }
            }
        }
        let (angle, width, height) = (values[9], values[11], values[12]);
        self.view = Some(CameraFile {
            eye: [values[0], values[1], values[2]],
            look_at: [values[3], values[4], values[5]],
            up: [values[6], values[7], values[8]],
            fov_deg: edge_to_edge_fov(angle, height),
            width: width as u32,
            height: height as u32,
        });
        self.spots.view = Some(record.clone());
        Ok(())
    }

    /// A pixel count of `resolution`: a whole number that fits the image size.
    fn whole(&mut self, record: &mut Record, what: &str) -> Result<f64> {
        let Some(token) = self.lex.next() else {
            return Err(self.error(
                record.keyword,
                format!("`v` is cut short: the file ends before {what}"),
            ));
        };
        match token.text.parse::<u32>() {
            Ok(n) => {
                record.numbers.push(token.pos);
                Ok(f64::from(n))
            }
            Err(_) => Err(self.error(
                token.pos,
                format!(
                    "`v`: expected {what} (a whole number ≥ 0), found `{}`",
                    token.text
                ),
            )),
        }
    }

    fn light(&mut self, mut record: Record) -> Result<()> {
        if !self.objects.is_empty() {
            self.warn(
                record.keyword,
                "`l`",
                "a light after objects; NFF wants lights before them (read anyway)".into(),
            );
        }
        let position = self.numbers(&mut record, "l", "the light's position")?;
        // The colour is optional: a number next is its red, anything else the next record.
        let colour = match self.lex.peek() {
            Some(t) if t.text.parse::<f64>().is_ok() => {
                Some(self.numbers(&mut record, "l", "the light's colour")?)
            }
            _ => None,
        };
        self.lights.push((position, colour));
        self.spots.lights.push(record);
        Ok(())
    }

    fn material(&mut self, mut record: Record) -> Result<()> {
        let color = self.numbers::<3>(&mut record, "f", "the colour")?;
        let mut fields = [0.0; 5];
        for (value, what) in fields.iter_mut().zip([
            "the diffuse weight Kd",
            "the specular weight Ks",
            "the Phong exponent Shine",
            "the transmitted fraction T",
            "the index of refraction",
        ]) {
            *value = self.number(&mut record, "f", what)?;
        }
        let [kd, ks, shininess, kt, ior] = fields;
        let name = format!("f{}", self.spots.materials.len() + 1);
        self.materials.insert(
            name.clone(),
            MaterialFile {
                color,
                kd,
                ks,
                kt,
                // SPD writes 0 or 1 on opaque materials: without transmission ior means nothing.
                ior: if kt > 0.0 { ior } else { 1.0 },
                shininess,
                specular: Some(ks),
                texture: None,
            },
        );
        self.material = name;
        self.spots.materials.push(record);
        Ok(())
    }

    fn object(&mut self, keyword: &str, mut record: Record) -> Result<()> {
        if self.view.is_none() && self.spots.records.is_empty() {
            self.warn(
                record.keyword,
                &format!("`{keyword}`"),
                "an object before the view `v`; NFF wants the view first (read anyway)".into(),
            );
        }
        if self.material == DEFAULT_MATERIAL && !self.materials.contains_key(DEFAULT_MATERIAL) {
            self.materials.insert(
                DEFAULT_MATERIAL.to_string(),
                MaterialFile {
                    color: [1.0; 3],
                    kd: 1.0,
                    ks: 0.0,
                    kt: 0.0,
                    ior: 1.0,
                    shininess: 1.0,
                    specular: Some(0.0),
                    texture: None,
                },
            );
        }
        let index = self.spots.records.len();
        let mut shapes = Vec::new();
        match keyword {
            "s" => {
                let center = self.numbers(&mut record, "s", "the sphere's centre")?;
                let radius = self.number(&mut record, "s", "the sphere's radius")?;
                // A negative radius asks for the inside only; every surface is seen from both
                // sides here, so it is the same sphere.
                let radius = if radius < 0.0 { -radius } else { radius };
                let mut o = ObjectFile::of(self.material.clone());
                o.sphere = Some(SphereFile { center, radius });
                shapes.push((o, [0, 1, 2]));
            }
            "c" => {
                let base = self.numbers(&mut record, "c", "the base centre")?;
                let base_radius = self.number(&mut record, "c", "the base radius")?;
                let top = self.numbers(&mut record, "c", "the apex centre")?;
                let top_radius = self.number(&mut record, "c", "the apex radius")?;
                let (base_radius, top_radius) = match (base_radius < 0.0, top_radius < 0.0) {
                    (true, true) => (-base_radius, -top_radius),
                    (false, false) => (base_radius, top_radius),
                    _ => {
                        return Err(self.error(
                            number(&record, 3),
                            "`c`: one radius is negative and the other is not; both negative means \"inside only\", both ≥ 0 a plain cylinder or cone".into(),
                        ))
                    }
                };
                let mut o = ObjectFile::of(self.material.clone());
                if base_radius == top_radius {
                    // NFF's cylinders and cones are open surfaces.
                    o.cylinder = Some(CylinderFile {
                        base,
                        top,
                        radius: base_radius,
                        capped: false,
                    });
                } else {
                    o.cone = Some(ConeFile {
                        base,
                        base_radius,
                        top,
                        top_radius,
                        capped: false,
                    });
                }
                shapes.push((o, [0, 1, 2]));
            }
            "p" => {
                let n = self.count(&mut record, "p")?;
                let mut vertices = Vec::new();
                for k in 0..n {
                    vertices.push(self.numbers(&mut record, "p", format_args!("vertex {k}"))?);
                }
                let points: Vec<crate::ground::math::Vec3> =
                    vertices.iter().copied().map(Vec3::from_array).collect();
                let concave = matches!(
                    crate::geometry::Polygon::new(points, None),
                    Err(crate::geometry::PolygonError::NotConvex(_))
                );
                let mut o = ObjectFile::of(self.material.clone());
                o.polygon = Some(PolygonFile {
                    vertices,
                    uv: None,
                    concave,
                });
                shapes.push((o, [0, 1, 2]));
            }
            _ => {
                let n = self.count(&mut record, "pp")?;
                let mut corners = Vec::new();
                for k in 0..n {
                    let p = self.numbers::<3>(&mut record, "pp", format_args!("vertex {k}"))?;
                    let normal = self.numbers::<3>(
                        &mut record,
                        "pp",
                        format_args!("the normal of vertex {k}"),
                    )?;
                    corners.push((p, normal));
                }
                // A patch of more than three vertices is a fan of triangles around vertex 0,
                // which covers it only when it is convex.
                let points: Vec<crate::ground::math::Vec3> =
                    corners.iter().map(|c| Vec3::from_array(c.0)).collect();
                if n > 3
                    && matches!(
                        crate::geometry::Polygon::new(points, None),
                        Err(crate::geometry::PolygonError::NotConvex(_))
                    )
                {
                    return Err(self.error(
                        record.keyword,
                        format!("`pp`: a patch of {n} vertices must be convex (it is split into triangles around its first vertex); give a concave outline as `p`"),
                    ));
                }
                for k in 1..n - 1 {
                    let ids = [0, k, k + 1];
                    let mut o = ObjectFile::of(self.material.clone());
                    o.triangle = Some(TriangleFile {
                        vertices: ids.map(|i| corners[i].0),
                        normals: Some(ids.map(|i| corners[i].1)),
                        uv: None,
                    });
                    shapes.push((o, ids));
                }
            }
        }
        for (o, corners) in shapes {
            self.objects.push(o);
            self.spots.objects.push((index, corners));
        }
        self.spots.records.push(record);
        Ok(())
    }

    fn finish(self) -> Result<(SceneFile, Spots, Vec<Problem>)> {
        let Some(camera) = self.view.clone() else {
            return Err(self.error(
                Pos {
                    line: 1,
                    column: 1,
                    length: 1,
                },
                "the file has no view `v` (from, at, up, angle, hither, resolution): an NFF scene needs one".into(),
            ));
        };
        let count = self.lights.len();
        let intensity = light_intensity(count);
        let lights = self
            .lights
            .iter()
            .map(|(position, colour)| LightFile {
                position: *position,
                color: colour.unwrap_or([1.0; 3]).map(|c| c * intensity),
            })
            .collect();
        let notes = mapping_notes(
            self.path,
            count,
            camera.height,
            self.spots.view.as_ref(),
            self.text,
        );
        let file = SceneFile {
            notes,
            camera,
            background: self.background,
            ambient: [AMBIENT; 3],
            max_depth: SPD_MAX_DEPTH,
            min_weight: 0.0,
            max_rays_per_pixel: super::DEFAULT_MAX_RAYS_PER_PIXEL,
            effects: None,
            lights,
            materials: self.materials,
            objects: self.objects,
        };
        Ok((file, self.spots, self.warnings))
    }
}

/// Reads the NFF text into the scene file's types, with where each part came from and the
/// reader's warnings.
fn read(
    text: &str,
    path: &Path,
    options: &LoadOptions,
) -> Result<(SceneFile, Spots, Vec<Problem>)> {
    let mut reader = Reader {
        path,
        text,
        lex: Lexer::new(text),
        options,
        spots: Spots::default(),
        warnings: Vec::new(),
        view: None,
        background: [0.0; 3],
        lights: Vec::new(),
        materials: BTreeMap::new(),
        material: DEFAULT_MATERIAL.to_string(),
        objects: Vec::new(),
    };
    reader.read()?;
    reader.finish()
}

/// Parses and checks an NFF scene; `path` names the file in errors.
///
/// # Errors
/// [`Error::Syntax`] for a record that is not NFF (at its line and column, naming the
/// keyword and what was expected), [`Error::Invalid`] for values the checks refuse, each
/// located at its token.
pub fn parse_with(text: &str, path: &Path, options: &LoadOptions) -> Result<Scene> {
    let (file, spots, mut warnings) = read(text, path, options)?;
    match build(file, path, options) {
        Ok(mut scene) => {
            warnings.extend(spots.locate(std::mem::take(&mut scene.warnings), text));
            scene.warnings = warnings;
            Ok(scene)
        }
        Err(problems) => Err(Error::Invalid {
            path: path.to_path_buf(),
            problems: spots.locate(problems, text),
        }),
    }
}

/// An NFF scene as the JSON scene file it maps to (the notes included), after checking
/// that it builds; the warnings are returned beside it.
///
/// # Errors
/// As [`parse_with`].
pub fn to_json(text: &str, path: &Path, options: &LoadOptions) -> Result<(String, Vec<Problem>)> {
    let (file, spots, mut warnings) = read(text, path, options)?;
    match build(file.clone(), path, options) {
        Ok(scene) => {
            warnings.extend(spots.locate(scene.warnings, text));
            Ok((super::write::scene_json(&file)?, warnings))
        }
        Err(problems) => Err(Error::Invalid {
            path: path.to_path_buf(),
            problems: spots.locate(problems, text),
        }),
    }
}

/// True when `path` names an NFF file (ending `.nff`, in any case).
#[must_use]
pub fn is_nff(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("nff"))
}

/// Part `i` of `of` of the numbers that make `what`, named in an error: `what` alone when
/// there is one, `what (2 of 3)` when there are more. Written only when an error needs it.
struct Part<'a, D> {
    what: &'a D,
    i: usize,
    of: usize,
}

impl<D: std::fmt::Display> std::fmt::Display for Part<'_, D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.of == 1 {
            write!(f, "{}", self.what)
        } else {
            write!(f, "{} ({} of {})", self.what, self.i + 1, self.of)
        }
    }
}
