//! Whole-image views of how the tracer worked, one number per pixel: the depth its rays
//! reached, the rays it traced, the intersection tests they ran, the object its viewing
//! ray hit, and which branches were cut (total internal reflection, `max_depth`,
//! `min_weight`, the ray budget). Render people call such per-pixel channels AOVs
//! ("arbitrary output variables").
//!
//! [`AovRecorder`] gathers a [`PixelCounts`] per pixel while the image renders; [`paint`]
//! turns one [`AovKind`] of them into an image and its [`Legend`]; [`with_legend`] draws
//! the legend into a strip below the image, so that `whitted render --aov KIND -o out.png`
//! writes one self-contained PNG.

mod paint;
mod strip;

use serde::Serialize;

use crate::ground::error::Result;
use crate::ground::ray::RayKind;
use crate::record::recorder::{HitRecord, MergeRecorder, Outcome, RayStart, Recorder};
use crate::stages::sampling::Sampling;
use crate::tracer::render::{render, Image, RenderOptions};
use crate::tracer::Tracer;

pub use paint::{
    category_color, paint, scale_color, Legend, LegendEntry, Scale, CUT_COLORS, SCALE_STOPS,
};
pub use strip::with_legend;

/// Which whole-image view.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum AovKind {
    /// The deepest viewing, reflection or refraction ray of the pixel (shadow rays are not
    /// limited by max_depth and do not count).
    Depth,
    /// Rays traced for the pixel, all kinds and samples.
    Rays,
    /// Ray-object intersection tests run for the pixel.
    Tests,
    /// The object the pixel's (first) viewing ray hit.
    Object,
    /// Where branches were cut: total internal reflection, max_depth, min_weight, budget.
    Cuts,
}

impl AovKind {
    /// Every view, in the order the page lists them.
    pub const ALL: [AovKind; 5] = [
        Self::Depth,
        Self::Rays,
        Self::Tests,
        Self::Object,
        Self::Cuts,
    ];

    /// The name used on the command line and in the page.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Depth => "depth",
            Self::Rays => "rays",
            Self::Tests => "tests",
            Self::Object => "object",
            Self::Cuts => "cuts",
        }
    }

    /// The view named `name`, if there is one.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// The kinds of cut a pixel can have, as bits of [`Cuts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cut {
    /// A refraction ray beyond the critical angle (slide 26).
    TotalInternalReflection,
    /// A branch that would go deeper than max_depth (slide 10, criterion 4).
    MaxDepth,
    /// A branch whose weight fell below min_weight (slide 10, criterion 3).
    MinWeight,
    /// A branch over the pixel's ray budget.
    Budget,
}

impl Cut {
    /// Every cut, the most telling first: a pixel with several cuts is painted with the
    /// first of them it has.
    pub const BY_PRIORITY: [Cut; 4] = [
        Self::Budget,
        Self::MaxDepth,
        Self::TotalInternalReflection,
        Self::MinWeight,
    ];

    /// The cut that a not-traced outcome stands for (none for an effect that is off).
    #[must_use]
    pub fn of(outcome: Outcome) -> Option<Self> {
        match outcome {
            Outcome::TotalInternalReflection => Some(Self::TotalInternalReflection),
            Outcome::MaxDepth => Some(Self::MaxDepth),
            Outcome::BelowMinWeight => Some(Self::MinWeight),
            Outcome::Budget => Some(Self::Budget),
            _ => None,
        }
    }

    /// How the legend names it.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::TotalInternalReflection => "total internal reflection",
            Self::MaxDepth => "max_depth",
            Self::MinWeight => "min_weight",
            Self::Budget => "ray budget",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// A set of [`Cut`]s.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Cuts(u8);

impl Cuts {
    /// True when the set holds `cut`.
    #[must_use]
    pub fn contains(self, cut: Cut) -> bool {
        self.0 & cut.bit() != 0
    }

    /// The set with `cut` added.
    #[must_use]
    pub fn with(self, cut: Cut) -> Self {
        Self(self.0 | cut.bit())
    }

    /// The first cut of [`Cut::BY_PRIORITY`] in the set.
    #[must_use]
    pub fn first(self) -> Option<Cut> {
        Cut::BY_PRIORITY.into_iter().find(|&c| self.contains(c))
    }
}

impl Serialize for Cuts {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        let cuts: Vec<Cut> = Cut::BY_PRIORITY
            .into_iter()
            .filter(|&c| self.contains(c))
            .collect();
        cuts.serialize(serializer)
    }
}

/// What one pixel cost and met.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct PixelCounts {
    /// The deepest viewing, reflection or refraction ray traced.
    pub depth: u32,
    /// Rays traced, all kinds and samples.
    pub rays: u64,
    /// Ray-object intersection tests.
    pub tests: u64,
    /// The object the first viewing ray hit (`None`: the background).
    pub object: Option<usize>,
    /// The cuts among its branches.
    pub cuts: Cuts,
}

impl PixelCounts {
    /// The number the view `kind` shows for this pixel (the object's index + 1, 0 for the
    /// background; for cuts, the first cut's place in [`Cut::BY_PRIORITY`] + 1, 0 for none).
    #[must_use]
    pub fn value(&self, kind: AovKind) -> u64 {
        match kind {
            AovKind::Depth => u64::from(self.depth),
            AovKind::Rays => self.rays,
            AovKind::Tests => self.tests,
            AovKind::Object => self.object.map_or(0, |o| o as u64 + 1),
            AovKind::Cuts => self.cuts.first().map_or(0, |c| {
                Cut::BY_PRIORITY.iter().position(|&p| p == c).unwrap_or(0) as u64 + 1
            }),
        }
    }
}

/// A recorder that keeps a [`PixelCounts`] per pixel, in the order the pixels end.
#[derive(Clone, Debug, Default)]
pub struct AovRecorder {
    current: PixelCounts,
    /// True between the first viewing ray's `enter` and its `hit` (or its first child).
    first_viewing_open: bool,
    viewing_seen: bool,
    /// Each finished pixel: `(x, y, counts)`.
    pub pixels: Vec<(u32, u32, PixelCounts)>,
}

impl Recorder for AovRecorder {
    #[inline]
    fn enter(&mut self, ray: &RayStart) {
        self.current.rays += 1;
        if ray.kind != RayKind::Shadow {
            self.current.depth = self.current.depth.max(ray.depth);
        }
        self.first_viewing_open = ray.kind == RayKind::Viewing && !self.viewing_seen;
        if ray.kind == RayKind::Viewing {
            self.viewing_seen = true;
        }
    }

    #[inline]
    fn intersection_tests(&mut self, count: u64) {
        self.current.tests += count;
    }

    #[inline]
    fn hit(&mut self, hit: &HitRecord) {
        if self.first_viewing_open {
            self.current.object = Some(hit.object);
            self.first_viewing_open = false;
        }
    }

    #[inline]
    fn leave(&mut self, _outcome: Outcome, _color: crate::ground::math::Color) {
        self.first_viewing_open = false;
    }

    #[inline]
    fn not_traced(&mut self, _ray: &RayStart, reason: Outcome) {
        if let Some(cut) = Cut::of(reason) {
            self.current.cuts = self.current.cuts.with(cut);
        }
    }

    fn end_pixel(
        &mut self,
        x: u32,
        y: u32,
        _color: crate::ground::math::Color,
        _sampling: &Sampling,
    ) {
        self.pixels.push((x, y, std::mem::take(&mut self.current)));
        self.first_viewing_open = false;
        self.viewing_seen = false;
    }
}

impl MergeRecorder for AovRecorder {
    fn merge(&mut self, other: Self) {
        self.pixels.extend(other.pixels);
    }
}

/// Renders the scene of `tracer` and paints the view `kind`, with its legend drawn below;
/// the legend too, for the text that says what the picture shows.
///
/// # Errors
/// As [`render`].
pub fn render_view(
    tracer: &Tracer<'_>,
    kind: AovKind,
    options: RenderOptions,
) -> Result<(Image, Legend)> {
    let (image, recorder) = render::<AovRecorder>(tracer, options)?;
    let counts: Vec<Option<PixelCounts>> = recorder.pixels.iter().map(|p| Some(p.2)).collect();
    let (view, legend) = paint(kind, &counts, image.width, image.height, tracer.scene);
    Ok((with_legend(&view, &legend), legend))
}

/// The coding answer of lesson 13, compiled and run as a doctest so that it cannot rot.
#[cfg(doctest)]
#[doc = include_str!("../../../lessons/answers/13-debugging-a-pixel.md")]
struct Answers13;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::raytree::TreeRecorder;

    fn glass_cube() -> crate::scene::Scene {
        crate::scene::load(std::path::Path::new("scenes/glass-cube.json")).expect("scene loads")
    }

    #[test]
    fn counts_agree_with_the_ray_tree() {
        let scene = glass_cube();
        let tracer = Tracer::new(&scene);
        for (x, y) in [(160, 60), (10, 10), (160, 200)] {
            let mut both = (AovRecorder::default(), TreeRecorder::new(&scene));
            tracer.trace_pixel(x, y, &mut both);
            let (aov, trees) = both;
            let counts = aov.pixels[0].2;
            let tree = &trees.trees[0];
            let traced: Vec<_> = tree
                .nodes()
                .filter(|n| !n.outcome.is_not_traced())
                .collect();
            assert_eq!(counts.rays, traced.len() as u64, "{x},{y}");
            let deepest = traced
                .iter()
                .filter(|n| n.kind != RayKind::Shadow)
                .map(|n| n.depth)
                .max()
                .unwrap_or(0);
            assert_eq!(counts.depth, deepest, "{x},{y}");
            let object = tree.samples[0].hit.as_ref().map(|h| h.object_index);
            assert_eq!(counts.object, object, "{x},{y}");
            let tir = tree
                .nodes()
                .any(|n| n.outcome == Outcome::TotalInternalReflection);
            assert_eq!(counts.cuts.contains(Cut::TotalInternalReflection), tir);
        }
    }

    #[test]
    fn pixel_160_60_of_the_glass_cube_has_a_total_internal_reflection_first_after_max_depth() {
        // Its tree (README, "The ray tree") has TIR and min_weight cuts but none at max_depth.
        let scene = glass_cube();
        let mut aov = AovRecorder::default();
        Tracer::new(&scene).trace_pixel(160, 60, &mut aov);
        let cuts = aov.pixels[0].2.cuts;
        assert!(cuts.contains(Cut::TotalInternalReflection));
        assert!(cuts.contains(Cut::MinWeight));
        assert!(!cuts.contains(Cut::MaxDepth));
        assert_eq!(cuts.first(), Some(Cut::TotalInternalReflection));
        assert_eq!(aov.pixels[0].2.value(AovKind::Cuts), 3);
    }

    #[test]
    fn a_render_gives_one_count_per_pixel_in_row_order() {
        let scene = glass_cube().with_size(16, 12);
        let tracer = Tracer::new(&scene);
        let (_, recorder) = render::<AovRecorder>(&tracer, RenderOptions::default()).unwrap();
        assert_eq!(recorder.pixels.len(), 16 * 12);
        assert_eq!(recorder.pixels[17].0, 1);
        assert_eq!(recorder.pixels[17].1, 1);
        assert!(recorder
            .pixels
            .iter()
            .all(|p| p.2.rays >= 1 && p.2.tests >= 1));
    }

    #[test]
    fn names_round_trip() {
        for kind in AovKind::ALL {
            assert_eq!(AovKind::from_name(kind.name()), Some(kind));
        }
        assert_eq!(AovKind::from_name("colour"), None);
    }
}
