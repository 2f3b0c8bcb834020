//! Rays: `p(t) = e + t·d`, and the four kinds of ray of the Whitted algorithm.

use serde::{Deserialize, Serialize};

use crate::ground::math::Vec3;

/// A half-line `p(t) = e + t·d`, `t > 0`.
///
/// `origin` is the lecture's `e` (or `(x0, y0, z0)`); `direction` is `d`, always unit
/// length in this tracer, so `t` is a distance in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Start point `e`.
    pub origin: Vec3,
    /// Unit direction `d`.
    pub direction: Vec3,
}

impl Ray {
    /// A ray from `origin` along `direction`, which the tracer expects to be unit length.
    ///
    /// It takes any value and checks nothing, as the struct literal does: a ray a student's
    /// stage builds is judged by the coursework's guard, which names a direction that is
    /// not unit instead of stopping the program.
    #[must_use]
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        Self { origin, direction }
    }

    /// The point `e + t d` at parameter `t` along the ray (slide 13).
    ///
    /// ```text
    /// p = e + t d
    /// ```
    #[must_use]
    pub fn at(&self, t: f64) -> Vec3 {
        self.origin + t * self.direction
    }
}

/// The four kinds of ray in the lecture (slide 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RayKind {
    /// From the eye through a pixel.
    Viewing,
    /// From a surface point towards a light ("shading test ray").
    Shadow,
    /// The mirror reflection of the incoming ray.
    Reflection,
    /// The incoming ray bent by Snell's law into (or out of) a transparent object.
    Refraction,
}

impl RayKind {
    /// Every kind, in the order the lecture introduces them.
    pub const ALL: [RayKind; 4] = [
        Self::Viewing,
        Self::Shadow,
        Self::Reflection,
        Self::Refraction,
    ];

    /// The lower-case name used in JSON and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Viewing => "viewing",
            Self::Shadow => "shadow",
            Self::Reflection => "reflection",
            Self::Refraction => "refraction",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_walks_along_the_direction() {
        let ray = Ray::new(Vec3::new(1.0, 2.0, 3.0), Vec3::Z);
        assert_eq!(ray.at(2.5), Vec3::new(1.0, 2.0, 5.5));
        assert_eq!(ray.at(0.0), ray.origin);
    }

    #[test]
    fn any_direction_makes_a_ray() {
        let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 3.0, 4.0));
        assert_eq!(ray.direction.length(), 5.0);
        assert_eq!(ray.at(1.0), Vec3::new(0.0, 3.0, 4.0));
    }
}
