//! The heat maps: where a setting's picture differs from the reference, pixel by pixel,
//! coloured by how much (grey where identical, blue below 1/255, red to white above), and the
//! colour scale written beside each map, with its numbers, so that a map read on its own says
//! what its colours mean.

use crate::ground::math::Color;
use crate::tracer::render::Image;

use super::metrics::{pixel_difference, ONE_STEP};

/// A colour for a difference `d` over the reference's grey picture, as the heat maps draw it.
///
/// ```text
/// d = 0:             the reference, in dim grey (luminance / 4)
/// 0 < d ≤ 1/255:     blue, from dark to bright as log10(d) goes from −7 to log10(1/255)
///                    (different, but not in 8 bits)
/// d > 1/255:         red → yellow → white as log10(d) goes from log10(1/255) to 0
/// ```
#[must_use]
pub fn heat_color(d: f64, reference: Color) -> Color {
    if d <= 0.0 {
        let grey = reference
            .clamp(Color::ZERO, Color::ONE)
            .dot(Color::new(0.2126, 0.7152, 0.0722));
        return Color::splat(0.25 * grey);
    }
    if d <= ONE_STEP {
        let s = ((d.log10() + 7.0) / (ONE_STEP.log10() + 7.0)).clamp(0.0, 1.0);
        return Color::new(0.0, 0.1 + 0.4 * s, 0.3 + 0.7 * s);
    }
    let s = ((d.log10() - ONE_STEP.log10()) / -ONE_STEP.log10()).clamp(0.0, 1.0);
    if s < 0.5 {
        Color::new(1.0, 2.0 * s, 0.0)
    } else {
        Color::new(1.0, 1.0, 2.0 * s - 1.0)
    }
}

/// The heat map of `image` against `reference` (see [`heat_color`]).
#[must_use]
pub fn heat_map(image: &Image, reference: &Image) -> Image {
    Image {
        width: image.width,
        height: image.height,
        pixels: image
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(&a, &b)| heat_color(pixel_difference(a, b), b))
            .collect(),
    }
}

/// The colour scale's size unit, in pixels: 1 up to 399 pixels of map height, then one more
/// per 200, so that the scale stays readable beside a large map.
#[must_use]
pub fn scale_unit(map_height: u32) -> u32 {
    (map_height / 200).max(1)
}

/// Decades on the scale's bar: from `d = 1` at the top down to `10⁻⁷`.
const DECADES: u32 = 7;
/// The bar's height per decade, in units.
const DECADE: u32 = 13;
/// The bar's top edge, left edge and width, in units.
const BAR_TOP: u32 = 6;
const BAR_LEFT: u32 = 4;
const BAR_WIDTH: u32 = 8;
/// The swatch for `d = 0`, below the bar: its top edge and height, in units.
const ZERO_TOP: u32 = BAR_TOP + DECADES * DECADE + 6;
const ZERO_HEIGHT: u32 = 7;
/// The scale's width and height, in units: the bar, its ticks and labels of up to five
/// characters; the bar, the gap and the swatch.
const SCALE_WIDTH: u32 = LABEL_LEFT + 5 * GLYPH_ADVANCE + 2;
/// A tick's length beside the bar, and where the labels start: far enough from the tick
/// that it does not read as a minus sign.
const TICK: u32 = 2;
const LABEL_LEFT: u32 = BAR_LEFT + BAR_WIDTH + TICK + 3;
const SCALE_HEIGHT: u32 = ZERO_TOP + ZERO_HEIGHT + 4;

/// The size of a heat map with its colour scale: the scale to the right of the map, the
/// picture as tall as the taller of the two.
#[must_use]
pub fn with_scale_size(map_width: u32, map_height: u32) -> (u32, u32) {
    let unit = scale_unit(map_height);
    (
        map_width + SCALE_WIDTH * unit,
        map_height.max(SCALE_HEIGHT * unit),
    )
}

/// The labels of the scale: `log10 d` and the text. 10⁻² and 10⁻³ have a tick but no label:
/// they are too close to 1/255 for both to be read.
fn scale_labels() -> [(f64, &'static str); 7] {
    [
        (0.0, "1"),
        (-1.0, "1e-1"),
        (ONE_STEP.log10(), "1/255"),
        (-4.0, "1e-4"),
        (-5.0, "1e-5"),
        (-6.0, "1e-6"),
        (-7.0, "1e-7"),
    ]
}

/// A text placed on the scale: its top-left corner and its size, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct ScaleLabel {
    /// The text.
    pub text: &'static str,
    /// Left edge, from the picture's left.
    pub x: u32,
    /// Top edge.
    pub y: u32,
    /// Width and height.
    pub size: (u32, u32),
}

/// Where each number of the scale goes, beside a map `map_width × map_height`: beside its
/// tick on the bar, `d = 0` beside the swatch.
#[must_use]
pub fn scale_layout(map_width: u32, map_height: u32) -> Vec<ScaleLabel> {
    let unit = scale_unit(map_height);
    let x = map_width + LABEL_LEFT * unit;
    let label = |text: &'static str, centre: u32| ScaleLabel {
        text,
        x,
        y: centre.saturating_sub(GLYPH_HEIGHT * unit / 2),
        size: (text_width(text, unit), GLYPH_HEIGHT * unit),
    };
    let mut labels: Vec<ScaleLabel> = scale_labels()
        .iter()
        .map(|&(decade, text)| label(text, bar_row(decade, unit)))
        .collect();
    labels.push(label("0", (ZERO_TOP * unit) + ZERO_HEIGHT * unit / 2));
    labels
}

/// The pixel row of `log10 d = decade` on the bar (0 at the top, −7 at the bottom).
fn bar_row(decade: f64, unit: u32) -> u32 {
    let down = (-decade).clamp(0.0, f64::from(DECADES)) * f64::from(DECADE * unit);
    BAR_TOP * unit + down.round() as u32
}

/// The heat map with its colour scale to the right (see [`heat_color`]), on black: the bar
/// runs from `d = 1` (top) down to `10⁻⁷`, each row in the colour of the difference at its
/// middle, with a tick at each decade and at 1/255; below it, the swatch for `d = 0` runs from
/// the dimmed grey of a black reference to that of a white one.
#[must_use]
pub fn with_colour_scale(map: &Image) -> Image {
    let unit = scale_unit(map.height);
    let (width, height) = with_scale_size(map.width, map.height);
    let mut out = Image {
        width,
        height,
        pixels: vec![Color::ZERO; (width as usize) * (height as usize)],
    };
    for y in 0..map.height {
        for x in 0..map.width {
            out.pixels[(y * width + x) as usize] = map.pixels[(y * map.width + x) as usize];
        }
    }
    let mut fill = |x0: u32, y0: u32, w: u32, h: u32, colour: &dyn Fn(u32, u32) -> Color| {
        for y in y0..(y0 + h).min(height) {
            for x in x0..(x0 + w).min(width) {
                out.pixels[(y * width + x) as usize] = colour(x - x0, y - y0);
            }
        }
    };
    let left = map.width + BAR_LEFT * unit;
    let bar_height = DECADES * DECADE * unit;
    fill(
        left,
        BAR_TOP * unit,
        BAR_WIDTH * unit,
        bar_height,
        &|_, row| {
            let decade = -(f64::from(row) + 0.5) / f64::from(DECADE * unit);
            heat_color(10f64.powf(decade), Color::ZERO)
        },
    );
    let swatch = BAR_WIDTH * unit;
    fill(
        left,
        ZERO_TOP * unit,
        swatch,
        ZERO_HEIGHT * unit,
        &|x, _| {
            let reference = f64::from(x) / f64::from((swatch - 1).max(1));
            heat_color(0.0, Color::splat(reference))
        },
    );
    let ink = Color::splat(0.85);
    let ticks = (0..=DECADES)
        .map(|k| -f64::from(k))
        .chain([ONE_STEP.log10()]);
    for decade in ticks {
        let row = bar_row(decade, unit).min(BAR_TOP * unit + bar_height - unit);
        fill(left + BAR_WIDTH * unit, row, TICK * unit, unit, &|_, _| ink);
    }
    for label in scale_layout(map.width, map.height) {
        draw_text(&mut out, label.x, label.y, unit, label.text, ink);
    }
    out
}

/// Glyphs are 5 × 7 pixels (times the unit), one column apart.
const GLYPH_HEIGHT: u32 = 7;
const GLYPH_ADVANCE: u32 = 6;

/// The width of `text` in pixels.
fn text_width(text: &str, unit: u32) -> u32 {
    (GLYPH_ADVANCE * text.chars().count() as u32).saturating_sub(1) * unit
}

/// The rows of a glyph, top first, the leftmost of five columns in bit 4. Only what the
/// scale writes: digits, `e`, `-` and `/`; anything else is blank.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1E, 0x01, 0x01, 0x0E, 0x01, 0x01, 0x1E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        'e' => [0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E],
        '-' => [0x00, 0x00, 0x00, 0x0E, 0x00, 0x00, 0x00],
        '/' => [0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10],
        _ => [0; 7],
    }
}

/// Writes `text` with its top-left corner at `(x, y)`, each glyph pixel a `unit × unit`
/// square; what falls outside the picture is left out.
fn draw_text(image: &mut Image, x: u32, y: u32, unit: u32, text: &str, colour: Color) {
    for (i, c) in text.chars().enumerate() {
        let left = x + i as u32 * GLYPH_ADVANCE * unit;
        for (row, bits) in glyph(c).iter().enumerate() {
            for column in 0..5 {
                if bits & (0x10 >> column) == 0 {
                    continue;
                }
                for dy in 0..unit {
                    for dx in 0..unit {
                        let (px, py) = (left + column * unit + dx, y + row as u32 * unit + dy);
                        if px < image.width && py < image.height {
                            image.pixels[(py * image.width + px) as usize] = colour;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heat_colours_by_class() {
        assert_eq!(heat_color(0.0, Color::ONE), Color::splat(0.25));
        assert_eq!(heat_color(1e-8, Color::ONE), Color::new(0.0, 0.1, 0.3));
        assert!((heat_color(ONE_STEP, Color::ONE) - Color::new(0.0, 0.5, 1.0)).length() < 1e-12);
        assert_eq!(heat_color(1.0, Color::ONE), Color::ONE);
        let just_over = heat_color(1.01 * ONE_STEP, Color::ZERO);
        assert!(just_over.x == 1.0 && just_over.y < 0.01 && just_over.z == 0.0);
    }

    fn flat(width: u32, height: u32, colour: Color) -> Image {
        Image {
            width,
            height,
            pixels: vec![colour; (width * height) as usize],
        }
    }

    #[test]
    fn the_scale_keeps_the_map_and_reads_as_heat_color() {
        let map = Image {
            width: 3,
            height: 2,
            pixels: (0..6).map(|i| Color::splat(f64::from(i) / 8.0)).collect(),
        };
        let scaled = with_colour_scale(&map);
        assert_eq!((scaled.width, scaled.height), with_scale_size(3, 2));
        assert_eq!(
            (scaled.width, scaled.height),
            (3 + SCALE_WIDTH, SCALE_HEIGHT)
        );
        for (i, &c) in map.pixels.iter().enumerate() {
            let (x, y) = (i as u32 % 3, i as u32 / 3);
            assert_eq!(scaled.get(x, y), c);
        }
        // Below the map, black.
        assert_eq!(scaled.get(0, 50), Color::ZERO);
        // The bar, row by row: red to white above 1/255, blue below, each row the colour of
        // the difference at its middle (the bar is 13 rows per decade, from d = 1 down).
        let x = 3 + BAR_LEFT + 1;
        for row in 0..DECADES * DECADE {
            let decade = -(f64::from(row) + 0.5) / 13.0;
            let c = scaled.get(x, BAR_TOP + row);
            assert_eq!(c, heat_color(10f64.powf(decade), Color::ZERO), "{row}");
            if decade > ONE_STEP.log10() {
                assert_eq!(c.x, 1.0, "{row}");
            } else {
                assert!(c.x == 0.0 && c.z > 0.0, "{row}");
            }
        }
        // Beside the bar, black but for the ticks: one at each decade and at 1/255.
        let tick_x = 3 + BAR_LEFT + BAR_WIDTH;
        let ticks: Vec<u32> = (0..scaled.height)
            .filter(|&y| scaled.get(tick_x, y) != Color::ZERO)
            .collect();
        let mut expected: Vec<u32> = (0..=7).map(|k| BAR_TOP + 13 * k).collect();
        expected.push(BAR_TOP + (13.0 * -ONE_STEP.log10()).round() as u32);
        expected.sort_unstable();
        *expected.last_mut().unwrap() -= 1;
        assert_eq!(ticks, expected);
        // The swatch for d = 0 runs from black to a white reference's grey.
        let swatch_y = ZERO_TOP + 1;
        assert_eq!(scaled.get(3 + BAR_LEFT, swatch_y), Color::ZERO);
        assert_eq!(
            scaled.get(3 + BAR_LEFT + BAR_WIDTH - 1, swatch_y),
            heat_color(0.0, Color::ONE)
        );
    }

    #[test]
    fn the_scale_labels_fit_and_stay_apart() {
        for (w, h) in [(32, 24), (160, 120), (640, 480), (1920, 1080)] {
            let (width, height) = with_scale_size(w, h);
            let labels = scale_layout(w, h);
            assert_eq!(labels.len(), 8);
            for (i, a) in labels.iter().enumerate() {
                assert!(a.x >= w && a.x + a.size.0 <= width, "{a:?} in {width}");
                assert!(a.y + a.size.1 <= height, "{a:?} in {height}");
                for b in &labels[i + 1..] {
                    let apart = a.y + a.size.1 < b.y || b.y + b.size.1 < a.y;
                    assert!(apart, "{a:?} and {b:?}");
                }
            }
            // Each label's middle is on its tick (the swatch's for 0).
            let unit = scale_unit(h);
            let one_step = &labels[2];
            assert_eq!(one_step.text, "1/255");
            let middle = one_step.y + one_step.size.1 / 2;
            assert!(middle.abs_diff(bar_row(ONE_STEP.log10(), unit)) <= unit);
        }
    }

    #[test]
    fn glyphs_are_drawn_where_their_bits_say() {
        let mut image = flat(12, 7, Color::ZERO);
        draw_text(&mut image, 0, 0, 1, "1/", Color::ONE);
        // '1': the stem in column 2 on every row; '/' starts 6 columns on, bottom-left.
        for row in 0..7 {
            assert_eq!(image.get(2, row), Color::ONE);
        }
        assert_eq!(image.get(6 + 4, 0), Color::ONE);
        assert_eq!(image.get(6, 6), Color::ONE);
        assert_eq!(image.get(6 + 4, 6), Color::ZERO);
        assert_eq!(text_width("1/255", 1), 29);
        // Clipped at the edges, not a panic.
        draw_text(&mut image, 10, 5, 2, "8", Color::ONE);
    }
}
