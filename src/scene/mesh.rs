//! OBJ meshes: a scene object `{"mesh": {"obj": "file.obj", ...}}` becomes one triangle
//! object per face triangle, read by [`super::obj`] and placed by a uniform scale, a
//! rotation and a translation. The file's size and its number of triangles are checked
//! against the limits before anything is allocated for them; a mistake in the file is
//! named by its line and column there.

use std::io::Read;
use std::path::Path;

use super::check::{Checker, LoadOptions, MAX_COORDINATE};
use super::file::MeshFile;
use super::obj::{count_triangles, Obj, NONE};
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
    let capacity = usize::try_from(count).unwrap_or(0);
    let obj = match super::obj::parse(&text, capacity) {
        Ok(obj) => obj,
        Err(e) => {
            check.fail(
                obj_at,
                format!(
                    "\"{shown}\" line {}, column {}: {}",
                    e.line, e.column, e.message
                ),
            );
            return Vec::new();
        }
    };
    let faces = Faces {
        placement: &placement,
        smooth: m.smooth,
        at,
        path: &path,
    };
    let Some((shapes, degenerate)) = faces.triangles(&obj, check) else {
        return Vec::new();
    };
    if degenerate > 0 {
        check.warn(
            format!("{at}.mesh.obj"),
            format!("{degenerate} triangles of \"{shown}\" have no area (or a zero normal) and are left out"),
        );
    }
    if shapes.is_empty() {
        check.warn(
            format!("{at}.mesh.obj"),
            format!("\"{shown}\" gives no triangles (it has no faces, or none with an area): the mesh adds nothing to the scene"),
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

/// How the triangles of an OBJ file become the scene's: placed, with the file's normals
/// when the mesh is smooth, problems reported at the object `at` naming the file `path`.
struct Faces<'a> {
    placement: &'a Placement,
    smooth: bool,
    at: &'a str,
    path: &'a Path,
}

impl Faces<'_> {
    /// The triangles of `obj`, and the number left out for having no area (or a zero
    /// normal); `None` (with a problem) when a placed vertex is beyond [`MAX_COORDINATE`]
    /// or a normal or texture coordinate is.
    ///
    /// A triangle is smooth when the mesh is and each of its three corners names a normal
    /// (`v//vn`, `v/vt/vn`): the normals are those its own corners name. It has texture
    /// coordinates when each corner names one.
    fn triangles(&self, obj: &Obj, check: &mut Checker) -> Option<(Vec<Shape>, u64)> {
        let placed: Vec<Vec3> = obj
            .positions
            .iter()
            .map(|&p| self.placement.point(p))
            .collect();
        if let Some((line, what)) = self.too_large(obj, &placed) {
            check.fail(
                format!("{}.mesh", self.at),
                format!(
                    "\"{}\" line {line}: the face's {what}, beyond {MAX_COORDINATE:e} \
                     (or not a number); expected coordinates within ±{MAX_COORDINATE:e}",
                    self.path.display()
                ),
            );
            return None;
        }
        let mut shapes = Vec::with_capacity(obj.triangles.len());
        let mut degenerate = 0_u64;
        for (corners, _) in &obj.triangles {
            let vertices = corners.map(|c| placed[c.v as usize]);
            let normals = (self.smooth && corners.iter().all(|c| c.vn != NONE))
                .then(|| corners.map(|c| self.placement.normal(obj.normals[c.vn as usize])));
            let uvs = corners
                .iter()
                .all(|c| c.vt != NONE)
                .then(|| corners.map(|c| obj.uvs[c.vt as usize]));
            match Triangle::new(vertices, normals, uvs) {
                Ok(triangle) => shapes.push(Shape::Triangle(triangle)),
                Err(_) => degenerate += 1,
            }
        }
        Some((shapes, degenerate))
    }

    /// The line of the first face whose placed vertex, normal or texture coordinate is
    /// beyond [`MAX_COORDINATE`] (or not finite once placed), and which number that is.
    fn too_large(&self, obj: &Obj, placed: &[Vec3]) -> Option<(u32, String)> {
        let bad = |v: Vec3| !v.is_finite() || v.abs().max_element() > MAX_COORDINATE;
        let bad_uv = |v: Vec2| !v.is_finite() || v.abs().max_element() > MAX_COORDINATE;
        obj.triangles.iter().find_map(|(corners, line)| {
            corners.iter().find_map(|c| {
                let what = if bad(placed[c.v as usize]) {
                    let p = placed[c.v as usize];
                    format!(
                        "vertex {} is ({}, {}, {}) once placed",
                        c.v + 1,
                        p.x,
                        p.y,
                        p.z
                    )
                } else if c.vn != NONE && bad(obj.normals[c.vn as usize]) {
                    let n = obj.normals[c.vn as usize];
                    format!("normal {} is ({}, {}, {})", c.vn + 1, n.x, n.y, n.z)
                } else if c.vt != NONE && bad_uv(obj.uvs[c.vt as usize]) {
                    let t = obj.uvs[c.vt as usize];
                    format!("texture coordinate {} is ({}, {})", c.vt + 1, t.x, t.y)
                } else {
                    return None;
                };
                Some((*line, what))
            })
        })
    }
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
