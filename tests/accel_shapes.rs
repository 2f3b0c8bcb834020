//! Exactly the same picture with the new shapes: cylinders and cones (open, end to end,
//! through spheres), smooth triangles sharing edges, concave polygons sharing edges, OBJ
//! meshes and the SPD scenes render with `--accel spheres` and `--accel bvh` as with the
//! lecture's loop, to the bit, with the same rays and ray trees.
//!
//! A mesh is not one object: each of its triangles is its own primitive, boxed on its own
//! in the BVH, so a ray tests the few triangles near it, not the whole mesh.

mod same_picture;

use std::path::PathBuf;

use same_picture::{assert_same, generated, polygon, root, sphere, ALL_KERNELS};
use whitted::geometry::Shape;
use whitted::scene;
use whitted::search::{AccelChoice, Accelerator};
use whitted::stages::choice::KernelChoice;

/// The SPD scenes are rendered this small: the list tests every object for every ray,
/// 66 431 of them in balls5.
const SPD_SIZE: u32 = 16;

fn spd(names: &[&str]) {
    for name in names {
        let path = root().join("scenes/spd").join(format!("{name}.nff"));
        let scene = scene::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .with_size(SPD_SIZE, SPD_SIZE);
        let kernels: &[KernelChoice] = if scene.objects.len() > 20_000 {
            &[KernelChoice::Robust]
        } else {
            &[KernelChoice::Robust, KernelChoice::Naive]
        };
        let (list, bvh) = assert_same(name, &scene, kernels);
        if scene.objects.len() > 1000 {
            assert!(
                bvh * 100 < list,
                "{name}: the BVH must test far fewer objects: {bvh} against {list}"
            );
        }
    }
}

#[test]
fn the_spd_balls_are_the_same_with_every_accelerator() {
    spd(&["balls1", "balls2", "balls3", "balls4", "balls5"]);
}

#[test]
fn the_spd_polygon_scenes_are_the_same_with_every_accelerator() {
    spd(&["gears", "mount", "teapot", "tetra"]);
}

#[test]
fn the_spd_cylinder_and_cone_scenes_are_the_same_with_every_accelerator() {
    spd(&["rings", "tree"]);
}

fn cylinder(base: [f64; 3], top: [f64; 3], radius: f64, material: &str) -> String {
    format!(
        r#"{{"cylinder": {{"base": {base:?}, "top": {top:?}, "radius": {radius:?}}}, "material": "{material}"}}"#
    )
}

fn cone(base: [f64; 3], rb: f64, top: [f64; 3], rt: f64, material: &str) -> String {
    format!(
        r#"{{"cone": {{"base": {base:?}, "base_radius": {rb:?}, "top": {top:?}, "top_radius": {rt:?}}}, "material": "{material}"}}"#
    )
}

/// Rings of tubes joined end to end (each end circle shared by two tubes), glass tubes a
/// shadow ray crosses twice each, and trees of cones whose tips end inside spheres, over
/// a floor.
#[test]
fn tubes_end_to_end_and_cones_into_spheres() {
    let mut objects = vec![polygon(
        &[
            [-8.0, -1.0, -8.0],
            [-8.0, -1.0, 8.0],
            [8.0, -1.0, 8.0],
            [8.0, -1.0, -8.0],
        ],
        "blue",
    )];
    for ring in 0..5 {
        let (cx, cz, r) = (f64::from(ring) * 2.2 - 4.4, f64::from(ring % 2), 0.9);
        let at = |k: u32| {
            let a = f64::from(k) * std::f64::consts::TAU / 24.0;
            [cx + r * a.cos(), r * a.sin(), cz]
        };
        for k in 0..24 {
            let m = ["red", "mirror", "glass"][(k % 3) as usize];
            objects.push(cylinder(at(k), at(k + 1), 0.12, m));
        }
    }
    for tree in 0..6 {
        let x = f64::from(tree) * 1.5 - 3.75;
        let (base, top) = ([x, -1.0, -2.5], [x, 0.2, -2.5]);
        objects.push(cone(base, 0.35, top, 0.0, "red"));
        objects.push(sphere(
            top,
            0.15,
            if tree % 2 == 0 { "glass" } else { "film" },
        ));
        objects.push(cone(top, 0.2, [x + 0.3, 1.0, -2.6], 0.05, "mirror"));
    }
    let scene = generated([0.5, 2.5, -9.0], [0.0, 0.0, 0.0], &objects);
    let (list, bvh) = assert_same("tubes and cones", &scene, &ALL_KERNELS);
    assert!(bvh * 5 < list, "{bvh} against {list}");
}

/// A smooth height field of triangles with vertex normals, sharing every edge and
/// vertex, and concave L-shaped tiles sharing edges, with glass balls above.
#[test]
fn smooth_triangles_and_concave_tiles_sharing_edges() {
    let n = 16;
    let height = |i: usize, j: usize| ((i as f64 * 0.7).sin() + (j as f64 * 0.5).cos()) * 0.3;
    let at = |i: usize, j: usize| [i as f64 * 0.5 - 4.0, height(i, j), j as f64 * 0.5 - 2.0];
    let normal = |i: usize, j: usize| {
        let (x, z) = (i as f64, j as f64);
        [-(x * 0.7).cos() * 0.42, 1.0, (z * 0.5).sin() * 0.3]
    };
    let triangle = |v: [(usize, usize); 3], m: &str| {
        let [a, b, c] = v.map(|(i, j)| at(i, j));
        let [na, nb, nc] = v.map(|(i, j)| normal(i, j));
        format!(
            r#"{{"triangle": {{"vertices": [{a:?}, {b:?}, {c:?}], "normals": [{na:?}, {nb:?}, {nc:?}]}}, "material": "{m}"}}"#
        )
    };
    let mut objects = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let m = if (i + j) % 4 == 0 { "mirror" } else { "red" };
            objects.push(triangle([(i, j), (i, j + 1), (i + 1, j + 1)], m));
            objects.push(triangle([(i, j), (i + 1, j + 1), (i + 1, j)], "blue"));
        }
    }
    // L-shaped tiles in a wall at z = 6: each tile's edges meet its neighbours'.
    for k in 0..6 {
        let (x, y) = (f64::from(k) * 2.0 - 6.0, 0.0);
        let l = [
            [x, y, 6.0],
            [x, y + 2.0, 6.0],
            [x + 1.0, y + 2.0, 6.0],
            [x + 1.0, y + 1.0, 6.0],
            [x + 2.0, y + 1.0, 6.0],
            [x + 2.0, y, 6.0],
        ];
        let mut vertices = String::new();
        for (i, p) in l.iter().enumerate() {
            vertices.push_str(&format!("{}{p:?}", if i > 0 { ", " } else { "" }));
        }
        objects.push(format!(
            r#"{{"polygon": {{"vertices": [{vertices}], "concave": true}}, "material": "mirror"}}"#
        ));
    }
    for k in 0..5 {
        objects.push(sphere([f64::from(k) * 1.6 - 3.2, 1.2, 1.5], 0.5, "glass"));
    }
    let scene = generated([0.0, 5.0, -7.0], [0.0, 0.0, 1.5], &objects);
    assert!(scene
        .objects
        .iter()
        .any(|o| matches!(&o.shape, Shape::Polygon(p) if !p.convex)));
    let (list, bvh) = assert_same("smooth triangles", &scene, &ALL_KERNELS);
    assert!(bvh * 10 < list, "{bvh} against {list}");
}

/// A grid of quads as an OBJ file with vertex normals, every quad folded along its
/// diagonal; two triangles a face.
fn grid_obj(n: usize) -> String {
    let mut obj = String::new();
    let h = |i: usize, j: usize| ((i * 5 + j * 3) % 7) as f64 * 0.04;
    for i in 0..=n {
        for j in 0..=n {
            obj.push_str(&format!(
                "v {} {} {}\n",
                i as f64 * 0.25,
                h(i, j),
                j as f64 * 0.25
            ));
            obj.push_str(&format!(
                "vn {} 1 {}\n",
                (i % 3) as f64 * 0.1,
                (j % 2) as f64 * 0.1
            ));
        }
    }
    let index = |i: usize, j: usize| i * (n + 1) + j + 1;
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (
                index(i, j),
                index(i, j + 1),
                index(i + 1, j + 1),
                index(i + 1, j),
            );
            obj.push_str(&format!("f {a}//{a} {b}//{b} {c}//{c} {d}//{d}\n"));
        }
    }
    obj
}

/// An OBJ mesh becomes one object a triangle, each its own primitive in the BVH, and
/// renders as with the list.
#[test]
fn an_obj_mesh_is_searched_triangle_by_triangle() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("whitted-accel-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = 20;
    std::fs::write(dir.join("grid.obj"), grid_obj(n)).unwrap();
    let path = dir.join("mesh.json");
    std::fs::write(
        &path,
        r#"{"camera": {"eye": [2.5, 4, -4], "look_at": [2.5, 0, 2.5], "fov_deg": 50, "width": 48, "height": 48},
  "lights": [{"position": [5, 8, -3], "color": [1, 1, 1]}],
  "materials": {"m": {"color": [0.8, 0.6, 0.3], "kd": 0.7, "ks": 0.3},
                "glass": {"color": [1, 1, 1], "kd": 0.05, "kt": 0.8, "ior": 1.5}},
  "objects": [{"name": "grid", "mesh": {"obj": "grid.obj", "smooth": true, "translate": [0, 0, 0]}, "material": "m"},
              {"sphere": {"center": [2.5, 0.8, 2.5], "radius": 0.6}, "material": "glass"}]}"#,
    )
    .unwrap();
    let scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).unwrap();
    let triangles = 2 * n * n;
    assert_eq!(scene.objects.len(), triangles + 1);
    assert!(scene.objects[..triangles]
        .iter()
        .all(|o| matches!(&o.shape, Shape::Triangle(t) if t.normals.is_some())));
    for choice in [AccelChoice::Spheres, AccelChoice::Bvh] {
        let (_, info) = Accelerator::build(&scene, choice, &mut |_, _| {});
        assert_eq!(info.objects, triangles + 1, "{choice:?}");
        assert!(
            info.leaves * info.leaves >= triangles,
            "{choice:?}: {info:?}"
        );
    }
    let (list, bvh) = assert_same("OBJ grid", &scene, &ALL_KERNELS);
    assert!(bvh * 20 < list, "{bvh} against {list}");
}
