//! `whitted explain`, stage by stage: insta snapshots of chosen pixels of the lesson scenes,
//! each checked against an independent computation here (the quadratic solved by hand,
//! the plane and edge tests, Snell's law, the checkerboard parity, the final sum against
//! the rendered pixel), and the `whitted stages` picture committed for the README.

use std::path::Path;

use whitted::ground::math::{Color, Vec3};
use whitted::record::recorder::NoRecorder;
use whitted::teach::explain::{explain, to_text, Calc, Explanation, Stage, Step};
use whitted::tracer::render::{render, trace_pixels, RenderOptions};
use whitted::{scene, Tracer};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> whitted::Scene {
    let mut scene = scene::load(&root().join("scenes").join(name)).unwrap();
    // Print the path as the lessons do, whatever the working folder.
    scene.path = Some(Path::new("scenes").join(name));
    scene
}

fn explained(scene: &whitted::Scene, x: u32, y: u32) -> Explanation {
    let tracer = Tracer::new(scene);
    let tree = &trace_pixels(&tracer, &[(x, y)])[0];
    explain(&tracer, tree)
}

fn steps(e: &Explanation, stage: Stage) -> Vec<&Step> {
    e.steps.iter().filter(|s| s.stage == stage).collect()
}

fn calc<'a>(step: &'a Step, starts: &str) -> &'a Calc {
    step.calcs
        .iter()
        .find(|c| c.formula.starts_with(starts))
        .unwrap_or_else(|| panic!("no calc {starts:?} in {:?}", step.title))
}

/// The viewing ray through the centre of pixel (x, y), computed here from the scene file's
/// camera fields, independently of `Camera`.
fn viewing_direction(scene: &whitted::Scene, x: u32, y: u32) -> Vec3 {
    let cam = &scene.camera;
    let (w, h) = (f64::from(cam.width), f64::from(cam.height));
    let half = (cam.fov_deg.to_radians() / 2.0).tan();
    let u = ((2.0 * (f64::from(x) + 0.5)) / w - 1.0) * half * w / h;
    let v = (1.0 - (2.0 * (f64::from(y) + 0.5)) / h) * half;
    (cam.forward + u * cam.right + v * cam.up).normalize()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn camera_viewing_ray_of_lesson_1() {
    let scene = load("lessons/01-camera.json");
    let e = explained(&scene, 3, 2);
    let camera = steps(&e, Stage::Camera);
    insta::assert_snapshot!("camera_01_3_2", to_text(&e.clone().only(&[Stage::Camera])));
    let d = calc(camera[1], "d = ").value.clone();
    let expected = viewing_direction(&scene, 3, 2);
    assert!(close(d[0], expected.x) && close(d[1], expected.y) && close(d[2], expected.z));
    // Pixel (3, 2) is left of and above the centre: looking along +z with right = −x.
    assert!(d[0] > 0.0 && d[1] > 0.0);
}

#[test]
fn sphere_test_of_lesson_2_solves_the_quadratic() {
    let scene = load("lessons/02-sphere.json");
    let e = explained(&scene, 80, 60);
    insta::assert_snapshot!(
        "sphere_02_80_60",
        to_text(&e.clone().only(&[Stage::Sphere]))
    );
    let test = steps(&e, Stage::Sphere)[0];
    let (a, b, c) = (
        calc(test, "A =").value[0],
        calc(test, "B =").value[0],
        calc(test, "C =").value[0],
    );
    // Independently: e = (0, 0, −5), c = 0, R = 1, d from the camera.
    let d = viewing_direction(&scene, 80, 60);
    let f = Vec3::new(0.0, 0.0, -5.0);
    assert!(close(a, 1.0));
    assert!(close(b, 2.0 * d.dot(f)));
    assert!(close(c, 24.0));
    let disc = calc(test, "B² − 4C").value[0];
    assert!(close(disc, b * b - 4.0 * c) && disc > 0.0);
    let t = calc(test, "t =").value.clone();
    for root in &t {
        assert!(
            close(root * root + b * root + c, 0.0),
            "t = {root} solves t² + Bt + C = 0"
        );
    }
    assert!(t[0] < t[1] && t[0] > 0.0);
    // The kept root is the tree's t.
    let tree = &trace_pixels(&Tracer::new(&scene), &[(80, 60)])[0];
    assert!(close(tree.samples[0].hit.as_ref().unwrap().t, t[0]));
    assert!(test
        .verdict
        .as_deref()
        .unwrap()
        .contains("t0 = 4.0002 > 0 is kept"));
}

#[test]
fn sphere_miss_says_so() {
    let scene = load("lessons/02-sphere.json");
    let e = explained(&scene, 5, 5);
    let test = steps(&e, Stage::Sphere)[0];
    assert!(calc(test, "B² − 4C").value[0] < 0.0);
    assert!(test.verdict.as_deref().unwrap().contains("misses"));
    insta::assert_snapshot!("sphere_02_5_5", to_text(&e.only(&[Stage::Sphere])));
}

#[test]
fn polygon_test_of_lesson_3_checks_every_edge() {
    let scene = load("lessons/03-polygon.json");
    let e = explained(&scene, 103, 67);
    insta::assert_snapshot!(
        "polygon_03_103_67",
        to_text(&e.clone().only(&[Stage::Polygon]))
    );
    let tests = steps(&e, Stage::Polygon);
    let triangle = tests[0];
    // Independently: the plane of the triangle and the ray.
    let p = [
        Vec3::new(-0.7, 1.3, 0.0),
        Vec3::new(0.8, -1.0, 0.0),
        Vec3::new(-2.2, -1.0, 0.5),
    ];
    let n = (p[1] - p[0]).cross(p[2] - p[0]);
    let eye = Vec3::new(0.0, 0.0, -5.0);
    let d = viewing_direction(&scene, 103, 67);
    let t = (p[0] - eye).dot(n) / d.dot(n);
    assert!(close(calc(triangle, "t =").value[0], t));
    let pt = eye + t * d;
    for i in 0..3 {
        let q = n.cross(p[(i + 1) % 3] - p[i]);
        let side = calc(triangle, &format!("(pt − p{i})")).value[0];
        assert!(close(side, (pt - p[i]).dot(q)) && side >= 0.0);
    }
    assert!(triangle
        .verdict
        .as_deref()
        .unwrap()
        .starts_with("inside every edge"));
    // The pentagon is behind the triangle here but its edges say whether the line meets it.
    assert!(tests[2].title.contains("closest hit: \"triangle\""));
}

#[test]
fn shading_of_lesson_4_adds_up_to_the_local_intensity() {
    let scene = load("lessons/04-local.json");
    let e = explained(&scene, 70, 45);
    insta::assert_snapshot!(
        "shading_04_70_45",
        to_text(&e.clone().only(&[Stage::Shading]))
    );
    let shading = steps(&e, Stage::Shading);
    // Ambient by hand: Ia · Kd · Cd = 0.1 · 0.7 · (0.8, 0.15, 0.15).
    let ambient = &shading[0].calcs[0].value;
    assert!(close(ambient[0], 0.1 * 0.7 * 0.8) && close(ambient[1], 0.1 * 0.7 * 0.15));
    // Each light: Ij · (Kd Cd (n·L) + Ksp (Rl·V)^α), recomputed from n·L and Rl·V here.
    let mut il = Color::new(ambient[0], ambient[1], ambient[2]);
    let lights: Vec<_> = shading
        .iter()
        .filter(|s| s.title.contains("diffuse"))
        .collect();
    assert_eq!(lights.len(), 2);
    let colors = [Color::splat(0.9), Color::new(0.3, 0.3, 0.6)];
    let shadow = steps(&e, Stage::Shadow);
    for (j, step) in lights.iter().enumerate() {
        let nl = calc(shadow[j], "n · L").value[0];
        let rv = calc(step, "Rl = ").value[3];
        let highlight = if rv > 0.0 { 0.5 * rv.powf(40.0) } else { 0.0 };
        let term = colors[j] * (0.7 * nl * Color::new(0.8, 0.15, 0.15) + Color::splat(highlight));
        il += term;
    }
    let total = &shading.last().unwrap().calcs[0].value;
    assert!(close(total[0], il.x) && close(total[1], il.y) && close(total[2], il.z));
    let tree = &trace_pixels(&Tracer::new(&scene), &[(70, 45)])[0];
    assert_eq!(
        tree.samples[0].local,
        Some(Color::new(total[0], total[1], total[2]))
    );
}

#[test]
fn shadow_rays_of_lesson_5_lit_and_blocked() {
    let scene = load("lessons/05-shadows.json");
    let blocked = explained(&scene, 90, 80);
    insta::assert_snapshot!(
        "shadow_05_90_80",
        to_text(&blocked.clone().only(&[Stage::Shadow]))
    );
    let step = steps(&blocked, Stage::Shadow)[0];
    assert!(step
        .verdict
        .as_deref()
        .unwrap()
        .contains("blocked by \"ball\": S = 0"));
    // Independently: the segment from the floor point to the light passes within R of the
    // ball's centre.
    let p = blocked
        .steps
        .iter()
        .find(|s| s.title.starts_with("the closest hit"))
        .unwrap();
    let p = &p.calcs[0].value;
    let (p, light, c) = (
        Vec3::new(p[0], p[1], p[2]),
        Vec3::new(-2.0, 5.0, -2.0),
        Vec3::new(0.0, 0.8, 0.0),
    );
    let l = (light - p).normalize();
    let along = (c - p).dot(l);
    assert!(((c - p) - along * l).length() < 0.8 && along > 0.0);
    let lit = explained(&scene, 60, 90);
    assert!(steps(&lit, Stage::Shadow)[0]
        .verdict
        .as_deref()
        .unwrap()
        .contains("S = 1"));
}

#[test]
fn reflection_of_lesson_6_mirrors_about_the_normal() {
    let scene = load("lessons/06-reflection.json");
    let e = explained(&scene, 80, 50);
    insta::assert_snapshot!(
        "reflection_06_80_50",
        to_text(&e.clone().only(&[Stage::Reflection]))
    );
    let step = steps(&e, Stage::Reflection)[0];
    let r = &calc(step, "Rs = ").value;
    let r = Vec3::new(r[0], r[1], r[2]);
    let tree = &trace_pixels(&Tracer::new(&scene), &[(80, 50)])[0];
    let node = &tree.samples[0];
    let (d, n) = (node.direction.unwrap(), node.hit.as_ref().unwrap().normal);
    // Angle of incidence = angle of reflection, in the plane of d and n, unit length.
    assert!(close(r.dot(n), -d.dot(n)) && close(r.length(), 1.0));
    // The part along the surface is kept: Rs × n = d × n.
    assert!((r.cross(n) - d.cross(n)).length() < 1e-12);
    assert!(close(calc(step, "weight'").value[0], 0.8));
    let child = node
        .children
        .iter()
        .find(|c| c.kind == whitted::ground::ray::RayKind::Reflection)
        .unwrap();
    assert!((child.direction.unwrap() - r).length() < 1e-12);
}

#[test]
fn reflection_cut_by_max_depth_in_lesson_8() {
    let scene = load("lessons/08-recursion.json");
    let e = explained(&scene, 65, 61);
    let cut: Vec<_> = steps(&e, Stage::Reflection)
        .into_iter()
        .chain(steps(&e, Stage::Refraction))
        .filter_map(|s| s.verdict.clone())
        .filter(|v| v.starts_with("not traced"))
        .collect();
    assert!(cut.iter().any(|v| v.contains("max_depth = 4")), "{cut:?}");
    assert!(
        cut.iter().any(|v| v.contains("< MinWeight = 0.0500")),
        "{cut:?}"
    );
    insta::assert_snapshot!("recursion_08_65_61", cut.join("\n"));
}

#[test]
fn refraction_of_lesson_7_obeys_snell() {
    let scene = load("lessons/07-refraction.json");
    let e = explained(&scene, 80, 60);
    insta::assert_snapshot!(
        "refraction_07_80_60",
        to_text(&e.clone().only(&[Stage::Refraction]))
    );
    let traced: Vec<_> = steps(&e, Stage::Refraction)
        .into_iter()
        .filter(|s| s.title.starts_with("the refraction ray #") && s.calcs.len() > 4)
        .collect();
    assert!(traced.len() >= 2);
    for step in traced {
        let sides = &calc(step, "ηi sin θi").value;
        assert!(
            close(sides[0], sides[1]),
            "Snell: {} = {}",
            sides[0],
            sides[1]
        );
        let eta = &calc(step, "ηi, ηt").value;
        let cos_i = calc(step, "cos θi").value[0];
        let k = calc(step, "k = ").value[0];
        assert!(close(
            k,
            1.0 - (eta[0] / eta[1]).powi(2) * (1.0 - cos_i * cos_i)
        ));
    }
}

#[test]
fn total_internal_reflection_in_the_glass_cube() {
    let scene = load("lessons/07-glass-cube.json");
    let e = explained(&scene, 40, 10);
    let tir: Vec<_> = steps(&e, Stage::Refraction)
        .into_iter()
        .filter(|s| {
            s.verdict
                .as_deref()
                .is_some_and(|v| v.contains("total internal reflection"))
        })
        .collect();
    assert!(!tir.is_empty());
    let step = tir[0];
    // Independently: beyond the critical angle asin(1/1.5), i.e. cos θi < √(1 − 1/1.5²).
    let cos_i = calc(step, "cos θi").value[0];
    assert!(cos_i < (1.0 - 1.0 / 2.25f64).sqrt());
    assert!(calc(step, "k = ").value[0] < 0.0);
    let only = Explanation {
        steps: vec![step.clone()],
        ..e.clone()
    };
    insta::assert_snapshot!("refraction_07_glass_cube_40_10", to_text(&only));
}

#[test]
fn checker_texture_of_lesson_9() {
    let scene = load("lessons/09-textures.json");
    let e = explained(&scene, 30, 105);
    insta::assert_snapshot!(
        "texture_09_30_105",
        to_text(&e.clone().only(&[Stage::Texture]))
    );
    let step = steps(&e, Stage::Texture)[0];
    let uv = &step.calcs[0].value;
    // Independently: size 1, even = red where ⌊u⌋ + ⌊v⌋ is even.
    let even = (uv[0].floor() + uv[1].floor()).rem_euclid(2.0) == 0.0;
    let texel = &step.calcs[1].value;
    assert_eq!(texel[1] < 0.5, even, "even squares are red (1, 0.1, 0.1)");
    let image = explained(&scene, 80, 40);
    insta::assert_snapshot!("texture_09_80_40", to_text(&image.only(&[Stage::Texture])));
}

/// The last step of every explanation is the pixel's colour; it equals the rendered pixel.
#[test]
fn the_sum_equals_the_rendered_pixel() {
    let cases = [
        ("lessons/02-sphere.json", 80, 60),
        ("lessons/06-reflection.json", 80, 50),
        ("lessons/07-refraction.json", 80, 60),
        ("lessons/07-glass-cube.json", 40, 10),
        ("lessons/08-recursion.json", 80, 75),
        ("lessons/09-textures.json", 30, 105),
    ];
    for (name, x, y) in cases {
        let scene = load(name);
        let e = explained(&scene, x, y);
        let (image, NoRecorder) =
            render::<NoRecorder>(&Tracer::new(&scene), RenderOptions::default()).unwrap();
        let last = e.steps.last().unwrap();
        assert_eq!(last.stage, Stage::Sum);
        let v = &last.calcs[0].value;
        assert_eq!(
            Color::new(v[0], v[1], v[2]),
            image.get(x, y),
            "{name} {x},{y}"
        );
        assert!(
            e.steps
                .iter()
                .all(|s| s.note.as_deref().is_none_or(|n| !n.contains("colour"))),
            "{name}: sums agree"
        );
        // The first viewing ray's sum step is color = Il + Ks·Is + Kt·It with the tree's numbers.
        let sum = e
            .steps
            .iter()
            .rev()
            .find(|s| s.ray == "viewing" && s.stage == Stage::Sum)
            .unwrap();
        if let Some(c) = sum.calcs.first() {
            assert_eq!(c.formula, "color = Il + Ks·Is + Kt·It");
        }
    }
}

#[test]
fn every_number_is_finite_in_json() {
    let scene = load("lessons/08-recursion.json");
    let e = explained(&scene, 80, 75);
    let json = whitted::teach::explain::to_json(&e).unwrap();
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(value["steps"].as_array().unwrap().len() > 10);
    assert!(!json.contains("NaN") && !json.contains("inf"));
}

/// The strip in the README is what `whitted stages` makes today, within 1/255.
#[test]
fn the_committed_stage_strip_is_current() {
    let scene = load("whitted-1980.json").with_size(200, 150);
    let tracer = Tracer::new(&scene);
    let sheet = whitted::teach::strip::stages_image(&tracer, RenderOptions::default()).unwrap();
    let bytes = whitted::output::png::to_rgb8(&sheet, false);
    let committed = image::open(root().join("lessons/images/stages-whitted-1980.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(
        (committed.width(), committed.height()),
        (sheet.width, sheet.height)
    );
    let worst = committed
        .as_raw()
        .iter()
        .zip(&bytes)
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    assert!(worst <= 1, "the strip differs by {worst}/255: run `whitted stages scenes/whitted-1980.json --width 200 --height 150 -o lessons/images/stages-whitted-1980.png`");
}

/// Every function a lesson names as `` `src/file.rs: name` `` exists in that file.
#[test]
fn functions_named_in_the_lessons_exist() {
    let mut named = 0;
    for entry in std::fs::read_dir(root().join("lessons")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "md") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        for piece in text.split('`').skip(1).step_by(2) {
            let Some((file, function)) = piece.split_once(".rs: ") else {
                continue;
            };
            let file = format!("{file}.rs");
            let name = function.rsplit("::").next().unwrap();
            let source = std::fs::read_to_string(root().join(&file))
                .unwrap_or_else(|e| panic!("{}: {file}: {e}", path.display()));
            let found = whitted::teach::explain::formulas::doc_comment_of(&source, name).is_some()
                || source.contains(&format!("pub struct {name}"))
                || source.contains(&format!("pub trait {name}"));
            assert!(found, "{}: no {function} in {file}", path.display());
            named += 1;
        }
    }
    assert!(named >= 20, "the lessons name {named} functions");
}

#[test]
fn markdown_shows_the_tex_formula_and_the_numbers() {
    let scene = load("lessons/02-sphere.json");
    let e = explained(&scene, 80, 60).only(&[Stage::Sphere]);
    let md = whitted::teach::explain::to_markdown(&e);
    assert!(md.contains("$$ A = x_d^2 + y_d^2 + z_d^2"));
    insta::assert_snapshot!("markdown_02_80_60", md);
}

fn whitted_cmd(args: &[&str], folder: &Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(folder)
        .output()
        .unwrap()
}

#[test]
fn the_commands_fail_cleanly_on_bad_input() {
    let folder = std::env::temp_dir().join(format!("whitted-explain-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let scene = root().join("scenes/lessons/02-sphere.json");
    let scene = scene.to_str().unwrap();
    let outside = whitted_cmd(&["explain", scene, "--pixel", "160,0"], &folder);
    assert_eq!(outside.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&outside.stderr).starts_with("error: pixel 160,0 is outside"));
    let missing = whitted_cmd(&["explain", "nope.json", "--pixel", "0,0"], &folder);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nope.json"));
    let nowhere = whitted_cmd(&["stages", scene, "-o", "no/such/folder/s.png"], &folder);
    assert_eq!(nowhere.status.code(), Some(1));
    let made = whitted_cmd(
        &[
            "stages", scene, "--width", "40", "--height", "30", "-o", "s.png",
        ],
        &folder,
    );
    assert_eq!(made.status.code(), Some(0));
    let strip = image::open(folder.join("s.png")).unwrap();
    // Hit or miss, local, + shadows: three 40-pixel panels with 4-pixel gaps.
    assert_eq!(
        (strip.width(), strip.height()),
        (3 * 40 + 4 * 4, 30 + 13 + 8)
    );
    let json = whitted_cmd(
        &[
            "explain", scene, "--pixel", "80,60", "--format", "json", "--stage", "sum",
        ],
        &folder,
    );
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert!(value["steps"]
        .as_array()
        .unwrap()
        .iter()
        .all(|s| s["stage"] == "sum"));
    let _ = std::fs::remove_dir_all(&folder);
}

/// Each lesson has a figure, a checked command, at least three exercises and its answers.
#[test]
fn every_lesson_has_a_figure_commands_exercises_and_answers() {
    let mut lessons = 0;
    for entry in std::fs::read_dir(root().join("lessons")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if !name.ends_with(".md") || name == "README.md" {
            continue;
        }
        lessons += 1;
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("```console\n$ whitted "),
            "{name}: no checked command"
        );
        let exercises = text
            .split("## Exercises")
            .nth(1)
            .unwrap_or_else(|| panic!("{name}: no exercises"));
        for n in ["1. ", "2. ", "3. "] {
            assert!(
                exercises.contains(&format!("\n{n}")),
                "{name}: exercise {n}missing"
            );
        }
        assert!(
            root().join("lessons/answers").join(&name).is_file(),
            "{name}: no answers"
        );
        if name != "00-notation.md" {
            // A markdown image `![..](images/F)` or an HTML one `<img src="images/F" ..>`.
            let file = text
                .split("](images/")
                .nth(1)
                .and_then(|f| f.split(')').next())
                .or_else(|| {
                    text.split("src=\"images/")
                        .nth(1)
                        .and_then(|f| f.split('"').next())
                })
                .unwrap_or_else(|| panic!("{name}: no figure"));
            assert!(
                root().join("lessons/images").join(file).is_file(),
                "{name}: {file} missing"
            );
        }
    }
    // Notation, the nine stages of the lecture, numerical stability, accuracy and its cost,
    // acceleration, debugging a pixel in the browser, a gallery of student bugs.
    assert_eq!(lessons, 15);
}

/// Every pixel of every shipped scene, at 16×12: no panic, only finite numbers, and the
/// explanation's last step is the rendered pixel.
#[test]
fn every_pixel_of_every_scene_explains_to_its_colour() {
    let mut names = vec![
        "whitted-1980.json".to_string(),
        "cornell.json".to_string(),
        "glass-cube.json".to_string(),
        "shadows.json".to_string(),
        "textures.json".to_string(),
    ];
    for entry in std::fs::read_dir(root().join("scenes/lessons")).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        names.push(format!("lessons/{name}"));
    }
    for name in names {
        let scene = load(&name).with_size(16, 12);
        let tracer = Tracer::new(&scene);
        let (image, NoRecorder) = render::<NoRecorder>(&tracer, RenderOptions::default()).unwrap();
        let pixels: Vec<_> = (0..12).flat_map(|y| (0..16).map(move |x| (x, y))).collect();
        for (tree, &(x, y)) in trace_pixels(&tracer, &pixels).iter().zip(&pixels) {
            let e = explain(&tracer, tree);
            for step in &e.steps {
                for c in &step.calcs {
                    assert!(c.value.iter().all(|v| v.is_finite()), "{name} {x},{y}");
                    assert!(
                        !c.result.contains("NaN") && !c.result.contains("inf"),
                        "{name} {x},{y}"
                    );
                }
            }
            let v = &e.steps.last().unwrap().calcs[0].value;
            assert_eq!(
                Color::new(v[0], v[1], v[2]),
                image.get(x, y),
                "{name} {x},{y}"
            );
            let sums_agree = e
                .steps
                .iter()
                .all(|s| s.stage != Stage::Sum || s.note.is_none());
            assert!(sums_agree, "{name} {x},{y}: a sum differs from the tree");
        }
    }
}

/// Every ray-tree figure in `lessons/images/` is what the command in its caption makes
/// today, byte for byte: a caption `` `whitted trace SCENE --pixel X,Y ... --svg images/F.svg` ``
/// is run in a scratch folder where `scenes/` is the shipped scenes, and every SVG that
/// `whitted trace` draws has such a caption.
#[test]
fn every_ray_tree_figure_is_what_its_caption_makes() {
    let folder = std::env::temp_dir().join(format!("whitted-figures-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(folder.join("images")).unwrap();
    std::os::unix::fs::symlink(root().join("scenes"), folder.join("scenes")).unwrap();
    let mut captioned = std::collections::BTreeSet::new();
    let mut lessons: Vec<_> = ["lessons", "lessons/answers"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(root().join(dir)).unwrap())
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    lessons.sort();
    for full in lessons {
        let text = std::fs::read_to_string(&full).unwrap();
        let path = full.strip_prefix(root()).unwrap_or(&full);
        for piece in text.split('`').skip(1).step_by(2) {
            let Some(args) = piece.strip_prefix("whitted trace ") else {
                continue;
            };
            let args: Vec<&str> = std::iter::once("trace")
                .chain(args.split_whitespace())
                .collect();
            let Some(file) = args
                .windows(2)
                .find(|w| w[0] == "--svg")
                .and_then(|w| w[1].strip_prefix("images/"))
            else {
                continue;
            };
            let run = whitted_cmd(&args, &folder);
            assert!(
                run.status.success(),
                "{}: `{piece}` failed: {}",
                path.display(),
                String::from_utf8_lossy(&run.stderr)
            );
            let made = std::fs::read(folder.join("images").join(file)).unwrap();
            let committed = std::fs::read(root().join("lessons/images").join(file))
                .unwrap_or_else(|e| panic!("{}: images/{file}: {e}", path.display()));
            assert!(
                made == committed,
                "{}: images/{file} is not what its caption makes today: from the repository's \
                 folder, run `{}` with `--svg lessons/images/{file}`",
                path.display(),
                piece
            );
            captioned.insert(file.to_string());
        }
    }
    // Every tree figure has its command beside it.
    for entry in std::fs::read_dir(root().join("lessons/images")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        if !name.ends_with(".svg") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        if text.contains("<title>Ray tree of pixel") {
            assert!(
                captioned.contains(&name),
                "lessons/images/{name}: no lesson shows the command that made it"
            );
        }
    }
    // A viewing ray, a hit and a miss, a blocked and a lit shadow ray, a reflection chain,
    // refraction in and out, a total internal reflection, a tree cut by both limits.
    assert!(captioned.len() >= 9, "{} tree figures", captioned.len());
    let _ = std::fs::remove_dir_all(&folder);
}
