//! From a parsed scene file to the runtime [`Scene`], part by part in the file's order:
//! the camera, the global settings, the lights, the materials (with their textures), the
//! objects (with their shapes), then the effects the scene calls for. Every value is
//! checked as it is built; a part that fails is left out and the building goes on, so
//! that one load reports every problem. A light inside an opaque sphere is a warning.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::check::{
    numbers, Checker, LoadOptions, MAX_COEFFICIENT, MAX_COORDINATE, MAX_DEPTH_LIMIT, MAX_INTENSITY,
    MAX_IOR,
};
use super::file::{
    CameraFile, LightFile, MaterialFile, ObjectFile, PolygonFile, SceneFile, SphereFile,
    TextureFile,
};
use super::{Object, Scene};
use crate::geometry::{Polygon, PolygonError, Shape, Sphere};
use crate::ground::error::Problem;
use crate::ground::math::{Vec2, Vec3};
use crate::scene::camera::Camera;
use crate::scene::effects::{Effect, EffectPlan, Effects};
use crate::scene::light::PointLight;
use crate::scene::material::Material;
use crate::scene::texture::Texture;

/// Checks the parsed file and builds the scene; on failure, every problem found.
pub(super) fn build(
    file: SceneFile,
    path: &Path,
    options: &LoadOptions,
) -> std::result::Result<Scene, Vec<Problem>> {
    let mut check = Checker {
        problems: Vec::new(),
        warnings: Vec::new(),
    };
    let camera = build_camera(&file.camera, options, &mut check);
    check_settings(&file, &mut check);
    let lights = build_lights(&file.lights, &mut check);
    let base = path.parent().unwrap_or(Path::new(""));
    let (materials, material_index) = build_materials(&file.materials, base, options, &mut check);
    let mut meshes = Meshes {
        base,
        triangles: 0,
        files: Vec::new(),
    };
    let objects = build_objects(
        &file.objects,
        &material_index,
        options,
        &mut meshes,
        &mut check,
    );
    warn_unlit(&file, &mut check);
    warn_buried_lights(&lights, &materials, &objects, &mut check);

    let camera = match camera {
        Some(camera) if check.problems.is_empty() => camera,
        _ => return Err(check.problems),
    };
    let effects = plan_effects(&lights, &materials, &objects, file.effects);

    Ok(Scene {
        path: Some(path.to_path_buf()),
        camera,
        background: Vec3::from_array(file.background),
        ambient: Vec3::from_array(file.ambient),
        max_depth: file.max_depth,
        max_rays: file.max_rays_per_pixel,
        min_weight: file.min_weight,
        effects,
        lights,
        materials,
        objects,
        mesh_files: meshes.files,
        warnings: check.warnings,
    })
}

/// The camera, checked: `None` when its fields give no viewing direction (each reason is
/// a problem in `check`). The caller's image size replaces the file's.
fn build_camera(c: &CameraFile, options: &LoadOptions, check: &mut Checker) -> Option<Camera> {
    let eye_ok = check.finite("camera.eye", &c.eye);
    let look_ok = check.finite("camera.look_at", &c.look_at);
    let up_ok = check.finite("camera.up", &c.up);
    if !(c.fov_deg > 0.0 && c.fov_deg < 180.0) {
        check.fail(
            "camera.fov_deg",
            format!(
                "{} is out of range; expected 0 < fov_deg < 180",
                numbers(&[c.fov_deg])
            ),
        );
    }
    let (width, height) = image_size(c, options, check);
    let camera = Camera::look_at(
        Vec3::from_array(c.eye),
        Vec3::from_array(c.look_at),
        Vec3::from_array(c.up),
        c.fov_deg,
        width,
        height,
    );
    // Coordinates too large are already a problem of their own.
    if camera.is_none() && eye_ok && look_ok && up_ok {
        fail_no_view(c, check);
    }
    camera
}

/// The image's width and height (the caller's, or the file's), checked: at least one
/// pixel each way, and at most `--max-pixels` in all when both come from the file.
///
/// ```text
/// pixels = width × height ≤ max_pixels
/// ```
fn image_size(c: &CameraFile, options: &LoadOptions, check: &mut Checker) -> (u32, u32) {
    let width = options.width.unwrap_or(c.width);
    let height = options.height.unwrap_or(c.height);
    if options.width.is_none() && c.width == 0 {
        check.fail("camera.width", "0 pixels wide; expected width ≥ 1");
    }
    if options.height.is_none() && c.height == 0 {
        check.fail("camera.height", "0 pixels high; expected height ≥ 1");
    }
    let pixels = u64::from(width) * u64::from(height);
    if options.width.is_none() && options.height.is_none() && pixels > options.max_pixels {
        check.fail(
            "camera.width",
            format!(
                "the image is {width}×{height} = {pixels} pixels, more than the limit of {}; \
                 make it smaller or pass --max-pixels {pixels}",
                options.max_pixels
            ),
        );
    }
    (width, height)
}

/// Says why finite `eye`, `look_at` and `up` give no camera: the eye looks at itself (or
/// too close to it for a direction), `up` is zero, or `up` is parallel to `look_at − eye`.
fn fail_no_view(c: &CameraFile, check: &mut Checker) {
    // The largest coordinate difference: a length would underflow to 0.
    let apart = (Vec3::from_array(c.look_at) - Vec3::from_array(c.eye))
        .abs()
        .max_element();
    if c.eye == c.look_at {
        check.fail(
            "camera.look_at",
            format!(
                "{} equals camera.eye: the camera looks nowhere",
                numbers(&c.look_at)
            ),
        );
    } else if (Vec3::from_array(c.look_at) - Vec3::from_array(c.eye))
        .try_normalize()
        .is_none()
    {
        check.fail(
            "camera.look_at",
            format!(
                "{} is within {} of camera.eye, too close to give a viewing direction: \
                 the camera looks nowhere; move look_at away from the eye",
                numbers(&c.look_at),
                numbers(&[apart])
            ),
        );
    } else if c.up == [0.0; 3] {
        check.fail(
            "camera.up",
            "is [0, 0, 0]; expected a vector pointing to the top of the image, e.g. [0, 1, 0]",
        );
    } else {
        check.fail(
            "camera.up",
            format!(
                "{} is parallel to the viewing direction look_at − eye; \
                 expected a vector pointing to the top of the image",
                numbers(&c.up)
            ),
        );
    }
}

/// Checks the global settings: the background and ambient colours, `max_depth`,
/// `min_weight` and the ray budget of a pixel.
fn check_settings(file: &SceneFile, check: &mut Checker) {
    check.non_negative("background", &file.background, MAX_INTENSITY);
    check.non_negative("ambient", &file.ambient, MAX_INTENSITY);
    if !(1..=MAX_DEPTH_LIMIT).contains(&file.max_depth) {
        check.fail(
            "max_depth",
            format!(
                "{} is out of range; expected 1 ≤ max_depth ≤ {MAX_DEPTH_LIMIT}",
                file.max_depth
            ),
        );
    }
    if !(0.0..=1.0).contains(&file.min_weight) {
        check.fail(
            "min_weight",
            format!(
                "{} is out of range; expected 0 ≤ min_weight ≤ 1",
                numbers(&[file.min_weight])
            ),
        );
    }

    if file.max_rays_per_pixel == 0 {
        check.fail(
            "max_rays_per_pixel",
            "0 rays per pixel; expected at least 1 (the default is 1000000)",
        );
    }
}

/// The point lights, each position and colour checked.
fn build_lights(lights: &[LightFile], check: &mut Checker) -> Vec<PointLight> {
    let mut built = Vec::new();
    for (i, light) in lights.iter().enumerate() {
        check.finite(&format!("lights[{i}].position"), &light.position);
        check.non_negative(&format!("lights[{i}].color"), &light.color, MAX_INTENSITY);
        built.push(PointLight {
            position: Vec3::from_array(light.position),
            color: Vec3::from_array(light.color),
        });
    }
    built
}

/// The materials in the file's (alphabetical) order, with their textures, and the index
/// of each by name; the image textures share one limit on their texels.
fn build_materials(
    materials: &BTreeMap<String, MaterialFile>,
    base: &Path,
    options: &LoadOptions,
    check: &mut Checker,
) -> (Vec<Material>, BTreeMap<String, usize>) {
    let mut built = Vec::new();
    let mut index = BTreeMap::new();
    let mut texels_used = 0;
    for (name, m) in materials {
        let texels = (&mut texels_used, options.max_texture_pixels);
        let material = build_material(name, m, base, check, texels);
        index.insert(name.clone(), built.len());
        built.push(material);
    }
    (built, index)
}

/// The material `name`, checked, with its texture (relative paths from `base`).
fn build_material(
    name: &str,
    m: &MaterialFile,
    base: &Path,
    check: &mut Checker,
    texels: (&mut u64, u64),
) -> Material {
    let at = |field: &str| format!("materials.{name}.{field}");
    check.surface_color(&at("color"), &m.color);
    check_coefficients(name, m, check);
    let texture = m
        .texture
        .as_ref()
        .and_then(|t| build_texture(t, base, &at("texture"), check, texels));
    Material {
        name: name.to_string(),
        color: Vec3::from_array(m.color),
        kd: m.kd,
        ks: m.ks,
        kt: m.kt,
        ior: m.ior,
        shininess: m.shininess,
        specular: m.specular.unwrap_or(m.ks),
        texture,
    }
}

/// Checks the material's coefficients, its shininess, its specular coefficient and its
/// index of refraction; a surface that gives back more light than it receives is a
/// warning.
///
/// ```text
/// kd + ks + kt ≤ 1,  1/MAX_IOR ≤ ior ≤ MAX_IOR
/// ```
fn check_coefficients(name: &str, m: &MaterialFile, check: &mut Checker) {
    let at = |field: &str| format!("materials.{name}.{field}");
    let kd = check.non_negative(&at("kd"), &[m.kd], MAX_COEFFICIENT);
    let ks = check.non_negative(&at("ks"), &[m.ks], MAX_COEFFICIENT);
    let kt = check.non_negative(&at("kt"), &[m.kt], MAX_COEFFICIENT);
    if kd && ks && kt && m.kd + m.ks + m.kt > 1.0 {
        check.warn(
            format!("materials.{name}"),
            format!(
                "kd + ks + kt = {} + {} + {} = {} is more than 1: the surface gives back \
                 more light than it receives",
                numbers(&[m.kd]),
                numbers(&[m.ks]),
                numbers(&[m.kt]),
                numbers(&[m.kd + m.ks + m.kt])
            ),
        );
    }
    check.non_negative(&at("shininess"), &[m.shininess], MAX_COORDINATE);
    if let Some(s) = m.specular {
        check.non_negative(&at("specular"), &[s], MAX_COEFFICIENT);
    }
    if !(m.ior >= 1.0 / MAX_IOR && m.ior <= MAX_IOR) {
        check.fail(
            at("ior"),
            format!(
                "{} is not a valid index of refraction; expected ior > 0, from {} to {MAX_IOR} (1 for air, 1.5 for glass)",
                numbers(&[m.ior]),
                numbers(&[1.0 / MAX_IOR])
            ),
        );
    }
}

/// What the meshes have used so far while the objects are built: the folder their paths
/// are relative to, their triangles (against the scene's limit) and the OBJ files read,
/// each with its object's JSON path.
struct Meshes<'a> {
    base: &'a Path,
    triangles: u64,
    files: Vec<(PathBuf, String)>,
}

/// The objects, each with its shape, its material and a name of its own; a mesh becomes
/// one object per triangle, named `name/k`. An object with an unknown material is left
/// out.
fn build_objects(
    objects: &[ObjectFile],
    material_index: &BTreeMap<String, usize>,
    options: &LoadOptions,
    meshes: &mut Meshes<'_>,
    check: &mut Checker,
) -> Vec<Object> {
    let mut built = Vec::new();
    let mut names = BTreeMap::new();
    for (i, o) in objects.iter().enumerate() {
        let at = format!("objects[{i}]");
        let fields = o.shape_fields();
        let shapes = build_shapes(o, &fields, &at, options, meshes, check);
        let material = find_material(&o.material, material_index, &at, check);
        let kind = fields.first().copied().unwrap_or("object");
        let name = o.name.clone().unwrap_or_else(|| format!("{kind} {i}"));
        if let Some(first) = names.insert(name.clone(), i) {
            check.fail(
                format!("{at}.name"),
                format!("\"{name}\" is already the name of objects[{first}]; names must differ"),
            );
        }
        if let Some(material) = material {
            let many = o.mesh.is_some();
            for (k, shape) in shapes.into_iter().enumerate() {
                built.push(Object {
                    name: if many {
                        format!("{name}/{k}")
                    } else {
                        name.clone()
                    },
                    shape,
                    material,
                });
            }
        }
    }
    built
}

/// The shapes of the object at `at`, whose shape fields are `fields`: one, or a mesh's
/// triangles; none when it has no shape field or more than one.
fn build_shapes(
    o: &ObjectFile,
    fields: &[&str],
    at: &str,
    options: &LoadOptions,
    meshes: &mut Meshes<'_>,
    check: &mut Checker,
) -> Vec<Shape> {
    match fields {
        [] => {
            check.fail(
                at,
                "has no shape; expected a \"sphere\", \"polygon\", \"triangle\", \
                 \"cylinder\", \"cone\" or \"mesh\" field",
            );
            Vec::new()
        }
        [_] => {
            if let Some(s) = &o.sphere {
                build_sphere(s, at, check).into_iter().collect()
            } else if let Some(p) = &o.polygon {
                build_polygon(p, at, options, check).into_iter().collect()
            } else if let Some(m) = &o.mesh {
                meshes
                    .files
                    .push((meshes.base.join(&m.obj), at.to_string()));
                let triangles = &mut meshes.triangles;
                super::mesh::build_mesh(m, meshes.base, at, options, triangles, check)
            } else {
                super::shapes::build_other(o, at, check)
                    .into_iter()
                    .collect()
            }
        }
        [first, second, ..] => {
            check.fail(
                format!("{at}.{second}"),
                format!(
                    "an object has one shape, and this one also has a \"{first}\"; \
                     make them two objects"
                ),
            );
            Vec::new()
        }
    }
}

/// The index of the material an object names, or a problem at `at.material` with the
/// closest known name (or the list of them).
fn find_material(
    material: &str,
    material_index: &BTreeMap<String, usize>,
    at: &str,
    check: &mut Checker,
) -> Option<usize> {
    if let Some(&m) = material_index.get(material) {
        return Some(m);
    }
    let known = material_index.keys().map(String::as_str);
    let message = match crate::ground::error::closest(material, known) {
        Some(best) => format!("unknown material \"{material}\", did you mean \"{best}\"?"),
        None => {
            let known: Vec<&str> = material_index.keys().map(String::as_str).collect();
            format!("unknown material \"{material}\"; the scene defines {known:?}")
        }
    };
    check.fail(format!("{at}.material"), message);
    None
}

/// A scene that can only render its background (no objects), or only black (no light
/// of any kind), says so.
fn warn_unlit(file: &SceneFile, check: &mut Checker) {
    if file.objects.is_empty() {
        check.warn(
            "objects",
            "the scene has no objects: every viewing ray misses and the image is the background",
        );
    } else if file.lights.is_empty() && file.ambient == [0.0; 3] {
        // Located at the objects, which every scene has (the lights may be left out).
        check.warn(
            "objects",
            "there are no lights and no ambient light: every object is black; add a light \
             or an ambient colour",
        );
    }
}

/// A warning for each light inside an opaque sphere: it lights nothing outside it.
///
/// ```text
/// inside: |light − center| < radius,  opaque: kt = 0
/// ```
fn warn_buried_lights(
    lights: &[PointLight],
    materials: &[Material],
    objects: &[Object],
    check: &mut Checker,
) {
    for (i, light) in lights.iter().enumerate() {
        for object in objects {
            if let Shape::Sphere(s) = &object.shape {
                let opaque = materials.get(object.material).is_some_and(|m| m.kt == 0.0);
                if opaque && (light.position - s.center).length() < s.radius {
                    check.warn(
                        format!("lights[{i}].position"),
                        format!(
                            "the light is inside \"{}\", which is opaque (kt = 0): \
                             it lights nothing outside it",
                            object.name
                        ),
                    );
                }
            }
        }
    }
}

/// The effects simulated: what the scene lists (or else uses), for the lights and the
/// materials its objects use, each effect that is off with its reason.
fn plan_effects(
    lights: &[PointLight],
    materials: &[Material],
    objects: &[Object],
    listed: Option<Vec<Effect>>,
) -> EffectPlan {
    let used_materials: Vec<&Material> = materials
        .iter()
        .enumerate()
        .filter(|(m, _)| objects.iter().any(|o| o.material == *m))
        .map(|(_, m)| m)
        .collect();
    let used = Scene::used_effects(lights, &used_materials);
    let listed = listed.map(|list| list.into_iter().collect::<Effects>());
    EffectPlan::new(used, listed, Scene::unused_reason)
}

fn build_sphere(s: &SphereFile, at: &str, check: &mut Checker) -> Option<Shape> {
    let center_ok = check.finite(&format!("{at}.sphere.center"), &s.center);
    if !(s.radius > 0.0 && s.radius.is_finite() && s.radius <= MAX_COORDINATE) {
        check.fail(
            format!("{at}.sphere.radius"),
            format!(
                "{} is not a valid radius; expected 0 < radius ≤ {MAX_COORDINATE:e}",
                numbers(&[s.radius])
            ),
        );
        return None;
    }
    center_ok.then(|| {
        Shape::Sphere(Sphere {
            center: Vec3::from_array(s.center),
            radius: s.radius,
        })
    })
}

fn build_polygon(
    p: &PolygonFile,
    at: &str,
    options: &LoadOptions,
    check: &mut Checker,
) -> Option<Shape> {
    let count = p.vertices.len() as u64;
    if count > options.max_polygon_vertices {
        check.fail(
            format!("{at}.polygon.vertices"),
            format!(
                "{count} vertices, more than the limit of {}; pass --max-polygon-vertices {count} to allow it",
                options.max_polygon_vertices
            ),
        );
        return None;
    }
    let mut finite = true;
    for (k, v) in p.vertices.iter().enumerate() {
        finite &= check.finite(&format!("{at}.polygon.vertices[{k}]"), v);
    }
    if let Some(uv) = &p.uv {
        for (k, v) in uv.iter().enumerate() {
            finite &= check.finite(&format!("{at}.polygon.uv[{k}]"), v);
        }
    }
    if !finite {
        return None;
    }
    let uvs =
        p.uv.as_ref()
            .map(|uv| uv.iter().map(|&[u, v]| Vec2::new(u, v)).collect());
    let vertices: Vec<Vec3> = p.vertices.iter().copied().map(Vec3::from_array).collect();
    let polygon = if p.concave {
        Polygon::with_concave(vertices, uvs)
    } else {
        Polygon::new(vertices, uvs)
    };
    match polygon {
        Ok(polygon) => Some(Shape::Polygon(polygon)),
        Err(why) => {
            check.fail(
                polygon_error_at(at, &why),
                format!("{why}{}", polygon_hint(&why)),
            );
            None
        }
    }
}

/// The JSON path a polygon's error is about: the vertex at fault, the `uv` list, or the
/// vertices as a whole.
fn polygon_error_at(at: &str, why: &PolygonError) -> String {
    match *why {
        PolygonError::RepeatedVertex { index: k, .. }
        | PolygonError::NotConvex(k)
        | PolygonError::NotPlanar { index: k, .. } => {
            format!("{at}.polygon.vertices[{k}]")
        }
        PolygonError::UvCount { .. } => format!("{at}.polygon.uv"),
        PolygonError::EdgesCross { second: k, .. } => {
            format!("{at}.polygon.vertices[{k}]")
        }
        PolygonError::UvOnConcave => format!("{at}.polygon.uv"),
        PolygonError::TooFewVertices(_)
        | PolygonError::Degenerate
        | PolygonError::SelfIntersecting => {
            format!("{at}.polygon.vertices")
        }
    }
}

/// The advice added after a polygon's error (it starts with `; `) where the error alone
/// does not say what to do; empty otherwise.
fn polygon_hint(why: &PolygonError) -> &'static str {
    match why {
        PolygonError::NotConvex(_) => {
            "; list the vertices in order around a convex outline, or mark the polygon \"concave\": true"
        }
        PolygonError::SelfIntersecting => "; list the vertices in order around the outline",
        PolygonError::Degenerate | PolygonError::RepeatedVertex { .. } => {
            "; a polygon needs at least 3 distinct vertices that are not on one line"
        }
        _ => "",
    }
}

fn build_texture(
    texture: &TextureFile,
    base: &Path,
    at: &str,
    check: &mut Checker,
    (texels_used, texel_limit): (&mut u64, u64),
) -> Option<Texture> {
    match texture {
        TextureFile::Checker { even, odd, size } => {
            check.surface_color(&format!("{at}.checker.even"), even);
            check.surface_color(&format!("{at}.checker.odd"), odd);
            if !(*size > 0.0 && size.is_finite() && *size <= MAX_COORDINATE) {
                check.fail(
                    format!("{at}.checker.size"),
                    format!(
                        "{} is not a valid size; expected size > 0",
                        numbers(&[*size])
                    ),
                );
                return None;
            }
            Some(Texture::Checker {
                even: Vec3::from_array(*even),
                odd: Vec3::from_array(*odd),
                size: *size,
            })
        }
        TextureFile::Image { path, size } => {
            if !(*size > 0.0 && size.is_finite() && *size <= MAX_COORDINATE) {
                check.fail(
                    format!("{at}.image.size"),
                    format!(
                        "{} is not a valid size; expected size > 0",
                        numbers(&[*size])
                    ),
                );
                return None;
            }
            let full = base.join(path);
            let limit = (texels_used, texel_limit);
            match super::image::load_image_texture(&full, path, *size, limit) {
                Ok(image) => Some(Texture::Image(image)),
                Err(why) => {
                    check.fail(format!("{at}.image.path"), why);
                    None
                }
            }
        }
    }
}
