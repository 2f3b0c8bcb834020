//! The whole image: every pixel traced, rows in parallel.

use rayon::prelude::*;

use crate::ground::error::{Error, Result};
use crate::ground::math::Color;
use crate::record::raytree::{PixelTree, TreeRecorder};
use crate::record::recorder::MergeRecorder;
use crate::tracer::Tracer;

/// A rendered image of linear colours, row-major, the top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` colours.
    pub pixels: Vec<Color>,
}

impl Image {
    /// The colour of pixel `(x, y)`.
    ///
    /// # Panics
    /// If `(x, y)` is outside the image.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Color {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// How to run a render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Worker threads; `None` uses every core.
    pub threads: Option<usize>,
    /// Show a progress bar on stderr (only drawn when stderr is a terminal).
    pub progress: bool,
}

/// The most blocks of rows a render splits the image into, each traced with its own
/// recorder: one row per block up to 4096 rows, so that a tall image does not need a
/// recorder per row.
const MAX_BLOCKS: u32 = 4096;

/// A buffer of `count` black pixels, or an error if the memory for it cannot be had (the
/// request is refused before anything is written, rather than aborting the process).
///
/// # Errors
/// [`Error::Usage`] naming the size and the options that make it smaller.
pub fn allocate_pixels(count: u64) -> Result<Vec<Color>> {
    let bytes = count.saturating_mul(std::mem::size_of::<Color>() as u64);
    let refuse = || {
        Error::Usage(format!(
            "cannot allocate {count} pixels for the image ({:.1} GB); make it smaller with \
             --width and --height",
            bytes as f64 / 1e9
        ))
    };
    let count = usize::try_from(count).map_err(|_| refuse())?;
    let mut pixels = Vec::new();
    pixels.try_reserve_exact(count).map_err(|_| refuse())?;
    pixels.resize(count, Color::ZERO);
    Ok(pixels)
}

/// Renders every pixel with `tracer`, recording into a fresh `R` per block of rows (one
/// row per block for images up to 4096 rows); the blocks' recorders are merged in order, so
/// the result does not depend on the thread count. The image is allocated once, before any
/// pixel is traced, and each block writes its own rows in place.
///
/// # Errors
/// [`Error::Usage`] if the image cannot be allocated or the thread pool cannot be built.
pub fn render<R: MergeRecorder>(tracer: &Tracer<'_>, options: RenderOptions) -> Result<(Image, R)> {
    let camera = &tracer.scene.camera;
    let (width, height) = (camera.width, camera.height);
    let mut pixels = allocate_pixels(u64::from(width) * u64::from(height))?;
    let rows_per_block = height.div_ceil(MAX_BLOCKS).max(1);
    let block_len = (rows_per_block as usize * width as usize).max(1);
    let bar = Progress::new(
        options.progress,
        u64::from(height),
        "{bar:40} {pos}/{len} rows {elapsed_precise} (eta {eta})",
    );
    let work = || {
        pixels
            .par_chunks_mut(block_len)
            .enumerate()
            .map(|(block, colors)| {
                let mut recorder = R::default();
                let y0 = block as u32 * rows_per_block;
                tracer.trace_rows(y0, width, colors, &mut recorder);
                bar.inc_by((colors.len() / width.max(1) as usize) as u64);
                recorder
            })
            .collect::<Vec<R>>()
    };
    let recorders = in_pool(options.threads, work)?;
    bar.finish();
    let mut total = R::default();
    for recorder in recorders {
        total.merge(recorder);
    }
    Ok((
        Image {
            width,
            height,
            pixels,
        },
        total,
    ))
}

/// A progress bar on stderr, drawn only when asked for, when stderr is a terminal and when
/// the command line (feature `cli`) is built; otherwise it does nothing.
pub(crate) struct Progress {
    #[cfg(feature = "cli")]
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// A bar of `steps` steps drawn with the indicatif `template`, if `wanted`.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    pub(crate) fn new(wanted: bool, steps: u64, template: &str) -> Self {
        #[cfg(feature = "cli")]
        {
            use std::io::IsTerminal;
            let bar = (wanted && std::io::stderr().is_terminal()).then(|| {
                let bar = indicatif::ProgressBar::new(steps);
                bar.set_style(
                    indicatif::ProgressStyle::with_template(template)
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                bar
            });
            Self { bar }
        }
        #[cfg(not(feature = "cli"))]
        Self {}
    }

    /// One step done.
    pub(crate) fn inc(&self) {
        self.inc_by(1);
    }

    /// `steps` steps done.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    pub(crate) fn inc_by(&self, steps: u64) {
        #[cfg(feature = "cli")]
        if let Some(bar) = &self.bar {
            bar.inc(steps);
        }
    }

    /// Shows `message` beside the bar.
    #[cfg_attr(not(feature = "cli"), allow(unused_variables))]
    pub(crate) fn message(&self, message: String) {
        #[cfg(feature = "cli")]
        if let Some(bar) = &self.bar {
            bar.set_message(message);
        }
    }

    /// Removes the bar.
    pub(crate) fn finish(&self) {
        #[cfg(feature = "cli")]
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Runs `work` on a pool of `threads` worker threads (`None`: rayon's global pool, one per
/// core).
///
/// # Errors
/// [`Error::Usage`] if the thread pool cannot be built.
pub fn in_pool<T: Send>(threads: Option<usize>, work: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        Some(threads) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::Usage(format!("cannot start {threads} threads: {e}")))?
            .install(work)),
        None => Ok(work()),
    }
}

/// The ray trees of the given pixels, traced exactly as [`render`] traces them.
#[must_use]
pub fn trace_pixels(tracer: &Tracer<'_>, pixels: &[(u32, u32)]) -> Vec<PixelTree> {
    let mut recorder = TreeRecorder::new(tracer.scene);
    for &(x, y) in pixels {
        tracer.trace_pixel(x, y, &mut recorder);
    }
    recorder.trees
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::raytree::TreeRecorder;
    use crate::tracer::budget::OverBudget;

    /// A ball above a light, between a floor and a ceiling, seen with the image turned so
    /// that each row runs from the ceiling down to the floor: the ball shades the ceiling
    /// above it first, then lies on the floor's shadow rays beyond the light, where it
    /// must not block them.
    const BALL_ABOVE_THE_LIGHT: &str = r#"{
        "camera": {"eye": [0, 3, -10], "look_at": [0, 3, 0], "up": [-1, 0, 0],
                   "fov_deg": 70, "width": 48, "height": 36},
        "lights": [{"position": [0, 2, 0]}],
        "materials": {"m": {"kd": 0.8}},
        "objects": [
            {"polygon": {"vertices": [[-9, 0, 9], [9, 0, 9], [9, 0, -9], [-9, 0, -9]]}, "material": "m"},
            {"polygon": {"vertices": [[-9, 6, -9], [9, 6, -9], [9, 6, 9], [-9, 6, 9]]}, "material": "m"},
            {"sphere": {"center": [0, 4, 0], "radius": 0.7}, "material": "m"}
        ]}"#;

    /// A plain render keeps each light's last blocker from pixel to pixel and tests it
    /// first; a recorded pixel searches afresh. Their colours must be the same bits.
    #[test]
    fn a_plain_render_gives_every_pixel_the_colour_its_recorded_tree_gives() {
        let path = |name: &str| format!("{}/scenes/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let mut scenes = vec![(
            "ball above the light",
            crate::scene::parse(BALL_ABOVE_THE_LIGHT, std::path::Path::new("ball.json")).unwrap(),
        )];
        for name in ["shadows", "cornell", "glass-cube", "shapes", "whitted-1980"] {
            let mut scene = crate::scene::load(std::path::Path::new(&path(name))).unwrap();
            scene.camera.width = 48;
            scene.camera.height = 36;
            scenes.push((name, scene));
        }
        for (name, scene) in &scenes {
            let tracer = Tracer::new(scene);
            let options = RenderOptions {
                threads: Some(1),
                progress: false,
            };
            let (image, _) = render::<OverBudget>(&tracer, options).unwrap();
            for y in 0..36 {
                for x in 0..48 {
                    let mut tree = TreeRecorder::new(scene);
                    let color = tracer.trace_pixel(x, y, &mut tree);
                    assert_eq!(
                        image.get(x, y).to_array().map(f64::to_bits),
                        color.to_array().map(f64::to_bits),
                        "{name}: pixel ({x}, {y})"
                    );
                }
            }
        }
    }
}
