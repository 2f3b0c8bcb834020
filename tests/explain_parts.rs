//! `whitted explain` in parts: every formula it prints names where it comes from, every ray
//! is headed by its number in the tree, and `--ray N` / `--depth D` explain one ray or the
//! rays down to a depth of a tree too deep to read whole (glass-cube pixel 160,60).

use std::path::Path;

use whitted::record::raytree::{PixelTree, RayNode};
use whitted::teach::explain::formulas::{formula, Source};
use whitted::teach::explain::slides::slide;
use whitted::teach::explain::{explain, to_markdown, to_text, Explanation};
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> whitted::Scene {
    let mut scene = scene::load(&root().join("scenes").join(name)).unwrap();
    scene.path = Some(Path::new("scenes").join(name));
    scene
}

fn tree_and_explanation(scene: &whitted::Scene, x: u32, y: u32) -> (PixelTree, Explanation) {
    let tracer = Tracer::new(scene);
    let tree = trace_pixels(&tracer, &[(x, y)]).remove(0);
    let e = explain(&tracer, &tree);
    (tree, e)
}

/// Deep and varied pixels: glass, mirrors, textures, polygons, several samples.
const PIXELS: &[(&str, u32, u32)] = &[
    ("glass-cube.json", 160, 60),
    ("whitted-1980.json", 110, 60),
    ("cornell.json", 120, 150),
    ("textures.json", 70, 40),
    ("lessons/07-glass-cube.json", 40, 10),
    ("lessons/09-textures.json", 80, 40),
    ("lessons/03-polygon.json", 103, 67),
    ("lessons/02-sphere.json", 5, 5),
];

/// Every formula printed is a line of its catalogue entry, carries that line's source, and
/// the text and markdown print the source beside it; every slide cited exists.
#[test]
fn every_printed_formula_says_where_it_comes_from() {
    let mut printed = 0;
    let mut ids = std::collections::BTreeSet::new();
    for &(name, x, y) in PIXELS {
        let scene = load(name);
        let (_, e) = tree_and_explanation(&scene, x, y);
        let text = to_text(&e);
        let markdown = to_markdown(&e);
        for step in &e.steps {
            for c in &step.calcs {
                let f = formula(c.formula_id);
                assert!(
                    f.has_line(&c.formula),
                    "{name} {x},{y}: {:?} is not a line of {}",
                    c.formula,
                    f.id
                );
                // A line may cite its own source, apart from its formula's (the depth
                // limit is slide 10's, the weight on total internal reflection the
                // project's): `LINE_SOURCES`.
                let source = f.source_of(&c.formula);
                assert_eq!(c.source, source.to_string(), "{}", f.id);
                match source {
                    Source::Slides(first, last) => {
                        assert!(first <= last && slide(last).is_some(), "{}", f.id);
                    }
                    Source::Addition(from) => assert!(from.len() > 5, "{}", f.id),
                }
                let first = c.formula.lines().next().unwrap();
                let beside = if c.numbers.is_empty() {
                    format!("    {first} = {}   [{}]\n", c.result, c.source)
                } else {
                    format!("    {first}   [{}]\n", c.source)
                };
                assert!(text.contains(&beside), "{name}: no {beside:?} in the text");
                assert!(
                    markdown.contains(&format!("*[{}]*", c.source)),
                    "{name}: {}",
                    c.source
                );
                ids.insert(f.id);
                printed += 1;
            }
        }
    }
    assert!(printed > 500, "{printed} formulas printed");
    // The pixels above print formulas of the lecture and of every kind of addition.
    for id in [
        "camera.image_plane",
        "sphere.quadratic",
        "polygon.edge_test",
        "shading.highlight",
        "reflection.direction",
        "refraction.direction",
        "texture.checker",
        "texture.image",
        "recursion.sum",
    ] {
        assert!(ids.contains(id), "{id} never printed");
    }
}

/// The sphere's coefficients are printed first in the slide's components, then as vectors.
#[test]
fn the_quadratic_is_printed_in_the_slides_components_first() {
    let scene = load("lessons/02-sphere.json");
    let (tree, e) = tree_and_explanation(&scene, 80, 60);
    let text = to_text(&e);
    let b = text
        .lines()
        .find(|l| l.trim_start().starts_with("B = "))
        .unwrap();
    assert!(
        b.trim_start()
            .starts_with("B = 2[xd(x0 − xc) + yd(y0 − yc) + zd(z0 − zc)] = 2 d · (e − c)"),
        "{b}"
    );
    // The numbers are the components: e = (0, 0, −5), c = 0, d the viewing ray.
    let d = tree.samples[0].direction.unwrap();
    let numbers = text
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("B = "))
        .nth(1)
        .unwrap();
    let expected = format!(
        "= 2[{}·(0.0000 − 0.0000) + {}·(0.0000 − 0.0000) + {}·(-5.0000 − 0.0000)]",
        whitted::teach::explain::signed_term(d.x),
        whitted::teach::explain::signed_term(d.y),
        whitted::teach::explain::signed_term(d.z)
    );
    assert_eq!(numbers.trim(), expected);
}

/// Every ray's steps are headed by its number in the tree and its path, the same numbers
/// as the text tree's.
#[test]
fn headings_carry_the_trees_ray_numbers() {
    let scene = load("glass-cube.json");
    let (tree, e) = tree_and_explanation(&scene, 160, 60);
    let text = to_text(&e);
    let tree_text = whitted::output::text::tree_text(&tree);
    for node in tree.nodes() {
        let traced =
            node.kind != whitted::ground::ray::RayKind::Shadow && !node.outcome.is_not_traced();
        if !traced {
            continue;
        }
        let step = e.steps.iter().find(|s| s.id == Some(node.id)).unwrap();
        let heading = format!("\n#{} {}\n", node.id, step.ray);
        assert!(text.contains(&heading), "no heading {heading:?}");
        assert!(step.ray.ends_with(node.kind.name()));
        assert_eq!(step.depth, node.depth);
        assert!(tree_text.contains(&format!(
            "#{} {} (depth {}",
            node.id,
            node.kind.name(),
            node.depth
        )));
    }
    assert!(text.contains("\n#4 viewing > refraction\n"));
    assert!(text.contains("\n#6 viewing > refraction > reflection\n"));
    let json: serde_json::Value =
        serde_json::from_str(&whitted::teach::explain::to_json(&e).unwrap()).unwrap();
    let first = &json["steps"][0];
    assert_eq!(first["id"], 1);
    assert_eq!(first["ray"], "viewing");
    assert!(first["calcs"][0]["source"]
        .as_str()
        .unwrap()
        .starts_with("addition: "));
    let md = to_markdown(&e);
    assert!(md.contains("\n### #4 viewing > refraction\n"));
}

/// The path from the viewing ray to ray `id`, found here by walking the tree.
fn path(node: &RayNode, id: u32) -> Option<Vec<&RayNode>> {
    if node.id == id {
        return Some(vec![node]);
    }
    node.children.iter().find_map(|c| {
        path(c, id).map(|mut p| {
            p.insert(0, node);
            p
        })
    })
}

#[test]
fn one_ray_is_its_own_steps_and_those_that_spawn_it() {
    let scene = load("glass-cube.json");
    let (tree, e) = tree_and_explanation(&scene, 160, 60);
    let whole = to_text(&e).lines().count();
    let chain = path(&tree.samples[0], 6).unwrap();
    assert_eq!(chain.iter().map(|n| n.id).collect::<Vec<_>>(), [1, 4, 6]);
    let one = e.clone().ray(&tree, 6).unwrap();
    // Its parent #4's step that spawns it, then its own steps, nothing of any other ray.
    assert_eq!(one.steps[0].id, Some(4));
    assert_eq!(one.steps[0].about, Some(6));
    assert!(one.steps[1..].iter().all(|s| s.id == Some(6)));
    let own = e.steps.iter().filter(|s| s.id == Some(6)).count();
    assert_eq!(one.steps.len(), own + 1);
    assert_eq!(
        one.context,
        [format!(
            "ray #6 of {}: #1 viewing (hit \"cube top\") > #4 refraction (hit \"cube +z\") > #6 reflection, depth 3",
            tree.nodes().count()
        )]
    );
    let text = to_text(&one);
    assert!(
        text.lines().count() * 5 < whole,
        "{} of {whole} lines",
        text.lines().count()
    );
    // Its children's steps are not there, but the steps deciding them are, by number.
    for child in &chain[2].children {
        assert!(one.steps.iter().all(|s| s.id != Some(child.id)));
        assert!(
            one.steps.iter().any(|s| s.about == Some(child.id)),
            "#{} is decided in #6's steps",
            child.id
        );
    }
    // A shadow ray and a branch not traced are explained by the step that makes them.
    let shadow = e.clone().ray(&tree, 2).unwrap();
    assert_eq!(shadow.steps.len(), 1);
    assert!(shadow.steps[0].title.contains("the shadow ray #2"));
    let cut = e.clone().ray(&tree, 14).unwrap();
    assert!(cut.steps[0]
        .verdict
        .as_deref()
        .unwrap()
        .contains("< MinWeight"));
    assert!(e.ray(&tree, 99).is_err());
}

#[test]
fn a_depth_keeps_the_rays_above_it() {
    let scene = load("glass-cube.json");
    let (tree, e) = tree_and_explanation(&scene, 160, 60);
    let two = e.clone().down_to(2);
    assert!(two.steps.iter().all(|s| s.depth <= 2));
    // Every ray down to depth 2 that was traced keeps all its steps; the pixel's stays.
    for s in &e.steps {
        if s.depth <= 2 {
            assert!(two.steps.contains(s));
        }
    }
    assert_eq!(two.steps.last().unwrap().ray, "pixel");
    let deeper: Vec<u32> = tree
        .nodes()
        .filter(|n| {
            n.depth > 2
                && n.kind != whitted::ground::ray::RayKind::Shadow
                && !n.outcome.is_not_traced()
        })
        .map(|n| n.id)
        .collect();
    assert_eq!(deeper.len(), 8);
    assert!(
        two.context[0].starts_with(&format!(
            "rays deeper than depth 2 are not explained ({} of {}: ",
            deeper.len(),
            tree.nodes().count()
        )),
        "{}",
        two.context[0]
    );
    assert!(to_text(&two).lines().count() < to_text(&e).lines().count() / 2);
}

fn whitted(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

#[test]
fn the_command_line_takes_ray_and_depth() {
    let scene = "scenes/glass-cube.json";
    let one = whitted(&["explain", scene, "--pixel", "160,60", "--ray", "6"]);
    assert!(one.status.success());
    let text = String::from_utf8(one.stdout).unwrap();
    assert!(text
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("ray #6 of 22: #1 viewing"));
    assert!(text.contains("\n#6 viewing > refraction > reflection\n"));
    let missing = whitted(&["explain", scene, "--pixel", "160,60", "--ray", "23"]);
    assert_eq!(missing.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&missing.stderr),
        "error: --ray 23: pixel 160,60 has rays #1 to #22\n"
    );
    let both = whitted(&[
        "explain", scene, "--pixel", "160,60", "--ray", "6", "--depth", "2",
    ]);
    assert_eq!(both.status.code(), Some(2));
    let help = whitted(&["explain", "--help"]);
    let help = String::from_utf8(help.stdout).unwrap();
    assert!(help.contains("--depth <D>") && help.contains("to limit tracing, use"));
    let md = whitted(&[
        "explain", scene, "--pixel", "160,60", "--depth", "1", "--format", "markdown",
    ]);
    let md = String::from_utf8(md.stdout).unwrap();
    assert!(md.contains("*rays deeper than depth 1 are not explained"));
    assert!(md.contains("### #1 viewing"));
}
