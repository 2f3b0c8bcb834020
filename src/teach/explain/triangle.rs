//! Triangles (`--stage polygon`): the lecture's polygon test with three vertices, and, on a
//! smooth triangle's hit, Phong's interpolated shading normal beside the geometric one.

use crate::geometry::triangle::{smooth_normal, Triangle};
use crate::geometry::Polygon;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;

use super::format::{num, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};

impl Walker<'_> {
    pub(super) fn triangle_test(
        &mut self,
        at: &At<'_>,
        name: &str,
        ray: &Ray,
        triangle: &Triangle,
        traced: Option<f64>,
    ) {
        // The lecture's test of a polygon with three vertices, titled as a triangle's.
        let Ok(polygon) = Polygon::new(triangle.vertices.to_vec(), None) else {
            return;
        };
        self.polygon_test(at, name, ray, &polygon, traced);
        if let Some(step) = self.steps.last_mut() {
            step.title = format!("ray-triangle test with \"{name}\" (the edge test)");
        }
    }
}

/// The normals of a triangle's hit at `p`: the geometric one, and the interpolated one that
/// shading uses when the triangle has vertex normals.
pub(super) fn triangle_normal_calcs(triangle: &Triangle, p: Vec3) -> Vec<Calc> {
    let np = triangle.lecture_normal();
    let f = formula("polygon.unit_normal");
    let mut calcs = vec![calc(
        f,
        f.text,
        format!("{} / {}", vec3(np), num(np.length())),
        vec3(triangle.normal),
        values(triangle.normal),
    )];
    if let Some(normals) = &triangle.normals {
        let b = triangle.barycentric(p);
        let ns = smooth_normal(triangle, b);
        let fs = formula("triangle.smooth_normal");
        calcs.push(calc(
            fs,
            fs.text,
            format!(
                "b = ({}, {}, {}); normalize({}·{} + {}·{} + {}·{})",
                num(b[0]),
                num(b[1]),
                num(b[2]),
                num(b[0]),
                vec3(normals[0]),
                num(b[1]),
                vec3(normals[1]),
                num(b[2]),
                vec3(normals[2])
            ),
            vec3(ns),
            values(ns),
        ));
    }
    calcs
}

/// When a smooth triangle is shaded with its flat normal instead of the interpolated one,
/// why: the interpolated normal at `p`, turned to the ray's side, still faces away from the
/// ray `d` (its vertex normals bend it past the surface), so the tracer uses the geometric
/// normal; `None` when the interpolated normal `shading` (the tree's) was used.
///
/// ```text
/// ns · d ≥ 0 with ns turned to face the ray:  n = the flat normal, facing the ray
/// ```
pub(super) fn flat_fallback(
    triangle: &Triangle,
    p: Vec3,
    d: Vec3,
    shading: Vec3,
) -> Option<String> {
    triangle.normals.as_ref()?;
    let ns = smooth_normal(triangle, triangle.barycentric(p));
    let inside = triangle.normal.dot(d) > 0.0;
    let (flat, turned) = if inside {
        (-triangle.normal, -ns)
    } else {
        (triangle.normal, ns)
    };
    let used_flat = (shading - flat).length() < 1e-12 && (turned - flat).length() > 1e-12;
    used_flat.then(|| {
        format!(
            "the interpolated normal {} does not face the ray (ns · d ≥ 0 once turned to the ray's \
             side): shading uses the flat normal {} instead (addition: the vertex normals bend \
             the surface past the ray here)",
            vec3(turned),
            vec3(flat)
        )
    })
}
