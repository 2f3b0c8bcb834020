//! The kernels: implementations of every stage ([`super::Stages`]).
//!
//! Four ship: [`Robust`] (the reference: numerically careful intersection tests in double
//! precision, secondary rays spawned past the hit point's rounding-error bound), [`Naive`]
//! (the lecture's formulas as printed, with a fixed epsilon), and their single-precision
//! versions [`RobustF32`] and [`NaiveF32`]. They differ only in the intersection tests and
//! where secondary rays start; every other stage is the reference's. `--kernels` chooses
//! one ([`super::choice::KernelChoice`]).

use crate::geometry::cone::{self, intersect_cone_naive, Cone};
use crate::geometry::crossings::intersect_concave_polygon_naive;
use crate::geometry::cylinder::{self, intersect_cylinder_naive, Cylinder};
use crate::geometry::polygon::{intersect_polygon_naive, Polygon};
use crate::geometry::sphere::{self, intersect_sphere_naive, Sphere};
use crate::geometry::triangle::{intersect_triangle_naive, Triangle};
use crate::geometry::{precision, ShapeHit, SurfacePoint, NAIVE_T_MIN};
use crate::ground::math::{offset_ray_origin, Vec3};
use crate::ground::ray::Ray;
use crate::stages::intersection::{PolygonIntersection, ShapeIntersection, SphereIntersection};
use crate::stages::recursion::Recursion;
use crate::stages::reflection::Reflection;
use crate::stages::refraction::Refraction;
use crate::stages::shading::Shading;
use crate::stages::shadow::Shadows;
use crate::stages::spawning::Spawning;
use crate::stages::viewing::Viewing;

/// The reference's units for a kernel that changes only some of them (every unit's
/// defaults are the reference's formulas).
macro_rules! reference_for {
    ($kernel:ty: $($unit:ident),*) => {
        $(impl $unit for $kernel {})*
    };
}

/// The reference's units for stages that replace only some: each named unit of `$stages`
/// answers as [`Robust`] does, method for method.
///
/// ```
/// use whitted::stages::{Reflection, Stages};
/// use whitted::ground::math::Vec3;
///
/// /// Stages whose reflection is written by hand; every other unit is the reference's.
/// struct MyStages;
/// impl Reflection for MyStages {
///     fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
///         d - 2.0 * d.dot(n) * n
///     }
/// }
/// whitted::reference_stages!(
///     MyStages: Viewing,
///     SphereIntersection,
///     PolygonIntersection,
///     ShapeIntersection,
///     Spawning,
///     Shading,
///     Shadows,
///     Refraction,
///     Recursion
/// );
/// fn stages(_: &impl Stages) {}
/// stages(&MyStages);
/// ```
#[macro_export]
macro_rules! reference_stages {
    ($stages:ty: $($unit:ident),* $(,)?) => {
        $($crate::reference_stages!(@unit $stages, $unit);)*
    };
    (@unit $stages:ty, SphereIntersection) => {
        impl $crate::stages::SphereIntersection for $stages {
            fn sphere_crossings(
                &self,
                ray: &$crate::ground::ray::Ray,
                sphere: &$crate::geometry::sphere::Sphere,
                t_max: f64,
                crossing: impl FnMut(f64),
            ) {
                $crate::stages::intersection::sphere_crossings(ray, sphere, t_max, crossing);
            }
        }
    };
    (@unit $stages:ty, $unit:ident) => {
        impl $crate::stages::$unit for $stages {}
    };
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

impl SphereIntersection for Robust {
    #[inline]
    fn sphere_crossings(&self, ray: &Ray, sphere: &Sphere, t_max: f64, crossing: impl FnMut(f64)) {
        crate::stages::intersection::sphere_crossings(ray, sphere, t_max, crossing);
    }
}

reference_for!(
    Robust: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The lecture's intersection formulas as printed, with a fixed epsilon: hits closer than
/// [`NAIVE_T_MIN`] are ignored, and secondary rays start on the hit point itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Naive;

impl SphereIntersection for Naive {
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
}

impl PolygonIntersection for Naive {
    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        intersect_polygon_naive(ray, polygon, NAIVE_T_MIN, t_max).map(ShapeHit::at)
    }
}

impl ShapeIntersection for Naive {
    naive_new_shapes!();
}

impl Spawning for Naive {
    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

reference_for!(Naive: Viewing, Shading, Shadows, Reflection, Refraction, Recursion);

/// The robust tests computed in single precision (`src/geometry/precision.rs`), with the
/// spawn offset widened to single precision's rounding error; triangles by the `f32`
/// watertight test. The cylinder, cone and concave-polygon tests have no single-precision
/// form yet and keep the reference's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RobustF32;

impl SphereIntersection for RobustF32 {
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
}

impl PolygonIntersection for RobustF32 {
    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_polygon_f32(ray, polygon, t_max).map(|h| ShapeHit {
            t: h.t,
            fan: Some((h.fan, h.barycentric)),
        })
    }
}

impl ShapeIntersection for RobustF32 {
    #[inline]
    fn intersect_triangle(&self, ray: &Ray, triangle: &Triangle, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_triangle_f32(ray, triangle.vertices, t_max).map(|(t, b)| ShapeHit {
            t,
            fan: Some((0, b)),
        })
    }
}

impl Spawning for RobustF32 {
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

reference_for!(RobustF32: Viewing, Shading, Shadows, Reflection, Refraction, Recursion);

/// The lecture's formulas computed in single precision (`src/geometry/precision.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NaiveF32;

impl SphereIntersection for NaiveF32 {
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
}

impl PolygonIntersection for NaiveF32 {
    #[inline]
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        precision::intersect_polygon_naive_f32(ray, polygon, NAIVE_T_MIN, t_max).map(ShapeHit::at)
    }
}

// The cylinder, cone, concave-polygon and triangle tests have no single-precision form
// yet: the naive ones run in double precision.
impl ShapeIntersection for NaiveF32 {
    naive_new_shapes!();
}

impl Spawning for NaiveF32 {
    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

reference_for!(NaiveF32: Viewing, Shading, Shadows, Reflection, Refraction, Recursion);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::ground::math::Color;
    use crate::stages::reflection::reflect;
    use crate::stages::Stages;

    /// Stages that replace one unit whole keep the reference for every other.
    struct FlippedReflection;
    impl Reflection for FlippedReflection {
        fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
            -reflect(d, n)
        }
    }
    reference_for!(
        FlippedReflection: Viewing,
        SphereIntersection,
        PolygonIntersection,
        ShapeIntersection,
        Spawning,
        Shading,
        Shadows,
        Refraction,
        Recursion
    );

    fn stages_of<S: Stages>(_: &S) {}

    #[test]
    fn a_replaced_unit_changes_only_its_own_step() {
        stages_of(&FlippedReflection);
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

    #[test]
    fn sphere_crossings_are_both_roots() {
        let shape = Shape::Sphere(Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        });
        let mut ts = Vec::new();
        Robust.crossings(&shape, &Ray::new(Vec3::ZERO, Vec3::Z), 100.0, |t| {
            ts.push(t);
        });
        assert_eq!(ts, vec![4.0, 6.0]);
        ts.clear();
        Robust.crossings(&shape, &Ray::new(Vec3::ZERO, Vec3::Z), 5.0, |t| ts.push(t));
        assert_eq!(ts, vec![4.0]);
    }
}
