//! Mistakes in the recursion's weights and sum (slide 12's pseudocode: `weight * Ws`,
//! `weight * Wt`, `color = Il + Ks Is + Kt It`).

use crate::ground::math::Color;
use crate::stages::recursion::Recursion;

/// Weighs both children by `Ks`: the refraction ray gets the reflection's weight.
pub struct BothByKs;
impl Recursion for BothByKs {
    fn weights(&self, weight: f64, ks: f64, _kt: f64) -> (f64, f64) {
        (weight * ks, weight * ks)
    }
}

crate::reference_stages!(
    BothByKs: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction
);

/// Multiplies what should be added.
pub struct WeightsMultiplied;
impl Recursion for WeightsMultiplied {
    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        il * (ks * is) * (kt * it)
    }
}

crate::reference_stages!(
    WeightsMultiplied: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction
);
