//! The closest hit, shared by the sphere and polygon stages (`--stage sphere`, `--stage
//! polygon`): one intersection test per object, then the nearest hit, its point and its
//! normal (slide 13; the sphere's normal from slide 16, the polygon's from slide 18, made
//! unit), turned to face the ray. Lessons `02-ray-sphere-intersection.md` and `03-ray-polygon-intersection.md` go with it.

use crate::geometry::{Shape, Sphere};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::record::raytree::{HitNode, RayNode};

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// One intersection test per object, then the closest hit.
    pub(super) fn intersections(&mut self, node: &RayNode, at: &At<'_>) {
        let Some(d) = node.direction else {
            return;
        };
        let ray = Ray {
            origin: node.origin,
            direction: d,
        };
        self.test_each_object(at, &ray);
        let hit = node.hit.as_ref();
        let stage = self.closest_hit_stage(hit);
        let Some(h) = hit else {
            let verdict = format!(
                "no object is hit: the ray returns the background {}",
                vec3(self.scene.background)
            );
            let step = self.push(at, stage, None, "the closest hit".to_string(), Vec::new());
            step.verdict = Some(verdict);
            return;
        };
        self.closest_hit(at, stage, &ray, h);
    }

    /// The test of `ray` with each object, in the stage of its shape; with
    /// `listed_misses`, the objects missed past that many are counted in one step.
    fn test_each_object(&mut self, at: &At<'_>, ray: &Ray) {
        let (mut folded, mut listed, mut written) = (0usize, 0usize, 0usize);
        for object in &self.scene.objects {
            let traced = self.kernels.intersect(&object.shape, ray, f64::INFINITY);
            if traced.is_none() {
                if self.listed_misses.is_some_and(|most| listed >= most) {
                    folded += 1;
                    continue;
                }
                listed += 1;
            }
            written += 1;
            let name = &object.name;
            match &object.shape {
                Shape::Sphere(s) => self.sphere_test(at, name, ray, s, traced.map(|h| h.t)),
                Shape::Polygon(p) => self.polygon_test(at, name, ray, p, traced.map(|h| h.t)),
                Shape::Cylinder(c) => self.cylinder_test(at, name, ray, c, traced.map(|h| h.t)),
                Shape::Cone(c) => self.cone_test(at, name, ray, c, traced.map(|h| h.t)),
                Shape::Triangle(t) => self.triangle_test(at, name, ray, t, traced.map(|h| h.t)),
            }
        }
        if folded > 0 {
            let stage = self.closest_hit_stage(None);
            let noun = if written > 0 {
                "other objects"
            } else {
                "objects"
            };
            let objects = if folded == 1 {
                noun.trim_end_matches('s')
            } else {
                noun
            };
            let step = self.push(
                at,
                stage,
                None,
                format!("{folded} {objects} missed"),
                Vec::new(),
            );
            step.verdict = Some(
                "their tests are folded: the ray meets none of them (each test is listed on demand)"
                    .to_string(),
            );
        }
    }

    /// The stage of the closest hit's step: the hit object's; for a miss, the first of the
    /// sphere, polygon, cylinder and cone stages that the scene's objects are in (the
    /// polygon stage for a scene without objects).
    fn closest_hit_stage(&self, hit: Option<&HitNode>) -> Stage {
        let has =
            |stage: Stage| (0..self.scene.objects.len()).any(|i| self.shape_stage(i) == stage);
        let miss_stage = [Stage::Sphere, Stage::Polygon, Stage::Cylinder, Stage::Cone]
            .into_iter()
            .find(|&stage| has(stage))
            .unwrap_or(Stage::Polygon);
        hit.map_or(miss_stage, |h| self.shape_stage(h.object_index))
    }

    /// The closest hit `h` of `ray`: its point, its normal, and the normal turned to face
    /// the ray when the ray is inside the object.
    fn closest_hit(&mut self, at: &At<'_>, stage: Stage, ray: &Ray, h: &HitNode) {
        let (e, d) = (ray.origin, ray.direction);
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
        let shape = &self.scene.objects[h.object_index].shape;
        calcs.extend(normal_calcs(shape, h.point, outward));
        let fallback = match shape {
            Shape::Triangle(t) => super::triangle::flat_fallback(t, h.point, d, h.normal),
            _ => None,
        };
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
        step.note = match (note, fallback) {
            (Some(a), Some(b)) => Some(format!("{a}; {b}")),
            (a, b) => a.or(b),
        };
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

/// The outward normal of `shape` at the hit point `p` (`outward`, as the tracer found it),
/// by the shape's own formula.
fn normal_calcs(shape: &Shape, p: Vec3, outward: Vec3) -> Vec<Calc> {
    match shape {
        Shape::Sphere(s) => vec![sphere_normal_calc(s, p)],
        Shape::Polygon(poly) => {
            let np = poly.lecture_normal();
            let f = formula("polygon.unit_normal");
            vec![calc(
                f,
                f.text,
                format!("{} / {}", vec3(np), num(np.length())),
                vec3(outward),
                values(outward),
            )]
        }
        Shape::Triangle(t) => super::triangle::triangle_normal_calcs(t, p),
        shape @ (Shape::Cylinder(_) | Shape::Cone(_)) => {
            super::cylinder::axial_normal_calc(shape, p)
                .into_iter()
                .collect()
        }
    }
}

/// The sphere's normal at `p`, in the slide's components.
///
/// ```text
/// n = ((xi − xc)/R, (yi − yc)/R, (zi − zc)/R)
/// ```
fn sphere_normal_calc(s: &Sphere, p: Vec3) -> Calc {
    let n = (p - s.center) / s.radius;
    let f = formula("sphere.normal");
    calc(
        f,
        f.text,
        format!(
            "(({} − {})/{}, ({} − {})/{}, ({} − {})/{})",
            num(p.x),
            signed_term(s.center.x),
            signed_term(s.radius),
            num(p.y),
            signed_term(s.center.y),
            signed_term(s.radius),
            num(p.z),
            signed_term(s.center.z),
            signed_term(s.radius)
        ),
        vec3(n),
        values(n),
    )
}
