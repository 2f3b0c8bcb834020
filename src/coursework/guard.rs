//! A student's stages behind a guard: [`Guarded`] checks every answer before the tracer
//! uses it.
//!
//! The tracer relies on what each method promises: an intersection at a finite `t > 0`,
//! unit directions and normals, finite colours. A student's method may break that (a
//! division by zero, the square root of a negative number, a forgotten normalisation), and
//! the tracer would then stop on one of its checks or carry a NaN into a pixel. The guard
//! keeps the first such answer, with its inputs and the pixel being traced, and hands the
//! tracer the reference's answer instead, so the render goes on and the grader can say
//! exactly which call went wrong.

use std::borrow::Cow;
use std::sync::{Arc, Mutex};

use serde::{Deserialize, Serialize};

use crate::geometry::cone::Cone;
use crate::geometry::cylinder::Cylinder;
use crate::geometry::polygon::Polygon;
use crate::geometry::sphere::Sphere;
use crate::geometry::triangle::Triangle;
use crate::geometry::{ShapeHit, SurfacePoint};
use crate::ground::math::{is_finite3, Color, Vec3};
use crate::ground::ray::Ray;
use crate::scene::camera::Camera;
use crate::scene::light::PointLight;
use crate::stages::intersection::{PolygonIntersection, ShapeIntersection, SphereIntersection};
use crate::stages::kernels::Robust;
use crate::stages::recursion::Recursion;
use crate::stages::reflection::Reflection;
use crate::stages::refraction::Refraction;
use crate::stages::shading::{LightAtPoint, Shading};
use crate::stages::shadow::Shadows;
use crate::stages::spawning::Spawning;
use crate::stages::viewing::Viewing;
use crate::stages::Stages;

use super::call::{Answer, Call};

/// The first answer that broke a method's promise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    /// The method.
    pub method: String,
    /// The quantity its answer is (`t`, `direction`, ...).
    pub quantity: String,
    /// The call with its inputs, one line.
    pub call: String,
    /// The ray being traced when it happened, when the method was given one.
    pub ray: Option<(Vec3, Vec3)>,
    /// The answer given.
    pub answer: String,
    /// What is wrong with it.
    pub problem: String,
    /// The pixel being traced, when the guard was told.
    pub pixel: Option<(u32, u32)>,
}

/// Where the tracer is in a case, as far as the guard was told: the pixel, the ray being
/// traced (its number in the pixel's tree and its path), the student's method being
/// called, and in a unit case the input. A panic or an endless loop in the student's code
/// is reported with it.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Place {
    /// The pixel being traced.
    pub pixel: Option<(u32, u32)>,
    /// The ray being traced: `#3 viewing > reflection`, numbered as in the pixel's tree.
    pub ray: Option<String>,
    /// The student's method being called.
    pub method: Option<Cow<'static, str>>,
    /// The unit case's input being called: `input 2 of 3: reflect(d = …, n = …)`.
    pub input: Option<String>,
}

impl Place {
    /// The place as a report says it: ` while tracing pixel (32, 7), ray #1 viewing, in
    /// reflect` (or ` at input 2 of 3: reflect(…)`), or the empty text when the guard was
    /// told nothing.
    #[must_use]
    pub fn text(&self) -> String {
        let mut parts = Vec::new();
        if let Some(input) = &self.input {
            parts.push(format!("at {input}"));
        }
        if let Some((x, y)) = self.pixel {
            parts.push(format!("while tracing pixel ({x}, {y})"));
        }
        if let Some(ray) = &self.ray {
            parts.push(format!("ray {ray}"));
        }
        if let Some(method) = &self.method {
            parts.push(format!("in {method}"));
        }
        if parts.is_empty() {
            String::new()
        } else {
            format!(" {}", parts.join(", "))
        }
    }
}

/// A place shared between the guard and whoever watches it (the grader's child reports
/// it when a case runs past its time limit).
pub type SharedPlace = Arc<Mutex<Place>>;

/// A student's stages, with every answer checked (see the module documentation).
#[derive(Debug)]
pub struct Guarded<'k, K> {
    student: &'k K,
    first: Mutex<Option<(Violation, Option<Call>)>>,
    place: SharedPlace,
}

fn unit(v: Vec3, tolerance: f64) -> bool {
    is_finite3(v) && (v.length() - 1.0).abs() <= tolerance
}

fn v3(v: Vec3) -> String {
    format!("({}, {}, {})", v.x, v.y, v.z)
}

impl<'k, K: Stages> Guarded<'k, K> {
    /// The student's stages `student` behind the guard.
    #[must_use]
    pub fn new(student: &'k K) -> Self {
        Self::watched(student, SharedPlace::default())
    }

    /// [`Guarded::new`], keeping where the tracer is in `place`.
    #[must_use]
    pub fn watched(student: &'k K, place: SharedPlace) -> Self {
        Self {
            student,
            first: Mutex::new(None),
            place,
        }
    }

    fn update(&self, change: impl FnOnce(&mut Place)) {
        if let Ok(mut place) = self.place.lock() {
            change(&mut place);
        }
    }

    /// Tells the guard which pixel is traced next (for its report).
    pub fn set_pixel(&self, x: u32, y: u32) {
        self.update(|place| {
            place.pixel = Some((x, y));
            place.ray = None;
        });
    }

    /// Tells the guard which ray is traced now (`#3 viewing > reflection`), or that none is.
    pub fn set_ray(&self, ray: Option<String>) {
        self.update(|place| place.ray = ray);
    }

    /// The pixel the guard was last told of.
    #[must_use]
    pub fn pixel(&self) -> Option<(u32, u32)> {
        self.place.lock().ok().and_then(|p| p.pixel)
    }

    /// Where the tracer was when the guard was last told.
    #[must_use]
    pub fn place(&self) -> Place {
        self.place.lock().map(|p| p.clone()).unwrap_or_default()
    }

    /// Calls the student's `method` (by `call`), keeping its name in the place while it
    /// runs; a panic leaves it there for the report.
    fn calling<T>(&self, method: &'static str, call: impl FnOnce(&K) -> T) -> T {
        self.update(|place| place.method = Some(Cow::Borrowed(method)));
        let answer = call(self.student);
        self.update(|place| place.method = None);
        answer
    }

    /// The first broken promise, if any.
    #[must_use]
    pub fn violation(&self) -> Option<Violation> {
        self.first
            .lock()
            .ok()
            .and_then(|v| v.as_ref().map(|(v, _)| v.clone()))
    }

    /// The call of the first broken promise, when it was a call of an assignment's method.
    #[must_use]
    pub fn violation_call(&self) -> Option<Call> {
        self.first
            .lock()
            .ok()
            .and_then(|v| v.as_ref().and_then(|(_, c)| c.clone()))
    }

    fn record(&self, violation: Violation, call: Option<Call>) {
        let pixel = self.pixel();
        if let Ok(mut first) = self.first.lock() {
            if first.is_none() {
                *first = Some((Violation { pixel, ..violation }, call));
            }
        }
    }

    fn record_text(&self, method: &str, call: String, answer: String, problem: String) {
        let quantity = if method == "spawn_origin" {
            "origin"
        } else {
            "direction"
        };
        self.record_other(method, quantity, call, None, answer, problem);
    }

    /// Records a broken answer of a method no assignment sets (no [`Call`] describes it).
    fn record_other(
        &self,
        method: &str,
        quantity: &str,
        call: String,
        ray: Option<&Ray>,
        answer: String,
        problem: String,
    ) {
        let violation = Violation {
            method: method.to_string(),
            quantity: quantity.to_string(),
            call,
            ray: ray.map(|r| (r.origin, r.direction)),
            answer,
            problem,
            pixel: None,
        };
        self.record(violation, None);
    }

    /// True when `hit` is a valid answer of the intersection test `method` of the shape
    /// `shape` (a hit at a finite `t > 0` with finite barycentric weights); otherwise
    /// records it.
    fn valid_shape_hit(&self, method: &str, shape: &str, ray: &Ray, hit: Option<ShapeHit>) -> bool {
        let Some(hit) = hit else { return true };
        let weights_finite = hit.fan.is_none_or(|(_, b)| b.iter().all(|w| w.is_finite()));
        if hit.t.is_finite() && hit.t > 0.0 && weights_finite {
            return true;
        }
        self.record_other(
            method,
            "t",
            format!(
                "{method}(e = {}, d = {}, {shape})",
                v3(ray.origin),
                v3(ray.direction)
            ),
            Some(ray),
            format!("t = {}, weights {:?}", hit.t, hit.fan.map(|(_, b)| b)),
            "a hit must be at a finite t > 0 (with finite barycentric weights)".into(),
        );
        false
    }

    /// Records `call`'s answer `answer` as broken because of `problem`.
    fn broken(&self, call: &Call, ray: Option<&Ray>, answer: &Answer, problem: String) {
        self.broken_quantity(
            call,
            super::compare::quantity_of(call),
            ray,
            answer,
            problem,
        );
    }

    /// [`Guarded::broken`], naming the quantity of the answer that is broken.
    fn broken_quantity(
        &self,
        call: &Call,
        quantity: &str,
        ray: Option<&Ray>,
        answer: &Answer,
        problem: String,
    ) {
        let violation = Violation {
            method: call.method().name().to_string(),
            quantity: quantity.to_string(),
            call: call.short(),
            ray: ray.map(|r| (r.origin, r.direction)),
            answer: answer.text(),
            problem,
            pixel: None,
        };
        self.record(violation, Some(call.clone()));
    }

    /// True when `t` is a valid answer of an intersection test; otherwise records it.
    fn valid_hit(&self, call: impl FnOnce() -> Call, ray: &Ray, t: Option<f64>) -> bool {
        match t {
            Some(t) if !(t.is_finite() && t > 0.0) => {
                self.broken(
                    &call(),
                    Some(ray),
                    &Answer::Hit(Some(t)),
                    format!(
                        "t = {t}: a hit must be at a finite t > 0 (slide 16: a root t < 0 is behind the ray)"
                    ),
                );
                false
            }
            _ => true,
        }
    }
}

impl<K: Stages> Viewing for Guarded<'_, K> {
    fn viewing_ray(&self, camera: &Camera, sx: f64, sy: f64) -> Ray {
        let ray = self.calling("viewing_ray", |k| k.viewing_ray(camera, sx, sy));
        if is_finite3(ray.origin) && unit(ray.direction, 1e-9) {
            return ray;
        }
        self.record_text(
            "viewing_ray",
            format!("viewing_ray(sx = {sx}, sy = {sy})"),
            format!("origin {}, direction {}", v3(ray.origin), v3(ray.direction)),
            "a viewing ray needs a finite origin and a unit direction".into(),
        );
        Robust.viewing_ray(camera, sx, sy)
    }
}

impl<K: Stages> SphereIntersection for Guarded<'_, K> {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let t = self.calling("intersect_sphere", |k| {
            k.intersect_sphere(ray, sphere, t_max)
        });
        let call = || Call::IntersectSphere {
            ray: *ray,
            sphere: *sphere,
            t_max,
        };
        if self.valid_hit(call, ray, t) {
            t
        } else {
            Robust.intersect_sphere(ray, sphere, t_max)
        }
    }

    fn sphere_crossings(
        &self,
        ray: &Ray,
        sphere: &Sphere,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        self.calling("sphere_crossings", |k| {
            k.sphere_crossings(ray, sphere, t_max, |t| {
                if t.is_finite() && t > 0.0 {
                    crossing(t);
                }
            })
        });
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        let n = self.calling("sphere_normal", |k| k.sphere_normal(sphere, p));
        if unit(n, 1e-12) {
            return n;
        }
        let call = Call::SphereNormal { sphere: *sphere, p };
        self.broken(
            &call,
            None,
            &Answer::Vector(n),
            format!("|n| = {}: the normal must be unit", n.length()),
        );
        Robust.sphere_normal(sphere, p)
    }
}

impl<K: Stages> PolygonIntersection for Guarded<'_, K> {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let hit = self.calling("intersect_polygon", |k| {
            k.intersect_polygon(ray, polygon, t_max)
        });
        let call = || Call::IntersectPolygon {
            ray: *ray,
            polygon: polygon.clone(),
            t_max,
        };
        if self.valid_hit(call, ray, hit.map(|h| h.t)) {
            hit
        } else {
            Robust.intersect_polygon(ray, polygon, t_max)
        }
    }
}

// The shapes no assignment sets: the student's answer when it keeps the method's
// promise, the reference's (and a recorded violation) when it does not.
impl<K: Stages> ShapeIntersection for Guarded<'_, K> {
    fn intersect_concave_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<f64> {
        let t = self.calling("intersect_concave_polygon", |k| {
            k.intersect_concave_polygon(ray, polygon, t_max)
        });
        let shape = format!("{} vertices", polygon.vertices.len());
        if self.valid_shape_hit(
            "intersect_concave_polygon",
            &shape,
            ray,
            t.map(ShapeHit::at),
        ) {
            t
        } else {
            Robust.intersect_concave_polygon(ray, polygon, t_max)
        }
    }

    fn intersect_cylinder(&self, ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
        let t = self.calling("intersect_cylinder", |k| {
            k.intersect_cylinder(ray, cylinder, t_max)
        });
        let shape = format!("R = {}", cylinder.radius);
        if self.valid_shape_hit("intersect_cylinder", &shape, ray, t.map(ShapeHit::at)) {
            t
        } else {
            Robust.intersect_cylinder(ray, cylinder, t_max)
        }
    }

    fn cylinder_crossings(
        &self,
        ray: &Ray,
        cylinder: &Cylinder,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        self.calling("cylinder_crossings", |k| {
            k.cylinder_crossings(ray, cylinder, t_max, |t| {
                if t.is_finite() && t > 0.0 {
                    crossing(t);
                }
            })
        });
    }

    fn intersect_cone(&self, ray: &Ray, cone: &Cone, t_max: f64) -> Option<f64> {
        let t = self.calling("intersect_cone", |k| k.intersect_cone(ray, cone, t_max));
        let shape = format!("rb = {}", cone.base_radius);
        if self.valid_shape_hit("intersect_cone", &shape, ray, t.map(ShapeHit::at)) {
            t
        } else {
            Robust.intersect_cone(ray, cone, t_max)
        }
    }

    fn cone_crossings(&self, ray: &Ray, cone: &Cone, t_max: f64, mut crossing: impl FnMut(f64)) {
        self.calling("cone_crossings", |k| {
            k.cone_crossings(ray, cone, t_max, |t| {
                if t.is_finite() && t > 0.0 {
                    crossing(t);
                }
            })
        });
    }

    fn intersect_triangle(&self, ray: &Ray, triangle: &Triangle, t_max: f64) -> Option<ShapeHit> {
        let hit = self.calling("intersect_triangle", |k| {
            k.intersect_triangle(ray, triangle, t_max)
        });
        let [p0, p1, p2] = triangle.vertices;
        let shape = format!("p0 = {}, p1 = {}, p2 = {}", v3(p0), v3(p1), v3(p2));
        if self.valid_shape_hit("intersect_triangle", &shape, ray, hit) {
            hit
        } else {
            Robust.intersect_triangle(ray, triangle, t_max)
        }
    }

    fn smooth_normal(&self, triangle: &Triangle, b: [f64; 3]) -> Vec3 {
        let n = self.calling("smooth_normal", |k| k.smooth_normal(triangle, b));
        if unit(n, 1e-12) {
            return n;
        }
        self.record_other(
            "smooth_normal",
            "normal",
            format!("smooth_normal(b = ({}, {}, {}))", b[0], b[1], b[2]),
            None,
            v3(n),
            format!("|n| = {}: the normal must be unit", n.length()),
        );
        Robust.smooth_normal(triangle, b)
    }
}

impl<K: Stages> Spawning for Guarded<'_, K> {
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        let origin = self.calling("spawn_origin", |k| k.spawn_origin(surface, direction));
        if is_finite3(origin) {
            return origin;
        }
        self.broken(
            &Call::SpawnOrigin {
                surface: *surface,
                direction,
            },
            None,
            &Answer::Point(origin),
            "a ray's origin must be finite".into(),
        );
        Robust.spawn_origin(surface, direction)
    }
}

impl<K: Stages> Shading for Guarded<'_, K> {
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        let c = self.calling("ambient", |k| k.ambient(ia, kd, color));
        if is_finite3(c) {
            return c;
        }
        let call = Call::Ambient { ia, kd, color };
        self.broken(
            &call,
            None,
            &Answer::Color(c),
            "a colour must be finite".into(),
        );
        Robust.ambient(ia, kd, color)
    }

    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let c = self.calling("light_intensity", |k| k.light_intensity(at));
        if is_finite3(c) {
            return c;
        }
        self.broken(
            &Call::LightIntensity(*at),
            None,
            &Answer::Color(c),
            "a colour must be finite".into(),
        );
        Robust.light_intensity(at)
    }
}

impl<K: Stages> Shadows for Guarded<'_, K> {
    fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool {
        self.calling("shoots_shadow_ray", |k| k.shoots_shadow_ray(n, l))
    }

    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        let answer = self.calling("shadow_ray", |k| k.shadow_ray(origin, light));
        let Some((ray, t_max)) = answer else {
            return answer;
        };
        // An infinite t_max is a search without a limit, which the tracer can run: whether
        // it is right is the grader's to say, not the guard's.
        let broken = if !is_finite3(ray.origin) {
            Some(("origin", "a shadow ray needs a finite origin".to_string()))
        } else if !unit(ray.direction, 1e-9) {
            Some((
                "direction",
                format!(
                    "|d| = {}: the shadow ray's direction is not unit (normalise it)",
                    ray.direction.length()
                ),
            ))
        } else if t_max.is_nan() || t_max <= 0.0 {
            Some(("t_max", "a shadow ray needs a t_max > 0".to_string()))
        } else {
            None
        };
        let Some((quantity, problem)) = broken else {
            return answer;
        };
        let call = Call::ShadowRay {
            origin,
            light: light.position,
        };
        self.broken_quantity(&call, quantity, None, &Answer::ShadowRay(answer), problem);
        Robust.shadow_ray(origin, light)
    }

    fn shadow_filter(&self, kt: f64) -> f64 {
        let share = self.calling("shadow_filter", |k| k.shadow_filter(kt));
        if share.is_finite() && (0.0..=1.0).contains(&share) {
            return share;
        }
        self.broken(
            &Call::ShadowFilter { kt },
            None,
            &Answer::Number(share),
            format!("{share}: the share of light a surface lets through is a number from 0 to 1"),
        );
        Robust.shadow_filter(kt)
    }
}

impl<K: Stages> Reflection for Guarded<'_, K> {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        let r = self.calling("reflect", |k| k.reflect(d, n));
        if unit(r, 1e-9) {
            return r;
        }
        self.broken(
            &Call::Reflect { d, n },
            None,
            &Answer::Vector(r),
            format!("|R| = {}: a direction must be unit", r.length()),
        );
        Robust.reflect(d, n)
    }
}

impl<K: Stages> Refraction for Guarded<'_, K> {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        let t = self.calling("refract", |k| k.refract(d, n, eta_i, eta_t));
        match t {
            Some(v) if !unit(v, 1e-9) => {
                self.broken(
                    &Call::Refract { d, n, eta_i, eta_t },
                    None,
                    &Answer::Direction(t),
                    format!(
                        "|T| = {}: a direction must be unit (\"don't forget to normalize!\")",
                        v.length()
                    ),
                );
                Robust.refract(d, n, eta_i, eta_t)
            }
            _ => t,
        }
    }
}

impl<K: Stages> Recursion for Guarded<'_, K> {
    fn weights(&self, weight: f64, ks: f64, kt: f64) -> (f64, f64) {
        let (ws, wt) = self.calling("weights", |k| k.weights(weight, ks, kt));
        if ws.is_finite() && wt.is_finite() && ws >= 0.0 && wt >= 0.0 {
            return (ws, wt);
        }
        self.broken(
            &Call::Weights { weight, ks, kt },
            None,
            &Answer::Weights(ws, wt),
            "a ray's weight is a finite number ≥ 0".into(),
        );
        Robust.weights(weight, ks, kt)
    }

    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        let c = self.calling("combine", |k| k.combine(il, ks, is, kt, it));
        if is_finite3(c) {
            return c;
        }
        self.broken(
            &Call::Combine { il, ks, is, kt, it },
            None,
            &Answer::Color(c),
            "a colour must be finite".into(),
        );
        Robust.combine(il, ks, is, kt, it)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Unnormalised;
    impl Reflection for Unnormalised {
        fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
            2.0 * (d - 2.0 * d.dot(n) * n)
        }
    }

    crate::reference_stages!(
        Unnormalised: Viewing,
        SphereIntersection,
        PolygonIntersection,
        ShapeIntersection,
        Spawning,
        Shading,
        Shadows,
        Refraction,
        Recursion
    );

    #[test]
    fn a_broken_answer_is_kept_and_replaced_by_the_reference() {
        let guard = Guarded::new(&Unnormalised);
        guard.set_pixel(3, 4);
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        assert_eq!(guard.reflect(d, Vec3::Y), Robust.reflect(d, Vec3::Y));
        let violation = guard.violation().unwrap();
        assert_eq!(violation.method, "reflect");
        assert_eq!(violation.pixel, Some((3, 4)));
        assert!(
            violation.problem.contains("a direction must be unit"),
            "{}",
            violation.problem
        );
        // Only the first is kept.
        guard.reflect(Vec3::NEG_Y, Vec3::Y);
        assert_eq!(guard.violation().unwrap().call, violation.call);
    }

    /// A cylinder test that answers `t` whatever the ray.
    struct Cylinders(f64);
    impl ShapeIntersection for Cylinders {
        fn intersect_cylinder(&self, _ray: &Ray, _cylinder: &Cylinder, _t_max: f64) -> Option<f64> {
            Some(self.0)
        }
    }

    crate::reference_stages!(
        Cylinders: Viewing,
        SphereIntersection,
        PolygonIntersection,
        Spawning,
        Shading,
        Shadows,
        Reflection,
        Refraction,
        Recursion
    );

    #[test]
    fn the_shapes_no_assignment_sets_are_the_students_too() {
        let scene = crate::scene::load(std::path::Path::new("scenes/shapes.json")).unwrap();
        let cylinder = scene
            .objects
            .iter()
            .find_map(|o| match &o.shape {
                crate::geometry::Shape::Cylinder(c) => Some(*c),
                _ => None,
            })
            .expect("scenes/shapes.json has a cylinder");
        let ray = Ray {
            origin: Vec3::new(0.0, 0.0, -10.0),
            direction: Vec3::Z,
        };
        // A valid answer is the student's, even a wrong one: the guard checks promises only.
        let student = Cylinders(2.5);
        let guard = Guarded::new(&student);
        assert_eq!(guard.intersect_cylinder(&ray, &cylinder, 100.0), Some(2.5));
        assert!(guard.violation().is_none());
        // A t behind the ray is kept as the violation and the reference answers instead.
        let behind = Cylinders(-1.0);
        let guard = Guarded::new(&behind);
        assert_eq!(
            guard.intersect_cylinder(&ray, &cylinder, 100.0),
            Robust.intersect_cylinder(&ray, &cylinder, 100.0)
        );
        let violation = guard.violation().unwrap();
        assert_eq!(violation.method, "intersect_cylinder");
        assert_eq!(violation.quantity, "t");
        assert_eq!(violation.ray, Some((ray.origin, ray.direction)));
    }

    #[test]
    fn the_guarded_reference_traces_every_shape_as_the_reference_does() {
        use crate::record::recorder::NoRecorder;
        use crate::search::ObjectList;
        let scene = crate::scene::load(std::path::Path::new("scenes/shapes.json")).unwrap();
        let tracer = crate::tracer::Tracer::new(&scene);
        let guard = Guarded::new(&Robust);
        let (w, h) = (scene.camera.width, scene.camera.height);
        for y in (0..h).step_by(7) {
            for x in (0..w).step_by(7) {
                let plain = tracer.trace_pixel_with(&Robust, &ObjectList, x, y, &mut NoRecorder);
                let guarded = tracer.trace_pixel_with(&guard, &ObjectList, x, y, &mut NoRecorder);
                assert_eq!(plain, guarded, "pixel ({x}, {y})");
            }
        }
        assert!(guard.violation().is_none());
    }
}
