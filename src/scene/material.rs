//! Materials: how a surface splits the light that reaches it between local (diffuse and
//! highlight), reflected (`Ks`) and transmitted (`Kt`) parts.

use crate::ground::math::Color;
use crate::scene::texture::Texture;

/// A surface's optical properties, in the lecture's terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name the scene gives it.
    pub name: String,
    /// Diffuse surface colour `Cd` (replaced by the texture where there is one).
    pub color: Color,
    /// Diffuse coefficient `Kd`: the share of light scattered equally in all directions.
    pub kd: f64,
    /// Reflection coefficient `Ks`: weight of the reflected intensity `Is`.
    pub ks: f64,
    /// Transmission coefficient `Kt`: weight of the refracted intensity `It`; it also
    /// filters shadow rays that pass through the surface.
    pub kt: f64,
    /// Index of refraction `η` of the material's inside (1 for air, 1.5 for glass).
    pub ior: f64,
    /// Phong exponent `α` of the highlight `(Rl · V)^α`.
    pub shininess: f64,
    /// Weight `Ksp` of the Phong highlight (the scene's `specular`, `Ks` when absent).
    pub specular: f64,
    /// Optional texture replacing `color` at the hit point.
    pub texture: Option<Texture>,
}

impl Material {
    /// True when the material lets light through (`Kt > 0`).
    #[must_use]
    pub fn is_transparent(&self) -> bool {
        self.kt > 0.0
    }
}
