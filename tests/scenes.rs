//! Every shipped scene loads, renders (small) without NaN, identically on any number of
//! threads, and simulates only the effects it calls for.

use std::path::{Path, PathBuf};

use whitted::record::recorder::NoRecorder;
use whitted::record::stats::Stats;
use whitted::scene::effects::{Effect, Effects};
use whitted::tracer::render::{render, trace_pixels, RenderOptions};
use whitted::{scene, Scene, Tracer};

fn shipped_scenes() -> Vec<PathBuf> {
    let mut scenes = Vec::new();
    for dir in ["scenes", "scenes/lessons", "scenes/hard"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "json") {
                scenes.push(path);
            }
        }
    }
    scenes.sort();
    assert!(
        scenes.len() >= 14,
        "expected the shipped scenes, found {scenes:?}"
    );
    scenes
}

/// The scene at a small size that keeps its aspect ratio.
fn small(path: &Path) -> Scene {
    let scene = scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (w, h) = (scene.camera.width, scene.camera.height);
    let width = w.min(48);
    let height = (h * width / w).max(1);
    scene.with_size(width, height)
}

fn render_with_threads(
    scene: &Scene,
    threads: usize,
) -> (Vec<whitted::ground::math::Color>, Stats) {
    let tracer = Tracer::new(scene);
    let (image, stats) = render::<Stats>(
        &tracer,
        RenderOptions {
            threads: Some(threads),
            progress: false,
        },
    )
    .unwrap();
    (image.pixels, stats)
}

#[test]
fn every_scene_renders_finite_pixels_of_the_right_size() {
    for path in shipped_scenes() {
        let scene = small(&path);
        let (pixels, stats) = render_with_threads(&scene, 2);
        assert_eq!(
            pixels.len() as u32,
            scene.camera.width * scene.camera.height,
            "{}",
            path.display()
        );
        assert!(
            pixels
                .iter()
                .all(|p| p.is_finite() && p.min_element() >= 0.0),
            "{}: a pixel is NaN, infinite or negative",
            path.display()
        );
        assert_eq!(
            stats.rays.viewing,
            u64::from(scene.camera.width * scene.camera.height)
        );
        assert!(stats.max_depth_reached <= scene.max_depth);
    }
}

#[test]
fn the_image_does_not_depend_on_the_thread_count() {
    for path in shipped_scenes() {
        let scene = small(&path);
        let (one, stats_one) = render_with_threads(&scene, 1);
        let (three, stats_three) = render_with_threads(&scene, 3);
        assert!(
            one == three,
            "{}: images differ between 1 and 3 threads",
            path.display()
        );
        assert_eq!(stats_one, stats_three, "{}", path.display());
    }
}

#[test]
fn recording_does_not_change_the_image() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted-1980.json");
    let scene = small(&path);
    let tracer = Tracer::new(&scene);
    let (plain, NoRecorder) = render::<NoRecorder>(&tracer, RenderOptions::default()).unwrap();
    let (counted, _) = render::<Stats>(&tracer, RenderOptions::default()).unwrap();
    assert!(plain == counted);
}

/// Rays by kind for a scene with some effects turned off on the "command line".
fn rays_with(scene: &Scene, allowed: Effects) -> Stats {
    let mut narrowed = scene.clone();
    narrowed.effects = narrowed.effects.narrowed(allowed);
    render_with_threads(&narrowed, 2).1
}

#[test]
fn turning_an_effect_off_removes_its_rays() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted-1980.json");
    let scene = small(&path);
    let all = rays_with(&scene, Effects::ALL);
    assert!(all.rays.shadow > 0 && all.rays.reflection > 0 && all.rays.refraction > 0);

    let no_shadows = rays_with(&scene, Effects::ALL.without(Effect::Shadows));
    assert_eq!(no_shadows.rays.shadow, 0);
    assert!(
        no_shadows.terminated.effect_off > 0,
        "the skipped shadow rays are reported"
    );
    assert_eq!(
        no_shadows.rays.reflection, all.rays.reflection,
        "other effects are untouched"
    );

    let no_reflection = rays_with(&scene, Effects::ALL.without(Effect::Reflection));
    assert_eq!(no_reflection.rays.reflection, 0);

    let no_refraction = rays_with(&scene, Effects::ALL.without(Effect::Refraction));
    assert_eq!(no_refraction.rays.refraction, 0);

    let none = rays_with(&scene, Effects::NONE);
    assert_eq!(
        none.rays.total(),
        none.rays.viewing,
        "only viewing rays remain"
    );
    // With nothing but viewing rays, each pixel costs the lecture's loop one test per
    // object.
    let mut narrowed = scene.clone();
    narrowed.effects = narrowed.effects.narrowed(Effects::NONE);
    let tracer = Tracer::new(&narrowed).with_accel(whitted::search::AccelChoice::None);
    let (_, list) = render::<Stats>(&tracer, RenderOptions::default()).unwrap();
    assert_eq!(
        list.intersection_tests,
        none.rays.viewing * scene.objects.len() as u64
    );
}

#[test]
fn a_scene_gets_only_the_effects_it_uses() {
    // shadows.json has no reflective material and no texture: no reflection ray at all.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/shadows.json");
    let scene = small(&path);
    assert!(!scene.effects.is_on(Effect::Reflection));
    assert!(!scene.effects.is_on(Effect::Textures));
    let stats = render_with_threads(&scene, 2).1;
    assert_eq!(stats.rays.reflection, 0);
    assert!(stats.rays.refraction > 0, "its film ball is transparent");
    assert!(
        stats.shadow_rays.filtered > 0,
        "shadow rays pass through the film ball"
    );
    assert!(
        stats.shadow_rays.blocked > 0,
        "and are stopped by the clay ball"
    );
}

#[test]
fn a_traced_pixel_equals_the_rendered_pixel_bit_for_bit() {
    for path in shipped_scenes() {
        let scene = small(&path);
        let tracer = Tracer::new(&scene);
        let (image, NoRecorder) = render::<NoRecorder>(&tracer, RenderOptions::default()).unwrap();
        let (w, h) = (scene.camera.width, scene.camera.height);
        let pixels = [(0, 0), (w / 2, h / 2), (w / 3, 2 * h / 3), (w - 1, h - 1)];
        for (tree, &(x, y)) in trace_pixels(&tracer, &pixels).iter().zip(&pixels) {
            assert_eq!(
                tree.color,
                image.get(x, y),
                "{} pixel {x},{y}",
                path.display()
            );
        }
    }
}
