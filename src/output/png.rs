//! The render as a PNG: each channel stored as `round(255 · clamp(c, 0, 1))`, linear by
//! default (so a student can check a pixel by hand), or through the sRGB curve.

use std::path::Path;

use crate::ground::error::{Error, Result};
use crate::ground::math::{quantize, srgb_encode};
use crate::tracer::render::Image;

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

/// How hard the PNG encoder works to make the file small (`render --png`): the pixels
/// are the same at every setting, only the time and the file's size differ.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum PngCompression {
    /// A deflate made for PNG: several times faster, files somewhat larger.
    Fast,
    /// The encoder's default balance of time and size.
    #[default]
    Balanced,
    /// The smallest files, slowest.
    High,
}

impl PngCompression {
    fn setting(self) -> png::Compression {
        match self {
            Self::Fast => png::Compression::Fast,
            Self::Balanced => png::Compression::Balanced,
            Self::High => png::Compression::High,
        }
    }
}

/// Encodes 8-bit RGB bytes as PNG.
///
/// # Errors
/// [`Error::Write`] if encoding fails.
pub fn encode_png(width: u32, height: u32, rgb: &[u8], path: &Path) -> Result<Vec<u8>> {
    encode_png_with(width, height, rgb, path, PngCompression::default())
}

/// [`encode_png`] at the given compression.
///
/// # Errors
/// [`Error::Write`] if encoding fails.
pub fn encode_png_with(
    width: u32,
    height: u32,
    rgb: &[u8],
    path: &Path,
    compression: PngCompression,
) -> Result<Vec<u8>> {
    let fail = |e: png::EncodingError| Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(compression.setting());
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(rgb).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(bytes)
}

/// Writes the image as a PNG, atomically.
///
/// # Errors
/// [`Error::Write`] if the file cannot be written.
pub fn write_png(image: &Image, path: &Path, srgb: bool) -> Result<()> {
    write_png_with(image, path, srgb, PngCompression::default())
}

/// [`write_png`] at the given compression.
///
/// # Errors
/// [`Error::Write`] if the file cannot be written.
pub fn write_png_with(
    image: &Image,
    path: &Path,
    srgb: bool,
    compression: PngCompression,
) -> Result<()> {
    let rgb = to_rgb8(image, srgb);
    let bytes = encode_png_with(image.width, image.height, &rgb, path, compression)?;
    super::atomic::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::Color;
    use crate::scene::image::{decode_png, decode_png_within};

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

    #[test]
    fn every_compression_stores_the_same_pixels() {
        // A picture with smooth and noisy parts, so that the settings make different files.
        let rgb: Vec<u8> = (0..64 * 48 * 3u32)
            .map(|i| {
                if i % 7 == 0 {
                    (i * 31 % 251) as u8
                } else {
                    (i / 97) as u8
                }
            })
            .collect();
        let dir = std::env::temp_dir().join(format!("whitted-png-c-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.png");
        let files: Vec<Vec<u8>> = [
            PngCompression::Fast,
            PngCompression::Balanced,
            PngCompression::High,
        ]
        .iter()
        .map(|&c| encode_png_with(64, 48, &rgb, &path, c).unwrap())
        .collect();
        assert_ne!(files[0], files[1], "fast must be a different encoding");
        for file in &files {
            std::fs::write(&path, file).unwrap();
            assert_eq!(decode_png(&path), Ok((64, 48, rgb.clone())));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_written_png_reads_back_byte_for_byte() {
        let rgb: Vec<u8> = (0..2 * 3 * 3).map(|i| (i * 13) as u8).collect();
        let dir = std::env::temp_dir().join(format!("whitted-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("back.png");
        std::fs::write(&path, encode_png(3, 2, &rgb, &path).unwrap()).unwrap();
        assert_eq!(decode_png(&path), Ok((3, 2, rgb.clone())));
        assert!(decode_png(&dir.join("missing.png")).is_err());
        // The size from the header is offered before any pixel is decoded.
        let mut offered = None;
        let refused = decode_png_within(&path, |w, h| {
            offered = Some((w, h));
            Err("too large".into())
        });
        assert_eq!(refused, Err("too large".to_string()));
        assert_eq!(offered, Some((3, 2)));
        assert_eq!(decode_png_within(&path, |_, _| Ok(())), Ok((3, 2, rgb)));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
