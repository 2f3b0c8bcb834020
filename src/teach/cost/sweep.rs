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
use crate::tracer::render::{render, RenderOptions};
use crate::tracer::Tracer;

use super::axes::{sweep, Axis, Settings, Timing};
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
    let plain = RenderOptions {
        threads: None,
        progress: false,
    };

    let steps = 3 + settings.len() as u64 * (repeat as u64 + 1);
    let bar = crate::tracer::render::Progress::new(
        options.progress,
        steps,
        "{bar:30} {pos}/{len} renders, eta {eta}: {msg}",
    );
    let begin = |message: String| bar.message(message);
    let done = || bar.inc();

    begin("the scene's own settings".to_string());
    let own = {
        let traced = with_settings(scene, &base);
        render::<NoRecorder>(&tracer(&traced, &base), plain)?.0
    };
    done();

    // The references: traced once each, with ray counting on.
    let mut references = Vec::new();
    let mut images = Vec::new();
    let mut heat = Vec::new();
    for (role, settings) in [
        ("samples axis", best),
        ("other axes (the scene's sampling)", best_at_base),
    ] {
        begin(format!("reference for the {role}"));
        let traced = with_settings(scene, &settings);
        let started = Instant::now();
        let (image, stats) = render::<Stats>(&tracer(&traced, &settings), plain)?;
        references.push(Reference {
            role,
            settings,
            trace_s: started.elapsed().as_secs_f64(),
            rays: stats.rays,
        });
        images.push(image);
        done();
    }

    let mut measurements = Vec::new();
    for setting in settings {
        let settings = setting.settings;
        begin(format!("{} {}", setting.axis.name(), setting.label));
        let traced = with_settings(scene, &settings);
        let (image, stats) = render::<Stats>(&tracer(&traced, &settings), plain)?;
        done();
        let (mut trace_times, mut whole_times) = (Vec::new(), Vec::new());
        for _ in 0..repeat {
            let started = Instant::now();
            let loaded = with_settings(&load()?, &settings);
            let render_started = Instant::now();
            let (timed, NoRecorder) = render::<NoRecorder>(&tracer(&loaded, &settings), plain)?;
            let render_s = render_started.elapsed().as_secs_f64();
            let rgb = output::png::to_rgb8(&timed, false);
            let png = output::png::encode_png(timed.width, timed.height, &rgb, Path::new("cost"))?;
            std::hint::black_box(png);
            whole_times.push(started.elapsed().as_secs_f64());
            trace_times.push(render_s);
            done();
        }
        let reference = if setting.axis == Axis::Samples {
            &images[0]
        } else {
            &images[1]
        };
        let error = image_error(&image, reference);
        // The least accurate setting of each axis (its first) gets a heat map; the accel
        // axis changes no picture and gets none.
        if setting.axis != Axis::Accel
            && !measurements
                .iter()
                .any(|m: &Measurement| m.setting.axis == setting.axis)
        {
            heat.push(HeatMap {
                axis: setting.axis,
                label: setting.label.clone(),
                file: format!("heat-{}.png", setting.axis.name()),
            });
            images.push(heat_map(&image, reference));
        }
        measurements.push(Measurement {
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
        });
    }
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
