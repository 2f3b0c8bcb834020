//! What the fuzz target checks for one input, shared with `tests/fuzz_corpus.rs`, which
//! runs it inside `cargo test` over the corpus: the bytes given to the scene loader, read
//! as JSON and as NFF, load or fail with an error, never a panic; a scene that loads
//! renders a few pixels with the robust and the naive kernels without a NaN or an infinity.

use std::path::Path;

use whitted::stages::choice::KernelChoice;
use whitted::{NoRecorder, Tracer};

/// Checks one input; panics on a failure (as the fuzzer expects).
pub fn check_scene_bytes(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Anchored in scenes/, so that the shipped scenes' textures resolve.
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/fuzz.json"));
    let path = if path.parent().is_some_and(Path::is_dir) {
        path.to_path_buf()
    } else {
        // Built from tests/fuzz, the repository is two folders up.
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/fuzz.json"
        ))
        .to_path_buf()
    };
    check_loaded(whitted::scene::parse(text, &path));
    let nff = path.with_extension("nff");
    let options = whitted::scene::LoadOptions::default();
    check_loaded(whitted::scene::nff::parse_with(text, &nff, &options));
}

/// An error must be printable; a scene must render finite pixels.
fn check_loaded(loaded: whitted::Result<whitted::Scene>) {
    match loaded {
        Err(error) => {
            let _ = error.to_string();
        }
        Ok(mut scene) => {
            // A small budget keeps exploding trees to milliseconds.
            scene.max_rays = scene.max_rays.min(1_000);
            let (w, h) = (scene.camera.width, scene.camera.height);
            for kernels in [KernelChoice::Robust, KernelChoice::Naive] {
                let tracer = Tracer::new(&scene).with_kernels(kernels);
                for (x, y) in [(0, 0), (w / 2, h / 2), (w - 1, h - 1)] {
                    let color = tracer.trace_pixel(x, y, &mut NoRecorder);
                    assert!(color.is_finite(), "{kernels:?}: pixel {x},{y} is {color:?}");
                }
            }
        }
    }
}
