//! Exactly the same picture: with `--accel none` (the lecture's loop), `spheres` and `bvh`,
//! every shipped scene and every generated one renders to the same bytes, with the same
//! rays, the same shadow outcomes and the same ray trees (their work counts aside).
//!
//! The generated scenes are made to be hard for an accelerator: many objects, triangles
//! sharing edges and vertices (a ray through an edge hits two of them at nearly the same
//! `t`), spheres touching spheres, exact ties (the same sphere twice, the same polygon
//! twice, in different colours: the lower index must win), rays running along box faces,
//! and glass balls in a row (a shadow ray's transmittance is a product, which must be taken
//! in the list's order). The scenes of the new shapes (cylinders, cones, smooth triangles,
//! OBJ meshes, concave polygons) and the SPD scenes are in `tests/accel_shapes.rs`.

mod same_picture;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use same_picture::{assert_same, generated, polygon, root, sphere, ALL_KERNELS};
use whitted::search::AccelChoice;
use whitted::stages::choice::KernelChoice;
use whitted::stages::Stages;
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Tracer};

/// Every scene file under `scenes/` but the SPD's (`scenes/spd/`, tested smaller in
/// `tests/accel_shapes.rs`).
fn shipped_scenes() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                if !path.ends_with("spd") {
                    walk(&path, out);
                }
            } else if path.extension().is_some_and(|e| e == "json" || e == "nff") {
                out.push(path);
            }
        }
    }
    let mut scenes = Vec::new();
    walk(&root().join("scenes"), &mut scenes);
    scenes.sort();
    assert!(
        scenes.len() >= 20,
        "expected the shipped scenes, found {scenes:?}"
    );
    assert!(scenes.contains(&root().join("scenes/shapes.json")));
    scenes
}

#[test]
fn every_shipped_scene_is_the_same_with_every_accelerator() {
    for path in shipped_scenes() {
        let scene = scene::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .with_size(128, 128);
        assert_same(
            &path.display().to_string(),
            &scene,
            &[KernelChoice::Robust, KernelChoice::Naive],
        );
    }
}

/// A height field of triangles sharing edges and vertices, seen from above at an angle.
#[test]
fn a_mesh_of_triangles_sharing_edges() {
    let n = 24;
    let height = |i: usize, j: usize| ((i * 7 + j * 13) % 5) as f64 * 0.05;
    let at = |i: usize, j: usize| [i as f64 * 0.5 - 6.0, height(i, j), j as f64 * 0.5 - 6.0];
    let mut objects = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let m = if (i + j) % 3 == 0 { "mirror" } else { "red" };
            objects.push(polygon(&[at(i, j), at(i, j + 1), at(i + 1, j + 1)], m));
            objects.push(polygon(&[at(i, j), at(i + 1, j + 1), at(i + 1, j)], "blue"));
        }
    }
    for k in 0..12 {
        let x = k as f64 - 5.5;
        objects.push(sphere([x, 0.9, (k % 4) as f64 - 1.5], 0.45, "glass"));
    }
    let scene = generated([0.0, 7.0, -9.0], [0.0, 0.0, 0.0], &objects);
    let (list, bvh) = assert_same("mesh", &scene, &ALL_KERNELS);
    assert!(
        bvh * 10 < list,
        "the BVH must test far fewer objects: {bvh} against {list}"
    );
}

/// A flake of spheres, each touching the one it stands on, with glass and film balls in
/// rows that shadow rays cross one after another.
#[test]
fn touching_spheres_and_rows_of_glass() {
    let mut objects = vec![polygon(
        &[
            [-20.0, 0.0, 20.0],
            [20.0, 0.0, 20.0],
            [20.0, 0.0, -20.0],
            [-20.0, 0.0, -20.0],
        ],
        "red",
    )];
    fn flake(c: [f64; 3], r: f64, level: u32, out: &mut Vec<String>) {
        out.push(sphere(c, r, if level % 2 == 0 { "mirror" } else { "blue" }));
        if level == 0 {
            return;
        }
        let child = r / 3.0;
        for (dx, dy, dz) in [
            (1.0, 0.0, 0.0),
            (-1.0, 0.0, 0.0),
            (0.0, 1.0, 0.0),
            (0.0, 0.0, 1.0),
            (0.0, 0.0, -1.0),
        ] {
            let d = r + child;
            flake(
                [c[0] + dx * d, c[1] + dy * d, c[2] + dz * d],
                child,
                level - 1,
                out,
            );
        }
    }
    flake([0.0, 1.5, 0.0], 1.0, 3, &mut objects);
    for k in 0..6 {
        let m = if k % 2 == 0 { "glass" } else { "film" };
        objects.push(sphere([-4.0 + k as f64 * 0.9, 0.45, -2.5], 0.44, m));
        objects.push(sphere([3.0, 0.4 + k as f64 * 0.81, 2.0], 0.4, m));
    }
    let scene = generated([0.5, 4.0, -8.0], [0.0, 1.0, 0.0], &objects);
    assert_same("flake", &scene, &ALL_KERNELS);
}

/// Exact ties: the same sphere twice and the same square twice, each pair in two
/// colours, with the camera and the squares on whole numbers so that rays run along box
/// faces and through polygon edges.
#[test]
fn exact_ties_go_to_the_lower_index() {
    let mut objects = Vec::new();
    for k in 0..40 {
        let (x, z) = ((k % 8) as f64 - 3.5, (k / 8) as f64);
        let (a, b) = if k % 2 == 0 {
            ("red", "blue")
        } else {
            ("blue", "red")
        };
        objects.push(sphere([x, 0.5, z], 0.4, a));
        objects.push(sphere([x, 0.5, z], 0.4, b));
    }
    for k in 0..30 {
        let x = (k % 6) as f64 - 3.0;
        let y = (k / 6) as f64;
        let square = [
            [x, y, 6.0],
            [x + 1.0, y, 6.0],
            [x + 1.0, y + 1.0, 6.0],
            [x, y + 1.0, 6.0],
        ];
        let (a, b) = if k % 3 == 0 {
            ("mirror", "red")
        } else {
            ("blue", "mirror")
        };
        objects.push(polygon(&square, a));
        objects.push(polygon(&square, b));
    }
    let scene = generated([0.0, 2.0, -6.0], [0.0, 2.0, 0.0], &objects);
    assert_same("ties", &scene, &ALL_KERNELS);
}

/// The tie goes to the lower index with the BVH, as with the list, even where the
/// BVH meets the higher index first.
#[test]
fn the_lower_index_wins_a_tie_in_the_tree() {
    let objects = [
        sphere([0.0, 0.0, 0.0], 1.0, "red"),
        sphere([0.0, 0.0, 0.0], 1.0, "blue"),
    ];
    let scene = generated([0.0, 0.0, -5.0], [0.0, 0.0, 0.0], &objects);
    for accel in AccelChoice::ALL {
        let tracer = Tracer::new(&scene).with_accel(accel);
        let tree = &trace_pixels(&tracer, &[(48, 48)])[0];
        let hit = tree.samples[0].hit.as_ref().unwrap();
        assert_eq!(hit.object_index, 0, "--accel {}", accel.name());
    }
}

/// Rays aimed at points on shared edges and vertices of a ridge of triangles, where a ray
/// hits two or more triangles at nearly the same `t` and the triangle test's own rounding
/// decides between them: each accelerator must pick what the list picks, for every
/// kernel.
#[test]
fn rays_through_shared_edges_get_the_lists_answer() {
    use whitted::ground::math::Vec3;
    use whitted::ground::ray::Ray;
    use whitted::search::{Accel, Accelerator, Traversal};

    // A fan of triangles around the apex, all sharing edges, each tilted differently.
    let apex = [0.3, 1.1, 0.2];
    let rim: Vec<[f64; 3]> = (0..7)
        .map(|k| {
            let a = k as f64 * 0.9;
            [3.0 * a.cos(), 0.2 * (k % 3) as f64, 3.0 * a.sin()]
        })
        .collect();
    let mut objects = Vec::new();
    for k in 0..rim.len() - 1 {
        objects.push(polygon(&[apex, rim[k], rim[k + 1]], "red"));
        objects.push(polygon(&[apex, rim[k + 1], rim[k]], "blue"));
    }
    let scene = generated([0.0, 6.0, -7.0], [0.0, 0.0, 0.0], &objects);
    let lerp =
        |a: [f64; 3], b: [f64; 3], s: f64| Vec3::from(a) + s * (Vec3::from(b) - Vec3::from(a));
    let mut rays = Vec::new();
    for (k, &r) in rim.iter().enumerate() {
        for i in 0..=40 {
            let target = lerp(apex, r, f64::from(i) / 40.0);
            for e in [
                [0.0, 6.0, -7.0],
                [1.7, 3.1, -2.9],
                [-4.0, 5.0, 1.0 + k as f64],
            ] {
                let origin = Vec3::from(e);
                rays.push(Ray::new(origin, (target - origin).normalize()));
            }
        }
    }
    let mut near_ties = 0;
    for kernels in ALL_KERNELS {
        let list = Accelerator::build(&scene, AccelChoice::None, &mut |_, _| {}).0;
        for accel in [AccelChoice::Spheres, AccelChoice::Bvh] {
            let other = Accelerator::build(&scene, accel, &mut |_, _| {}).0;
            for ray in &rays {
                whitted::with_kernels!(kernels, |k| {
                    let expected = list.closest_hit(&scene, k, ray, &mut Traversal::default());
                    let got = other.closest_hit(&scene, k, ray, &mut Traversal::default());
                    assert_eq!(
                        got,
                        expected,
                        "{kernels:?}, --accel {}: {ray:?}",
                        accel.name()
                    );
                    // Count the rays that hit two objects within 2⁻²⁰ of each other.
                    let hits: Vec<f64> = scene
                        .objects
                        .iter()
                        .filter_map(|o| k.intersect(&o.shape, ray, f64::INFINITY))
                        .map(|h| h.t)
                        .collect();
                    if let Some(e) = expected {
                        let t = e.1.t;
                        if hits.iter().filter(|&&h| (h - t).abs() <= t * 1e-6).count() > 1 {
                            near_ties += 1;
                        }
                    }
                });
            }
        }
    }
    assert!(near_ties > 100, "the rays must hit near-ties: {near_ties}");
}

/// Shadow rays through rows of transparent balls of different `Kt` and a few opaque
/// ones: the transmittance (a product, whose rounding depends on its order) and the
/// blocker (the lowest-numbered opaque object in the way) are the list's, to the bit.
#[test]
fn shadow_rays_through_rows_of_balls_get_the_lists_answer() {
    use whitted::ground::math::Vec3;
    use whitted::ground::ray::Ray;
    use whitted::search::{Accel, Accelerator, Blocker, Traversal};

    let kts = [0.3, 0.77, 0.91, 0.613, 0.437, 0.5, 0.29, 0.83];
    let mut materials = String::new();
    for (i, kt) in kts.iter().enumerate() {
        let _ = write!(
            materials,
            r#""m{i}": {{"color": [1, 1, 1], "kd": 0.1, "kt": {kt}, "ior": 1.2}}, "#
        );
    }
    let mut objects = Vec::new();
    let mut state = 12345_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as usize
    };
    for row in 0..6 {
        for k in 0..12 {
            // Rows 0 to 2 all transparent, the others a third opaque.
            let m = if row >= 3 && next() % 3 == 0 {
                "opaque".to_string()
            } else {
                format!("m{}", next() % kts.len())
            };
            objects.push(format!(
                r#"{{"sphere": {{"center": [{}, {}, 0], "radius": 0.45}}, "material": "{m}"}}"#,
                k as f64 - 5.5,
                row as f64
            ));
        }
    }
    let text = format!(
        r#"{{"camera": {{"eye": [0, 2, -9], "look_at": [0, 2, 0], "up": [0, 1, 0], "fov_deg": 50, "width": 8, "height": 8}},
  "lights": [{{"position": [0, 2, -9], "color": [1, 1, 1]}}],
  "materials": {{{materials} "opaque": {{"color": [1, 0, 0], "kd": 0.8}}}},
  "objects": [{}]}}"#,
        objects.join(",\n")
    );
    let scene = scene::parse(&text, Path::new("rows.json")).unwrap_or_else(|e| panic!("{e}"));
    let list = Accelerator::build(&scene, AccelChoice::None, &mut |_, _| {}).0;
    let (mut filtered, mut blocked_twice) = (0, 0);
    for accel in [AccelChoice::Spheres, AccelChoice::Bvh] {
        let other = Accelerator::build(&scene, accel, &mut |_, _| {}).0;
        for row in 0..6 {
            for i in 0..200 {
                // Along the row, from beyond its left end to beyond its right end.
                let y = row as f64 + (f64::from(i) * 0.013) % 0.6 - 0.3;
                let origin = Vec3::new(-8.0, y, 0.05 * (f64::from(i) % 7.0 - 3.0));
                let end = Vec3::new(8.0, row as f64 + 0.2 - (f64::from(i) * 0.007) % 0.4, 0.0);
                let ray = Ray::new(origin, (end - origin).normalize());
                let t_max = (end - origin).length();
                let k = &whitted::stages::kernels::Robust;
                let search = |a: &Accelerator, rule| {
                    a.transmittance(&scene, k, &ray, t_max, rule, &mut Traversal::default())
                };
                let expected = search(&list, Blocker::Lowest);
                let got = search(&other, Blocker::Lowest);
                assert_eq!(
                    got.transmittance.to_bits(),
                    expected.transmittance.to_bits(),
                    "{ray:?}"
                );
                assert_eq!(got.blocker, expected.blocker, "{ray:?}");
                // Stopping at the first opaque object met changes the name, not the light.
                let any = search(&other, Blocker::Any);
                assert_eq!(
                    any.transmittance.to_bits(),
                    expected.transmittance.to_bits()
                );
                assert_eq!(any.blocker.is_some(), expected.blocker.is_some());
                if expected.blocker.is_none() && expected.transmittance < 0.01 {
                    filtered += 1;
                }
                let opaque_crossed = scene
                    .objects
                    .iter()
                    .filter(|o| scene.materials[o.material].kt == 0.0)
                    .filter(|o| k.intersect(&o.shape, &ray, t_max).is_some())
                    .count();
                if opaque_crossed > 1 {
                    blocked_twice += 1;
                }
            }
        }
    }
    assert!(filtered > 100, "the rays must cross many balls: {filtered}");
    assert!(
        blocked_twice > 100,
        "the rays must cross several opaque balls: {blocked_twice}"
    );
}

/// `whitted accel` prints a line per scene and search, and writes the plot and the JSON.
#[test]
fn the_accel_command_compares_the_searches() {
    let dir = std::env::temp_dir().join(format!("whitted-accel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (svg, json) = (dir.join("accel.svg"), dir.join("accel.json"));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_whitted"))
        .current_dir(root())
        .args([
            "accel",
            "scenes/cornell.json",
            "scenes/glass-cube.json",
            "--size",
            "16",
        ])
        .arg("--svg")
        .arg(&svg)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    for accel in ["none", "spheres", "bvh"] {
        assert_eq!(
            stdout
                .lines()
                .filter(|l| l.split_whitespace().nth(2) == Some(accel))
                .count(),
            2,
            "{stdout}"
        );
    }
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["rows"].as_array().unwrap().len(), 6);
    assert_eq!(report["image"], serde_json::json!([16, 16]));
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // A scene that does not exist is an error naming it, and nothing is written.
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_whitted"))
        .current_dir(root())
        .args(["accel", "scenes/none-such.json", "--svg"])
        .arg(dir.join("never.svg"))
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("none-such.json"));
    assert!(!dir.join("never.svg").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
