//! Whitted's adaptive antialiasing: it matches the 4×4 grid on most pixels for fewer rays,
//! and a traced pixel's tree shows every viewing ray and reproduces the rendered colour.

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

use whitted::ground::math::Color;
use whitted::ground::ray::RayKind;
use whitted::record::stats::Stats;
use whitted::stages::sampling::Sampling;
use whitted::tracer::render::{render, trace_pixels, RenderOptions};
use whitted::{scene, Scene, Tracer};

fn whitted_1980(width: u32, height: u32) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted-1980.json");
    scene::load(&path).unwrap().with_size(width, height)
}

fn render_with(scene: &Scene, sampling: Sampling, threads: usize) -> (Vec<Color>, Stats) {
    let tracer = Tracer::new(scene).with_sampling(sampling);
    let options = RenderOptions {
        threads: Some(threads),
        progress: false,
    };
    let (image, stats) = render::<Stats>(&tracer, options).unwrap();
    (image.pixels, stats)
}

const ADAPTIVE: Sampling = Sampling::Adaptive {
    threshold: 0.02,
    depth: 2,
};

#[test]
fn adaptive_matches_the_4x4_grid_on_most_pixels_for_fewer_rays() {
    let scene = whitted_1980(160, 120);
    let (grid, grid_stats) = render_with(&scene, Sampling::Grid(4), 2);
    let (adaptive, stats) = render_with(&scene, ADAPTIVE, 2);
    let within = grid
        .iter()
        .zip(&adaptive)
        .filter(|(a, b)| (**a - **b).abs().max_element() <= 1.0 / 255.0)
        .count();
    let share = within as f64 / grid.len() as f64;
    // The far checkerboard has detail finer than any of these samplings, so two estimates
    // of it never agree everywhere: the 3×3 grid is within 1/255 of the 4×4 on 83% of the
    // pixels. Adaptive sampling does about as well for half the viewing rays of the 4×4.
    assert!(share > 0.75, "only {:.1}% within 1/255", 100.0 * share);
    assert_eq!(grid_stats.rays.viewing, 16 * 160 * 120);
    assert!(
        stats.rays.viewing * 3 < grid_stats.rays.viewing * 2,
        "{} viewing rays against the grid's {}",
        stats.rays.viewing,
        grid_stats.rays.viewing
    );
    // Never more than the full (2^depth + 1)² corners, never fewer than the 4 corners.
    let pixels = 160 * 120;
    assert!(stats.rays.viewing <= 25 * pixels && stats.rays.viewing > 4 * pixels);
    // The flat sky costs its 4 corners: pixel (0, 0) is blue sky.
    let tracer = Tracer::new(&scene).with_sampling(ADAPTIVE);
    assert_eq!(trace_pixels(&tracer, &[(0, 0)])[0].samples.len(), 4);
}

#[test]
fn adaptive_renders_the_same_on_any_thread_count() {
    let scene = whitted_1980(64, 48);
    let (one, s1) = render_with(&scene, ADAPTIVE, 1);
    let (two, s2) = render_with(&scene, ADAPTIVE, 2);
    assert_eq!(one, two);
    assert_eq!(s1, s2);
}

#[test]
fn a_traced_adaptive_pixel_is_the_rendered_pixel_and_shows_each_viewing_ray() {
    let scene = whitted_1980(64, 48);
    let (image, _) = render_with(&scene, ADAPTIVE, 2);
    let tracer = Tracer::new(&scene).with_sampling(ADAPTIVE);
    let mut split = 0;
    for y in (0..48).step_by(3) {
        for x in (0..64).step_by(3) {
            let tree = &trace_pixels(&tracer, &[(x, y)])[0];
            assert_eq!(tree.color, image[(y * 64 + x) as usize], "pixel {x},{y}");
            // One viewing ray per corner traced, each at a distinct corner of the 5×5 grid.
            let mut stats = Stats::default();
            tracer.trace_pixel(x, y, &mut stats);
            assert_eq!(tree.samples.len() as u64, stats.rays.viewing);
            let mut colors = HashMap::new();
            for sample in &tree.samples {
                assert_eq!(sample.kind, RayKind::Viewing);
                let [sx, sy] = sample.sample.unwrap();
                assert_eq!((sx * 4.0).fract(), 0.0);
                assert!(sx >= f64::from(x) && sx <= f64::from(x + 1));
                let key = (sx.to_bits(), sy.to_bits());
                assert!(colors.insert(key, sample.color).is_none(), "traced twice");
            }
            // The documented rule rebuilds the pixel from the tree's rays alone.
            let rebuilt =
                ADAPTIVE.pixel_color(x, y, |sx, sy| colors[&(sx.to_bits(), sy.to_bits())]);
            assert_eq!(rebuilt, tree.color);
            // Each ray's contribution is weighted by its share of the pixel, and they add up.
            let total: Color = tree.nodes().map(|n| n.contribution).sum();
            assert!(
                (total - tree.color).abs().max_element() < 1e-12,
                "pixel {x},{y}: contributions {total} ≠ {}",
                tree.color
            );
            if tree.samples.len() > 4 {
                split += 1;
            }
        }
    }
    assert!(
        split > 10,
        "only {split} pixels were split: the test sees no edge"
    );
}

#[test]
fn the_command_line_selects_adaptive_sampling_and_rejects_bad_values() {
    let dir = std::env::temp_dir().join(format!("whitted-adaptive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let whitted = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_whitted"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap()
    };
    let json = dir.join("tree.json");
    let out = whitted(&[
        "trace",
        "scenes/whitted-1980.json",
        "--pixel",
        "0,0",
        "--aa",
        "adaptive",
        "--aa-depth",
        "3",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let positions: Vec<&serde_json::Value> = tree["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| &s["sample"])
        .collect();
    assert_eq!(
        positions,
        [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
            .iter()
            .map(|p| serde_json::json!(p))
            .collect::<Vec<_>>()
            .iter()
            .collect::<Vec<_>>()
    );
    for bad in [
        vec!["--aa", "adaptive", "--aa-threshold", "-1"],
        vec!["--aa", "adaptive", "--aa-depth", "7"],
        vec!["--aa", "jitter"],
    ] {
        let mut args = vec!["trace", "scenes/whitted-1980.json", "--pixel", "0,0"];
        args.extend(bad.iter().copied());
        let out = whitted(&args);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
