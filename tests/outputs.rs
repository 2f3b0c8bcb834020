//! What the commands write, and what they must not: every written file is announced on
//! stderr (one line each, `-q` silences them), no output may replace a file the scene was
//! read from (the scene or a texture, however its path is spelt), and a closed stderr is
//! not a crash.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use support::{root, scratch, whitted_in};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A copy of `scenes/textures.json` with its texture in `dir`: (scene, texture).
fn textured_scene(dir: &Path) -> (PathBuf, PathBuf) {
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    let texture = dir.join("textures/uv-grid.png");
    std::fs::copy(root().join("scenes/textures/uv-grid.png"), &texture).unwrap();
    let scene = dir.join("textures.json");
    std::fs::copy(root().join("scenes/textures.json"), &scene).unwrap();
    (scene, texture)
}

#[test]
fn no_output_flag_may_name_the_scenes_texture_however_it_is_spelt() {
    let dir = scratch("inputs");
    let (scene, texture) = textured_scene(&dir);
    let original = std::fs::read(&texture).unwrap();
    std::fs::create_dir_all(dir.join("elsewhere")).unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&texture, dir.join("link.png")).unwrap();
        std::os::unix::fs::symlink(dir.join("textures"), dir.join("folder-link")).unwrap();
        std::fs::hard_link(&texture, dir.join("hard.png")).unwrap();
    }
    let mut spellings = vec![
        "textures/uv-grid.png".to_string(),
        "./textures/../textures/uv-grid.png".to_string(),
        "elsewhere/../textures/uv-grid.png".to_string(),
        texture.display().to_string(),
    ];
    if cfg!(unix) {
        spellings.extend(["link.png", "folder-link/uv-grid.png", "hard.png"].map(String::from));
    }
    let scene = scene.to_str().unwrap();
    let small = ["--width", "16", "--height", "12"];
    for spelt in &spellings {
        let spelt = spelt.as_str();
        let runs: Vec<Vec<&str>> = vec![
            vec!["render", scene, "-o", spelt],
            vec![
                "render", scene, "-o", "a.png", "--trace", "1,1", "--mark", spelt,
            ],
            vec![
                "render",
                scene,
                "-o",
                "a.png",
                "--trace",
                "1,1",
                "--tree-json",
                spelt,
            ],
            vec![
                "render",
                scene,
                "-o",
                "a.png",
                "--trace",
                "1,1",
                "--tree-svg",
                spelt,
            ],
            vec!["render", scene, "-o", "a.png", "--stats-json", spelt],
            vec![
                "render",
                scene,
                "-o",
                "a.png",
                "--trace-region",
                "0,0,1,1",
                "--tree-jsonl",
                spelt,
            ],
            vec!["trace", scene, "--pixel", "1,1", "--json", spelt],
            vec!["trace", scene, "--pixel", "1,1", "--svg", spelt],
            vec!["stages", scene, "-o", spelt],
        ];
        for mut args in runs {
            args.extend(small);
            let out = whitted_in(&dir, &args);
            let stderr = text(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
            assert!(
                stderr.contains("is the texture of material") && stderr.contains("another name"),
                "{args:?}: {stderr}"
            );
            assert_eq!(std::fs::read(&texture).unwrap(), original, "{args:?}");
        }
    }
    assert!(!dir.join("a.png").exists(), "nothing is written");

    // cost --out writes fixed names in its folder: a texture called like one of them.
    let heat = dir.join("heat-kernels.png");
    std::fs::copy(&texture, &heat).unwrap();
    let text_of_scene = std::fs::read_to_string(scene).unwrap();
    let moved = dir.join("moved.json");
    std::fs::write(
        &moved,
        text_of_scene.replace("textures/uv-grid.png", "heat-kernels.png"),
    )
    .unwrap();
    let out = whitted_in(
        &dir,
        &[
            "cost",
            "moved.json",
            "--quick",
            "--repeat",
            "1",
            "--out",
            ".",
        ],
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(!dir.join("cost.json").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn every_written_file_is_announced_once_and_quiet_silences_them() {
    let dir = scratch("wrote");
    let args = [
        "render",
        "scenes/shadows.json",
        "--width",
        "20",
        "--height",
        "15",
        "--trace",
        "3,4",
        "--trace",
        "5,6",
        "--mark",
        "m.png",
        "--tree-json",
        "t.json",
        "--tree-svg",
        "t.svg",
        "--stats-json",
        "s.json",
        "--trace-region",
        "0,0,3,2",
        "--tree-jsonl",
        "r.jsonl",
    ];
    let run = |extra: &[&str]| {
        let mut all: Vec<String> = args.iter().map(|a| a.to_string()).collect();
        all.extend(extra.iter().map(|a| a.to_string()));
        all[1] = root().join("scenes/shadows.json").display().to_string();
        let refs: Vec<&str> = all.iter().map(String::as_str).collect();
        whitted_in(&dir, &refs)
    };
    let out = run(&[]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    let wrote: Vec<&str> = stderr.lines().filter(|l| l.starts_with("wrote ")).collect();
    // Without -o, render writes the scene's name with .png in the current folder.
    for file in [
        "shadows.png",
        "m.png",
        "t.json",
        "t-3-4.svg",
        "t-5-6.svg",
        "s.json",
        "r.jsonl",
    ] {
        assert_eq!(
            wrote
                .iter()
                .filter(|l| l.starts_with(&format!("wrote {file} (")))
                .count(),
            1,
            "{file}: {stderr}"
        );
        assert!(dir.join(file).is_file(), "{file}");
    }
    assert_eq!(wrote.len(), 7, "{stderr}");
    assert!(
        wrote[0].starts_with("wrote shadows.png (20×15 PNG)"),
        "{stderr}"
    );
    for flag in ["-q", "--quiet"] {
        let out = run(&[flag]);
        assert!(out.status.success());
        assert!(
            !text(&out.stderr).contains("wrote"),
            "{}",
            text(&out.stderr)
        );
    }
    // trace and stages say so too.
    let out = whitted_in(
        &dir,
        &[
            "trace",
            root().join("scenes/shadows.json").to_str().unwrap(),
            "--pixel",
            "100,100",
            "--json",
            "one.json",
            "--svg",
            "one.svg",
        ],
    );
    assert_eq!(
        text(&out.stderr),
        "wrote one.json (ray tree of pixel 100,100, JSON)\nwrote one.svg (ray tree of pixel 100,100, SVG)\n"
    );
    let out = whitted_in(
        &dir,
        &[
            "stages",
            root().join("scenes/shadows.json").to_str().unwrap(),
            "--width",
            "20",
            "--height",
            "15",
            "-o",
            "st.png",
        ],
    );
    assert!(out.stdout.is_empty());
    assert!(
        text(&out.stderr).starts_with("wrote st.png ("),
        "{}",
        text(&out.stderr)
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_closed_stderr_is_not_a_crash() {
    // `whitted render bad.json -o o.png 2>&1 | head -1`: the reader goes away while the
    // error (several lines, with its snippet) is being written.
    let dir = scratch("stderr");
    for run in 0..50 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_whitted"))
            .args([
                "render",
                "tests/bad-scenes/many-problems.json",
                "-o",
                dir.join("o.png").to_str().unwrap(),
            ])
            .current_dir(root())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the pipe's reading end before (or while) the error is written.
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(1), "run {run}: {status:?}");
    }
    assert!(!dir.join("o.png").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn no_output_may_name_a_meshs_obj_file_or_the_nff_file_converted() {
    let dir = scratch("mesh");
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(dir.join("tri.obj"), obj).unwrap();
    std::fs::write(
        dir.join("mesh.json"),
        r#"{"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "fov_deg": 40, "width": 8, "height": 8},
  "lights": [{"position": [0, 0, 5]}],
  "materials": {"m": {"kd": 1}},
  "objects": [{"mesh": {"obj": "tri.obj"}, "material": "m"}]}"#,
    )
    .unwrap();
    for args in [
        vec!["render", "mesh.json", "-o", "tri.obj"],
        vec![
            "render",
            "mesh.json",
            "-o",
            "a.png",
            "--stats-json",
            "./tri.obj",
        ],
        vec!["stages", "mesh.json", "-o", "tri.obj"],
        vec!["trace", "mesh.json", "--pixel", "4,4", "--json", "tri.obj"],
    ] {
        let out = whitted_in(&dir, &args);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("is the OBJ file of objects[0]"),
            "{args:?}: {stderr}"
        );
        assert_eq!(std::fs::read_to_string(dir.join("tri.obj")).unwrap(), obj);
    }
    // convert's output may not be the NFF file it reads, however it is spelt.
    let nff = std::fs::read(root().join("scenes/spd/tetra.nff")).unwrap();
    std::fs::write(dir.join("t.nff"), &nff).unwrap();
    for output in ["t.nff", "./t.nff"] {
        let out = whitted_in(&dir, &["convert", "t.nff", "-o", output]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("is the file being read"), "{stderr}");
        assert_eq!(std::fs::read(dir.join("t.nff")).unwrap(), nff);
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// What a file-path argument of the command line is: read, or written by the run below
/// (`OUT` stands for the output, `INPUT` names the input it is set to).
enum Role {
    Input,
    Output {
        /// The command's arguments, `OUT` where the output goes.
        args: &'static [&'static str],
        /// The input `OUT` is set to, in the scratch folder.
        input: &'static str,
    },
    /// Written by a command that reads no file a user names (only what is built in), so it
    /// has no input to overwrite.
    OnlyOutput,
}

const SMALL: [&str; 4] = ["--width", "8", "--height", "6"];

/// Every file-path argument of every command, by (command, argument). The test below
/// finds them in the command line's definition, so a new one must be added here.
fn path_arguments() -> Vec<(&'static str, &'static str, Role)> {
    use Role::{Input, OnlyOutput, Output};
    vec![
        ("render", "scene", Input),
        (
            "render",
            "output",
            Output {
                args: &["render", "s.json", "-o", "OUT"],
                input: "s.json",
            },
        ),
        (
            "render",
            "stats_json",
            Output {
                args: &["render", "s.json", "-o", "a.png", "--stats-json", "OUT"],
                input: "s.json",
            },
        ),
        (
            "render",
            "tree_json",
            Output {
                args: &[
                    "render",
                    "s.json",
                    "-o",
                    "a.png",
                    "--trace",
                    "1,1",
                    "--tree-json",
                    "OUT",
                ],
                input: "s.json",
            },
        ),
        (
            "render",
            "tree_jsonl",
            Output {
                args: &[
                    "render",
                    "s.json",
                    "-o",
                    "a.png",
                    "--trace-region",
                    "0,0,1,1",
                    "--tree-jsonl",
                    "OUT",
                ],
                input: "s.json",
            },
        ),
        (
            "render",
            "tree_svg",
            Output {
                args: &[
                    "render",
                    "s.json",
                    "-o",
                    "a.png",
                    "--trace",
                    "1,1",
                    "--tree-svg",
                    "OUT",
                ],
                input: "s.json",
            },
        ),
        (
            "render",
            "mark",
            Output {
                args: &[
                    "render", "s.json", "-o", "a.png", "--trace", "1,1", "--mark", "OUT",
                ],
                input: "s.json",
            },
        ),
        ("trace", "scene", Input),
        (
            "trace",
            "json",
            Output {
                args: &["trace", "s.json", "--pixel", "1,1", "--json", "OUT"],
                input: "s.json",
            },
        ),
        (
            "trace",
            "svg",
            Output {
                args: &["trace", "s.json", "--pixel", "1,1", "--svg", "OUT"],
                input: "s.json",
            },
        ),
        (
            "trace",
            "html",
            Output {
                args: &["trace", "s.json", "--pixel", "1,1", "--html", "OUT"],
                input: "s.json",
            },
        ),
        ("explain", "scene", Input),
        ("stages", "scene", Input),
        (
            "stages",
            "output",
            Output {
                args: &["stages", "s.json", "-o", "OUT"],
                input: "s.json",
            },
        ),
        ("cost", "scene", Input),
        // cost writes fixed names into its folder: a scene called cost.json is one of them.
        (
            "cost",
            "out",
            Output {
                args: &[
                    "cost",
                    "c/cost.json",
                    "--quick",
                    "--repeat",
                    "1",
                    "--out",
                    "OUT",
                ],
                input: "c",
            },
        ),
        ("diff", "a", Input),
        ("diff", "b", Input),
        (
            "diff",
            "heat",
            Output {
                args: &["diff", "--images", "a.png", "b.png", "--heat", "OUT"],
                input: "a.png",
            },
        ),
        ("coursework new", "path", Input),
        (
            "coursework new",
            "folder",
            Output {
                args: &[
                    "coursework",
                    "new",
                    "OUT",
                    "--assignment",
                    "sphere",
                    "--path",
                    "repo",
                    "--force",
                ],
                input: "repo",
            },
        ),
        ("coursework bugs", "out", OnlyOutput),
        ("coursework answers", "file", Input),
        (
            "coursework answers",
            "output",
            Output {
                args: &["coursework", "answers", "cases.json", "-o", "OUT"],
                input: "cases.json",
            },
        ),
        ("coursework grade", "submissions", Input),
        ("coursework grade", "cases", Input),
        ("coursework grade", "path", Input),
        (
            "coursework grade",
            "out",
            Output {
                args: &[
                    "coursework",
                    "grade",
                    "sub",
                    "--assignment",
                    "sphere",
                    "--out",
                    "OUT",
                ],
                input: "sub",
            },
        ),
        (
            "coursework grade",
            "results",
            Output {
                args: &[
                    "coursework",
                    "grade",
                    "sub",
                    "--assignment",
                    "sphere",
                    "--out",
                    "g",
                    "--results",
                    "OUT",
                ],
                input: "sub/src/lib.rs",
            },
        ),
        ("accel", "scenes", Input),
        (
            "accel",
            "svg",
            Output {
                args: &[
                    "accel", "s.json", "--size", "8", "--runs", "1", "--svg", "OUT",
                ],
                input: "s.json",
            },
        ),
        (
            "accel",
            "json",
            Output {
                args: &[
                    "accel", "s.json", "--size", "8", "--runs", "1", "--json", "OUT",
                ],
                input: "s.json",
            },
        ),
        ("serve", "scene", Input),
        ("convert", "input", Input),
        (
            "convert",
            "output",
            Output {
                args: &["convert", "t.nff", "-o", "OUT"],
                input: "t.nff",
            },
        ),
    ]
}

/// Every argument whose value is a path, as (command, argument id), found by walking the
/// command line's definition.
fn paths_in(command: &clap::Command, name: &str, found: &mut Vec<(String, String)>) {
    for arg in command.get_arguments() {
        if format!("{:?}", arg.get_value_parser()) == "ValueParser::path_buf" {
            found.push((name.to_string(), arg.get_id().to_string()));
        }
    }
    for sub in command.get_subcommands() {
        let inner = format!("{name} {}", sub.get_name());
        paths_in(sub, inner.trim(), found);
    }
}

/// Every file and folder below `dir` with its bytes (folders as empty), to see that a
/// refused run wrote nothing.
fn contents(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut all = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(folder) = stack.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            let kind = std::fs::symlink_metadata(&path).unwrap().file_type();
            if kind.is_dir() {
                stack.push(path.clone());
                all.push((path, Vec::new()));
            } else if kind.is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                all.push((path, target.to_string_lossy().as_bytes().to_vec()));
            } else {
                let bytes = std::fs::read(&path).unwrap();
                all.push((path, bytes));
            }
        }
    }
    all.sort();
    all
}

/// The inputs the runs above read, in `dir`.
fn inputs_for_every_command(dir: &Path) {
    let scene = root().join("scenes/whitted-1980.json");
    std::fs::copy(&scene, dir.join("s.json")).unwrap();
    std::fs::create_dir_all(dir.join("c")).unwrap();
    std::fs::copy(&scene, dir.join("c/cost.json")).unwrap();
    std::fs::copy(root().join("scenes/spd/tetra.nff"), dir.join("t.nff")).unwrap();
    std::fs::copy(
        root().join("lessons/coursework/cases/sphere.json"),
        dir.join("cases.json"),
    )
    .unwrap();
    std::fs::create_dir_all(dir.join("sub/src")).unwrap();
    std::fs::write(dir.join("sub/src/lib.rs"), "// a student's code\n").unwrap();
    std::fs::create_dir_all(dir.join("repo")).unwrap();
    std::fs::write(
        dir.join("repo/Cargo.toml"),
        "[package]\nname = \"whitted\"\n",
    )
    .unwrap();
    let mut render = vec!["render", "s.json", "-o", "a.png"];
    render.extend(SMALL);
    let out = whitted_in(dir, &render);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::copy(dir.join("a.png"), dir.join("b.png")).unwrap();
}

#[test]
fn no_output_argument_of_any_command_may_name_one_of_its_inputs() {
    let table = path_arguments();
    let mut found = Vec::new();
    paths_in(&whitted::cli::command(), "", &mut found);
    let listed: Vec<(String, String)> = table
        .iter()
        .map(|(c, a, _)| ((*c).to_string(), (*a).to_string()))
        .collect();
    for path in &found {
        assert!(
            listed.contains(path),
            "{path:?} takes a path: say here whether it is read or written"
        );
    }
    for path in &listed {
        assert!(found.contains(path), "{path:?} is no longer an argument");
    }
    for (command, _, role) in &table {
        if matches!(role, Role::OnlyOutput) {
            let reads = table
                .iter()
                .any(|(c, _, r)| c == command && matches!(r, Role::Input));
            assert!(
                !reads,
                "{command} reads a path: its outputs need a run that names it"
            );
        }
    }

    let dir = scratch("every-output");
    inputs_for_every_command(&dir);
    #[cfg(unix)]
    for name in [
        "s.json",
        "c",
        "a.png",
        "repo",
        "cases.json",
        "sub",
        "sub/src/lib.rs",
        "t.nff",
    ] {
        let link = format!("link-to-{}", name.replace('/', "-"));
        std::os::unix::fs::symlink(dir.join(name), dir.join(link)).unwrap();
    }
    let before = contents(&dir);
    for (command, argument, role) in &table {
        let Role::Output { args, input } = role else {
            continue;
        };
        let mut spellings = vec![(*input).to_string(), format!("./c/../{input}")];
        if cfg!(unix) {
            spellings.push(format!("link-to-{}", input.replace('/', "-")));
        }
        for spelt in &spellings {
            let mut run: Vec<&str> = args
                .iter()
                .map(|a| if *a == "OUT" { spelt.as_str() } else { a })
                .collect();
            if ["render", "trace", "stages", "cost"].contains(command) {
                run.extend(SMALL);
            }
            let out = whitted_in(&dir, &run);
            let stderr = text(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(2),
                "{command} --{argument}: {run:?}: {stderr}"
            );
            assert!(
                stderr.contains("another name")
                    || stderr.contains("another folder")
                    || stderr.contains("a folder of its own"),
                "{command} --{argument}: {run:?}: {stderr}"
            );
            assert!(
                contents(&dir) == before,
                "{command} --{argument}: {run:?} wrote or changed a file"
            );
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}
