//! The ray tree as SVG: one snapshot, XML escaping, the deepest tree of every shipped scene
//! drawn whole, the rays numbered as in the tree with their contributions, labels that never
//! cover one another (in the lessons' figures and in deep trees), and a close-up of the rays
//! inside the glass even when one of them goes far.
//!
//! Numbers checked by hand in the snapshot of `cornell.json` 60,200: the pixel's swatch is
//! `rgb(40,40,37)`, that is `round(255·0.156) = 40` and `round(255·0.1468) = 37`. The slice
//! plane (through the eye, spanned by `d` and the camera's up) passes 0.37151 from the
//! mirror ball's centre, so its circle has radius `√(0.65² − 0.37151²) = 0.53337`; the
//! glass ball is 1.4189 off the plane (more than its radius 0.55), so it is drawn as a
//! dashed outline of radius 0.55. The two radii in the file, 46.94 and 48.40 pixels, are in
//! the ratio `0.9698 = 0.53337 / 0.55`.

use std::path::Path;

use whitted::output::svg;
use whitted::tracer::render::trace_pixels;
use whitted::{scene, PixelTree, Scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(path: &str) -> Scene {
    let mut scene = scene::load(&root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"));
    scene.path = Some(Path::new(path).to_path_buf());
    scene
}

fn tree_of(scene: &Scene, pixel: (u32, u32)) -> PixelTree {
    trace_pixels(&Tracer::new(scene), &[pixel]).remove(0)
}

#[test]
fn the_svg_matches_its_snapshot() {
    let scene = load("scenes/cornell.json");
    let tree = tree_of(&scene, (60, 200));
    insta::assert_snapshot!("svg_cornell_60_200", svg::tree_svg(&tree, &scene));
}

#[test]
fn names_with_xml_specials_are_escaped() {
    let json = r#"{
      "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 8, "height": 6},
      "lights": [{"position": [0, 5, -5]}],
      "materials": {"m": {"kd": 1}},
      "objects": [{"name": "<ball & \"friends\">", "sphere": {"center": [0, 0, 0], "radius": 1}, "material": "m"}]
    }"#;
    let scene = scene::parse(json, Path::new("x.json")).unwrap();
    let tree = tree_of(&scene, (4, 3));
    assert!(tree.samples[0].hit.is_some());
    let text = svg::tree_svg(&tree, &scene);
    roxmltree::Document::parse(&text).unwrap();
    assert!(text.contains("&lt;ball &amp; &quot;friends&quot;&gt;"));
}

/// A drawn text: what it says and its box `(left, top, right, bottom)` in pixels.
#[derive(Debug)]
struct TextBox {
    text: String,
    rect: (f64, f64, f64, f64),
}

/// An attribute of `node` or of the nearest ancestor that has it.
fn inherited<'a>(node: roxmltree::Node<'a, '_>, name: &str) -> Option<&'a str> {
    node.ancestors().find_map(|n| n.attribute(name))
}

/// Width of one character in em, never less than DejaVu Sans draws it (its advance widths:
/// digits 0.636, lower case up to 0.64 but `m` 0.97 and `w` 0.82, capitals up to 0.79,
/// `#`, `→` and the operators 0.84, the narrow letters and punctuation less).
fn em(c: char) -> f64 {
    match c {
        'i' | 'l' | 'j' | '|' | '\'' | '!' => 0.3,
        ' ' | '.' | ',' | ':' | ';' | '·' => 0.32,
        't' | 'f' | 'r' | '(' | ')' | '[' | ']' | '-' => 0.42,
        'm' | 'w' | 'M' | 'W' | '%' | '…' | '✕' => 0.98,
        '#' | '→' | '×' | '≥' | '≤' | '−' | '+' | '=' | '<' | '>' => 0.84,
        c if c.is_ascii_uppercase() => 0.79,
        _ => 0.636,
    }
}

/// Every `<text>` of an SVG with the box it is drawn in, estimated from its position, font
/// size, weight, anchor and characters.
fn text_boxes(svg: &str) -> Vec<TextBox> {
    let document = roxmltree::Document::parse(svg).unwrap();
    document
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            let number = |name: &str| -> f64 { n.attribute(name).unwrap().parse().unwrap() };
            let (x, y) = (number("x"), number("y"));
            let size: f64 = inherited(n, "font-size").unwrap_or("16").parse().unwrap();
            let bold = inherited(n, "font-weight") == Some("bold");
            let text: String = n
                .descendants()
                .filter(|d| d.is_text())
                .filter_map(|d| d.text())
                .collect();
            let width = text.chars().map(em).sum::<f64>() * size * if bold { 1.08 } else { 1.0 };
            let left = match inherited(n, "text-anchor") {
                Some("middle") => x - width / 2.0,
                Some("end") => x - width,
                _ => x,
            };
            TextBox {
                text,
                rect: (left, y - 0.76 * size, left + width, y + 0.24 * size),
            }
        })
        .collect()
}

/// The pairs of texts whose boxes overlap.
fn overlaps(svg: &str) -> Vec<String> {
    let boxes = text_boxes(svg);
    let mut found = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let (ra, rb) = (a.rect, b.rect);
            let apart = ra.2 <= rb.0 || rb.2 <= ra.0 || ra.3 <= rb.1 || rb.3 <= ra.1;
            if !apart {
                found.push(format!(
                    "{:?} at {:?} and {:?} at {:?}",
                    a.text, ra, b.text, rb
                ));
            }
        }
    }
    found
}

#[test]
fn the_overlap_check_can_fail() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" font-size="11"><text x="10" y="20">#12 reflection</text><g font-size="10"><text x="40" y="24" font-weight="bold">#3</text></g><text x="10" y="40">apart</text><text x="45" y="40" text-anchor="end">#4</text></svg>"#;
    let found = overlaps(svg);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].contains("#12 reflection") && found[0].contains("\"#3\""));
    assert!(
        found[1].contains("apart") && found[1].contains("#4"),
        "an end anchor reaches left"
    );
}

/// No two labels cover each other in any figure of the lessons, nor in deep trees of the
/// shipped scenes (the glass cube's 22 rays, Whitted's glass ball, the Cornell box).
#[test]
fn no_two_labels_overlap() {
    let mut checked = 0;
    for entry in std::fs::read_dir(root().join("lessons/images")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "svg") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.contains("<title>Ray tree of pixel") {
            continue;
        }
        let found = overlaps(&text);
        assert!(
            found.is_empty(),
            "{}:\n{}",
            path.display(),
            found.join("\n")
        );
        checked += 1;
    }
    assert!(checked >= 9, "{checked} lesson figures");
    let deep = [
        ("scenes/glass-cube.json", (160, 60)),
        ("scenes/glass-cube.json", (160, 120)),
        ("scenes/whitted-1980.json", (110, 60)),
        ("scenes/whitted-1980.json", (150, 90)),
        ("scenes/whitted-1980.json", (100, 100)),
        ("scenes/whitted-1980.json", (70, 90)),
        ("scenes/cornell.json", (60, 200)),
        ("scenes/cornell.json", (120, 150)),
        ("scenes/lessons/07-glass-cube.json", (40, 10)),
        ("scenes/lessons/08-recursion.json", (65, 61)),
    ];
    for (name, pixel) in deep {
        let scene = load(name);
        let tree = tree_of(&scene, pixel);
        let found = overlaps(&svg::tree_svg(&tree, &scene));
        assert!(found.is_empty(), "{name} {pixel:?}:\n{}", found.join("\n"));
    }
}

/// The scene files shipped: `scenes/*.json` and `scenes/lessons/*.json`.
fn shipped_scenes() -> Vec<String> {
    let mut names = Vec::new();
    for dir in ["scenes", "scenes/lessons"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            if name.ends_with(".json") {
                names.push(format!("{dir}/{name}"));
            }
        }
    }
    names.sort();
    names
}

/// The pixel with the largest tree among every 8th pixel of every 8th row.
fn deepest_pixel(scene: &Scene) -> (u32, u32) {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels: Vec<(u32, u32)> = (0..h)
        .step_by(8)
        .flat_map(|y| (0..w).step_by(8).map(move |x| (x, y)))
        .collect();
    let trees = trace_pixels(&Tracer::new(scene), &pixels);
    let best = (0..pixels.len())
        .max_by_key(|&i| (trees[i].nodes().count(), std::cmp::Reverse(i)))
        .unwrap();
    pixels[best]
}

/// The deepest tree of every shipped scene draws as well-formed SVG without NaN, with one
/// box per ray, every branch not traced saying why, and no two labels overlapping.
#[test]
fn every_scene_draws_its_deepest_tree_whole() {
    for name in shipped_scenes() {
        let scene = load(&name);
        let pixel = deepest_pixel(&scene);
        let tree = tree_of(&scene, pixel);
        let text = svg::tree_svg(&tree, &scene);
        let document =
            roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name} {pixel:?}: {e}"));
        assert_eq!(document.root_element().tag_name().name(), "svg");
        for word in ["NaN", "inf"] {
            assert!(!text.contains(word), "{name}: {word} in the SVG");
        }
        let boxes = document
            .descendants()
            .filter(|n| n.attribute("class").is_some_and(|c| c.starts_with("node ")))
            .count();
        assert_eq!(boxes, tree.nodes().count(), "{name} {pixel:?}");
        let cut = tree.nodes().filter(|n| n.outcome.is_not_traced()).count();
        assert_eq!(
            text.matches("not traced: ").count(),
            cut,
            "{name} {pixel:?}"
        );
        let found = overlaps(&text);
        assert!(found.is_empty(), "{name} {pixel:?}:\n{}", found.join("\n"));
    }
}

/// Each box is numbered with its ray's number in the tree and shows its contribution.
#[test]
fn boxes_carry_the_trees_numbers_and_contributions() {
    let scene = load("scenes/glass-cube.json");
    let tree = tree_of(&scene, (160, 60));
    let text = svg::tree_svg(&tree, &scene);
    let document = roxmltree::Document::parse(&text).unwrap();
    let boxes: Vec<_> = document
        .descendants()
        .filter(|n| n.attribute("class").is_some_and(|c| c.starts_with("node ")))
        .collect();
    assert_eq!(boxes.len(), tree.nodes().count());
    for (node, g) in tree.nodes().zip(&boxes) {
        let lines: Vec<String> = g
            .children()
            .filter(|n| n.has_tag_name("text"))
            .map(|n| n.text().unwrap_or("").to_string())
            .collect();
        let title = lines.iter().find(|l| l.starts_with('#')).unwrap();
        assert!(
            title.starts_with(&format!("#{} {}", node.id, node.kind.name())),
            "{title} for #{}",
            node.id
        );
        let c = node.contribution;
        let shown = lines
            .iter()
            .find(|l| l.starts_with("contribution "))
            .unwrap();
        // A grey is one number; the reds are within the four digits shown.
        let first: f64 = shown["contribution ".len()..]
            .trim_start_matches('(')
            .split([',', ')'])
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (first - c.x).abs() <= 5e-4 * c.x.abs().max(1e-3),
            "#{}: {shown} for {c:?}",
            node.id
        );
    }
}

/// How much the close-up of `svg` magnifies the whole view, if it has one.
fn close_up_zoom(svg: &str) -> Option<f64> {
    svg.split("Close-up of the hits (×")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .map(|zoom| zoom.parse().unwrap())
}

/// The close-up of a pixel whose ray goes through a glass ball to a wall 60 units away
/// still frames the ball (1 unit across): it magnifies the whole view about ten times
/// instead of stretching to the wall, where it would magnify nothing.
#[test]
fn a_far_hit_still_gets_a_close_up_of_the_glass() {
    let json = r#"{
      "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0], "fov_deg": 30, "width": 40, "height": 30},
      "lights": [{"position": [0, 5, -5]}],
      "materials": {"glass": {"kd": 0.1, "ks": 0.1, "kt": 0.9, "ior": 1.5}, "wall": {"kd": 0.8}},
      "objects": [
        {"name": "ball", "sphere": {"center": [0, 0, 0], "radius": 0.5}, "material": "glass"},
        {"name": "far wall", "polygon": {"vertices": [[-200, -200, 60], [200, -200, 60], [200, 200, 60], [-200, 200, 60]]}, "material": "wall"}
      ]
    }"#;
    let scene = scene::parse(json, Path::new("far.json")).unwrap();
    let tree = tree_of(&scene, (20, 15));
    assert!(tree
        .nodes()
        .any(|n| n.hit.as_ref().is_some_and(|h| h.object == "far wall")));
    let zoom = close_up_zoom(&svg::tree_svg(&tree, &scene)).expect("a close-up");
    assert!(zoom >= 8.0, "×{zoom}");
    // Whitted's glass ball, whose rays go to the floor and off to the sky.
    let scene = load("scenes/whitted-1980.json");
    let tree = tree_of(&scene, (110, 60));
    assert!(close_up_zoom(&svg::tree_svg(&tree, &scene)).is_some_and(|z| z >= 3.0));
}
