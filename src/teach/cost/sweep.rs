//! The sweep's renders, that time and count each setting. [`super::sweep()`] lists the
//! settings, one axis at a time from the scene's own; the run traces the picture at the
//! scene's own settings, the two references, and each setting once with ray counting on
//! (for its picture and its rays), all on every core; then it times the settings with
//! nothing recorded, on the timing pool, interleaved: round after round, each setting that
//! still needs runs ([`RunPlan::done`]) runs once, in the sweep's order on odd rounds and
//! in reverse on even ones, so that a slow spell of the machine falls on every setting
//! alike.

use std::path::Path;
use std::time::Instant;

use super::clock::Clock;

use crate::ground::error::Result;
use crate::output;
use crate::record::recorder::NoRecorder;
use crate::record::stats::Stats;
use crate::scene::{Scene, MAX_DEPTH_LIMIT};
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::Sampling;
use crate::tracer::render::{render, Image, Progress, RenderOptions};
use crate::tracer::Tracer;

use super::axes::{sweep, Axis, RunPlan, Setting, Settings, Timing};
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
/// `adaptive`), its untimed renders on the current pool, its timed runs on `timing` (of
/// `threads` threads): the picture at `base`, the two references, each setting counted,
/// then every setting timed (`load` loads the scene again for the *whole* timing).
pub(super) fn sweep_in_pool(
    scene: &Scene,
    base: Settings,
    adaptive: Sampling,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    options: CostOptions,
    timing: &rayon::ThreadPool,
    threads: usize,
) -> Result<CostRun> {
    let plan = options.runs;
    let settings = sweep(base, options.quick, adaptive);
    let steps = 3 + settings.len() as u64 * (plan.most.max(plan.least).max(1) as u64 + 1);
    let bar = Progress::new(
        options.progress,
        steps,
        "{bar:30} {pos}/{len} renders at most, eta {eta}: {msg}",
    );

    bar.message("the scene's own settings".to_string());
    let own = {
        let traced = with_settings(scene, &base);
        render::<NoRecorder>(&tracer(&traced, &base), PLAIN)?.0
    };
    bar.inc();
    let (references, mut images) = trace_references(scene, base, &bar)?;
    let (mut measurements, heat) = measure_all(scene, settings, &own, &mut images, &bar)?;
    // Every timed run, and the clock it reads, on the timing pool's first thread.
    let clock = timing.install(|| Clock::for_threads(threads));
    let times = timing.install(|| {
        interleaved(measurements.len(), plan, |i| {
            let setting = &measurements[i].setting;
            bar.message(format!("timing {} {}", setting.axis.name(), setting.label));
            let run = timed_run(&setting.settings, load, clock);
            bar.inc();
            run
        })
    })?;
    bar.finish();
    for (m, runs) in measurements.iter_mut().zip(times) {
        let (trace, whole): (Vec<f64>, Vec<f64>) = runs.into_iter().unzip();
        m.trace_s = Timing::of(&trace);
        m.whole_s = Timing::of(&whole);
        m.spread_within_target = m.trace_s.within(plan.spread);
    }
    mark_cheapest(&mut measurements);

    let report = CostReport {
        schema: SCHEMA_VERSION,
        scene: scene
            .path
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string()),
        image: [scene.camera.width, scene.camera.height],
        quick: options.quick,
        runs: plan,
        threads,
        clock,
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

/// Runs `run(i)` for settings `i` in `0..count`, interleaved: in each round every setting
/// that `plan` says needs more runs (judged by the first of the two times `run` returns)
/// runs once, in order on the first round and every odd one, in reverse on the others;
/// until none needs more. Each setting's results, in the order they were taken.
///
/// # Errors
/// The first error `run` returns.
pub fn interleaved<F>(count: usize, plan: RunPlan, mut run: F) -> Result<Vec<Vec<(f64, f64)>>>
where
    F: FnMut(usize) -> Result<(f64, f64)>,
{
    let mut times: Vec<Vec<(f64, f64)>> = vec![Vec::new(); count];
    let needs_more = |runs: &[(f64, f64)]| {
        let trace: Vec<f64> = runs.iter().map(|r| r.0).collect();
        !plan.done(&trace)
    };
    for round in 0.. {
        let mut order: Vec<usize> = (0..count).filter(|&i| needs_more(&times[i])).collect();
        if order.is_empty() {
            break;
        }
        if round % 2 == 1 {
            order.reverse();
        }
        for i in order {
            times[i].push(run(i)?);
        }
    }
    Ok(times)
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

/// Each of `settings` counted, in order (their times are filled in later), and the heat
/// maps: one for the least accurate setting of each axis (its first) but the accel axis,
/// which changes no picture. Their pictures go after the two references in `images`.
fn measure_all(
    scene: &Scene,
    settings: Vec<Setting>,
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
        let (measurement, image) = measure(scene, setting, own, reference, bar)?;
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

/// One setting counted, and its picture: traced once with ray counting on, for its picture,
/// its rays and its intersection tests; its error against `reference`, and its largest
/// difference from `own`, the picture at the scene's own settings. Its times are left
/// empty.
fn measure(
    scene: &Scene,
    setting: Setting,
    own: &Image,
    reference: &Image,
    bar: &Progress,
) -> Result<(Measurement, Image)> {
    let settings = setting.settings;
    bar.message(format!("{} {}", setting.axis.name(), setting.label));
    let traced = with_settings(scene, &settings);
    let (image, stats) = render::<Stats>(&tracer(&traced, &settings), PLAIN)?;
    bar.inc();
    let error = image_error(&image, reference);
    let pixels = (u64::from(image.width) * u64::from(image.height)).max(1) as f64;
    let measurement = Measurement {
        setting,
        trace_s: Timing::of(&[]),
        whole_s: Timing::of(&[]),
        spread_within_target: false,
        rays_per_pixel: stats.rays.total() as f64 / pixels,
        tests_per_pixel: stats.intersection_tests as f64 / pixels,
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

/// One run at `settings`, with nothing recorded, on the current pool, timed on `clock`: the
/// time of the render alone (*trace*), and of loading the scene, rendering and encoding
/// the PNG in memory (*whole*), in seconds.
fn timed_run(
    settings: &Settings,
    load: &(dyn Fn() -> Result<Scene> + Sync),
    clock: Clock,
) -> Result<(f64, f64)> {
    let started = clock.start();
    let loaded = with_settings(&load()?, settings);
    let render_started = clock.start();
    let (timed, NoRecorder) = render::<NoRecorder>(&tracer(&loaded, settings), PLAIN)?;
    let render_s = render_started.seconds();
    let rgb = output::png::to_rgb8(&timed, false);
    let png = output::png::encode_png(timed.width, timed.height, &rgb, Path::new("cost"))?;
    std::hint::black_box(png);
    Ok((render_s, started.seconds()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_are_interleaved_and_stop_when_steady_or_at_the_budget() {
        let plan = RunPlan {
            least: 6,
            most: 9,
            spread: 0.05,
        };
        // Setting 1 alternates 1 and 2 ms (never steady); 0 and 2 are steady.
        let mut order = Vec::new();
        let times = interleaved(3, plan, |i| {
            order.push(i);
            let noisy = 1.0 + (order.iter().filter(|&&j| j == 1).count() % 2) as f64;
            Ok((if i == 1 { noisy } else { 1.0 }, 1.0))
        })
        .unwrap();
        let runs: Vec<usize> = times.iter().map(Vec::len).collect();
        assert_eq!(runs, [6, 9, 6]);
        // Six full rounds, alternately forwards and backwards, then the noisy one alone.
        let rounds = [0, 1, 2, 2, 1, 0].repeat(3);
        assert_eq!(order[..18], rounds[..]);
        assert_eq!(order[18..], [1, 1, 1]);
        // An error stops the runs.
        let failing = interleaved(2, plan, |i| {
            if i == 1 {
                Err(crate::ground::error::Error::Usage("no".into()))
            } else {
                Ok((1.0, 1.0))
            }
        });
        assert!(failing.is_err());
    }
}
