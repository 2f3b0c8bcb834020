//! Where the viewing rays of a pixel pass: antialiasing by several rays per pixel.

use crate::math::Color;

/// How a pixel is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// An `n × n` regular grid of viewing rays, averaged (`n = 1`: the pixel's centre).
    Grid(u32),
}

impl Default for Sampling {
    fn default() -> Self {
        Self::Grid(1)
    }
}

impl Sampling {
    /// The pixel's colour, from `shade(sx, sy)`: the colour of the viewing ray through image
    /// position `(sx, sy)` (pixel units; `(x + 0.5, y + 0.5)` is the centre of pixel `(x, y)`).
    pub fn pixel_color(self, x: u32, y: u32, mut shade: impl FnMut(f64, f64) -> Color) -> Color {
        match self {
            Self::Grid(n) => {
                // A grid of 0 would average nothing: it is taken as 1.
                let n = n.max(1);
                let mut sum = Color::ZERO;
                for (sx, sy) in sample_grid(x, y, n) {
                    sum += shade(sx, sy);
                }
                sum / (f64::from(n) * f64::from(n))
            }
        }
    }
}

/// Image positions of the `n × n` regular grid of samples inside pixel `(x, y)`, row by row.
///
/// ```text
/// (x + (i + 0.5)/n,  y + (j + 0.5)/n),   j = 0..n (rows), i = 0..n (columns)
/// ```
/// With `n = 1` it is the pixel's centre.
pub fn sample_grid(x: u32, y: u32, n: u32) -> impl Iterator<Item = (f64, f64)> {
    let step = 1.0 / f64::from(n);
    (0..n).flat_map(move |j| {
        (0..n).map(move |i| {
            (
                f64::from(x) + (f64::from(i) + 0.5) * step,
                f64::from(y) + (f64::from(j) + 0.5) * step,
            )
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_grid_is_the_centre_for_one_and_regular_for_more() {
        assert_eq!(sample_grid(3, 4, 1).collect::<Vec<_>>(), vec![(3.5, 4.5)]);
        let grid: Vec<_> = sample_grid(0, 0, 2).collect();
        assert_eq!(
            grid,
            vec![(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)]
        );
    }

    #[test]
    fn grid_averages_its_samples() {
        let c = Sampling::Grid(2)
            .pixel_color(0, 0, |sx, _| Color::splat(if sx < 0.5 { 1.0 } else { 0.0 }));
        assert_eq!(c, Color::splat(0.5));
    }
}
