//! The sweep's renders, that time and count each setting. [`super::sweep()`] lists the
//! settings, one axis at a time from the scene's own; the run traces
//! the picture at the scene's own settings, the two references, and then each setting once
//! with ray counting on (for its picture and its rays) and `repeat` times with nothing
//! recorded (for its [`Timing`]).

use std::path::Path;
use std::time::Instant;

use crate::ground::error::Result;
use crate::output;
use crate::record::recorder::NoRecorder;
use crate::record::stats::Stats;
use crate::scene::{Scene, MAX_DEPTH_LIMIT};
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::Sampling;
use crate::tracer::render::{render, Image, Progress, RenderOptions};
use crate::tracer::Tracer;

use super::axes::{sweep, Axis, Setting, Settings, Timing};
use super::heat::heat_map;
use super::metrics::{image_error, pixel_difference};
use super::report::{mark_cheapest, CostReport, HeatMap, Measurement, Reference};
use super::{CostOptions, CostRun, REFERENCE_MAX_DEPTH, REFERENCE_SAMPLES, SCHEMA_VERSION};

fn with_settings(scene: &Scene, settings: &Settings) -> Scene {
    let mut scene = scene.clone();
    scene.max_depth = settings.max_depth;
    scene.min_weight = settings.min_weight;
    scene
}

fn tracer<'s>(scene: &'s Scene, settings: &Settings) -> Tracer<'s> {
    Tracer::new(scene)
        .with_kernels(settings.kernels)
        .with_sampling(settings.sampling)
        .with_accel(settings.accel)
}

/// How each render of the sweep runs: on the pool the sweep runs in, without a bar of its
/// own (the sweep's bar counts the renders).
const PLAIN: RenderOptions = RenderOptions {
    threads: None,
    progress: false,
};

/// The sweep of `scene` from its own settings `base` (the samples axis ending with
/// `adaptive`), on the current pool of `threads` threads: the picture at `base`, the two
/// references, then each setting measured (`load` loads the scene again for the *whole*
/// timing).
pub(super) fn sweep_in_pool(
    scene: &Scene,
    base: Settings,
    adaptive: Sampling,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    options: CostOptions,
    threads: usize,
) -> Result<CostRun> {
    let repeat = options.repeat.max(1);
    let settings = sweep(base, options.quick, adaptive);
    let steps = 3 + settings.len() as u64 * (repeat as u64 + 1);
    let bar = Progress::new(
        options.progress,
        steps,
        "{bar:30} {pos}/{len} renders, eta {eta}: {msg}",
    );

    bar.message("the scene's own settings".to_string());
    let own = {
        let traced = with_settings(scene, &base);
        render::<NoRecorder>(&tracer(&traced, &base), PLAIN)?.0
    };
    bar.inc();
    let (references, mut images) = trace_references(scene, base, &bar)?;
    let (mut measurements, heat) =
        measure_all(scene, settings, load, repeat, &own, &mut images, &bar)?;
    bar.finish();
    mark_cheapest(&mut measurements);

    let report = CostReport {
        schema: SCHEMA_VERSION,
        scene: scene
            .path
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string()),
        image: [scene.camera.width, scene.camera.height],
        quick: options.quick,
        repeat,
        threads,
        base,
        references,
        settings: measurements,
        heat_maps: heat,
    };
    let heat_maps = images.split_off(2);
    Ok(CostRun {
        report,
        references: images,
        heat_maps,
    })
}

/// The two references, traced once each with ray counting on, and their pictures: the
/// most accurate settings the tracer has, for the samples axis; the same at the scene's
/// own sampling (from `base`), for the other axes.
fn trace_references(
    scene: &Scene,
    base: Settings,
    bar: &Progress,
) -> Result<(Vec<Reference>, Vec<Image>)> {
    let reference_depth = REFERENCE_MAX_DEPTH.max(base.max_depth).min(MAX_DEPTH_LIMIT);
    let best = Settings {
        max_depth: reference_depth,
        min_weight: 0.0,
        sampling: Sampling::Grid(REFERENCE_SAMPLES),
        kernels: KernelChoice::Robust,
        accel: base.accel,
    };
    let best_at_base = Settings {
        sampling: base.sampling,
        ..best
    };
    let mut references = Vec::new();
    let mut images = Vec::new();
    for (role, settings) in [
        ("samples axis", best),
        ("other axes (the scene's sampling)", best_at_base),
    ] {
        bar.message(format!("reference for the {role}"));
        let traced = with_settings(scene, &settings);
        let started = Instant::now();
        let (image, stats) = render::<Stats>(&tracer(&traced, &settings), PLAIN)?;
        references.push(Reference {
            role,
            settings,
            trace_s: started.elapsed().as_secs_f64(),
            rays: stats.rays,
        });
        images.push(image);
        bar.inc();
    }
    Ok((references, images))
}

/// Each of `settings` measured, in order, and the heat maps: one for the least accurate
/// setting of each axis (its first) but the accel axis, which changes no picture. Their
/// pictures go after the two references in `images`.
fn measure_all(
    scene: &Scene,
    settings: Vec<Setting>,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    repeat: usize,
    own: &Image,
    images: &mut Vec<Image>,
    bar: &Progress,
) -> Result<(Vec<Measurement>, Vec<HeatMap>)> {
    let mut measurements: Vec<Measurement> = Vec::new();
    let mut heat = Vec::new();
    for setting in settings {
        let reference = if setting.axis == Axis::Samples {
            &images[0]
        } else {
            &images[1]
        };
        let (measurement, image) = measure(scene, setting, load, repeat, own, reference, bar)?;
        let setting = &measurement.setting;
        if setting.axis != Axis::Accel
            && !measurements.iter().any(|m| m.setting.axis == setting.axis)
        {
            heat.push(HeatMap {
                axis: setting.axis,
                label: setting.label.clone(),
                file: format!("heat-{}.png", setting.axis.name()),
            });
            images.push(heat_map(&image, reference));
        }
        measurements.push(measurement);
    }
    Ok((measurements, heat))
}

/// One setting measured, and its picture: traced once with ray counting on, for its
/// picture and its rays, then timed `repeat` times with nothing recorded; its error
/// against `reference`, and its largest difference from `own`, the picture at the scene's
/// own settings.
fn measure(
    scene: &Scene,
    setting: Setting,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    repeat: usize,
    own: &Image,
    reference: &Image,
    bar: &Progress,
) -> Result<(Measurement, Image)> {
    let settings = setting.settings;
    bar.message(format!("{} {}", setting.axis.name(), setting.label));
    let traced = with_settings(scene, &settings);
    let (image, stats) = render::<Stats>(&tracer(&traced, &settings), PLAIN)?;
    bar.inc();
    let (trace_times, whole_times) = timed_runs(&settings, load, repeat, bar)?;
    let error = image_error(&image, reference);
    let measurement = Measurement {
        setting,
        trace_s: Timing::of(&trace_times),
        whole_s: Timing::of(&whole_times),
        rays: stats.rays,
        intersection_tests: stats.intersection_tests,
        terminated: stats.terminated,
        shadow_rays: stats.shadow_rays,
        within_one_step: error.within_one_step(),
        error,
        own_max_difference: image
            .pixels
            .iter()
            .zip(&own.pixels)
            .map(|(&a, &b)| pixel_difference(a, b))
            .fold(0.0, f64::max),
        cheapest: false,
    };
    Ok((measurement, image))
}

/// The times of `repeat` runs at `settings`, in seconds, each with nothing recorded: the
/// render alone (*trace*), and loading the scene, rendering and encoding the PNG in
/// memory (*whole*).
fn timed_runs(
    settings: &Settings,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    repeat: usize,
    bar: &Progress,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut trace_times, mut whole_times) = (Vec::new(), Vec::new());
    for _ in 0..repeat {
        let started = Instant::now();
        let loaded = with_settings(&load()?, settings);
        let render_started = Instant::now();
        let (timed, NoRecorder) = render::<NoRecorder>(&tracer(&loaded, settings), PLAIN)?;
        let render_s = render_started.elapsed().as_secs_f64();
        let rgb = output::png::to_rgb8(&timed, false);
        let png = output::png::encode_png(timed.width, timed.height, &rgb, Path::new("cost"))?;
        std::hint::black_box(png);
        whole_times.push(started.elapsed().as_secs_f64());
        trace_times.push(render_s);
        bar.inc();
    }
    Ok((trace_times, whole_times))
}
