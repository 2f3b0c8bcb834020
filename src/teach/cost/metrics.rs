//! The error metrics: how far a picture is from the reference (RMSE, PSNR, the largest
//! channel difference and the share of pixels off by more than 1/255, all on colours clamped
//! to `[0, 1]`), which setting of an axis is the cheapest within 1/255, and which settings
//! are on the Pareto front of time against error.

use serde::Serialize;

use crate::ground::math::Color;
use crate::tracer::render::Image;

/// One eighth-bit step: the tolerance of "within 1/255".
pub const ONE_STEP: f64 = 1.0 / 255.0;

/// How far a picture is from the reference (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ImageError {
    /// Root mean square difference over every pixel and channel.
    pub rmse: f64,
    /// Peak signal-to-noise ratio in dB, peak 1; `None` (JSON `null`) for identical pictures.
    pub psnr_db: Option<f64>,
    /// The largest difference of any channel of any pixel.
    pub max_difference: f64,
    /// Share of the pixels (0 to 1) where some channel differs by more than 1/255.
    pub share_over_one_step: f64,
}

/// The largest share of pixels that may differ by more than 1/255 in a setting that is
/// still "within 1/255" of the reference.
pub const STRAY_SHARE: f64 = 0.01;

impl ImageError {
    /// True when at most [`STRAY_SHARE`] of the pixels differ by more than 1/255.
    #[must_use]
    pub fn within_one_step(&self) -> bool {
        self.share_over_one_step <= STRAY_SHARE
    }
}

/// The largest channel difference of two colours, after clamping both to `[0, 1]`.
///
/// ```text
/// d = max over r, g, b of |clamp(a) − clamp(b)|
/// ```
#[must_use]
pub fn pixel_difference(a: Color, b: Color) -> f64 {
    let clamp = |c: Color| c.clamp(Color::ZERO, Color::ONE);
    (clamp(a) - clamp(b)).abs().max_element()
}

/// The error of `image` against `reference` (same size).
///
/// ```text
/// RMSE = √(Σ d² / 3N),  PSNR = 20 log10(1 / RMSE),  max = max d,  >1/255 = #{pixels with max d > 1/255} / N
/// ```
///
/// # Panics
/// If the images differ in size.
#[must_use]
pub fn image_error(image: &Image, reference: &Image) -> ImageError {
    assert_eq!(
        (image.width, image.height),
        (reference.width, reference.height)
    );
    let clamp = |c: Color| c.clamp(Color::ZERO, Color::ONE);
    let mut sum_squares = 0.0;
    let mut max_difference: f64 = 0.0;
    let mut over = 0usize;
    for (&a, &b) in image.pixels.iter().zip(&reference.pixels) {
        let d = (clamp(a) - clamp(b)).abs();
        sum_squares += d.length_squared();
        max_difference = max_difference.max(d.max_element());
        if d.max_element() > ONE_STEP {
            over += 1;
        }
    }
    let count = image.pixels.len().max(1) as f64;
    let rmse = (sum_squares / (3.0 * count)).sqrt();
    ImageError {
        rmse,
        psnr_db: (rmse > 0.0).then(|| -20.0 * rmse.log10()),
        max_difference,
        share_over_one_step: over as f64 / count,
    }
}

/// The settings on the Pareto front of one axis: no other setting is both faster and more
/// accurate. Indices into `points`, fastest first.
///
/// ```text
/// sort by time; keep a point when its error is below that of every faster point
/// ```
#[must_use]
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if points[i].1 < best {
            best = points[i].1;
            front.push(i);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: Vec<Color>) -> Image {
        Image {
            width: pixels.len() as u32,
            height: 1,
            pixels,
        }
    }

    #[test]
    fn image_error_by_hand() {
        // One pixel off by 0.3 in red only, one identical: Σd² = 0.09 over 6 channels.
        let a = image(vec![Color::new(0.5, 0.2, 0.2), Color::splat(0.7)]);
        let b = image(vec![Color::new(0.2, 0.2, 0.2), Color::splat(0.7)]);
        let e = image_error(&a, &b);
        assert!((e.rmse - (0.09f64 / 6.0).sqrt()).abs() < 1e-15);
        assert!((e.psnr_db.unwrap() - (-20.0 * (0.015f64).sqrt().log10())).abs() < 1e-12);
        assert!((e.max_difference - 0.3).abs() < 1e-15);
        assert_eq!(e.share_over_one_step, 0.5);
        assert!(!e.within_one_step());
    }

    #[test]
    fn identical_pictures_have_no_psnr_and_clamping_hides_overflow() {
        let a = image(vec![Color::new(1.5, 0.0, -0.1)]);
        let b = image(vec![Color::new(1.0, 0.0, 0.0)]);
        let e = image_error(&a, &b);
        assert_eq!(e.rmse, 0.0);
        assert_eq!(e.psnr_db, None);
        assert!(e.within_one_step());
        // A difference of exactly one step is within it; a little more is not.
        let c = image(vec![Color::new(1.0 - ONE_STEP, 0.0, 0.0)]);
        assert_eq!(image_error(&c, &b).share_over_one_step, 0.0);
        let d = image(vec![Color::new(1.0 - 1.5 * ONE_STEP, 0.0, 0.0)]);
        assert_eq!(image_error(&d, &b).share_over_one_step, 1.0);
    }

    #[test]
    fn pareto_front_keeps_the_undominated() {
        // (time, error): b is slower and worse than a, so it is dominated.
        let points = [(1.0, 0.5), (2.0, 0.6), (3.0, 0.1), (0.5, 0.9), (4.0, 0.1)];
        assert_eq!(pareto_front(&points), vec![3, 0, 2]);
    }
}
