//! The ray trees the command line writes: `whitted trace --json/--svg` and `render --trace`
//! with its per-pixel SVGs and marked copy, and tree outputs refused before any work.

mod support;

use support::{scratch, whitted};

#[test]
fn trace_writes_json_and_svg_showing_total_internal_reflection() {
    let dir = scratch("trace");
    let (svg_path, json_path) = (dir.join("t.svg"), dir.join("t.json"));
    let out = whitted(&[
        "trace",
        "scenes/glass-cube.json",
        "--pixel",
        "160,60",
        "--svg",
        svg_path.to_str().unwrap(),
        "--json",
        json_path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout
            .contains("not traced (total_internal_reflection: 1 − ηr²(1 − cos²θi) = -0.9098 < 0)"),
        "{stdout}"
    );
    let svg_text = std::fs::read_to_string(&svg_path).unwrap();
    roxmltree::Document::parse(&svg_text).unwrap();
    assert!(svg_text.contains("total internal reflection"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    assert!(json.to_string().contains("\"total_internal_reflection\""));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn render_writes_one_svg_per_traced_pixel_and_a_marked_copy() {
    let dir = scratch("render");
    let png = dir.join("r.png");
    let marked = dir.join("marked.png");
    let svgs = dir.join("trees.svg");
    let out = whitted(&[
        "render",
        "scenes/lessons/05-shadows.json",
        "-o",
        png.to_str().unwrap(),
        "--trace",
        "10,20",
        "--trace",
        "100,60",
        "--tree-svg",
        svgs.to_str().unwrap(),
        "--mark",
        marked.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["trees-10-20.svg", "trees-100-60.svg"] {
        let text = std::fs::read_to_string(dir.join(name)).unwrap();
        roxmltree::Document::parse(&text).unwrap();
    }
    assert!(
        !svgs.exists(),
        "several pixels: one file per pixel, none under the bare name"
    );
    let plain = image::open(&png).unwrap().to_rgb8();
    let mark = image::open(&marked).unwrap().to_rgb8();
    assert_eq!(plain.dimensions(), mark.dimensions());
    // The traced pixel is untouched, its frame is white inside black.
    assert_eq!(plain.get_pixel(100, 60), mark.get_pixel(100, 60));
    assert_eq!(mark.get_pixel(102, 60).0, [255, 255, 255]);
    assert_eq!(mark.get_pixel(103, 63).0, [0, 0, 0]);
    // Far from the marks, the copy is the render.
    assert_eq!(plain.get_pixel(60, 100), mark.get_pixel(60, 100));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_tree_outputs_fail_before_rendering_and_write_nothing() {
    let dir = scratch("bad");
    let png = dir.join("r.png");
    let png_s = png.to_str().unwrap();
    let missing = dir.join("no-such-folder/t.svg");
    let cases: [(Vec<&str>, i32); 4] = [
        // --mark and --tree-svg need a --trace pixel.
        (vec!["--mark", "m.png"], 2),
        (vec!["--tree-svg", "t.svg"], 2),
        // The same file for two outputs.
        (vec!["--trace", "1,1", "--mark", png_s], 2),
        // A folder that does not exist.
        (
            vec!["--trace", "1,1", "--tree-svg", missing.to_str().unwrap()],
            1,
        ),
    ];
    for (extra, code) in cases {
        let mut args = vec!["render", "scenes/lessons/02-sphere.json", "-o", png_s];
        args.extend(&extra);
        let out = whitted(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{extra:?}: {stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(!png.exists(), "{extra:?}: a PNG was written");
    }
    let out = whitted(&[
        "trace",
        "scenes/lessons/02-sphere.json",
        "--pixel",
        "1,1",
        "--svg",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty(), "nothing printed before the error");
    std::fs::remove_dir_all(dir).unwrap();
}

/// The bytes per node of the JSON tree `trace --json` writes for `scene` at `max_depth`.
fn json_bytes_per_node(dir: &std::path::Path, scene: &std::path::Path, max_depth: u32) -> f64 {
    let json = dir.join(format!("tree-{max_depth}.json"));
    let out = whitted(&[
        "trace",
        scene.to_str().unwrap(),
        "--pixel",
        "0,0",
        "--max-depth",
        &max_depth.to_string(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&json).unwrap();
    // Every node has one outcome (the JSON nests deeper than serde_json parses by default).
    let nodes = text.matches("\"outcome\": ").count();
    // One reflection and one shadow ray per level, and the last reflection cut.
    assert_eq!(nodes, 2 * max_depth as usize + 1, "{max_depth}");
    text.len() as f64 / nodes as f64
}

#[test]
fn a_deep_trees_json_grows_with_its_nodes_not_with_depth_times_nodes() {
    let dir = scratch("deep-json");
    // The eye inside a mirror sphere: the viewing ray reflects down every level.
    let scene = dir.join("chain.json");
    std::fs::write(
        &scene,
        r#"{"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_deg": 40, "width": 1, "height": 1},
            "min_weight": 0, "lights": [{"position": [0, 0.5, 0]}],
            "materials": {"mirror": {"kd": 0.1, "ks": 0.9}},
            "objects": [{"sphere": {"center": [0.1, 0.2, 0.3], "radius": 5}, "material": "mirror"}]}"#,
    )
    .unwrap();
    let shallow = json_bytes_per_node(&dir, &scene, 4);
    let deep = json_bytes_per_node(&dir, &scene, 64);
    // Fully indented, a node at depth 64 cost 5.4 times one at depth 4 (6741 bytes against
    // 1243); indented at most 16 levels, about 1.6 times, whatever the depth.
    let bound = whitted::tracer::budget::TREE_JSON_BYTES_PER_NODE as f64;
    assert!(
        deep < 2.0 * shallow && deep < bound && shallow < bound,
        "{deep:.0} bytes per node at depth 64, {shallow:.0} at depth 4"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_tree_limit_the_error_suggests_is_one_that_works_and_says_what_it_costs() {
    let dir = scratch("suggested-limit");
    // The eye inside a glass ball inside a mirror room: every hit on the ball splits.
    let scene = dir.join("bush.json");
    std::fs::write(
        &scene,
        r#"{"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_deg": 40, "width": 1, "height": 1},
            "min_weight": 0, "max_depth": 64, "max_rays_per_pixel": 3000,
            "lights": [{"position": [0, 2.5, 0]}],
            "materials": {"mirror": {"kd": 0.1, "ks": 0.9}, "glass": {"ks": 0.5, "kt": 0.5, "ior": 1.2}},
            "objects": [{"sphere": {"center": [0.1, 0.2, 0.3], "radius": 5}, "material": "mirror"},
                        {"sphere": {"center": [0, 0, 0], "radius": 1}, "material": "glass"}]}"#,
    )
    .unwrap();
    let json = dir.join("t.json");
    let trace = |limit: &str| {
        whitted(&[
            "trace",
            scene.to_str().unwrap(),
            "--pixel",
            "0,0",
            "--max-tree-nodes",
            limit,
            "--json",
            json.to_str().unwrap(),
        ])
    };
    let refused = trace("1000");
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr).to_string();
    let suggested = message
        .split("--max-tree-nodes ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .unwrap_or_else(|| panic!("{message}"));
    let megabytes: u64 = message
        .split("its JSON is at most ")
        .nth(1)
        .and_then(|rest| rest.split(" MB").next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{message}"));
    assert!(!json.exists());
    let out = trace(suggested);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&json).unwrap();
    assert_eq!(
        text.matches("\"outcome\": ").count().to_string(),
        suggested,
        "the suggestion is the tree's size"
    );
    assert!(
        text.len() as u64 <= megabytes * 1_000_000,
        "{} bytes, said at most {megabytes} MB",
        text.len()
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn diff_reads_a_tree_of_the_deepest_max_depth_and_locates_deeper_nesting() {
    let dir = scratch("deep-diff");
    let scene = dir.join("chain.json");
    std::fs::write(
        &scene,
        r#"{"camera": {"eye": [0, 0, 0], "look_at": [0, 0, 1], "fov_deg": 40, "width": 1, "height": 1},
            "min_weight": 0, "max_depth": 64, "lights": [{"position": [0, 0.5, 0]}],
            "materials": {"mirror": {"kd": 0.1, "ks": 0.9}},
            "objects": [{"sphere": {"center": [0.1, 0.2, 0.3], "radius": 5}, "material": "mirror"}]}"#,
    )
    .unwrap();
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    for (path, depth) in [(&a, "64"), (&b, "63")] {
        let out = whitted(&[
            "trace",
            scene.to_str().unwrap(),
            "--pixel",
            "0,0",
            "--max-depth",
            depth,
            "--json",
            path.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let same = whitted(&["diff", a.to_str().unwrap(), a.to_str().unwrap()]);
    assert!(
        same.status.success(),
        "{}",
        String::from_utf8_lossy(&same.stderr)
    );
    let differ = whitted(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(
        differ.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&differ.stderr)
    );
    // Deeper than any tree: refused where it gets too deep, before it is parsed.
    let nested = dir.join("nested.json");
    std::fs::write(&nested, format!("\n{}", "[".repeat(200))).unwrap();
    let out = whitted(&["diff", nested.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("nested.json:2:137: nested more than 136 levels deep"),
        "{stderr}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
