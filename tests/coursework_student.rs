//! A student's project, as `whitted coursework new` writes it, built offline against this
//! repository without the command line's crates, and graded by its own `check`: 0 points
//! for the template's placeholder, full marks once the lesson's worked answer is pasted in,
//! both reports as `lessons/coursework/README.md` shows them. Then the teacher's side: a folder
//! of submissions graded by `whitted coursework grade`, and Gradescope's `run_autograder`.
//!
//! Every build shares one target folder under `target/`, so only the first run compiles
//! the dependencies; later runs compile the student's file alone.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use whitted::coursework::template::with_methods;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Where this test builds: projects, the shared target folder, grades.
fn work() -> PathBuf {
    root().join("target").join("coursework-test")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".into())
}

/// Builds the project in `folder` offline; the program's path.
fn build(folder: &Path) -> PathBuf {
    let target = work().join("grades").join("target");
    let out = Command::new(cargo())
        .args(["build", "--offline", "--quiet"])
        .env("CARGO_TARGET_DIR", &target)
        .current_dir(folder)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "the student's project does not build:\n{}",
        text(&out.stderr)
    );
    target.join("debug").join("refraction-stages")
}

/// True when `actual` matches `pattern`, where `[..]` stands for any text.
fn line_matches(pattern: &str, actual: &str) -> bool {
    let parts: Vec<&str> = pattern.split("[..]").collect();
    let Some(mut rest) = actual.strip_prefix(parts[0]) else {
        return false;
    };
    if parts.len() == 1 {
        return rest.is_empty();
    }
    for (i, part) in parts.iter().enumerate().skip(1) {
        if i == parts.len() - 1 {
            return rest.ends_with(part);
        }
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    true
}

/// True when the lines match, a line `...` standing for any number of lines.
fn lines_match(expected: &[&str], actual: &[&str]) -> bool {
    match expected.split_first() {
        None => actual.is_empty(),
        Some((first, rest)) if *first == "..." => {
            (0..=actual.len()).any(|skip| lines_match(rest, &actual[skip..]))
        }
        Some((first, rest)) => {
            actual.first().is_some_and(|a| line_matches(first, a))
                && lines_match(rest, &actual[1..])
        }
    }
}

/// The lesson's blocks that show `$ cargo run -- check` and what it prints.
fn shown_reports() -> Vec<Vec<String>> {
    let lesson = std::fs::read_to_string(root().join("lessons/coursework/README.md")).unwrap();
    lesson
        .split("```text\n$ cargo run -- check\n")
        .skip(1)
        .map(|block| {
            block
                .split("\n```")
                .next()
                .unwrap()
                .lines()
                .map(str::to_string)
                .collect()
        })
        .collect()
}

fn check(program: &Path, shown: &[String]) -> Output {
    let out = Command::new(program).arg("check").output().unwrap();
    let printed = text(&out.stdout);
    let lines: Vec<&str> = printed.lines().map(str::trim_end).collect();
    let expected: Vec<&str> = shown.iter().map(|l| l.trim_end()).collect();
    assert!(
        lines_match(&expected, &lines),
        "lessons/coursework/README.md shows\n{}\nbut check printed\n{printed}",
        expected.join("\n")
    );
    out
}

/// The lesson's worked answer for an assignment.
fn worked_answer(assignment: &str) -> String {
    std::fs::read_to_string(root().join(format!("lessons/coursework/answers/{assignment}.rs")))
        .unwrap()
}

/// One test, so that its builds never run at once: they share a target folder and the
/// program's name.
#[test]
fn a_student_project_then_a_class_then_gradescope() {
    a_new_project_builds_alone_and_scores_nothing_then_everything();
    a_folder_of_submissions_and_gradescope_grade_each_one();
}

fn a_new_project_builds_alone_and_scores_nothing_then_everything() {
    let project = work().join("refraction");
    let new = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args([
            "coursework",
            "new",
            project.to_str().unwrap(),
            "--assignment",
            "refraction",
            "--force",
        ])
        .output()
        .unwrap();
    assert!(new.status.success(), "{}", text(&new.stderr));
    // The library without its command line: none of those crates in the project's tree.
    let tree = Command::new(cargo())
        .args(["tree", "--offline", "-e", "normal", "--prefix", "none"])
        .current_dir(&project)
        .output()
        .unwrap();
    assert!(tree.status.success(), "{}", text(&tree.stderr));
    for name in ["clap ", "indicatif ", "plotters "] {
        assert!(
            !text(&tree.stdout).contains(name),
            "{name} in the student's build"
        );
    }

    let reports = shown_reports();
    assert_eq!(
        reports.len(),
        2,
        "the lesson shows the placeholder's report and the answer's"
    );
    let program = build(&project);
    let placeholder = check(&program, &reports[0]);
    assert_eq!(placeholder.status.code(), Some(1));

    let lib = std::fs::read_to_string(project.join("src/lib.rs")).unwrap();
    std::fs::write(
        project.join("src/lib.rs"),
        with_methods(&lib, &worked_answer("refraction")),
    )
    .unwrap();
    let program = build(&project);
    let answered = check(&program, &reports[1]);
    assert_eq!(
        answered.status.code(),
        Some(0),
        "{}",
        text(&answered.stdout)
    );

    // The student's other commands run through their stages.
    let trace = Command::new(&program)
        .args(["trace", "--pixel", "80,60", "--diff"])
        .output()
        .unwrap();
    assert!(trace.status.success(), "{}", text(&trace.stderr));
    assert!(
        text(&trace.stdout).contains("the trees agree"),
        "{}",
        text(&trace.stdout)
    );
    let png = work().join("render.png");
    let render = Command::new(&program)
        .args([
            "render",
            "-o",
            png.to_str().unwrap(),
            "--width",
            "32",
            "--height",
            "24",
        ])
        .output()
        .unwrap();
    assert!(
        render.status.success() && png.is_file(),
        "{}",
        text(&render.stderr)
    );
    let bad = Command::new(&program)
        .args(["trace", "--pixel", "1000,0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        text(&bad.stderr).contains("outside the 160×120 image"),
        "{}",
        text(&bad.stderr)
    );
}

fn a_folder_of_submissions_and_gradescope_grade_each_one() {
    let submissions = work().join("submissions");
    let _ = std::fs::remove_dir_all(&submissions);
    // Two students of one name in two sections: two ids, two results.
    let (good, broken, empty, namesake) = (
        submissions.join("sec1/ada"),
        submissions.join("sec1/bob"),
        submissions.join("sec1/cy"),
        submissions.join("sec2/ada"),
    );
    let lib = whitted::coursework::template::lib_rs(whitted::coursework::Assignment::Refraction);
    for (folder, code) in [
        (&good, with_methods(&lib, &worked_answer("refraction"))),
        (&broken, lib.replace("Some(d)", "Some(d) +")),
        (&namesake, lib.clone()),
    ] {
        std::fs::create_dir_all(folder.join("src")).unwrap();
        std::fs::write(folder.join("src/lib.rs"), code).unwrap();
    }
    std::fs::create_dir_all(&empty).unwrap();
    let out_dir = work().join("grades");
    let grade = |submissions: &[&PathBuf]| {
        Command::new(env!("CARGO_BIN_EXE_whitted"))
            .args(["coursework", "grade"])
            .args(submissions)
            .args([
                "--assignment",
                "refraction",
                "--out",
                out_dir.to_str().unwrap(),
            ])
            .output()
            .unwrap()
    };
    let twice = grade(&[&good, &submissions.join("sec1/../sec1/ada")]);
    assert_eq!(twice.status.code(), Some(2));
    assert!(
        text(&twice.stderr).contains("is given twice"),
        "{}",
        text(&twice.stderr)
    );
    let graded = grade(&[&good, &broken, &empty, &namesake]);
    assert!(graded.status.success(), "{}", text(&graded.stderr));
    let csv = std::fs::read_to_string(out_dir.join("grades.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "name,score,max_score,passed,cases,seconds,status");
    assert!(
        rows[1].starts_with("sec1/ada,13,13,9,9,") && rows[1].ends_with(",graded"),
        "{csv}"
    );
    // A build that fails scores 0 of every point, with the compiler's first error.
    assert!(
        rows[2].starts_with("sec1/bob,0,13,0,9,")
            && rows[2].contains(",did not build: error")
            && rows[2].contains("src/lib.rs:"),
        "{csv}"
    );
    assert!(
        rows[3].starts_with("sec1/cy,0,13,0,9,") && rows[3].ends_with(",no src/lib.rs"),
        "{csv}"
    );
    assert!(
        rows[4].starts_with("sec2/ada,0,13,0,9,") && rows[4].ends_with(",graded"),
        "{csv}"
    );
    let read = |id: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out_dir.join(format!("{id}.json"))).unwrap())
            .unwrap()
    };
    assert_eq!(read("sec1/ada")["score"], 13.0);
    assert_eq!(read("sec2/ada")["score"], 0.0);
    let bob = read("sec1/bob");
    let said = bob["output"].as_str().unwrap();
    assert!(
        said.starts_with("The submission does not build: error") && said.contains("src/lib.rs:"),
        "{bob}"
    );
    let tests = bob["tests"].as_array().unwrap();
    let max: f64 = tests.iter().map(|t| t["max_score"].as_f64().unwrap()).sum();
    assert_eq!(
        (bob["score"].as_f64(), max, tests.len()),
        (Some(0.0), 13.0, 9)
    );

    // Gradescope: the submission and the teacher's files where run_autograder expects them.
    let gradescope = work().join("gradescope");
    let _ = std::fs::remove_dir_all(&gradescope);
    std::fs::create_dir_all(gradescope.join("source/hidden")).unwrap();
    std::fs::create_dir_all(gradescope.join("submission")).unwrap();
    std::fs::write(gradescope.join("source/assignment"), "refraction\n").unwrap();
    std::fs::copy(
        good.join("src/lib.rs"),
        gradescope.join("submission/lib.rs"),
    )
    .unwrap();
    // The second hidden case's answer is not the reference's, so the submission fails it,
    // and its finding would show its inputs and answer.
    let hidden = r#"{"format": 1, "assignment": "refraction", "version": "hidden-1", "cases": [
        {"name": "a hidden case", "points": 5, "visibility": "after_due_date", "method": "refract",
         "inputs": [{"d": [0, -1, 0], "n": [0, 1, 0], "eta_i": 1, "eta_t": 2.4179}]},
        {"name": "a secret case", "points": 1, "visibility": "hidden", "method": "refract",
         "inputs": [{"d": [0.6, -0.8, 0], "n": [0, 1, 0], "eta_i": 1.7137, "eta_t": 1.3,
                     "expect": [0.2837, -0.9589, 0]}]}]}"#;
    std::fs::write(gradescope.join("source/hidden/refraction.json"), hidden).unwrap();
    let run = Command::new(root().join("lessons/coursework/gradescope/run_autograder"))
        .env("AUTOGRADER_ROOT", &gradescope)
        .env("WHITTED", env!("CARGO_BIN_EXE_whitted"))
        .env("WORK", &out_dir)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}{}",
        text(&run.stdout),
        text(&run.stderr)
    );
    let results: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(gradescope.join("results/results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(results["score"], 18.0, "{results}");
    let tests = results["tests"].as_array().unwrap();
    let [.., hidden, secret] = tests.as_slice() else {
        panic!("{results}")
    };
    assert_eq!(
        (hidden["name"].as_str(), hidden["visibility"].as_str()),
        (Some("a hidden case"), Some("after_due_date"))
    );
    assert_eq!(
        (secret["status"].as_str(), secret["visibility"].as_str()),
        (Some("failed"), Some("hidden"))
    );
    assert!(tests
        .iter()
        .all(|t| t["max_score"].is_number() && t["output"].is_string()));
    // What the student reads: no hidden case's file, folder, inputs or answers, anywhere;
    // no hidden case's name outside its own test.
    let output = results["output"].as_str().unwrap();
    let visible: Vec<&str> = tests
        .iter()
        .filter(|t| t["visibility"] == "visible")
        .map(|t| t["output"].as_str().unwrap())
        .chain([output])
        .collect();
    for text in &visible {
        for name in ["a hidden case", "a secret case"] {
            assert!(!text.contains(name), "{name} in {text}");
        }
    }
    let everything = results.to_string();
    for secret in [
        "hidden/",
        "hidden-1",
        gradescope.to_str().unwrap(),
        "2.4179",
        "1.7137",
        "0.2837",
        "0.9589",
    ] {
        assert!(!everything.contains(secret), "{secret} in {results}");
    }
    let said = secret["output"].as_str().unwrap();
    assert!(said.contains("failed: the direction is wrong"), "{said}");
    // The teacher's report shows it all.
    let report = std::fs::read_to_string(out_dir.join("submission.md")).unwrap();
    assert!(
        report.contains("eta_t = 1.3") || report.contains("1.3"),
        "{report}"
    );
}
