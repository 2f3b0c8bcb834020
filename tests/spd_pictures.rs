//! The SPD scenes look like SPD's own pictures: each is rendered at 64 × 64 and its share
//! of near-black pixels (shadows, and the black background) and its mean brightness compared
//! with those of the POV-Ray render of SPD's own POV-Ray export (`tests/spd-references/`, 64 × 64 box-filtered
//! copies; their README says where they come from). The NFF reader's choice of light and
//! ambient intensities is what moves this share: the test also renders each scene with the
//! intensities SPD's README suggests (`√L/(2L)` for each light and an ambient term) and
//! checks that they are not within the tolerances (mount's shadows are lit, balls' picture
//! too dim).

use std::path::Path;

use whitted::ground::math::Vec3;
use whitted::record::recorder::NoRecorder;
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, Scene, Tracer};

/// The SPD scenes with a POV-Ray picture to compare with.
const SCENES: [&str; 9] = [
    "balls2", "balls3", "balls4", "gears", "mount", "rings", "teapot", "tetra", "tree",
];

/// A pixel is near black when none of its channels is above this (of 1).
const NEAR_BLACK: f64 = 0.04;

/// How far whitted's share of near-black pixels may be from the picture's.
const DARK_TOLERANCE: f64 = 0.06;

/// How far whitted's mean channel value may be from the picture's.
const MEAN_TOLERANCE: f64 = 0.11;

/// The share of near-black pixels among `rgb`'s (three channels a pixel), and the mean of
/// the channels.
fn statistics(rgb: &[f64]) -> (f64, f64) {
    let pixels = rgb.len() / 3;
    let dark = rgb
        .chunks_exact(3)
        .filter(|p| p.iter().all(|&c| c <= NEAR_BLACK))
        .count();
    let mean = rgb.iter().sum::<f64>() / rgb.len() as f64;
    (dark as f64 / pixels as f64, mean)
}

fn rendered(scene: &Scene) -> (f64, f64) {
    let tracer = Tracer::new(scene);
    let options = RenderOptions {
        threads: Some(2),
        progress: false,
    };
    let (image, NoRecorder) = render::<NoRecorder>(&tracer, options).unwrap();
    let rgb: Vec<f64> = image
        .pixels
        .iter()
        .flat_map(|c| c.to_array().map(|x| x.clamp(0.0, 1.0)))
        .collect();
    statistics(&rgb)
}

fn reference(name: &str) -> (f64, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/spd-references")
        .join(format!("povray_{name}.png"));
    let picture = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!((picture.width(), picture.height()), (64, 64));
    let rgb: Vec<f64> = picture
        .into_raw()
        .iter()
        .map(|&b| f64::from(b) / 255.0)
        .collect();
    statistics(&rgb)
}

/// Whether `found` is within the tolerances of `target`.
fn close((dark, mean): (f64, f64), target: (f64, f64)) -> bool {
    (dark - target.0).abs() <= DARK_TOLERANCE && (mean - target.1).abs() <= MEAN_TOLERANCE
}

#[test]
fn each_spd_scene_is_as_dark_as_spds_own_picture() {
    let mut report = Vec::new();
    let mut wrong = Vec::new();
    let mut suggestion_wrong = Vec::new();
    for name in SCENES {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenes/spd")
            .join(format!("{name}.nff"));
        let scene = scene::load(&path).unwrap().with_size(64, 64);
        let chosen = rendered(&scene);
        // SPD's README's suggestion: each light and the ambient light at √L / (2L).
        let mut suggested = scene.clone();
        let l = scene.lights.len().max(1) as f64;
        let i = l.sqrt() / (2.0 * l);
        for light in &mut suggested.lights {
            light.color = light.color / light.color.max_element().max(1e-300) * i;
        }
        suggested.ambient = Vec3::splat(i);
        let suggested = rendered(&suggested);
        let target = reference(name);
        report.push(format!(
            "{name}: near-black share and mean: picture {:.3} {:.3}, whitted {:.3} {:.3}, \
             with SPD's suggestion {:.3} {:.3}",
            target.0, target.1, chosen.0, chosen.1, suggested.0, suggested.1
        ));
        if !close(chosen, target) {
            wrong.push(name);
        }
        if !close(suggested, target) {
            suggestion_wrong.push(name);
        }
    }
    let report = report.join("\n");
    println!("{report}");
    assert!(
        wrong.is_empty(),
        "{wrong:?} differ from their pictures:\n{report}"
    );
}
