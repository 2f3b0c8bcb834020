//! The legend drawn into the PNG: a strip below the view with its title, then either the
//! colour scale (a bar from 0 to the largest value, both numbers written under its ends)
//! or one swatch per category with its label and pixel count, wrapped to the image's
//! width. The text uses the contact sheet's 5×7 bitmap font, so no font file is needed.

use super::paint::Legend;
use crate::ground::math::Color;
use crate::teach::strip::draw_text;
use crate::tracer::render::Image;

/// Font pixel size of the legend's text.
const SCALE: u32 = 1;
/// Height of one text line and of a swatch row.
const LINE: u32 = 7 * SCALE + 6;
/// Margin around the legend.
const MARGIN: u32 = 4;
/// Width of one character.
const CHAR: u32 = 6 * SCALE;

/// Where each swatch of a category legend goes, `(x, y)` within the strip, and the
/// strip's height, for an image `width` wide.
fn layout(legend: &Legend, width: u32) -> (Vec<(u32, u32)>, u32) {
    let mut places = Vec::new();
    let (mut x, mut y) = (MARGIN, MARGIN + LINE);
    for entry in &legend.entries {
        let w = LINE + 4 + CHAR * entry_text(entry).chars().count() as u32 + 2 * CHAR;
        if x > MARGIN && x + w > width.saturating_sub(MARGIN) {
            x = MARGIN;
            y += LINE;
        }
        places.push((x, y));
        x += w;
    }
    let rows_end = if legend.scale.is_some() {
        MARGIN + 3 * LINE
    } else {
        y + LINE
    };
    (places, rows_end + MARGIN)
}

fn entry_text(entry: &super::LegendEntry) -> String {
    format!("{} ({})", entry.label, entry.pixels)
}

fn fill(image: &mut Image, x0: u32, y0: u32, w: u32, h: u32, color: Color) {
    for y in y0..(y0 + h).min(image.height) {
        for x in x0..(x0 + w).min(image.width) {
            image.pixels[(y * image.width + x) as usize] = color;
        }
    }
}

fn from_rgb8(c: [u8; 3]) -> Color {
    Color::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])) / 255.0
}

/// `view` with `legend` drawn in a strip below it (on a dark background, white text).
#[must_use]
pub fn with_legend(view: &Image, legend: &Legend) -> Image {
    let width = view.width.max(160);
    let (places, strip) = layout(legend, width);
    let background = Color::splat(0.06);
    let mut out = Image {
        width,
        height: view.height + strip,
        pixels: vec![background; (width * (view.height + strip)) as usize],
    };
    for y in 0..view.height {
        for x in 0..view.width {
            out.pixels[(y * width + x) as usize] = view.get(x, y);
        }
    }
    let top = view.height;
    draw_text(&mut out, MARGIN, top + MARGIN, SCALE, &legend.title);
    if let Some(scale) = &legend.scale {
        let bar_w = width - 2 * MARGIN;
        let y = top + MARGIN + LINE;
        for i in 0..bar_w {
            let t = f64::from(i) / f64::from((bar_w - 1).max(1));
            let c = super::paint::scale_color(t);
            fill(
                &mut out,
                MARGIN + i,
                y,
                1,
                LINE - 3,
                Color::new(c[0], c[1], c[2]),
            );
        }
        let (min, max) = (scale.min.to_string(), scale.max.to_string());
        draw_text(&mut out, MARGIN, y + LINE, SCALE, &min);
        let max_x = (width - MARGIN).saturating_sub(CHAR * max.len() as u32);
        draw_text(&mut out, max_x, y + LINE, SCALE, &max);
    }
    for (entry, &(x, y)) in legend.entries.iter().zip(&places) {
        let y = top + y;
        fill(&mut out, x, y, LINE - 3, LINE - 3, Color::splat(0.8));
        fill(
            &mut out,
            x + 1,
            y + 1,
            LINE - 5,
            LINE - 5,
            from_rgb8(entry.color),
        );
        draw_text(&mut out, x + LINE + 2, y + 2, SCALE, &entry_text(entry));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teach::aov::{AovKind, LegendEntry, Scale};

    fn view(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            pixels: vec![Color::new(1.0, 0.0, 0.0); (width * height) as usize],
        }
    }

    fn categories(n: usize) -> Legend {
        Legend {
            kind: AovKind::Object,
            title: "object".into(),
            scale: None,
            entries: (0..n)
                .map(|i| LegendEntry {
                    label: format!("object {i}"),
                    color: [0, 255, 0],
                    pixels: 10,
                })
                .collect(),
        }
    }

    #[test]
    fn the_view_is_kept_above_the_strip() {
        let out = with_legend(&view(200, 50), &categories(2));
        assert_eq!(out.width, 200);
        assert!(out.height > 50);
        assert!(out.pixels[..200 * 50]
            .iter()
            .all(|&p| p == Color::new(1.0, 0.0, 0.0)));
        // The swatches are in the strip.
        assert!(out.pixels[200 * 50..].contains(&Color::new(0.0, 1.0, 0.0)));
    }

    #[test]
    fn many_categories_wrap_onto_more_rows_and_stay_inside() {
        let (places, few) = layout(&categories(3), 400);
        assert!(places.iter().all(|p| p.1 == places[0].1));
        let (places, many) = layout(&categories(12), 200);
        assert!(many > few);
        for (x, _) in places {
            assert!(x < 200);
        }
    }

    #[test]
    fn a_scale_shows_its_ends() {
        let legend = Legend {
            kind: AovKind::Rays,
            title: "rays".into(),
            scale: Some(Scale {
                min: 0,
                max: 42,
                stops: Vec::new(),
                max_at: None,
            }),
            entries: Vec::new(),
        };
        let out = with_legend(&view(100, 10), &legend);
        // A narrow view still gets a legend wide enough to read.
        assert_eq!(out.width, 160);
        let first = super::super::paint::scale_color(0.0);
        let y = 10 + MARGIN + LINE;
        assert_eq!(out.get(MARGIN, y), Color::new(first[0], first[1], first[2]));
        // Text is white somewhere in the strip.
        assert!(out.pixels[(160 * 10) as usize..].contains(&Color::ONE));
    }
}
