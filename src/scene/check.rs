//! What a scene file is checked against: the limits on every size and number it may give,
//! the options a caller passes (`--max-pixels` raises the image's limit), and the
//! [`Checker`] that collects every problem (which stops the load) and every warning (which
//! does not) instead of stopping at the first, each named by its JSON path so that it can
//! be located in the file afterwards.

use crate::ground::error::Problem;

/// The largest image (width × height) a scene may ask for.
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// The largest `--max-pixels`: 65536 × 65536, so that every pixel's index fits in 32 bits.
pub const MAX_PIXELS_LIMIT: u64 = 1 << 32;

/// The largest scene file read (`--max-scene-bytes` raises it): checked from the file's
/// size before it is read, and never more than this is read from a pipe or a device.
pub const MAX_SCENE_BYTES: u64 = 32 << 20;

/// The most texels the scene's image textures may hold together (`--max-texture-pixels`
/// raises it), checked from each PNG's header before it is decoded: 4096 × 4096, about
/// 400 MB as the tracer stores them.
pub const MAX_TEXTURE_PIXELS: u64 = 4096 * 4096;

/// The deepest `max_depth` a scene may ask for.
pub const MAX_DEPTH_LIMIT: u32 = 64;

/// The largest coordinate, radius, size or exponent a scene may use (in magnitude): far
/// beyond any scene, and small enough that no product the tracer forms overflows.
pub const MAX_COORDINATE: f64 = 1e30;

/// The largest colour channel (of a surface, a light, the ambient light or the background).
pub const MAX_INTENSITY: f64 = 1e6;

/// The largest coefficient `kd`, `ks`, `kt` or `specular`: even `ks = kt = 100` at every
/// level of a ray tree 64 deep keeps every colour finite.
pub const MAX_COEFFICIENT: f64 = 100.0;

/// The largest index of refraction; the smallest is its inverse.
pub const MAX_IOR: f64 = 100.0;

/// The largest number of vertices one polygon may have: every intersection test of the
/// polygon visits each of them.
pub const MAX_POLYGON_VERTICES: u64 = 10_000;

/// The largest OBJ file a mesh may read, in bytes (checked before reading it).
pub const MAX_MESH_BYTES: u64 = 256 * 1024 * 1024;

/// The most triangles all the meshes of a scene may have together (counted before they are
/// loaded).
pub const MAX_TRIANGLES: u64 = 4_000_000;

/// Limits and overrides applied while a scene is checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// The largest image allowed, in pixels (width × height); [`MAX_PIXELS`] by default.
    pub max_pixels: u64,
    /// The largest scene file, in bytes; [`MAX_SCENE_BYTES`] by default.
    pub max_scene_bytes: u64,
    /// The most texels of all image textures together; [`MAX_TEXTURE_PIXELS`] by default.
    pub max_texture_pixels: u64,
    /// An image width that replaces the file's `camera.width` (the caller checks it).
    pub width: Option<u32>,
    /// An image height that replaces the file's `camera.height` (the caller checks it).
    pub height: Option<u32>,
    /// The most vertices of one polygon; [`MAX_POLYGON_VERTICES`] by default.
    pub max_polygon_vertices: u64,
    /// The largest OBJ file of a mesh, in bytes; [`MAX_MESH_BYTES`] by default.
    pub max_mesh_bytes: u64,
    /// The most triangles of all meshes together; [`MAX_TRIANGLES`] by default.
    pub max_triangles: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            max_pixels: MAX_PIXELS,
            max_scene_bytes: MAX_SCENE_BYTES,
            max_texture_pixels: MAX_TEXTURE_PIXELS,
            width: None,
            height: None,
            max_polygon_vertices: MAX_POLYGON_VERTICES,
            max_mesh_bytes: MAX_MESH_BYTES,
            max_triangles: MAX_TRIANGLES,
        }
    }
}

/// Collects problems instead of stopping at the first one.
pub(super) struct Checker {
    pub(super) problems: Vec<Problem>,
    pub(super) warnings: Vec<Problem>,
}

impl Checker {
    pub(super) fn fail(&mut self, json_path: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem::new(json_path, message));
    }

    pub(super) fn warn(&mut self, json_path: impl Into<String>, message: impl Into<String>) {
        self.warnings.push(Problem::new(json_path, message));
    }

    pub(super) fn finite(&mut self, json_path: &str, values: &[f64]) -> bool {
        let ok = values
            .iter()
            .all(|v| v.is_finite() && v.abs() <= MAX_COORDINATE);
        if !ok {
            self.fail(
                json_path,
                format!(
                    "{} is too large; expected numbers of at most {MAX_COORDINATE:e} in size",
                    numbers(values)
                ),
            );
        }
        ok
    }

    /// Values in `0 ≤ v ≤ max`.
    pub(super) fn non_negative(&mut self, json_path: &str, values: &[f64], max: f64) -> bool {
        if !self.finite(json_path, values) {
            return false;
        }
        if values.iter().any(|&v| v < 0.0) {
            self.fail(
                json_path,
                format!("{} is negative; expected a value ≥ 0", numbers(values)),
            );
            return false;
        }
        if values.iter().any(|&v| v > max) {
            self.fail(
                json_path,
                format!(
                    "{} is too large; expected at most {}",
                    numbers(values),
                    numbers(&[max])
                ),
            );
            return false;
        }
        true
    }

    /// A surface colour: channels ≥ 0, and a warning above 1 (the surface would reflect
    /// more light than it receives).
    pub(super) fn surface_color(&mut self, json_path: &str, color: &[f64; 3]) {
        if self.non_negative(json_path, color, MAX_INTENSITY) && color.iter().any(|&c| c > 1.0) {
            self.warn(
                json_path,
                format!(
                    "{} has a channel above 1: the surface gives back more light than it receives",
                    numbers(color)
                ),
            );
        }
    }
}

/// `[1, 2.5, -3]` or `2.5`, as the numbers would be written in the file (see
/// [`crate::ground::error::number`]: `1e308`, not 309 digits).
pub(super) fn numbers(values: &[f64]) -> String {
    let all: Vec<String> = values
        .iter()
        .map(|&v| crate::ground::error::number(v))
        .collect();
    match all.as_slice() {
        [one] => one.clone(),
        _ => format!("[{}]", all.join(", ")),
    }
}
