//! The command line. One file per subcommand; parsing and printing only, the work is
//! done by the library.

mod accel;
mod build;
mod convert;
mod cost;
mod coursework;
mod diff;
mod explain;
mod render;
mod robustness;
mod serve;
mod stages;
mod trace;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::ground::error::{Error, Result};
use crate::scene::effects::{parse_effects, Effects};
use crate::scene::{
    self, LoadOptions, Scene, MAX_DEPTH_LIMIT, MAX_PIXELS, MAX_PIXELS_LIMIT, MAX_SCENE_BYTES,
    MAX_TEXTURE_PIXELS,
};
use crate::search::AccelChoice;
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::{
    Antialiasing, Sampling, DEFAULT_ADAPTIVE_DEPTH, DEFAULT_ADAPTIVE_THRESHOLD, MAX_ADAPTIVE_DEPTH,
};
use crate::tracer::Tracer;

/// An educational Whitted ray tracer with a ray-tree debugger.
///
/// Scenes are JSON files, or NFF files (see scenes/README.md). `render` makes the picture; `trace`
/// shows every ray one pixel spawned: viewing, shadow, reflection and refraction rays,
/// where each hit, what it brought back and why each branch stopped.
#[derive(Debug, Parser)]
#[command(
    name = "whitted",
    version,
    about,
    long_about = None,
    propagate_version = true,
    after_help = EXIT_CODES
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// Do not say which files were written (the `wrote ...` lines on stderr); warnings and
    /// errors are still printed.
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

/// The exit codes, as `--help` lists them.
pub const EXIT_CODES: &str = "Exit codes:
  0  success (warnings, printed as `warning: ...`, do not stop a run)
  1  bad input: a scene that does not load (printed with its file, line and column),
     a texture that does not decode, an output that cannot be written
  2  bad usage: an unknown option or value, a pixel outside the image, an image over
     the --max-pixels limit";

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene to a PNG.
    ///
    /// Example: whitted render scenes/whitted-1980.json -o whitted-1980.png --stats
    Render(render::RenderArgs),
    /// Trace one pixel and print its ray tree.
    ///
    /// Example: whitted trace scenes/glass-cube.json --pixel 160,120 --json tree.json
    Trace(trace::TraceArgs),
    /// Work one pixel out step by step: each formula, with its numbers, and the result.
    ///
    /// Example: whitted explain scenes/lessons/02-sphere.json --pixel 80,60 --stage sphere
    Explain(explain::ExplainArgs),
    /// Render the scene once per stage of the algorithm, side by side in one labelled PNG.
    ///
    /// Example: whitted stages scenes/whitted-1980.json -o stages.png
    Stages(stages::StagesArgs),
    /// Run the numerical hard cases with naive and robust kernels and count the failures.
    ///
    /// Example: whitted robustness --quick
    Robustness(robustness::RobustnessArgs),
    /// Measure what accuracy costs in time: sweep max_depth, min_weight, samples, kernels
    /// and precision against a reference; print a table, write cost.json, cost.csv, an SVG
    /// plot of error against time and heat maps of where the error is.
    ///
    /// Example: whitted cost scenes/whitted-1980.json --quick --out .
    Cost(cost::CostArgs),
    /// Compare two ray trees node by node (or two PNGs with --images): the first quantity
    /// that differs, at which ray, by how much. Exit code 0 when they agree, 1 when they
    /// differ, 2 when they cannot be compared.
    ///
    /// Example: whitted diff robust.json naive.json
    Diff(diff::DiffArgs),
    /// Coursework: write a student project for an assignment (`new`), fill in the
    /// reference's answers of a case file (`answers`), print the built-in cases (`cases`).
    ///
    /// Example: whitted coursework new /tmp/s --assignment refraction
    Coursework(coursework::CourseworkArgs),
    /// Compare the searches for hits: render each scene with the lecture's loop over every
    /// object, bounding spheres and a BVH (same picture), and print the tests and nodes
    /// per ray and the time of each; --svg plots them against the number of objects.
    ///
    /// Example: whitted accel scenes/spd/balls1.nff scenes/spd/balls2.nff --svg accel.svg
    Accel(accel::AccelArgs),
    /// Serve the ray-tree debugger in the browser: the render as it progresses, click a
    /// pixel to see its ray tree, each ray's steps, the rays in 3D, whole-image views of
    /// depth, rays, tests, objects and cuts, settings and a compare view.
    ///
    /// Example: whitted serve scenes/glass-cube.json --open
    Serve(serve::ServeArgs),
    /// Convert an NFF scene to a JSON scene file, with the choices the conversion made in
    /// its "notes".
    ///
    /// Example: whitted convert scenes/spd/balls1.nff -o balls1.json
    Convert(convert::ConvertArgs),
}

/// Options that change how a scene is traced, shared by every subcommand.
#[derive(Debug, Args)]
pub struct SceneArgs {
    /// The scene file: JSON, or NFF when it ends in .nff.
    pub scene: PathBuf,
    /// Image width in pixels (overrides the scene's camera.width).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (overrides the scene's camera.height).
    #[arg(long)]
    pub height: Option<u32>,
    /// Antialiasing: shoot an N×N grid of viewing rays per pixel and average them.
    #[arg(long, default_value_t = 1,
          value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_SAMPLES)))]
    pub samples: u32,
    /// Deepest ray traced; the viewing ray has depth 1 (overrides the scene's max_depth).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_DEPTH_LIMIT)))]
    pub max_depth: Option<u32>,
    /// Rays whose weight falls below this are not traced (overrides min_weight).
    #[arg(long, value_parser = parse_weight)]
    pub min_weight: Option<f64>,
    /// Only simulate these effects (comma-separated: shadows,reflection,refraction,textures,
    /// or "none"). Can only narrow what the scene calls for.
    #[arg(long, value_parser = parse_effects)]
    pub effects: Option<Effects>,
    /// Intersection kernels: robust (default) or naive (the lecture's formulas with a
    /// fixed epsilon, to see what goes wrong).
    #[arg(long, value_enum, default_value_t = KernelChoice::Robust)]
    pub kernels: KernelChoice,
    /// The search for hits: none (the lecture's loop over every object), spheres (a
    /// bounding sphere around each group of neighbouring objects) or bvh (a hierarchy of
    /// boxes). The picture is the same with each; only the time differs.
    #[arg(long, value_enum, default_value_t = AccelChoice::Bvh)]
    pub accel: AccelChoice,
    /// Antialiasing: grid (the --samples N×N grid) or adaptive (Whitted's: trace the
    /// pixel's corners, split squares whose corners differ by more than --aa-threshold,
    /// down to --aa-depth; --samples is then not used).
    #[arg(long, value_enum, default_value_t = Antialiasing::Grid)]
    pub aa: Antialiasing,
    /// Adaptive antialiasing: split a square when its corner colours differ by more than
    /// this in some channel.
    #[arg(long, default_value_t = DEFAULT_ADAPTIVE_THRESHOLD, value_parser = parse_threshold)]
    pub aa_threshold: f64,
    /// Adaptive antialiasing: the deepest split (at most 2^D × 2^D sub-squares per pixel).
    #[arg(long, default_value_t = DEFAULT_ADAPTIVE_DEPTH,
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_ADAPTIVE_DEPTH)))]
    pub aa_depth: u32,
    /// The largest image allowed, in pixels (width × height); default 4096×4096 = 16777216,
    /// at most 65536×65536 = 4294967296.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=MAX_PIXELS_LIMIT))]
    pub max_pixels: Option<u64>,
    /// The limits on the files the scene reads.
    #[command(flatten)]
    pub inputs: InputLimits,
    /// The most rays one pixel may trace, all kinds and samples together; branches beyond
    /// it are not traced (outcome `budget`). Overrides the scene's max_rays_per_pixel
    /// (default 1000000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_rays_per_pixel: Option<u64>,
}

/// The limits on what a scene reads: its file, its textures, its polygons and meshes
/// (`render`, `trace`, `explain`, `stages`, `cost` and `serve` take them alike).
#[derive(Clone, Debug, Args)]
pub struct InputLimits {
    /// The largest scene file read, in bytes (default 33554432 = 32 MiB).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_scene_bytes: Option<u64>,
    /// The most texels all image textures may hold together (default 4096×4096 =
    /// 16777216), checked from each PNG's header before it is decoded.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_texture_pixels: Option<u64>,
    /// The most vertices one polygon may have (default 10000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(3..))]
    pub max_polygon_vertices: Option<u64>,
    /// The largest OBJ file a mesh may read, in bytes (default 268435456, 256 MiB).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_mesh_bytes: Option<u64>,
    /// The most triangles all the scene's meshes may have together (default 4000000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_triangles: Option<u64>,
}

impl InputLimits {
    /// The scene's load options: these limits (the defaults where none is given), the
    /// image-size limit `max_pixels` and no size override.
    #[must_use]
    pub fn load_options(&self, max_pixels: u64) -> LoadOptions {
        let defaults = LoadOptions::default();
        LoadOptions {
            max_pixels,
            max_scene_bytes: self.max_scene_bytes.unwrap_or(MAX_SCENE_BYTES),
            max_texture_pixels: self.max_texture_pixels.unwrap_or(MAX_TEXTURE_PIXELS),
            max_polygon_vertices: self
                .max_polygon_vertices
                .unwrap_or(defaults.max_polygon_vertices),
            max_mesh_bytes: self.max_mesh_bytes.unwrap_or(defaults.max_mesh_bytes),
            max_triangles: self.max_triangles.unwrap_or(defaults.max_triangles),
            width: None,
            height: None,
        }
    }
}

pub(crate) fn parse_pixel(text: &str) -> std::result::Result<(u32, u32), String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    match parts.as_slice() {
        [x, y] => match (x.parse(), y.parse()) {
            (Ok(x), Ok(y)) => Ok((x, y)),
            _ => Err(format!(
                "\"{text}\" is not a pixel; expected X,Y with whole numbers ≥ 0, e.g. 160,120"
            )),
        },
        _ => Err(format!(
            "\"{text}\" is not a pixel; expected X,Y, e.g. 160,120"
        )),
    }
}

pub(crate) fn parse_region(text: &str) -> std::result::Result<(u32, u32, u32, u32), String> {
    let numbers: std::result::Result<Vec<u32>, _> =
        text.split(',').map(|p| p.trim().parse::<u32>()).collect();
    match numbers.as_deref() {
        Ok([x0, y0, x1, y1]) if x0 <= x1 && y0 <= y1 => Ok((*x0, *y0, *x1, *y1)),
        Ok([_, _, _, _]) => Err(format!("\"{text}\": expected X0 ≤ X1 and Y0 ≤ Y1")),
        _ => Err(format!(
            "\"{text}\" is not a region; expected X0,Y0,X1,Y1, e.g. 10,10,20,20"
        )),
    }
}

fn parse_weight(text: &str) -> std::result::Result<f64, String> {
    match text.parse::<f64>() {
        Ok(w) if (0.0..=1.0).contains(&w) => Ok(w),
        _ => Err(format!(
            "\"{text}\" is not a weight; expected a number from 0 to 1"
        )),
    }
}

fn parse_threshold(text: &str) -> std::result::Result<f64, String> {
    match text.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!(
            "\"{text}\" is not a threshold; expected a number ≥ 0, e.g. 0.02"
        )),
    }
}

pub use diff::MAX_INPUT_BYTES;

/// The largest `--samples` N (an N × N grid of viewing rays per pixel).
pub const MAX_SAMPLES: u32 = 16;

/// The most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 1024;

pub(crate) fn parse_threads(text: &str) -> std::result::Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        _ => Err(format!(
            "\"{text}\" is not a thread count; expected a whole number from 1 to {MAX_THREADS}"
        )),
    }
}

impl SceneArgs {
    /// Loads the scene, prints its warnings on stderr (`warning: ...`) and applies the
    /// command line's overrides.
    ///
    /// # Errors
    /// Scene errors from [`scene::load_with`]; [`Error::Usage`] for an image size given on
    /// the command line that is zero or over the size limit.
    pub fn load(&self) -> Result<Scene> {
        let limit = self.max_pixels.unwrap_or(MAX_PIXELS);
        let options = LoadOptions {
            width: self.width,
            height: self.height,
            ..self.inputs.load_options(limit)
        };
        let mut scene = scene::load_with(&self.scene, &options)?;
        for warning in &scene.warnings {
            warn(&warning.located_in(&self.scene));
        }
        let width = self.width.unwrap_or(scene.camera.width);
        let height = self.height.unwrap_or(scene.camera.height);
        if width == 0 || height == 0 {
            return Err(Error::Usage(format!(
                "--width and --height must be at least 1, not {width}×{height}"
            )));
        }
        if u64::from(width) * u64::from(height) > limit {
            return Err(Error::Usage(format!(
                "{width}×{height} is {} pixels, over the limit of {limit}; pass --max-pixels to allow it",
                u64::from(width) * u64::from(height)
            )));
        }
        scene = scene.with_size(width, height);
        if let Some(depth) = self.max_depth {
            scene.max_depth = depth;
        }
        if let Some(weight) = self.min_weight {
            scene.min_weight = weight;
        }
        if let Some(allowed) = self.effects {
            scene.effects = scene.effects.narrowed(allowed);
        }
        if let Some(budget) = self.max_rays_per_pixel {
            scene.max_rays = budget;
        }
        if let Some(warning) =
            crate::tracer::budget::budget_warning(&scene, self.tracer(&scene).sampling)
        {
            warn(&warning);
        }
        Ok(scene)
    }

    /// The largest image allowed: `--max-pixels`, or [`MAX_PIXELS`].
    #[must_use]
    pub fn pixel_limit(&self) -> u64 {
        self.max_pixels.unwrap_or(MAX_PIXELS)
    }

    /// The tracer for a loaded scene.
    #[must_use]
    pub fn tracer<'s>(&self, scene: &'s Scene) -> Tracer<'s> {
        let sampling = match self.aa {
            Antialiasing::Grid => Sampling::Grid(self.samples),
            Antialiasing::Adaptive => Sampling::Adaptive {
                threshold: self.aa_threshold,
                depth: self.aa_depth,
            },
        };
        Tracer::new(scene)
            .with_kernels(self.kernels)
            .with_sampling(sampling)
            .with_accel(self.accel)
    }
}

/// Refuses an output that would overwrite a file the scene was read from (the scene file
/// or a texture), however its path is spelt: through `..`, a symbolic link (to the file or
/// to a folder on its way) or a hard link.
pub(crate) fn check_not_an_input(output: &std::path::Path, scene: &Scene) -> Result<()> {
    for (input, what) in scene.inputs() {
        if same_file(output, &input) {
            let spelt = if output == input {
                String::new()
            } else {
                format!(" ({})", input.display())
            };
            return Err(Error::Usage(format!(
                "{} is {what}{spelt}; give the output another name",
                output.display()
            )));
        }
    }
    Ok(())
}

/// Refuses an output that would overwrite the file being converted (however it is spelt).
pub(crate) fn check_not_the_input(output: &std::path::Path, input: &std::path::Path) -> Result<()> {
    if same_file(output, input) {
        return Err(Error::Usage(format!(
            "{} is the file being read ({}); give the output another name",
            output.display(),
            input.display()
        )));
    }
    Ok(())
}

/// `path` with symbolic links and `..` resolved as far as it exists: its deepest existing
/// ancestor made canonical, the rest (not yet created) appended as spelt.
pub(crate) fn resolved(path: &std::path::Path) -> PathBuf {
    let absolute = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().map_or_else(|_| path.to_path_buf(), |here| here.join(path))
    };
    let mut rest = Vec::new();
    let mut existing = absolute.as_path();
    loop {
        if let Ok(canonical) = existing.canonicalize() {
            return rest.iter().rev().fold(canonical, |p, name| p.join(name));
        }
        match (existing.parent(), existing.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                existing = parent;
            }
            _ => return absolute,
        }
    }
}

/// Whether `path` is `folder` or lies below it, once links and `..` are resolved.
pub(crate) fn is_within(path: &std::path::Path, folder: &std::path::Path) -> bool {
    resolved(path).starts_with(resolved(folder))
}

/// Whether two paths name the same file: the same path once symbolic links and `..` are
/// resolved (for a file that does not exist yet, its folder's), or, for two existing files,
/// the same device and inode (hard links).
pub(crate) fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    if a == b {
        return true;
    }
    let canonical = |p: &std::path::Path| {
        p.canonicalize().ok().or_else(|| {
            let folder = match p.parent() {
                Some(f) if !f.as_os_str().is_empty() => f.to_path_buf(),
                _ => PathBuf::from("."),
            };
            let name = p.file_name()?;
            folder.canonicalize().ok().map(|f| f.join(name))
        })
    };
    if matches!((canonical(a), canonical(b)), (Some(x), Some(y)) if x == y) {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino() && x.is_file();
        }
    }
    false
}

/// The command line's definition, with the exit codes at the end of every `--help`.
#[must_use]
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    Cli::command().mut_subcommands(|sub| sub.after_help(EXIT_CODES))
}

/// Parses the process's arguments as [`command`] defines them; on a mistake (or `--help`)
/// prints clap's message and exits (code 2 for a mistake).
#[must_use]
pub fn parse_args() -> Cli {
    use clap::FromArgMatches;
    let matches = command().get_matches();
    Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
}

/// Checks that an image output is named `.png`: the file is written as PNG whatever its
/// name, so another ending would mislabel it.
pub(crate) fn check_png(path: &std::path::Path, option: &str) -> Result<()> {
    let is_png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    // Devices such as /dev/stdout have no ending and take the bytes as they are.
    let is_device = path.starts_with("/dev");
    if is_png || is_device {
        Ok(())
    } else {
        Err(Error::Usage(format!(
            "{option} {}: images are written as PNG; name the file with .png",
            path.display()
        )))
    }
}

/// Prints `text` on standard error, for diagnostics (`error: ...`, `warning: ...`,
/// `wrote ...`). A closed or full pipe (`whitted ... 2>&1 | head -1`) is not an error and
/// never a panic, unlike `eprintln!`: what could not be written is dropped, and the exit
/// code stays the command's own.
pub fn print_stderr(text: &str) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
}

/// Prints `warning: {text}` on standard error (see [`print_stderr`]).
pub(crate) fn warn(text: &str) {
    print_stderr(&format!("warning: {text}\n"));
}

/// Whether `-q/--quiet` was given: then the `wrote ...` lines are not printed.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Says on standard error that `path` was written, and what it holds: `wrote PATH (what)`,
/// one line per file, unless `--quiet`.
pub(crate) fn wrote(path: &std::path::Path, what: &str) {
    if !QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        print_stderr(&format!("wrote {} ({what})\n", path.display()));
    }
}

/// Runs a parsed command line.
///
/// # Errors
/// Whatever the command met; `main` prints it.
pub fn run(cli: Cli) -> Result<()> {
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    match cli.command {
        Command::Render(args) => render::run(&args),
        Command::Trace(args) => trace::run(&args),
        Command::Explain(args) => explain::run(&args),
        Command::Stages(args) => stages::run(&args),
        Command::Robustness(args) => robustness::run(&args),
        Command::Cost(args) => cost::run(&args),
        Command::Diff(args) => diff::run(&args),
        Command::Coursework(args) => coursework::run(&args),
        Command::Accel(args) => accel::run(&args),
        Command::Serve(args) => serve::run(&args),
        Command::Convert(args) => convert::run(&args),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_file_is_recognised_however_it_is_spelt() {
        let dir = std::env::temp_dir().join(format!("whitted-same-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let file = dir.join("a.png");
        std::fs::write(&file, "x").unwrap();
        assert!(same_file(&file, &dir.join("sub/../a.png")));
        assert!(same_file(&file, &dir.join("./a.png")));
        assert!(!same_file(&file, &dir.join("b.png")));
        // A file that does not exist yet is compared through its folder.
        assert!(same_file(&dir.join("new.png"), &dir.join("sub/../new.png")));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&file, dir.join("link.png")).unwrap();
            std::fs::hard_link(&file, dir.join("hard.png")).unwrap();
            assert!(same_file(&file, &dir.join("link.png")));
            assert!(same_file(&file, &dir.join("hard.png")));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_path_below_a_folder_is_seen_through_links_and_dots() {
        let dir = std::env::temp_dir().join(format!("whitted-within-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub/inner")).unwrap();
        std::fs::create_dir_all(dir.join("other")).unwrap();
        assert!(is_within(&dir.join("sub/inner"), &dir.join("sub")));
        assert!(is_within(&dir.join("sub"), &dir.join("sub")));
        assert!(is_within(
            &dir.join("other/../sub/new/file"),
            &dir.join("sub")
        ));
        assert!(!is_within(&dir.join("other"), &dir.join("sub")));
        assert!(!is_within(&dir.join("subway"), &dir.join("sub")));
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.join("sub"), dir.join("link")).unwrap();
            assert!(is_within(&dir.join("link/inner"), &dir.join("sub")));
            assert!(is_within(&dir.join("sub/inner"), &dir.join("link")));
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
