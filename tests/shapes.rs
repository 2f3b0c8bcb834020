//! The shapes beyond the lecture's sphere and convex polygon, traced and explained: an open
//! cylinder, an open cone, a smooth triangle and a concave polygon (`scenes/shapes.json`).
//! Each is hit by some viewing ray, `explain` works its test out with formulas from the
//! catalogue and says which polygon test ran, and a smooth triangle shades with the
//! interpolated normal while the hit stays on the flat triangle.

use std::path::Path;

use whitted::geometry::triangle::smooth_normal;
use whitted::geometry::Shape;
use whitted::record::raytree::PixelTree;
use whitted::teach::explain::formulas::formula;
use whitted::teach::explain::{explain, to_text, Explanation};
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Scene, Tracer};

fn shapes_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/shapes.json");
    let mut scene = scene::load(&path).unwrap().with_size(80, 60);
    scene.path = Some(Path::new("scenes/shapes.json").to_path_buf());
    scene
}

/// The first pixel (in image order) whose viewing ray hits the object `name` first, and its
/// tree.
fn pixel_on(scene: &Scene, name: &str) -> PixelTree {
    let tracer = Tracer::new(scene);
    let pixels: Vec<(u32, u32)> = (0..scene.camera.height)
        .flat_map(|y| (0..scene.camera.width).map(move |x| (x, y)))
        .collect();
    trace_pixels(&tracer, &pixels)
        .into_iter()
        .find(|tree| {
            tree.samples[0]
                .hit
                .as_ref()
                .is_some_and(|h| scene.objects[h.object_index].name == name)
        })
        .unwrap_or_else(|| panic!("no pixel sees {name}"))
}

/// Every formula an explanation prints is a line of its catalogue entry, with its source.
fn assert_faithful(e: &Explanation) {
    for step in &e.steps {
        for c in &step.calcs {
            let f = formula(c.formula_id);
            assert!(
                f.has_line(&c.formula),
                "{:?} is not a line of {}",
                c.formula,
                f.id
            );
            assert_eq!(c.source, f.source_of(&c.formula).to_string(), "{}", f.id);
        }
    }
}

fn explained(scene: &Scene, tree: &PixelTree) -> Explanation {
    let e = explain(&Tracer::new(scene), tree);
    assert_faithful(&e);
    e
}

#[test]
fn each_shape_is_explained_with_its_own_test() {
    let scene = shapes_scene();
    for (kind, title) in [
        ("tube", "ray-cylinder test with \"tube\""),
        ("cone", "ray-cone test with \"cone\""),
        (
            "smooth sail",
            "ray-triangle test with \"smooth sail\" (the edge test)",
        ),
        (
            "L-shaped floor",
            "ray-polygon test with \"L-shaped floor\" (concave: the crossings test)",
        ),
    ] {
        let tree = pixel_on(&scene, kind);
        let e = explained(&scene, &tree);
        let text = to_text(&e);
        assert!(text.contains(title), "{kind}: no {title:?} in\n{text}");
        // The convex wall is tested the lecture's way in the same explanation.
        assert!(
            text.contains("ray-polygon test with \"back wall\" (convex: the edge test)"),
            "{text}"
        );
        let hit = tree.samples[0].hit.as_ref().unwrap();
        let closest = format!("the closest hit: \"{}\"", hit.object);
        assert!(text.contains(&closest), "{kind}: {text}");
    }
}

#[test]
fn the_crossings_test_counts_an_odd_number_of_edges_inside_the_outline() {
    let scene = shapes_scene();
    let tree = pixel_on(&scene, "L-shaped floor");
    let e = explained(&scene, &tree);
    let step = e
        .steps
        .iter()
        .find(|s| s.title.contains("L-shaped floor"))
        .unwrap();
    let count = step
        .calcs
        .iter()
        .find(|c| c.formula.starts_with("inside iff"))
        .unwrap();
    assert_eq!(count.value[0] % 2.0, 1.0, "{count:?}");
    assert_eq!(count.result, "odd: inside");
    assert!(step
        .verdict
        .as_deref()
        .unwrap()
        .starts_with("inside the outline: hit"));
}

#[test]
fn a_smooth_triangle_shades_with_the_interpolated_normal() {
    let scene = shapes_scene();
    let tree = pixel_on(&scene, "smooth sail");
    let hit = tree.samples[0].hit.as_ref().unwrap();
    let Shape::Triangle(t) = &scene.objects[hit.object_index].shape else {
        panic!("the sail is a triangle");
    };
    // The point lies on the flat triangle; the recorded normal is Phong's, facing the ray.
    assert!((hit.point - t.vertices[0]).dot(t.normal).abs() < 1e-12);
    let expected = smooth_normal(t, t.barycentric(hit.point));
    let d = tree.samples[0].direction.unwrap();
    let facing = if expected.dot(d) < 0.0 {
        expected
    } else {
        -expected
    };
    assert!(
        (hit.normal - facing).length() < 1e-9,
        "{:?} vs {facing:?}",
        hit.normal
    );
    assert!(
        (hit.normal - t.normal).length() > 1e-3,
        "the normal is not the flat one"
    );
    let text = to_text(&explained(&scene, &tree));
    assert!(
        text.contains("ns = normalize(b0 n0 + b1 n1 + b2 n2)"),
        "{text}"
    );
}

#[test]
fn every_kernel_choice_renders_the_new_shapes_without_nan() {
    use whitted::record::stats::Stats;
    use whitted::stages::choice::KernelChoice;
    use whitted::tracer::render::{render, RenderOptions};
    let scene = shapes_scene().with_size(32, 24);
    for kernels in [
        KernelChoice::Robust,
        KernelChoice::Naive,
        KernelChoice::RobustF32,
        KernelChoice::NaiveF32,
    ] {
        let tracer = Tracer::new(&scene).with_kernels(kernels);
        let options = RenderOptions {
            threads: Some(1),
            progress: false,
        };
        let (image, _) = render::<Stats>(&tracer, options).unwrap();
        assert!(image.pixels.iter().all(|c| c.is_finite()), "{kernels:?}");
    }
}
