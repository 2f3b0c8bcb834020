//! Two promises checked through the real paths: `whitted trace` reports for a pixel the
//! colour that `whitted render` writes into the PNG (with one sample, a 3×3 grid and
//! adaptive antialiasing), and a full-size render is the same on 1, 2 and 7 threads. The
//! JSON scenes are all checked; of the SPD scenes (NFF, `scenes/spd/`), those that a small
//! render traces in a fraction of a second, at a small size (the others hold thousands of
//! objects, tested one by one by the object list, and take seconds for even a small image).

use std::path::{Path, PathBuf};
use std::process::Command;

use whitted::ground::math::Color;
use whitted::record::stats::Stats;
use whitted::tracer::render::{render, Image, RenderOptions};
use whitted::{scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Every scene that ships: `scenes/`, the lessons' and the hard cases'.
fn shipped_scenes() -> Vec<PathBuf> {
    let mut scenes = Vec::new();
    for dir in ["scenes", "scenes/lessons", "scenes/hard"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "json") {
                scenes.push(path);
            }
        }
    }
    scenes.sort();
    assert!(scenes.len() >= 25, "{scenes:?}");
    scenes
}

/// The SPD scenes small enough to render many times here.
fn small_nff_scenes() -> Vec<PathBuf> {
    ["balls1", "balls2", "balls3", "tetra", "teapot"]
        .iter()
        .map(|name| root().join(format!("scenes/spd/{name}.nff")))
        .collect()
}

fn whitted(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "whitted {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The 8-bit pixel the PNG stores for a colour (the render's own quantiser).
fn stored(color: Color) -> Vec<u8> {
    let one = Image {
        width: 1,
        height: 1,
        pixels: vec![color],
    };
    whitted::output::png::to_rgb8(&one, false)
}

#[test]
fn the_traced_colour_is_the_rendered_pixel_for_every_scene_and_sampling() {
    let dir = std::env::temp_dir().join(format!("whitted-consistency-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("r.png");
    let json = dir.join("t.json");
    let modes: [&[&str]; 3] = [&[], &["--samples", "3"], &["--aa", "adaptive"]];
    let mut compared = 0;
    for path in shipped_scenes().into_iter().chain(small_nff_scenes()) {
        let loaded = scene::load(&path).unwrap();
        // Small enough to render every scene three times; the size goes through the
        // command line like any other option.
        let (w0, h0) = (loaded.camera.width, loaded.camera.height);
        let largest = if path.extension().is_some_and(|e| e == "nff") {
            16
        } else {
            40
        };
        let width = w0.min(largest);
        let height = (h0 * width / w0).max(1);
        let size = [width.to_string(), height.to_string()];
        let scene = path.to_str().unwrap();
        for mode in modes {
            let mut args = vec![
                "render",
                "-q",
                scene,
                "-o",
                png.to_str().unwrap(),
                "--width",
                &size[0],
                "--height",
                &size[1],
            ];
            args.extend(mode);
            whitted(&args);
            let picture = image::open(&png).unwrap().to_rgb8();
            assert_eq!((picture.width(), picture.height()), (width, height));
            for (x, y) in [(0, 0), (width / 2, height / 2), (width - 1, 2 * height / 3)] {
                let pixel = format!("{x},{y}");
                let mut args = vec![
                    "trace",
                    "-q",
                    scene,
                    "--pixel",
                    &pixel,
                    "--json",
                    json.to_str().unwrap(),
                    "--width",
                    &size[0],
                    "--height",
                    &size[1],
                ];
                args.extend(mode);
                whitted(&args);
                let tree: serde_json::Value =
                    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
                let c: Vec<f64> = tree["color"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
                    .collect();
                let traced = stored(Color::new(c[0], c[1], c[2]));
                let rendered = picture.get_pixel(x, y).0.to_vec();
                assert_eq!(
                    traced,
                    rendered,
                    "{} {mode:?} pixel {x},{y}: traced {c:?}",
                    path.display()
                );
                compared += 1;
            }
        }
    }
    assert!(compared >= 200, "{compared} pixels compared");
    std::fs::remove_dir_all(dir).unwrap();
}

fn render_on(scene: &whitted::Scene, threads: usize) -> (Vec<Color>, Stats) {
    let (image, stats) = render::<Stats>(
        &Tracer::new(scene),
        RenderOptions {
            threads: Some(threads),
            progress: false,
        },
    )
    .unwrap();
    (image.pixels, stats)
}

#[test]
fn a_full_size_render_is_the_same_on_1_2_and_7_threads() {
    for path in shipped_scenes() {
        let scene = scene::load(&path).unwrap();
        let (one, stats) = render_on(&scene, 1);
        for threads in [2, 7] {
            let (other, other_stats) = render_on(&scene, threads);
            assert!(
                one == other,
                "{}: the image differs between 1 and {threads} threads",
                path.display()
            );
            assert_eq!(stats, other_stats, "{}", path.display());
        }
    }
    // The SPD scenes at 64 × 64 (of their 512 × 512).
    for path in small_nff_scenes() {
        let scene = scene::load(&path).unwrap().with_size(64, 64);
        let (one, stats) = render_on(&scene, 1);
        for threads in [2, 7] {
            let (other, other_stats) = render_on(&scene, threads);
            assert!(one == other, "{}: 1 vs {threads} threads", path.display());
            assert_eq!(stats, other_stats, "{}", path.display());
        }
    }
}
