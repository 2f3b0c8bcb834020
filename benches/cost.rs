//! What the tracer's choices cost, measured with criterion: `cargo bench --bench cost`.
//!
//! Two groups, each reported at the end as ratios against a baseline measured in the same
//! run (so that the figures compare across machines and loads):
//!
//! - `kernels`: one ray-sphere and one ray-polygon test, naive and robust, `f32` and
//!   `f64` (baseline: robust `f64`), and the reflect, refract and shadow-ray steps.
//! - `render/<scene>`: whole renders of every shipped scene at 80 pixels wide, at each
//!   sampling mode and with `f32` kernels (baseline: one sample, robust `f64`).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{BenchmarkId, Criterion};
use whitted::geometry::{self, precision, Polygon, Sphere};
use whitted::ground::math::Vec3;
use whitted::ground::ray::Ray;
use whitted::record::recorder::NoRecorder;
use whitted::search::transmittance;
use whitted::stages::choice::KernelChoice;
use whitted::stages::reflection::reflect;
use whitted::stages::refraction::refract;
use whitted::stages::sampling::Sampling;
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `(group, id, is baseline)` of every benchmark, for the ratio table.
type Plan = Vec<(String, String, bool)>;

fn kernels(c: &mut Criterion, plan: &mut Plan) {
    let sphere = Sphere {
        center: Vec3::new(0.3, 0.2, 5.0),
        radius: 1.2,
    };
    let polygon = Polygon::new(
        vec![
            Vec3::new(-1.0, -1.0, 4.0),
            Vec3::new(1.0, -1.0, 4.0),
            Vec3::new(1.0, 1.0, 4.2),
            Vec3::new(-1.0, 1.0, 4.2),
        ],
        None,
    )
    .unwrap();
    // 64 rays from the origin spread over the primitives, hits and misses alike.
    let rays: Vec<Ray> = (0..64)
        .map(|i| {
            let (u, v) = (f64::from(i % 8) / 7.0 - 0.5, f64::from(i / 8) / 7.0 - 0.5);
            Ray::new(Vec3::ZERO, Vec3::new(u, v, 1.5).normalize())
        })
        .collect();
    let mut group = c.benchmark_group("kernels");
    let mut bench = |name: &str, baseline: bool, f: &dyn Fn(&Ray) -> Option<f64>| {
        plan.push(("kernels".into(), name.into(), baseline));
        group.bench_function(name, |b| {
            b.iter(|| {
                for ray in &rays {
                    black_box(f(black_box(ray)));
                }
            });
        });
    };
    let inf = f64::INFINITY;
    let t_min = geometry::NAIVE_T_MIN;
    bench("sphere robust f64", true, &|r| {
        geometry::intersect_sphere(r, &sphere, inf)
    });
    bench("sphere naive f64", false, &|r| {
        geometry::intersect_sphere_naive(r, &sphere, t_min, inf)
    });
    bench("sphere robust f32", false, &|r| {
        precision::intersect_sphere_f32(r, &sphere, inf)
    });
    bench("sphere naive f32", false, &|r| {
        precision::intersect_sphere_naive_f32(r, &sphere, t_min, inf)
    });
    bench("polygon robust f64", false, &|r| {
        geometry::intersect_polygon(r, &polygon, inf).map(|h| h.t)
    });
    bench("polygon naive f64", false, &|r| {
        geometry::intersect_polygon_naive(r, &polygon, t_min, inf)
    });
    bench("polygon robust f32", false, &|r| {
        precision::intersect_polygon_f32(r, &polygon, inf).map(|h| h.t)
    });
    bench("polygon naive f32", false, &|r| {
        precision::intersect_polygon_naive_f32(r, &polygon, t_min, inf)
    });
    let n = Vec3::new(0.1, 0.2, -1.0).normalize();
    bench("reflect", false, &|r| Some(reflect(r.direction, n).x));
    bench("refract", false, &|r| {
        refract(r.direction, n, 1.0 / 1.5).map(|t| t.x)
    });
    let whitted = scene::load(&root().join("scenes/whitted-1980.json")).unwrap();
    let whitted = &whitted;
    let shadow = |kernels: KernelChoice| {
        move |r: &Ray| {
            let ray = Ray::new(Vec3::new(0.0, 0.01, -3.0), r.direction);
            Some(transmittance(whitted, &ray, 20.0, kernels).transmittance)
        }
    };
    bench(
        "shadow ray robust f64",
        false,
        &shadow(KernelChoice::Robust),
    );
    bench(
        "shadow ray robust f32",
        false,
        &shadow(KernelChoice::RobustF32),
    );
    group.finish();
}

fn shipped_scenes() -> Vec<PathBuf> {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(root().join("scenes"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    scenes.sort();
    scenes
}

fn renders(c: &mut Criterion, plan: &mut Plan) {
    let modes: [(&str, Sampling, KernelChoice); 6] = [
        ("1 sample", Sampling::Grid(1), KernelChoice::Robust),
        ("2x2", Sampling::Grid(2), KernelChoice::Robust),
        ("3x3", Sampling::Grid(3), KernelChoice::Robust),
        ("4x4", Sampling::Grid(4), KernelChoice::Robust),
        (
            "adaptive",
            Sampling::Adaptive {
                threshold: whitted::stages::sampling::DEFAULT_ADAPTIVE_THRESHOLD,
                depth: whitted::stages::sampling::DEFAULT_ADAPTIVE_DEPTH,
            },
            KernelChoice::Robust,
        ),
        ("1 sample f32", Sampling::Grid(1), KernelChoice::RobustF32),
    ];
    for path in shipped_scenes() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let loaded = scene::load(&path).unwrap();
        let (w, h) = (loaded.camera.width, loaded.camera.height);
        let scene = loaded.with_size(80, (h * 80 / w).max(1));
        let group_name = format!("render/{name}");
        let mut group = c.benchmark_group(&group_name);
        group.sample_size(10);
        for (label, sampling, kernels) in modes {
            plan.push((group_name.clone(), label.to_string(), label == "1 sample"));
            let tracer = Tracer::new(&scene)
                .with_kernels(kernels)
                .with_sampling(sampling);
            group.bench_with_input(BenchmarkId::from_parameter(label), &tracer, |b, tracer| {
                b.iter(|| render::<NoRecorder>(tracer, RenderOptions::default()).unwrap());
            });
        }
        group.finish();
    }
}

/// Criterion's mean estimate of one benchmark, in nanoseconds, from its saved results.
fn mean_ns(group: &str, id: &str) -> Option<f64> {
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from);
    // Criterion's own file-name rule: these characters become '_'.
    let clean = |s: &str| {
        s.replace(['?', '"', '/', '\\', '*', '<', '>', ':', '|', '^'], "_")
            .trim()
            .to_string()
    };
    let file = target
        .join("criterion")
        .join(clean(group))
        .join(clean(id))
        .join("new/estimates.json");
    let text = std::fs::read_to_string(file).ok()?;
    let value: serde_json::Value = serde_json::from_str(&text).ok()?;
    value["mean"]["point_estimate"].as_f64()
}

fn ratios(plan: &Plan) {
    println!("\nratios against the baseline of each group, measured in this run:");
    let mut baseline = None;
    let mut current = String::new();
    for (group, id, is_baseline) in plan {
        if *group != current {
            current.clone_from(group);
            println!("{group}");
        }
        let Some(ns) = mean_ns(group, id) else {
            println!("  {id:<24} (no result)");
            continue;
        };
        if *is_baseline
            || baseline
                .as_ref()
                .is_none_or(|(g, _): &(String, f64)| g != group)
        {
            baseline = Some((group.clone(), ns));
        }
        let base = baseline.as_ref().map_or(ns, |b| b.1);
        let time = if ns < 1e3 {
            format!("{ns:.1} ns")
        } else if ns < 1e6 {
            format!("{:.2} µs", ns / 1e3)
        } else {
            format!("{:.2} ms", ns / 1e6)
        };
        println!("  {id:<24} {time:>12}  {:>6.2}×", ns / base);
    }
}

fn main() {
    let mut criterion = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    let mut plan = Plan::new();
    kernels(&mut criterion, &mut plan);
    renders(&mut criterion, &mut plan);
    criterion.final_summary();
    ratios(&plan);
}
