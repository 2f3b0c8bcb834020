//! The documentation cannot go stale: its examples load and its picture is a fresh render.

use std::path::Path;

use whitted::ground::math::quantize;
use whitted::record::recorder::NoRecorder;
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_example_in_the_scene_reference_loads() {
    let text = std::fs::read_to_string(root().join("scenes/README.md")).unwrap();
    let start = text.find("```json\n").expect("a json block") + "```json\n".len();
    let end = start + text[start..].find("```").unwrap();
    let scene = scene::parse(&text[start..end], &root().join("scenes/README.md")).unwrap();
    assert_eq!(scene.objects.len(), 3);
    assert_eq!(scene.materials.len(), 3);
}

#[test]
fn the_readme_picture_is_what_the_tracer_renders_today() {
    let scene = scene::load(&root().join("scenes/whitted-1980.json")).unwrap();
    let (image, NoRecorder) =
        render::<NoRecorder>(&Tracer::new(&scene), RenderOptions::default()).unwrap();
    let committed = image::open(root().join("lessons/images/whitted-1980.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(
        (committed.width(), committed.height()),
        (image.width, image.height)
    );
    let mut differing = 0;
    for (pixel, rendered) in committed.pixels().zip(&image.pixels) {
        let fresh = [
            quantize(rendered.x),
            quantize(rendered.y),
            quantize(rendered.z),
        ];
        if fresh.iter().zip(pixel.0).any(|(a, b)| a.abs_diff(b) > 1) {
            differing += 1;
        }
    }
    assert_eq!(
        differing, 0,
        "re-render lessons/images/whitted-1980.png: the README picture is stale"
    );
}

#[test]
fn the_readme_names_functions_that_exist() {
    // Each backticked function in the module map must be defined in the file it is listed with.
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let mut checked = 0;
    for line in readme
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("`src/"))
    {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        let files: Vec<&str> = cells[2]
            .split('`')
            .filter(|s| s.starts_with("src/"))
            .collect();
        let sources: String = files
            .iter()
            .map(|f| {
                let path = root().join(f);
                if path.is_dir() {
                    std::fs::read_dir(&path)
                        .unwrap()
                        .flatten()
                        .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
                        .collect::<String>()
                } else {
                    std::fs::read_to_string(&path)
                        .unwrap_or_else(|_| panic!("README names missing {f}"))
                }
            })
            .collect();
        for name in cells[3].split('`').skip(1).step_by(2) {
            let last = name.rsplit("::").next().unwrap();
            let defined = ["fn ", "struct ", "enum ", "trait ", "const "]
                .iter()
                .any(|k| sources.contains(&format!("{k}{last}")));
            assert!(
                defined,
                "README lists `{name}` for {files:?}, which do not define it"
            );
            checked += 1;
        }
    }
    assert!(checked > 20, "only {checked} names checked");
}
