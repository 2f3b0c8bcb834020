//! What robustness costs: the robust kernels against the naive ones, measured in one run.
//!
//! ```text
//! cargo bench --bench kernels
//! ```
//! Criterion measures ns per sphere test, per polygon test, per spawned ray (surface point,
//! origin, and the re-test that must miss) and the whole render of a shipped scene, for
//! both variants; at the end the ratios robust / naive of those same measurements are
//! printed.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput};
use whitted::geometry::{Polygon, Shape, Sphere};
use whitted::ground::math::Vec3;
use whitted::ground::ray::Ray;
use whitted::ground::rng::Rng;
use whitted::record::recorder::NoRecorder;
use whitted::stages::choice::KernelChoice;
use whitted::stages::kernels::Robust;
use whitted::stages::Stages;
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, Tracer};

const VARIANTS: [(&str, KernelChoice); 2] = [
    ("naive", KernelChoice::Naive),
    ("robust", KernelChoice::Robust),
];
const RAYS: usize = 1024;

/// Rays from around the origin towards a unit sphere 5 away: about half hit.
fn sphere_rays(rng: &mut Rng) -> Vec<Ray> {
    (0..RAYS)
        .map(|_| {
            let origin = 0.5 * rng.unit_vector();
            let target = Vec3::new(0.0, 0.0, 5.0) + 1.4 * rng.unit_vector();
            Ray::new(origin, (target - origin).normalize())
        })
        .collect()
}

fn bench_intersections(c: &mut Criterion) {
    let mut rng = Rng::new(1);
    let sphere = Shape::Sphere(Sphere {
        center: Vec3::new(0.0, 0.0, 5.0),
        radius: 1.0,
    });
    let quad = Shape::Polygon(
        Polygon::new(
            vec![
                Vec3::new(-1.0, -1.0, 5.0),
                Vec3::new(-1.0, 1.0, 5.0),
                Vec3::new(1.0, 1.2, 5.0),
                Vec3::new(1.1, -1.0, 5.0),
            ],
            None,
        )
        .unwrap(),
    );
    let rays = sphere_rays(&mut rng);
    for (group, shape) in [("sphere", &sphere), ("polygon", &quad)] {
        let mut g = c.benchmark_group(group);
        g.throughput(Throughput::Elements(RAYS as u64));
        for (name, kernels) in VARIANTS {
            g.bench_function(BenchmarkId::from_parameter(name), |b| {
                b.iter(|| {
                    let mut hits = 0;
                    for ray in &rays {
                        hits += usize::from(
                            kernels
                                .intersect(shape, black_box(ray), f64::INFINITY)
                                .is_some(),
                        );
                    }
                    hits
                });
            });
        }
        g.finish();
    }
}

/// Returns the number of spawned rays per iteration.
fn bench_spawn(c: &mut Criterion) -> usize {
    let mut rng = Rng::new(2);
    let sphere = Shape::Sphere(Sphere {
        center: Vec3::new(0.0, 0.0, 5.0),
        radius: 1.0,
    });
    // Hits, found once; each iteration builds the surface point, spawns a reflected ray
    // and tests it against the sphere it leaves (which it must miss).
    let hits: Vec<_> = sphere_rays(&mut rng)
        .into_iter()
        .filter_map(|ray| {
            KernelChoice::Robust
                .intersect(&sphere, &ray, f64::INFINITY)
                .map(|h| (ray, h))
        })
        .collect();
    let mut g = c.benchmark_group("spawn");
    g.throughput(Throughput::Elements(hits.len() as u64));
    for (name, kernels) in VARIANTS {
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                let mut rehits = 0;
                for (ray, hit) in &hits {
                    let surface = Robust.surface_point(&sphere, ray, hit);
                    let w =
                        whitted::stages::reflection::reflect(ray.direction, surface.outward_normal);
                    let spawned = Ray::new(kernels.spawn(&surface, w), w);
                    rehits += usize::from(
                        kernels
                            .intersect(&sphere, black_box(&spawned), f64::INFINITY)
                            .is_some(),
                    );
                }
                rehits
            });
        });
    }
    g.finish();
    hits.len()
}

fn bench_render(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted-1980.json");
    let scene = scene::load(&path).unwrap().with_size(160, 120);
    let mut g = c.benchmark_group("render");
    g.sample_size(10);
    for (name, kernels) in VARIANTS {
        let mut tracer = Tracer::new(&scene);
        tracer.kernels = kernels;
        let options = RenderOptions {
            threads: Some(1),
            progress: false,
        };
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| render::<NoRecorder>(&tracer, options).unwrap());
        });
    }
    g.finish();
}

fn output_directory() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(
            || Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
            PathBuf::from,
        )
        .join("criterion")
}

/// Criterion's mean estimate for one benchmark of this run, in ns per iteration.
fn mean_ns(group: &str, variant: &str) -> Option<f64> {
    let file = output_directory()
        .join(group)
        .join(variant)
        .join("new/estimates.json");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).ok()?).ok()?;
    json["mean"]["point_estimate"].as_f64()
}

fn main() {
    let mut criterion = Criterion::default()
        .output_directory(&output_directory())
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    bench_intersections(&mut criterion);
    let spawned = bench_spawn(&mut criterion);
    bench_render(&mut criterion);
    criterion.final_summary();

    println!(
        "\n{:<8} {:>10} {:>10} {:>10} {:>13}",
        "what", "unit", "naive", "robust", "robust/naive"
    );
    for (group, unit, per_iteration) in [
        ("sphere", "ns/test", RAYS as f64),
        ("polygon", "ns/test", RAYS as f64),
        ("spawn", "ns/ray", spawned as f64),
        ("render", "ms", 1e6),
    ] {
        let (Some(naive), Some(robust)) = (mean_ns(group, "naive"), mean_ns(group, "robust"))
        else {
            println!("{group:<8} (not measured in this run)");
            continue;
        };
        println!(
            "{group:<8} {unit:>10} {:>10.2} {:>10.2} {:>13.2}",
            naive / per_iteration,
            robust / per_iteration,
            robust / naive
        );
    }
}
