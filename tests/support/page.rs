//! What the browser test and the page's benchmark share: waiting for the page, clicking a
//! pixel, and opening every shipped scene.

#![allow(dead_code)]

use std::path::PathBuf;
use std::time::Duration;

use serde_json::{json, Value};

use crate::support::Served;
use crate::webdriver::Session;

/// How long a wait for the page may take before it fails.
pub const LONG: Duration = Duration::from_secs(30);

/// No errors in the page or the browser's console so far.
pub fn no_console_errors(session: &Session<'_>, when: &str) {
    let errors = session.execute("return window.whitted.errors", json!([]));
    assert_eq!(errors, json!([]), "{when}: errors in the page");
    let severe: Vec<Value> = session
        .console()
        .into_iter()
        .filter(|m| m["level"] == "SEVERE")
        .collect();
    assert!(severe.is_empty(), "{when}: console errors {severe:?}");
}

/// Clicks pixel `(x, y)` of the image with the mouse and waits for its tree and steps;
/// returns the page's click-to-tree time in milliseconds.
pub fn click_pixel(session: &Session<'_>, x: u32, y: u32) -> f64 {
    // The picture must hold still first (the same place for 100 ms): a panel that is still
    // filling in may move it by a pixel between finding where to click and the click.
    session.wait_for(
        "the picture to stay where it is",
        "const c = document.getElementById('image-0');
         c.scrollIntoView({ block: 'center', inline: 'nearest' });
         const r = c.getBoundingClientRect();
         const at = [r.left, r.top, r.width, r.height, c.width, c.height].join(',');
         const now = performance.now();
         if (window.__pictureAt !== at) { window.__pictureAt = at; window.__pictureSince = now; }
         return now - window.__pictureSince >= 100;",
        LONG,
    );
    // The whole window position (mouse events carry whole CSS pixels) that the page maps
    // to (x, y), found with the page's own formula: the picture may be drawn at any scale.
    let at = session.execute(
        "const [x, y] = arguments;
         const c = document.getElementById('image-0');
         c.scrollIntoView({ block: 'center', inline: 'nearest' });
         const r = c.getBoundingClientRect();
         const inside = (v, lo, size, n) => { for (const d of [0, 1, -1, 2, -2]) {
             const p = Math.round(lo + (v + 0.5) * size / n) + d;
             if (Math.floor((p - lo) * n / size) === v) return p; } return null; };
         return [inside(x, r.left, r.width, c.width), inside(y, r.top, r.height, c.height),
                 window.whitted.timings.clickToTree.length];",
        json!([x, y]),
    );
    let before = at[2].as_u64().unwrap();
    let (px, py) = (
        at[0].as_i64().expect("a window position for the pixel"),
        at[1].as_i64().expect("a window position for the pixel"),
    );
    session.click_in_window(px, py);
    let ms = session.wait_for(
        "the tree and steps of the clicked pixel",
        &format!(
            "const t = window.whitted.timings.clickToTree;
             return t.length > {before} && t[t.length - 1].ms"
        ),
        LONG,
    );
    let pixel = session.execute("return window.whitted.pixel", json!([]));
    assert_eq!(
        pixel,
        json!([x, y]),
        "the click landed on the pixel aimed at"
    );
    ms.as_f64().unwrap()
}

/// Waits until the page has drawn a finished render of the server's current scene.
pub fn wait_rendered(session: &Session<'_>, server: &Served) {
    let version = server.get("/api/status").json()["version"].clone();
    session.wait_for(
        "a finished render",
        &format!("const r = window.whitted.rendered; return r && r.version === {version} && window.whitted.version === {version}"),
        LONG,
    );
}

/// The scene files shipped in `scenes/`, `scenes/lessons/` and `scenes/hard/`, sorted.
pub fn shipped_scenes() -> Vec<PathBuf> {
    let root = crate::support::root();
    let mut scenes: Vec<PathBuf> = ["scenes", "scenes/lessons", "scenes/hard"]
        .iter()
        .flat_map(|d| {
            std::fs::read_dir(root.join(d))
                .unwrap()
                .map(|e| e.unwrap().path())
        })
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| p.strip_prefix(root).unwrap().to_path_buf())
        .collect();
    scenes.sort();
    scenes
}

/// The Standard Procedural Databases scenes in `scenes/spd/`, sorted.
pub fn spd_scenes() -> Vec<PathBuf> {
    let root = crate::support::root();
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(root.join("scenes/spd"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "nff"))
        .map(|p| p.strip_prefix(root).unwrap().to_path_buf())
        .collect();
    scenes.sort();
    scenes
}

/// What opening one scene in the page took.
#[derive(Debug)]
pub struct SceneTiming {
    /// The scene file.
    pub scene: PathBuf,
    /// From opening the page to its first finished render, in milliseconds.
    pub first_render_ms: f64,
    /// The server's time for that render.
    pub render_ms: f64,
    /// The pixel with the most rays, and how many.
    pub pixel: (u32, u32),
    /// Rays of that pixel.
    pub rays: u64,
    /// The best of three clicks on that pixel, from the click to its tree shown.
    pub click_ms: f64,
    /// The longest task that kept the tab busy during the clicks (0 when none took more
    /// than 50 ms).
    pub longest_task_ms: f64,
}

/// Opens every shipped scene in the page and clicks its costliest pixel three times;
/// checks that the page shows no error; prints and returns the timings.
pub fn open_every_scene(session: &Session<'_>) -> Vec<SceneTiming> {
    open_scenes(session, &shipped_scenes())
}

/// [`open_every_scene`] for the scenes `paths`.
pub fn open_scenes(session: &Session<'_>, paths: &[PathBuf]) -> Vec<SceneTiming> {
    println!("scene                                   first render  render   pixel        rays  click-to-tree  longest task");
    let mut timings = Vec::new();
    for path in paths {
        let server = Served::start(path, &[]);
        session.goto(&server.url);
        wait_rendered(session, &server);
        let t = session.execute("return window.whitted.timings", json!([]));
        let legend = server.get("/api/legend?kind=rays").json();
        let at = &legend["scale"]["max_at"];
        let pixel = (
            at[0].as_u64().unwrap() as u32,
            at[1].as_u64().unwrap() as u32,
        );
        let tasks_before = session
            .execute("return window.whitted.longTasks.length", json!([]))
            .as_u64()
            .unwrap_or(0);
        let click_ms = (0..3)
            .map(|_| click_pixel(session, pixel.0, pixel.1))
            .fold(f64::INFINITY, f64::min);
        let longest_task_ms = session
            .execute(
                "return window.whitted.longTasks.slice(arguments[0]).reduce((m, t) => Math.max(m, t.ms), 0)",
                json!([tasks_before]),
            )
            .as_f64()
            .unwrap_or(0.0);
        let timing = SceneTiming {
            scene: path.clone(),
            first_render_ms: t["firstRender"].as_f64().unwrap(),
            render_ms: t["firstRenderServer"].as_f64().unwrap(),
            pixel,
            rays: legend["scale"]["max"].as_f64().unwrap_or(0.0) as u64,
            click_ms,
            longest_task_ms,
        };
        println!(
            "{:<40} {:>8.0} ms {:>6.0} ms  ({:>3}, {:>3}) {:>6}  {:>8.1} ms  {:>8.0} ms",
            path.display(),
            timing.first_render_ms,
            timing.render_ms,
            pixel.0,
            pixel.1,
            timing.rays,
            timing.click_ms,
            timing.longest_task_ms
        );
        no_console_errors(session, &path.display().to_string());
        // Leave the page before its server stops, so that it does not poll a closed port.
        session.goto("about:blank");
        session.console();
        timings.push(timing);
    }
    timings
}
