//! Two pictures compared pixel by pixel: RMSE, PSNR, the largest difference and a heat map.

use serde::Serialize;

use crate::ground::error::{Error, Result};
use crate::teach::cost::{heat_map, image_error, ImageError};
use crate::tracer::render::Image;

/// What [`diff_images`] finds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ImageDiff {
    /// Width and height of both pictures.
    pub size: [u32; 2],
    /// RMSE, PSNR, the largest channel difference and the share of pixels off by more than
    /// 1/255, with channels in `[0, 1]`.
    pub error: ImageError,
    /// Pixels that differ at all.
    pub differing_pixels: usize,
}

impl ImageDiff {
    /// True when the pictures are identical.
    #[must_use]
    pub fn is_same(&self) -> bool {
        self.differing_pixels == 0
    }
}

/// Compares picture `a` with picture `b` (the same size), and their heat map: `a`'s
/// difference from `b`, pixel by pixel, over `b` in dim grey (see [`crate::teach::cost::heat_color`]).
///
/// # Errors
/// [`Error::Usage`] if the pictures differ in size.
pub fn diff_images(a: &Image, b: &Image) -> Result<(ImageDiff, Image)> {
    if (a.width, a.height) != (b.width, b.height) {
        return Err(Error::Usage(format!(
            "the pictures differ in size: {}×{} and {}×{}",
            a.width, a.height, b.width, b.height
        )));
    }
    let error = image_error(a, b);
    let differing_pixels = a
        .pixels
        .iter()
        .zip(&b.pixels)
        .filter(|(x, y)| x != y)
        .count();
    Ok((
        ImageDiff {
            size: [a.width, a.height],
            error,
            differing_pixels,
        },
        heat_map(a, b),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Vec3;

    #[test]
    fn images_compare_by_their_channels() {
        let a = Image {
            width: 2,
            height: 1,
            pixels: vec![Vec3::ZERO, Vec3::splat(0.5)],
        };
        let mut b = a.clone();
        let (same, _) = diff_images(&a, &b).unwrap();
        assert!(same.is_same());
        assert_eq!(same.error.psnr_db, None);
        b.pixels[1] = Vec3::new(0.5, 0.5, 0.8);
        let (diff, heat) = diff_images(&a, &b).unwrap();
        assert_eq!(diff.differing_pixels, 1);
        assert!((diff.error.max_difference - 0.3).abs() < 1e-15);
        // RMSE = √(0.3² / 6).
        assert!((diff.error.rmse - (0.09f64 / 6.0).sqrt()).abs() < 1e-15);
        assert_eq!(heat.pixels.len(), 2);
    }

    #[test]
    fn pictures_of_different_sizes_are_refused() {
        let a = Image {
            width: 2,
            height: 1,
            pixels: vec![Vec3::ZERO; 2],
        };
        let b = Image {
            width: 1,
            height: 2,
            pixels: vec![Vec3::ZERO; 2],
        };
        assert!(matches!(diff_images(&a, &b), Err(Error::Usage(_))));
    }
}
