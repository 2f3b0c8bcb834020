//! The scene file format (JSON) and its checks. Every field is documented in
//! `scenes/README.md`; unknown fields are rejected.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::{Object, Scene};
use crate::camera::Camera;
use crate::effects::{Effect, EffectPlan, Effects};
use crate::error::{Error, Problem, Result};
use crate::geometry::{Polygon, Shape, Sphere};
use crate::light::PointLight;
use crate::material::Material;
use crate::math::{Color, Vec2, Vec3};
use crate::texture::{ImageTexture, Texture};

/// The largest image (width × height) a scene may ask for.
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// The deepest `max_depth` a scene may ask for.
pub const MAX_DEPTH_LIMIT: u32 = 64;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: CameraFile,
    #[serde(default)]
    background: [f64; 3],
    #[serde(default)]
    ambient: [f64; 3],
    #[serde(default = "default_max_depth")]
    max_depth: u32,
    #[serde(default = "default_min_weight")]
    min_weight: f64,
    effects: Option<Vec<Effect>>,
    #[serde(default)]
    lights: Vec<LightFile>,
    #[serde(default)]
    materials: BTreeMap<String, MaterialFile>,
    objects: Vec<ObjectFile>,
}

fn default_max_depth() -> u32 {
    5
}

fn default_min_weight() -> f64 {
    0.001
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    eye: [f64; 3],
    look_at: [f64; 3],
    #[serde(default = "default_up")]
    up: [f64; 3],
    fov_deg: f64,
    width: u32,
    height: u32,
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    position: [f64; 3],
    #[serde(default = "white")]
    color: [f64; 3],
}

fn white() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    #[serde(default = "white")]
    color: [f64; 3],
    #[serde(default)]
    kd: f64,
    #[serde(default)]
    ks: f64,
    #[serde(default)]
    kt: f64,
    #[serde(default = "one")]
    ior: f64,
    #[serde(default = "default_shininess")]
    shininess: f64,
    specular: Option<f64>,
    texture: Option<TextureFile>,
}

fn one() -> f64 {
    1.0
}

fn default_shininess() -> f64 {
    50.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum TextureFile {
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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    name: Option<String>,
    material: String,
    sphere: Option<SphereFile>,
    polygon: Option<PolygonFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    center: [f64; 3],
    radius: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PolygonFile {
    vertices: Vec<[f64; 3]>,
    uv: Option<Vec<[f64; 2]>>,
}

/// Reads and checks the scene file at `path`.
///
/// # Errors
/// [`Error::Read`] if the file cannot be read, [`Error::Syntax`] for malformed JSON,
/// [`Error::Schema`] for JSON that is not a scene (with the JSON path), and
/// [`Error::Invalid`] listing every semantic problem found.
pub fn load(path: &Path) -> Result<Scene> {
    if path.is_dir() {
        return Err(Error::Read {
            path: path.to_path_buf(),
            source: std::io::Error::other("it is a folder, not a scene file"),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses and checks scene JSON; `path` names the file in errors and anchors relative
/// texture paths.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, path: &Path) -> Result<Scene> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let file: SceneFile = match serde_path_to_error::deserialize(&mut deserializer) {
        Ok(file) => file,
        Err(err) => {
            let json_path = err.path().to_string();
            let inner = err.into_inner();
            let (line, column) = (inner.line(), inner.column());
            let message = strip_position(&inner.to_string());
            return Err(if inner.is_syntax() || inner.is_eof() || json_path == "." {
                Error::Syntax {
                    path: path.to_path_buf(),
                    line,
                    column,
                    message,
                }
            } else {
                Error::Schema {
                    path: path.to_path_buf(),
                    line,
                    column,
                    json_path,
                    message,
                }
            });
        }
    };
    if let Err(err) = deserializer.end() {
        return Err(Error::Syntax {
            path: path.to_path_buf(),
            line: err.line(),
            column: err.column(),
            message: strip_position(&err.to_string()),
        });
    }
    build(file, path)
}

/// serde_json appends " at line L column C"; the error reports those itself.
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// Collects problems instead of stopping at the first one.
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn fail(&mut self, json_path: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem {
            json_path: json_path.into(),
            message: message.into(),
        });
    }

    fn finite(&mut self, json_path: &str, values: &[f64]) -> bool {
        let ok = values.iter().all(|v| v.is_finite());
        if !ok {
            self.fail(json_path, format!("{values:?} is not a finite number"));
        }
        ok
    }

    fn non_negative(&mut self, json_path: &str, values: &[f64]) {
        if self.finite(json_path, values) && values.iter().any(|&v| v < 0.0) {
            self.fail(
                json_path,
                format!("{values:?} is negative; expected a value ≥ 0"),
            );
        }
    }
}

fn vec3(v: [f64; 3]) -> Vec3 {
    Vec3::from_array(v)
}

fn build(file: SceneFile, path: &Path) -> Result<Scene> {
    let mut check = Checker {
        problems: Vec::new(),
    };

    // Camera.
    let c = &file.camera;
    check.finite("camera.eye", &c.eye);
    check.finite("camera.look_at", &c.look_at);
    check.finite("camera.up", &c.up);
    if !(c.fov_deg > 0.0 && c.fov_deg < 180.0) {
        check.fail(
            "camera.fov_deg",
            format!("{} is out of range; expected 0 < fov_deg < 180", c.fov_deg),
        );
    }
    if c.width == 0 || c.height == 0 {
        check.fail(
            "camera",
            format!(
                "the image is {}×{}; width and height must be at least 1",
                c.width, c.height
            ),
        );
    } else if u64::from(c.width) * u64::from(c.height) > MAX_PIXELS {
        check.fail(
            "camera",
            format!(
                "the image is {}×{}, more than {MAX_PIXELS} pixels",
                c.width, c.height
            ),
        );
    }
    let camera = Camera::look_at(
        vec3(c.eye),
        vec3(c.look_at),
        vec3(c.up),
        c.fov_deg,
        c.width,
        c.height,
    );
    if camera.is_none() && c.eye != c.look_at {
        check.fail(
            "camera.up",
            format!("{:?} is parallel to the viewing direction", c.up),
        );
    } else if camera.is_none() {
        check.fail(
            "camera.look_at",
            "equals camera.eye: the camera looks nowhere",
        );
    }

    // Global settings.
    check.non_negative("background", &file.background);
    check.non_negative("ambient", &file.ambient);
    if file.max_depth > MAX_DEPTH_LIMIT {
        check.fail(
            "max_depth",
            format!(
                "{} is too deep; expected at most {MAX_DEPTH_LIMIT}",
                file.max_depth
            ),
        );
    }
    if !(0.0..=1.0).contains(&file.min_weight) {
        check.fail(
            "min_weight",
            format!(
                "{} is out of range; expected 0 ≤ min_weight ≤ 1",
                file.min_weight
            ),
        );
    }

    // Lights.
    let mut lights = Vec::new();
    for (i, light) in file.lights.iter().enumerate() {
        check.finite(&format!("lights[{i}].position"), &light.position);
        check.non_negative(&format!("lights[{i}].color"), &light.color);
        lights.push(PointLight {
            position: vec3(light.position),
            color: vec3(light.color),
        });
    }

    // Materials.
    let base = path.parent().unwrap_or(Path::new(""));
    let mut materials = Vec::new();
    let mut material_index = BTreeMap::new();
    for (name, m) in &file.materials {
        let at = |field: &str| format!("materials.{name}.{field}");
        check.non_negative(&at("color"), &m.color);
        check.non_negative(&at("kd"), &[m.kd]);
        check.non_negative(&at("ks"), &[m.ks]);
        check.non_negative(&at("kt"), &[m.kt]);
        check.non_negative(&at("shininess"), &[m.shininess]);
        if let Some(s) = m.specular {
            check.non_negative(&at("specular"), &[s]);
        }
        if !(m.ior > 0.0 && m.ior.is_finite()) {
            check.fail(
                at("ior"),
                format!(
                    "{} is not a valid index of refraction; expected ior > 0",
                    m.ior
                ),
            );
        }
        let texture = m
            .texture
            .as_ref()
            .and_then(|t| build_texture(t, base, &at("texture"), &mut check));
        material_index.insert(name.clone(), materials.len());
        materials.push(Material {
            name: name.clone(),
            color: vec3(m.color),
            kd: m.kd,
            ks: m.ks,
            kt: m.kt,
            ior: m.ior,
            shininess: m.shininess,
            specular: m.specular.unwrap_or(m.ks),
            texture,
        });
    }

    // Objects.
    let mut objects = Vec::new();
    let mut names = BTreeMap::new();
    for (i, o) in file.objects.iter().enumerate() {
        let at = format!("objects[{i}]");
        let shape = match (&o.sphere, &o.polygon) {
            (Some(s), None) => {
                let ok = check.finite(&format!("{at}.sphere.center"), &s.center);
                if !(s.radius > 0.0 && s.radius.is_finite()) {
                    check.fail(
                        format!("{at}.sphere.radius"),
                        format!("{} is not a valid radius; expected radius > 0", s.radius),
                    );
                    None
                } else {
                    ok.then(|| {
                        Shape::Sphere(Sphere {
                            center: vec3(s.center),
                            radius: s.radius,
                        })
                    })
                }
            }
            (None, Some(p)) => {
                let finite = p
                    .vertices
                    .iter()
                    .enumerate()
                    .all(|(k, v)| check.finite(&format!("{at}.polygon.vertices[{k}]"), v));
                let uvs =
                    p.uv.as_ref()
                        .map(|uv| uv.iter().map(|&[u, v]| Vec2::new(u, v)).collect());
                if finite {
                    match Polygon::new(p.vertices.iter().copied().map(vec3).collect(), uvs) {
                        Ok(polygon) => Some(Shape::Polygon(polygon)),
                        Err(why) => {
                            check.fail(format!("{at}.polygon"), why.to_string());
                            None
                        }
                    }
                } else {
                    None
                }
            }
            (Some(_), Some(_)) => {
                check.fail(
                    at.clone(),
                    "has both \"sphere\" and \"polygon\"; an object is one shape",
                );
                None
            }
            (None, None) => {
                check.fail(
                    at.clone(),
                    "has no shape; expected a \"sphere\" or a \"polygon\" field",
                );
                None
            }
        };
        let material = match material_index.get(&o.material) {
            Some(&m) => Some(m),
            None => {
                let known: Vec<&str> = material_index.keys().map(String::as_str).collect();
                check.fail(
                    format!("{at}.material"),
                    format!(
                        "unknown material \"{}\"; the scene defines {known:?}",
                        o.material
                    ),
                );
                None
            }
        };
        let kind = if o.sphere.is_some() {
            "sphere"
        } else {
            "polygon"
        };
        let name = o.name.clone().unwrap_or_else(|| format!("{kind} {i}"));
        if let Some(first) = names.insert(name.clone(), i) {
            check.fail(
                format!("{at}.name"),
                format!("\"{name}\" is already the name of objects[{first}]"),
            );
        }
        if let (Some(shape), Some(material)) = (shape, material) {
            objects.push(Object {
                name,
                shape,
                material,
            });
        }
    }

    if !check.problems.is_empty() {
        return Err(Error::Invalid {
            path: path.to_path_buf(),
            problems: check.problems,
        });
    }
    let camera = camera.ok_or_else(|| Error::Usage("unreachable: camera checked".into()))?;

    // Effects: what the scene lists (or uses), for the materials its objects use.
    let used_materials: Vec<&Material> = materials
        .iter()
        .enumerate()
        .filter(|(m, _)| objects.iter().any(|o| o.material == *m))
        .map(|(_, m)| m)
        .collect();
    let used = Scene::used_effects(&lights, &used_materials);
    let listed = file
        .effects
        .map(|list| list.into_iter().collect::<Effects>());
    let effects = EffectPlan::new(used, listed, Scene::unused_reason);

    Ok(Scene {
        path: Some(path.to_path_buf()),
        camera,
        background: vec3(file.background),
        ambient: vec3(file.ambient),
        max_depth: file.max_depth,
        min_weight: file.min_weight,
        effects,
        lights,
        materials,
        objects,
    })
}

fn build_texture(
    texture: &TextureFile,
    base: &Path,
    at: &str,
    check: &mut Checker,
) -> Option<Texture> {
    match texture {
        TextureFile::Checker { even, odd, size } => {
            check.non_negative(&format!("{at}.checker.even"), even);
            check.non_negative(&format!("{at}.checker.odd"), odd);
            if !(*size > 0.0 && size.is_finite()) {
                check.fail(
                    format!("{at}.checker.size"),
                    format!("{size} is not a valid size; expected size > 0"),
                );
                return None;
            }
            Some(Texture::Checker {
                even: vec3(*even),
                odd: vec3(*odd),
                size: *size,
            })
        }
        TextureFile::Image { path, size } => {
            if !(*size > 0.0 && size.is_finite()) {
                check.fail(
                    format!("{at}.image.size"),
                    format!("{size} is not a valid size; expected size > 0"),
                );
                return None;
            }
            let full = base.join(path);
            match image::open(&full) {
                Ok(img) => {
                    let rgb = img.to_rgb8();
                    let texels = rgb
                        .pixels()
                        .map(|p| Color::new(p[0].into(), p[1].into(), p[2].into()) / 255.0)
                        .collect();
                    Some(Texture::Image(ImageTexture {
                        path: full,
                        width: rgb.width(),
                        height: rgb.height(),
                        texels,
                        size: *size,
                    }))
                }
                Err(err) => {
                    check.fail(
                        format!("{at}.image.path"),
                        format!("cannot load \"{}\": {err}", full.display()),
                    );
                    None
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"{
        "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 4, "height": 3},
        "materials": {"red": {"color": [1, 0, 0], "kd": 0.8}},
        "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}, "material": "red"}]
    }"#;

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
}
