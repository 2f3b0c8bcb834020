//! The texture stage (`--stage texture`): the hit's texture coordinates and the texel that
//! replaces the surface colour `Cd` before shading (slide 21; the mappings and lookups are
//! this project's additions). Lesson `09-textures.md` goes with it.

use crate::geometry::{Polygon, Shape};
use crate::ground::math::{Color, Vec2};
use crate::record::raytree::{HitNode, RayNode};
use crate::scene::material::Material;
use crate::scene::texture::{ImageTexture, Texture};

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The texture lookup at `node`'s hit: its texture coordinates, then the texel that
    /// becomes `Cd`; or, for a textured material with textures off, the colour used instead.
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
        let mut calcs = match &self.scene.objects[hit.object_index].shape {
            Shape::Sphere(_) => sphere_uv_calcs(hit, uv),
            Shape::Polygon(poly) => vec![polygon_uv_calc(poly, hit, uv)],
            _ => Vec::new(),
        };
        let id = match texture {
            Texture::Checker { even, odd, size } => {
                calcs.push(checker_calc(*even, *odd, *size, hit, uv));
                "texture.checker"
            }
            Texture::Image(image) => {
                calcs.push(image_calc(image, hit, uv));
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

/// A sphere's texture coordinates `uv` from its outward normal at the hit.
///
/// ```text
/// u = φ / 2π,  φ = atan2(nz, nx) in [0, 2π)
/// v = θ / π,   θ = acos(ny)
/// ```
fn sphere_uv_calcs(hit: &HitNode, uv: Vec2) -> Vec<Calc> {
    let n = if hit.inside { -hit.normal } else { hit.normal };
    let phi = n.z.atan2(n.x).rem_euclid(std::f64::consts::TAU);
    let theta = n.y.clamp(-1.0, 1.0).acos();
    let f = formula("texture.sphere_uv");
    vec![
        calc(
            f,
            f.line("u = "),
            format!("φ = atan2({}, {}) = {}", num(n.z), num(n.x), num(phi)),
            num(uv.x),
            vec![uv.x],
        ),
        calc(
            f,
            f.line("v = "),
            format!("θ = acos({}) = {}", num(n.y), num(theta)),
            num(uv.y),
            vec![uv.y],
        ),
    ]
}

/// A polygon's texture coordinates `uv` at the hit: its vertices' own, interpolated, or
/// planar ones along its first edge.
///
/// ```text
/// (u, v) = ((p − p0) · û, (p − p0) · v̂)
/// ```
fn polygon_uv_calc(poly: &Polygon, hit: &HitNode, uv: Vec2) -> Calc {
    let result = format!("({}, {})", num(uv.x), num(uv.y));
    if poly.uvs.is_some() {
        let f = formula("texture.polygon_uv");
        return calc(f, f.text, String::new(), result, vec![uv.x, uv.y]);
    }
    let rel = hit.point - poly.vertices[0];
    let f = formula("texture.planar_uv");
    calc(
        f,
        f.text,
        format!(
            "({} · {}, {} · {})",
            vec3(rel),
            vec3(poly.u_axis),
            vec3(rel),
            vec3(poly.v_axis)
        ),
        result,
        vec![uv.x, uv.y],
    )
}

/// The checker's square at `uv`, and its colour, `even` or `odd`.
///
/// ```text
/// even if (⌊u/size⌋ + ⌊v/size⌋) mod 2 = 0, else odd
/// ```
fn checker_calc(even: Color, odd: Color, size: f64, hit: &HitNode, uv: Vec2) -> Calc {
    let (a, b) = ((uv.x / size).floor(), (uv.y / size).floor());
    let parity = (a + b).rem_euclid(2.0);
    let f = formula("texture.checker");
    calc(
        f,
        f.text,
        format!(
            "⌊{}/{}⌋ + ⌊{}/{}⌋ = {} + {} = {}",
            num(uv.x),
            signed_term(size),
            num(uv.y),
            signed_term(size),
            a,
            b,
            a + b
        ),
        if parity == 0.0 {
            format!("even: Cd = {}", vec3(even))
        } else {
            format!("odd: Cd = {}", vec3(odd))
        },
        values(hit.surface_color),
    )
}

/// The image's texel at `uv`: its column and row, the picture repeated every `size` uv
/// units.
///
/// ```text
/// column = ⌊frac(u/size) · width⌋,  row = ⌊frac(v/size) · height⌋
/// ```
fn image_calc(image: &ImageTexture, hit: &HitNode, uv: Vec2) -> Calc {
    let s = (uv / image.size).fract_gl();
    let column = ((s.x * f64::from(image.width)) as u32).min(image.width - 1);
    let row = ((s.y * f64::from(image.height)) as u32).min(image.height - 1);
    let f = formula("texture.image");
    calc(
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
    )
}
