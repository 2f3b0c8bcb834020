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
    let canvas = session.find("#image-0");
    let rect = session.execute(
        "const c = document.getElementById('image-0'); const r = c.getBoundingClientRect();
         return [r.width, r.height, c.width, c.height, window.whitted.timings.clickToTree.length];",
        json!([]),
    );
    let f = |i: usize| rect[i].as_f64().unwrap();
    let (w, h, cw, ch) = (f(0), f(1), f(2), f(3));
    let before = rect[4].as_u64().unwrap();
    let dx = ((f64::from(x) + 0.5) * w / cw - w / 2.0).round() as i64;
    let dy = ((f64::from(y) + 0.5) * h / ch - h / 2.0).round() as i64;
    session.click_at(&canvas, dx, dy);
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
}

/// Opens every shipped scene in the page and clicks its costliest pixel three times;
/// checks that the page shows no error; prints and returns the timings.
pub fn open_every_scene(session: &Session<'_>) -> Vec<SceneTiming> {
    println!("scene                                   first render  render   pixel        rays  click-to-tree");
    let mut timings = Vec::new();
    for path in shipped_scenes() {
        let server = Served::start(&path, &[]);
        session.goto(&server.url);
        wait_rendered(session, &server);
        let t = session.execute("return window.whitted.timings", json!([]));
        let legend = server.get("/api/legend?kind=rays").json();
        let at = &legend["scale"]["max_at"];
        let pixel = (
            at[0].as_u64().unwrap() as u32,
            at[1].as_u64().unwrap() as u32,
        );
        let click_ms = (0..3)
            .map(|_| click_pixel(session, pixel.0, pixel.1))
            .fold(f64::INFINITY, f64::min);
        let timing = SceneTiming {
            scene: path.clone(),
            first_render_ms: t["firstRender"].as_f64().unwrap(),
            render_ms: t["firstRenderServer"].as_f64().unwrap(),
            pixel,
            rays: legend["scale"]["max"].as_f64().unwrap_or(0.0) as u64,
            click_ms,
        };
        println!(
            "{:<40} {:>8.0} ms {:>6.0} ms  ({:>3}, {:>3}) {:>6}  {:>8.1} ms",
            path.display(),
            timing.first_render_ms,
            timing.render_ms,
            pixel.0,
            pixel.1,
            timing.rays,
            timing.click_ms
        );
        no_console_errors(session, &path.display().to_string());
        // Leave the page before its server stops, so that it does not poll a closed port.
        session.goto("about:blank");
        session.console();
        timings.push(timing);
    }
    timings
}
