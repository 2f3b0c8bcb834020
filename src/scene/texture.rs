//! Stage 6: textures (slide 21). A texture replaces the surface's diffuse colour `Cd` at
//! the hit point, looked up by its texture coordinates `(u, v)`, before local shading goes
//! on. The lookups are this project's additions: a procedural checkerboard (like the floor
//! of Whitted's 1980 pictures) and a nearest-texel image lookup (texture mapping after
//! Catmull 1974).

use std::path::PathBuf;

use crate::ground::math::{Color, Vec2};

/// A colour that varies over a surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// Squares of side `size` (in uv units) alternating between two colours.
    Checker {
        /// Colour of the squares where `⌊u/size⌋ + ⌊v/size⌋` is even.
        even: Color,
        /// Colour of the other squares.
        odd: Color,
        /// Side of a square, uv units.
        size: f64,
    },
    /// A picture, repeated every `size` uv units.
    Image(ImageTexture),
}

/// A decoded image, stored as linear colours (each 8-bit channel divided by 255).
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    /// Where it was loaded from.
    pub path: PathBuf,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major texels, the top row first.
    pub texels: Vec<Color>,
    /// The uv length the image spans before it repeats.
    pub size: f64,
}

/// The colour of a checkerboard at `(u, v)`.
///
/// ```text
/// even if (⌊u/size⌋ + ⌊v/size⌋) mod 2 = 0, else odd
/// ```
#[must_use]
pub fn checker(uv: Vec2, size: f64, even: Color, odd: Color) -> Color {
    let parity = (uv.x / size).floor() + (uv.y / size).floor();
    if parity.rem_euclid(2.0) == 0.0 {
        even
    } else {
        odd
    }
}

impl ImageTexture {
    /// The texel under `(u, v)`, nearest-texel lookup with wrap-around.
    ///
    /// ```text
    /// column = ⌊frac(u/size) · width⌋,  row = ⌊frac(v/size) · height⌋   (row 0 at the top)
    /// ```
    #[must_use]
    pub fn texel(&self, uv: Vec2) -> Color {
        let s = (uv / self.size).fract_gl();
        let column = ((s.x * f64::from(self.width)) as u32).min(self.width.saturating_sub(1));
        let row = ((s.y * f64::from(self.height)) as u32).min(self.height.saturating_sub(1));
        // An empty or inconsistent texel list shows black rather than failing.
        self.texels
            .get(row as usize * self.width as usize + column as usize)
            .copied()
            .unwrap_or(Color::ZERO)
    }
}

impl Texture {
    /// The texture's colour at `(u, v)`.
    #[must_use]
    pub fn color_at(&self, uv: Vec2) -> Color {
        match self {
            Self::Checker { even, odd, size } => checker(uv, *size, *even, *odd),
            Self::Image(image) => image.texel(uv),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_alternates_across_squares_and_the_origin() {
        let (e, o) = (Color::ONE, Color::ZERO);
        assert_eq!(checker(Vec2::new(0.5, 0.5), 1.0, e, o), e);
        assert_eq!(checker(Vec2::new(1.5, 0.5), 1.0, e, o), o);
        assert_eq!(checker(Vec2::new(-0.5, 0.5), 1.0, e, o), o);
        assert_eq!(checker(Vec2::new(-0.5, -0.5), 1.0, e, o), e);
        assert_eq!(checker(Vec2::new(2.5, 0.5), 2.0, e, o), o);
    }

    #[test]
    fn image_lookup_wraps_and_starts_at_the_top_row() {
        let image = ImageTexture {
            path: PathBuf::new(),
            width: 2,
            height: 2,
            texels: vec![Color::X, Color::Y, Color::Z, Color::ONE],
            size: 1.0,
        };
        assert_eq!(image.texel(Vec2::new(0.1, 0.1)), Color::X);
        assert_eq!(image.texel(Vec2::new(0.9, 0.1)), Color::Y);
        assert_eq!(image.texel(Vec2::new(0.1, 0.9)), Color::Z);
        assert_eq!(image.texel(Vec2::new(1.9, -0.1)), Color::ONE);
    }
}
