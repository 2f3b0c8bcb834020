//! The scene file format (JSON), as serde reads and writes it: one type per object of the
//! file, each with its defaults, and every field documented in `scenes/README.md`. The NFF
//! reader (`nff`) produces the same types, and `whitted convert` writes them out. Unknown fields are
//! rejected (`deny_unknown_fields`), so a misspelt name is an error rather than a silent
//! default. Nothing here is checked yet: a parsed file may still say a negative radius or
//! an unknown material; `check` and `build` turn it into a [`Scene`](super::Scene) or the
//! list of its problems.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::scene::effects::Effect;

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    /// Free text that the tracer ignores: where the scene came from, how it was converted.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(super) notes: Vec<String>,
    pub(super) camera: CameraFile,
    #[serde(default)]
    pub(super) background: [f64; 3],
    #[serde(default)]
    pub(super) ambient: [f64; 3],
    #[serde(default = "default_max_depth")]
    pub(super) max_depth: u32,
    #[serde(default = "default_min_weight")]
    pub(super) min_weight: f64,
    #[serde(
        default = "default_max_rays_per_pixel",
        skip_serializing_if = "is_default_max_rays_per_pixel"
    )]
    pub(super) max_rays_per_pixel: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) effects: Option<Vec<Effect>>,
    #[serde(default)]
    pub(super) lights: Vec<LightFile>,
    #[serde(default)]
    pub(super) materials: BTreeMap<String, MaterialFile>,
    pub(super) objects: Vec<ObjectFile>,
}

fn default_max_depth() -> u32 {
    5
}

fn default_min_weight() -> f64 {
    0.001
}

fn default_max_rays_per_pixel() -> u64 {
    super::DEFAULT_MAX_RAYS_PER_PIXEL
}

// serde's skip_serializing_if passes a reference.
#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_default_max_rays_per_pixel(n: &u64) -> bool {
    *n == super::DEFAULT_MAX_RAYS_PER_PIXEL
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraFile {
    pub(super) eye: [f64; 3],
    pub(super) look_at: [f64; 3],
    #[serde(default = "default_up")]
    pub(super) up: [f64; 3],
    pub(super) fov_deg: f64,
    pub(super) width: u32,
    pub(super) height: u32,
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightFile {
    pub(super) position: [f64; 3],
    #[serde(default = "white")]
    pub(super) color: [f64; 3],
}

fn white() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialFile {
    #[serde(default = "white")]
    pub(super) color: [f64; 3],
    #[serde(default)]
    pub(super) kd: f64,
    #[serde(default)]
    pub(super) ks: f64,
    #[serde(default)]
    pub(super) kt: f64,
    #[serde(default = "one")]
    pub(super) ior: f64,
    #[serde(default = "default_shininess")]
    pub(super) shininess: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) specular: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) texture: Option<TextureFile>,
}

fn one() -> f64 {
    1.0
}

fn default_shininess() -> f64 {
    50.0
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub(super) enum TextureFile {
    Checker {
        even: [f64; 3],
        odd: [f64; 3],
        #[serde(default = "one")]
        size: f64,
    },
    Image {
        path: PathBuf,
        #[serde(default = "one")]
        size: f64,
    },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObjectFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) name: Option<String>,
    pub(super) material: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) sphere: Option<SphereFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) polygon: Option<PolygonFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) triangle: Option<TriangleFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cylinder: Option<CylinderFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) cone: Option<ConeFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) mesh: Option<MeshFile>,
}

impl ObjectFile {
    /// An object of `material` with no shape yet.
    pub(super) fn of(material: String) -> Self {
        Self {
            name: None,
            material,
            sphere: None,
            polygon: None,
            triangle: None,
            cylinder: None,
            cone: None,
            mesh: None,
        }
    }

    /// The names of the shape fields this object has, in the order the format lists them.
    pub(super) fn shape_fields(&self) -> Vec<&'static str> {
        [
            ("sphere", self.sphere.is_some()),
            ("polygon", self.polygon.is_some()),
            ("triangle", self.triangle.is_some()),
            ("cylinder", self.cylinder.is_some()),
            ("cone", self.cone.is_some()),
            ("mesh", self.mesh.is_some()),
        ]
        .into_iter()
        .filter_map(|(name, present)| present.then_some(name))
        .collect()
    }
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SphereFile {
    pub(super) center: [f64; 3],
    pub(super) radius: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PolygonFile {
    pub(super) vertices: Vec<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) uv: Option<Vec<[f64; 2]>>,
    /// The outline may be concave (tested by the crossings test).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub(super) concave: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TriangleFile {
    pub(super) vertices: [[f64; 3]; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) normals: Option<[[f64; 3]; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) uv: Option<[[f64; 2]; 3]>,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CylinderFile {
    pub(super) base: [f64; 3],
    pub(super) top: [f64; 3],
    pub(super) radius: f64,
    /// Closed by a disc at each end: a solid (an open tube is a surface).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub(super) capped: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConeFile {
    pub(super) base: [f64; 3],
    pub(super) base_radius: f64,
    pub(super) top: [f64; 3],
    pub(super) top_radius: f64,
    /// Closed by a disc at each end that has a radius: a solid.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub(super) capped: bool,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MeshFile {
    pub(super) obj: PathBuf,
    #[serde(default = "yes")]
    pub(super) smooth: bool,
    #[serde(default)]
    pub(super) translate: [f64; 3],
    #[serde(default = "one")]
    pub(super) scale: f64,
    pub(super) rotate: Option<RotateFile>,
}

fn yes() -> bool {
    true
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RotateFile {
    pub(super) axis: [f64; 3],
    pub(super) deg: f64,
}

/// The smallest scene file: a camera, one material and one sphere; tests vary it. Its
/// lines are indented, and the tests' expected columns count those spaces.
#[cfg(test)]
pub(super) const MINIMAL: &str = r#"{
        "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 4, "height": 3},
        "materials": {"red": {"color": [1, 0, 0], "kd": 0.8}},
        "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}, "material": "red"}]
    }"#;
