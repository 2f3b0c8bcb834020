//! `whitted cost`: the report's numbers are what independent renders give, every output is
//! written (and only then), and bad input is an error, not a half-written folder.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use support::{root, scratch, whitted_within};

use whitted::ground::math::Color;
use whitted::record::recorder::NoRecorder;
use whitted::record::stats::Stats;
use whitted::stages::choice::KernelChoice;
use whitted::stages::sampling::Sampling;
use whitted::teach::cost::{self, Axis, CostOptions, Settings};
use whitted::tracer::render::{render, RenderOptions};
use whitted::{scene, Scene, Tracer};

fn small_scene() -> Scene {
    scene::load(&root().join("scenes/whitted-1980.json"))
        .unwrap()
        .with_size(24, 18)
}

fn picture(scene: &Scene, settings: &Settings) -> Vec<Color> {
    let mut scene = scene.clone();
    scene.max_depth = settings.max_depth;
    scene.min_weight = settings.min_weight;
    let tracer = Tracer::new(&scene)
        .with_kernels(settings.kernels)
        .with_sampling(settings.sampling);
    render::<NoRecorder>(&tracer, RenderOptions::default())
        .unwrap()
        .0
        .pixels
}

#[test]
fn the_report_agrees_with_independent_renders() {
    let scene = small_scene();
    let base = Settings {
        max_depth: scene.max_depth,
        min_weight: scene.min_weight,
        sampling: Sampling::Grid(1),
        kernels: KernelChoice::Robust,
        accel: whitted::search::AccelChoice::Bvh,
    };
    let adaptive = Sampling::Adaptive {
        threshold: 0.02,
        depth: 2,
    };
    let load = || Ok(small_scene());
    let options = CostOptions {
        runs: cost::RunPlan::exactly(2),
        quick: true,
        threads: 2,
        progress: false,
    };
    let run = cost::run_cost(&scene, base, adaptive, &load, options).unwrap();
    let report = &run.report;
    assert_eq!(report.settings.len(), 6 + 4 + 4 + 2 + 2 + 3);
    // The accel axis changes the time only: the same rays and error as the scene's own.
    let accel: Vec<_> = report
        .settings
        .iter()
        .filter(|m| m.setting.axis == Axis::Accel)
        .collect();
    assert_eq!(accel.len(), 3);
    for m in &accel {
        assert_eq!((m.rays, m.error.rmse), (accel[0].rays, accel[0].error.rmse));
        assert_eq!(m.own_max_difference, 0.0);
    }
    assert_eq!(report.references.len(), 2);

    // The reference, rendered here on its own, at the documented settings.
    let reference = Settings {
        max_depth: cost::REFERENCE_MAX_DEPTH,
        min_weight: 0.0,
        sampling: Sampling::Grid(cost::REFERENCE_SAMPLES),
        kernels: KernelChoice::Robust,
        accel: whitted::search::AccelChoice::Bvh,
    };
    assert_eq!(report.references[0].settings, reference);
    let reference_picture = picture(&scene, &reference);
    assert_eq!(run.references[0].pixels, reference_picture);
    let reference_at_one_sample = picture(
        &scene,
        &Settings {
            sampling: Sampling::Grid(1),
            ..reference
        },
    );

    for m in &report.settings {
        let mine = picture(&scene, &m.setting.settings);
        let against = if m.setting.axis == Axis::Samples {
            &reference_picture
        } else {
            &reference_at_one_sample
        };
        // RMSE, max and the share over 1/255, computed here the long way round.
        let mut squares = 0.0;
        let mut max: f64 = 0.0;
        let mut over = 0;
        for (a, b) in mine.iter().zip(against) {
            let mut pixel_max: f64 = 0.0;
            for c in 0..3 {
                let d = (a[c].clamp(0.0, 1.0) - b[c].clamp(0.0, 1.0)).abs();
                squares += d * d;
                pixel_max = pixel_max.max(d);
            }
            max = max.max(pixel_max);
            if pixel_max * 255.0 > 1.0 {
                over += 1;
            }
        }
        let n = mine.len() as f64;
        let rmse = (squares / (3.0 * n)).sqrt();
        let label = format!("{} {}", m.setting.axis.name(), m.setting.label);
        assert!(
            (m.error.rmse - rmse).abs() <= 1e-12 * rmse.max(1e-300),
            "{label}"
        );
        assert_eq!(m.error.max_difference, max, "{label}");
        assert_eq!(m.error.share_over_one_step, f64::from(over) / n, "{label}");
        match m.error.psnr_db {
            Some(psnr) => assert!((psnr - 20.0 * (1.0 / rmse).log10()).abs() < 1e-9),
            None => assert_eq!(rmse, 0.0),
        }
        assert_eq!(m.within_one_step, f64::from(over) <= 0.01 * n, "{label}");
        // Ray counts: a fresh render with statistics.
        let mut counted = scene.clone();
        counted.max_depth = m.setting.settings.max_depth;
        counted.min_weight = m.setting.settings.min_weight;
        let tracer = Tracer::new(&counted)
            .with_kernels(m.setting.settings.kernels)
            .with_sampling(m.setting.settings.sampling)
            .with_accel(m.setting.settings.accel);
        let (_, stats) = render::<Stats>(&tracer, RenderOptions::default()).unwrap();
        assert_eq!(m.rays, stats.rays, "{label}");
        assert_eq!(m.terminated, stats.terminated, "{label}");
        // The cost per pixel: the counts over the picture's pixels.
        let pixels = f64::from(scene.camera.width * scene.camera.height);
        assert_eq!(
            m.rays_per_pixel,
            stats.rays.total() as f64 / pixels,
            "{label}"
        );
        assert_eq!(m.intersection_tests, stats.intersection_tests, "{label}");
        assert_eq!(
            m.tests_per_pixel,
            stats.intersection_tests as f64 / pixels,
            "{label}"
        );
        assert!(
            m.tests_per_pixel >= m.rays_per_pixel,
            "{label}: a test per ray at least"
        );
        // Timings: the runs asked for, all finite; two runs give no 95% interval.
        assert_eq!(m.trace_s.runs, 2);
        assert!(m.trace_s.min <= m.trace_s.median && m.trace_s.median <= m.trace_s.max);
        assert_eq!(m.trace_s.interval, [m.trace_s.min, m.trace_s.max]);
        assert!(m.trace_s.confidence < 0.95 && !m.spread_within_target);
        assert!(m.whole_s.median >= m.trace_s.min && m.whole_s.max.is_finite());
    }

    // At most one cheapest setting per axis, within 1/255 and with the fewest rays of those.
    for axis in Axis::ALL {
        let rows: Vec<_> = report
            .settings
            .iter()
            .filter(|m| m.setting.axis == axis)
            .collect();
        let cheapest: Vec<_> = rows.iter().filter(|m| m.cheapest).collect();
        assert!(cheapest.len() <= 1);
        let within: Vec<_> = rows.iter().filter(|m| m.within_one_step).collect();
        assert_eq!(cheapest.len(), usize::from(!within.is_empty()), "{axis:?}");
        if let Some(c) = cheapest.first() {
            assert!(within.iter().all(|m| m.rays.total() >= c.rays.total()));
            // Between as many rays, the fewest tests: the BVH on the accel axis.
            assert!(within
                .iter()
                .all(|m| m.rays.total() > c.rays.total()
                    || m.intersection_tests >= c.intersection_tests));
        }
        if axis == Axis::Accel {
            let c = cheapest[0];
            assert_eq!(c.setting.label, "bvh");
            assert!(rows.iter().all(|m| m.rays == c.rays));
        }
    }
    // Fewer rays at a shallower depth; the deepest setting is the closest.
    let depth: Vec<_> = report
        .settings
        .iter()
        .filter(|m| m.setting.axis == Axis::MaxDepth)
        .collect();
    assert!(depth
        .windows(2)
        .all(|w| w[0].rays.total() <= w[1].rays.total()));
    // A deeper setting traces a superset of a shallower one's rays: on the rays and tests
    // panels it is never drawn further left (cheaper), whatever the times.
    for cost in [cost::Cost::Rays, cost::Cost::Tests] {
        let xs: Vec<f64> = depth
            .iter()
            .map(|m| cost::panel_point(m, cost).0 .0)
            .collect();
        assert!(xs.windows(2).all(|w| w[0] <= w[1]), "{cost:?}: {xs:?}");
        assert!(xs[0] < xs[xs.len() - 1], "{cost:?}: {xs:?}");
    }
    assert!(depth[0].error.rmse > depth[depth.len() - 1].error.rmse);
    assert_eq!(run.heat_maps.len(), 5, "the accel axis has no heat map");
    // f32 kernels really run (the picture changes) and stay within single precision here.
    let f32_row = report
        .settings
        .iter()
        .find(|m| m.setting.axis == Axis::Precision && m.setting.label == "f32")
        .unwrap();
    assert_eq!(f32_row.setting.settings.kernels, KernelChoice::RobustF32);
    assert!(
        f32_row.own_max_difference > 0.0 && f32_row.own_max_difference < 1e-3,
        "{}",
        f32_row.own_max_difference
    );
}

/// The fields of one CSV line (RFC 4180: a field between double quotes may hold commas, and
/// a doubled quote stands for one).
fn csv_fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => fields.last_mut().unwrap().push(c),
        }
    }
    fields
}

#[test]
fn the_command_writes_every_output_without_nan() {
    let dir = scratch("outputs");
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args([
            "cost",
            "scenes/whitted-1980.json",
            "--quick",
            "--width",
            "32",
            "--height",
            "24",
            "-q",
            "--repeat",
            "1",
            "--out",
        ])
        .arg(&dir)
        .current_dir(root())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // No progress bar when stderr is not a terminal.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for axis in ["max_depth", "min_weight", "samples", "kernels", "precision"] {
        assert!(
            stdout.lines().any(|l| l == axis),
            "no {axis} block:\n{stdout}"
        );
        let heat = image::open(dir.join(format!("heat-{axis}.png")))
            .unwrap()
            .to_rgb8();
        // The map, with its colour scale to the right (taller than the map here).
        assert_eq!(heat.dimensions(), cost::with_scale_size(32, 24));
        assert!(heat.width() > 32 && heat.height() > 24);
    }
    assert!(stdout.contains("on 1 thread(s), 1 run(s) of each setting"));
    let json = std::fs::read_to_string(dir.join("cost.json")).unwrap();
    let csv = std::fs::read_to_string(dir.join("cost.csv")).unwrap();
    let svg = std::fs::read_to_string(dir.join("cost.svg")).unwrap();
    for (name, text) in [
        ("json", &json),
        ("csv", &csv),
        ("svg", &svg),
        ("table", &stdout.to_string()),
    ] {
        let lower = text.to_lowercase();
        assert!(
            !lower.contains("nan") && !lower.contains("inf "),
            "{name} has NaN or inf"
        );
    }
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(report["schema"], 2);
    // Timed on one thread unless asked for more.
    assert_eq!(report["threads"], 1);
    let settings = report["settings"].as_array().unwrap();
    assert_eq!(csv.lines().count(), settings.len() + 1);
    // Every row has the header's columns, the label `adaptive(0.02, 2)` quoted as one.
    let header = csv_fields(csv.lines().next().unwrap());
    for (line, m) in csv.lines().skip(1).zip(settings) {
        let fields = csv_fields(line);
        assert_eq!(fields.len(), header.len(), "{line}");
        assert_eq!(fields[1], m["label"].as_str().unwrap(), "{line}");
    }
    assert!(settings.iter().any(|m| m["label"] == "adaptive(0.02, 2)"));
    // Identical pictures have no PSNR: null in JSON, "identical" in the table.
    for m in settings {
        assert_eq!(m["error"]["psnr_db"].is_null(), m["error"]["rmse"] == 0.0);
    }
    assert!(svg.starts_with("<svg") && svg.contains("Pareto") && svg.contains("</svg>"));
    // Nothing but the outputs: no temporaries left behind.
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "cost.csv",
            "cost.json",
            "cost.svg",
            "heat-kernels.png",
            "heat-max_depth.png",
            "heat-min_weight.png",
            "heat-precision.png",
            "heat-samples.png"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_setting_runs_until_its_spread_is_small_or_its_budget_is_spent() {
    let dir = scratch("budget");
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args([
            "cost",
            "scenes/whitted-1980.json",
            "--quick",
            "--width",
            "16",
            "--height",
            "12",
            "--max-runs",
            "8",
            "--out",
        ])
        .arg(&dir)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("on 1 thread(s), each setting run 6 to 8 times, until ± ≤ 5%"),
        "{stdout}"
    );
    let json = std::fs::read_to_string(dir.join("cost.json")).unwrap();
    let report: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(report["threads"], 1);
    #[cfg(target_os = "linux")]
    assert_eq!(report["clock"], "thread_cpu");
    assert_eq!(report["runs"]["least"], 6);
    assert_eq!(report["runs"]["most"], 8);
    for m in report["settings"].as_array().unwrap() {
        let t = &m["trace_s"];
        let runs = t["runs"].as_u64().unwrap();
        let spread = (t["interval"][1].as_f64().unwrap() - t["interval"][0].as_f64().unwrap())
            / (2.0 * t["median"].as_f64().unwrap());
        let within = m["spread_within_target"].as_bool().unwrap();
        assert!((6..=8).contains(&runs), "{m}");
        assert!(t["confidence"].as_f64().unwrap() >= 0.95, "{m}");
        // Stopped early only when steady; not steady only at the budget.
        assert_eq!(within, spread <= 0.05, "{m}");
        assert!(within || runs == 8, "{m}");
        // The table's row says so: `!` after its ± when the spread is not small.
        let label = m["label"].as_str().unwrap();
        let axis = m["axis"].as_str().unwrap();
        let block: Vec<&str> = stdout
            .lines()
            .skip_while(|l| *l != axis)
            .skip(2)
            .take_while(|l| l.starts_with(' ') || l.starts_with('*'))
            .collect();
        let row = block
            .iter()
            .find(|l| l[2..].starts_with(&format!("{label} ")))
            .unwrap_or_else(|| panic!("no row {label} in {block:?}"));
        assert_eq!(row.contains("%!"), !within, "{row}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_missing_output_folder_is_made_with_its_parents() {
    let dir = scratch("made");
    let nested = dir.join("not").join("there").join("yet");
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args([
            "cost",
            "scenes/whitted-1980.json",
            "--quick",
            "--width",
            "16",
            "--height",
            "12",
            "--repeat",
            "1",
            "--out",
        ])
        .arg(&nested)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["cost.json", "cost.csv", "cost.svg", "heat-samples.png"] {
        assert!(nested.join(name).is_file(), "no {name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_that_is_a_file_or_a_bad_scene_is_an_error_that_writes_nothing() {
    let dir = scratch("errors");
    let missing = dir.join("no-such-folder");
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_whitted"))
            .args(args)
            .current_dir(root())
            .output()
            .unwrap()
    };
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    for (out_dir, in_the_way) in [
        (file.clone(), "it is a file"),
        (file.join("below"), "a-file is a file"),
    ] {
        let out = run(&[
            "cost",
            "scenes/whitted-1980.json",
            "--quick",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains("a-file") && stderr.contains(in_the_way),
            "{stderr}"
        );
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");

    // A bad scene is found before the missing folder is made.
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"camera\": 3}").unwrap();
    let out = run(&[
        "cost",
        bad.to_str().unwrap(),
        "--out",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.json:1:"));
    assert!(!missing.exists());
    let out = run(&[
        "cost",
        "scenes/whitted-1980.json",
        "--repeat",
        "0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert_eq!(left.len(), 2, "only the file and the bad scene themselves");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_lesson_heat_maps_are_what_the_lesson_command_makes_today() {
    // lessons/11-accuracy-and-cost.md shows `whitted cost scenes/whitted-1980.json --quick`;
    // its heat maps are committed under lessons/images/. They do not depend on timing.
    let path = root().join("scenes/whitted-1980.json");
    let loaded = scene::load(&path).unwrap();
    let (w, h) = cost::quick_size(loaded.camera.width, loaded.camera.height);
    let scene = loaded.with_size(w, h);
    let base = Settings {
        max_depth: scene.max_depth,
        min_weight: scene.min_weight,
        sampling: Sampling::Grid(1),
        kernels: KernelChoice::Robust,
        accel: whitted::search::AccelChoice::Bvh,
    };
    let adaptive = Sampling::Adaptive {
        threshold: whitted::stages::sampling::DEFAULT_ADAPTIVE_THRESHOLD,
        depth: whitted::stages::sampling::DEFAULT_ADAPTIVE_DEPTH,
    };
    let load = || Ok(scene.clone());
    let options = CostOptions {
        runs: cost::RunPlan::exactly(1),
        quick: true,
        threads: 1,
        progress: false,
    };
    let run = cost::run_cost(&scene, base, adaptive, &load, options).unwrap();
    for (map, picture) in run.report.heat_maps.iter().zip(&run.heat_maps) {
        let committed = root().join(format!("lessons/images/cost-{}", map.file));
        let committed = image::open(&committed)
            .unwrap_or_else(|e| panic!("{}: {e}", committed.display()))
            .to_rgb8();
        let fresh = whitted::output::png::to_rgb8(&cost::with_colour_scale(picture), false);
        assert!(
            committed.as_raw() == &fresh,
            "lessons/images/cost-{} is stale: re-run the lesson's command and copy it",
            map.file
        );
    }
    // The lesson's plot was made by the same command on some day, with that day's times:
    // its rays and tests panels (the right two thirds of the rows) do not depend on them,
    // and hold the same texts at the same places as the plot of this run's counts.
    let committed = std::fs::read_to_string(root().join("lessons/images/cost-whitted-1980.svg"))
        .expect("the lesson's plot");
    let fresh = cost::plot_svg(&run.report).unwrap();
    let (width, height, _) = text_boxes(&fresh);
    let counted = |svg: &str| -> Vec<(String, i64, i64)> {
        let (_, _, boxes) = text_boxes(svg);
        let mut texts: Vec<(String, i64, i64)> = boxes
            .into_iter()
            .filter(|b| b.x0 >= width / 3.0 && b.y1 < height - 190.0)
            .map(|b| (b.text, b.x0.round() as i64, b.y0.round() as i64))
            .collect();
        texts.sort();
        texts
    };
    let (ours, theirs) = (counted(&fresh), counted(&committed));
    assert!(ours.len() > 100, "{}", ours.len());
    assert!(ours.iter().any(|t| t.0 == "accel: tests"));
    assert_eq!(
        ours, theirs,
        "lessons/images/cost-whitted-1980.svg is stale: re-run the lesson's command and copy cost.svg"
    );
    assert_eq!(text_boxes(&committed).0, width);
    let problems = text_problems(&committed);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// `*` and `?` of a `.gitignore` pattern: any run of characters but `/`, and one of them.
fn glob_matches(pattern: &[u8], name: &[u8]) -> bool {
    match (pattern.first(), name.first()) {
        (None, None) => true,
        (Some(b'*'), _) => {
            glob_matches(&pattern[1..], name)
                || (name.first().is_some_and(|&c| c != b'/') && glob_matches(pattern, &name[1..]))
        }
        (Some(b'?'), Some(&c)) => c != b'/' && glob_matches(&pattern[1..], &name[1..]),
        (Some(p), Some(c)) => p == c && glob_matches(&pattern[1..], &name[1..]),
        _ => false,
    }
}

/// Whether git ignores `path` (relative to the repository, `/`-separated) under these
/// `.gitignore` lines: the last pattern that matches the path or a folder above it decides.
fn git_ignores(gitignore: &str, path: &str) -> bool {
    let parts: Vec<&str> = path.split('/').collect();
    let mut ignored = false;
    for line in gitignore.lines().map(str::trim) {
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (negated, line) = line
            .strip_prefix('!')
            .map_or((false, line), |rest| (true, rest));
        let (folders_only, line) = line
            .strip_suffix('/')
            .map_or((false, line), |rest| (true, rest));
        let anchored = line.contains('/');
        let pattern = line.trim_start_matches('/').as_bytes();
        // The path itself (a file) and each folder above it.
        let hit = (1..=parts.len()).any(|n| {
            let is_folder = n < parts.len();
            if folders_only && !is_folder {
                return false;
            }
            if anchored {
                glob_matches(pattern, parts[..n].join("/").as_bytes())
            } else {
                glob_matches(pattern, parts[n - 1].as_bytes())
            }
        });
        if hit {
            ignored = !negated;
        }
    }
    ignored
}

#[test]
fn the_gitignore_check_reads_patterns_as_git_does() {
    let rules = "/target\n*.snap.new\n/*.png\n!/keep.png\ndocs/\n";
    assert!(git_ignores(rules, "target/debug/whitted"));
    assert!(git_ignores(rules, "tests/snapshots/a.snap.new"));
    assert!(git_ignores(rules, "x.png"));
    assert!(!git_ignores(rules, "keep.png"));
    assert!(!git_ignores(rules, "lessons/images/x.png"));
    assert!(git_ignores(rules, "a/docs/b.md"));
    assert!(!git_ignores(rules, "docs"));
    assert!(!git_ignores(rules, "cost.csv"));
}

/// Every file under `dir`, relative to it, `/`-separated.
fn files_under(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path);
            } else {
                let relative = path.strip_prefix(dir).unwrap();
                let parts: Vec<_> = relative.iter().map(|p| p.to_string_lossy()).collect();
                found.push(parts.join("/"));
            }
        }
    }
    found.sort();
    found
}

#[test]
fn every_file_the_readme_commands_write_is_ignored_by_git() {
    // The README's commands, run from an empty folder as if it were the repository's: the
    // scenes they name are given by their full path, `cost` times each setting once.
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let gitignore = std::fs::read_to_string(root().join(".gitignore")).unwrap();
    let mut commands: Vec<String> = Vec::new();
    let mut in_block = false;
    for line in readme.lines() {
        if line.starts_with("```") {
            in_block = !in_block;
        } else if in_block {
            let line = line.trim_start_matches("$ ");
            if let Some(args) = line
                .strip_prefix("cargo run --release -- ")
                .or_else(|| line.strip_prefix("whitted "))
            {
                commands.push(args.to_string());
            }
        }
    }
    for span in readme.split('`').skip(1).step_by(2) {
        if let Some(args) = span.strip_prefix("whitted ") {
            commands.push(args.to_string());
        }
    }
    assert!(commands.len() >= 12, "{commands:?}");
    let dir = scratch("readme");
    let mut succeeded = 0;
    for command in &commands {
        let mut args: Vec<String> = command
            .split_whitespace()
            .map(|a| {
                if root().join(a).is_file() {
                    root().join(a).display().to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        // `serve` writes nothing and runs until it is stopped; tests/serve.rs covers it.
        if args[0] == "serve" {
            continue;
        }
        if args[0] == "cost" {
            args.extend(["--repeat".to_string(), "1".to_string()]);
        }
        let out = whitted_within(&dir, &args, Duration::from_secs(300));
        succeeded += usize::from(out.status.success());
    }
    let written = files_under(&dir);
    assert!(succeeded >= 10, "{succeeded} of {} ran", commands.len());
    for expected in [
        "cost.csv",
        "cost.svg",
        "heat-samples.png",
        "tree.json",
        "s.png",
    ] {
        assert!(written.iter().any(|w| w == expected), "{written:?}");
    }
    let tracked: Vec<&String> = written
        .iter()
        .filter(|w| !git_ignores(&gitignore, w))
        .collect();
    assert!(
        tracked.is_empty(),
        "the README's commands write files .gitignore does not cover: {tracked:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A text's box in an SVG, estimated on the generous side from its position, font size,
/// anchor and characters (the font is whatever the viewer has): 0.9 of the size per capital,
/// `m` or `w`, 0.6 per other character; 0.95 above the baseline and 0.25 below it.
#[derive(Debug)]
struct TextBox {
    text: String,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

/// The SVG's width, height and the box of every text in it.
fn text_boxes(svg: &str) -> (f64, f64, Vec<TextBox>) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let root = doc.root_element();
    let number = |node: roxmltree::Node, name: &str| -> f64 {
        node.attribute(name)
            .unwrap_or_else(|| panic!("<{}> without {name}", node.tag_name().name()))
            .parse()
            .unwrap()
    };
    let (width, height) = (number(root, "width"), number(root, "height"));
    let mut boxes = Vec::new();
    for node in doc.descendants().filter(|n| n.has_tag_name("text")) {
        let text: String = node
            .children()
            .filter_map(|n| n.text())
            .collect::<String>()
            .trim()
            .to_string();
        if text.is_empty() {
            continue;
        }
        let (x, y, size) = (
            number(node, "x"),
            number(node, "y"),
            number(node, "font-size"),
        );
        let ems: f64 = text
            .chars()
            .map(|c| {
                if c.is_uppercase() || "mwMW%@".contains(c) {
                    0.9
                } else {
                    0.6
                }
            })
            .sum();
        let w = ems * size;
        let left = match node.attribute("text-anchor").unwrap_or("start") {
            "start" => x,
            "middle" => x - w / 2.0,
            "end" => x - w,
            other => panic!("text-anchor {other}"),
        };
        // dy moves the baseline: em is the font size, ex taken as half of it.
        let dy = node.attribute("dy").map_or(0.0, |dy| {
            if let Some(em) = dy.strip_suffix("em") {
                em.parse::<f64>().unwrap() * size
            } else if let Some(ex) = dy.strip_suffix("ex") {
                ex.parse::<f64>().unwrap() * size / 2.0
            } else {
                dy.parse().unwrap()
            }
        });
        let baseline = y + dy;
        let mut corners = [
            (left, baseline - 0.95 * size),
            (left + w, baseline - 0.95 * size),
            (left, baseline + 0.25 * size),
            (left + w, baseline + 0.25 * size),
        ];
        if let Some(rotate) = node.attribute("transform") {
            let inside = rotate
                .strip_prefix("rotate(")
                .and_then(|r| r.strip_suffix(')'))
                .unwrap_or_else(|| panic!("transform {rotate}"));
            let v: Vec<f64> = inside
                .split(',')
                .map(|p| p.trim().parse().unwrap())
                .collect();
            let (angle, cx, cy) = (v[0].to_radians(), v[1], v[2]);
            for c in &mut corners {
                let (dx, dy) = (c.0 - cx, c.1 - cy);
                *c = (
                    cx + dx * angle.cos() - dy * angle.sin(),
                    cy + dx * angle.sin() + dy * angle.cos(),
                );
            }
        }
        let xs = corners.map(|c| c.0);
        let ys = corners.map(|c| c.1);
        boxes.push(TextBox {
            text,
            x0: xs.iter().copied().fold(f64::INFINITY, f64::min),
            y0: ys.iter().copied().fold(f64::INFINITY, f64::min),
            x1: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            y1: ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        });
    }
    (width, height, boxes)
}

/// The problems of an SVG's texts: pairs that overlap, texts that run outside it.
fn text_problems(svg: &str) -> Vec<String> {
    let (width, height, boxes) = text_boxes(svg);
    let mut problems = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        if a.x0 < 0.0 || a.y0 < 0.0 || a.x1 > width || a.y1 > height {
            problems.push(format!("{a:?} runs outside {width}×{height}"));
        }
        for b in &boxes[i + 1..] {
            if a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1 {
                problems.push(format!("{a:?} overlaps {b:?}"));
            }
        }
    }
    problems
}

#[test]
fn the_text_check_sees_overlaps_and_overflows() {
    let svg = |texts: &str| format!(r#"<svg width="200" height="100">{texts}</svg>"#);
    let clear = svg(concat!(
        r#"<text x="10" y="10" dy="0.76em" font-size="10">left</text>"#,
        r#"<text x="190" y="50" text-anchor="end" dy="0.5ex" font-size="10">right</text>"#,
        r#"<text x="12" y="60" text-anchor="middle" font-size="10" transform="rotate(270, 12, 60)">RMSE</text>"#,
    ));
    assert_eq!(text_problems(&clear), Vec::<String>::new());
    // "left" is 24 pixels wide: a text starting 20 pixels on overlaps it.
    let overlapping = svg(concat!(
        r#"<text x="10" y="10" dy="0.76em" font-size="10">left</text>"#,
        r#"<text x="30" y="12" dy="0.76em" font-size="10">on top</text>"#,
    ));
    assert_eq!(text_problems(&overlapping).len(), 1);
    // Ending 6 pixels past the right edge, and a rotated text over the top.
    let outside = svg(concat!(
        r#"<text x="176" y="50" font-size="10">wider</text>"#,
        r#"<text x="50" y="10" text-anchor="middle" font-size="10" transform="rotate(270, 50, 10)">RMSE</text>"#,
    ));
    assert_eq!(
        text_problems(&outside).len(),
        2,
        "{:?}",
        text_problems(&outside)
    );
}

/// Runs `cost --quick` on `scene` (timing each setting once) into a fresh folder.
fn quick_cost(scene: &str, name: &str) -> PathBuf {
    let dir = scratch(name);
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(["cost", scene, "--quick", "--repeat", "1", "--out"])
        .arg(&dir)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

#[test]
fn the_plot_texts_neither_overlap_nor_run_outside() {
    // The lesson's scene, and the far one whose kernels panel once stacked its RMSE labels.
    for (scene, name) in [
        ("scenes/whitted-1980.json", "plot-near"),
        ("scenes/lessons/11-far-away.json", "plot-far"),
    ] {
        let dir = quick_cost(scene, name);
        let svg = std::fs::read_to_string(dir.join("cost.svg")).unwrap();
        let (_, _, boxes) = text_boxes(&svg);
        // Every setting is labelled on each of its three panels, every axis (accel too)
        // has its row of time, rays and tests, and the notes are there.
        let count = |text: &str| boxes.iter().filter(|b| b.text == text).count();
        assert_eq!(count("adaptive(0.02, 2)"), 3);
        assert_eq!(count("bvh"), 3);
        for axis in Axis::ALL {
            for cost in ["time", "rays", "tests"] {
                assert_eq!(
                    count(&format!("{}: {cost}", axis.name())),
                    1,
                    "{axis:?} {cost}"
                );
            }
        }
        assert!(boxes.iter().any(|b| b.text.contains("Pareto")));
        assert!(boxes.len() > 60, "{}", boxes.len());
        let problems = text_problems(&svg);
        assert!(problems.is_empty(), "{scene}:\n{}", problems.join("\n"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_plot_finds_room_for_labels_at_one_spot_and_at_the_edge() {
    // Timings chosen to crowd the labels: every setting of an axis at one time (their
    // points on top of each other where the errors are equal), except the last, which is
    // the slowest, so that its label starts at the right edge; and a long scene path.
    let scene = small_scene();
    let base = Settings {
        max_depth: scene.max_depth,
        min_weight: scene.min_weight,
        sampling: Sampling::Grid(1),
        kernels: KernelChoice::Robust,
        accel: whitted::search::AccelChoice::Bvh,
    };
    let adaptive = Sampling::Adaptive {
        threshold: 0.02,
        depth: 2,
    };
    let load = || Ok(small_scene());
    let options = CostOptions {
        runs: cost::RunPlan::exactly(1),
        quick: false,
        threads: 1,
        progress: false,
    };
    let mut report = cost::run_cost(&scene, base, adaptive, &load, options)
        .unwrap()
        .report;
    report.scene = format!("{}/scene.json", "/a/very/long/folder".repeat(12));
    for axis in Axis::ALL {
        let n = report.rows(axis).len();
        let mut i = 0;
        for m in report
            .settings
            .iter_mut()
            .filter(|m| m.setting.axis == axis)
        {
            i += 1;
            m.trace_s.median = if i == n { 0.02 } else { 0.01 };
            m.trace_s.interval = [0.9 * m.trace_s.median, 1.2 * m.trace_s.median];
            if axis == Axis::MaxDepth {
                m.error.rmse = 1e-3;
            }
        }
    }
    let svg = cost::plot_svg(&report).unwrap();
    let problems = text_problems(&svg);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    let (_, _, boxes) = text_boxes(&svg);
    assert!(boxes
        .iter()
        .any(|b| b.text.contains("…") && b.text.contains("scene.json")));
    let labels = boxes
        .iter()
        .filter(|b| report.settings.iter().any(|m| m.setting.label == b.text))
        .count();
    assert!(labels >= 3 * report.settings.len(), "{labels} labels");
}
