//! OBJ meshes: a scene object `{"mesh": {"obj": "file.obj", ...}}` becomes one triangle
//! object per face triangle, read with the `tobj` crate and placed by a uniform scale, a
//! rotation and a translation. The file's size and its number of triangles are checked
//! against the limits before anything is allocated for them.

use std::io::Read;
use std::path::Path;

use super::check::{Checker, LoadOptions, MAX_COORDINATE};
use super::file::MeshFile;
use crate::geometry::{Shape, Triangle};
use crate::ground::math::{Vec2, Vec3};

/// The placement of a mesh: `p' = R (s p) + translate`, normals `n' = R n`.
struct Placement {
    scale: f64,
    rotation: glam::DMat3,
    translate: Vec3,
}

impl Placement {
    fn point(&self, p: Vec3) -> Vec3 {
        self.rotation * (self.scale * p) + self.translate
    }

    fn normal(&self, n: Vec3) -> Vec3 {
        self.rotation * n
    }
}

/// The number of triangles the faces of an OBJ text make once split into fans (a face of
/// `n` vertices gives `n − 2`), counted without parsing anything else.
#[must_use]
pub fn count_triangles(text: &str) -> u64 {
    text.lines()
        .filter_map(|line| line.trim_start().strip_prefix("f "))
        .map(|rest| (rest.split_whitespace().count() as u64).saturating_sub(2))
        .sum()
}

/// The triangles of the mesh `m` (relative paths from `base`), every problem reported at
/// `at`; `triangles` counts those of the scene's meshes so far, against the limit.
pub(super) fn build_mesh(
    m: &MeshFile,
    base: &Path,
    at: &str,
    options: &LoadOptions,
    triangles: &mut u64,
    check: &mut Checker,
) -> Vec<Shape> {
    let Some(placement) = placement(m, at, check) else {
        return Vec::new();
    };
    let path = base.join(&m.obj);
    let shown = path.display();
    let obj_at = format!("{at}.mesh.obj");
    let Some(text) = read_obj(m, &path, &obj_at, options, check) else {
        return Vec::new();
    };
    let count = count_triangles(&text);
    let total = *triangles + count;
    if total > options.max_triangles {
        check.fail(
            obj_at,
            format!(
                "\"{shown}\" has {count} triangles, which makes {total} in the scene's meshes, more than the limit of {}; pass --max-triangles {total} to allow it",
                options.max_triangles
            ),
        );
        return Vec::new();
    }
    *triangles = total;
    let Some(models) = parse_obj(&text, &path, &obj_at, check) else {
        return Vec::new();
    };
    let capacity = usize::try_from(count).unwrap_or(0);
    let faces = Faces {
        placement: &placement,
        smooth: m.smooth,
        at,
        path: &path,
    };
    let Some((shapes, degenerate)) = faces.triangles(&models, capacity, check) else {
        return Vec::new();
    };
    if degenerate > 0 {
        check.warn(
            format!("{at}.mesh.obj"),
            format!("{degenerate} triangles of \"{shown}\" have no area (or a zero normal) and are left out"),
        );
    }
    shapes
}

/// The text of the OBJ file at `path`, if it is a regular file within the size limit and
/// can be read; otherwise a problem at `obj_at`.
fn read_obj(
    m: &MeshFile,
    path: &Path,
    obj_at: &str,
    options: &LoadOptions,
    check: &mut Checker,
) -> Option<String> {
    let shown = path.display();
    let relative = if m.obj.is_absolute() {
        ""
    } else {
        " (the path is relative to the scene's folder)"
    };
    let size = match std::fs::metadata(path) {
        Ok(meta) if meta.is_file() => meta.len(),
        Ok(_) => {
            check.fail(obj_at, format!("\"{shown}\" is not a regular file"));
            return None;
        }
        Err(err) => {
            check.fail(obj_at, format!("cannot read \"{shown}\"{relative}: {err}"));
            return None;
        }
    };
    if size > options.max_mesh_bytes {
        check.fail(
            obj_at,
            format!(
                "\"{shown}\" is {size} bytes, more than the limit of {}; pass --max-mesh-bytes {size} to allow it",
                options.max_mesh_bytes
            ),
        );
        return None;
    }
    let mut text = String::new();
    let read = std::fs::File::open(path).and_then(|f| f.take(size + 1).read_to_string(&mut text));
    if let Err(err) = read {
        check.fail(obj_at, format!("cannot read \"{shown}\": {err}"));
        return None;
    }
    Some(text)
}

/// The models of an OBJ text, its faces split into triangles (points and lines left out,
/// materials not read); a problem at `obj_at` if it is not valid OBJ.
fn parse_obj(
    text: &str,
    path: &Path,
    obj_at: &str,
    check: &mut Checker,
) -> Option<Vec<tobj::Model>> {
    let load = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let parsed = tobj::load_obj_buf(&mut text.as_bytes(), &load, |_| {
        Ok((Vec::new(), Default::default()))
    });
    match parsed {
        Ok((models, _)) => Some(models),
        Err(err) => {
            check.fail(
                obj_at,
                format!("\"{}\" is not a valid OBJ file: {err}", path.display()),
            );
            None
        }
    }
}

/// How the faces of a mesh's models become triangles: placed, with the file's normals
/// when the mesh is smooth, problems reported at the object `at` naming the file `path`.
struct Faces<'a> {
    placement: &'a Placement,
    smooth: bool,
    at: &'a str,
    path: &'a Path,
}

impl Faces<'_> {
    /// The triangles of every face of `models`, and the number left out for having no
    /// area; `None` (with a problem) when a face names a vertex the file does not have or
    /// a placed vertex is beyond [`MAX_COORDINATE`].
    fn triangles(
        &self,
        models: &[tobj::Model],
        capacity: usize,
        check: &mut Checker,
    ) -> Option<(Vec<Shape>, u64)> {
        let mut shapes = Vec::with_capacity(capacity);
        let mut degenerate = 0_u64;
        for model in models {
            let mesh = &model.mesh;
            let smooth = self.smooth && !mesh.normals.is_empty();
            for face in mesh.indices.chunks_exact(3) {
                let corners = self.corners(mesh, face, check)?;
                let normals = smooth.then(|| self.normals(mesh, face)).flatten();
                let uvs = (!mesh.texcoords.is_empty())
                    .then(|| face_uvs(mesh, face))
                    .flatten();
                match Triangle::new(corners, normals, uvs) {
                    Ok(triangle) => shapes.push(Shape::Triangle(triangle)),
                    Err(_) => degenerate += 1,
                }
            }
        }
        Some((shapes, degenerate))
    }

    /// The face's three corners, placed and checked.
    fn corners(&self, mesh: &tobj::Mesh, face: &[u32], check: &mut Checker) -> Option<[Vec3; 3]> {
        let at = self.at;
        let shown = self.path.display();
        let corners: Option<Vec<Vec3>> = face
            .iter()
            .map(|&i| vector_at(&mesh.positions, i).map(|p| self.placement.point(p)))
            .collect();
        let Some(corners) = corners else {
            check.fail(
                format!("{at}.mesh.obj"),
                format!("\"{shown}\" refers to a vertex it does not have"),
            );
            return None;
        };
        if corners
            .iter()
            .any(|p| !p.is_finite() || p.abs().max_element() > MAX_COORDINATE)
        {
            check.fail(
                format!("{at}.mesh"),
                format!("a vertex of \"{shown}\", placed, is beyond {MAX_COORDINATE:e}"),
            );
            return None;
        }
        Some([corners[0], corners[1], corners[2]])
    }

    /// The file's normals at the face's corners, turned with the mesh; `None` if one is
    /// missing.
    fn normals(&self, mesh: &tobj::Mesh, face: &[u32]) -> Option<[Vec3; 3]> {
        let n: Option<Vec<Vec3>> = face
            .iter()
            .map(|&i| vector_at(&mesh.normals, i).map(|n| self.placement.normal(n)))
            .collect();
        n.map(|n| [n[0], n[1], n[2]])
    }
}

/// The vector at index `i` of a flat list of coordinates, `(data[3i], data[3i+1],
/// data[3i+2])`; `None` past its end.
fn vector_at(data: &[f64], i: u32) -> Option<Vec3> {
    let i = usize::try_from(i).ok()? * 3;
    Some(Vec3::new(
        *data.get(i)?,
        *data.get(i + 1)?,
        *data.get(i + 2)?,
    ))
}

/// The file's texture coordinates at the face's corners; `None` if one is missing.
fn face_uvs(mesh: &tobj::Mesh, face: &[u32]) -> Option<[Vec2; 3]> {
    let uv: Option<Vec<Vec2>> = face
        .iter()
        .map(|&i| {
            let i = usize::try_from(i).ok()? * 2;
            Some(Vec2::new(
                *mesh.texcoords.get(i)?,
                *mesh.texcoords.get(i + 1)?,
            ))
        })
        .collect();
    uv.map(|uv| [uv[0], uv[1], uv[2]])
}

/// The mesh's scale, rotation and translation, checked.
fn placement(m: &MeshFile, at: &str, check: &mut Checker) -> Option<Placement> {
    let mut ok = check.finite(&format!("{at}.mesh.translate"), &m.translate);
    if !(m.scale > 0.0 && m.scale.is_finite() && m.scale <= MAX_COORDINATE) {
        check.fail(
            format!("{at}.mesh.scale"),
            format!("{} is not a valid scale; expected a number > 0", m.scale),
        );
        ok = false;
    }
    let rotation = match &m.rotate {
        None => glam::DMat3::IDENTITY,
        Some(r) => {
            let axis_ok = check.finite(&format!("{at}.mesh.rotate.axis"), &r.axis)
                & check.finite(&format!("{at}.mesh.rotate.deg"), &[r.deg]);
            match Vec3::from_array(r.axis).try_normalize() {
                Some(axis) if axis_ok => glam::DMat3::from_axis_angle(axis, r.deg.to_radians()),
                Some(_) => glam::DMat3::IDENTITY,
                None => {
                    check.fail(
                        format!("{at}.mesh.rotate.axis"),
                        "is [0, 0, 0]; expected the direction to rotate about, e.g. [0, 1, 0]",
                    );
                    ok = false;
                    glam::DMat3::IDENTITY
                }
            }
        }
    };
    ok.then(|| Placement {
        scale: m.scale,
        rotation,
        translate: Vec3::from_array(m.translate),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangles_are_counted_before_parsing() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n  f 1 2 3\n# f 1 2 3\nfoo\n";
        assert_eq!(count_triangles(text), 3);
    }
}
