//! What the accelerator tests share: renders and ray trees compared between the lecture's
//! loop over every object (`--accel none`) and each accelerator, to the bit.

#![allow(dead_code)]

use std::fmt::Write as _;
use std::path::Path;

use whitted::output::png;
use whitted::record::recorder::NoRecorder;
use whitted::record::stats::Stats;
use whitted::search::AccelChoice;
use whitted::stages::choice::KernelChoice;
use whitted::tracer::render::{render, trace_pixels, RenderOptions};
use whitted::{scene, Scene, Tracer};

pub const ALL_KERNELS: [KernelChoice; 4] = [
    KernelChoice::Robust,
    KernelChoice::Naive,
    KernelChoice::RobustF32,
    KernelChoice::NaiveF32,
];

pub fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// What a render produced that must not depend on the accelerator.
#[derive(Debug, PartialEq)]
pub struct Outcome {
    pub png: Vec<u8>,
    pub bits: Vec<[u64; 3]>,
    pub stats: Stats,
}

pub fn outcome(scene: &Scene, kernels: KernelChoice, accel: AccelChoice) -> (Outcome, Stats) {
    let tracer = Tracer::new(scene).with_kernels(kernels).with_accel(accel);
    let options = RenderOptions {
        threads: Some(2),
        progress: false,
    };
    let (image, NoRecorder) = render::<NoRecorder>(&tracer, options).unwrap();
    let (counted, mut stats) = render::<Stats>(&tracer, options).unwrap();
    assert_eq!(image, counted, "counting changed the picture");
    let work = stats;
    // The work differs by design; everything else must not.
    stats.intersection_tests = 0;
    stats.nodes_visited = 0;
    let rgb = png::to_rgb8(&image, false);
    let png = png::encode_png(image.width, image.height, &rgb, Path::new("same.png")).unwrap();
    let bits = image
        .pixels
        .iter()
        .map(|c| c.to_array().map(f64::to_bits))
        .collect();
    (Outcome { png, bits, stats }, work)
}

/// The trees of a few pixels, as JSON, with each node's work counts taken out.
pub fn trees(scene: &Scene, kernels: KernelChoice, accel: AccelChoice) -> serde_json::Value {
    let tracer = Tracer::new(scene).with_kernels(kernels).with_accel(accel);
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels: Vec<(u32, u32)> = (0..7).map(|i| (w * (2 * i + 1) / 14, h * i / 7)).collect();
    let mut json = serde_json::to_value(trace_pixels(&tracer, &pixels)).unwrap();
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                map.remove("tests");
                map.remove("nodes_visited");
                map.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut json);
    json
}

/// Renders `scene` with each accelerator and kernel choice and compares with the list.
/// Returns the tests the list and the BVH ran with the robust kernels.
pub fn assert_same(label: &str, scene: &Scene, kernels: &[KernelChoice]) -> (u64, u64) {
    let mut work = (0, 0);
    for &k in kernels {
        let (list, list_work) = outcome(scene, k, AccelChoice::None);
        for accel in [AccelChoice::Spheres, AccelChoice::Bvh] {
            let (other, other_work) = outcome(scene, k, accel);
            assert!(
                other.bits == list.bits,
                "{label}, {k:?} kernels: --accel {} changes {} pixels",
                accel.name(),
                other
                    .bits
                    .iter()
                    .zip(&list.bits)
                    .filter(|(a, b)| a != b)
                    .count()
            );
            assert_eq!(
                other,
                list,
                "{label}, {k:?} kernels, --accel {}",
                accel.name()
            );
            assert_eq!(
                trees(scene, k, accel),
                trees(scene, k, AccelChoice::None),
                "{label}, {k:?} kernels: --accel {} changes a ray tree",
                accel.name()
            );
            if k == KernelChoice::Robust && accel == AccelChoice::Bvh {
                work = (list_work.intersection_tests, other_work.intersection_tests);
            }
        }
    }
    work
}

/// A scene file with the given objects (JSON object entries) and some lights.
pub fn generated(eye: [f64; 3], look_at: [f64; 3], objects: &[String]) -> Scene {
    let text = format!(
        r#"{{
  "camera": {{"eye": {eye:?}, "look_at": {look_at:?}, "up": [0, 1, 0], "fov_deg": 50, "width": 96, "height": 96}},
  "background": [0.1, 0.2, 0.3],
  "ambient": [0.1, 0.1, 0.1],
  "max_depth": 5,
  "min_weight": 0.0,
  "lights": [
    {{"position": [4, 9, -6], "color": [0.6, 0.6, 0.6]}},
    {{"position": [-7, 5, -2], "color": [0.3, 0.4, 0.5]}}
  ],
  "materials": {{
    "red": {{"color": [0.9, 0.2, 0.2], "kd": 0.7, "specular": 0.3, "shininess": 20}},
    "blue": {{"color": [0.2, 0.3, 0.9], "kd": 0.7, "ks": 0.2}},
    "mirror": {{"color": [0.9, 0.9, 0.9], "kd": 0.2, "ks": 0.7}},
    "glass": {{"color": [0.9, 1.0, 0.9], "kd": 0.05, "ks": 0.1, "kt": 0.8, "ior": 1.5}},
    "film": {{"color": [1.0, 0.8, 0.6], "kd": 0.1, "kt": 0.7, "ior": 1.0}}
  }},
  "objects": [
    {}
  ]
}}"#,
        objects.join(",\n    ")
    );
    scene::parse(&text, Path::new("generated.json")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

pub fn sphere(center: [f64; 3], radius: f64, material: &str) -> String {
    format!(
        r#"{{"sphere": {{"center": {center:?}, "radius": {radius:?}}}, "material": "{material}"}}"#
    )
}

pub fn polygon(vertices: &[[f64; 3]], material: &str) -> String {
    let mut v = String::new();
    for (i, p) in vertices.iter().enumerate() {
        let _ = write!(v, "{}{p:?}", if i > 0 { ", " } else { "" });
    }
    format!(r#"{{"polygon": {{"vertices": [{v}]}}, "material": "{material}"}}"#)
}
