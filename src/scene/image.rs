//! Reading an image texture (slide 21's "picture"), within limits: only a regular file is
//! opened (a pipe or a device as a texture would block or never end), its decoded size is
//! read from its header and checked against the texels the scene has left before any
//! texel is decoded, and the decoder itself is held to that size.

use std::path::Path;

use crate::ground::math::Color;
use crate::scene::texture::ImageTexture;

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
        return Err(cannot(format!("{what}; a texture is a PNG file")));
    }
    let mut total = *used;
    let (width, height, rgb) = crate::output::png::decode_png_within(full, |width, height| {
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
