//! Stage 3: local intensity `Il`, the light that reaches the hit point straight from the
//! light sources (slide 8, part 1, which names it without a formula). The formula is this
//! project's addition: Phong's model (Phong 1975), an ambient term (as in Hearn & Baker)
//! plus, for each light, Lambert's diffuse term and Phong's highlight.
//!
//! ```text
//! Il = Ia · Kd · Cd  +  Σ over lights j that the shadow ray reaches:
//!                        Sj · Ij · ( Kd · Cd · (n · L) + Ksp · (Rl · V)^α )
//! ```
//! `Ia` ambient light, `Cd` the surface's diffuse colour (or texel), `n` the unit normal
//! facing the incoming ray, `L` unit vector to the light, `Ij` the light's colour, `Sj`
//! what the shadow ray lets through (1 lit, 0 blocked, a product of `Kt` when filtered),
//! `Rl` the mirror of `L` about `n`, `V` the unit vector back towards the viewer, `Ksp`
//! the highlight weight (`specular`), `α` the Phong exponent (`shininess`). The tracer sums
//! the terms; each term is one function here.

use crate::ground::math::{Color, Vec3};
use crate::stages::reflection::reflect;

/// The ambient term: light that is everywhere, scattered by the diffuse coefficient
/// (addition: Hearn & Baker's ambient term).
///
/// ```text
/// ambient = Ia · Kd · Cd
/// ```
#[must_use]
pub fn ambient(ia: Color, kd: f64, color: Color) -> Color {
    ia * kd * color
}

/// Lambert's diffuse term for one light (addition: Lambert's cosine law, 1760).
///
/// ```text
/// diffuse = Kd · Cd · (n · L)        (only for n · L > 0)
/// ```
#[must_use]
pub fn diffuse(kd: f64, color: Color, n_dot_l: f64) -> Color {
    kd * color * n_dot_l.max(0.0)
}

/// Phong's highlight for one light (addition: Phong 1975).
///
/// ```text
/// Rl = 2 (n · L) n − L,  V = −d        (reflect(−L, n): L mirrored about n)
/// highlight = Ksp · (Rl · V)^α        (0 when Rl · V ≤ 0)
/// ```
/// `n` and `l` unit vectors from the point, `v` the unit vector `V` back to the viewer,
/// `shininess` the exponent `α`.
#[must_use]
pub fn phong_highlight(specular: f64, shininess: f64, n: Vec3, l: Vec3, v: Vec3) -> f64 {
    if specular == 0.0 {
        return 0.0;
    }
    let r_dot_v = reflect(-l, n).dot(v);
    if r_dot_v > 0.0 {
        specular * r_dot_v.powf(shininess)
    } else {
        0.0
    }
}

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

/// The local intensity, a unit a course may replace: the ambient term and each light's
/// term (slide 8; the formulas are Phong's, this project's addition).
pub trait Shading {
    /// The ambient term of the local intensity.
    ///
    /// ```text
    /// ambient = Ia · Kd · Cd
    /// ```
    /// Reference: [`ambient`].
    #[inline]
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        ambient(ia, kd, color)
    }

    /// One light's term of the local intensity (addition: Phong 1975).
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diffuse_by_hand_and_clamped_behind() {
        // Kd = 0.5, Cd = (1, 0.5, 0), n·L = cos 60° = 0.5  →  (0.25, 0.125, 0).
        assert_eq!(
            diffuse(0.5, Color::new(1.0, 0.5, 0.0), 0.5),
            Color::new(0.25, 0.125, 0.0)
        );
        assert_eq!(diffuse(0.5, Color::ONE, -0.3), Color::ZERO);
    }

    #[test]
    fn highlight_peaks_in_the_mirror_direction() {
        let n = Vec3::Y;
        let l = Vec3::new(1.0, 1.0, 0.0).normalize();
        let mirror = Vec3::new(-1.0, 1.0, 0.0).normalize();
        assert!((phong_highlight(0.8, 20.0, n, l, mirror) - 0.8).abs() < 1e-12);
        // 10° off the mirror direction with n = 20: 0.8 · cos(10°)^20.
        let off = Vec3::new(-(35f64.to_radians().cos()), 35f64.to_radians().sin(), 0.0);
        let expected = 0.8 * 10f64.to_radians().cos().powf(20.0);
        assert!((phong_highlight(0.8, 20.0, n, l, off) - expected).abs() < 1e-12);
        // V on the light's side, away from Rl: Rl · V < 0, no highlight.
        assert_eq!(phong_highlight(0.8, 20.0, n, l, Vec3::X), 0.0);
    }

    #[test]
    fn ambient_scales_the_colour() {
        assert_eq!(
            ambient(Color::splat(0.2), 0.5, Color::new(1.0, 0.0, 0.5)),
            Color::new(0.1, 0.0, 0.05)
        );
    }
}
