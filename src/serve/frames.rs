//! Whole-image renders for the page, shown as they progress.
//!
//! There are [`SLOTS`] slots (the image and, in the compare view, its second setting).
//! Each has one render thread and a mailbox that holds at most one waiting job: starting a
//! render puts the job in the mailbox, replacing any job still waiting there, and raises
//! the slot's generation, which the running render checks before each row, so it stops
//! within a row. The queue of work is thus bounded: per slot, one render running (or
//! stopping) and one waiting. Rows are traced in parallel and copied into the slot's
//! frame as they finish, with each pixel's [`PixelCounts`] for the whole-image views.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;

use super::settings::Settings;
use crate::ground::math::Color;
use crate::scene::Scene;
use crate::teach::aov::{AovRecorder, PixelCounts};

/// The number of render slots.
pub const SLOTS: usize = 2;

/// One render to do.
#[derive(Clone, Debug)]
pub struct Job {
    /// The scene, with the settings already applied.
    pub scene: Arc<Scene>,
    /// The settings (for the sampling and kernels, and to report).
    pub settings: Settings,
    /// The scene's version.
    pub version: u64,
}

/// A render's picture so far.
#[derive(Clone, Debug)]
pub struct Frame {
    /// The job's generation in its slot.
    pub generation: u64,
    /// The scene's version.
    pub version: u64,
    /// Its settings.
    pub settings: Settings,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The colours, row by row (rows not done yet are zero).
    pub colors: Vec<Color>,
    /// Each pixel's counts; `None` until its row is done.
    pub counts: Vec<Option<PixelCounts>>,
    /// Which rows are done.
    pub rows: Vec<bool>,
    /// How many rows are done.
    pub rows_done: u32,
    /// When the render started.
    pub started: Instant,
    /// How long it took, once finished.
    pub took: Option<Duration>,
}

impl Frame {
    fn new(generation: u64, job: &Job) -> Self {
        let (width, height) = (job.scene.camera.width, job.scene.camera.height);
        let n = width as usize * height as usize;
        Self {
            generation,
            version: job.version,
            settings: job.settings,
            width,
            height,
            colors: vec![Color::ZERO; n],
            counts: vec![None; n],
            rows: vec![false; height as usize],
            rows_done: 0,
            started: Instant::now(),
            took: None,
        }
    }

    /// What the page polls: the render's progress.
    #[must_use]
    pub fn progress(&self) -> Progress {
        Progress {
            generation: self.generation,
            version: self.version,
            width: self.width,
            height: self.height,
            rows_done: self.rows_done,
            finished: self.took.is_some(),
            elapsed_ms: self
                .took
                .unwrap_or_else(|| self.started.elapsed())
                .as_secs_f64()
                * 1000.0,
            settings: self.settings,
        }
    }
}

/// A render's progress, as JSON.
#[derive(Clone, Debug, Serialize)]
pub struct Progress {
    /// The job's generation in its slot.
    pub generation: u64,
    /// The scene's version it renders.
    pub version: u64,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Rows done.
    pub rows_done: u32,
    /// True once every row is done.
    pub finished: bool,
    /// Milliseconds since it started (its total once finished).
    pub elapsed_ms: f64,
    /// Its settings.
    pub settings: Settings,
}

#[derive(Debug)]
struct Shared {
    generation: AtomicU64,
    stopped: std::sync::atomic::AtomicBool,
    mailbox: Mutex<Option<(u64, Job)>>,
    wake: Condvar,
    frame: Mutex<Option<Frame>>,
}

/// One render slot.
#[derive(Debug, Clone)]
pub struct Slot {
    shared: Arc<Shared>,
}

impl Slot {
    /// A slot with its render thread started.
    ///
    /// # Errors
    /// If the thread cannot be started.
    pub fn start(index: usize) -> std::io::Result<Self> {
        let shared = Arc::new(Shared {
            generation: AtomicU64::new(0),
            stopped: std::sync::atomic::AtomicBool::new(false),
            mailbox: Mutex::new(None),
            wake: Condvar::new(),
            frame: Mutex::new(None),
        });
        let worker = Arc::clone(&shared);
        std::thread::Builder::new()
            .name(format!("render-{index}"))
            .spawn(move || loop {
                let (generation, job) = {
                    let mut mailbox = worker
                        .mailbox
                        .lock()
                        .unwrap_or_else(PoisonError::into_inner);
                    loop {
                        if worker.stopped.load(Ordering::SeqCst) {
                            return;
                        }
                        if let Some(next) = mailbox.take() {
                            break next;
                        }
                        mailbox = worker
                            .wake
                            .wait(mailbox)
                            .unwrap_or_else(PoisonError::into_inner);
                    }
                };
                let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    run(&worker, generation, &job);
                }));
                if result.is_err() {
                    eprintln!("warning: a render stopped on an internal error");
                }
            })?;
        Ok(Self { shared })
    }

    /// Starts rendering `job`, stopping the render under way; returns its generation.
    pub fn render(&self, job: Job) -> u64 {
        let generation = self.shared.generation.fetch_add(1, Ordering::SeqCst) + 1;
        *self.lock_frame() = Some(Frame::new(generation, &job));
        *self
            .shared
            .mailbox
            .lock()
            .unwrap_or_else(PoisonError::into_inner) = Some((generation, job));
        self.shared.wake.notify_one();
        generation
    }

    /// Stops the render under way and ends the slot's thread.
    pub fn stop(&self) {
        self.shared.stopped.store(true, Ordering::SeqCst);
        self.shared.generation.fetch_add(1, Ordering::SeqCst);
        let _mailbox = self
            .shared
            .mailbox
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        self.shared.wake.notify_one();
    }

    fn lock_frame(&self) -> std::sync::MutexGuard<'_, Option<Frame>> {
        self.shared
            .frame
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    /// Reads the current frame (`None` before the first render).
    pub fn with_frame<T>(&self, read: impl FnOnce(&Frame) -> T) -> Option<T> {
        self.lock_frame().as_ref().map(read)
    }

    /// Waits until the current render is finished or `timeout` has passed; true if finished.
    #[must_use]
    pub fn wait(&self, timeout: Duration) -> bool {
        let start = Instant::now();
        while start.elapsed() < timeout {
            if self.with_frame(|f| f.took.is_some()).unwrap_or(false) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        false
    }
}

/// Renders `job` row by row until done or until a newer job raises the generation.
fn run(shared: &Shared, generation: u64, job: &Job) {
    let scene = &*job.scene;
    let tracer = job.settings.tracer(scene);
    let (width, height) = (scene.camera.width, scene.camera.height);
    let current = || shared.generation.load(Ordering::SeqCst) == generation;
    (0..height).into_par_iter().for_each(|y| {
        if !current() {
            return;
        }
        let mut recorder = AovRecorder::default();
        let row: Vec<Color> = (0..width)
            .map(|x| tracer.trace_pixel(x, y, &mut recorder))
            .collect();
        let mut frame = shared.frame.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(frame) = frame.as_mut().filter(|f| f.generation == generation) {
            let start = y as usize * width as usize;
            frame.colors[start..start + width as usize].copy_from_slice(&row);
            for (i, (_, _, counts)) in recorder.pixels.into_iter().enumerate() {
                frame.counts[start + i] = Some(counts);
            }
            frame.rows[y as usize] = true;
            frame.rows_done += 1;
        }
    });
    let mut frame = shared.frame.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(frame) = frame.as_mut().filter(|f| f.generation == generation) {
        if frame.rows_done == height {
            frame.took = Some(frame.started.elapsed());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracer::Tracer;

    fn job(scene: &Scene, settings: Settings) -> Job {
        Job {
            scene: Arc::new(settings.apply(scene, u64::MAX)),
            settings,
            version: 1,
        }
    }

    #[test]
    fn a_render_matches_the_command_lines_and_a_new_one_replaces_it() {
        let scene = crate::scene::load(std::path::Path::new("scenes/glass-cube.json"))
            .unwrap()
            .with_size(64, 48);
        let slot = Slot::start(0).unwrap();
        let first = slot.render(job(&scene, Settings::default()));
        let shallow = Settings {
            max_depth: Some(1),
            ..Settings::default()
        };
        let second = slot.render(job(&scene, shallow));
        assert_eq!(second, first + 1);
        assert!(slot.wait(Duration::from_secs(20)), "the render finishes");
        let (generation, colors, counts) = slot
            .with_frame(|f| (f.generation, f.colors.clone(), f.counts.clone()))
            .unwrap();
        assert_eq!(generation, second);
        let applied = shallow.apply(&scene, u64::MAX);
        let (image, _) = crate::tracer::render::render::<crate::record::recorder::NoRecorder>(
            &Tracer::new(&applied),
            crate::tracer::render::RenderOptions::default(),
        )
        .unwrap();
        assert_eq!(colors, image.pixels, "the same image as whitted render");
        assert!(counts.iter().all(|c| c.is_some_and(|c| c.depth <= 1)));
    }
}
