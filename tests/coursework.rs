//! Coursework from the teacher's side: the case files (their answers are the reference's,
//! and each is checked against what it must be, independently), `whitted coursework`,
//! `whitted diff`, and the library built without the command line.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use whitted::coursework::answers::with_reference_answers;
use whitted::coursework::call::{Answer, Call};
use whitted::coursework::cases::{builtin, builtin_cases, CaseKind};
use whitted::coursework::Assignment;
use whitted::ground::math::Vec3;
use whitted::stages::kernels::Robust;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn whitted(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("whitted-coursework-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn every_stored_answer_is_the_references_and_the_files_are_as_the_tool_writes_them() {
    for assignment in Assignment::ALL {
        let cases = builtin_cases(assignment).unwrap();
        assert!(cases.len() >= 5, "{assignment}: {} cases", cases.len());
        assert!(
            cases.iter().any(|c| matches!(c.kind, CaseKind::Scene(_))),
            "{assignment}: no scene case"
        );
        for case in &cases {
            if let CaseKind::Unit(inputs) = &case.kind {
                for (i, input) in inputs.iter().enumerate() {
                    let stored = input
                        .expect
                        .unwrap_or_else(|| panic!("{}: input {i} has no answer", case.name));
                    assert_eq!(
                        stored,
                        input.call.run(&Robust),
                        "{assignment}: {} input {i}",
                        case.name
                    );
                }
            }
        }
        let file = format!("builtin:{assignment}");
        let rewritten = with_reference_answers(builtin(assignment), &file, None).unwrap();
        assert_eq!(
            rewritten,
            builtin(assignment),
            "{assignment}: run `whitted coursework answers` on lessons/coursework/cases/{assignment}.json"
        );
    }
}

/// `|a − b| ≤ tolerance`, componentwise.
fn near(a: Vec3, b: Vec3, tolerance: f64) -> bool {
    (a - b).abs().max_element() <= tolerance
}

/// What each answer must be, computed here from the formula (not from the tracer), or
/// checked by a property it must have.
fn check_independently(call: &Call, answer: &Answer, either: bool) -> Result<(), String> {
    match (call, answer) {
        (Call::IntersectSphere { ray, sphere, t_max }, Answer::Hit(t)) => {
            let f = ray.origin - sphere.center;
            let d = ray.direction;
            // The distance from the centre to the ray's line, without cancellation.
            let impact = f.cross(d).length() / d.length();
            match t {
                Some(t) => {
                    let p = ray.origin + *t * d;
                    let off = ((p - sphere.center).length() - sphere.radius).abs();
                    if !(*t > 0.0 && t < t_max) || off > 1e-9 * (f.length() + sphere.radius) {
                        return Err(format!("t = {t} is not on the sphere in (0, t_max): {off}"));
                    }
                }
                None if either => {}
                None => {
                    // No hit: the line misses, or both crossings are out of (0, t_max).
                    if impact < sphere.radius {
                        let mid = -f.dot(d) / d.dot(d);
                        let half =
                            (sphere.radius * sphere.radius - impact * impact).sqrt() / d.length();
                        let (near_t, far_t) = (mid - half, mid + half);
                        let scale = (f.length() + sphere.radius) / d.length();
                        let inside = |t: f64| t > 1e-9 * scale && t < *t_max;
                        if inside(near_t) || inside(far_t) {
                            return Err(format!(
                                "a miss, but the ray crosses at t = {near_t} and {far_t}"
                            ));
                        }
                    }
                }
            }
        }
        (Call::SphereNormal { sphere, p }, Answer::Vector(n)) => {
            let expected = (*p - sphere.center) / (*p - sphere.center).length();
            if !near(*n, expected, 1e-15) {
                return Err(format!("{n} is not (p − c) / |p − c|"));
            }
        }
        (
            Call::IntersectPolygon {
                ray,
                polygon,
                t_max,
            },
            Answer::Hit(t),
        ) => {
            let v = &polygon.vertices;
            let np = (v[1] - v[0]).cross(v[2] - v[0]);
            let on_plane = |t: f64| (ray.origin + t * ray.direction - v[0]).dot(np) / np.length();
            let inside = |t: f64, slack: f64| {
                let pt = ray.origin + t * ray.direction;
                (0..v.len())
                    .all(|i| (pt - v[i]).dot(np.cross(v[(i + 1) % v.len()] - v[i])) >= -slack)
            };
            let size = v.iter().map(|p| (*p - v[0]).length()).fold(0.0, f64::max);
            match t {
                Some(t) => {
                    if !(*t > 0.0 && t < t_max)
                        || on_plane(*t).abs() > 1e-9 * size
                        || !inside(*t, 1e-9 * np.length() * size)
                    {
                        return Err(format!("t = {t} is not on the polygon in (0, t_max)"));
                    }
                }
                None if either => {}
                None => {
                    let d_dot_n = ray.direction.dot(np);
                    if d_dot_n != 0.0 {
                        let plane_t = (v[0] - ray.origin).dot(np) / d_dot_n;
                        if plane_t > 0.0
                            && plane_t < *t_max
                            && inside(plane_t, -1e-9 * np.length() * size)
                        {
                            return Err(format!(
                                "a miss, but the ray meets the polygon at t = {plane_t}"
                            ));
                        }
                    }
                }
            }
        }
        (Call::Ambient { ia, kd, color }, Answer::Color(c)) => {
            let expected = Vec3::new(ia.x * color.x, ia.y * color.y, ia.z * color.z) * *kd;
            if !near(*c, expected, 1e-15) {
                return Err(format!("{c} is not Ia · Kd · Cd = {expected}"));
            }
        }
        (Call::LightIntensity(at), Answer::Color(c)) => {
            let cos = at.n.dot(at.l).max(0.0);
            let rl = 2.0 * at.n.dot(at.l) * at.n - at.l;
            let rv = rl.dot(at.v);
            let highlight = if rv > 0.0 {
                at.specular * rv.powf(at.shininess)
            } else {
                0.0
            };
            let expected = at.reaching * (at.kd * cos * at.color + Vec3::splat(highlight));
            if !near(*c, expected, 1e-13) {
                return Err(format!(
                    "{c} is not Sj · Ij · (Kd · Cd · (n · L) + Ksp (Rl · V)^α) = {expected}"
                ));
            }
        }
        (Call::ShootsShadowRay { n, l }, Answer::Flag(shoots)) => {
            if *shoots != (n.dot(*l) > 0.0) {
                return Err(format!("n · L = {}, but the answer is {shoots}", n.dot(*l)));
            }
        }
        (Call::SpawnOrigin { surface, direction }, Answer::Point(origin)) => {
            // Past the point's rounding error, on the side the ray leaves on, and close.
            let n = surface.outward_normal;
            let side = direction.dot(n).signum();
            let off = (*origin - surface.point).dot(n) * side;
            let needed = n.abs().dot(surface.error);
            if off < 0.5 * needed || (*origin - surface.point).length() > 1e3 * needed.max(1e-300) {
                return Err(format!(
                    "{origin} is not just past the surface on the ray's side: off {off:e}, needed {needed:e}"
                ));
            }
        }
        (Call::ShadowRay { origin, light }, Answer::ShadowRay(Some((ray, t_max)))) => {
            let towards = *light - *origin;
            if ray.origin != *origin
                || !near(ray.direction, towards / towards.length(), 1e-15)
                || !(*t_max < towards.length() && *t_max > 0.999 * towards.length())
            {
                return Err(format!(
                    "the shadow ray {ray:?} to {t_max} does not go from {origin} to the light at {light}"
                ));
            }
        }
        (Call::ShadowFilter { kt }, Answer::Number(share)) => {
            // A crossing lets Kt of the light through.
            if share != kt {
                return Err(format!("{share} is not Kt = {kt}"));
            }
        }
        (Call::Weights { weight, ks, kt }, Answer::Weights(ws, wt)) => {
            if (*ws, *wt) != (weight * ks, weight * kt) {
                return Err(format!("({ws}, {wt}) is not (weight · Ks, weight · Kt)"));
            }
        }
        (Call::Reflect { d, n }, Answer::Vector(r)) => {
            // Unit, the same angle to the normal, and r − d along n.
            let along = (*r - *d).cross(*n).length();
            if (r.length() - 1.0).abs() > 1e-15
                || (r.dot(*n) + d.dot(*n)).abs() > 1e-15
                || along > 1e-15
            {
                return Err(format!("{r} is not the mirror of {d} about {n}"));
            }
        }
        (Call::Refract { d, n, eta_i, eta_t }, Answer::Direction(t)) => {
            // The normal on the outside of the surface, turned to face the ray.
            let n = &if d.dot(*n) > 0.0 { -*n } else { *n };
            let cos_i = -d.dot(*n);
            let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
            match t {
                Some(t) => {
                    let sin_t = t.cross(*n).length();
                    if (eta_i * sin_i - eta_t * sin_t).abs() > 1e-9
                        || t.dot(*n) > 0.0
                        || (t.length() - 1.0).abs() > 1e-15
                        || t.dot(d.cross(*n)).abs() > 1e-12
                    {
                        return Err(format!("{t} breaks Snell's law for {d}"));
                    }
                }
                None if either => {}
                None => {
                    if eta_i * sin_i <= *eta_t {
                        return Err(format!(
                            "no refracted ray, but ηi sin θi = {} ≤ ηt",
                            eta_i * sin_i
                        ));
                    }
                }
            }
        }
        (Call::Combine { il, ks, is, kt, it }, Answer::Color(c)) => {
            if !near(*c, *il + *ks * *is + *kt * *it, 1e-15) {
                return Err(format!("{c} is not Il + Ks·Is + Kt·It"));
            }
        }
        (call, answer) => return Err(format!("{answer:?} does not answer {call:?}")),
    }
    Ok(())
}

#[test]
fn every_stored_answer_is_what_the_formula_or_its_properties_say() {
    let mut checked = 0;
    for assignment in Assignment::ALL {
        for case in builtin_cases(assignment).unwrap() {
            if let CaseKind::Unit(inputs) = &case.kind {
                for (i, input) in inputs.iter().enumerate() {
                    let answer = input.expect.unwrap();
                    if let Err(problem) = check_independently(&input.call, &answer, input.either) {
                        panic!("{assignment}: {} input {}: {problem}", case.name, i + 1);
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 80, "{checked} inputs checked");
}

#[test]
fn the_answers_tool_fills_in_what_a_teacher_leaves_out() {
    let dir = scratch("answers");
    let mut file: serde_json::Value =
        serde_json::from_str(builtin(Assignment::Refraction)).unwrap();
    for case in file["cases"].as_array_mut().unwrap() {
        if let Some(inputs) = case.get_mut("inputs").and_then(|i| i.as_array_mut()) {
            for input in inputs {
                input.as_object_mut().unwrap().remove("expect");
            }
        }
    }
    let path = dir.join("refraction.json");
    std::fs::write(&path, serde_json::to_string(&file).unwrap()).unwrap();
    let out = whitted(&["coursework", "answers", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), builtin(Assignment::Refraction));

    // A mistake in a case file is named with its place.
    std::fs::write(&path, r#"{"format": 1, "assignment": "refraction", "version": "x", "cases": [{"name": "a", "points": 1, "method": "refract", "inputs": [{"d": [0, -1, 0], "n": [0, 1, 0], "eta_i": 1}]}]}"#).unwrap();
    let out = whitted(&["coursework", "answers", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("cases[0] (\"a\").inputs[0]: no \"eta_t\""),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn coursework_new_writes_a_project_and_never_over_a_students_work() {
    let dir = scratch("new").join("student");
    let out = whitted(&[
        "coursework",
        "new",
        dir.to_str().unwrap(),
        "--assignment",
        "shadows",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    // What it wrote is said on standard error, as every `wrote` line is.
    assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    assert!(text(&out.stderr).contains("wrote the shadows assignment"));
    let quiet_dir = scratch("new-quiet").join("student");
    let quiet = whitted(&[
        "-q",
        "coursework",
        "new",
        quiet_dir.to_str().unwrap(),
        "--assignment",
        "shadows",
    ]);
    assert!(quiet.status.success(), "{}", text(&quiet.stderr));
    assert!(
        quiet.stdout.is_empty() && quiet.stderr.is_empty(),
        "-q says nothing: {}{}",
        text(&quiet.stdout),
        text(&quiet.stderr)
    );
    assert!(quiet_dir.join("src/lib.rs").is_file());
    for file in [
        "Cargo.toml",
        "Cargo.lock",
        "README.md",
        ".gitignore",
        "src/main.rs",
        "src/lib.rs",
    ] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    let cargo = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    assert!(
        cargo.contains(&format!(
            "whitted = {{ path = \"{}\", default-features = false }}",
            root().display()
        )),
        "{cargo}"
    );
    let lib = std::fs::read_to_string(dir.join("src/lib.rs")).unwrap();
    assert!(lib.contains("fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool"));
    assert!(lib.contains("fn shadow_ray(&self, origin: Vec3, light: &PointLight)"));
    assert!(lib.contains("fn shadow_filter(&self, kt: f64) -> f64"));
    let main = std::fs::read_to_string(dir.join("src/main.rs")).unwrap();
    assert!(
        main.contains("Assignment::Shadows, &shadows_stages::MyStages"),
        "{main}"
    );

    let again = whitted(&[
        "coursework",
        "new",
        dir.to_str().unwrap(),
        "--assignment",
        "shadows",
    ]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        text(&again.stderr).contains("is not empty"),
        "{}",
        text(&again.stderr)
    );

    let git = scratch("new-git").join("s");
    let out = whitted(&[
        "coursework",
        "new",
        git.to_str().unwrap(),
        "--assignment",
        "refraction",
        "--git",
        "https://example.org/whitted.git",
        "--rev",
        "v1",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let cargo = std::fs::read_to_string(git.join("Cargo.toml")).unwrap();
    assert!(cargo.contains(r#"whitted = { git = "https://example.org/whitted.git", rev = "v1", default-features = false }"#), "{cargo}");

    let out = whitted(&["coursework", "new", "/tmp/x", "--assignment", "lighting"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown assignment \"lighting\""));
}

#[test]
fn coursework_new_force_never_writes_through_a_link_out_of_its_folder() {
    let dir = scratch("new-links");
    let (project, outside) = (dir.join("student"), dir.join("outside"));
    std::fs::create_dir_all(&project).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("precious.toml"), "kept\n").unwrap();
    // A folder of the project and one of its files, each a link out of it.
    std::os::unix::fs::symlink(&outside, project.join("src")).unwrap();
    std::os::unix::fs::symlink(outside.join("precious.toml"), project.join("Cargo.toml")).unwrap();
    let folder = project.to_str().unwrap();
    let args = [
        "coursework",
        "new",
        folder,
        "--assignment",
        "shadows",
        "--force",
    ];
    let out = whitted(&args);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let said = text(&out.stderr);
    assert!(
        said.contains("is a symbolic link to") && said.contains("out of"),
        "{said}"
    );
    assert!(!outside.join("lib.rs").exists() && !outside.join("main.rs").exists());
    assert_eq!(
        std::fs::read_to_string(outside.join("precious.toml")).unwrap(),
        "kept\n"
    );
    // Nothing was written inside either: the links are checked before any file is.
    assert!(!project.join("README.md").exists());
    // A link that stays inside the folder is written through.
    std::fs::remove_file(project.join("src")).unwrap();
    std::fs::remove_file(project.join("Cargo.toml")).unwrap();
    std::fs::create_dir_all(project.join("code")).unwrap();
    std::os::unix::fs::symlink(project.join("code"), project.join("src")).unwrap();
    let out = whitted(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(project.join("code/lib.rs").is_file());
}

#[test]
fn diff_says_whether_two_trees_agree_with_its_exit_code() {
    let dir = scratch("diff");
    let tree = |name: &str, extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec![
            "trace",
            "scenes/lessons/07-refraction.json",
            "--pixel",
            "80,60",
            "--json",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        assert!(whitted(&args).status.success());
        path
    };
    let a = tree("a.json", &[]);
    let b = tree("b.json", &[]);
    let shallow = tree("shallow.json", &["--max-depth", "2"]);
    let same = whitted(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(same.status.code(), Some(0), "{}", text(&same.stderr));
    assert!(text(&same.stdout).contains("the trees agree"));
    let differ = whitted(&["diff", a.to_str().unwrap(), shallow.to_str().unwrap()]);
    assert_eq!(differ.status.code(), Some(1));
    // The lesson shows the first lines of this very diff.
    let lesson = std::fs::read_to_string(root().join("lessons/coursework/README.md")).unwrap();
    let shown: Vec<&str> = lesson
        .split("$ whitted diff deep.json shallow.json\n")
        .nth(1)
        .expect("lessons/coursework/README.md shows a diff")
        .lines()
        .take_while(|l| !l.starts_with("```"))
        .collect();
    let printed = text(&differ.stdout);
    for (shown, printed) in shown.iter().zip(printed.lines()) {
        let parts: Vec<&str> = shown.split("[..]").collect();
        assert!(
            printed.starts_with(parts[0]) && printed.ends_with(parts[parts.len() - 1]),
            "lessons/coursework/README.md shows {shown:?}, diff prints {printed:?}"
        );
    }
    let first = printed.lines().nth(1).unwrap_or_default().to_string();
    // The deeper tree traces the second refraction; the shallow one cuts it at max_depth
    // before its direction is computed.
    assert!(
        first.contains("viewing > refraction > refraction: direction: A ("),
        "{}",
        text(&differ.stdout)
    );
    assert!(first.ends_with("≠ B none"), "{first}");
    let json = whitted(&[
        "diff",
        a.to_str().unwrap(),
        shallow.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(value["differences"][0]["quantity"], "direction");
    assert_eq!(value["differences"][0]["b"], serde_json::Value::Null);
    let broken = dir.join("broken.json");
    std::fs::write(&broken, "{\"schema\": 2}").unwrap();
    let trouble = whitted(&["diff", a.to_str().unwrap(), broken.to_str().unwrap()]);
    assert_eq!(trouble.status.code(), Some(2));
    assert!(
        text(&trouble.stderr).contains("not a ray tree"),
        "{}",
        text(&trouble.stderr)
    );
}

#[test]
fn diff_compares_pictures_and_draws_where_they_differ() {
    let dir = scratch("diff-images");
    let render = |name: &str, extra: &[&str]| {
        let path = dir.join(name);
        let mut args = vec![
            "render",
            "scenes/lessons/05-shadows.json",
            "--width",
            "40",
            "--height",
            "30",
            "-o",
            path.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        assert!(whitted(&args).status.success());
        path
    };
    let with = render("with.png", &[]);
    let without = render("without.png", &["--effects", "none"]);
    let heat = dir.join("heat.png");
    let out = whitted(&[
        "diff",
        "--images",
        with.to_str().unwrap(),
        without.to_str().unwrap(),
        "--heat",
        heat.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("RMSE"), "{}", text(&out.stdout));
    let picture = image::open(&heat).unwrap();
    assert_eq!((picture.width(), picture.height()), (40, 30));
    let same = whitted(&[
        "diff",
        "--images",
        with.to_str().unwrap(),
        with.to_str().unwrap(),
        "--heat",
        heat.to_str().unwrap(),
    ]);
    assert_eq!(same.status.code(), Some(0));
    assert!(text(&same.stdout).contains("PSNR none (identical)"));
}

#[test]
fn the_library_alone_needs_none_of_the_command_lines_crates() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree",
            "--offline",
            "--locked",
            "--no-default-features",
            "-e",
            "normal",
            "--prefix",
            "none",
        ])
        .current_dir(root())
        .output()
        .expect("cargo runs");
    assert!(out.status.success(), "{}", text(&out.stderr));
    let tree = text(&out.stdout);
    assert!(tree.contains("serde_json"), "{tree}");
    for name in ["clap", "indicatif", "plotters", "tiny_http", "image "] {
        assert!(
            !tree.lines().any(|l| l.starts_with(name)),
            "{name} in the library's tree:\n{tree}"
        );
    }
}

#[test]
fn every_worked_answer_in_the_lesson_is_the_one_the_gallery_grades() {
    let lesson = std::fs::read_to_string(root().join("lessons/coursework/README.md")).unwrap();
    for assignment in Assignment::ALL {
        let answer = std::fs::read_to_string(
            root().join(format!("lessons/coursework/answers/{assignment}.rs")),
        )
        .unwrap();
        let block = format!("```rust\n{answer}```");
        assert!(
            lesson.contains(&block),
            "lessons/coursework/README.md must show lessons/coursework/answers/{assignment}.rs as it is"
        );
    }
}
