//! The whole image: every pixel traced, rows in parallel.

use std::io::IsTerminal;

use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::math::Color;
use crate::raytree::{PixelTree, TreeRecorder};
use crate::recorder::MergeRecorder;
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

/// Renders every pixel with `tracer`, recording into a fresh `R` per row; the rows'
/// recorders are merged in row order, so the result does not depend on the thread count.
///
/// # Errors
/// [`Error::Usage`] if the thread pool cannot be built.
pub fn render<R: MergeRecorder>(tracer: &Tracer<'_>, options: RenderOptions) -> Result<(Image, R)> {
    let camera = &tracer.scene.camera;
    let (width, height) = (camera.width, camera.height);
    let bar = if options.progress && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(u64::from(height));
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} rows {elapsed_precise} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(bar)
    } else {
        None
    };
    let work = || {
        (0..height)
            .into_par_iter()
            .map(|y| {
                let mut recorder = R::default();
                let row: Vec<Color> = (0..width)
                    .map(|x| tracer.trace_pixel(x, y, &mut recorder))
                    .collect();
                if let Some(bar) = &bar {
                    bar.inc(1);
                }
                (row, recorder)
            })
            .collect::<Vec<_>>()
    };
    let rows = match options.threads {
        Some(threads) => rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| Error::Usage(format!("cannot start {threads} threads: {e}")))?
            .install(work),
        None => work(),
    };
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut pixels = Vec::with_capacity(width as usize * height as usize);
    let mut total = R::default();
    for (row, recorder) in rows {
        pixels.extend(row);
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

/// The ray trees of the given pixels, traced exactly as [`render`] traces them.
#[must_use]
pub fn trace_pixels(tracer: &Tracer<'_>, pixels: &[(u32, u32)]) -> Vec<PixelTree> {
    let mut recorder = TreeRecorder::new(tracer.scene);
    for &(x, y) in pixels {
        tracer.trace_pixel(x, y, &mut recorder);
    }
    recorder.trees
}
