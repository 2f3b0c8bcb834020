//! Mistakes in the local intensity (slide 8, with Phong's highlight).

use crate::ground::math::Color;
use crate::stages::shading::{LightAtPoint, Shading};

/// Forgets the ambient term.
pub struct NoAmbient;
impl Shading for NoAmbient {
    fn ambient(&self, _ia: Color, _kd: f64, _color: Color) -> Color {
        Color::ZERO
    }
}

crate::reference_stages!(
    NoAmbient: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Phong's highlight with the light mirrored the wrong way, `L − 2 (n · L) n` (that is
/// `−Rl`): the highlight lands on the far side of the ball.
pub struct MirroredWrongSign;
impl Shading for MirroredWrongSign {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l);
        let rl = at.l - 2.0 * n_dot_l * at.n;
        let rv = rl.dot(at.v);
        let highlight = if rv > 0.0 {
            at.specular * rv.powf(at.shininess)
        } else {
            0.0
        };
        at.reaching * (at.kd * at.color * n_dot_l.max(0.0) + Color::splat(highlight))
    }
}

crate::reference_stages!(
    MirroredWrongSign: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Phong's highlight without the test `Rl · V > 0`: a viewer on the far side of the mirror
/// direction gets `(Rl · V)^α` all the same.
pub struct RvUnclamped;
impl Shading for RvUnclamped {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l);
        let rl = 2.0 * n_dot_l * at.n - at.l;
        let highlight = at.specular * rl.dot(at.v).powf(at.shininess);
        at.reaching * (at.kd * at.color * n_dot_l.max(0.0) + Color::splat(highlight))
    }
}

crate::reference_stages!(
    RvUnclamped: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Forgets that the light's colour and its shadow ray weigh each light's term.
pub struct NoReaching;
impl Shading for NoReaching {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l).max(0.0);
        let rl = 2.0 * at.n.dot(at.l) * at.n - at.l;
        let rv = rl.dot(at.v);
        let highlight = if rv > 0.0 {
            at.specular * rv.powf(at.shininess)
        } else {
            0.0
        };
        at.kd * at.color * n_dot_l + Color::splat(highlight)
    }
}

crate::reference_stages!(
    NoReaching: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);
