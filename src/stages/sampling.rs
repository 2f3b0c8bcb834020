//! Where the viewing rays of a pixel pass: antialiasing by several rays per pixel.
//!
//! Two ways, both deterministic (no random numbers: a pixel traced twice gives the same
//! colour bit for bit):
//!
//! - [`Sampling::Grid`]: an `n × n` regular grid inside the pixel, averaged.
//! - [`Sampling::Adaptive`]: Whitted's own antialiasing (1980). Trace the pixel's four
//!   corners; where their colours differ by more than a threshold, split the square into
//!   four and trace the new corners, down to a depth limit. Flat regions cost four rays a
//!   pixel, edges get as many as they need.

use crate::ground::math::Color;

/// How a pixel is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// An `n × n` regular grid of viewing rays, averaged (`n = 1`: the pixel's centre).
    Grid(u32),
    /// Adaptive subdivision of the pixel (Whitted 1980); see [`adaptive_pixel`].
    Adaptive {
        /// A square is split when the colours at its corners differ by more than this in
        /// some channel ([`corner_spread`]).
        threshold: f64,
        /// The deepest split: at most `2^depth × 2^depth` sub-squares, whose corners are
        /// `(2^depth + 1)²` viewing rays. 0 traces the four corners only.
        depth: u32,
    },
}

/// Which antialiasing `--aa` asks for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Antialiasing {
    /// The regular N×N grid of --samples N.
    #[default]
    Grid,
    /// Whitted's adaptive subdivision (see --aa-threshold and --aa-depth).
    Adaptive,
}

/// The default `--aa-threshold`: a square is split when its corners differ by more than
/// this in some channel.
pub const DEFAULT_ADAPTIVE_THRESHOLD: f64 = 0.02;

/// The default `--aa-depth`: at most 4 × 4 sub-squares, 25 viewing rays per pixel.
pub const DEFAULT_ADAPTIVE_DEPTH: u32 = 2;

/// The deepest split [`Sampling::Adaptive`] allows: 64 × 64 sub-squares, 4225 corners.
pub const MAX_ADAPTIVE_DEPTH: u32 = 6;

impl Default for Sampling {
    fn default() -> Self {
        Self::Grid(1)
    }
}

impl Sampling {
    /// The pixel's colour, from `shade(sx, sy)`: the colour of the viewing ray through image
    /// position `(sx, sy)` (pixel units; `(x + 0.5, y + 0.5)` is the centre of pixel `(x, y)`).
    ///
    /// `shade` is called once per viewing ray, in a fixed order: the grid row by row, or
    /// for adaptive sampling the order described in [`adaptive_pixel`].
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
            Self::Adaptive { threshold, depth } => adaptive_pixel(x, y, threshold, depth, shade),
        }
    }

    /// The most viewing rays one pixel can take: `n²` for a grid, `(2^depth + 1)²` for
    /// adaptive sampling (every square split down to the limit).
    #[must_use]
    pub fn max_rays_per_pixel(self) -> u64 {
        match self {
            Self::Grid(n) => u64::from(n) * u64::from(n),
            Self::Adaptive { depth, .. } => {
                let side = (1u64 << depth.min(MAX_ADAPTIVE_DEPTH)) + 1;
                side * side
            }
        }
    }

    /// The weight of each viewing ray in the pixel's colour, given the colours the rays
    /// brought back in the order they were traced: `1/n²` each for a grid,
    /// [`adaptive_weights`] for adaptive sampling.
    ///
    /// ```text
    /// pixel = the colour of its one viewing ray
    /// pixel = Σ wᵢ cᵢ
    /// ```
    #[must_use]
    pub fn sample_weights(self, colors: &[Color]) -> Vec<f64> {
        match self {
            Self::Grid(_) => vec![1.0 / colors.len().max(1) as f64; colors.len()],
            Self::Adaptive { threshold, depth } => adaptive_weights(threshold, depth, colors)
                .unwrap_or_else(|| vec![1.0 / colors.len().max(1) as f64; colors.len()]),
        }
    }

    /// A short name: `1`, `3x3`, `adaptive(0.02, 2)`.
    #[must_use]
    pub fn label(self) -> String {
        match self {
            Self::Grid(1) => "1".to_string(),
            Self::Grid(n) => format!("{n}x{n}"),
            Self::Adaptive { threshold, depth } => format!("adaptive({threshold}, {depth})"),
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

/// How much the colours at a square's four corners differ: the largest range of any channel.
///
/// ```text
/// spread = max over r, g, b of ( max of the 4 corners − min of the 4 corners )
/// ```
/// Whitted (1980) split a square "when the intensities at its corners differ by too much";
/// taking the channel range makes a change of hue count as much as a change of brightness.
#[must_use]
pub fn corner_spread(corners: [Color; 4]) -> f64 {
    let low = corners[0].min(corners[1]).min(corners[2]).min(corners[3]);
    let high = corners[0].max(corners[1]).max(corners[2]).max(corners[3]);
    (high - low).max_element()
}

/// Whitted's adaptive antialiasing of pixel `(x, y)`.
///
/// ```text
/// square(S) = average of S's 4 corner colours                if spread ≤ threshold or S is at the depth limit
///           = ¼ (square(S1) + square(S2) + square(S3) + square(S4))   otherwise (S split into quarters)
/// pixel     = square(the whole pixel)
/// ```
/// So the pixel's colour is the area-weighted average of the leaf squares, each leaf
/// counting as the mean of its four corners; equivalently `Σ wᵢ cᵢ` over the viewing rays,
/// where a ray's weight `wᵢ` is the sum of `area / 4` over the leaf squares it is a corner
/// of (the weights add up to 1).
///
/// Corners are the points `(x + i/m, y + j/m)` with `m = 2^depth` and `i, j` in `0..=m`,
/// exact in floating point. Each is traced at most once, and a corner shared by
/// neighbouring squares of the pixel is reused. Order: the pixel's corners top-left,
/// top-right, bottom-left, bottom-right; then, depth first, each split square's quarters
/// (top-left, top-right, bottom-left, bottom-right), tracing the corners not seen yet in
/// that same order. A pixel does not borrow corners from its neighbours, so it is traced
/// alone exactly as in a full render.
///
/// `depth` is capped at [`MAX_ADAPTIVE_DEPTH`]. A NaN `threshold` never splits.
pub fn adaptive_pixel(
    x: u32,
    y: u32,
    threshold: f64,
    depth: u32,
    mut shade: impl FnMut(f64, f64) -> Color,
) -> Color {
    let depth = depth.min(MAX_ADAPTIVE_DEPTH);
    let m = 1usize << depth;
    let mut corners: Vec<Option<Color>> = vec![None; (m + 1) * (m + 1)];
    let scale = 1.0 / m as f64;
    let mut corner = |i: usize, j: usize| -> Color {
        let slot = &mut corners[j * (m + 1) + i];
        *slot.get_or_insert_with(|| {
            shade(
                f64::from(x) + i as f64 * scale,
                f64::from(y) + j as f64 * scale,
            )
        })
    };
    refine(&mut corner, &mut |_, _| {}, 0, 0, m, threshold)
}

/// The weight of each viewing ray of an adaptively sampled pixel, from the colours its
/// viewing rays brought back in the order [`adaptive_pixel`] traced them.
///
/// ```text
/// wᵢ = Σ area(S) / 4 over the leaf squares S that ray i is a corner of     (Σ wᵢ = 1)
/// ```
/// The subdivision is replayed on the recorded colours, so it splits exactly where the
/// pixel's own subdivision split. `None` if `colors` is not such a list.
#[must_use]
pub fn adaptive_weights(threshold: f64, depth: u32, colors: &[Color]) -> Option<Vec<f64>> {
    let depth = depth.min(MAX_ADAPTIVE_DEPTH);
    let m = 1usize << depth;
    let mut order: Vec<Option<usize>> = vec![None; (m + 1) * (m + 1)];
    let mut next = 0;
    let mut short = false;
    let mut corner = |i: usize, j: usize| -> Color {
        let slot = &mut order[j * (m + 1) + i];
        let index = *slot.get_or_insert_with(|| {
            next += 1;
            next - 1
        });
        colors.get(index).copied().unwrap_or_else(|| {
            short = true;
            Color::ZERO
        })
    };
    let mut leaves = Vec::new();
    refine(
        &mut corner,
        &mut |corners, size| leaves.push((corners, size)),
        0,
        0,
        m,
        threshold,
    );
    if short || next != colors.len() {
        return None;
    }
    let mut weights = vec![0.0; colors.len()];
    let cell = 1.0 / (m as f64 * m as f64);
    for (corners, size) in leaves {
        let quarter = (size * size) as f64 * cell * 0.25;
        for (i, j) in corners {
            if let Some(index) = order[j * (m + 1) + i] {
                weights[index] += quarter;
            }
        }
    }
    Some(weights)
}

/// The colour of the square with top-left corner `(i, j)` and side `size` (in steps of
/// `1/m`), splitting while its corners differ by more than `threshold` and `size > 1`.
/// `leaf(corners, size)` is called for every square that is not split.
fn refine(
    corner: &mut impl FnMut(usize, usize) -> Color,
    leaf: &mut impl FnMut([(usize, usize); 4], usize),
    i: usize,
    j: usize,
    size: usize,
    threshold: f64,
) -> Color {
    let colors = [
        corner(i, j),
        corner(i + size, j),
        corner(i, j + size),
        corner(i + size, j + size),
    ];
    // A NaN threshold compares false: no split.
    let differ = corner_spread(colors) > threshold;
    if size == 1 || !differ {
        leaf(
            [(i, j), (i + size, j), (i, j + size), (i + size, j + size)],
            size,
        );
        return (colors[0] + colors[1] + colors[2] + colors[3]) * 0.25;
    }
    let half = size / 2;
    let quarters = [
        refine(corner, leaf, i, j, half, threshold),
        refine(corner, leaf, i + half, j, half, threshold),
        refine(corner, leaf, i, j + half, half, threshold),
        refine(corner, leaf, i + half, j + half, half, threshold),
    ];
    (quarters[0] + quarters[1] + quarters[2] + quarters[3]) * 0.25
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

    #[test]
    fn corner_spread_is_the_largest_channel_range() {
        let c = [
            Color::new(0.1, 0.5, 0.0),
            Color::new(0.2, 0.5, 0.0),
            Color::new(0.1, 0.9, 0.0),
            Color::new(0.1, 0.5, 0.3),
        ];
        assert!((corner_spread(c) - 0.4).abs() < 1e-15);
        assert_eq!(corner_spread([Color::ONE; 4]), 0.0);
    }

    #[test]
    fn a_flat_pixel_costs_its_four_corners() {
        let mut traced = Vec::new();
        let c = adaptive_pixel(2, 5, 0.01, 3, |sx, sy| {
            traced.push((sx, sy));
            Color::splat(0.25)
        });
        assert_eq!(c, Color::splat(0.25));
        assert_eq!(traced, vec![(2.0, 5.0), (3.0, 5.0), (2.0, 6.0), (3.0, 6.0)]);
    }

    #[test]
    fn an_edge_is_split_and_corners_are_traced_once() {
        // A vertical edge at sx = 0.3: white to its left. Depth 1 splits the pixel once.
        let mut traced = Vec::new();
        let c = adaptive_pixel(0, 0, 0.1, 1, |sx, sy| {
            traced.push((sx, sy));
            Color::splat(if sx < 0.3 { 1.0 } else { 0.0 })
        });
        // 3 × 3 corners, each traced once, in the documented order.
        assert_eq!(
            traced,
            vec![
                (0.0, 0.0),
                (1.0, 0.0),
                (0.0, 1.0),
                (1.0, 1.0),
                (0.5, 0.0),
                (0.0, 0.5),
                (0.5, 0.5),
                (1.0, 0.5),
                (0.5, 1.0),
            ]
        );
        // Left quarters: corners 1, 0, 1, 0 → 0.5 each; right quarters: all 0.
        // Pixel = (0.5 + 0 + 0.5 + 0) / 4 = 0.25 (the exact coverage is 0.3).
        assert_eq!(c, Color::splat(0.25));
    }

    #[test]
    fn deeper_splits_approach_the_coverage() {
        // An edge at sx = 0.3 covers 30% of the pixel; each extra level halves the error.
        let coverage = |depth| {
            adaptive_pixel(0, 0, 0.1, depth, |sx, _| {
                Color::splat(if sx < 0.3 { 1.0 } else { 0.0 })
            })
            .x
        };
        let errors: Vec<f64> = (1..=5).map(|d| (coverage(d) - 0.3).abs()).collect();
        assert!(errors[4] < 0.02, "{errors:?}");
        assert!(errors[4] < errors[0]);
    }

    #[test]
    fn adaptive_weights_rebuild_the_pixel() {
        // The edge pixel of the test above: the weights times the colours give its colour.
        let shade = |sx: f64, _sy: f64| Color::new(if sx < 0.3 { 1.0 } else { 0.0 }, sx, 0.5);
        let mut colors = Vec::new();
        let pixel = adaptive_pixel(0, 0, 0.1, 2, |sx, sy| {
            colors.push(shade(sx, sy));
            shade(sx, sy)
        });
        let weights = adaptive_weights(0.1, 2, &colors).unwrap();
        assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let rebuilt: Color = weights.iter().zip(&colors).map(|(w, c)| *w * *c).sum();
        assert!(
            (rebuilt - pixel).abs().max_element() < 1e-15,
            "{rebuilt} {pixel}"
        );
        // A flat pixel: four corners of a quarter each.
        assert_eq!(
            adaptive_weights(0.1, 2, &[Color::ONE; 4]),
            Some(vec![0.25; 4])
        );
        assert_eq!(adaptive_weights(0.1, 2, &[Color::ONE; 3]), None);
    }

    #[test]
    fn weights_add_up_to_one_and_depth_is_capped() {
        // A checkerboard of tiny squares splits everywhere: every corner of the finest
        // grid is traced, and a constant colour still comes back unchanged.
        let mut count = 0;
        let c = adaptive_pixel(0, 0, 0.0, 40, |sx, sy| {
            count += 1;
            let odd = ((sx * 1e3) as i64 + (sy * 1e3) as i64) % 2 == 1;
            Color::splat(if odd { 1.0 } else { 0.0 })
        });
        assert!(count <= 65 * 65);
        assert!(c.x >= 0.0 && c.x <= 1.0);
        let mut flat = 0;
        let white = adaptive_pixel(0, 0, -1.0, 2, |_, _| {
            flat += 1;
            Color::ONE
        });
        assert_eq!((white, flat), (Color::ONE, 25), "threshold < 0 splits all");
        assert_eq!(
            Sampling::Adaptive {
                threshold: 0.0,
                depth: 2
            }
            .max_rays_per_pixel(),
            25
        );
    }
}
