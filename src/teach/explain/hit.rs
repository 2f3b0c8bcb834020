//! The closest hit, shared by the sphere and polygon stages (`--stage sphere`, `--stage
//! polygon`): one intersection test per object, then the nearest hit, its point and its
//! normal (slide 13; the sphere's normal from slide 16, the polygon's from slide 18, made
//! unit), turned to face the ray. Lessons `02-ray-sphere-intersection.md` and `03-ray-polygon-intersection.md` go with it.

use crate::geometry::Shape;
use crate::ground::ray::Ray;
use crate::record::raytree::RayNode;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// One intersection test per object, then the closest hit.
    pub(super) fn intersections(&mut self, node: &RayNode, at: &At<'_>) {
        let Some(d) = node.direction else {
            return;
        };
        let e = node.origin;
        let ray = Ray {
            origin: e,
            direction: d,
        };
        for object in &self.scene.objects {
            let traced = self.kernels.intersect(&object.shape, &ray, f64::INFINITY);
            let name = &object.name;
            match &object.shape {
                Shape::Sphere(s) => self.sphere_test(at, name, &ray, s, traced.map(|h| h.t)),
                Shape::Polygon(p) => self.polygon_test(at, name, &ray, p, traced.map(|h| h.t)),
                Shape::Cylinder(c) => self.cylinder_test(at, name, &ray, c, traced.map(|h| h.t)),
                Shape::Cone(c) => self.cone_test(at, name, &ray, c, traced.map(|h| h.t)),
                Shape::Triangle(t) => self.triangle_test(at, name, &ray, t, traced.map(|h| h.t)),
            }
        }
        let hit = node.hit.as_ref();
        let any_sphere =
            (0..self.scene.objects.len()).any(|i| self.shape_stage(i) == Stage::Sphere);
        let miss_stage = if any_sphere {
            Stage::Sphere
        } else {
            Stage::Polygon
        };
        let stage = hit.map_or(miss_stage, |h| self.shape_stage(h.object_index));
        let Some(h) = hit else {
            let verdict = format!(
                "no object is hit: the ray returns the background {}",
                vec3(self.scene.background)
            );
            let step = self.push(at, stage, None, "the closest hit".to_string(), Vec::new());
            step.verdict = Some(verdict);
            return;
        };
        let point = e + h.t * d;
        let fp = formula("ray.point");
        let mut calcs = vec![calc(
            fp,
            fp.text,
            format!("{} + {}·{}", vec3(e), signed_term(h.t), vec3(d)),
            vec3(point),
            values(point),
        )];
        let moved = (point - h.point).length();
        let note = (moved > 0.0).then(|| {
            format!(
                "the tracer's p is {moved:.1e} from this one (its hit point with a rounding-error bound, addition: pbrt-v4 §6.8)"
            )
        });
        let outward = if h.inside { -h.normal } else { h.normal };
        match &self.scene.objects[h.object_index].shape {
            Shape::Sphere(s) => {
                let n = (h.point - s.center) / s.radius;
                let f = formula("sphere.normal");
                calcs.push(calc(
                    f,
                    f.text,
                    format!(
                        "(({} − {})/{}, ({} − {})/{}, ({} − {})/{})",
                        num(h.point.x),
                        signed_term(s.center.x),
                        signed_term(s.radius),
                        num(h.point.y),
                        signed_term(s.center.y),
                        signed_term(s.radius),
                        num(h.point.z),
                        signed_term(s.center.z),
                        signed_term(s.radius)
                    ),
                    vec3(n),
                    values(n),
                ));
            }
            Shape::Polygon(p) => {
                let np = p.lecture_normal();
                let f = formula("polygon.unit_normal");
                calcs.push(calc(
                    f,
                    f.text,
                    format!("{} / {}", vec3(np), num(np.length())),
                    vec3(outward),
                    values(outward),
                ));
            }
            Shape::Triangle(t) => calcs.extend(super::triangle::triangle_normal_calcs(t, h.point)),
            shape @ (Shape::Cylinder(_) | Shape::Cone(_)) => {
                calcs.extend(super::cylinder::axial_normal_calc(shape, h.point));
            }
        }
        if h.inside {
            let f = formula("hit.facing");
            calcs.push(calc(
                f,
                f.text,
                format!("d · n = {} · {} > 0", vec3(d), vec3(outward)),
                vec3(h.normal),
                values(h.normal),
            ));
        }
        let step = self.push(
            at,
            stage,
            None,
            format!("the closest hit: \"{}\" at t = {}", h.object, num(h.t)),
            calcs,
        );
        step.verdict = Some(if h.inside {
            "hit from inside the object: n is turned to face the ray".to_string()
        } else {
            "hit from outside the object".to_string()
        });
        step.note = note;
    }

    pub(super) fn shape_stage(&self, object: usize) -> Stage {
        match self.scene.objects[object].shape {
            Shape::Sphere(_) => Stage::Sphere,
            Shape::Polygon(_) | Shape::Triangle(_) => Stage::Polygon,
            Shape::Cylinder(_) => Stage::Cylinder,
            Shape::Cone(_) => Stage::Cone,
        }
    }
}
