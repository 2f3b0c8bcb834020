//! The page in a real browser: `whitted serve` on a free port, driven through WebDriver in
//! headless Chromium. It checks what a student does with it (the render, a click on a
//! glass pixel, the steps of one ray, the depth view and a settings change, a bad edit of
//! the scene and its fix, the compare view), against the command line's own output, and
//! that every shipped scene opens and answers a click. Screenshots of each
//! state go to `target/browser/`.
//!
//! The test fails, never skips, when Chromium or chromedriver is missing.

#[path = "support/page.rs"]
mod page;
mod support;
#[path = "support/webdriver.rs"]
mod webdriver;

use std::path::{Path, PathBuf};
use std::time::Duration;

use page::{click_pixel, no_console_errors, wait_rendered, LONG};
use serde_json::{json, Value};
use support::{scratch, whitted, Served};
use webdriver::{screenshot_dir, Driver, Session};

/// Saves a screenshot and checks that it shows something (many colours, not one).
fn shot(session: &Session<'_>, name: &str, element: Option<&str>) -> PathBuf {
    match element {
        None => session.execute(
            "window.scrollTo(0, 0); document.activeElement.blur()",
            json!([]),
        ),
        Some(e) => session.execute(
            "arguments[0].scrollIntoView({block: 'start'})",
            json!([{ "element-6066-11e4-a52e-4f735466cecf": e }]),
        ),
    };
    let png = session.screenshot(element);
    let image = image::load_from_memory(&png).expect("a PNG").to_rgb8();
    let mut colours: Vec<[u8; 3]> = image.pixels().step_by(7).map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(
        colours.len() > 50,
        "{name}: the screenshot looks blank ({} colours)",
        colours.len()
    );
    let path = screenshot_dir().join(format!("{name}.png"));
    std::fs::write(&path, &png).expect("the screenshot is written");
    path
}

fn count_nodes(tree: &Value) -> usize {
    fn walk(n: &Value) -> usize {
        1 + n["children"]
            .as_array()
            .unwrap()
            .iter()
            .map(walk)
            .sum::<usize>()
    }
    tree["samples"].as_array().unwrap().iter().map(walk).sum()
}

fn trace_json(args: &[&str]) -> Value {
    let dir = scratch("browser-trace");
    let out = dir.join("t.json");
    let mut all = vec![
        "trace",
        "scenes/glass-cube.json",
        "--pixel",
        "160,60",
        "--json",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    assert!(whitted(&all).status.success());
    serde_json::from_str(&std::fs::read_to_string(out).unwrap()).unwrap()
}

fn four(c: &Value) -> String {
    let v: Vec<String> = c
        .as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:.4}", x.as_f64().unwrap()))
        .collect();
    format!("({})", v.join(", "))
}

/// A wait that starts before the page is ready counts the page's errors as "not yet":
/// right after a navigation `window.whitted` is not defined, and reading it throws.
#[test]
fn a_wait_treats_a_page_that_is_not_ready_as_not_ready() {
    let dir = scratch("browser-wait");
    let server = Served::start(Path::new("scenes/lessons/02-sphere.json"), &[]);
    let driver = Driver::start();
    let session = driver.session(&dir.join("profile"), 800, 600);

    // What the script reads is defined 300 ms after the wait has started.
    session.goto("about:blank");
    session.execute(
        "setTimeout(() => { window.later = { ready: 'yes' }; }, 300)",
        json!([]),
    );
    let value = session.wait_for("window.later", "return window.later.ready", LONG);
    assert_eq!(value, json!("yes"));

    // A navigation still in flight when the wait starts: the old page, then none, then
    // the page before its scripts have run.
    session.execute(
        "setTimeout(() => { window.location.href = arguments[0]; }, 0)",
        json!([server.url]),
    );
    wait_rendered(&session, &server);

    // At the deadline the wait fails and says what it last saw.
    let failed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        session.wait_for(
            "something never defined",
            "return window.never.defined",
            Duration::from_millis(300),
        )
    }));
    let message = failed.expect_err("the wait fails at its deadline");
    let message = message
        .downcast_ref::<String>()
        .cloned()
        .unwrap_or_default();
    assert!(
        message.contains("something never defined")
            && message.contains("the script threw")
            && message.contains("reading 'defined'"),
        "{message}"
    );
}

#[test]
fn the_page_debugs_a_glass_pixel_and_opens_every_shipped_scene() {
    let dir = scratch("browser");
    let scene = dir.join("glass-cube.json");
    let good = std::fs::read_to_string("scenes/glass-cube.json").unwrap();
    std::fs::write(&scene, &good).unwrap();
    let server = Served::start(&scene, &[]);
    let driver = Driver::start();
    let session = driver.session(&dir.join("profile"), 1600, 1150);

    // The page loads and the render completes.
    session.goto(&server.url);
    wait_rendered(&session, &server);
    let first = session.execute("return window.whitted.timings", json!([]));
    println!(
        "glass-cube: first render shown {:.0} ms after the page was opened (render {:.0} ms)",
        first["firstRender"].as_f64().unwrap(),
        first["firstRenderServer"].as_f64().unwrap()
    );
    no_console_errors(&session, "after loading");
    shot(&session, "1-loaded", None);

    // A click on pixel (160, 60) shows the tree `whitted trace --json` writes.
    let cli = trace_json(&[]);
    let ms = click_pixel(&session, 160, 60);
    println!("glass-cube (160, 60): tree and steps {ms:.1} ms after the click");
    let rows = session.execute(
        "return document.querySelectorAll('#tree .row').length",
        json!([]),
    );
    assert_eq!(
        rows.as_u64(),
        Some(count_nodes(&cli) as u64),
        "one row per ray"
    );
    let summary = session.text(&session.find("#tree-summary"));
    assert!(
        summary.contains(&format!("{} rays", count_nodes(&cli))),
        "{summary}"
    );
    assert!(summary.contains(&four(&cli["color"])), "{summary}");
    let root = session.text(&session.find("#tree .row[data-id='1']"));
    assert!(
        root.contains(&format!("→ {}", four(&cli["color"]))),
        "{root}"
    );
    let page_color = session.execute("return window.whitted.tree.tree.color", json!([]));
    assert_eq!(
        page_color, cli["color"],
        "the root's colour, to the last digit"
    );
    shot(&session, "2-tree", None);

    // Ray #4's steps are what `whitted explain --ray 4` prints.
    session.click(&session.find("#tree .row[data-id='4']"));
    session.wait_for(
        "the steps of #4",
        "return document.getElementById('steps').dataset.node === '4'",
        LONG,
    );
    let steps = session.execute(
        "return document.getElementById('steps').textContent",
        json!([]),
    );
    let steps = steps.as_str().unwrap();
    let explained = whitted(&[
        "explain",
        scene.to_str().unwrap(),
        "--pixel",
        "160,60",
        "--ray",
        "4",
    ]);
    assert_eq!(
        steps,
        String::from_utf8_lossy(&explained.stdout),
        "the same text as the command line"
    );
    assert!(
        steps.lines().count() > 40,
        "#4 has its intersection tests, shading and sum"
    );
    let t = cli["samples"][0]["children"][2]["hit"]["t"]
        .as_f64()
        .unwrap();
    assert!(
        steps.contains(&format!("{t:.4}")),
        "#4's hit t = {t:.4} is in its steps"
    );
    shot(&session, "3-steps", None);
    shot(&session, "3-svg", Some(&session.find("#svg-panel")));
    no_console_errors(&session, "after selecting #4");

    // The cuts view: where total internal reflection strikes, counted in its legend.
    session.click(&session.find("#view option[value='cuts']"));
    session.wait_for(
        "the cuts legend",
        "const t = document.getElementById('legend').textContent; return t.includes('total internal reflection (11473 px)')",
        LONG,
    );
    shot(&session, "4-cuts", None);

    // The depth view, then max_depth 2: the view and the tree change.
    session.click(&session.find("#view option[value='depth']"));
    session.wait_for(
        "the depth legend",
        "const t = document.querySelector('#legend .title'); return t && t.textContent.startsWith('depth reached')",
        LONG,
    );
    let legend = session.text(&session.find("#legend"));
    assert!(legend.contains("depth 8"), "{legend}");
    shot(&session, "4-depth", None);
    let input = session.find("#s0-max-depth");
    session.clear(&input);
    session.send_keys(&input, "2\u{E004}");
    let shallow = trace_json(&["--max-depth", "2"]);
    let expected = count_nodes(&shallow);
    session.wait_for(
        "the tree at max_depth 2",
        &format!("return document.getElementById('tree-summary').dataset.nodes === '{expected}'"),
        LONG,
    );
    assert_ne!(expected, count_nodes(&cli));
    let page_color = session.execute("return window.whitted.tree.tree.color", json!([]));
    assert_eq!(page_color, shallow["color"]);
    session.wait_for(
        "the depth view at max_depth 2",
        "const t = document.getElementById('legend').textContent; return t.includes('depth 2') && !t.includes('depth 3')",
        LONG,
    );
    let cut = session.text(&session.find("#tree .row[data-id='6']"));
    assert!(
        cut.contains("max_depth") && cut.contains("its depth 3 > max_depth 2"),
        "{cut}"
    );
    shot(&session, "5-max-depth", None);
    no_console_errors(&session, "after the settings change");

    // A bad edit of the scene shows the command line's error; a good one recovers.
    std::fs::write(&scene, good.replace("\"ior\": 1.5", "\"ior\": 500")).unwrap();
    let out = whitted(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.join("x.png").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let message = &stderr[stderr.find("error: ").expect("an error")..];
    let shown = session.wait_for(
        "the scene's error",
        "const e = document.getElementById('error'); return !e.hidden && document.getElementById('error-text').textContent",
        LONG,
    );
    assert_eq!(shown.as_str().unwrap().trim_end(), message.trim_end());
    assert!(
        message.contains("glass-cube.json:") && message.contains("ior"),
        "{message}"
    );
    shot(&session, "6-error", None);
    std::fs::write(
        &scene,
        good.replace(
            "\"background\": [0.08, 0.1, 0.16]",
            "\"background\": [0.3, 0.1, 0.1]",
        ),
    )
    .unwrap();
    session.wait_for(
        "the error to go",
        "return document.getElementById('error').hidden",
        LONG,
    );
    wait_rendered(&session, &server);
    session.wait_for(
        "the tree of the new scene",
        "const r = window.whitted.tree; return r && r.version === window.whitted.version",
        LONG,
    );
    shot(&session, "7-recovered", None);

    // The compare view: B with max_depth 3 beside A, and the diff of the pixel's trees.
    session.click(&session.find("#view option[value='image']"));
    session.click(&session.find("#compare"));
    let b = session.find("#s1-max-depth");
    session.clear(&b);
    session.send_keys(&b, "3\u{E004}");
    let b_nodes = count_nodes(&trace_json(&["--max-depth", "3"]));
    let diff = session.wait_for(
        "the tree diff",
        &format!(
            "const d = document.getElementById('diff-summary').textContent; return d.includes('B: {b_nodes} rays') && d"
        ),
        LONG,
    );
    assert!(
        diff.as_str()
            .unwrap()
            .contains(&format!("A: {expected} rays")),
        "{diff}"
    );
    session.wait_for(
        "B's render",
        "const w = window.whitted, r = w.renderedB; return r && r.generation === w.generations[1]",
        LONG,
    );
    shot(&session, "8-compare", None);
    no_console_errors(&session, "at the end");
    session.goto("about:blank");
    session.console();
    drop(server);

    every_shipped_scene(&session);
    assert!(Path::new(&screenshot_dir()).join("2-tree.png").exists());
}

/// Every shipped scene opens in the page, and a click on its costliest pixel (the one
/// with the most rays) shows that pixel's tree. How fast is measured, not asserted, here
/// (the page's speed targets are in `benches/page.rs`): a test that times itself fails
/// when another build loads the machine.
fn every_shipped_scene(session: &Session<'_>) {
    let timings = page::open_every_scene(session);
    assert_eq!(timings.len(), page::shipped_scenes().len());
    for t in &timings {
        assert!(
            t.rays > 0,
            "{}: its costliest pixel has rays",
            t.scene.display()
        );
        assert!(t.click_ms.is_finite() && t.first_render_ms.is_finite());
    }
}
