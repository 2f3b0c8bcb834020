//! The ray tree, pinned and checked.
//!
//! For every shipped scene (scenes/*.json and scenes/lessons/*.json) one or more pixels are
//! pinned, each for a property its tree must show: a viewing ray that misses, shadow rays
//! blocked and lit at one hit, a ray through glass (entering and leaving), total internal
//! reflection, a branch cut by min_weight, one cut by max_depth, ... The pixels were found
//! by [`search`] (the test `a_search_finds_a_pixel_for_every_property` runs it again) and
//! are pinned as constants; `every_pinned_pixel_has_its_property` checks each one, so a
//! snapshot cannot silently pin the wrong thing.
//!
//! Every node of every pinned tree is then checked against formulas computed here, apart
//! from the tracer: the colour a hit returns, the local intensity, hit points on their
//! objects, reflection and Snell's law, unit directions, weights, the cuts, and the pixel
//! as the mean of its samples. Finally the JSON trees (rounded to 6 significant digits)
//! and one text tree are snapshots (the SVG's is in `tests/svg.rs`).
//!
//! Numbers checked by hand in the snapshots (the lecture's formulas and a calculator):
//!
//! - `lessons/02-sphere.json` 0,0 misses. Its viewing ray: `h = tan 20° = 0.36397`,
//!   `u = (2·0.5/160 − 1)·h·(4/3) = −0.48227`, `v = (1 − 2·0.5/120)·h = 0.36094`, right
//!   `= forward × up = (−1, 0, 0)`, so `d = normalize(0.48227, 0.36094, 1) = (0.413102,
//!   0.309177, 0.856596)`; its colour is the background `(0.1, 0.1, 0.2)`.
//! - `cornell.json` 120,150 hits "back wall" (z = 1.5) at `t = 6.9 / 0.994406 = 6.93881`.
//!   Light 1 is blocked by "mirror ball"; light 0 is lit with `L = (0.003797, 0.75917,
//!   −0.65088)`, `N·L = 0.65088`, so `Il(red) = 0.12·0.8·0.85 + 0.9·0.8·0.85·0.65088 =
//!   0.0816 + 0.39834 = 0.47994`.
//! - `glass-cube.json` 160,60 enters "cube top" with `cos θi = 0.688611`: the radicand is
//!   `1 − (1/1.5)²·(1 − 0.688611²) = 0.766304`, so `T_y = −√0.766304 = −0.875388` and the
//!   horizontal components are `d`'s divided by 1.5 (`0.720547/1.5 = 0.480365`). Inside,
//!   at "cube +z" (normal `(−0.5, 0, −0.866025)` facing the ray) `cos θi = 0.388873` and
//!   the radicand `1 − 2.25·(1 − 0.388873²) = −0.90975 < 0`: total internal reflection;
//!   the reflection carries `Ks + Kt = 0.98`, weight `0.9·0.98 = 0.882`.
//! - `whitted-1980.json` 110,60 enters "glass ball" (R = 0.9) nearly grazing,
//!   `cos θi = 0.158433`: `sin θt = √(1 − 0.158433²)/1.5 = 0.65825`, `cos θt = 0.752802`;
//!   every chord inside is `2R cos θt = 1.35504`, the `t` of each inner hit. Weights:
//!   `Kt = 0.88`, `0.88·0.1 = 0.088`, `0.88·0.88 = 0.7744`.
//! - `whitted-1980.json` 110,60 with 2×2 samples: the viewing rays pass through
//!   `110.25, 110.75` × `60.25, 60.75`, and the pixel is the mean of their reds
//!   `(0.716617 + 0.716124 + 0.712531 + 0.712318)/4 = 0.714398`. A floor hit at
//!   `x = 0.664491, z = −0.285127` has planar `uv = (x + 8, 14 − z) = (8.66449,
//!   14.2851)`: `8 + 14` is even, the even colour `(1, 0.1, 0.1)`.
//! - `lessons/09-textures.json` 80,20 hits "uv ball" (centre `(0, 1, 0)`, R = 1) with
//!   `n = (−0.01399, 0.96264, −0.27044)`: `u = atan2(nz, nx)/2π = 4.6607/2π = 0.741773`,
//!   `v = acos(0.96264)/π = 0.08729`.
//! - `lessons/07-refraction.json` 70,30: chord `2·1·0.787836 = 1.57567` (R = 1).
//! - `shadows.json` 80,80 passes through "film ball" (η = 1, so undeviated; chord
//!   `2·0.8·0.305491 = 0.488786`); light 0's shadow ray from inside is filtered by
//!   `Kt = 0.6`: `0.6·(0.7, 0.25, 0.25) = (0.42, 0.15, 0.15)`.
//! - `lessons/08-recursion.json` (`min_weight = 0.05`, `max_depth = 4`): at 70,80 the
//!   reflection of weight `0.85·0.1·0.1 = 0.0085` is cut; at 50,70 the rays of depth 5 end
//!   with `max_depth`.

use std::path::Path;

use whitted::geometry::Shape;
use whitted::ground::math::{Color, Vec3};
use whitted::ground::ray::RayKind;
use whitted::output::json::round_numbers;
use whitted::output::text;
use whitted::record::recorder::Outcome;
use whitted::stages::sampling::Sampling;
use whitted::tracer::render::trace_pixels;
use whitted::{scene, PixelTree, RayNode, Scene, Tracer};

/// What a pinned pixel's tree must show.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Property {
    /// The viewing ray hits nothing.
    Missed,
    /// The viewing ray hits an object.
    Hit,
    /// One hit has a blocked shadow ray and a lit one.
    BlockedAndLit,
    /// A shadow ray stopped by an opaque object.
    Blocked,
    /// A shadow ray dimmed by a transparent object.
    Filtered,
    /// A reflection ray that hits something.
    Reflected,
    /// A refraction ray enters an object and a refraction ray leaves it again.
    ThroughGlass,
    /// A refraction that cannot happen: total internal reflection.
    TotalInternalReflection,
    /// A branch not traced because of its weight.
    BelowMinWeight,
    /// A branch not traced because of its depth.
    MaxDepth,
    /// A hit with texture coordinates.
    Textured,
}

impl Property {
    fn holds(self, tree: &PixelTree) -> bool {
        let mut nodes = tree.nodes();
        match self {
            Self::Missed => tree.samples.iter().all(|s| s.outcome == Outcome::Missed),
            Self::Hit => tree.samples.iter().all(|s| s.hit.is_some()),
            Self::BlockedAndLit => nodes.any(|n| {
                let has = |o: Outcome| {
                    n.children
                        .iter()
                        .any(|c| c.kind == RayKind::Shadow && c.outcome == o)
                };
                has(Outcome::Blocked) && has(Outcome::Lit)
            }),
            Self::Blocked => nodes.any(|n| n.outcome == Outcome::Blocked),
            Self::Filtered => nodes.any(|n| n.outcome == Outcome::Filtered),
            Self::Reflected => nodes.any(|n| n.kind == RayKind::Reflection && n.hit.is_some()),
            Self::ThroughGlass => nodes.any(|n| {
                n.kind == RayKind::Refraction
                    && n.hit.as_ref().is_some_and(|h| h.inside)
                    && n.children.iter().any(|c| {
                        c.kind == RayKind::Refraction
                            && matches!(c.outcome, Outcome::Hit | Outcome::Missed)
                    })
            }),
            Self::TotalInternalReflection => {
                nodes.any(|n| n.outcome == Outcome::TotalInternalReflection)
            }
            Self::BelowMinWeight => nodes.any(|n| n.outcome == Outcome::BelowMinWeight),
            Self::MaxDepth => nodes.any(|n| n.outcome == Outcome::MaxDepth),
            Self::Textured => nodes.any(|n| n.hit.as_ref().is_some_and(|h| h.uv.is_some())),
        }
    }
}

/// A pinned pixel: scene, pixel, samples per side, and the properties its tree shows.
struct Pin {
    scene: &'static str,
    pixel: (u32, u32),
    samples: u32,
    properties: &'static [Property],
}

use Property::*;

/// The pinned pixels, found by [`search`] (first match in a coarse scan), at least one per
/// shipped scene.
const PINS: &[Pin] = &[
    Pin {
        scene: "scenes/shapes.json",
        pixel: (160, 120),
        samples: 1,
        properties: &[Hit],
    },
    Pin {
        scene: "scenes/lessons/01-camera.json",
        pixel: (0, 0),
        samples: 1,
        properties: &[Missed],
    },
    Pin {
        scene: "scenes/lessons/02-sphere.json",
        pixel: (0, 0),
        samples: 1,
        properties: &[Missed],
    },
    Pin {
        scene: "scenes/lessons/03-polygon.json",
        pixel: (100, 30),
        samples: 1,
        properties: &[Hit],
    },
    Pin {
        scene: "scenes/lessons/04-local.json",
        pixel: (70, 20),
        samples: 1,
        properties: &[Hit],
    },
    Pin {
        scene: "scenes/lessons/05-shadows.json",
        pixel: (40, 70),
        samples: 1,
        properties: &[Blocked],
    },
    Pin {
        scene: "scenes/lessons/05-shadows-moved-light.json",
        pixel: (100, 70),
        samples: 1,
        properties: &[Blocked],
    },
    Pin {
        scene: "scenes/lessons/10-far-sphere.json",
        pixel: (0, 0),
        samples: 1,
        properties: &[Hit],
    },
    Pin {
        scene: "scenes/lessons/11-far-away.json",
        pixel: (40, 30),
        samples: 1,
        properties: &[ThroughGlass],
    },
    Pin {
        scene: "scenes/lessons/07-eye-in-glass.json",
        pixel: (47, 30),
        samples: 1,
        properties: &[TotalInternalReflection],
    },
    Pin {
        scene: "scenes/lessons/07-glass-cube.json",
        pixel: (40, 10),
        samples: 1,
        properties: &[TotalInternalReflection],
    },
    Pin {
        scene: "scenes/lessons/06-reflection.json",
        pixel: (60, 60),
        samples: 1,
        properties: &[Reflected],
    },
    Pin {
        scene: "scenes/lessons/07-refraction.json",
        pixel: (70, 30),
        samples: 1,
        properties: &[ThroughGlass],
    },
    Pin {
        scene: "scenes/lessons/08-recursion.json",
        pixel: (70, 80),
        samples: 1,
        properties: &[BelowMinWeight],
    },
    Pin {
        scene: "scenes/lessons/08-recursion.json",
        pixel: (50, 70),
        samples: 1,
        properties: &[MaxDepth],
    },
    Pin {
        scene: "scenes/lessons/09-textures.json",
        pixel: (80, 20),
        samples: 1,
        properties: &[Textured],
    },
    Pin {
        scene: "scenes/cornell.json",
        pixel: (120, 150),
        samples: 1,
        properties: &[BlockedAndLit],
    },
    // Found by the same search restricted to the centre column (x = 150..170), where the
    // slice plane holds the refraction through the cube's top.
    Pin {
        scene: "scenes/glass-cube.json",
        pixel: (160, 60),
        samples: 1,
        properties: &[TotalInternalReflection, BelowMinWeight],
    },
    Pin {
        scene: "scenes/shadows.json",
        pixel: (80, 80),
        samples: 1,
        properties: &[Filtered],
    },
    Pin {
        scene: "scenes/textures.json",
        pixel: (70, 40),
        samples: 1,
        properties: &[Textured],
    },
    Pin {
        scene: "scenes/whitted-1980.json",
        pixel: (110, 60),
        samples: 1,
        properties: &[ThroughGlass],
    },
    Pin {
        scene: "scenes/whitted-1980.json",
        pixel: (110, 60),
        samples: 2,
        properties: &[ThroughGlass],
    },
];

fn load(path: &str) -> Scene {
    // Relative to the package root (where cargo runs tests), so the trees name the scene
    // as a student types it.
    assert!(
        Path::new(path).exists(),
        "run from the package root: {path}"
    );
    scene::load(Path::new(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn tracer(scene: &Scene, samples: u32) -> Tracer<'_> {
    let mut tracer = Tracer::new(scene);
    tracer.sampling = Sampling::Grid(samples);
    tracer
}

fn tree_of(scene: &Scene, pixel: (u32, u32), samples: u32) -> PixelTree {
    trace_pixels(&tracer(scene, samples), &[pixel]).remove(0)
}

/// The first pixel (row by row, every `step`-th pixel of every `step`-th row) whose tree
/// has `property`.
fn search(scene: &Scene, property: Property, step: u32) -> Option<(u32, u32)> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let pixels: Vec<(u32, u32)> = (0..h)
        .step_by(step as usize)
        .flat_map(|y| (0..w).step_by(step as usize).map(move |x| (x, y)))
        .collect();
    let trees = trace_pixels(&Tracer::new(scene), &pixels);
    trees
        .into_iter()
        .find(|t| property.holds(t))
        .map(|t| (t.pixel[0], t.pixel[1]))
}

#[test]
fn a_search_finds_a_pixel_for_every_property() {
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for pin in PINS {
        let scene = load(pin.scene);
        for &property in pin.properties {
            match search(&scene, property, 10) {
                Some(pixel) => found.push(format!("{} {property:?}: {pixel:?}", pin.scene)),
                None => missing.push(format!("{}: no pixel shows {property:?}", pin.scene)),
            }
        }
    }
    println!("{}", found.join("\n"));
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

#[test]
fn every_pinned_pixel_has_its_property() {
    for pin in PINS {
        let scene = load(pin.scene);
        let tree = tree_of(&scene, pin.pixel, pin.samples);
        for &property in pin.properties {
            assert!(
                property.holds(&tree),
                "{} {:?}: the tree does not show {property:?}",
                pin.scene,
                pin.pixel
            );
        }
    }
}

#[test]
fn every_shipped_scene_has_a_pinned_pixel() {
    for dir in ["scenes", "scenes/lessons"] {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let path = entry.path();
            if path.extension().is_some_and(|e| e == "json") {
                let name = path.to_string_lossy().into_owned();
                assert!(
                    PINS.iter().any(|p| p.scene == name),
                    "{name} has no pinned pixel"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Independent checks, node by node.

const TOLERANCE: f64 = 1e-9;

fn close(a: Vec3, b: Vec3, scale: f64) -> bool {
    (a - b).abs().max_element() <= TOLERANCE * scale.max(1.0)
}

fn child(node: &RayNode, kind: RayKind) -> Option<&RayNode> {
    node.children.iter().find(|c| c.kind == kind)
}

/// `Il = Ia·Kd·C + Σ over shadow rays: reaching · (Kd·C·(N·L) + Ksp·(R·V)^n)`, with
/// `R = 2(N·L)N − L`, written out here rather than through the tracer's functions.
fn expected_local(scene: &Scene, node: &RayNode) -> Color {
    let hit = node.hit.as_ref().unwrap();
    let material = scene.material_of(hit.object_index);
    let c = hit.surface_color;
    let n = hit.normal;
    let v = -node.direction.unwrap();
    let mut local = scene.ambient * material.kd * c;
    for shadow in node.children.iter().filter(|c| c.kind == RayKind::Shadow) {
        let light = &scene.lights[shadow.light.unwrap()];
        let l = (light.position - hit.point).normalize();
        let reaching = if shadow.outcome == Outcome::EffectOff {
            light.color
        } else {
            shadow.color
        };
        let n_dot_l = n.dot(l);
        let r = 2.0 * n_dot_l * n - l;
        let r_dot_v = r.dot(v);
        let highlight = if r_dot_v > 0.0 {
            material.specular * r_dot_v.powf(material.shininess)
        } else {
            0.0
        };
        local += reaching * (material.kd * c * n_dot_l + Color::splat(highlight));
    }
    local
}

/// Checks one node against the formulas; `parent` is the node whose hit spawned it.
#[allow(clippy::too_many_lines)]
fn check_node(scene: &Scene, node: &RayNode, parent: Option<&RayNode>, at: &str) {
    let at = format!("{at} {} depth {}", node.kind.name(), node.depth);
    for v in [node.origin, node.color]
        .into_iter()
        .chain(node.direction)
        .chain(node.local)
    {
        assert!(v.is_finite(), "{at}: not finite");
    }
    assert!(
        node.weight.is_finite() && node.weight >= 0.0,
        "{at}: weight"
    );

    // Unit directions.
    if let Some(d) = node.direction {
        assert!(
            (d.length() - 1.0).abs() < 1e-12,
            "{at}: |d| = {}",
            d.length()
        );
    }

    // The cuts say why, truthfully.
    match node.outcome {
        Outcome::BelowMinWeight => assert!(node.weight < scene.min_weight, "{at}"),
        Outcome::MaxDepth => assert!(node.depth > scene.max_depth, "{at}"),
        _ => {}
    }
    if !node.outcome.is_not_traced() {
        // A shadow ray belongs to its hit's local intensity: a hit at max_depth still
        // looks at its lights.
        let deepest = scene.max_depth + u32::from(node.kind == RayKind::Shadow);
        assert!(node.depth <= deepest, "{at}: traced beyond max_depth");
        assert!(
            node.weight >= scene.min_weight,
            "{at}: traced below min_weight"
        );
    }

    // Relations to the parent's hit.
    if let Some(parent) = parent {
        let hit = parent.hit.as_ref().unwrap();
        let material = scene.material_of(hit.object_index);
        let d = parent.direction.unwrap();
        let n = hit.normal;
        assert_eq!(node.depth, parent.depth + 1, "{at}");
        let tir = child(parent, RayKind::Refraction)
            .is_some_and(|r| r.outcome == Outcome::TotalInternalReflection);
        match node.kind {
            RayKind::Shadow => {
                assert_eq!(node.weight, parent.weight, "{at}");
                let light = &scene.lights[node.light.unwrap()];
                let l = (light.position - hit.point).normalize();
                assert!(
                    n.dot(l) > 0.0,
                    "{at}: a shadow ray to a light behind the surface"
                );
                if let Some(dir) = node.direction {
                    let to_light = (light.position - node.origin).normalize();
                    assert!(close(dir, to_light, 1e3), "{at}: not aimed at its light");
                }
                let passed = node.transmittance.unwrap_or(1.0);
                if node.outcome != Outcome::EffectOff {
                    assert!(close(node.color, light.color * passed, 1.0), "{at}");
                }
            }
            RayKind::Reflection => {
                let ks = if tir {
                    material.ks + material.kt
                } else {
                    material.ks
                };
                assert!(
                    (node.weight - parent.weight * ks).abs() < 1e-15,
                    "{at}: weight"
                );
                if let Some(r) = node.direction {
                    // r = d − 2 (d · n) n
                    let expected = d - 2.0 * d.dot(n) * n;
                    assert!(close(r, expected, 1e3), "{at}: not the mirror direction");
                }
            }
            RayKind::Refraction => {
                assert!(
                    (node.weight - parent.weight * material.kt).abs() < 1e-15,
                    "{at}: weight"
                );
                if let Some(snell) = &node.snell {
                    // Entering the object's medium, or leaving it.
                    if hit.inside {
                        assert_eq!(snell.eta_i, material.ior, "{at}");
                    } else {
                        assert_eq!(snell.eta_t, material.ior, "{at}");
                    }
                    let sin_i = d.cross(n).length();
                    assert!((snell.cos_i - (-d).dot(n)).abs() < 1e-12, "{at}: cos θi");
                    match node.direction {
                        Some(t) => {
                            // Snell's law: ηi sin θi = ηt sin θt, and T crosses the surface.
                            let sin_t = t.cross(n).length();
                            assert!(
                                (snell.eta_i * sin_i - snell.eta_t * sin_t).abs() < 1e-9,
                                "{at}: ηi sin θi = {} but ηt sin θt = {}",
                                snell.eta_i * sin_i,
                                snell.eta_t * sin_t
                            );
                            assert!(t.dot(n) < 0.0, "{at}: T does not cross the surface");
                        }
                        None if node.outcome == Outcome::TotalInternalReflection => {
                            assert!(
                                snell.eta_i / snell.eta_t * sin_i > 1.0 - 1e-12,
                                "{at}: TIR below the critical angle"
                            );
                        }
                        None => {}
                    }
                }
            }
            RayKind::Viewing => panic!("{at}: a viewing ray under a hit"),
        }
    }

    // A hit: on its object, where the ray says, and with the colour of the recursion.
    if let Some(hit) = &node.hit {
        let object = &scene.objects[hit.object_index];
        assert_eq!(hit.object, object.name, "{at}");
        assert!(hit.t > 0.0, "{at}: t ≤ 0");
        let d = node.direction.unwrap();
        let scale = hit.t + node.origin.abs().max_element();
        assert!(
            close(node.origin + hit.t * d, hit.point, 10.0 * scale),
            "{at}: p ≠ e + t·d"
        );
        assert!((hit.normal.length() - 1.0).abs() < 1e-12, "{at}: |n|");
        assert!(hit.normal.dot(d) <= 0.0, "{at}: n does not face the ray");
        match &object.shape {
            Shape::Sphere(s) => {
                let r = (hit.point - s.center).length();
                assert!(
                    (r - s.radius).abs() < 1e-9 * s.radius.max(1.0),
                    "{at}: |p − c| = {r}, R = {}",
                    s.radius
                );
            }
            Shape::Polygon(p) => {
                let off = (hit.point - p.vertices[0]).dot(p.normal);
                assert!(off.abs() < 1e-9, "{at}: {off} off the polygon's plane");
            }
            Shape::Triangle(t) => {
                let off = (hit.point - t.vertices[0]).dot(t.normal);
                assert!(off.abs() < 1e-9, "{at}: {off} off the triangle's plane");
            }
            Shape::Cylinder(c) => {
                let n = whitted::geometry::cylinder::cylinder_normal(c, hit.point);
                let f = hit.point - c.frame.base;
                let r = (f - f.dot(c.frame.axis) * c.frame.axis).length();
                assert!(
                    (r - c.radius).abs() < 1e-9 * c.radius.max(1.0),
                    "{at}: r = {r}"
                );
                assert!((n.length() - 1.0).abs() < 1e-12, "{at}");
            }
            Shape::Cone(c) => {
                let f = hit.point - c.frame.base;
                let z = f.dot(c.frame.axis);
                let r = (f - z * c.frame.axis).length();
                let expected = c.base_radius - c.slope() * z;
                assert!(
                    (r - expected).abs() < 1e-9 * c.base_radius.max(1.0),
                    "{at}: r = {r}"
                );
            }
        }
        let local = node.local.expect("a hit has a local intensity");
        assert!(
            close(local, expected_local(scene, node), 1.0),
            "{at}: Il = {local} but the formula gives {}",
            expected_local(scene, node)
        );
        // color = Il + Ks·Is + Kt·It, with Ks + Kt on the reflection on TIR.
        let material = scene.material_of(hit.object_index);
        let reflection = child(node, RayKind::Reflection);
        let refraction = child(node, RayKind::Refraction);
        let tir = refraction.is_some_and(|r| r.outcome == Outcome::TotalInternalReflection);
        let (ks, kt) = if tir {
            (reflection.map_or(0.0, |r| r.weight / node.weight), 0.0)
        } else {
            (material.ks, material.kt)
        };
        if tir {
            assert!(
                (ks - (material.ks + material.kt)).abs() < 1e-12,
                "{at}: on TIR the reflection carries Ks + Kt"
            );
        }
        let is = reflection.map_or(Color::ZERO, |r| r.color);
        let it = refraction.map_or(Color::ZERO, |r| r.color);
        let expected = local + ks * is + kt * it;
        assert!(
            close(node.color, expected, 1.0),
            "{at}: color {} ≠ Il + Ks·Is + Kt·It = {expected}",
            node.color
        );
        if material.ks > 0.0 || tir {
            assert!(reflection.is_some(), "{at}: no reflection branch");
        }
        if material.kt > 0.0 {
            assert!(refraction.is_some(), "{at}: no refraction branch");
        }
    } else if node.kind != RayKind::Shadow {
        match node.outcome {
            Outcome::Missed => assert_eq!(node.color, scene.background, "{at}"),
            o if o.is_not_traced() => assert_eq!(node.color, Color::ZERO, "{at}"),
            o => panic!("{at}: {o:?} without a hit"),
        }
        assert!(node.children.is_empty(), "{at}: children without a hit");
    }

    for c in &node.children {
        check_node(scene, c, Some(node), &at);
    }
}

fn check_tree(scene: &Scene, tree: &PixelTree, samples: u32) {
    let at = format!("{} {:?}", tree.scene, tree.pixel);
    assert_eq!(tree.samples.len() as u32, samples * samples, "{at}");
    // The pixel is the mean of its samples.
    let mean = tree.samples.iter().map(|s| s.color).sum::<Color>() / tree.samples.len() as f64;
    assert!(
        close(tree.color, mean, 1.0),
        "{at}: {} ≠ mean {mean}",
        tree.color
    );
    for sample in &tree.samples {
        assert_eq!(sample.kind, RayKind::Viewing, "{at}");
        assert_eq!((sample.depth, sample.weight), (1, 1.0), "{at}");
        assert_eq!(sample.origin, scene.camera.eye, "{at}");
        let [sx, sy] = sample
            .sample
            .expect("a viewing ray knows its image position");
        assert!(
            sx >= f64::from(tree.pixel[0]) && sx < f64::from(tree.pixel[0] + 1),
            "{at}: sample outside the pixel"
        );
        assert!(sy >= f64::from(tree.pixel[1]) && sy < f64::from(tree.pixel[1] + 1));
        check_node(scene, sample, None, &at);
    }
    check_ids_and_contributions(scene, tree, &at);
}

/// Ids count the nodes in pre-order from 1; each node's contribution is its own term times
/// its weight and its sample's share of the pixel, worked out here from the scene; and the
/// contributions add up to the pixel.
fn check_ids_and_contributions(scene: &Scene, tree: &PixelTree, at: &str) {
    let ids: Vec<u32> = tree.nodes().map(|n| n.id).collect();
    let expected: Vec<u32> = (1..=ids.len() as u32).collect();
    assert_eq!(ids, expected, "{at}: ids are not 1..N in pre-order");
    let share = 1.0 / tree.samples.len() as f64;
    let mut total = Color::ZERO;
    for sample in &tree.samples {
        let mut stack = vec![(sample, None::<&RayNode>)];
        while let Some((node, parent)) = stack.pop() {
            stack.extend(node.children.iter().map(|c| (c, Some(node))));
            let own = match (node.kind, node.outcome) {
                (_, Outcome::Missed) => scene.background,
                (RayKind::Shadow, _) => {
                    let parent = parent.expect("a shadow ray has a parent");
                    let hit = parent.hit.as_ref().unwrap();
                    let material = scene.material_of(hit.object_index);
                    let light = &scene.lights[node.light.unwrap()];
                    let reaching = if node.outcome == Outcome::EffectOff {
                        light.color
                    } else {
                        node.color
                    };
                    let n = hit.normal;
                    let l = (light.position - hit.point).normalize();
                    let v = -parent.direction.unwrap();
                    let r_dot_v = (2.0 * n.dot(l) * n - l).dot(v);
                    let highlight = if r_dot_v > 0.0 {
                        material.specular * r_dot_v.powf(material.shininess)
                    } else {
                        0.0
                    };
                    reaching
                        * (material.kd * hit.surface_color * n.dot(l) + Color::splat(highlight))
                }
                (_, Outcome::Hit) => {
                    let hit = node.hit.as_ref().unwrap();
                    scene.ambient * scene.material_of(hit.object_index).kd * hit.surface_color
                }
                _ => Color::ZERO,
            };
            let expected = own * node.weight * share;
            assert!(
                close(node.contribution, expected, 1.0),
                "{at} #{}: contribution {} ≠ {expected}",
                node.id,
                node.contribution
            );
            total += node.contribution;
        }
    }
    assert!(
        close(total, tree.color, 1.0),
        "{at}: contributions add up to {total}, the pixel is {}",
        tree.color
    );
}

#[test]
fn every_node_of_every_pinned_tree_obeys_the_formulas() {
    let mut nodes = 0;
    for pin in PINS {
        let scene = load(pin.scene);
        let tree = tree_of(&scene, pin.pixel, pin.samples);
        check_tree(&scene, &tree, pin.samples);
        nodes += tree.nodes().count();
    }
    assert!(nodes > 100, "only {nodes} nodes checked");
}

#[test]
fn the_checks_can_fail() {
    // A tree with one number changed must be caught.
    let scene = load("scenes/whitted-1980.json");
    let mut tree = tree_of(&scene, (110, 130), 1);
    tree.samples[0].children[0].color *= 0.5;
    let wrong = std::panic::catch_unwind(|| check_tree(&scene, &tree, 1));
    assert!(wrong.is_err(), "a changed shadow colour passed the checks");
    let mut tree = tree_of(&scene, (110, 130), 1);
    if let Some(hit) = tree.samples[0].hit.as_mut() {
        hit.point.x += 1e-3;
    }
    assert!(std::panic::catch_unwind(|| check_tree(&scene, &tree, 1)).is_err());
    let mut tree = tree_of(&scene, (110, 130), 1);
    tree.samples[0].children[0].contribution *= 2.0;
    assert!(
        std::panic::catch_unwind(|| check_tree(&scene, &tree, 1)).is_err(),
        "a changed contribution passed the checks"
    );
    let mut tree = tree_of(&scene, (110, 130), 1);
    tree.samples[0].children[0].id += 1;
    assert!(
        std::panic::catch_unwind(|| check_tree(&scene, &tree, 1)).is_err(),
        "a changed id passed the checks"
    );
}

// ---------------------------------------------------------------------------------------
// Snapshots.

fn snapshot_name(pin: &Pin) -> String {
    let stem = pin
        .scene
        .trim_start_matches("scenes/")
        .trim_end_matches(".json")
        .replace('/', "-");
    let samples = if pin.samples == 1 {
        String::new()
    } else {
        format!("_{}x{}", pin.samples, pin.samples)
    };
    format!("{stem}_{}_{}{samples}", pin.pixel.0, pin.pixel.1)
}

#[test]
fn pinned_trees_match_their_snapshots() {
    let mut seen = std::collections::HashSet::new();
    for pin in PINS {
        let name = snapshot_name(pin);
        if !seen.insert(name.clone()) {
            continue;
        }
        let scene = load(pin.scene);
        let tree = tree_of(&scene, pin.pixel, pin.samples);
        let mut json = serde_json::to_value(&tree).unwrap();
        round_numbers(&mut json, 6);
        insta::assert_json_snapshot!(name, json);
    }
}

#[test]
fn the_text_tree_matches_its_snapshot() {
    let scene = load("scenes/glass-cube.json");
    let tree = tree_of(&scene, (160, 60), 1);
    insta::assert_snapshot!("text_glass-cube_160_60", text::tree_text(&tree));
}

// ---------------------------------------------------------------------------------------
