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

/// Encodes 8-bit RGB bytes as PNG.
///
/// # Errors
/// [`Error::Write`] if encoding fails.
pub fn encode_png(width: u32, height: u32, rgb: &[u8], path: &Path) -> Result<Vec<u8>> {
    let fail = |e: png::EncodingError| Error::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(rgb).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(bytes)
}

/// Reads a PNG file as 8-bit RGB: its width, height and bytes, row by row. Palettes,
/// grey levels and 16-bit channels are converted; an alpha channel is dropped.
///
/// # Errors
/// What the file or the decoder reported, as text.
pub fn decode_png(path: &Path) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    decode_png_within(path, |_, _| Ok(()))
}

/// [`decode_png`], with the picture's width and height, read from its header, first handed
/// to `accept`: when it refuses them, nothing is decoded and its reason is the error.
/// Otherwise the decoder may allocate no more than the picture needs (up to 16 bits in 4
/// channels, and its 8-bit RGB copy: 11 bytes a pixel, at least 1 MiB).
///
/// # Errors
/// What the file or the decoder reported, as text, or `accept`'s refusal.
pub fn decode_png_within(
    path: &Path,
    accept: impl FnOnce(u32, u32) -> std::result::Result<(), String>,
) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    let (width, height) = {
        let info = decoder.read_header_info().map_err(|e| e.to_string())?;
        (info.width, info.height)
    };
    accept(width, height)?;
    let pixels = u64::from(width) * u64::from(height);
    let bytes = usize::try_from(pixels.saturating_mul(11).max(1 << 20)).unwrap_or(usize::MAX);
    decoder.set_limits(png::Limits { bytes });
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(|e| e.to_string())?;
    let size = reader
        .output_buffer_size()
        .ok_or("the picture is too large to decode")?;
    let mut buffer = vec![0; size];
    let frame = reader.next_frame(&mut buffer).map_err(|e| e.to_string())?;
    let bytes = &buffer[..frame.buffer_size()];
    let rgb = match frame.color_type {
        png::ColorType::Rgb => bytes.to_vec(),
        png::ColorType::Rgba => bytes
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
        png::ColorType::Grayscale => bytes.iter().flat_map(|&g| [g, g, g]).collect(),
        png::ColorType::GrayscaleAlpha => bytes
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0]])
            .collect(),
        png::ColorType::Indexed => return Err("a palette that did not expand".into()),
    };
    Ok((frame.width, frame.height, rgb))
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
    use crate::ground::math::Color;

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
