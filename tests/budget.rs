//! The ray budget: a mirror cavity around a glass ball at `max_depth` 64 and `min_weight`
//! 0 (both legal) would need ~10¹⁹ rays per pixel. The budget (`max_rays_per_pixel`,
//! `--max-rays-per-pixel`) ends each pixel after a bounded number of rays, the render says
//! so before and after, and `trace` refuses a tree too large to write instead of writing
//! gigabytes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use whitted::record::recorder::Outcome;
use whitted::record::stats::Stats;
use whitted::stages::sampling::Sampling;
use whitted::tracer::budget::{self, worst_case_per_pixel};
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Tracer};

const CAVITY: &str = "tests/limit-scenes/mirror-cavity.json";

fn whitted(args: &[&str]) -> (Output, Duration) {
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    (out, start.elapsed())
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whitted-budget-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn an_exploding_pixel_ends_within_its_budget_and_the_render_says_so() {
    let dir = scratch("render");
    let png = dir.join("c.png");
    let stats = dir.join("stats.json");
    let (out, took) = whitted(&[
        "render",
        CAVITY,
        "--width",
        "1",
        "--height",
        "1",
        "-o",
        png.to_str().unwrap(),
        "--stats-json",
        stats.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(took < Duration::from_secs(60), "took {took:?}");
    // Up front: the worst case the settings allow, and what to change.
    assert!(
        stderr.contains("max_depth 64 and min_weight 0 allow up to")
            && stderr.contains("more than max_rays_per_pixel = 1000000")
            && stderr.contains("--max-rays-per-pixel"),
        "{stderr}"
    );
    // Afterwards: how many pixels hit it.
    assert!(
        stderr.contains("1 of 1 pixels used up their budget of 1000000 rays"),
        "{stderr}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    let rays: u64 = ["viewing", "shadow", "reflection", "refraction"]
        .iter()
        .map(|k| json["rays"][k].as_u64().unwrap())
        .sum();
    // The budget counts every ray, and no secondary ray starts once it is spent.
    assert_eq!(rays, 1_000_000);
    assert!(json["terminated"]["budget"].as_u64().unwrap() > 0);
    assert_eq!(json["pixels_over_budget"], 1);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_budget_is_a_scene_field_and_a_flag() {
    let dir = scratch("field");
    let source = std::fs::read_to_string(root().join(CAVITY)).unwrap();
    let with = |value: &str| {
        let path = dir.join(format!("cavity-{value}.json"));
        let text = source.replace(
            "\"min_weight\": 0,",
            &format!("\"min_weight\": 0, \"max_rays_per_pixel\": {value},"),
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let small = with("500");
    let scene = scene::load(&small).unwrap();
    assert_eq!(scene.max_rays, 500);
    let mut stats = Stats::default();
    Tracer::new(&scene).trace_pixel(32, 24, &mut stats);
    // Exactly the budget: no secondary ray starts once it is spent.
    assert_eq!(stats.rays.total(), 500, "{stats:?}");
    assert_eq!(stats.pixels_over_budget, 1);

    // The flag overrides the field.
    let png = dir.join("c.png");
    let (out, _) = whitted(&[
        "render",
        small.to_str().unwrap(),
        "--width",
        "2",
        "--height",
        "2",
        "--max-rays-per-pixel",
        "50",
        "--stats",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("4 of 4 pixels used up their budget of 50 rays"),
        "{}",
        text(&out.stderr)
    );
    assert!(
        text(&out.stdout).contains("over the ray budget (4 pixels)"),
        "{}",
        text(&out.stdout)
    );

    // 0 is refused where it stands; so is a negative budget.
    for bad in ["0", "-1"] {
        let (out, _) = whitted(&["render", with(bad).to_str().unwrap(), "-o", "x.png"]);
        assert_eq!(out.status.code(), Some(1));
        let stderr = text(&out.stderr);
        assert!(stderr.contains(":6:42: max_rays_per_pixel"), "{stderr}");
    }
    let (out, _) = whitted(&["render", CAVITY, "--max-rays-per-pixel", "0"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn trace_refuses_a_tree_over_its_size_limit_before_building_it() {
    let dir = scratch("trace");
    let json = dir.join("t.json");
    let svg = dir.join("t.svg");
    let (out, took) = whitted(&[
        "trace",
        CAVITY,
        "--pixel",
        "32,24",
        "--json",
        json.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(took < Duration::from_secs(60), "took {took:?}");
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("the ray tree of pixel 32,24 has")
            && stderr.contains("more than the limit of 20000")
            && stderr.contains("--max-tree-nodes"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty(), "no text tree either");
    assert!(!json.exists() && !svg.exists());

    // Within a smaller budget and a raised limit, the tree is written, its cut branches
    // marked `budget` (40 levels deep, so that serde_json's nesting limit reads it back).
    let (out, _) = whitted(&[
        "trace",
        CAVITY,
        "--pixel",
        "32,24",
        "--max-rays-per-pixel",
        "3000",
        "--max-depth",
        "40",
        "--max-tree-nodes",
        "30000",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let tree: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let mut budget = 0;
    let mut stack = vec![&tree["samples"][0]];
    while let Some(node) = stack.pop() {
        budget += usize::from(node["outcome"] == "budget");
        stack.extend(node["children"].as_array().unwrap());
    }
    assert!(budget > 0, "no branch is marked budget");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn explain_says_why_a_branch_was_cut_by_the_budget() {
    let (out, _) = whitted(&[
        "explain",
        CAVITY,
        "--pixel",
        "32,24",
        "--max-rays-per-pixel",
        "12",
        "--stage",
        "reflection",
        "--stage",
        "refraction",
        "--stage",
        "shadow",
    ]);
    let stdout = text(&out.stdout);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        stdout.contains("not traced: the pixel has traced its budget of max_rays_per_pixel = 12 rays (raise it with --max-rays-per-pixel)"),
        "{stdout}"
    );
}

/// Every shipped and hard scene: the worst case is an upper bound of what pixels really
/// trace, and counting a tree without recording it gives the recorded tree's size.
#[test]
fn the_worst_case_bounds_every_pixel_and_the_count_is_the_trees_size() {
    let mut scenes: Vec<PathBuf> = Vec::new();
    for folder in [
        "scenes",
        "scenes/hard",
        "scenes/lessons",
        "tests/limit-scenes",
    ] {
        for entry in std::fs::read_dir(root().join(folder)).unwrap().flatten() {
            if entry.path().extension().is_some_and(|e| e == "json") {
                scenes.push(entry.path());
            }
        }
    }
    scenes.sort();
    assert!(scenes.len() >= 20);
    for path in &scenes {
        let mut scene = scene::load(path).unwrap();
        // Small enough to trace every scene's pixels quickly, and to reach the cavity's
        // budget.
        scene.max_rays = 5_000;
        let sampling = Sampling::Grid(2);
        let tracer = Tracer::new(&scene).with_sampling(sampling);
        let bound = worst_case_per_pixel(&scene, sampling);
        let (w, h) = (scene.camera.width, scene.camera.height);
        let pixels: Vec<(u32, u32)> = (0..5)
            .flat_map(|i| (0..5).map(move |j| (i * (w - 1) / 4, j * (h - 1) / 4)))
            .collect();
        for (tree, &(x, y)) in trace_pixels(&tracer, &pixels).iter().zip(&pixels) {
            let nodes = tree.nodes().count() as u64;
            assert_eq!(budget::tree_nodes(&tracer, x, y), nodes, "{path:?} {x},{y}");
            let rays = tree.nodes().filter(|n| !n.outcome.is_not_traced()).count() as f64;
            assert!(
                rays <= bound.rays && nodes as f64 <= bound.nodes,
                "{path:?} pixel {x},{y}: {rays} rays, {nodes} nodes, worst case {bound:?}"
            );
            if tree.nodes().any(|n| n.outcome == Outcome::Budget) {
                assert!(rays >= 5_000.0, "{path:?}: cut before the budget");
            }
        }
    }
}
