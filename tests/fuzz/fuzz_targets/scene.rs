//! Fuzz target: any bytes given to the scene loader load or fail with an error, never a
//! panic; a scene that loads renders a few pixels without a NaN or an infinity.
//!
//! Run from the repository's folder (needs a nightly toolchain and cargo-fuzz):
//!
//! ```sh
//! mkdir -p tests/fuzz/corpus/scene && cp scenes/*.json scenes/lessons/*.json tests/fuzz/corpus/scene/
//! cargo +nightly fuzz run scene --fuzz-dir tests/fuzz -- -max_total_time=300
//! ```

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use whitted::{NoRecorder, Tracer};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Anchored in scenes/, so that the shipped scenes' textures resolve.
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/fuzz.json"));
    match whitted::scene::parse(text, path) {
        Err(error) => {
            let _ = error.to_string();
        }
        Ok(scene) => {
            let tracer = Tracer::new(&scene);
            let (w, h) = (scene.camera.width, scene.camera.height);
            for (x, y) in [(0, 0), (w / 2, h / 2), (w - 1, h - 1)] {
                let color = tracer.trace_pixel(x, y, &mut NoRecorder);
                assert!(color.is_finite(), "pixel {x},{y} is {color:?}");
            }
        }
    }
});
