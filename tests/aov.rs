//! `whitted render --aov KIND`: the whole-image views, checked pixel by pixel against the
//! ray trees that `--trace-region` writes for the same pixels.

mod support;

use support::{scratch, whitted};
use whitted::teach::aov::{category_color, CUT_COLORS};

fn rgb(c: [f64; 3]) -> [u8; 3] {
    c.map(|v| (255.0 * v.clamp(0.0, 1.0)).round() as u8)
}

/// The trees of the pixels 150..=169 × 50..=69 of the glass cube, as JSON.
fn region_trees(dir: &std::path::Path) -> Vec<serde_json::Value> {
    let jsonl = dir.join("trees.jsonl");
    let out = whitted(&[
        "render",
        "scenes/glass-cube.json",
        "-o",
        dir.join("picture.png").to_str().unwrap(),
        "--trace-region",
        "150,50,169,69",
        "--tree-jsonl",
        jsonl.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    std::fs::read_to_string(jsonl)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

fn outcomes(node: &serde_json::Value, out: &mut Vec<String>) {
    out.push(node["outcome"].as_str().unwrap().to_string());
    for child in node["children"].as_array().unwrap() {
        outcomes(child, out);
    }
}

fn view(dir: &std::path::Path, kind: &str) -> image::RgbImage {
    let png = dir.join(format!("{kind}.png"));
    let out = whitted(&[
        "render",
        "scenes/glass-cube.json",
        "--aov",
        kind,
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    image::open(png).unwrap().to_rgb8()
}

#[test]
fn every_view_is_the_image_with_its_legend_below() {
    let dir = scratch("aov-views");
    for kind in ["depth", "rays", "tests", "object", "cuts"] {
        let image = view(&dir, kind);
        assert_eq!(image.width(), 320, "{kind}");
        assert!(
            image.height() > 240 + 20,
            "{kind}: a legend strip below the 240 rows"
        );
        // The strip has white text in it.
        let strip_has_text = (240..image.height())
            .any(|y| (0..image.width()).any(|x| image.get_pixel(x, y).0 == [255, 255, 255]));
        assert!(strip_has_text, "{kind}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_cuts_and_object_views_agree_with_the_trees() {
    let dir = scratch("aov-check");
    let trees = region_trees(&dir);
    assert_eq!(trees.len(), 400);
    let (cuts, objects) = (view(&dir, "cuts"), view(&dir, "object"));
    let mut seen_tir = 0;
    for tree in &trees {
        let (x, y) = (
            tree["pixel"][0].as_u64().unwrap() as u32,
            tree["pixel"][1].as_u64().unwrap() as u32,
        );
        let mut all = Vec::new();
        for sample in tree["samples"].as_array().unwrap() {
            outcomes(sample, &mut all);
        }
        // The first of budget, max_depth, total internal reflection, min_weight it has.
        let order = [
            "budget",
            "max_depth",
            "total_internal_reflection",
            "below_min_weight",
        ];
        let expected = order
            .iter()
            .position(|o| all.iter().any(|a| a == o))
            .map_or([31, 31, 31], |i| rgb(CUT_COLORS[i]));
        assert_eq!(cuts.get_pixel(x, y).0, expected, "cuts at {x},{y}");
        seen_tir += usize::from(all.iter().any(|a| a == "total_internal_reflection"));
        let hit = &tree["samples"][0]["hit"];
        let expected = if hit.is_null() {
            [31, 31, 31]
        } else {
            rgb(category_color(
                hit["object_index"].as_u64().unwrap() as usize
            ))
        };
        assert_eq!(objects.get_pixel(x, y).0, expected, "object at {x},{y}");
    }
    assert!(seen_tir > 0, "the region has total internal reflection");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_view_is_not_mixed_with_statistics() {
    let out = whitted(&[
        "render",
        "scenes/glass-cube.json",
        "--aov",
        "cuts",
        "--stats",
        "-o",
        "x.png",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = whitted(&[
        "render",
        "scenes/glass-cube.json",
        "--aov",
        "colour",
        "-o",
        "x.png",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
