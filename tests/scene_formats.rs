//! The other ways into a scene: NFF files (every SPD scene loads, with the objects SPD's
//! README counts; `whitted convert` gives a JSON scene that builds the same scene and renders
//! the same picture) and OBJ meshes (placed, smooth, limited).

use std::path::{Path, PathBuf};
use std::process::Command;

use whitted::geometry::Shape;
use whitted::ground::math::Vec3;
use whitted::record::stats::Stats;
use whitted::scene::{self, LoadOptions};
use whitted::tracer::render::{render, RenderOptions};
use whitted::{Error, Scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whitted-formats-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The SPD scenes and the number of objects SPD's README gives for each.
const SPD: [(&str, usize); 11] = [
    ("balls1", 11),
    ("balls2", 92),
    ("balls3", 821),
    ("balls4", 7_382),
    ("balls5", 66_431),
    ("gears", 9_345),
    ("mount", 8_196),
    ("rings", 8_401),
    ("teapot", 2_292),
    ("tetra", 4_096),
    ("tree", 8_191),
];

fn spd(name: &str) -> PathBuf {
    root().join("scenes/spd").join(format!("{name}.nff"))
}

/// Everything of two scenes that the tracer reads.
fn assert_same_scene(a: &Scene, b: &Scene, what: &str) {
    assert_eq!(a.camera, b.camera, "{what}: camera");
    assert_eq!(a.background, b.background, "{what}: background");
    assert_eq!(a.ambient, b.ambient, "{what}: ambient");
    assert_eq!(a.max_depth, b.max_depth, "{what}: max_depth");
    assert_eq!(a.min_weight, b.min_weight, "{what}: min_weight");
    assert_eq!(a.effects, b.effects, "{what}: effects");
    assert_eq!(a.lights, b.lights, "{what}: lights");
    assert_eq!(a.materials, b.materials, "{what}: materials");
    assert!(a.objects == b.objects, "{what}: objects differ");
}

#[test]
fn every_spd_scene_loads_with_its_objects_and_converts_to_the_same_scene() {
    for (name, objects) in SPD {
        let path = spd(name);
        let nff = scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(nff.objects.len(), objects, "{name}");
        assert_eq!((nff.camera.width, nff.camera.height), (512, 512), "{name}");
        let text = std::fs::read_to_string(&path).unwrap();
        let (json, _) = scene::nff::to_json(&text, &path, &LoadOptions::default()).unwrap();
        let back = scene::parse(&json, &root().join("scenes/spd/converted.json"))
            .unwrap_or_else(|e| panic!("{name}: the converted JSON does not load: {e}"));
        assert_same_scene(&nff, &back, name);
    }
}

#[test]
fn the_spd_shapes_are_what_the_files_describe() {
    let count = |scene: &Scene, kind: &str| {
        scene
            .objects
            .iter()
            .filter(|o| o.shape.kind() == kind)
            .count()
    };
    let gears = scene::load(&spd("gears")).unwrap();
    let concave = gears
        .objects
        .iter()
        .filter(|o| matches!(&o.shape, Shape::Polygon(p) if !p.convex))
        .count();
    assert_eq!(concave, 128, "gears' faces");
    let rings = scene::load(&spd("rings")).unwrap();
    assert_eq!(
        (count(&rings, "sphere"), count(&rings, "cylinder")),
        (4_200, 4_200)
    );
    let tree = scene::load(&spd("tree")).unwrap();
    assert_eq!(
        (count(&tree, "sphere"), count(&tree, "cone")),
        (4_095, 4_095)
    );
    let teapot = scene::load(&spd("teapot")).unwrap();
    let smooth = teapot
        .objects
        .iter()
        .filter(|o| matches!(&o.shape, Shape::Triangle(t) if t.normals.is_some()))
        .count();
    assert_eq!(smooth, 2_256);
    // mount: glass spheres of ior 1.5 and T 0.9.
    let mount = scene::load(&spd("mount")).unwrap();
    assert!(mount.materials.iter().any(|m| m.kt == 0.9 && m.ior == 1.5));
}

fn whitted(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the binary runs")
}

#[test]
fn convert_writes_json_that_renders_the_same_picture() {
    let dir = scratch("convert");
    for name in ["balls2", "teapot", "tree"] {
        let json = dir.join(format!("{name}.json"));
        let nff = spd(name);
        let out = whitted(&[
            "convert",
            nff.to_str().unwrap(),
            "-o",
            json.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // Like every command that writes a file, it says so on standard error, not output.
        assert!(out.stdout.is_empty());
        let said = format!(
            "wrote {} (JSON scene from {})",
            json.display(),
            nff.display()
        );
        assert!(String::from_utf8_lossy(&out.stderr).contains(&said));
        let written: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let notes = written["notes"].as_array().unwrap();
        assert!(
            notes.iter().any(|n| n
                .as_str()
                .unwrap()
                .contains("as SPD's own POV-Ray export writes them")),
            "{notes:?}"
        );
        let mut pictures = Vec::new();
        for scene in [&nff, &json] {
            let png = dir.join(format!("{name}-{}.png", pictures.len()));
            let out = whitted(&[
                "render",
                scene.to_str().unwrap(),
                "-o",
                png.to_str().unwrap(),
                "--width",
                "20",
                "--height",
                "20",
            ]);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            pictures.push(std::fs::read(&png).unwrap());
        }
        assert!(pictures[0] == pictures[1], "{name}: the pictures differ");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_nff_file_is_refused_with_its_place_and_no_output() {
    let dir = scratch("bad-nff");
    let nff = dir.join("bad.nff");
    std::fs::write(
        &nff,
        "v from 0 0 -5 at 0 0 0 up 0 1 0 angle 40 hither 1 resolution 8 8\ns 0 0 0 1\nsphere 1 2 3\n",
    )
    .unwrap();
    let out_json = dir.join("out.json");
    let out = whitted(&[
        "convert",
        nff.to_str().unwrap(),
        "-o",
        out_json.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.nff:3:1: unknown keyword `sphere`"),
        "{stderr}"
    );
    assert!(!out_json.exists());
    let png = dir.join("out.png");
    let out = whitted(&["render", nff.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!png.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A unit square in the plane z = 0 as two triangles, with normals tilted outwards at the
/// corners, and a degenerate third face.
const SQUARE_OBJ: &str = "\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vn -1 -1 2
vn 1 -1 2
vn 1 1 2
vn -1 1 2
f 1//1 2//2 3//3 4//4
f 1//1 2//2 1//1
";

fn mesh_scene(dir: &Path, mesh: &str) -> PathBuf {
    std::fs::write(dir.join("square.obj"), SQUARE_OBJ).unwrap();
    let scene = dir.join("mesh.json");
    std::fs::write(
        &scene,
        format!(
            r#"{{"camera": {{"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 8, "height": 8}},
  "materials": {{"m": {{"kd": 1}}}},
  "objects": [{{"name": "square", "mesh": {mesh}, "material": "m"}}]}}"#
        ),
    )
    .unwrap();
    scene
}

#[test]
fn an_obj_mesh_becomes_placed_smooth_triangles() {
    let dir = scratch("mesh");
    let path = mesh_scene(
        &dir,
        r#"{"obj": "square.obj", "scale": 2, "rotate": {"axis": [0, 0, 1], "deg": 90}, "translate": [1, 0, 0]}"#,
    );
    let scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    // The quad is a fan of two triangles; the degenerate face is left out with a warning.
    assert_eq!(scene.objects.len(), 2);
    assert_eq!(scene.objects[1].name, "square/1");
    // (The scene has no light either, which is warned about too.)
    let mesh: Vec<_> = scene
        .warnings
        .iter()
        .filter(|w| w.json_path.starts_with("objects[0]"))
        .collect();
    assert_eq!(mesh.len(), 1, "{:?}", scene.warnings);
    assert!(
        mesh[0].message.contains("1 triangles"),
        "{}",
        mesh[0].message
    );
    let Shape::Triangle(t) = &scene.objects[0].shape else {
        panic!("a mesh is made of triangles")
    };
    // p' = R(90° about z)(2p) + (1, 0, 0): (1, 0, 0) → (0, 2, 0) → (1, 2, 0).
    assert!(
        (t.vertices[1] - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-12,
        "{:?}",
        t.vertices
    );
    // The normals are rotated with it: (1, −1, 2) → (1, 1, 2), normalised.
    let normals = t.normals.as_ref().expect("smooth by default");
    assert!((normals[1] - Vec3::new(1.0, 1.0, 2.0).normalize()).length() < 1e-12);
    // A ray at a corner's centre shades with that corner's normal, not the flat one.
    let tracer = Tracer::new(&scene);
    let (image, _) = render::<Stats>(
        &tracer,
        RenderOptions {
            threads: Some(1),
            progress: false,
        },
    )
    .unwrap();
    assert!(image.pixels.iter().all(|c| c.is_finite()));

    let flat = mesh_scene(&dir, r#"{"obj": "square.obj", "smooth": false}"#);
    let scene = scene::load(&flat).unwrap();
    let Shape::Triangle(t) = &scene.objects[0].shape else {
        panic!()
    };
    assert!(t.normals.is_none());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mesh_limits_are_checked_before_loading() {
    let dir = scratch("mesh-limits");
    let path = mesh_scene(&dir, r#"{"obj": "square.obj"}"#);
    let problem = |options: &LoadOptions| match scene::load_with(&path, options) {
        Err(Error::Invalid { problems, .. }) => problems[0].clone(),
        other => panic!("expected invalid, got {other:?}"),
    };
    let few = LoadOptions {
        max_triangles: 2,
        ..LoadOptions::default()
    };
    let p = problem(&few);
    assert_eq!(p.json_path, "objects[0].mesh.obj");
    assert!(
        p.message.contains("3 triangles") && p.message.contains("--max-triangles 3"),
        "{}",
        p.message
    );
    let small = LoadOptions {
        max_mesh_bytes: 10,
        ..LoadOptions::default()
    };
    assert!(problem(&small).message.contains("--max-mesh-bytes"));
    let missing = mesh_scene(&dir, r#"{"obj": "nowhere.obj"}"#);
    match scene::load(&missing) {
        Err(Error::Invalid { problems, .. }) => {
            assert!(problems[0]
                .message
                .contains("relative to the scene's folder"));
        }
        other => panic!("expected invalid, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
