//! The NFF reader's tests: every keyword, the token stream's layout, located errors.

use super::lexer::keywords;

use super::*;
use crate::geometry::Shape;

const VIEW: &str = "v\nfrom 0 -5 0\nat 0 0 0\nup 0 0 1\nangle 45\nhither 0.01\nresolution 16 16\n";

fn scene(text: &str) -> Scene {
    parse_with(text, Path::new("t.nff"), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn syntax_error(text: &str) -> (usize, usize, String) {
    match parse_with(text, Path::new("t.nff"), &LoadOptions::default()) {
        Err(Error::Syntax {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn every_keyword_is_read() {
    let text = format!(
        "# a comment\nb 0.1 0.2 0.3\n{VIEW}l 1 2 3\nl 4 5 6 0.5 0.25 1\n\
         f 1 0.5 0 0.7 0.3 20 0 0\n\
         s 0 0 0 1\n\
         c 0 0 0 0.5 0 0 1 0.5\n\
         c 0 0 0 0.5 0 0 1 0.25\n\
         p 3 0 0 0 1 0 0 0 0 1\n\
         f 1 1 1 0.2 0.1 5 0.7 1.5\n\
         p 6 0 0 0 2 0 0 2 1 0 1 1 0 1 2 0 0 2 0\n\
         pp 3 0 0 0 0 0 1 1 0 0 0 0 1 0 1 0 0 0 1\n\
         pp 4 0 0 1 0 0 1 1 0 1 0 0 1 1 1 1 0 0 1 0 1 1 0 0 1\n"
    );
    let s = scene(&text);
    assert_eq!(s.background, crate::ground::math::Vec3::new(0.1, 0.2, 0.3));
    // Two lights, each at 1/√2 of its colour (white when none is given), and no ambient
    // light: as SPD's POV-Ray export writes them.
    let i = 1.0 / 2f64.sqrt();
    assert_eq!(s.lights.len(), 2);
    assert_eq!(s.lights[0].color, crate::ground::math::Vec3::splat(i));
    assert_eq!(
        s.lights[1].color,
        crate::ground::math::Vec3::new(0.5, 0.25, 1.0) * i
    );
    assert_eq!(s.ambient, crate::ground::math::Vec3::ZERO);
    let kinds: Vec<&str> = s.objects.iter().map(|o| o.shape.kind()).collect();
    assert_eq!(
        kinds,
        ["sphere", "cylinder", "cone", "polygon", "polygon", "triangle", "triangle", "triangle"]
    );
    let Shape::Polygon(l) = &s.objects[4].shape else {
        panic!()
    };
    assert!(!l.convex, "the L-shaped `p` is concave");
    let Shape::Triangle(t) = &s.objects[5].shape else {
        panic!()
    };
    assert!(t.normals.is_some());
    // Materials: Ks is the mirror weight and the highlight weight; ior only with T > 0.
    let f1 = &s.materials[s.objects[0].material];
    assert_eq!(
        (f1.kd, f1.ks, f1.specular, f1.shininess, f1.kt, f1.ior),
        (0.7, 0.3, 0.3, 20.0, 0.0, 1.0)
    );
    let f2 = &s.materials[s.objects[4].material];
    assert_eq!((f2.kt, f2.ior), (0.7, 1.5));
    assert_eq!(s.max_depth, 5);
    assert_eq!(s.min_weight, 0.0);
}

#[test]
fn angle_spans_the_centres_of_the_first_and_last_rows() {
    let s = scene(&format!("{VIEW}s 0 0 0 1\n"));
    // The ray through the centre of row 0 makes angle/2 = 22.5° with the view direction.
    let ray = s.camera.viewing_ray(8.0, 0.5);
    let half = ray.direction.angle_between(s.camera.forward).to_degrees();
    assert!((half - 22.5).abs() < 1e-9, "{half}");
    assert!((edge_to_edge_fov(45.0, 512.0) - 45.07).abs() < 0.01);
}

#[test]
fn the_layout_of_the_tokens_does_not_matter() {
    let records = "f 1 0 0 1 0 1 0 0\nc 0 0 0 0.5\n0 0 1 0.25\ns 1 2 3 0.5\n";
    let one_line = format!("{VIEW}{}", records.replace('\n', " "));
    let spread = format!("{VIEW}{}", records.replace(' ', "\n\t "));
    let commented = format!("{VIEW}{}", records.replace('\n', " # note\n"));
    let a = scene(&format!("{VIEW}{records}"));
    for text in [one_line, spread, commented] {
        let b = scene(&text);
        assert_eq!(a.objects, b.objects);
        assert_eq!(a.materials, b.materials);
    }
    assert_eq!(keywords(&format!("{VIEW}{records}")).len(), 10);
}

#[test]
fn errors_name_the_place_the_keyword_and_what_was_expected() {
    let (line, column, message) = syntax_error(&format!("{VIEW}s 0 0 0 1\nq 1 2\n"));
    assert_eq!((line, column), (9, 1));
    assert!(message.contains("unknown keyword `q`"), "{message}");
    let (line, column, message) = syntax_error(&format!("{VIEW}s 0 0 zero 1\n"));
    assert_eq!((line, column), (8, 7));
    assert!(
        message.contains("`s`: expected the sphere's centre (3 of 3)"),
        "{message}"
    );
    assert!(message.contains("found `zero`"), "{message}");
    let (line, _, message) = syntax_error(&format!("{VIEW}s 0 0 0"));
    assert_eq!(line, 8);
    assert!(
        message.contains("cut short") && message.contains("radius"),
        "{message}"
    );
    let (line, column, message) = syntax_error(&VIEW.replace("hither", "hiter"));
    assert_eq!((line, column), (6, 1));
    assert!(message.contains("expected `hither`"), "{message}");
    let (_, _, message) = syntax_error(&format!("{VIEW}p 2 0 0 0 1 0 0"));
    assert!(message.contains("a whole number ≥ 3"), "{message}");
    let (line, _, message) = syntax_error(&format!("{VIEW}{VIEW}"));
    assert_eq!(line, 8);
    assert!(message.contains("a second `v`"), "{message}");
    let (_, _, message) = syntax_error("s 0 0 0 1\n");
    assert!(message.contains("no view"), "{message}");
    let (_, _, message) = syntax_error(&format!("{VIEW}c 0 0 0 -1 0 0 1 1"));
    assert!(message.contains("one radius is negative"), "{message}");
    let (_, _, message) = syntax_error(&format!("{VIEW}s 0 0 0 inf"));
    assert!(message.contains("found `inf`"), "{message}");
    let (_, _, message) = syntax_error(&format!("{VIEW}s 0 0 0 1 2"));
    assert!(message.contains("more fields than it should"), "{message}");
    let dart = "pp 4 0 0 0 0 0 1 2 0 0 0 0 1 1 0.5 0 0 0 1 1 2 0 0 0 1";
    let (_, _, message) = syntax_error(&format!("{VIEW}{dart}"));
    assert!(message.contains("must be convex"), "{message}");
}

#[test]
fn the_checks_problems_are_located_at_their_tokens() {
    let text = format!("{VIEW}f 1 1 1 1 0 1 0 0\ns 0 0 0 1\np 3 0 0 0 1 0 0 2 0 0\n");
    match parse_with(&text, Path::new("t.nff"), &LoadOptions::default()) {
        Err(Error::Invalid { problems, .. }) => {
            assert_eq!(problems.len(), 1);
            let p = &problems[0];
            assert_eq!((p.line, p.column), (10, 1));
            assert_eq!(p.json_path, "`p`");
            assert!(p.message.contains("collinear"), "{}", p.message);
        }
        other => panic!("expected invalid, got {other:?}"),
    }
    let text = format!("{VIEW}f 1 1 1 1 0 1 0.5 0\ns 0 0 0 1\n");
    match parse_with(&text, Path::new("t.nff"), &LoadOptions::default()) {
        Err(Error::Invalid { problems, .. }) => {
            assert_eq!(problems[0].json_path, "`f` ior");
            assert_eq!((problems[0].line, problems[0].column), (8, 19));
        }
        other => panic!("expected invalid, got {other:?}"),
    }
}

#[test]
fn out_of_order_records_are_read_with_a_warning() {
    let s = scene(&format!("{VIEW}s 0 0 0 1\nl 0 0 5\n"));
    assert_eq!(s.lights.len(), 1);
    assert_eq!(s.warnings.len(), 1);
    assert_eq!(s.warnings[0].line, 9);
    // Objects before any `f` get the default material.
    assert_eq!(s.materials[s.objects[0].material].name, DEFAULT_MATERIAL);
}

#[test]
fn the_polygon_limit_is_checked_before_reading_the_vertices() {
    let options = LoadOptions {
        max_polygon_vertices: 4,
        ..LoadOptions::default()
    };
    let text = format!("{VIEW}p 5 0 0 0\n");
    match parse_with(&text, Path::new("t.nff"), &options) {
        Err(Error::Syntax { message, .. }) => {
            assert!(message.contains("--max-polygon-vertices 5"), "{message}");
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}
