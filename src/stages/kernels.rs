//! The replaceable formulas of the lecture, and of the additions it needs (the camera, the
//! shading, the mirror direction): the [`Kernels`] trait.
//!
//! Every step of the algorithm that a course may set as an exercise is one method here: the
//! viewing ray (slide 7), ray-sphere (slides 15-16) and ray-polygon (slides 17-20)
//! intersection, the normal at a sphere's hit, the local intensity (the ambient term and one
//! light's term), the decision to shoot a shadow ray (slide 24) and the shadow ray itself
//! (slide 23), the reflection and refraction directions (slides 25-26, total internal
//! reflection as `None`), and the combination `color = Il + Ks·Is + Kt·It` (slide 12). Each method defaults to the reference
//! implementation in the stage module it names, so an implementation overrides only what it
//! changes and everything else stays the reference.
//!
//! The tracer is generic over its kernels, as it is over its [`crate::record::recorder::Recorder`]: the calls
//! are resolved at compile time and the reference kernels compile to the same code as calling
//! the stage functions directly. Four implementations ship: [`Robust`] (the reference),
//! [`Naive`] (the lecture's formulas as printed, with a fixed epsilon), and their
//! single-precision versions [`RobustF32`] and [`NaiveF32`]; `--kernels` chooses one
//! ([`KernelChoice`]). A student's implementation is a fifth.

use crate::geometry::cone::{self, intersect_cone, intersect_cone_naive, Cone};
use crate::geometry::crossings::{intersect_concave_polygon, intersect_concave_polygon_naive};
use crate::geometry::cylinder::{self, intersect_cylinder, intersect_cylinder_naive, Cylinder};
use crate::geometry::polygon::{intersect_polygon, intersect_polygon_naive, Polygon};
use crate::geometry::sphere::{self, intersect_sphere, intersect_sphere_naive, Sphere};
use crate::geometry::triangle::{self, intersect_triangle_naive, Triangle};
use crate::geometry::{precision, ShapeHit, SurfacePoint, NAIVE_T_MIN};
use crate::ground::math::{offset_ray_origin, Color, Vec3};
use crate::ground::ray::Ray;
use crate::scene::camera::Camera;
use crate::scene::light::to_light;
use crate::scene::light::PointLight;
use crate::stages::reflection::reflect;
use crate::stages::refraction::{refract_with, Snell};
use crate::stages::shading::{ambient, diffuse, phong_highlight};
use crate::stages::shadow::{faces_light, shadow_ray_from};

/// What the local intensity of one light at a hit point depends on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightAtPoint {
    /// `n`: unit normal, facing the incoming ray.
    pub n: Vec3,
    /// `L`: unit vector from the point towards the light.
    pub l: Vec3,
    /// `V`: unit vector from the point back towards the viewer (`−d`).
    pub v: Vec3,
    /// `Kd`: the diffuse coefficient.
    pub kd: f64,
    /// `Cd`: the surface's diffuse colour (the texel when textured).
    pub color: Color,
    /// `Ksp`: the weight of the Phong highlight.
    pub specular: f64,
    /// `α`: the Phong exponent (shininess).
    pub shininess: f64,
    /// `Sj · Ij`: the light's colour times what its shadow ray let through.
    pub reaching: Color,
}

/// The lecture's formulas, one method per step a course may replace.
///
/// Every method has the reference implementation as its default. Implementations must be
/// deterministic and free of side effects: the tracer may call a method more than once for
/// the same inputs (a pixel traced twice gives the same colour bit for bit).
pub trait Kernels: Sync {
    /// Stage 1: the viewing ray through image position `(sx, sy)` (pixel units).
    ///
    /// ```text
    /// P = e + forward + u·right + v·up,   d = normalize(P − e)
    /// ```
    /// Reference: [`Camera::viewing_ray`], which computes `P − e` as
    /// `forward + u·right + v·up` without forming `P` (exact at any distance of the eye).
    #[inline]
    fn viewing_ray(&self, camera: &Camera, sx: f64, sy: f64) -> Ray {
        camera.viewing_ray(sx, sy)
    }

    /// Stage 2a: the smallest `t` in `(0, t_max)` at which `ray` meets `sphere`.
    ///
    /// ```text
    /// A t² + B t + C = 0,   t = (−B ∓ √(B² − 4AC)) / 2A,   the smallest t > 0
    /// ```
    /// Reference: [`intersect_sphere`] (Hearn–Baker discriminant, stable roots).
    #[inline]
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        intersect_sphere(ray, sphere, t_max)
    }

    /// Stage 2a, for shadow rays: calls `crossing(t)` for every root of the ray-sphere
    /// quadratic in `(0, t_max)` (a shadow ray through a glass ball crosses it twice).
    ///
    /// Reference: both roots of [`sphere::sphere_roots`] past [`sphere::sphere_t_min`].
    #[inline]
    fn sphere_crossings(
        &self,
        ray: &Ray,
        sphere: &Sphere,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        // Outside and pointing away: no crossing, and no square root spent.
        let f = ray.origin - sphere.center;
        if ray.direction.dot(f) > 0.0 && f.dot(f) > sphere.radius * sphere.radius {
            return;
        }
        if let Some((t0, t1)) = sphere::sphere_roots(ray, sphere) {
            let t_min = sphere::sphere_t_min(ray, sphere);
            for t in [t0, t1] {
                if t > t_min && t < t_max {
                    crossing(t);
                }
            }
        }
    }

    /// Stage 2a: the unit outward normal of `sphere` at the surface point `p`.
    ///
    /// ```text
    /// n = (p − c) / R
    /// ```
    /// Reference: [`sphere::sphere_normal`].
    #[inline]
    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        sphere::sphere_normal(sphere, p)
    }

    /// Stage 2b: where `ray` meets `polygon` in `(0, t_max)`.
    ///
    /// ```text
    /// t = ((p0 − e) · n) / (d · n),   inside if (pt − pi) · qi ≥ 0 for every edge i
    /// ```
    /// Return [`ShapeHit::at`]`(t)` for a hit; the reference also returns where on the
    /// polygon it is, so that the hit point can be rebuilt without rounding error.
    /// Reference: [`intersect_polygon`] (watertight fan triangles).
    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        intersect_polygon(ray, polygon, t_max).map(|h| ShapeHit {
            t: h.t,
            fan: Some((h.fan, h.barycentric)),
        })
    }

    /// Stage 2b, concave polygons: where `ray` meets a polygon with a clockwise turn, by the
    /// crossings test (Haines, Graphics Gems IV).
    ///
    /// ```text
    /// inside iff the half-line from pt crosses an odd number of edges
    /// ```
    /// Reference: [`intersect_concave_polygon`] (the count in the ray's frame, watertight).
    #[inline]
    fn intersect_concave_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<f64> {
        intersect_concave_polygon(ray, polygon, t_max)
    }

    /// Stage 2c: the smallest `t` in `(0, t_max)` at which `ray` meets the open cylinder.
    ///
    /// ```text
    /// A t² + B t + C = 0 across the axis,   kept if 0 ≤ (e + t d − b) · a ≤ h
    /// ```
    /// Reference: [`intersect_cylinder`] (origin moved next to the cylinder, stable roots).
    #[inline]
    fn intersect_cylinder(&self, ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
        intersect_cylinder(ray, cylinder, t_max)
    }

    /// Stage 2c, for shadow rays: calls `crossing(t)` for every root between the cylinder's
    /// ends in `(0, t_max)` (a shadow ray through a glass tube crosses its wall twice).
    ///
    /// Reference: [`cylinder::cylinder_roots`] past [`cylinder::cylinder_t_min`].
    #[inline]
    fn cylinder_crossings(
        &self,
        ray: &Ray,
        cylinder: &Cylinder,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        let c = cylinder;
        if c.sphere.misses(ray, c.frame.base, c.top(), c.radius) {
            return;
        }
        let t_min = cylinder::cylinder_t_min(ray, c);
        cylinder::cylinder_roots(ray, c, |t| {
            if t > t_min && t < t_max {
                crossing(t);
            }
        });
    }

    /// Stage 2d: the smallest `t` in `(0, t_max)` at which `ray` meets the open cone.
    ///
    /// ```text
    /// A t² + B t + C = 0 for x² + y² = (rb − k z)²,   kept if 0 ≤ z ≤ h
    /// ```
    /// Reference: [`intersect_cone`] (origin moved next to the cone, stable roots).
    #[inline]
    fn intersect_cone(&self, ray: &Ray, cone: &Cone, t_max: f64) -> Option<f64> {
        intersect_cone(ray, cone, t_max)
    }

    /// Stage 2d, for shadow rays: calls `crossing(t)` for every root between the cone's
    /// ends in `(0, t_max)`.
    ///
    /// Reference: [`cone::cone_roots`] past [`cone::cone_t_min`].
    #[inline]
    fn cone_crossings(&self, ray: &Ray, cone: &Cone, t_max: f64, mut crossing: impl FnMut(f64)) {
        if cone
            .sphere
            .misses(ray, cone.frame.base, cone.top(), cone.base_radius)
        {
            return;
        }
        let t_min = cone::cone_t_min(ray, cone);
        cone::cone_roots(ray, cone, |t| {
            if t > t_min && t < t_max {
                crossing(t);
            }
        });
    }

    /// Stage 2e: where `ray` meets a triangle in `(0, t_max)`; the reference also returns
    /// the hit's barycentric weights (as fan triangle 0), which smooth shading needs.
    ///
    /// ```text
    /// t = ((p0 − e) · n) / (d · n),   inside if (pt − pi) · qi ≥ 0 for i = 0, 1, 2
    /// ```
    /// Reference: [`crate::geometry::polygon::intersect_triangle`] (watertight).
    #[inline]
    fn intersect_triangle(&self, ray: &Ray, triangle: &Triangle, t_max: f64) -> Option<ShapeHit> {
        crate::geometry::polygon::intersect_triangle(ray, triangle.vertices, t_max).map(|h| {
            ShapeHit {
                t: h.t,
                fan: Some((0, h.barycentric)),
            }
        })
    }

    /// Stage 2e: the shading normal of a smooth triangle at barycentric weights `b`.
    ///
    /// ```text
    /// ns = normalize(b0 n0 + b1 n1 + b2 n2)
    /// ```
    /// Reference: [`triangle::smooth_normal`] (Phong's interpolation).
    #[inline]
    fn smooth_normal(&self, triangle: &Triangle, b: [f64; 3]) -> Vec3 {
        triangle::smooth_normal(triangle, b)
    }

    /// Where a secondary ray leaving `surface` along `direction` starts.
    ///
    /// Reference: just past the hit point's rounding-error bound, on the side `direction`
    /// leaves on ([`offset_ray_origin`]).
    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        offset_ray_origin(
            surface.point,
            surface.error,
            surface.outward_normal,
            direction,
        )
    }

    /// Stage 3: the ambient term of the local intensity.
    ///
    /// ```text
    /// ambient = Ia · Kd · Cd
    /// ```
    /// Reference: [`ambient`].
    #[inline]
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        ambient(ia, kd, color)
    }

    /// Stage 3: one light's term of the local intensity (addition: Phong 1975).
    ///
    /// ```text
    /// Sj · Ij · (diffuse + highlight)
    /// Sj · Ij · ( Kd · Cd · (n · L) + Ksp · (Rl · V)^α )
    /// ```
    /// Reference: [`diffuse`] and [`phong_highlight`].
    #[inline]
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let highlight = phong_highlight(at.specular, at.shininess, at.n, at.l, at.v);
        at.reaching * (diffuse(at.kd, at.color, at.n.dot(at.l)) + Color::splat(highlight))
    }

    /// Stage 4: whether a shadow ray is shot towards a light in direction `l` (slide 24: not
    /// when the light is behind the surface).
    ///
    /// ```text
    /// shoot a shadow ray only if n · L > 0
    /// ```
    /// Reference: [`faces_light`].
    #[inline]
    fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool {
        faces_light(n, l)
    }

    /// Stage 4: the shadow ray from the hit point towards light `j` of `lights`, and the `t`
    /// where it stops (slide 23: "we shoot a shadow ray from the point to every light
    /// source").
    ///
    /// ```text
    /// origin = p (offset off the surface towards the light),  d = L = normalize(light − origin)
    /// t_max  = |light − origin| · (1 − 10⁻⁹)
    /// ```
    /// `None` when the point is at the light: there is nothing in between, and the light
    /// reaches the point whole. Reference: [`Kernels::spawn_origin`] towards the light, then
    /// [`shadow_ray_from`].
    #[inline]
    fn shadow_ray(
        &self,
        surface: &SurfacePoint,
        lights: &[PointLight],
        j: usize,
    ) -> Option<(Ray, f64)>
    where
        Self: Sized,
    {
        let light = &lights[j];
        let (towards, _) = to_light(surface.point, light)?;
        shadow_ray_from(self.spawn_origin(surface, towards), light)
    }

    /// Stage 5: the mirror direction of the incoming direction `d` about the unit normal `n`.
    ///
    /// ```text
    /// Rs = d − 2 (d · n) n
    /// ```
    /// Reference: [`reflect`].
    #[inline]
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        reflect(d, n)
    }

    /// Stage 6: the refracted direction of the incoming direction `d` at the unit normal `n`
    /// (facing the incoming ray), from a medium of index `eta_i` into one of index `eta_t`;
    /// `None` on total internal reflection.
    ///
    /// ```text
    /// ηr = ηi / ηt,   I = −d
    /// T = [ηr (n · I) − √(1 − ηr² (1 − (n · I)²))] n − ηr I      (normalised)
    /// ```
    /// Reference: [`Snell::new`] then [`refract_with`] (the radicand computed once).
    #[inline]
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        let snell = Snell::new(d, n, eta_i, eta_t);
        refract_with(-d, n, snell.eta_r(), snell.cos_i, snell.radicand)
    }

    /// The recursion's sum (slide 12): the colour a ray brings back from its hit.
    ///
    /// ```text
    /// color = Il + Ks·Is + Kt·It
    /// ```
    #[inline]
    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        il + ks * is + kt * it
    }
}

/// The naive tests of the shapes beyond the lecture's sphere and convex polygon, shared
/// by [`Naive`] and [`NaiveF32`]: the textbook quadratic for cylinders and cones, the
/// lecture's plane-and-edges test for triangles and Haines' crossings test as printed for
/// concave polygons, all with the fixed epsilon [`NAIVE_T_MIN`].
macro_rules! naive_new_shapes {
    () => {
        #[inline]
        fn intersect_concave_polygon(
            &self,
            ray: &Ray,
            polygon: &Polygon,
            t_max: f64,
        ) -> Option<f64> {
            intersect_concave_polygon_naive(ray, polygon, NAIVE_T_MIN, t_max)
        }

        #[inline]
        fn intersect_cylinder(&self, ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
            intersect_cylinder_naive(ray, cylinder, NAIVE_T_MIN, t_max)
        }

        #[inline]
        fn cylinder_crossings(
            &self,
            ray: &Ray,
            cylinder: &Cylinder,
            t_max: f64,
            mut crossing: impl FnMut(f64),
        ) {
            cylinder::cylinder_roots_naive(ray, cylinder, |t| {
                if t > NAIVE_T_MIN && t < t_max {
                    crossing(t);
                }
            });
        }

        #[inline]
        fn intersect_cone(&self, ray: &Ray, cone: &Cone, t_max: f64) -> Option<f64> {
            intersect_cone_naive(ray, cone, NAIVE_T_MIN, t_max)
        }

        #[inline]
        fn cone_crossings(
            &self,
            ray: &Ray,
            cone: &Cone,
            t_max: f64,
            mut crossing: impl FnMut(f64),
        ) {
            cone::cone_roots_naive(ray, cone, |t| {
                if t > NAIVE_T_MIN && t < t_max {
                    crossing(t);
                }
            });
        }

        #[inline]
        fn intersect_triangle(
            &self,
            ray: &Ray,
            triangle: &Triangle,
            t_max: f64,
        ) -> Option<ShapeHit> {
            intersect_triangle_naive(ray, triangle, NAIVE_T_MIN, t_max).map(ShapeHit::at)
        }
    };
}

/// The reference kernels: numerically careful intersection tests in double precision
/// (Hearn–Baker sphere test with stable roots, watertight polygon test) and secondary rays
/// spawned past the hit point's rounding-error bound.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Robust;

impl Kernels for Robust {}

/// The lecture's intersection formulas as printed, with a fixed epsilon: hits closer than
/// [`NAIVE_T_MIN`] are ignored, and secondary rays start on the hit point itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Naive;

impl Kernels for Naive {
    #[inline]
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        intersect_sphere_naive(ray, sphere, NAIVE_T_MIN, t_max)
    }

    #[inline]
    fn sphere_crossings(
        &self,
        ray: &Ray,
        sphere: &Sphere,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        if let Some((t0, t1)) = sphere::sphere_roots_naive(ray, sphere) {
            for t in [t0, t1] {
                if t > NAIVE_T_MIN && t < t_max {
                    crossing(t);
                }
            }
        }
    }

    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        intersect_polygon_naive(ray, polygon, NAIVE_T_MIN, t_max).map(ShapeHit::at)
    }

    naive_new_shapes!();

    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

/// The robust tests computed in single precision (`src/geometry/precision.rs`), with the
/// spawn offset widened to single precision's rounding error; triangles by the `f32`
/// watertight test. The cylinder, cone and concave-polygon tests have no single-precision
/// form yet and keep the reference's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RobustF32;

impl Kernels for RobustF32 {
    #[inline]
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        precision::intersect_sphere_f32(ray, sphere, t_max)
    }

    #[inline]
    fn sphere_crossings(
        &self,
        ray: &Ray,
        sphere: &Sphere,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        if let Some((t0, t1)) = precision::sphere_roots_f32(ray, sphere) {
            let t_min = precision::sphere_t_min_f32(ray, sphere);
            for t in [t0, t1] {
                if t > t_min && f64::from(t) < t_max {
                    crossing(f64::from(t));
                }
            }
        }
    }

    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_polygon_f32(ray, polygon, t_max).map(|h| ShapeHit {
            t: h.t,
            fan: Some((h.fan, h.barycentric)),
        })
    }

    #[inline]
    fn intersect_triangle(&self, ray: &Ray, triangle: &Triangle, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_triangle_f32(ray, triangle.vertices, t_max).map(|(t, b)| ShapeHit {
            t,
            fan: Some((0, b)),
        })
    }

    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        offset_ray_origin(
            surface.point,
            precision::f32_spawn_error(surface.point, surface.error),
            surface.outward_normal,
            direction,
        )
    }
}

/// The lecture's formulas computed in single precision (`src/geometry/precision.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NaiveF32;

impl Kernels for NaiveF32 {
    #[inline]
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        precision::intersect_sphere_naive_f32(ray, sphere, NAIVE_T_MIN, t_max)
    }

    #[inline]
    fn sphere_crossings(
        &self,
        ray: &Ray,
        sphere: &Sphere,
        t_max: f64,
        mut crossing: impl FnMut(f64),
    ) {
        if let Some((t0, t1)) = precision::sphere_roots_naive_f32(ray, sphere) {
            for t in [f64::from(t0), f64::from(t1)] {
                if t > NAIVE_T_MIN && t < t_max {
                    crossing(t);
                }
            }
        }
    }

    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_polygon_naive_f32(ray, polygon, NAIVE_T_MIN, t_max).map(ShapeHit::at)
    }

    // The cylinder, cone, concave-polygon and triangle tests have no single-precision form
    // yet: the naive ones run in double precision.
    naive_new_shapes!();

    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kernel that overrides one method keeps the reference for every other.
    struct FlippedReflection;
    impl Kernels for FlippedReflection {
        fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
            -reflect(d, n)
        }
    }

    #[test]
    fn an_override_changes_only_its_own_step() {
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        let n = Vec3::Y;
        assert_eq!(FlippedReflection.reflect(d, n), -Robust.reflect(d, n));
        let sphere = Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        };
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        assert_eq!(
            FlippedReflection.intersect_sphere(&ray, &sphere, f64::INFINITY),
            Some(4.0)
        );
        assert_eq!(
            FlippedReflection.refract(d, n, 1.0, 1.5),
            Robust.refract(d, n, 1.0, 1.5)
        );
    }

    #[test]
    fn combine_is_the_slide_sum() {
        let c = Robust.combine(
            Color::splat(0.1),
            0.5,
            Color::splat(0.2),
            0.25,
            Color::splat(0.4),
        );
        assert_eq!(c, Color::splat(0.1 + 0.5 * 0.2 + 0.25 * 0.4));
    }
}
