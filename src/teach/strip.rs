//! `whitted stages`: the same scene rendered once per stage of the algorithm, as the
//! lessons add them, side by side in one labelled contact sheet.
//!
//! The tracer is not changed: each stage is a transformed copy of the scene.
//!
//! ```text
//! 1 hit or miss   every material flat (Ia = 1, Kd = 1, no lights, no Ks, Kt): Il = C
//!                 (a texture's mean colour for C)
//! 2 local         the scene with every effect off: Il from every light, no shadow rays
//! 3 + shadows     then the effects added one by one with EffectPlan::narrowed
//! 4 + reflection
//! 5 + refraction
//! 6 + textures
//! ```
//! A stage whose effect the scene does not use is skipped. Labels are drawn with a tiny
//! built-in 5×7 bitmap font, so no font file is needed.

use crate::ground::error::Result;
use crate::record::recorder::NoRecorder;
use crate::scene::effects::{Effect, Effects};
use crate::scene::Scene;
use crate::tracer::render::{render, Image, RenderOptions};
use crate::tracer::Tracer;

/// One stage: its label and the scene that shows it.
#[derive(Clone, Debug)]
pub struct StageScene {
    /// What the panel is labelled with.
    pub label: String,
    /// The transformed scene.
    pub scene: Scene,
}

/// The "hit or miss" copy: every object in its flat colour `C`, the background elsewhere.
#[must_use]
pub fn hit_or_miss(scene: &Scene) -> Scene {
    let mut flat = scene.clone();
    flat.ambient = crate::ground::math::Color::ONE;
    flat.lights.clear();
    for m in &mut flat.materials {
        m.kd = 1.0;
        m.ks = 0.0;
        m.kt = 0.0;
        m.specular = 0.0;
        // A textured surface shows its texture's mean colour, so that it stands apart.
        if let Some(texture) = m.texture.take() {
            m.color = match texture {
                crate::scene::texture::Texture::Checker { even, odd, .. } => (even + odd) / 2.0,
                crate::scene::texture::Texture::Image(image) => {
                    image
                        .texels
                        .iter()
                        .copied()
                        .sum::<crate::ground::math::Color>()
                        / image.texels.len().max(1) as f64
                }
            };
        }
    }
    flat.effects = flat.effects.narrowed(Effects::NONE);
    flat
}

/// The stages this scene calls for, in the lessons' order.
#[must_use]
pub fn stage_scenes(scene: &Scene) -> Vec<StageScene> {
    let mut stages = vec![StageScene {
        label: "1 hit or miss".to_string(),
        scene: hit_or_miss(scene),
    }];
    let mut allowed = Effects::NONE;
    let mut local = scene.clone();
    local.effects = scene.effects.clone().narrowed(allowed);
    stages.push(StageScene {
        label: "2 local".to_string(),
        scene: local,
    });
    for effect in Effect::ALL {
        if !scene.effects.is_on(effect) {
            continue;
        }
        allowed = allowed.with(effect);
        let mut next = scene.clone();
        next.effects = scene.effects.clone().narrowed(allowed);
        stages.push(StageScene {
            label: format!("{} + {}", stages.len() + 1, effect.name()),
            scene: next,
        });
    }
    stages
}

/// The contact sheet of `scene`'s stages, rendered with `tracer`'s kernels and sampling.
///
/// # Errors
/// As [`render`].
pub fn stages_image(tracer: &Tracer<'_>, options: RenderOptions) -> Result<Image> {
    let mut panels = Vec::new();
    for stage in stage_scenes(tracer.scene) {
        let staged = tracer.for_scene(&stage.scene);
        let (image, NoRecorder) = render::<NoRecorder>(&staged, options)?;
        panels.push((stage.label, image));
    }
    Ok(contact_sheet(&panels))
}

/// Width of the gap between panels, in pixels.
const GAP: u32 = 4;

/// The height of a panel's label bar: the 7-pixel font, doubled for panels 200 wide or
/// more, and a margin.
fn label_bar(width: u32) -> u32 {
    let scale = if width >= 200 { 2 } else { 1 };
    7 * scale + 6
}

/// The size of the contact sheet of `count` panels of `width × height` pixels: the panels
/// side by side with a gap between them and around them, each under its label bar.
///
/// ```text
/// sheet width  = count · width + (count + 1) · gap
/// sheet height = height + label bar + 2 · gap
/// ```
#[must_use]
pub fn sheet_size(count: usize, width: u32, height: u32) -> (u64, u64) {
    let count = count.max(1) as u64;
    let gap = u64::from(GAP);
    (
        count * u64::from(width) + (count + 1) * gap,
        u64::from(height) + u64::from(label_bar(width)) + 2 * gap,
    )
}

/// Checks, before any stage is rendered, that the contact sheet of `scene`'s stages fits in
/// `max_pixels` (its width and height each in 32 bits).
///
/// # Errors
/// [`crate::ground::error::Error::Usage`] with the sheet's size, the limit and the flag that raises it.
pub fn check_sheet_size(scene: &Scene, max_pixels: u64) -> Result<()> {
    let count = stage_scenes(scene).len();
    let (w, h) = sheet_size(count, scene.camera.width, scene.camera.height);
    let pixels = w * h;
    if pixels > max_pixels || u32::try_from(w).is_err() || u32::try_from(h).is_err() {
        return Err(crate::ground::error::Error::Usage(format!(
            "the sheet of {count} stages of {}×{} would be {w}×{h} = {pixels} pixels, more than \
             the limit of {max_pixels}; make the panels smaller (--width, --height) or pass \
             --max-pixels {pixels}",
            scene.camera.width, scene.camera.height
        )));
    }
    Ok(())
}

/// Panels side by side, each under a label bar, with a gap between them.
///
/// # Panics
/// If the sheet's width or height does not fit in 32 bits ([`check_sheet_size`] refuses
/// such a sheet before the panels are rendered).
#[must_use]
pub fn contact_sheet(panels: &[(String, Image)]) -> Image {
    let width = panels.iter().map(|(_, p)| p.width).max().unwrap_or(1);
    let height = panels.iter().map(|(_, p)| p.height).max().unwrap_or(1);
    let scale = if width >= 200 { 2 } else { 1 };
    let bar = label_bar(width);
    let (sheet_w, sheet_h) = sheet_size(panels.len(), width, height);
    let size = |n: u64| u32::try_from(n).expect("the sheet's size was checked");
    let (sheet_w, sheet_h) = (size(sheet_w), size(sheet_h));
    let background = crate::ground::math::Color::splat(0.12);
    let mut sheet = Image {
        width: sheet_w,
        height: sheet_h,
        pixels: vec![background; sheet_w as usize * sheet_h as usize],
    };
    for (i, (label, panel)) in panels.iter().enumerate() {
        let x0 = GAP + i as u32 * (width + GAP);
        let y0 = GAP + bar;
        for y in 0..panel.height {
            for x in 0..panel.width {
                sheet.pixels[((y0 + y) * sheet_w + x0 + x) as usize] = panel.get(x, y);
            }
        }
        draw_text(&mut sheet, x0 + 2, GAP + 3, scale, label);
    }
    sheet
}

/// Draws `text` (upper-cased) in white at `(x, y)`, each font pixel `scale` wide.
pub fn draw_text(image: &mut Image, x: u32, y: u32, scale: u32, text: &str) {
    let mut cx = x;
    for c in text.chars() {
        let rows = glyph(c.to_ascii_uppercase());
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..5u32 {
                if bits & (0b10000 >> col) != 0 {
                    for dy in 0..scale {
                        for dx in 0..scale {
                            let px = cx + col * scale + dx;
                            let py = y + r as u32 * scale + dy;
                            if px < image.width && py < image.height {
                                image.pixels[(py * image.width + px) as usize] =
                                    crate::ground::math::Color::ONE;
                            }
                        }
                    }
                }
            }
        }
        cx += 6 * scale;
    }
}

/// The 5×7 font: each character's seven rows, top first, a `1` for each lit pixel.
const FONT: [(char, &str); 44] = [
    ('A', "01110 10001 10001 11111 10001 10001 10001"),
    ('B', "11110 10001 10001 11110 10001 10001 11110"),
    ('C', "01110 10001 10000 10000 10000 10001 01110"),
    ('D', "11110 10001 10001 10001 10001 10001 11110"),
    ('E', "11111 10000 10000 11110 10000 10000 11111"),
    ('F', "11111 10000 10000 11110 10000 10000 10000"),
    ('G', "01110 10001 10000 10111 10001 10001 01111"),
    ('H', "10001 10001 10001 11111 10001 10001 10001"),
    ('I', "01110 00100 00100 00100 00100 00100 01110"),
    ('J', "00111 00010 00010 00010 00010 10010 01100"),
    ('K', "10001 10010 10100 11000 10100 10010 10001"),
    ('L', "10000 10000 10000 10000 10000 10000 11111"),
    ('M', "10001 11011 10101 10101 10001 10001 10001"),
    ('N', "10001 10001 11001 10101 10011 10001 10001"),
    ('O', "01110 10001 10001 10001 10001 10001 01110"),
    ('P', "11110 10001 10001 11110 10000 10000 10000"),
    ('Q', "01110 10001 10001 10001 10101 10010 01101"),
    ('R', "11110 10001 10001 11110 10100 10010 10001"),
    ('S', "01111 10000 10000 01110 00001 00001 11110"),
    ('T', "11111 00100 00100 00100 00100 00100 00100"),
    ('U', "10001 10001 10001 10001 10001 10001 01110"),
    ('V', "10001 10001 10001 10001 10001 01010 00100"),
    ('W', "10001 10001 10001 10101 10101 10101 01010"),
    ('X', "10001 10001 01010 00100 01010 10001 10001"),
    ('Y', "10001 10001 01010 00100 00100 00100 00100"),
    ('Z', "11111 00001 00010 00100 01000 10000 11111"),
    ('0', "01110 10001 10011 10101 11001 10001 01110"),
    ('1', "00100 01100 00100 00100 00100 00100 01110"),
    ('2', "01110 10001 00001 00010 00100 01000 11111"),
    ('3', "11111 00010 00100 00010 00001 10001 01110"),
    ('4', "00010 00110 01010 10010 11111 00010 00010"),
    ('5', "11111 10000 11110 00001 00001 10001 01110"),
    ('6', "00110 01000 10000 11110 10001 10001 01110"),
    ('7', "11111 00001 00010 00100 01000 01000 01000"),
    ('8', "01110 10001 10001 01110 10001 10001 01110"),
    ('9', "01110 10001 10001 01111 00001 00010 01100"),
    ('+', "00000 00100 00100 11111 00100 00100 00000"),
    ('-', "00000 00000 00000 11111 00000 00000 00000"),
    ('(', "00010 00100 01000 01000 01000 00100 00010"),
    (')', "01000 00100 00010 00010 00010 00100 01000"),
    ('.', "00000 00000 00000 00000 00000 01100 01100"),
    (',', "00000 00000 00000 00000 01100 00100 01000"),
    (':', "00000 01100 01100 00000 01100 01100 00000"),
    ('/', "00001 00010 00010 00100 01000 01000 10000"),
];

/// The 5×7 glyph of a character: seven rows, the leftmost pixel in bit 4. Unknown
/// characters are blank.
#[must_use]
pub fn glyph(c: char) -> [u8; 7] {
    let mut glyph = [0; 7];
    if let Some((_, rows)) = FONT.iter().find(|&&(known, _)| known == c) {
        for (row, bits) in glyph.iter_mut().zip(rows.split(' ')) {
            *row = u8::from_str_radix(bits, 2).unwrap_or(0);
        }
    }
    glyph
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_label_character_has_a_glyph() {
        for c in "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ+-().,:/".chars() {
            assert_ne!(glyph(c), [0; 7], "{c}");
        }
        assert_eq!(glyph(' '), [0; 7]);
        // Glyphs differ from each other (no copy-paste slip).
        let all: Vec<_> = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ"
            .chars()
            .map(glyph)
            .collect();
        for (i, g) in all.iter().enumerate() {
            assert!(all[..i].iter().all(|h| h != g));
        }
    }

    #[test]
    fn every_glyph_is_seven_rows_of_five_pixels() {
        for (c, rows) in FONT {
            let rows: Vec<&str> = rows.split(' ').collect();
            assert_eq!(rows.len(), 7, "{c}");
            assert!(
                rows.iter()
                    .all(|r| r.len() == 5 && r.chars().all(|b| b == '0' || b == '1')),
                "{c}"
            );
        }
    }

    #[test]
    fn the_sheet_size_is_the_sheet_drawn() {
        // By hand: 3 panels of 10 × 5 are 3·10 + 4·4 = 46 wide, 5 + (7 + 6) + 2·4 = 26 high.
        assert_eq!(sheet_size(3, 10, 5), (46, 26));
        // 200 wide or more, the labels are drawn twice as large: 5 + (14 + 6) + 8.
        assert_eq!(sheet_size(1, 200, 5), (208, 33));
        // Sizes past 32 bits are counted, not wrapped.
        assert_eq!(sheet_size(6, u32::MAX, 1).0, 6 * u64::from(u32::MAX) + 28);
        let panel = Image {
            width: 10,
            height: 5,
            pixels: vec![crate::ground::math::Color::ZERO; 50],
        };
        let panels: Vec<(String, Image)> = (0..3).map(|i| (i.to_string(), panel.clone())).collect();
        let sheet = contact_sheet(&panels);
        assert_eq!((u64::from(sheet.width), u64::from(sheet.height)), (46, 26));
    }

    #[test]
    fn text_is_drawn_in_white_inside_the_image() {
        let mut image = Image {
            width: 8,
            height: 8,
            pixels: vec![crate::ground::math::Color::ZERO; 64],
        };
        draw_text(&mut image, 0, 0, 1, "i");
        // 'I' starts with 01110: pixels 1..=3 of row 0 are lit.
        assert_eq!(image.get(0, 0), crate::ground::math::Color::ZERO);
        assert_eq!(image.get(1, 0), crate::ground::math::Color::ONE);
        assert_eq!(image.get(2, 3), crate::ground::math::Color::ONE);
        draw_text(&mut image, 6, 6, 3, "W");
    }
}
