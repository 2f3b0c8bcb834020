//! Shapes at their edge cases, as scenes: an OBJ file that mixes faces with and without
//! normals, its numbers checked finite at their line, a mesh without triangles, capped
//! cylinders and cones (their caps' normals) against open ones (a sheet, crossed unbent by a
//! refraction ray), a concave polygon whose edges share a line, and what `explain` names in
//! a scene of cones only.

mod same_picture;

use std::path::PathBuf;

use whitted::geometry::{Polygon, Shape};
use whitted::ground::math::Vec3;
use whitted::ground::ray::RayKind;
use whitted::record::raytree::RayNode;
use whitted::teach::explain::{explain, to_text};
use whitted::tracer::render::trace_pixels;
use whitted::{scene, Scene, Tracer};

/// A folder of its own for a test's files.
fn folder(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("whitted-shape-cases-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scene of one mesh object reading `obj` (written beside it as `mesh.obj`).
fn mesh_scene(name: &str, obj: &str) -> whitted::Result<Scene> {
    let dir = folder(name);
    std::fs::write(dir.join("mesh.obj"), obj).unwrap();
    let text = r#"{
  "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_deg": 50, "width": 8, "height": 8},
  "lights": [{"position": [0, 0, 5], "color": [1, 1, 1]}],
  "materials": {"m": {"color": [1, 1, 1], "kd": 1}},
  "objects": [{"mesh": {"obj": "mesh.obj", "smooth": true}, "material": "m"}]
}"#;
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    scene::load(&path)
}

#[test]
fn each_obj_face_gets_the_normals_its_own_corners_name() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nvn 1 0 0\n\
               f 1 2 3\nf 4//1 5//1 6//1\n";
    let scene = mesh_scene("normals", obj).unwrap();
    let triangles: Vec<_> = scene
        .objects
        .iter()
        .map(|o| match &o.shape {
            Shape::Triangle(t) => t.normals.clone(),
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(triangles.len(), 2);
    // The face without normals is flat; the face `4//1 5//1 6//1` is smooth with (1, 0, 0).
    assert_eq!(triangles[0], None);
    let normals = triangles[1].clone().expect("the second face has normals");
    for n in *normals {
        assert!((n.normalize() - Vec3::X).length() < 1e-12, "{n:?}");
    }
}

#[test]
fn an_obj_number_that_is_not_finite_is_named_at_its_file_and_line() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt nan inf\nf 1/1 2/1 3/1\n";
    let message = mesh_scene("nan", obj).unwrap_err().to_string();
    assert!(message.contains("mesh.obj\" line 4, column 4"), "{message}");
    assert!(
        message.contains("expected a finite number, found `nan`"),
        "{message}"
    );
    let message = mesh_scene("inf", "v 0 0 1e999\n").unwrap_err().to_string();
    assert!(message.contains("line 1, column 7"), "{message}");
}

#[test]
fn a_mesh_that_gives_no_triangles_is_warned_about() {
    let scene = mesh_scene("empty", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
    assert!(scene.objects.is_empty());
    let said: Vec<&str> = scene.warnings.iter().map(|w| w.message.as_str()).collect();
    assert!(
        said.iter().any(|m| m.contains("gives no triangles")),
        "{said:?}"
    );
}

/// The scene `objects` seen from `eye` looking at `look_at`, one pixel, its tree's viewing ray.
fn one_pixel(eye: [f64; 3], look_at: [f64; 3], objects: &[String]) -> (Scene, RayNode) {
    let scene = same_picture::generated(eye, look_at, objects).with_size(1, 1);
    let tree = trace_pixels(&Tracer::new(&scene), &[(0, 0)]).remove(0);
    let ray = tree.samples[0].clone();
    (scene, ray)
}

#[test]
fn a_capped_cylinder_is_closed_by_discs_and_an_open_one_is_seen_into() {
    let tube = |capped: bool| {
        format!(
            r#"{{"cylinder": {{"base": [0, 0, 0], "top": [0, 2, 0], "radius": 1, "capped": {capped}}}, "material": "red"}}"#
        )
    };
    // Looking straight down the axis: the capped one is hit on its top disc, normal +y.
    let (_, ray) = one_pixel([0.0, 6.0, 0.001], [0.0, 0.0, 0.0], &[tube(true)]);
    let hit = ray.hit.expect("the top disc");
    assert!((hit.t - 4.0).abs() < 1e-6, "{}", hit.t);
    assert!((hit.normal - Vec3::Y).length() < 1e-12, "{:?}", hit.normal);
    // The open one lets the ray through both ends.
    let (_, ray) = one_pixel([0.0, 6.0, 0.001], [0.0, 0.0, 0.0], &[tube(false)]);
    assert!(ray.hit.is_none(), "{:?}", ray.hit);
    // From below, the capped one's base disc faces down.
    let (_, ray) = one_pixel([0.0, -3.0, 0.001], [0.0, 0.0, 0.0], &[tube(true)]);
    let hit = ray.hit.expect("the base disc");
    assert!((hit.t - 3.0).abs() < 1e-6 && (hit.normal + Vec3::Y).length() < 1e-12);
}

#[test]
fn a_capped_cone_has_a_base_disc_and_no_disc_at_its_tip() {
    let cone = r#"{"cone": {"base": [0, 0, 0], "base_radius": 1, "top": [0, 2, 0], "top_radius": 0, "capped": true}, "material": "red"}"#;
    let (_, ray) = one_pixel([0.0, -3.0, 0.001], [0.0, 0.0, 0.0], &[cone.to_string()]);
    let hit = ray.hit.expect("the base disc");
    assert!((hit.t - 3.0).abs() < 1e-6 && (hit.normal + Vec3::Y).length() < 1e-12);
    // From above, down the axis: the tip, at t = 4.
    let (_, ray) = one_pixel([0.0, 6.0, 0.0], [0.0, 0.0, 0.0001], &[cone.to_string()]);
    let hit = ray.hit.expect("the tip");
    assert!((hit.t - 4.0).abs() < 1e-3, "{}", hit.t);
}

/// Every refraction ray of the tree under `ray`.
fn refractions(ray: &RayNode, out: &mut Vec<RayNode>) {
    for child in &ray.children {
        if child.kind == RayKind::Refraction {
            out.push(child.clone());
        }
        refractions(child, out);
    }
}

#[test]
fn an_open_glass_tube_is_a_sheet_crossed_unbent() {
    // The eye looks into the open end of a glass tube at its inner wall.
    let tube =
        r#"{"cylinder": {"base": [0, 0, 0], "top": [0, 4, 0], "radius": 1}, "material": "glass"}"#;
    let (_, ray) = one_pixel([0.0, 7.0, 0.0], [2.0, 0.0, 0.0], &[tube.to_string()]);
    assert!(ray.hit.is_some(), "the inner wall");
    let mut seen = Vec::new();
    refractions(&ray, &mut seen);
    assert!(!seen.is_empty());
    for r in &seen {
        let snell = r.snell.as_ref().expect("Snell's law at the sheet");
        // In air on both sides: ηi = ηt = 1, no bending, no total internal reflection.
        assert_eq!((snell.eta_i, snell.eta_t), (1.0, 1.0), "{snell:?}");
        assert!(snell.radicand >= 0.0, "{snell:?}");
    }
    // The first refraction ray goes on in the viewing ray's direction.
    let d = ray.direction.expect("a direction");
    let first = seen[0].direction.expect("a direction");
    assert!((first - d).length() < 1e-12, "{first:?} against {d:?}");
}

#[test]
fn a_concave_polygon_whose_edges_share_a_line_is_simple() {
    // Edges 0 and 3 lie on one line, 1.46 apart, in coordinates not exact in binary.
    let hexagon = [
        [0.13, 0.07],
        [1.13, 0.37],
        [1.53, 1.07],
        [2.59, 0.818],
        [4.12, 1.277],
        [2.0, 3.1],
    ];
    let vertices: Vec<Vec3> = hexagon
        .iter()
        .map(|&[x, y]| Vec3::new(x, y, 0.25))
        .collect();
    Polygon::with_concave(vertices.clone(), None).expect("a simple concave hexagon");
    // An edge moved across another is still refused.
    let bowtie = [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [1.0, -1.0], [0.0, 3.0]];
    let crossed: Vec<Vec3> = bowtie.iter().map(|&[x, y]| Vec3::new(x, y, 0.25)).collect();
    let refused = Polygon::with_concave(crossed, None)
        .unwrap_err()
        .to_string();
    assert!(
        refused.contains("crosses the edge from vertex"),
        "{refused}"
    );
}

#[test]
fn explain_names_the_cone_stage_for_a_miss_in_a_scene_of_cones() {
    let cone = r#"{"cone": {"base": [5, 0, 0], "base_radius": 1, "top": [5, 1, 0], "top_radius": 0}, "material": "red"}"#;
    let scene = same_picture::generated([0.0, 0.0, -4.0], [0.0, 0.0, 0.0], &[cone.to_string()])
        .with_size(1, 1);
    let tracer = Tracer::new(&scene);
    let tree = trace_pixels(&tracer, &[(0, 0)]).remove(0);
    assert!(tree.samples[0].hit.is_none());
    let text = to_text(&explain(&tracer, &tree));
    assert!(text.contains("[cone]"), "{text}");
    assert!(!text.contains("[polygon]"), "{text}");
}

#[test]
fn explain_says_when_a_smooth_triangle_falls_back_to_its_flat_normal() {
    // Vertex normals bent past the surface: seen from above the +y side, the interpolated
    // normal (0, −0.995, 0.1) faces away from the ray, and shading takes the flat normal +z.
    let triangle = r#"{"triangle": {"vertices": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], "normals": [[0, -0.995, 0.1], [0, -0.995, 0.1], [0, -0.995, 0.1]]}, "material": "red"}"#;
    let scene = same_picture::generated([0.0, 5.0, 2.4], [0.0, 0.0, 0.0], &[triangle.to_string()])
        .with_size(1, 1);
    let tracer = Tracer::new(&scene);
    let tree = trace_pixels(&tracer, &[(0, 0)]).remove(0);
    let hit = tree.samples[0].hit.as_ref().expect("the triangle");
    assert!((hit.normal - Vec3::Z).length() < 1e-12, "{:?}", hit.normal);
    let text = to_text(&explain(&tracer, &tree));
    assert!(text.contains("does not face the ray"), "{text}");
    assert!(text.contains("shading uses the flat normal"), "{text}");
}
