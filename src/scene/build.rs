//! From a parsed scene file to the runtime [`Scene`], part by part in the file's order:
//! the camera, the global settings, the lights, the materials (with their textures), the
//! objects (with their shapes), then the effects the scene calls for. Every value is
//! checked as it is built; a part that fails is left out and the building goes on, so
//! that one load reports every problem. A light inside an opaque sphere is a warning.

use std::collections::BTreeMap;
use std::path::Path;

use super::check::{
    numbers, Checker, LoadOptions, MAX_COEFFICIENT, MAX_COORDINATE, MAX_DEPTH_LIMIT, MAX_INTENSITY,
    MAX_IOR,
};
use super::file::{PolygonFile, SceneFile, SphereFile, TextureFile};
use super::{Object, Scene};
use crate::geometry::{Polygon, PolygonError, Shape, Sphere};
use crate::ground::error::Problem;
use crate::ground::math::{Vec2, Vec3};
use crate::scene::camera::Camera;
use crate::scene::effects::{EffectPlan, Effects};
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

    // Camera.
    let c = &file.camera;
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
    let camera = Camera::look_at(
        Vec3::from_array(c.eye),
        Vec3::from_array(c.look_at),
        Vec3::from_array(c.up),
        c.fov_deg,
        width,
        height,
    );
    if camera.is_none() && eye_ok && look_ok && up_ok {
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

    // Global settings.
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

    // Lights.
    let mut lights = Vec::new();
    for (i, light) in file.lights.iter().enumerate() {
        check.finite(&format!("lights[{i}].position"), &light.position);
        check.non_negative(&format!("lights[{i}].color"), &light.color, MAX_INTENSITY);
        lights.push(PointLight {
            position: Vec3::from_array(light.position),
            color: Vec3::from_array(light.color),
        });
    }

    // Materials.
    let base = path.parent().unwrap_or(Path::new(""));
    let mut materials = Vec::new();
    let mut material_index = BTreeMap::new();
    let mut texels_used = 0;
    for (name, m) in &file.materials {
        let at = |field: &str| format!("materials.{name}.{field}");
        check.surface_color(&at("color"), &m.color);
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
        let texture = m.texture.as_ref().and_then(|t| {
            let texels = (&mut texels_used, options.max_texture_pixels);
            build_texture(t, base, &at("texture"), &mut check, texels)
        });
        material_index.insert(name.clone(), materials.len());
        materials.push(Material {
            name: name.clone(),
            color: Vec3::from_array(m.color),
            kd: m.kd,
            ks: m.ks,
            kt: m.kt,
            ior: m.ior,
            shininess: m.shininess,
            specular: m.specular.unwrap_or(m.ks),
            texture,
        });
    }

    // Objects; a mesh becomes one object per triangle.
    let mut objects = Vec::new();
    let mut names = BTreeMap::new();
    let mut triangles = 0_u64;
    let mut mesh_files = Vec::new();
    for (i, o) in file.objects.iter().enumerate() {
        let at = format!("objects[{i}]");
        let fields = o.shape_fields();
        let shapes = match fields.as_slice() {
            [] => {
                check.fail(
                    at.clone(),
                    "has no shape; expected a \"sphere\", \"polygon\", \"triangle\", \
                     \"cylinder\", \"cone\" or \"mesh\" field",
                );
                Vec::new()
            }
            [_] => {
                if let Some(s) = &o.sphere {
                    build_sphere(s, &at, &mut check).into_iter().collect()
                } else if let Some(p) = &o.polygon {
                    build_polygon(p, &at, options, &mut check)
                        .into_iter()
                        .collect()
                } else if let Some(m) = &o.mesh {
                    mesh_files.push((base.join(&m.obj), at.clone()));
                    super::mesh::build_mesh(m, base, &at, options, &mut triangles, &mut check)
                } else {
                    super::shapes::build_other(o, &at, &mut check)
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
        };
        let material = match material_index.get(&o.material) {
            Some(&m) => Some(m),
            None => {
                let known = material_index.keys().map(String::as_str);
                let message = match crate::ground::error::closest(&o.material, known) {
                    Some(best) => format!(
                        "unknown material \"{}\", did you mean \"{best}\"?",
                        o.material
                    ),
                    None => {
                        let known: Vec<&str> = material_index.keys().map(String::as_str).collect();
                        format!(
                            "unknown material \"{}\"; the scene defines {known:?}",
                            o.material
                        )
                    }
                };
                check.fail(format!("{at}.material"), message);
                None
            }
        };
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
                objects.push(Object {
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

    // A scene that can only render black, or only its background, says so.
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

    // A light inside an opaque sphere lights nothing outside it.
    for (i, light) in lights.iter().enumerate() {
        for object in &objects {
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

    let camera = match camera {
        Some(camera) if check.problems.is_empty() => camera,
        _ => return Err(check.problems),
    };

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
        background: Vec3::from_array(file.background),
        ambient: Vec3::from_array(file.ambient),
        max_depth: file.max_depth,
        max_rays: file.max_rays_per_pixel,
        min_weight: file.min_weight,
        effects,
        lights,
        materials,
        objects,
        mesh_files,
        warnings: check.warnings,
    })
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
            let vertex = match why {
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
            };
            let hint = match why {
                PolygonError::NotConvex(_) => {
                    "; list the vertices in order around a convex outline, or mark the polygon \"concave\": true"
                }
                PolygonError::SelfIntersecting => {
                    "; list the vertices in order around the outline"
                }
                PolygonError::Degenerate | PolygonError::RepeatedVertex { .. } => {
                    "; a polygon needs at least 3 distinct vertices that are not on one line"
                }
                _ => "",
            };
            check.fail(vertex, format!("{why}{hint}"));
            None
        }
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
