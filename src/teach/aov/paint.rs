//! Painting a view: each pixel's number turned into a colour, and the legend that reads
//! the colours back.
//!
//! Counts (rays, tests) go through a colour scale from 0 to the image's largest value;
//! depths, objects and cuts are categories, one swatch each, with the number of pixels
//! that show it.

use serde::Serialize;

use super::{AovKind, Cut, PixelCounts};
use crate::ground::math::Color;
use crate::scene::Scene;
use crate::tracer::render::Image;

/// The colour scale of counts, from the lowest value to the highest (dark blue through
/// teal and green to pale yellow; chosen to stay ordered in lightness).
pub const SCALE_STOPS: [[f64; 3]; 5] = [
    [0.05, 0.03, 0.25],
    [0.18, 0.30, 0.65],
    [0.10, 0.62, 0.58],
    [0.55, 0.82, 0.30],
    [1.00, 0.96, 0.55],
];

/// The colour of each cut, in [`Cut::BY_PRIORITY`] order.
pub const CUT_COLORS: [[f64; 3]; 4] = [
    [0.85, 0.25, 0.85],
    [0.90, 0.20, 0.15],
    [0.20, 0.80, 0.95],
    [0.95, 0.80, 0.20],
];

/// The names of [`CUT_COLORS`], for the legend as text.
pub const CUT_COLOR_NAMES: [&str; 4] = ["magenta", "red", "cyan", "yellow"];

/// The colour of a pixel with no cut, of the background in the object view, and of a
/// pixel not yet rendered.
const NONE_COLOR: [f64; 3] = [0.12, 0.12, 0.12];
const PENDING_COLOR: [f64; 3] = [0.30, 0.30, 0.30];

/// One swatch of a legend.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LegendEntry {
    /// What the colour means.
    pub label: String,
    /// The colour, 8-bit RGB.
    pub color: [u8; 3],
    /// How many pixels are painted in it (for cuts: the pixels whose first cut, in
    /// [`Cut::BY_PRIORITY`] order, is this one; a pixel with several cuts counts once).
    pub pixels: u64,
}

/// A continuous colour scale.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scale {
    /// The value of the first stop.
    pub min: u64,
    /// The value of the last stop.
    pub max: u64,
    /// The stops, 8-bit RGB, evenly spaced from `min` to `max`.
    pub stops: Vec<[u8; 3]>,
    /// The first pixel (row by row) with the largest value, `[x, y]`.
    pub max_at: Option<[u32; 2]>,
}

/// What a view's colours mean.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Legend {
    /// The view.
    pub kind: AovKind,
    /// Its title.
    pub title: String,
    /// For counts: the colour scale.
    pub scale: Option<Scale>,
    /// For categories: one swatch each.
    pub entries: Vec<LegendEntry>,
}

impl Legend {
    /// The legend as text, as the picture's legend reads: its title, then the scale's range
    /// or each swatch with its pixels.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut out = format!("{}:", self.title);
        if let Some(scale) = &self.scale {
            out += &format!(" {} to {}", scale.min, scale.max);
            if let Some([x, y]) = scale.max_at {
                out += &format!(", the most first at pixel ({x}, {y})");
            }
            out.push('\n');
        } else {
            out.push('\n');
            // The cuts' swatches are named by their colour too: the lessons speak of them so.
            let named: Vec<String> = self
                .entries
                .iter()
                .enumerate()
                .map(|(i, e)| match (self.kind, CUT_COLOR_NAMES.get(i)) {
                    (AovKind::Cuts, Some(name)) => format!("{} ({name})", e.label),
                    (AovKind::Cuts, None) => format!("{} (grey)", e.label),
                    _ => e.label.clone(),
                })
                .collect();
            let width = named.iter().map(|n| n.chars().count()).max().unwrap_or(0);
            for (name, e) in named.iter().zip(&self.entries) {
                let pad = width - name.chars().count();
                out += &format!("  {name}{}  {:>7} px\n", " ".repeat(pad), e.pixels);
            }
        }
        out
    }
}

fn rgb8(c: [f64; 3]) -> [u8; 3] {
    c.map(crate::ground::math::quantize)
}

fn color(c: [f64; 3]) -> Color {
    Color::new(c[0], c[1], c[2])
}

/// The colour at `t` in 0..=1 along [`SCALE_STOPS`], linearly between stops.
///
/// ```text
/// s = t · (stops − 1),  i = ⌊s⌋,  colour = stop[i] + (s − i) · (stop[i+1] − stop[i])
/// ```
#[must_use]
pub fn scale_color(t: f64) -> [f64; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (SCALE_STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(SCALE_STOPS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (SCALE_STOPS[i], SCALE_STOPS[i + 1]);
    [0, 1, 2].map(|c| a[c] + f * (b[c] - a[c]))
}

/// A distinct colour for category `i` (hues a golden angle apart, so neighbours differ).
#[must_use]
pub fn category_color(i: usize) -> [f64; 3] {
    let hue = (i as f64 * 137.508).rem_euclid(360.0) / 60.0;
    let (s, v) = (0.65, 0.92);
    let c = v * s;
    let x = c * (1.0 - (hue.rem_euclid(2.0) - 1.0).abs());
    let (r, g, b) = match hue as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    [r + m, g + m, b + m]
}

/// How one pixel's counts become a colour.
type Painter = Box<dyn Fn(&PixelCounts) -> [f64; 3]>;

/// A view's painter and what its legend shows: a colour scale or swatches.
type View = (Painter, Option<Scale>, Vec<LegendEntry>);

/// The view `kind` of a `width × height` image, row by row; `None` is a pixel not yet
/// rendered (painted grey and left out of the legend).
///
/// # Panics
/// If `pixels` does not hold `width × height` entries.
#[must_use]
pub fn paint(
    kind: AovKind,
    pixels: &[Option<PixelCounts>],
    width: u32,
    height: u32,
    scene: &Scene,
) -> (Image, Legend) {
    assert_eq!(pixels.len(), width as usize * height as usize);
    let (paint_one, scale, entries) = match kind {
        AovKind::Rays | AovKind::Tests => count_view(kind, pixels, width),
        AovKind::Depth => depth_view(pixels),
        AovKind::Object => object_view(pixels, scene),
        AovKind::Cuts => cuts_view(pixels),
    };
    let image = Image {
        width,
        height,
        pixels: pixels
            .iter()
            .map(|p| color(p.as_ref().map_or(PENDING_COLOR, &paint_one)))
            .collect(),
    };
    let legend = Legend {
        kind,
        title: title(kind).into(),
        scale,
        entries,
    };
    (image, legend)
}

/// The pixels rendered so far.
fn known(pixels: &[Option<PixelCounts>]) -> impl Iterator<Item = &PixelCounts> {
    pixels.iter().flatten()
}

/// A count (rays or tests, by `kind`) on the colour scale from 0 to the largest, and where
/// the first pixel with the largest is, in an image `width` pixels wide.
///
/// ```text
/// colour = scale(count / largest count)
/// ```
fn count_view(kind: AovKind, pixels: &[Option<PixelCounts>], width: u32) -> View {
    let max = known(pixels).map(|p| p.value(kind)).max().unwrap_or(0);
    let max_at = pixels
        .iter()
        .position(|p| p.is_some_and(|p| p.value(kind) == max))
        .map(|i| [i as u32 % width, i as u32 / width]);
    let scale = Scale {
        min: 0,
        max,
        stops: SCALE_STOPS.iter().copied().map(rgb8).collect(),
        max_at,
    };
    let paint = move |p: &PixelCounts| {
        if max == 0 {
            scale_color(0.0)
        } else {
            scale_color(p.value(kind) as f64 / max as f64)
        }
    };
    (Box::new(paint), Some(scale), Vec::new())
}

/// The depth reached on the colour scale from 1 to the deepest, a swatch per depth.
///
/// ```text
/// colour = scale((depth − 1) / (deepest − 1))
/// ```
fn depth_view(pixels: &[Option<PixelCounts>]) -> View {
    let max = known(pixels).map(|p| p.depth).max().unwrap_or(0).max(1);
    let paint = move |p: &PixelCounts| {
        scale_color(f64::from(p.depth.saturating_sub(1)) / f64::from((max - 1).max(1)))
    };
    let entries = (1..=max)
        .map(|d| LegendEntry {
            label: format!("depth {d}"),
            color: rgb8(paint(&PixelCounts {
                depth: d,
                ..PixelCounts::default()
            })),
            pixels: known(pixels).filter(|p| p.depth == d).count() as u64,
        })
        .collect();
    (Box::new(paint), None, entries)
}

/// The object hit, a colour per object of `scene` and one for the background.
fn object_view(pixels: &[Option<PixelCounts>], scene: &Scene) -> View {
    let paint = |p: &PixelCounts| p.object.map_or(NONE_COLOR, category_color);
    let mut entries = vec![LegendEntry {
        label: "background".into(),
        color: rgb8(NONE_COLOR),
        pixels: known(pixels).filter(|p| p.object.is_none()).count() as u64,
    }];
    entries.extend(scene.objects.iter().enumerate().map(|(i, o)| LegendEntry {
        label: o.name.clone(),
        color: rgb8(category_color(i)),
        pixels: known(pixels).filter(|p| p.object == Some(i)).count() as u64,
    }));
    (Box::new(paint), None, entries)
}

/// The first of a pixel's cuts in [`Cut::BY_PRIORITY`] order, a colour per cut; each
/// cut's swatch counts the pixels painted in its colour, so that the counts are what the
/// picture shows and add up to the pixels rendered.
fn cuts_view(pixels: &[Option<PixelCounts>]) -> View {
    let paint = |p: &PixelCounts| match p.cuts.first() {
        Some(cut) => CUT_COLORS[priority(cut)],
        None => NONE_COLOR,
    };
    let mut entries: Vec<LegendEntry> = Cut::BY_PRIORITY
        .iter()
        .zip(CUT_COLORS)
        .map(|(&cut, c)| LegendEntry {
            label: cut.label().into(),
            color: rgb8(c),
            pixels: known(pixels)
                .filter(|p| p.cuts.first() == Some(cut))
                .count() as u64,
        })
        .collect();
    entries.push(LegendEntry {
        label: "no cut".into(),
        color: rgb8(NONE_COLOR),
        pixels: known(pixels).filter(|p| p.cuts.first().is_none()).count() as u64,
    });
    (Box::new(paint), None, entries)
}

fn priority(cut: Cut) -> usize {
    Cut::BY_PRIORITY.iter().position(|&c| c == cut).unwrap_or(0)
}

/// The title of a view's legend.
#[must_use]
pub fn title(kind: AovKind) -> &'static str {
    match kind {
        AovKind::Depth => "depth reached (viewing, reflection and refraction rays)",
        AovKind::Rays => "rays per pixel (all kinds)",
        AovKind::Tests => "intersection tests per pixel",
        AovKind::Object => "object hit by the viewing ray",
        AovKind::Cuts => "branches cut, by the first listed",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teach::aov::Cuts;

    fn scene() -> Scene {
        crate::scene::parse(
            r#"{"camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 40, "width": 2, "height": 2},
                "materials": {"m": {"color": [1, 0, 0]}},
                "objects": [{"name": "ball", "sphere": {"center": [0, 0, 0], "radius": 1}, "material": "m"}]}"#,
            std::path::Path::new("test.json"),
        )
        .expect("scene parses")
    }

    #[test]
    fn the_scale_runs_from_its_first_stop_to_its_last() {
        assert_eq!(scale_color(0.0), SCALE_STOPS[0]);
        assert_eq!(scale_color(1.0), SCALE_STOPS[4]);
        assert_eq!(scale_color(f64::NAN), SCALE_STOPS[0]);
        // Halfway between stops 1 and 2 (t = 0.375).
        let mid = scale_color(0.375);
        for c in 0..3 {
            assert!((mid[c] - (SCALE_STOPS[1][c] + SCALE_STOPS[2][c]) / 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn the_scale_grows_lighter() {
        let lightness = |c: [f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut last = -1.0;
        for i in 0..=20 {
            let l = lightness(scale_color(f64::from(i) / 20.0));
            assert!(l > last, "step {i}");
            last = l;
        }
    }

    #[test]
    fn categories_differ_from_their_neighbours() {
        for i in 0..12 {
            let (a, b) = (category_color(i), category_color(i + 1));
            let distance: f64 = (0..3).map(|c| (a[c] - b[c]).abs()).sum();
            assert!(distance > 0.2, "{i}: {a:?} {b:?}");
        }
    }

    #[test]
    fn rays_are_scaled_to_the_largest_count_and_pending_pixels_are_grey() {
        let counts = |rays| {
            Some(PixelCounts {
                rays,
                ..PixelCounts::default()
            })
        };
        let pixels = [counts(1), counts(4), None, counts(0)];
        let (image, legend) = paint(AovKind::Rays, &pixels, 2, 2, &scene());
        assert_eq!(legend.scale.as_ref().map(|s| s.max), Some(4));
        assert_eq!(legend.scale.as_ref().and_then(|s| s.max_at), Some([1, 0]));
        assert_eq!(image.pixels[1], color(SCALE_STOPS[4]));
        assert_eq!(image.pixels[0], color(scale_color(0.25)));
        assert_eq!(image.pixels[2], color(PENDING_COLOR));
        assert_eq!(image.pixels[3], color(SCALE_STOPS[0]));
    }

    #[test]
    fn cuts_count_the_pixels_painted_in_their_colour() {
        let with = |cuts: &[Cut]| {
            Some(PixelCounts {
                cuts: cuts.iter().fold(Cuts::default(), |s, &c| s.with(c)),
                ..PixelCounts::default()
            })
        };
        let pixels = [
            with(&[Cut::MinWeight, Cut::TotalInternalReflection]),
            with(&[Cut::MinWeight]),
            with(&[]),
            with(&[Cut::Budget, Cut::MinWeight]),
        ];
        let (image, legend) = paint(AovKind::Cuts, &pixels, 2, 2, &scene());
        let count = |label: &str| {
            legend
                .entries
                .iter()
                .find(|e| e.label == label)
                .map(|e| e.pixels)
        };
        // Three pixels have a min_weight cut, but only one is painted yellow: the others
        // show total internal reflection and the budget, listed before it.
        assert_eq!(count("min_weight"), Some(1));
        assert_eq!(count("total internal reflection"), Some(1));
        assert_eq!(count("ray budget"), Some(1));
        assert_eq!(count("no cut"), Some(1));
        assert_eq!(count("max_depth"), Some(0));
        let painted: u64 = legend.entries.iter().map(|e| e.pixels).sum();
        assert_eq!(painted, 4, "every pixel is counted once");
        let text = legend.to_text();
        assert!(
            text.starts_with("branches cut, by the first listed:\n"),
            "{text}"
        );
        assert!(
            text.contains("  min_weight (yellow)                     1 px\n"),
            "{text}"
        );
        assert!(
            text.contains("  total internal reflection (cyan)        1 px\n"),
            "{text}"
        );
        assert!(text.contains("  no cut (grey)"), "{text}");
        assert_eq!(image.pixels[0], color(CUT_COLORS[2]));
        assert_eq!(image.pixels[1], color(CUT_COLORS[3]));
        assert_eq!(image.pixels[3], color(CUT_COLORS[0]));
    }

    #[test]
    fn objects_are_named_in_the_legend() {
        let hit = |object| {
            Some(PixelCounts {
                object,
                ..PixelCounts::default()
            })
        };
        let pixels = [hit(Some(0)), hit(None), hit(Some(0)), hit(None)];
        let (image, legend) = paint(AovKind::Object, &pixels, 2, 2, &scene());
        assert_eq!(legend.entries[1].label, "ball");
        assert_eq!(legend.entries[1].pixels, 2);
        assert_eq!(legend.entries[0].pixels, 2);
        assert_eq!(image.pixels[0], color(category_color(0)));
    }

    #[test]
    fn each_depth_gets_its_own_swatch() {
        let deep = |depth| {
            Some(PixelCounts {
                depth,
                ..PixelCounts::default()
            })
        };
        let pixels = [deep(1), deep(3), deep(3), deep(2)];
        let (image, legend) = paint(AovKind::Depth, &pixels, 2, 2, &scene());
        let labels: Vec<_> = legend
            .entries
            .iter()
            .map(|e| (e.label.as_str(), e.pixels))
            .collect();
        assert_eq!(labels, [("depth 1", 1), ("depth 2", 1), ("depth 3", 2)]);
        assert_eq!(image.pixels[0], color(SCALE_STOPS[0]));
        assert_eq!(image.pixels[1], color(SCALE_STOPS[4]));
    }
}
