//! The `--kernels` choice: which implementation of the stages' formulas the tracer uses,
//! named at run time and turned into code chosen at compile time ([`crate::with_kernels`]).

use serde::Serialize;

use crate::geometry::{Shape, ShapeHit, SurfacePoint};
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::light::{to_light, PointLight};
use crate::stages::{Shadows, Stages};

/// Which intersection and ray-spawning kernels the tracer uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// Numerically careful: Hearn–Baker sphere test with stable roots, watertight polygon
    /// test, secondary rays spawned past the hit point's rounding-error bound.
    #[default]
    Robust,
    /// The lecture's formulas as printed, with a fixed epsilon (t > 1e-4) to keep
    /// secondary rays from re-hitting the surface they start on.
    Naive,
    /// The robust tests computed in single precision, f32 (src/geometry/precision.rs).
    RobustF32,
    /// The lecture's formulas computed in single precision, f32 (src/geometry/precision.rs).
    NaiveF32,
}

/// Runs `$body` with `$k` bound to the kernels that `$choice` names, each a different type:
/// the one place where the `--kernels` choice turns into code chosen at compile time.
#[macro_export]
macro_rules! with_kernels {
    ($choice:expr, |$k:ident| $body:expr) => {
        match $choice {
            $crate::stages::choice::KernelChoice::Robust => {
                let $k = &$crate::stages::kernels::Robust;
                $body
            }
            $crate::stages::choice::KernelChoice::Naive => {
                let $k = &$crate::stages::kernels::Naive;
                $body
            }
            $crate::stages::choice::KernelChoice::RobustF32 => {
                let $k = &$crate::stages::kernels::RobustF32;
                $body
            }
            $crate::stages::choice::KernelChoice::NaiveF32 => {
                let $k = &$crate::stages::kernels::NaiveF32;
                $body
            }
        }
    };
}

impl KernelChoice {
    /// True for the kernels that compute the intersection tests in single precision.
    #[must_use]
    pub fn is_f32(self) -> bool {
        matches!(self, Self::RobustF32 | Self::NaiveF32)
    }

    /// [`Stages::intersect`] by the kernels this choice names.
    #[must_use]
    pub fn intersect(self, shape: &Shape, ray: &Ray, t_max: f64) -> Option<ShapeHit> {
        crate::with_kernels!(self, |k| k.intersect(shape, ray, t_max))
    }

    /// [`Stages::crossings`] by the kernels this choice names.
    pub fn crossings(self, shape: &Shape, ray: &Ray, t_max: f64, crossing: impl FnMut(f64)) {
        crate::with_kernels!(self, |k| k.crossings(shape, ray, t_max, crossing));
    }

    /// The shadow ray from `surface` towards `light` and where it stops
    /// ([`Shadows::shadow_ray`] from where [`Stages::spawn`] starts it), by the kernels this choice names.
    #[must_use]
    pub fn shadow_ray(self, surface: &SurfacePoint, light: &PointLight) -> Option<(Ray, f64)> {
        let (towards, _) = to_light(surface.point, light)?;
        crate::with_kernels!(self, |k| k.shadow_ray(k.spawn(surface, towards), light))
    }

    /// [`Stages::spawn`] by the kernels this choice names.
    #[must_use]
    pub fn spawn(self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        crate::with_kernels!(self, |k| k.spawn(surface, direction))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Sphere;

    #[test]
    fn the_choice_and_the_types_agree() {
        // The same ray through the same polygon edge-on: each choice runs its own test.
        let shape = Shape::Sphere(Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        });
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        for choice in [
            KernelChoice::Robust,
            KernelChoice::Naive,
            KernelChoice::RobustF32,
            KernelChoice::NaiveF32,
        ] {
            let t = with_kernels!(choice, |k| k.intersect(&shape, &ray, f64::INFINITY));
            assert_eq!(t.map(|h| h.t), Some(4.0), "{choice:?}");
        }
    }

    #[test]
    fn the_shape_dispatch_uses_the_f32_kernels() {
        use crate::geometry::Shape;
        let shape = Shape::Sphere(crate::geometry::Sphere {
            center: Vec3::new(0.0, 0.0, 5.0),
            radius: 1.0,
        });
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        for kernels in [KernelChoice::RobustF32, KernelChoice::NaiveF32] {
            let mut ts = Vec::new();
            kernels.crossings(&shape, &ray, 100.0, |t| ts.push(t));
            assert_eq!(ts, vec![4.0, 6.0], "{kernels:?}");
            assert_eq!(kernels.intersect(&shape, &ray, 100.0).unwrap().t, 4.0);
        }
        // The f32 spawn offset is far larger than the f64 one at the same point.
        let surface = crate::geometry::SurfacePoint {
            point: Vec3::new(100.0, 0.0, 0.0),
            error: Vec3::splat(1e-14),
            outward_normal: Vec3::X,
        };
        let f64_origin = KernelChoice::Robust.spawn(&surface, Vec3::X);
        let f32_origin = KernelChoice::RobustF32.spawn(&surface, Vec3::X);
        assert!(f32_origin.x - 100.0 > 1e-5 && f64_origin.x - 100.0 < 1e-12);
    }
}
