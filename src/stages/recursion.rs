//! The recursion's own step (slide 12): the weights of the two rays spawned at a hit and
//! the sum of what they bring back.
//!
//! ```text
//! RayTracing (P, R, weight * Ws, Is);
//! RayTracing (P, T, weight * Wt, It);
//! color = Il + Ks Is + Kt It;
//! ```
//! The slide never defines `Ws` and `Wt`; this project takes them to be `Ks` and `Kt`, the
//! coefficients of the sum, so that a ray's weight is its share of the pixel.

use crate::ground::math::Color;

/// The recursion's weights and sum, a unit a course may replace.
pub trait Recursion {
    /// The weights of the reflection and the refraction ray spawned at a hit of a ray of
    /// weight `weight`, on a surface with coefficients `ks` and `kt`.
    ///
    /// ```text
    /// weight' = weight · Ks
    /// weight' = weight · (Ks + Kt)
    /// weight' = weight · Kt
    /// weight' < MinWeight: not traced
    /// depth' > max_depth: not traced
    /// ```
    /// The first is the reflection ray's (the slide's `Ws = Ks`), the third the refraction
    /// ray's (`Wt = Kt`); on total internal reflection the tracer asks again with `Ks + Kt`
    /// and `0`, and the reflection ray carries `weight · (Ks + Kt)`: the light that cannot
    /// leave the medium is reflected (this project's rule). A child whose weight falls below
    /// `min_weight` (slide 12's test), or deeper than `max_depth` (slide 10, criterion 4),
    /// is not traced.
    #[inline]
    fn weights(&self, weight: f64, ks: f64, kt: f64) -> (f64, f64) {
        (weight * ks, weight * kt)
    }

    /// The colour a ray brings back from its hit.
    ///
    /// ```text
    /// color = Il + Ks·Is + Kt·It
    /// color = Il + (Ks + Kt)·Is
    /// ```
    /// The second is the first on total internal reflection, where the tracer passes
    /// `Ks + Kt` as `ks`, `0` as `kt` and black as `it` (no refraction ray exists).
    #[inline]
    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        il + ks * is + kt * it
    }
}
