//! The media a refraction ray passes between, for overlapping (not nested) glass: the tree
//! of a ray through two overlapping spheres of different indices, each of its four
//! boundary crossings checked against the containers rule computed here, apart from the
//! tracer: entering an object opens its medium, leaving it closes it, and the medium a
//! ray is in is the innermost (most recently entered) one still open, air when none is.

use std::path::Path;

use whitted::ground::math::Vec3;
use whitted::ground::ray::RayKind;
use whitted::record::raytree::RayNode;
use whitted::{scene, Tracer};

/// Glass A (η 1.5) around x = −0.5 and water-like B (η 1.33) around x = 0.5, both of
/// radius 1, so that they overlap between x = −0.5 and 0.5. The single pixel looks along
/// +x, a little off the axis, so that every crossing bends the ray.
const SCENE: &str = r#"{
  "camera": {"eye": [-5, 0.3, 0.2], "look_at": [0, 0.3, 0.2], "fov_deg": 10, "width": 1, "height": 1},
  "ambient": [0.1, 0.1, 0.1],
  "materials": {
    "glass": {"color": [1, 1, 1], "kd": 0, "kt": 1, "ior": 1.5},
    "water": {"color": [1, 1, 1], "kd": 0, "kt": 1, "ior": 1.33}
  },
  "objects": [
    {"name": "A", "sphere": {"center": [-0.5, 0, 0], "radius": 1}, "material": "glass"},
    {"name": "B", "sphere": {"center": [0.5, 0, 0], "radius": 1}, "material": "water"}
  ]
}"#;

/// Sine of the angle between a unit direction and a unit normal.
fn sine(direction: Vec3, normal: Vec3) -> f64 {
    direction.cross(normal).length()
}

#[test]
fn overlapping_glass_refracts_between_the_innermost_open_media() {
    let scene = scene::parse(SCENE, Path::new("overlap.json")).unwrap_or_else(|e| panic!("{e}"));
    let tracer = Tracer::new(&scene);
    let tree = whitted::tracer::render::trace_pixels(&tracer, &[(0, 0)]).remove(0);
    let index_of = |name: &str| match name {
        "A" => 1.5,
        "B" => 1.33,
        other => panic!("unexpected object {other}"),
    };

    // Follow the refraction chain from the viewing ray.
    let mut open: Vec<&str> = Vec::new();
    let mut crossings = Vec::new();
    let mut node: &RayNode = &tree.samples[0];
    while let Some(hit) = &node.hit {
        let Some(child) = node.children.iter().find(|c| c.kind == RayKind::Refraction) else {
            break;
        };
        // The rule, independently of the tracer.
        let innermost = |open: &[&str]| open.last().map_or(1.0, |name| index_of(name));
        let eta_i = innermost(&open);
        if hit.inside {
            let at = open
                .iter()
                .rposition(|name| *name == hit.object)
                .unwrap_or_else(|| panic!("leaves {} without having entered it", hit.object));
            open.remove(at);
        } else {
            open.push(hit.object.as_str());
        }
        let eta_t = innermost(&open);
        let snell = child.snell.expect("a refraction ray records Snell's law");
        assert_eq!(
            (snell.eta_i, snell.eta_t),
            (eta_i, eta_t),
            "crossing {} ({} {}): the tree says ηi = {}, ηt = {}",
            crossings.len() + 1,
            if hit.inside { "leaving" } else { "entering" },
            hit.object,
            snell.eta_i,
            snell.eta_t
        );
        // And the ray bends by those indices: ηi sin θi = ηt sin θt (slide 25).
        let d_in = node.direction.unwrap();
        let d_out = child.direction.unwrap();
        let (lhs, rhs) = (
            eta_i * sine(d_in, hit.normal),
            eta_t * sine(d_out, hit.normal),
        );
        assert!(
            (lhs - rhs).abs() < 1e-12,
            "crossing {}: ηi sin θi = {lhs}, ηt sin θt = {rhs}",
            crossings.len() + 1
        );
        crossings.push((hit.object.clone(), hit.inside, eta_i, eta_t));
        node = child;
    }
    // Along +x the ray enters A, enters B, leaves A (still in B) and leaves B.
    let expected = [
        ("A", false, 1.0, 1.5),
        ("B", false, 1.5, 1.33),
        ("A", true, 1.33, 1.33),
        ("B", true, 1.33, 1.0),
    ];
    let found: Vec<(&str, bool, f64, f64)> = crossings
        .iter()
        .map(|(o, inside, i, t)| (o.as_str(), *inside, *i, *t))
        .collect();
    assert_eq!(found, expected, "{tree:#?}");
    // Leaving A inside B is no boundary of media at all: the ray goes straight on.
    let third = tree.samples[0]
        .walk()
        .filter(|n| n.kind == RayKind::Refraction)
        .nth(2);
    let third = third.expect("a third refraction ray");
    assert!(third.snell.unwrap().eta_i == third.snell.unwrap().eta_t);
}
