//! What recording costs: `scenes/whitted-1980.json` (320×240) rendered on one thread
//!
//! - with `NoRecorder` (a plain render), twice, to show the spread between identical runs;
//! - with `Opaque`, a recorder whose methods are empty but never inlined: what the plain
//!   render would pay if the recording hooks stayed in the code as calls;
//! - with `Stats` (the counts of `--stats`);
//! - with a `TreeRecorder` for every pixel (every tree is built, then dropped row by row).
//!
//! Run with `cargo bench --bench render`. For an instruction count instead of a time,
//! `WHITTED_BENCH_ONCE=none|opaque|stats|trees` renders once and exits, e.g.
//! `WHITTED_BENCH_ONCE=none valgrind --tool=callgrind target/release/deps/render-*`.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, Criterion};
use whitted::ground::math::Color;
use whitted::record::recorder::{HitRecord, MergeRecorder, Outcome, RayStart, Recorder};
use whitted::record::stats::Stats;
use whitted::stages::sampling::Sampling;
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, NoRecorder, Scene, Tracer, TreeRecorder};

/// A recorder that does nothing, behind calls the compiler may not remove.
#[derive(Default)]
struct Opaque;

impl Recorder for Opaque {
    #[inline(never)]
    fn begin_sample(&mut self, sx: f64, sy: f64) {
        black_box((sx, sy));
    }
    #[inline(never)]
    fn enter(&mut self, ray: &RayStart) {
        black_box(ray);
    }
    #[inline(never)]
    fn intersection_tests(&mut self, count: u64) {
        black_box(count);
    }
    #[inline(never)]
    fn hit(&mut self, hit: &HitRecord) {
        black_box(hit);
    }
    #[inline(never)]
    fn nodes_visited(&mut self, count: u64) {
        black_box(count);
    }
    #[inline(never)]
    fn local(&mut self, ambient: Color, il: Color) {
        black_box((ambient, il));
    }
    #[inline(never)]
    fn light_share(&mut self, share: Color) {
        black_box(share);
    }
    #[inline(never)]
    fn shadow(&mut self, transmittance: f64, blocker: Option<usize>) {
        black_box((transmittance, blocker));
    }
    #[inline(never)]
    fn leave(&mut self, outcome: Outcome, color: Color) {
        black_box((outcome, color));
    }
    #[inline(never)]
    fn not_traced(&mut self, ray: &RayStart, reason: Outcome) {
        black_box((ray, reason));
    }
    #[inline(never)]
    fn end_pixel(&mut self, x: u32, y: u32, color: Color, sampling: &Sampling) {
        black_box((x, y, color, sampling));
    }
}

impl MergeRecorder for Opaque {
    fn merge(&mut self, _other: Self) {}
}

fn scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/whitted-1980.json");
    scene::load(&path).expect("the shipped scene loads")
}

const ONE_THREAD: RenderOptions = RenderOptions {
    threads: Some(1),
    progress: false,
};

fn plain<R: MergeRecorder>(tracer: &Tracer<'_>) -> Color {
    let (image, recorder) = render::<R>(tracer, ONE_THREAD).expect("renders");
    black_box(recorder);
    image.pixels.iter().sum()
}

/// Every pixel's tree, row by row, as `render` would record them; returns the node count.
fn every_tree(tracer: &Tracer<'_>) -> usize {
    let camera = &tracer.scene.camera;
    let mut nodes = 0;
    for y in 0..camera.height {
        let mut recorder = TreeRecorder::new(tracer.scene);
        for x in 0..camera.width {
            black_box(tracer.trace_pixel(x, y, &mut recorder));
        }
        nodes += recorder
            .trees
            .iter()
            .map(|t| t.nodes().count())
            .sum::<usize>();
    }
    nodes
}

fn bench(c: &mut Criterion) {
    let scene = scene();
    let tracer = Tracer::new(&scene);
    let mut group = c.benchmark_group("whitted-1980 320x240, 1 thread");
    group.bench_function("NoRecorder", |b| b.iter(|| plain::<NoRecorder>(&tracer)));
    group.bench_function("Opaque (empty, not inlined)", |b| {
        b.iter(|| plain::<Opaque>(&tracer));
    });
    group.bench_function("Stats", |b| b.iter(|| plain::<Stats>(&tracer)));
    group.bench_function("TreeRecorder, every pixel", |b| {
        b.iter(|| every_tree(&tracer));
    });
    group.bench_function("NoRecorder again", |b| {
        b.iter(|| plain::<NoRecorder>(&tracer));
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(4));
    targets = bench
}

fn main() {
    if let Ok(kind) = std::env::var("WHITTED_BENCH_ONCE") {
        let scene = scene();
        let tracer = Tracer::new(&scene);
        match kind.as_str() {
            "none" => println!("{}", plain::<NoRecorder>(&tracer)),
            "opaque" => println!("{}", plain::<Opaque>(&tracer)),
            "stats" => println!("{}", plain::<Stats>(&tracer)),
            "trees" => println!("{} nodes", every_tree(&tracer)),
            other => eprintln!("WHITTED_BENCH_ONCE: none, opaque, stats or trees, not {other}"),
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
