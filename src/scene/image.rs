//! Reading an image texture (slide 21's "picture"), within limits: only a regular file is
//! opened (a pipe or a device as a texture would block or never end), its decoded size is
//! read from its header and checked against the texels the scene has left before any
//! texel is decoded, and the decoder itself is held to that size. Textures are read with
//! the `image` crate, in the formats [`TEXTURE_FORMATS`] names; the PNG decoding of the
//! tracer's own pictures ([`decode_png`]) serves the commands that compare them.

use std::path::Path;

use crate::ground::math::Color;

use crate::scene::texture::ImageTexture;

/// The picture formats a texture may be in, as `scenes/README.md` lists them: what the
/// `image` crate is built to read here (the `textures` feature, on by default).
#[cfg(feature = "textures")]
pub const TEXTURE_FORMATS: &[&str] = &["PNG", "JPEG"];

/// The picture formats a texture may be in: without the `textures` feature, PNG only.
#[cfg(not(feature = "textures"))]
pub const TEXTURE_FORMATS: &[&str] = &["PNG"];

/// Why an image texture was not loaded, in words for the scene's error at `path`.
pub(super) type Refusal = String;

/// Loads the image at `full` (the file's `given` path joined to the scene's folder) as a
/// texture repeated every `size` uv units, if its texels and the `*used` texels of the
/// textures loaded before it are at most `limit`; its texels are then added to `*used`.
///
/// # Errors
/// What is wrong, naming the file: not a regular file, unreadable, not an image, or larger
/// than the texels left (with the flag that raises the limit).
pub(super) fn load_image_texture(
    full: &Path,
    given: &Path,
    size: f64,
    (used, limit): (&mut u64, u64),
) -> Result<ImageTexture, Refusal> {
    // The scene's folder is only mentioned for a path that is relative to it.
    let shown = if given.is_absolute() {
        format!("\"{}\"", full.display())
    } else {
        format!(
            "\"{}\" (the path is relative to the scene's folder)",
            full.display()
        )
    };
    let cannot = |why: String| format!("cannot load {shown}: {why}");
    let metadata = std::fs::metadata(full).map_err(|e| cannot(e.to_string()))?;
    if !metadata.is_file() {
        let what = if metadata.is_dir() {
            "it is a folder"
        } else {
            "it is not a regular file (a pipe or a device)"
        };
        return Err(cannot(format!(
            "{what}; a texture is a picture file ({})",
            TEXTURE_FORMATS.join(" or ")
        )));
    }
    let mut total = *used;
    let (width, height, rgb) = decode_texture_within(full, |width, height| {
        let texels = u64::from(width) * u64::from(height);
        total = used.saturating_add(texels);
        if total > limit {
            let others = if *used > 0 {
                format!(" (with the {used} of the textures before it, {total})")
            } else {
                String::new()
            };
            return Err(format!(
                "it is {width}×{height} = {texels} texels{others}, more than the limit of {limit} \
                 for all textures together; pass --max-texture-pixels {total} to allow it"
            ));
        }
        Ok(())
    })
    .map_err(cannot)?;
    *used = total;
    let texels = rgb
        .chunks_exact(3)
        .map(|p| Color::new(p[0].into(), p[1].into(), p[2].into()) / 255.0)
        .collect();
    Ok(ImageTexture {
        path: full.to_path_buf(),
        width,
        height,
        texels,
        size,
    })
}

/// Reads a picture file in one of the [`TEXTURE_FORMATS`] (found from its first bytes) as
/// 8-bit RGB, as [`decode_png_within`] does: its header's width and height are handed to
/// `accept` before anything is decoded, and the decoder is then held to that size (no wider,
/// no higher, and no more memory than 12 bytes a pixel, at least 1 MiB).
///
/// # Errors
/// What the file or the decoder reported, as text, or `accept`'s refusal.
#[cfg(feature = "textures")]
pub fn decode_texture_within(
    path: &Path,
    accept: impl FnOnce(u32, u32) -> std::result::Result<(), String>,
) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    let open = || -> std::result::Result<_, String> {
        let reader = image::ImageReader::open(path).map_err(|e| e.to_string())?;
        let reader = reader.with_guessed_format().map_err(|e| e.to_string())?;
        if reader.format().is_none() {
            return Err(format!(
                "it is not a picture in a format textures are read in ({})",
                TEXTURE_FORMATS.join(", ")
            ));
        }
        Ok(reader)
    };
    let (width, height) = open()?.into_dimensions().map_err(|e| e.to_string())?;
    accept(width, height)?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    limits.max_alloc = Some(
        (u64::from(width) * u64::from(height))
            .saturating_mul(12)
            .max(1 << 20),
    );
    let mut reader = open()?;
    reader.limits(limits);
    let picture = reader.decode().map_err(|e| e.to_string())?;
    let rgb = picture.into_rgb8();
    Ok((rgb.width(), rgb.height(), rgb.into_raw()))
}

/// Reads a PNG texture ([`decode_png_within`]): without the `textures` feature, the one
/// format textures are read in.
///
/// # Errors
/// As [`decode_png_within`].
#[cfg(not(feature = "textures"))]
pub fn decode_texture_within(
    path: &Path,
    accept: impl FnOnce(u32, u32) -> std::result::Result<(), String>,
) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    decode_png_within(path, accept)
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
    decode_png_from(std::io::BufReader::new(file), accept)
}

/// [`decode_png_within`] for a PNG already read into memory.
///
/// # Errors
/// As [`decode_png_within`].
pub fn decode_png_bytes_within(
    bytes: &[u8],
    accept: impl FnOnce(u32, u32) -> std::result::Result<(), String>,
) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    decode_png_from(std::io::Cursor::new(bytes), accept)
}

fn decode_png_from<R: std::io::BufRead + std::io::Seek>(
    source: R,
    accept: impl FnOnce(u32, u32) -> std::result::Result<(), String>,
) -> std::result::Result<(u32, u32, Vec<u8>), String> {
    let mut decoder = png::Decoder::new(source);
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
