//! The lecture's drawings (`whitted::teach::figures`): each is made again from the tracer's
//! numbers and compared with the copy under `lessons/images/` byte for byte, and each is
//! shown by a lesson. `LESSONS_BLESS=1` writes the new copies; look at them before
//! committing.

use whitted::teach::figures::{self, Figure};

use super::{lesson_files, root};

/// Every figure, made from the shipped scenes.
fn all() -> Vec<Figure> {
    let sphere = whitted::scene::load(&root().join("scenes/lessons/02-sphere.json"))
        .expect("lesson 2's scene loads");
    let camera = whitted::scene::load(&root().join("scenes/lessons/01-camera.json"))
        .expect("lesson 1's scene loads");
    let polygon = whitted::scene::load(&root().join("scenes/lessons/03-polygon.json"))
        .expect("lesson 3's scene loads");
    vec![
        figures::camera_axes(&camera),
        figures::polygon_edges(&polygon).expect("lesson 3's scene has a polygon"),
        figures::refraction_geometry(),
        figures::shadow_through_glass(),
        figures::sphere_roots(&sphere).expect("lesson 2's first object is a sphere"),
    ]
}

#[test]
fn every_figure_is_what_the_tracer_draws_today_and_a_lesson_shows_it() {
    let blessing = std::env::var_os("LESSONS_BLESS").is_some();
    let lessons: String = lesson_files()
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect();
    let mut wrong = Vec::new();
    for figure in all() {
        let path = root().join("lessons/images").join(figure.name);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(figure.svg.as_str()) {
            if blessing {
                std::fs::write(&path, &figure.svg).unwrap();
            } else {
                wrong.push(format!(
                    "lessons/images/{} is not what whitted::teach::figures draws today \
                     (LESSONS_BLESS=1 writes it)",
                    figure.name
                ));
            }
        }
        if !lessons.contains(&format!("(images/{})", figure.name)) {
            wrong.push(format!("no lesson shows images/{}", figure.name));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
