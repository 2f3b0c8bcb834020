//! The student program's command line, read by hand (the library does not depend on an
//! argument parser): `render`, `trace`, `explain`, `check`, `scenes` and `help`.

use std::path::PathBuf;

use crate::teach::explain::Stage;

use super::assignment::Assignment;
use super::cases::SCENES;
use super::commands::{CheckOptions, SceneChoice};

/// How `check` prints its report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// For the terminal.
    Text,
    /// Markdown.
    Markdown,
}

/// A parsed command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// `help`, `--help` or `-h`.
    Help,
    /// `scenes`: the built-in scenes.
    Scenes,
    /// `render`.
    Render {
        /// The scene.
        scene: SceneChoice,
        /// The PNG to write.
        output: PathBuf,
        /// Through the reference's stages instead.
        reference: bool,
    },
    /// `trace`.
    Trace {
        /// The scene.
        scene: SceneChoice,
        /// The pixel.
        pixel: (u32, u32),
        /// Where to write the tree as JSON.
        json: Option<PathBuf>,
        /// Print the differences from the reference's tree.
        diff: bool,
    },
    /// `explain`.
    Explain {
        /// The scene.
        scene: SceneChoice,
        /// The pixel.
        pixel: (u32, u32),
        /// Only these stages.
        stages: Vec<Stage>,
    },
    /// `check`.
    Check {
        /// The cases and how to run them (the runner is filled in by `main`).
        options: CheckOptions,
        /// How to print the report.
        format: Format,
        /// Where to write Gradescope's results file.
        results: Option<PathBuf>,
    },
    /// `__case FILE INDEX`: run one case and print its result (the grader's child).
    Case {
        /// The case file (`builtin:NAME` or a path).
        file: String,
        /// The case's index in it.
        index: usize,
    },
}

/// The text of `help`.
#[must_use]
pub fn help(assignment: Assignment) -> String {
    let scenes: Vec<&str> = SCENES.iter().map(|(name, _)| *name).collect();
    format!(
        "Your stages ({assignment}: {title}) inside the whitted ray tracer.

Usage: cargo run -- COMMAND [OPTIONS]

Commands:
  render [SCENE] [-o FILE.png] [--width W] [--height H] [--reference]
      Render the scene through your stages (default: {scene}, to render.png);
      --reference renders it through the reference's instead, to compare.
  trace [SCENE] --pixel X,Y [--json FILE] [--diff] [--width W] [--height H]
      Print every ray of one pixel; --diff adds what differs from the reference's tree.
  explain [SCENE] --pixel X,Y [--stage STAGE]... [--width W] [--height H]
      Work one pixel out formula by formula (stages: camera, sphere, polygon, shading,
      shadow, reflection, refraction, texture, sum).
  check [--cases DIR]... [--no-builtin] [--only TEXT] [--format text|markdown]
        [--results FILE] [--jobs N]
      Grade your stages: unit cases (your methods against the reference's answers) and
      scene cases (the assignment's scenes rendered both ways, compared ray by ray).
      --cases adds the case files of a folder; --results writes Gradescope's results.json.
      Exit code 0 when every case passes, 1 otherwise.
  scenes
      List the built-in scenes.
  help
      This text.

SCENE is a scene file or a built-in scene: {list}.
The lesson: lessons/{lesson}. Exit codes: 0 success, 1 a case failed or bad input, 2 bad usage.
",
        title = assignment.title(),
        scene = assignment.scene(),
        list = scenes.join(", "),
        lesson = assignment.lesson(),
    )
}

fn stage_from_name(name: &str) -> Option<Stage> {
    Some(match name {
        "camera" => Stage::Camera,
        "sphere" => Stage::Sphere,
        "polygon" => Stage::Polygon,
        "shading" => Stage::Shading,
        "shadow" => Stage::Shadow,
        "reflection" => Stage::Reflection,
        "refraction" => Stage::Refraction,
        "texture" => Stage::Texture,
        "sum" => Stage::Sum,
        _ => return None,
    })
}

fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [x, y] => match (x.parse(), y.parse()) {
            (Ok(x), Ok(y)) => Ok((x, y)),
            _ => Err(format!(
                "--pixel \"{text}\": expected X,Y with whole numbers ≥ 0, e.g. 40,30"
            )),
        },
        _ => Err(format!("--pixel \"{text}\": expected X,Y, e.g. 40,30")),
    }
}

fn parse_size(option: &str, text: &str) -> Result<u32, String> {
    text.parse::<u32>()
        .ok()
        .filter(|&n| (1..=4096).contains(&n))
        .ok_or_else(|| format!("{option} \"{text}\": expected a whole number from 1 to 4096"))
}

/// The stage `--stage` names.
fn parse_stage(text: &str) -> Result<Stage, String> {
    stage_from_name(text).ok_or_else(|| {
        format!("--stage \"{text}\": expected camera, sphere, polygon, shading, shadow, reflection, refraction, texture or sum")
    })
}

/// The report's format `--format` names.
fn parse_format(text: &str) -> Result<Format, String> {
    match text {
        "text" => Ok(Format::Text),
        "markdown" => Ok(Format::Markdown),
        _ => Err(format!("--format \"{text}\": expected text or markdown")),
    }
}

/// The number of cases `--jobs` runs at once.
fn parse_jobs(text: &str) -> Result<usize, String> {
    text.parse()
        .ok()
        .filter(|&n| (1..=64).contains(&n))
        .ok_or_else(|| format!("--jobs \"{text}\": expected a whole number from 1 to 64"))
}

/// The grader's child's request, `__case FILE INDEX`, from the words after `__case`.
fn parse_case(words: &[String]) -> Result<Request, String> {
    let (Some(file), Some(index)) = (words.first(), words.get(1)) else {
        return Err("__case needs FILE INDEX".into());
    };
    let index = index
        .parse()
        .map_err(|_| format!("__case: \"{index}\" is not an index"))?;
    Ok(Request::Case {
        file: file.clone(),
        index,
    })
}

/// The options `command` takes.
fn options_of(command: &str) -> Result<&'static [&'static str], String> {
    let known: &'static [&'static str] = match command {
        "scenes" => &[],
        "render" => &["-o", "--output", "--width", "--height", "--reference"],
        "trace" => &["--pixel", "--json", "--diff", "--width", "--height"],
        "explain" => &["--pixel", "--stage", "--width", "--height"],
        "check" => &["--cases", "--no-builtin", "--only", "--format", "--results", "--jobs"],
        other => return Err(format!("unknown command \"{other}\"; the commands are render, trace, explain, check, scenes and help")),
    };
    Ok(known)
}

/// True for an option that is a flag, with no value after it.
fn is_flag(option: &str) -> bool {
    matches!(option, "--reference" | "--diff" | "--no-builtin")
}

/// What a command's words give, option by option, until they make a [`Request`].
struct Given {
    scene: SceneChoice,
    output: PathBuf,
    reference: bool,
    pixel: Option<(u32, u32)>,
    json: Option<PathBuf>,
    diff: bool,
    stages: Vec<Stage>,
    options: CheckOptions,
    format: Format,
    results: Option<PathBuf>,
}

impl Given {
    /// Nothing given yet: every option at its default.
    fn new() -> Self {
        Self {
            scene: SceneChoice::default(),
            output: PathBuf::from("render.png"),
            reference: false,
            pixel: None,
            json: None,
            diff: false,
            stages: Vec::new(),
            options: CheckOptions::default(),
            format: Format::Text,
            results: None,
        }
    }

    /// Takes `option` with its `value` (empty for a flag).
    fn set(&mut self, option: &str, value: String) -> Result<(), String> {
        match option {
            "-o" | "--output" => self.output = PathBuf::from(value),
            "--width" => self.scene.width = Some(parse_size(option, &value)?),
            "--height" => self.scene.height = Some(parse_size(option, &value)?),
            "--reference" => self.reference = true,
            "--pixel" => self.pixel = Some(parse_pixel(&value)?),
            "--json" => self.json = Some(PathBuf::from(value)),
            "--diff" => self.diff = true,
            "--stage" => self.stages.push(parse_stage(&value)?),
            "--cases" => self.options.case_dirs.push(PathBuf::from(value)),
            "--no-builtin" => self.options.builtin = false,
            "--only" => self.options.only = Some(value),
            "--format" => self.format = parse_format(&value)?,
            "--results" => self.results = Some(PathBuf::from(value)),
            "--jobs" => self.options.jobs = parse_jobs(&value)?,
            _ => unreachable_option(option)?,
        }
        Ok(())
    }

    /// The request of `command` with what was given (`trace` and `explain` need a pixel).
    fn request(self, command: &str) -> Result<Request, String> {
        let need_pixel = || {
            self.pixel
                .ok_or_else(|| format!("{command} needs --pixel X,Y"))
        };
        Ok(match command {
            "scenes" => Request::Scenes,
            "render" => Request::Render {
                scene: self.scene,
                output: self.output,
                reference: self.reference,
            },
            "trace" => Request::Trace {
                scene: self.scene,
                pixel: need_pixel()?,
                json: self.json,
                diff: self.diff,
            },
            "explain" => Request::Explain {
                scene: self.scene,
                pixel: need_pixel()?,
                stages: self.stages,
            },
            _ => Request::Check {
                options: self.options,
                format: self.format,
                results: self.results,
            },
        })
    }
}

/// Reads the command line (without the program's name).
///
/// # Errors
/// What is wrong with it, for the user.
pub fn parse(args: &[String]) -> Result<Request, String> {
    let Some((command, rest)) = args.split_first() else {
        return Ok(Request::Help);
    };
    let command = command.as_str();
    if command == "__case" {
        return parse_case(rest);
    }
    if matches!(command, "help" | "--help" | "-h") {
        return Ok(Request::Help);
    }
    let known = options_of(command)?;
    let mut given = Given::new();
    let mut words = rest.iter();
    while let Some(word) = words.next() {
        if word == "--help" || word == "-h" {
            return Ok(Request::Help);
        }
        if !word.starts_with('-') {
            // The one word that is not an option: the scene, for the commands that render.
            if matches!(command, "render" | "trace" | "explain") && given.scene.scene.is_none() {
                given.scene.scene = Some(word.clone());
                continue;
            }
            return Err(format!("{command}: unexpected \"{word}\""));
        }
        if !known.contains(&word.as_str()) {
            return Err(format!(
                "{command}: unknown option {word}; it takes {}",
                known.join(", ")
            ));
        }
        let value = if is_flag(word) {
            String::new()
        } else {
            words
                .next()
                .cloned()
                .ok_or_else(|| format!("{command}: {word} needs a value"))?
        };
        given.set(word, value)?;
    }
    given.request(command)
}

/// An option in a command's list that the parser does not read (a mistake in this file).
fn unreachable_option(word: &str) -> Result<(), String> {
    Err(format!("option {word} is listed but not read"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(text: &str) -> Vec<String> {
        text.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn commands_read_their_options() {
        assert_eq!(parse(&[]), Ok(Request::Help));
        assert_eq!(parse(&words("check --help")), Ok(Request::Help));
        let Ok(Request::Trace {
            scene, pixel, diff, ..
        }) = parse(&words("trace my.json --pixel 4,5 --diff"))
        else {
            panic!("trace");
        };
        assert_eq!(
            (scene.scene.as_deref(), pixel, diff),
            (Some("my.json"), (4, 5), true)
        );
        let Ok(Request::Check {
            options,
            format,
            results,
        }) = parse(&words(
            "check --cases hidden --format markdown --results r.json --jobs 2",
        ))
        else {
            panic!("check");
        };
        assert_eq!(options.case_dirs, vec![PathBuf::from("hidden")]);
        assert_eq!(
            (format, results, options.jobs),
            (Format::Markdown, Some(PathBuf::from("r.json")), 2)
        );
        assert_eq!(
            parse(&words("__case builtin:sphere 3")),
            Ok(Request::Case {
                file: "builtin:sphere".into(),
                index: 3
            })
        );
    }

    #[test]
    fn mistakes_are_named() {
        assert!(parse(&words("draw"))
            .unwrap_err()
            .contains("unknown command \"draw\""));
        assert!(parse(&words("trace"))
            .unwrap_err()
            .contains("needs --pixel"));
        assert!(parse(&words("check --format html"))
            .unwrap_err()
            .contains("text or markdown"));
        assert!(parse(&words("render --pixel 1,2"))
            .unwrap_err()
            .contains("unknown option --pixel"));
        assert!(parse(&words("explain --pixel 1,2 --stage sky"))
            .unwrap_err()
            .contains("camera, sphere"));
    }
}
