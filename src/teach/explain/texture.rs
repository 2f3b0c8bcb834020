//! The texture stage (`--stage texture`): the hit's texture coordinates and the texel that
//! replaces the surface colour `Cd` before shading (slide 21; the mappings and lookups are
//! this project's additions). Lesson `09-textures.md` goes with it.

use crate::geometry::Shape;
use crate::record::raytree::RayNode;
use crate::scene::material::Material;
use crate::scene::texture::Texture;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    pub(super) fn texture(&mut self, node: &RayNode, at: &At<'_>, material: &Material) {
        let Some(hit) = &node.hit else { return };
        let (Some(texture), Some(uv)) = (&material.texture, hit.uv) else {
            if material.texture.is_some() {
                let step = self.push(at, Stage::Texture, None, "texture".to_string(), Vec::new());
                step.verdict = Some(format!(
                    "textures are off: the material's colour Cd = {} is used",
                    vec3(hit.surface_color)
                ));
            }
            return;
        };
        let mut calcs = Vec::new();
        if let Shape::Sphere(_) = self.scene.objects[hit.object_index].shape {
            let n = if hit.inside { -hit.normal } else { hit.normal };
            let phi = n.z.atan2(n.x).rem_euclid(std::f64::consts::TAU);
            let theta = n.y.clamp(-1.0, 1.0).acos();
            let f = formula("texture.sphere_uv");
            calcs.push(calc(
                f,
                f.line("u = "),
                format!("φ = atan2({}, {}) = {}", num(n.z), num(n.x), num(phi)),
                num(uv.x),
                vec![uv.x],
            ));
            calcs.push(calc(
                f,
                f.line("v = "),
                format!("θ = acos({}) = {}", num(n.y), num(theta)),
                num(uv.y),
                vec![uv.y],
            ));
        } else if let Shape::Polygon(poly) = &self.scene.objects[hit.object_index].shape {
            if poly.uvs.is_some() {
                let f = formula("texture.polygon_uv");
                calcs.push(calc(
                    f,
                    f.text,
                    String::new(),
                    format!("({}, {})", num(uv.x), num(uv.y)),
                    vec![uv.x, uv.y],
                ));
            } else {
                let rel = hit.point - poly.vertices[0];
                let f = formula("texture.planar_uv");
                calcs.push(calc(
                    f,
                    f.text,
                    format!(
                        "({} · {}, {} · {})",
                        vec3(rel),
                        vec3(poly.u_axis),
                        vec3(rel),
                        vec3(poly.v_axis)
                    ),
                    format!("({}, {})", num(uv.x), num(uv.y)),
                    vec![uv.x, uv.y],
                ));
            }
        }
        let id = match texture {
            Texture::Checker { even, odd, size } => {
                let (a, b) = ((uv.x / size).floor(), (uv.y / size).floor());
                let parity = (a + b).rem_euclid(2.0);
                let f = formula("texture.checker");
                calcs.push(calc(
                    f,
                    f.text,
                    format!(
                        "⌊{}/{}⌋ + ⌊{}/{}⌋ = {} + {} = {}",
                        num(uv.x),
                        signed_term(*size),
                        num(uv.y),
                        signed_term(*size),
                        a,
                        b,
                        a + b
                    ),
                    if parity == 0.0 {
                        format!("even: Cd = {}", vec3(*even))
                    } else {
                        format!("odd: Cd = {}", vec3(*odd))
                    },
                    values(hit.surface_color),
                ));
                "texture.checker"
            }
            Texture::Image(image) => {
                let s = (uv / image.size).fract_gl();
                let column = ((s.x * f64::from(image.width)) as u32).min(image.width - 1);
                let row = ((s.y * f64::from(image.height)) as u32).min(image.height - 1);
                let f = formula("texture.image");
                calcs.push(calc(
                    f,
                    f.text,
                    format!(
                        "⌊{} · {}⌋, ⌊{} · {}⌋",
                        num(s.x),
                        image.width,
                        num(s.y),
                        image.height
                    ),
                    format!(
                        "column {column}, row {row}: Cd = {}",
                        vec3(hit.surface_color)
                    ),
                    values(hit.surface_color),
                ));
                "texture.image"
            }
        };
        let step = self.push(
            at,
            Stage::Texture,
            Some(formula(id)),
            format!("the texture of \"{}\"", hit.object),
            calcs,
        );
        step.verdict = Some("the texel replaces the surface colour Cd before shading".to_string());
    }
}
