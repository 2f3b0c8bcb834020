//! Every size a user controls is checked before the work: the image (and the stages
//! sheet), the scene file, the textures' decoded size, and textures that are not files.
//! Over a limit, the run ends with exit 1 or 2, naming the limit and the flag that raises
//! it, never with an allocation abort or a hang.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use support::{root, scratch, whitted, whitted_within};

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn an_image_too_large_to_allocate_is_refused_not_aborted() {
    let dir = scratch("huge");
    let png = dir.join("o.png");
    let out = whitted(&[
        "render",
        "scenes/lessons/02-sphere.json",
        "--width",
        "4294967295",
        "--height",
        "4294967295",
        "--max-pixels",
        "18446744073709551615",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("--max-pixels"),
        "{}",
        text(&out.stderr)
    );
    // The largest limit allowed, and an image over it.
    let out = whitted(&[
        "render",
        "scenes/lessons/02-sphere.json",
        "--width",
        "65536",
        "--height",
        "65537",
        "--max-pixels",
        "4294967296",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("over the limit of 4294967296"),
        "{}",
        text(&out.stderr)
    );
    assert!(!png.exists());
    // An allocation that fails is an error value, not an abort.
    let error = whitted::tracer::render::allocate_pixels(u64::MAX).unwrap_err();
    assert!(
        error.to_string().contains("--width and --height"),
        "{error}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_stages_sheet_counts_against_the_pixel_limit() {
    let dir = scratch("stages");
    let png = dir.join("s.png");
    let out = whitted(&[
        "stages",
        "scenes/whitted-1980.json",
        "--width",
        "4096",
        "--height",
        "4096",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("the sheet of 6 stages of 4096×4096 would be 24604×4124")
            && stderr.contains("--max-pixels 101466896"),
        "{stderr}"
    );
    assert!(!png.exists());
    // Just within the limit, it is drawn.
    let out = whitted(&[
        "stages",
        "scenes/whitted-1980.json",
        "--width",
        "20",
        "--height",
        "15",
        "--max-pixels",
        "6000",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let sheet = image::open(&png).unwrap();
    assert!(u64::from(sheet.width()) * u64::from(sheet.height()) <= 6000);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_scene_file_over_its_limit_is_refused_before_it_is_read() {
    let dir = scratch("big-scene");
    // 200 MB that take no disk: a sparse file, refused from its size alone.
    let big = dir.join("big.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(200 << 20)
        .unwrap();
    let out = whitted_within(
        root(),
        &["render", big.to_str().unwrap(), "-o", "x.png"],
        Duration::from_secs(20),
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("the file is 209715200 bytes, more than the limit of 33554432")
            && stderr.contains("--max-scene-bytes"),
        "{stderr}"
    );
    // An endless device is read no further than the limit.
    #[cfg(unix)]
    {
        let out = whitted_within(
            root(),
            &[
                "render",
                "/dev/zero",
                "--max-scene-bytes",
                "1000",
                "-o",
                "x.png",
            ],
            Duration::from_secs(20),
        );
        assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
        assert!(
            text(&out.stderr).contains("gives more than 1000 bytes"),
            "{}",
            text(&out.stderr)
        );
    }
    // serve takes the same limits, and refuses to start on a scene over one.
    let out = whitted_within(
        root(),
        &[
            "serve",
            "scenes/lessons/02-sphere.json",
            "--port",
            "0",
            "--max-scene-bytes",
            "10",
        ],
        Duration::from_secs(20),
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("more than the limit of 10 bytes"),
        "{}",
        text(&out.stderr)
    );
    // A small limit refuses a small scene; the flag raises it.
    let out = whitted(&[
        "render",
        "scenes/lessons/02-sphere.json",
        "--max-scene-bytes",
        "10",
        "-o",
        dir.join("x.png").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!dir.join("x.png").exists());
    std::fs::remove_dir_all(dir).unwrap();
}

/// A PNG announcing `width × height` RGB pixels in its header (IHDR), and holding none.
fn png_header_only(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut crc = !0u32;
        for &b in bytes {
            crc ^= u32::from(b);
            for _ in 0..8 {
                crc = if crc & 1 == 1 {
                    (crc >> 1) ^ 0xEDB8_8320
                } else {
                    crc >> 1
                };
            }
        }
        !crc
    }
    let mut png = vec![0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    let mut header = width.to_be_bytes().to_vec();
    header.extend(height.to_be_bytes());
    header.extend([8, 2, 0, 0, 0]);
    // The header, then an empty data chunk and the end: a reader finds the size and
    // would find no pixels.
    for (kind, data) in [
        (b"IHDR", header),
        (b"IDAT", Vec::new()),
        (b"IEND", Vec::new()),
    ] {
        let mut chunk = kind.to_vec();
        chunk.extend(&data);
        png.extend((data.len() as u32).to_be_bytes());
        png.extend(&chunk);
        png.extend(crc32(&chunk).to_be_bytes());
    }
    png
}

fn scene_with_texture(dir: &Path, texture: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenes/textures.json"))
        .unwrap()
        .replace("textures/uv-grid.png", texture);
    let path = dir.join("scene.json");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_texture_is_checked_from_its_header_before_it_is_decoded() {
    let dir = scratch("texture");
    std::fs::write(dir.join("huge.png"), png_header_only(65536, 65536)).unwrap();
    let scene = scene_with_texture(&dir, "huge.png");
    let out = whitted_within(
        root(),
        &["render", scene.to_str().unwrap(), "-o", "x.png"],
        Duration::from_secs(20),
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("65536×65536 = 4294967296 texels, more than the limit of 16777216")
            && stderr.contains("--max-texture-pixels"),
        "{stderr}"
    );
    // The limit counts the textures together (the scene uses the picture twice), and the
    // flag moves it.
    std::fs::copy(
        root().join("scenes/textures/uv-grid.png"),
        dir.join("grid.png"),
    )
    .unwrap();
    let scene = scene_with_texture(&dir, "grid.png");
    let (w, h) = image::image_dimensions(dir.join("grid.png")).unwrap();
    let texels = (2 * u64::from(w) * u64::from(h)).to_string();
    let png = dir.join("x.png");
    for (limit, ok) in [
        (texels.clone(), true),
        ((texels.parse::<u64>().unwrap() - 1).to_string(), false),
    ] {
        let out = whitted(&[
            "render",
            scene.to_str().unwrap(),
            "--width",
            "8",
            "--height",
            "6",
            "--max-texture-pixels",
            &limit,
            "-o",
            png.to_str().unwrap(),
        ]);
        assert_eq!(out.status.success(), ok, "{limit}: {}", text(&out.stderr));
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_fifo_or_a_device_as_texture_is_an_error_not_a_hang() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe.png");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        panic!("mkfifo is needed for this test");
    }
    for texture in [fifo.to_str().unwrap(), "/dev/zero"] {
        let scene = scene_with_texture(&dir, texture);
        let out = whitted_within(
            root(),
            &["render", scene.to_str().unwrap(), "-o", "x.png"],
            Duration::from_secs(20),
        );
        assert_eq!(
            out.status.code(),
            Some(1),
            "{texture}: {}",
            text(&out.stderr)
        );
        let stderr = text(&out.stderr);
        assert!(
            stderr
                .contains("it is not a regular file (a pipe or a device); a texture is a picture file (PNG or JPEG)"),
            "{stderr}"
        );
        // An absolute path is not said to be relative to the scene's folder.
        assert!(
            !stderr.contains("relative to the scene's folder"),
            "{stderr}"
        );
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_nff_file_over_the_scene_limit_is_refused_by_render_and_convert() {
    let dir = scratch("nff");
    let nff = root().join("scenes/spd/tetra.nff");
    let size = std::fs::metadata(&nff).unwrap().len();
    let limit = (size - 1).to_string();
    let json = dir.join("t.json");
    let png = dir.join("t.png");
    let over = format!("the file is {size} bytes, more than the limit of {limit}");
    for args in [
        vec![
            "convert",
            nff.to_str().unwrap(),
            "-o",
            json.to_str().unwrap(),
        ],
        vec!["render", nff.to_str().unwrap(), "-o", png.to_str().unwrap()],
    ] {
        let mut args = args;
        args.extend(["--max-scene-bytes", &limit]);
        let out = whitted(&args);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains(&over) && stderr.contains("--max-scene-bytes"),
            "{stderr}"
        );
    }
    assert!(!json.exists() && !png.exists());
    // At its own size, it converts.
    let size = size.to_string();
    let out = whitted(&[
        "convert",
        nff.to_str().unwrap(),
        "-o",
        json.to_str().unwrap(),
        "--max-scene-bytes",
        &size,
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::remove_dir_all(dir).unwrap();
}

/// The rows of README's "Limits" table: (limit, default, raised by).
fn readme_limits() -> Vec<(String, String, String)> {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let section = readme
        .split("\n## Limits\n")
        .nth(1)
        .expect("README has a Limits section");
    // The first table: from its header to the first line that is not a row.
    let table = section
        .split("\n| limit |")
        .nth(1)
        .expect("the table of limits");
    table
        .lines()
        .skip(1)
        .skip_while(|l| l.starts_with("|---"))
        .take_while(|l| l.starts_with("| "))
        .map(|l| {
            let cells: Vec<String> = l.split('|').map(|c| c.trim().to_string()).collect();
            (cells[1].clone(), cells[2].clone(), cells[3].clone())
        })
        .collect()
}

/// The first number of a cell, without its thousands separators.
fn first_number(cell: &str) -> u64 {
    let digits: String = cell
        .chars()
        .skip_while(|c| !c.is_ascii_digit())
        .take_while(|c| c.is_ascii_digit() || *c == ',')
        .filter(char::is_ascii_digit)
        .collect();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("no number in {cell:?}"))
}

#[test]
fn the_readme_limits_table_is_the_programs() {
    use whitted::scene;
    let rows = readme_limits();
    // Each flag's default, from the program's constants.
    let flags: [(&str, u64); 11] = [
        ("--max-pixels", scene::MAX_PIXELS),
        ("--max-scene-bytes", scene::MAX_SCENE_BYTES),
        ("--max-texture-pixels", scene::MAX_TEXTURE_PIXELS),
        ("--max-polygon-vertices", scene::MAX_POLYGON_VERTICES),
        ("--max-mesh-bytes", scene::MAX_MESH_BYTES),
        ("--max-triangles", scene::MAX_TRIANGLES),
        ("--max-rays-per-pixel", scene::DEFAULT_MAX_RAYS_PER_PIXEL),
        (
            "--max-tree-nodes",
            whitted::tracer::budget::DEFAULT_MAX_TREE_NODES,
        ),
        ("--max-tree-rays", whitted::serve::DEFAULT_TREE_MAX_RAYS),
        ("--max-input-bytes", whitted::cli::MAX_INPUT_BYTES),
        ("--max-runs", whitted::teach::cost::MOST_RUNS as u64),
    ];
    let fixed: [(&str, u64); 4] = [
        ("`max_depth`", u64::from(scene::MAX_DEPTH_LIMIT)),
        ("`--samples`", u64::from(whitted::cli::MAX_SAMPLES)),
        (
            "`--aa-depth`",
            u64::from(whitted::stages::sampling::MAX_ADAPTIVE_DEPTH),
        ),
        ("`--threads`", whitted::cli::MAX_THREADS as u64),
    ];
    assert_eq!(rows.len(), flags.len() + fixed.len(), "{rows:?}");
    for (flag, default) in flags {
        let row = rows
            .iter()
            .find(|r| r.2.starts_with(&format!("`{flag}`")))
            .unwrap_or_else(|| panic!("{flag} is not in the table"));
        assert_eq!(first_number(&row.1), default, "{flag}: {row:?}");
    }
    // --max-pixels' own ceiling.
    let pixels = rows.iter().find(|r| r.2.starts_with("`--max-pixels`"));
    assert_eq!(
        first_number(&pixels.unwrap().2),
        scene::MAX_PIXELS_LIMIT,
        "{pixels:?}"
    );
    for (name, limit) in fixed {
        let row = rows
            .iter()
            .find(|r| r.0 == name)
            .unwrap_or_else(|| panic!("{name} is not in the table"));
        assert_eq!((first_number(&row.1), row.2.as_str()), (limit, "fixed"));
    }
    // Every limit option of every command is in the table, and accepted by it.
    let mut seen = std::collections::BTreeSet::new();
    for command in [
        "render", "trace", "explain", "stages", "cost", "convert", "serve", "diff",
    ] {
        let help = text(&whitted(&[command, "--help"]).stdout);
        for word in help.split_whitespace() {
            if word.starts_with("--max-") {
                let flag = word.trim_end_matches(|c: char| !c.is_ascii_alphanumeric());
                seen.insert(flag.to_string());
            }
        }
    }
    let listed: std::collections::BTreeSet<String> =
        flags.iter().map(|(f, _)| f.to_string()).collect();
    // --max-depth sets the termination depth (under the fixed `max_depth` limit).
    seen.remove("--max-depth");
    assert_eq!(seen, listed);
}

#[test]
fn diff_images_checks_a_pictures_size_before_decoding_it() {
    let dir = scratch("diff-huge");
    // 68 bytes whose header claims 100000×100000 pixels.
    let huge = dir.join("huge.png");
    std::fs::write(&huge, png_header_only(100_000, 100_000)).unwrap();
    let grid = root().join("scenes/textures/uv-grid.png");
    let heat = dir.join("heat.png");
    let out = whitted_within(
        root(),
        &[
            "diff",
            "--images",
            huge.to_str().unwrap(),
            grid.to_str().unwrap(),
            "--heat",
            heat.to_str().unwrap(),
        ],
        Duration::from_secs(20),
    );
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("100000×100000 = 10000000000 pixels, more than the limit of 16777216")
            && stderr.contains("--max-pixels"),
        "{stderr}"
    );
    assert!(!heat.exists());
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn diff_heat_never_overwrites_a_picture_it_compares() {
    let dir = scratch("diff-heat");
    let grid = root().join("scenes/textures/uv-grid.png");
    let a = dir.join("a.png");
    let b = dir.join("diff-heat.png");
    std::fs::copy(&grid, &a).unwrap();
    std::fs::copy(&grid, &b).unwrap();
    std::os::unix::fs::symlink(&a, dir.join("link.png")).unwrap();
    let before = std::fs::read(&a).unwrap();
    // The same path, a link to it, another spelling of it, and the default `diff-heat.png`
    // when B has that name in the current folder.
    for heat in [
        Some("a.png"),
        Some("link.png"),
        Some("./../{dir}/a.png"),
        None,
    ] {
        let mut args = vec!["diff", "--images", "a.png", "diff-heat.png"];
        let spelt;
        if let Some(h) = heat {
            spelt = h.replace("{dir}", &dir.file_name().unwrap().to_string_lossy());
            args.extend(["--heat", spelt.as_str()]);
        }
        let out = whitted_within(&dir, &args, Duration::from_secs(20));
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{heat:?}: {stderr}");
        assert!(
            stderr.contains("is the file being read"),
            "{heat:?}: {stderr}"
        );
        assert_eq!(std::fs::read(&a).unwrap(), before, "{heat:?}");
        assert_eq!(std::fs::read(&b).unwrap(), before, "{heat:?}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[cfg(unix)]
#[test]
fn standard_output_is_written_to_a_pipe_and_a_failed_write_exits_1() {
    use std::process::Stdio;
    // `> /dev/full`: the write fails, and so does the command.
    for args in [
        vec!["trace", "scenes/lessons/02-sphere.json", "--pixel", "40,30"],
        vec![
            "explain",
            "scenes/lessons/02-sphere.json",
            "--pixel",
            "40,30",
        ],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
            .args(&args)
            .current_dir(root())
            .stdout(full)
            .output()
            .unwrap();
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("cannot write standard output"), "{stderr}");
    }
    // `-o /dev/stdout` into a pipe: the PNG comes through the pipe.
    let out = Command::new(env!("CARGO_BIN_EXE_whitted"))
        .args([
            "render",
            "scenes/lessons/02-sphere.json",
            "--width",
            "8",
            "--height",
            "6",
            "-o",
            "/dev/stdout",
        ])
        .current_dir(root())
        .stdout(Stdio::piped())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    let picture = image::load_from_memory(&out.stdout).expect("a PNG on the pipe");
    assert_eq!((picture.width(), picture.height()), (8, 6));
}

#[test]
fn a_jpeg_texture_loads_within_the_same_limit() {
    let dir = scratch("jpeg");
    let grid = image::open(root().join("scenes/textures/uv-grid.png")).unwrap();
    let jpeg = dir.join("grid.jpg");
    grid.to_rgb8().save(&jpeg).unwrap();
    let scene = scene_with_texture(&dir, "grid.jpg");
    let (w, h) = (grid.width(), grid.height());
    let texels = 2 * u64::from(w) * u64::from(h);
    let png = dir.join("x.png");
    for (limit, ok) in [(texels, true), (texels - 1, false)] {
        let limit = limit.to_string();
        let out = whitted(&[
            "render",
            scene.to_str().unwrap(),
            "--width",
            "8",
            "--height",
            "6",
            "--max-texture-pixels",
            &limit,
            "-o",
            png.to_str().unwrap(),
        ]);
        assert_eq!(out.status.success(), ok, "{limit}: {}", text(&out.stderr));
    }
    // The picture's texels are the JPEG's (within its lossy coding), not a fallback colour.
    let loaded = whitted::scene::load(&scene).unwrap();
    let used = loaded.materials.iter().find_map(|m| match &m.texture {
        Some(whitted::scene::texture::Texture::Image(t)) => Some(t.clone()),
        _ => None,
    });
    let texture = used.expect("an image texture");
    assert_eq!((texture.width, texture.height), (w, h));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn diff_and_coursework_answers_read_their_input_within_a_limit() {
    let dir = scratch("input-limits");
    // An endless device is read no further than the limit, at once, with the flag named.
    #[cfg(unix)]
    for args in [
        &["diff", "/dev/zero", "/dev/zero"][..],
        &["coursework", "answers", "/dev/zero"][..],
    ] {
        let out = whitted_within(root(), args, Duration::from_secs(20));
        let stderr = text(&out.stderr);
        assert!(
            matches!(out.status.code(), Some(1 | 2))
                && stderr.contains("cannot read /dev/zero: it gives more than 67108864 bytes")
                && stderr.contains("--max-input-bytes"),
            "{args:?}: {stderr}"
        );
    }
    // A file over the limit is refused from its size (a sparse file, no disk).
    let big = dir.join("cases.json");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(100 << 20)
        .unwrap();
    let out = whitted_within(
        root(),
        &["coursework", "answers", big.to_str().unwrap()],
        Duration::from_secs(20),
    );
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("the file is 104857600 bytes, more than the limit of 67108864"),
        "{}",
        text(&out.stderr)
    );
    // The flag lowers and raises the limit.
    let cases = text(&whitted(&["coursework", "cases", "--assignment", "sphere"]).stdout);
    let small = dir.join("sphere.json");
    std::fs::write(&small, &cases).unwrap();
    let path = small.to_str().unwrap();
    let size = cases.len().to_string();
    let under = (cases.len() - 1).to_string();
    let refused = whitted(&["coursework", "answers", path, "--max-input-bytes", &under]);
    assert_eq!(refused.status.code(), Some(1), "{}", text(&refused.stderr));
    assert!(text(&refused.stderr).contains(&format!("the file is {size} bytes")));
    let out = whitted(&["coursework", "answers", path, "--max-input-bytes", &size]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), cases);
    std::fs::remove_dir_all(dir).unwrap();
}
