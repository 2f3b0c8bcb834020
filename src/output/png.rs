//! The render as a PNG: each channel stored as `round(255 · clamp(c, 0, 1))`, linear by
//! default (so a student can check a pixel by hand), or through the sRGB curve.

use std::path::Path;

use crate::error::{Error, Result};
use crate::math::{quantize, srgb_encode};
use crate::render::Image;

/// The 8-bit RGB bytes of an image, row by row.
#[must_use]
pub fn to_rgb8(image: &Image, srgb: bool) -> Vec<u8> {
    let encode = |c: f64| {
        if srgb {
            quantize(srgb_encode(c))
        } else {
            quantize(c)
        }
    };
    image
        .pixels
        .iter()
        .flat_map(|p| [encode(p.x), encode(p.y), encode(p.z)])
        .collect()
}

/// Encodes 8-bit RGB bytes as PNG.
///
/// # Errors
/// [`Error::Write`] if encoding fails.
pub fn encode_png(width: u32, height: u32, rgb: &[u8], path: &Path) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(encoder, rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(bytes)
}

/// Writes the image as a PNG, atomically.
///
/// # Errors
/// [`Error::Write`] if the file cannot be written.
pub fn write_png(image: &Image, path: &Path, srgb: bool) -> Result<()> {
    let bytes = encode_png(image.width, image.height, &to_rgb8(image, srgb), path)?;
    super::atomic::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Color;

    #[test]
    fn bytes_are_the_quantised_channels() {
        let image = Image {
            width: 2,
            height: 1,
            pixels: vec![Color::new(0.0, 0.5, 1.0), Color::new(2.0, -1.0, 0.2)],
        };
        assert_eq!(to_rgb8(&image, false), vec![0, 128, 255, 255, 0, 51]);
        assert_eq!(to_rgb8(&image, true)[1], quantize(srgb_encode(0.5)));
    }
}
