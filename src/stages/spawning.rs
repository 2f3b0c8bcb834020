//! Where a secondary ray starts: the step the pseudocode writes as `RayTracing(P, R, ...)`
//! (slide 12), a ray that starts at the hit point `P` itself. Started exactly there, the
//! ray meets its own surface again at a rounding error's distance (shadow acne, rings on
//! glass): where it starts is a decision, and a unit a course may replace.

use crate::geometry::SurfacePoint;
use crate::ground::math::{offset_ray_origin, Vec3};

/// Where a secondary ray leaving a surface starts.
pub trait Spawning {
    /// The start of a secondary ray (shadow, reflection, refraction) that leaves `surface`
    /// along `direction`.
    ///
    /// ```text
    /// origin = p + offset · n,  the offset just past p's rounding error, on the side the ray leaves on
    /// ```
    /// Reference: [`offset_ray_origin`] (pbrt-v4's spawn offset): a point no test can put
    /// back on the surface, at any scale and any distance from the origin.
    #[inline]
    fn spawn_origin(&self, surface: &SurfacePoint, direction: Vec3) -> Vec3 {
        offset_ray_origin(
            surface.point,
            surface.error,
            surface.outward_normal,
            direction,
        )
    }
}
