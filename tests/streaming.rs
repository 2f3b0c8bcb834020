//! `render --trace-region --tree-jsonl`: every pixel's tree, streamed in image order with
//! memory for one chunk of pixels, the same file for any thread count.

mod support;

use std::process::Command;

use support::{root, scratch, whitted};

use whitted::output::json::stream_trees;
use whitted::output::json::to_json_lines;
use whitted::stages::sampling::Sampling;
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Tracer};

#[test]
fn the_stream_is_the_trees_in_image_order_for_any_thread_count() {
    let scene = scene::load(&root().join("scenes/glass-cube.json"))
        .unwrap()
        .with_size(40, 30);
    let tracer = Tracer::new(&scene).with_sampling(Sampling::Grid(2));
    let region = (3, 5, 36, 17);
    let pixels: Vec<(u32, u32)> = (5..=17)
        .flat_map(|y| (3..=36).map(move |x| (x, y)))
        .collect();
    let expected = to_json_lines(&trace_pixels(&tracer, &pixels)).unwrap();
    for threads in [1, 2, 7] {
        let mut out = Vec::new();
        stream_trees(&tracer, region, 20_000, Some(threads), &mut out).unwrap();
        assert!(
            out == expected.as_bytes(),
            "{threads} threads: the stream differs from the trees traced one by one"
        );
    }
    // A tree over the limit stops the stream with an error naming the pixel.
    let mut out = Vec::new();
    let error = stream_trees(&tracer, region, 5, Some(2), &mut out).unwrap_err();
    assert!(error.to_string().contains("--max-tree-nodes"), "{error}");
}

#[test]
fn the_command_writes_the_same_file_for_any_thread_count() {
    let dir = scratch("threads");
    let mut files = Vec::new();
    for threads in ["1", "2", "7"] {
        let path = dir.join(format!("t{threads}.jsonl"));
        let out = whitted(&[
            "render",
            "-q",
            "scenes/shadows.json",
            "--width",
            "64",
            "--height",
            "48",
            "-o",
            dir.join("s.png").to_str().unwrap(),
            "--trace-region",
            "0,0,63,47",
            "--tree-jsonl",
            path.to_str().unwrap(),
            "--threads",
            threads,
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        files.push(std::fs::read(&path).unwrap());
    }
    assert_eq!(files[0].iter().filter(|&&b| b == b'\n').count(), 64 * 48);
    assert!(files[0] == files[1] && files[1] == files[2]);
    std::fs::remove_dir_all(dir).unwrap();
}

/// The peak resident memory of a `whitted` run, in kB, read from `/proc` while it runs
/// (`VmHWM` is the high-water mark, so the last reading is the peak but for the last few
/// milliseconds).
#[cfg(target_os = "linux")]
fn peak_kb(args: &[&str]) -> u64 {
    let mut child = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let status = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(text) = std::fs::read_to_string(&status) {
            for line in text.lines().filter(|l| l.starts_with("VmHWM:")) {
                let kb = line.split_whitespace().nth(1).and_then(|n| n.parse().ok());
                peak = peak.max(kb.unwrap_or(0));
            }
        }
        if let Some(exit) = child.try_wait().unwrap() {
            assert!(exit.success());
            return peak;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

#[cfg(target_os = "linux")]
#[test]
fn a_large_region_takes_little_more_memory_than_the_render() {
    // 300 × 300 pixels of whitted-1980: some 250 MB of trees as JSON, written to
    // /dev/null. Kept in memory whole, they took more than that.
    let dir = scratch("memory");
    let png = dir.join("w.png");
    let size = ["--width", "300", "--height", "300"];
    let mut plain = vec![
        "render",
        "scenes/whitted-1980.json",
        "-o",
        png.to_str().unwrap(),
    ];
    plain.extend(size);
    let mut region = plain.clone();
    region.extend(["--trace-region", "0,0,299,299", "--tree-jsonl", "/dev/null"]);
    let (plain, region) = (peak_kb(&plain), peak_kb(&region));
    assert!(plain > 0 && region > 0, "no reading of /proc");
    assert!(
        region < plain + 100_000,
        "the region took {region} kB at its peak, the render alone {plain} kB"
    );
    std::fs::remove_dir_all(dir).unwrap();
}
