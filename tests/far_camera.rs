//! A camera far from the origin: the viewing ray's direction is built without passing
//! through the eye, so a scene scaled up by 10¹⁵ or 10²⁰ (the eye 10¹⁵ or 10²⁰ from the
//! origin) renders as the unit-size original does, and an eye at 10³⁰ still sees its
//! sphere.

use std::path::Path;

use whitted::ground::math::Vec3;
use whitted::record::recorder::Outcome;
use whitted::stages::choice::KernelChoice;
use whitted::teach::robustness::{self, Effort};
use whitted::tracer::render::{render, trace_pixels, RenderOptions};
use whitted::{scene, Scene, Tracer};

fn hard_scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/hard")
        .join(name);
    scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The scene rendered at its own size, as the PNG stores it.
fn render_bytes(scene: &Scene) -> Vec<u8> {
    let (image, whitted::NoRecorder) =
        render(&Tracer::new(scene), RenderOptions::default()).unwrap();
    assert!(image.pixels.iter().all(|p| p.is_finite()));
    whitted::output::png::to_rgb8(&image, false)
}

/// The share of pixels whose three channels all lie within 1/255 of the other image's.
fn share_within_one_level(a: &[u8], b: &[u8]) -> f64 {
    assert_eq!(a.len(), b.len());
    let close = a
        .chunks(3)
        .zip(b.chunks(3))
        .filter(|(p, q)| p.iter().zip(q.iter()).all(|(x, y)| x.abs_diff(*y) <= 1))
        .count();
    close as f64 / (a.len() / 3) as f64
}

#[test]
fn the_scaled_rooms_are_the_room_with_every_length_times_the_factor() {
    // So that the comparison below compares like with like: every position, radius and
    // checker size of room-scaled-1eK.json is room.json's times 10^K (to the nearest f64).
    let original = hard_scene("room.json");
    for (name, factor) in [
        ("room-scaled-1e15.json", 1e15),
        ("room-scaled-1e20.json", 1e20),
    ] {
        let scaled = hard_scene(name);
        let same = |a: Vec3, b: Vec3| (a * factor - b).length() <= 1e-15 * factor * a.length();
        let (c0, c1) = (&original.camera, &scaled.camera);
        assert!(same(c0.eye, c1.eye) && c0.forward.abs_diff_eq(c1.forward, 1e-15));
        assert_eq!(
            (c0.fov_deg, c0.width, c0.height),
            (c1.fov_deg, c1.width, c1.height)
        );
        for (a, b) in original.lights.iter().zip(&scaled.lights) {
            assert!(same(a.position, b.position) && a.color == b.color, "{name}");
        }
        assert_eq!(original.objects.len(), scaled.objects.len());
        for (a, b) in original.objects.iter().zip(&scaled.objects) {
            match (&a.shape, &b.shape) {
                (whitted::geometry::Shape::Sphere(s), whitted::geometry::Shape::Sphere(t)) => {
                    assert!(same(s.center, t.center), "{name}: {}", a.name);
                    assert!((s.radius * factor - t.radius).abs() <= 1e-15 * t.radius);
                }
                (whitted::geometry::Shape::Polygon(p), whitted::geometry::Shape::Polygon(q)) => {
                    for (v, w) in p.vertices.iter().zip(&q.vertices) {
                        assert!(same(*v, *w), "{name}: {}", a.name);
                    }
                }
                _ => panic!("{name}: {} changed its kind", a.name),
            }
        }
    }
}

#[test]
fn a_room_scaled_by_1e15_or_1e20_renders_like_the_original() {
    // With the lecture's d = normalize(P − e) formed through P, the room scaled by 10¹⁵
    // kept 30 % of its pixels within 1/255 and by 10²⁰ none (P − e rounds to 0, and the
    // direction to NaN).
    let original = render_bytes(&hard_scene("room.json"));
    for name in ["room-scaled-1e15.json", "room-scaled-1e20.json"] {
        let share = share_within_one_level(&original, &render_bytes(&hard_scene(name)));
        assert!(
            share >= 0.995,
            "{name}: only {:.2} % of pixels within 1/255 of the original",
            100.0 * share
        );
    }
}

#[test]
fn an_eye_at_1e30_sees_the_sphere_it_looks_at() {
    let scene = hard_scene("eye-1e30.json");
    let tracer = Tracer::new(&scene);
    let pixels: Vec<(u32, u32)> = (0..scene.camera.height)
        .flat_map(|y| (0..scene.camera.width).map(move |x| (x, y)))
        .collect();
    for tree in trace_pixels(&tracer, &pixels) {
        let viewing = &tree.samples[0];
        let d = viewing.direction.expect("a viewing ray has a direction");
        assert!(whitted::ground::math::is_finite3(d) && (d.length() - 1.0).abs() < 1e-15);
        // The sphere (radius 1e30 at the origin, seen from 1.73e30) fills the 40° view.
        assert_eq!(viewing.outcome, Outcome::Hit, "pixel {:?}", tree.pixel);
    }
}

#[test]
fn c1_the_viewing_ray_is_exact_at_any_distance_and_the_lectures_form_is_not() {
    let case = robustness::case("C1").expect("the catalogue has C1");
    let robust = (case.check)(KernelChoice::Robust, Effort::FULL);
    assert!(robust.trials >= 20_000, "only {} trials", robust.trials);
    assert_eq!(robust.failures, 0, "{robust:?}");
    let naive = (case.check)(KernelChoice::Naive, Effort::QUICK);
    // P − e keeps u·|e| of error: wrong from a few units away on, useless past 10¹⁶.
    assert!(
        naive.failures * 2 > naive.trials,
        "the lecture's form passes {naive:?}"
    );
}
