//! The scene loader under fire: thousands of broken variants of the shipped scenes (bytes
//! flipped, tokens deleted or duplicated, numbers swapped or replaced by huge, negative,
//! tiny or non-numbers) must each load or fail with an error, never panic; every scene
//! that loads renders a few pixels, with the robust and with the naive kernels, and their
//! ray trees, without a NaN or an infinity. The hard scenes (`scenes/hard/`) are mutated
//! too.
//!
//! Deterministic: proptest runs from a fixed seed. The same loader is also a cargo-fuzz
//! target, `tests/fuzz` (see its README), for open-ended runs on a nightly toolchain.

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use whitted::ground::math::is_finite3;
use whitted::record::raytree::RayNode;
use whitted::stages::choice::KernelChoice;
use whitted::{Error, NoRecorder, Tracer};

/// The scenes mutated: every shipped one, the hard cases' included.
fn shipped() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths = Vec::new();
    for dir in ["scenes", "scenes/lessons", "scenes/hard"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "json") {
                paths.push(path);
            }
        }
    }
    paths.sort();
    assert!(paths.len() >= 10, "the shipped scenes are found");
    paths
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect()
}

/// Values that probe every limit a number can break.
const NASTY: &[&str] = &[
    "1e999",
    "-1e999",
    "1e308",
    "-1e308",
    "1e101",
    "1e100",
    "1e30",
    "-1e30",
    "1e6",
    "100",
    "1e-30",
    "1e-320",
    "-0",
    "0",
    "-1",
    "0.5",
    "2",
    "180",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "-2147483649",
    "1e20",
    "NaN",
    "Infinity",
    "null",
    "true",
    "\"\"",
    "[]",
    "{}",
    "[0, 0, 0]",
    "[1e300, 0, 0]",
    "[[0, 0, 0], [0, 0, 0], [0, 0, 0]]",
    "\"a\"",
    "1.0000000000000002",
    "5e-324",
];

/// The text's tokens: strings, numbers and literals, and each punctuation mark.
fn tokens(text: &str) -> Vec<std::ops::Range<usize>> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let start = i;
        match bytes[i] {
            b' ' | b'\n' | b'\r' | b'\t' => {
                i += 1;
                continue;
            }
            b'{' | b'}' | b'[' | b']' | b':' | b',' => i += 1,
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                i = (i + 1).min(bytes.len());
            }
            _ => {
                while i < bytes.len() && !b" \n\r\t{}[]:,\"".contains(&bytes[i]) {
                    i += 1;
                }
            }
        }
        out.push(start..i);
    }
    out
}

fn is_number(token: &str) -> bool {
    token.parse::<f64>().is_ok()
}

/// One change to a scene's text; the numbers pick positions and values modulo what exists.
#[derive(Clone, Debug)]
enum Mutation {
    FlipByte(usize, u8),
    DeleteToken(usize),
    DuplicateToken(usize),
    SwapNumbers(usize, usize),
    NastyNumber(usize, usize),
    NastyValue(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Weighted towards changes that keep the JSON well formed, so that many scenes still
    // load and reach the tracer.
    prop_oneof![
        1 => (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Mutation::FlipByte(a, b)),
        1 => any::<usize>().prop_map(Mutation::DeleteToken),
        1 => any::<usize>().prop_map(Mutation::DuplicateToken),
        4 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapNumbers(a, b)),
        4 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::NastyNumber(a, b)),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::NastyValue(a, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn replace(text: &str, range: std::ops::Range<usize>, with: &str) -> String {
    format!("{}{with}{}", &text[..range.start], &text[range.end..])
}

fn apply(text: &str, m: &Mutation) -> Vec<u8> {
    let toks = tokens(text);
    let numbers: Vec<_> = toks
        .iter()
        .filter(|r| is_number(&text[(*r).clone()]))
        .cloned()
        .collect();
    let pick = |list: &[std::ops::Range<usize>], i: usize| list[i % list.len()].clone();
    if toks.is_empty()
        || (numbers.is_empty()
            && matches!(m, Mutation::SwapNumbers(..) | Mutation::NastyNumber(..)))
    {
        return text.as_bytes().to_vec();
    }
    match *m {
        Mutation::FlipByte(at, byte) => {
            let mut bytes = text.as_bytes().to_vec();
            let at = at % bytes.len();
            bytes[at] = byte;
            return bytes;
        }
        Mutation::DeleteToken(i) => replace(text, pick(&toks, i), ""),
        Mutation::DuplicateToken(i) => {
            let r = pick(&toks, i);
            let token = text[r.clone()].to_string();
            replace(text, r, &format!("{token}{token}"))
        }
        Mutation::SwapNumbers(a, b) => {
            let (ra, rb) = (pick(&numbers, a), pick(&numbers, b));
            let (first, second) = if ra.start <= rb.start {
                (ra, rb)
            } else {
                (rb, ra)
            };
            if first == second {
                return text.as_bytes().to_vec();
            }
            let (x, y) = (&text[first.clone()], &text[second.clone()]);
            format!(
                "{}{y}{}{x}{}",
                &text[..first.start],
                &text[first.end..second.start],
                &text[second.end..]
            )
        }
        Mutation::NastyNumber(i, v) => replace(text, pick(&numbers, i), NASTY[v % NASTY.len()]),
        Mutation::NastyValue(i, v) => replace(text, pick(&toks, i), NASTY[v % NASTY.len()]),
        Mutation::Truncate(at) => {
            let mut at = at % text.len();
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            text[..at].to_string()
        }
    }
    .into_bytes()
}

fn node_is_finite(node: &RayNode) -> bool {
    let hit_ok = node.hit.as_ref().is_none_or(|h| {
        h.t.is_finite()
            && is_finite3(h.point)
            && is_finite3(h.normal)
            && is_finite3(h.surface_color)
            && h.uv.is_none_or(|uv| uv.is_finite())
    });
    let snell_ok = node.snell.as_ref().is_none_or(|s| {
        [s.eta_i, s.eta_t, s.cos_i, s.radicand]
            .iter()
            .all(|v| v.is_finite())
    });
    hit_ok
        && snell_ok
        && node.weight.is_finite()
        && is_finite3(node.origin)
        && node.direction.is_none_or(is_finite3)
        && node.local.is_none_or(is_finite3)
        && is_finite3(node.color)
        && node.transmittance.is_none_or(f64::is_finite)
        && node.sample.is_none_or(|s| s.iter().all(|v| v.is_finite()))
        && node.children.iter().all(node_is_finite)
}

/// True when every number-valued field of a ray tree's JSON holds numbers.
fn numbers_present(value: &serde_json::Value) -> bool {
    use serde_json::Value;
    match value {
        Value::Object(map) => map.iter().all(|(key, v)| {
            let numeric = matches!(
                key.as_str(),
                "color" | "weight" | "origin" | "t" | "point" | "normal" | "surface_color"
            );
            let ok = !numeric
                || match v {
                    Value::Number(_) => true,
                    Value::Array(items) => items.iter().all(Value::is_number),
                    _ => false,
                };
            ok && numbers_present(v)
        }),
        Value::Array(items) => items.iter().all(numbers_present),
        _ => true,
    }
}

/// Loads the bytes as the file at `path`; a scene that loads renders a few pixels.
fn check(path: &Path, bytes: &[u8]) -> Result<(), TestCaseError> {
    // Relative texture paths resolve next to the original scene: parse with its path.
    let loaded = match std::str::from_utf8(bytes) {
        Ok(text) => whitted::scene::parse(text, path),
        Err(_) => {
            let file = std::env::temp_dir().join(format!(
                "whitted-mutation-{}-{:?}.json",
                std::process::id(),
                std::thread::current().id()
            ));
            std::fs::write(&file, bytes).unwrap();
            let loaded = whitted::scene::load(&file);
            std::fs::remove_file(&file).unwrap();
            loaded
        }
    };
    match loaded {
        Err(error) => {
            let message = error.to_string();
            prop_assert!(!message.is_empty());
            match &error {
                Error::Syntax { line, column, .. } | Error::Schema { line, column, .. } => {
                    prop_assert!(*line >= 1 && *column >= 1, "{message}");
                }
                Error::Invalid { problems, .. } => {
                    prop_assert!(!problems.is_empty());
                    for p in problems {
                        prop_assert!(p.line >= 1, "unlocated: {p}");
                        // What the file itself says (quoted in backticks) may be `NaN`.
                        let computed: String = p
                            .message
                            .split('`')
                            .step_by(2)
                            .collect::<Vec<_>>()
                            .join(" ");
                        let words: Vec<&str> =
                            computed.split(|c: char| !c.is_alphanumeric()).collect();
                        prop_assert!(
                            !words.contains(&"NaN") && !words.contains(&"inf"),
                            "a computed value is not finite: {p}"
                        );
                    }
                }
                Error::Read { .. } => {}
                other => prop_assert!(false, "unexpected error {other:?}"),
            }
        }
        Ok(scene) => {
            for w in &scene.warnings {
                prop_assert!(w.line >= 1, "unlocated warning: {w}");
            }
            // A small ray budget keeps an exploding scene (the mirror cavity) to
            // milliseconds; what is checked is that every number stays finite.
            let mut scene = scene;
            scene.max_rays = scene.max_rays.min(1_000);
            let tracer = Tracer::new(&scene);
            let (w, h) = (scene.camera.width, scene.camera.height);
            let pixels = [(0, 0), (w / 2, h / 2), (w - 1, h - 1), (w / 3, h / 4)];
            for kernels in [KernelChoice::Robust, KernelChoice::Naive] {
                let tracer = tracer.clone().with_kernels(kernels);
                for &(x, y) in &pixels {
                    let color = tracer.trace_pixel(x, y, &mut NoRecorder);
                    prop_assert!(is_finite3(color), "{kernels:?}: pixel {x},{y} is {color:?}");
                }
            }
            for tree in whitted::tracer::render::trace_pixels(&tracer, &pixels[..2]) {
                prop_assert!(is_finite3(tree.color));
                prop_assert!(tree.samples.iter().all(node_is_finite), "{tree:?}");
                // JSON has no NaN: a non-finite number would come out as null. (Turned into
                // a value directly: a tree 64 deep nests deeper than serde_json reads back.)
                let value = serde_json::to_value(&tree).unwrap();
                prop_assert!(numbers_present(&value), "{value}");
            }
        }
    }
    Ok(())
}

#[test]
fn mutated_scenes_load_or_fail_cleanly_and_render_without_nan() {
    let scenes = shipped();
    let config = Config {
        cases: 6000,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let strategy = (0..scenes.len(), proptest::collection::vec(mutation(), 1..4));
    let loaded = std::cell::Cell::new(0);
    let result = runner.run(&strategy, |(index, mutations)| {
        let (path, text) = &scenes[index];
        let mut bytes = text.clone().into_bytes();
        for m in &mutations {
            // A mutation needs text to work on; a flipped byte may have broken UTF-8.
            let current = String::from_utf8_lossy(&bytes).into_owned();
            if current.is_empty() {
                break;
            }
            bytes = apply(&current, m);
        }
        if whitted::scene::parse(&String::from_utf8_lossy(&bytes), path).is_ok() {
            loaded.set(loaded.get() + 1);
        }
        check(path, &bytes)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    // The mutations are not all fatal: a good share of the scenes still load and render.
    assert!(
        loaded.get() > 600,
        "only {} mutated scenes loaded",
        loaded.get()
    );
    eprintln!(
        "{} of 6000 mutated scenes loaded and rendered",
        loaded.get()
    );
}

#[test]
fn every_shipped_scene_survives_each_nasty_number_in_each_place() {
    // Exhaustive over (scene, number position, nasty value).
    let mut cases = 0;
    for (path, text) in shipped() {
        let name = path.display();
        let count = tokens(&text)
            .iter()
            .filter(|r| is_number(&text[(*r).clone()]))
            .count();
        for i in 0..count {
            for (v, value) in NASTY.iter().enumerate() {
                let bytes = apply(&text, &Mutation::NastyNumber(i, v));
                let outcome = std::panic::catch_unwind(|| check(&path, &bytes));
                match outcome {
                    Ok(Ok(())) => {}
                    Ok(Err(e)) => panic!("{name}, number {i} := {value}: {e}"),
                    Err(_) => panic!("{name}, number {i} := {value}: panicked"),
                }
                cases += 1;
            }
        }
    }
    assert!(cases > 10_000, "{cases} cases");
    eprintln!("{cases} cases");
}

/// A small OBJ file with every kind of line the reader takes: positions, texture
/// coordinates and normals, faces in each index form (and a negative, relative one), a
/// quad, and the lines it skips.
const MESH_OBJ: &str = "# a tetrahedron and a quad
o shape
v 0 0 0
v 1 0 0
v 0 1 0
v 0 0 1
v 2 2 0
vt 0 0
vt 1 0
vt 0 1
vn 0 0 -1
vn 0.577 0.577 0.577
vn -1 0 0
g faces
usemtl none
s 1
f 1 3 2
f 1/1 2/2 4/3
f 1//3 4//3 3//3
f 2/2/2 3/3/2 4/1/2
f -5 -4 -1 -3
";

#[test]
fn mutated_obj_files_load_or_fail_at_their_line_and_render_without_nan() {
    let dir = std::env::temp_dir().join(format!("whitted-obj-mutation-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("mesh.json");
    let json = r#"{"camera": {"eye": [3, 2, 4], "look_at": [0.5, 0.5, 0.3], "fov_deg": 45, "width": 8, "height": 8},
  "lights": [{"position": [4, 5, 6]}],
  "materials": {"m": {"kd": 0.7, "ks": 0.2, "kt": 0.1, "ior": 1.5}},
  "objects": [{"mesh": {"obj": "m.obj", "smooth": true}, "material": "m"}]}"#;
    std::fs::write(&scene, json).unwrap();
    let config = Config {
        cases: 2000,
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]);
    let mut runner = TestRunner::new_with_rng(config, rng);
    let (loaded, refused) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let result = runner.run(&proptest::collection::vec(mutation(), 1..4), |mutations| {
        let mut bytes = MESH_OBJ.as_bytes().to_vec();
        for m in &mutations {
            let current = String::from_utf8_lossy(&bytes).into_owned();
            if current.is_empty() {
                break;
            }
            bytes = apply(&current, m);
        }
        std::fs::write(dir.join("m.obj"), &bytes).unwrap();
        match whitted::scene::load(&scene) {
            Ok(_) => loaded.set(loaded.get() + 1),
            Err(error) => {
                // An error in the OBJ file names the file and its line, and the column or number.
                let message = error.to_string();
                if let Some(at) = message.split("m.obj\" line ").nth(1) {
                    let number = |text: &str| {
                        let digits: String =
                            text.chars().take_while(char::is_ascii_digit).collect();
                        digits.parse::<u64>().unwrap_or(0)
                    };
                    // A reading error has its column; a face whose placed numbers are
                    // out of range names the number instead.
                    let column_ok = at
                        .split_once(", column ")
                        .map_or(at.contains(": the face's "), |(_, c)| number(c) >= 1);
                    prop_assert!(number(at) >= 1 && column_ok, "{message}");
                    refused.set(refused.get() + 1);
                }
            }
        }
        check(&scene, json.as_bytes())
    });
    std::fs::remove_dir_all(&dir).unwrap();
    if let Err(e) = result {
        panic!("{e}");
    }
    // Both outcomes are common: the mutations reach the tracer and the reader's errors.
    assert!(
        loaded.get() > 200,
        "only {} mutated OBJ files loaded",
        loaded.get()
    );
    assert!(
        refused.get() > 200,
        "only {} refused at a line",
        refused.get()
    );
    eprintln!(
        "{} of 2000 mutated OBJ files loaded, {} refused at their line",
        loaded.get(),
        refused.get()
    );
}
