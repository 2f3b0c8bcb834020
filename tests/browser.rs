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
    why_this_colour(&session, &cli);
    kept_in_the_url(&session, &server);

    steps_of_ray_4(&session, &scene, &cli);
    // The cuts view: where total internal reflection strikes, counted in its legend.
    session.click(&session.find("#view option[value='cuts']"));
    session.wait_for(
        "the cuts legend",
        "const t = document.getElementById('legend').textContent; return t.includes('total internal reflection (11473 px)')",
        LONG,
    );
    shot(&session, "4-cuts", None);
    hover_reads_the_view(&session);
    fast_view_switches_end_on_one_view(&session);

    let expected = depth_and_max_depth(&session, &cli);
    bad_edit_and_fix(&session, &server, &scene, &good, &dir);
    compare_view(&session, expected);
    after_a_503_the_marker_and_the_tree_agree(&session);
    no_console_errors(&session, "at the end");
    session.goto("about:blank");
    session.console();
    drop(server);

    keyboard_only(&driver, &dir);
    every_shipped_scene(&session);
    assert!(Path::new(&screenshot_dir()).join("2-tree.png").exists());
}

/// Ray #4's steps are what `whitted explain --ray 4` prints.
fn steps_of_ray_4(session: &Session<'_>, scene: &Path, cli: &Value) {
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
    shot(session, "3-steps", None);
    shot(session, "3-svg", Some(&session.find("#svg-panel")));
    no_console_errors(session, "after selecting #4");
}

/// The depth view, then max_depth 2: the view and the tree change; the number of rays
/// of the pixel at max_depth 2.
fn depth_and_max_depth(session: &Session<'_>, cli: &Value) -> usize {
    session.click(&session.find("#view option[value='depth']"));
    session.wait_for(
        "the depth legend",
        "const t = document.querySelector('#legend .title'); return t && t.textContent.startsWith('depth reached')",
        LONG,
    );
    let legend = session.text(&session.find("#legend"));
    assert!(legend.contains("depth 8"), "{legend}");
    shot(session, "4-depth", None);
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
    assert_ne!(expected, count_nodes(cli));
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
    shot(session, "5-max-depth", None);
    no_console_errors(session, "after the settings change");
    expected
}

/// A bad edit of the scene shows the command line's error; a good one recovers.
fn bad_edit_and_fix(session: &Session<'_>, server: &Served, scene: &Path, good: &str, dir: &Path) {
    std::fs::write(scene, good.replace("\"ior\": 1.5", "\"ior\": 500")).unwrap();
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
    shot(session, "6-error", None);
    std::fs::write(
        scene,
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
    wait_rendered(session, server);
    session.wait_for(
        "the tree of the new scene",
        "const r = window.whitted.tree; return r && r.version === window.whitted.version",
        LONG,
    );
    shot(session, "7-recovered", None);
}

/// The compare view: B with max_depth 3 beside A (whose tree has `expected` rays), and
/// the diff of the pixel's trees.
fn compare_view(session: &Session<'_>, expected: usize) {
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
    let nowrap = session.execute(
        "const td = document.querySelector('#diff td'); return td && getComputedStyle(td).whiteSpace",
        json!([]),
    );
    assert_eq!(
        nowrap,
        json!("nowrap"),
        "the diff's ray column does not wrap"
    );
    let digits = session.execute(
        "return [window.whitted.differing(0.123456, 0.123457), window.whitted.differing(0.5, 0.25)]",
        json!([]),
    );
    assert_eq!(
        digits,
        json!([["0.123456", "0.123457"], ["0.5000", "0.2500"]])
    );
    shot(session, "8-compare", None);
}

/// The breakdown of the glass pixel: its parts add up to the pixel, and a click on the
/// refraction part goes down to the refraction ray, #4.
fn why_this_colour(session: &Session<'_>, cli: &Value) {
    let terms = session.execute(
        "return [...document.querySelectorAll('#breakdown .terms tr[data-term]')].map((r) => r.dataset.term)",
        json!([]),
    );
    assert_eq!(terms, json!(["Il", "Ks·Is", "Kt·It"]));
    // The parts of #1 are the pixel: the shares add up to 100 %.
    let sum = session.execute(
        "const t = window.WhittedBreakdown.totals(window.whitted.tree.tree);
         const parts = window.WhittedBreakdown.parts(window.whitted.tree.tree.samples[0], t);
         return [0, 1, 2].map((k) => parts.reduce((s, p) => s + p.color[k], 0));",
        json!([]),
    );
    for k in 0..3 {
        let (got, want) = (sum[k].as_f64().unwrap(), cli["color"][k].as_f64().unwrap());
        assert!((got - want).abs() < 1e-9, "channel {k}: {got} vs {want}");
    }
    session.click(&session.find("#breakdown .seg[data-term='Kt·It']"));
    session.wait_for(
        "the breakdown of #4",
        "return document.getElementById('breakdown').dataset.node === '4' && window.whitted.selected === 4",
        LONG,
    );
    let subtotal = session.text(&session.find("#breakdown .subtotal"));
    assert!(
        subtotal.starts_with("#4 and the rays below it give"),
        "{subtotal}"
    );
    shot(session, "2-why", Some(&session.find("#why-panel")));
    session.click(&session.find("#breakdown .crumb"));
}

/// The pixel, the ray and the view are in the URL; opening it shows the same state.
fn kept_in_the_url(session: &Session<'_>, server: &Served) {
    session.click(&session.find("#tree .row[data-id='6']"));
    let search = session.wait_for(
        "the URL to name ray #6",
        "return location.search.includes('node=6') && location.search",
        LONG,
    );
    let search = search.as_str().unwrap().to_string();
    assert!(
        search.contains("x=160") && search.contains("y=60"),
        "{search}"
    );
    let points = session.execute(
        "const p = document.getElementById('path-0'); return Number(p.dataset.points || 0)",
        json!([]),
    );
    assert!(
        points.as_u64().unwrap() >= 3,
        "the path to #6 is drawn over the image"
    );
    session.goto(&format!("{}{search}", server.url));
    session.wait_for(
        "the state of the URL",
        "const w = window.whitted; return w.tree && w.selected === 6 && document.getElementById('steps').dataset.node === '6' && w.pixel.join() === '160,60'",
        LONG,
    );
    wait_rendered(session, server);
    shot(session, "2-url-path", None);
}

/// Hovering a whole-image view shows its numbers at that pixel.
fn hover_reads_the_view(session: &Session<'_>) {
    let canvas = session.find("#image-0");
    session.hover_at(&canvas, 10, 10);
    let text = session.wait_for(
        "the cuts view's numbers under the mouse",
        "const t = document.getElementById('hover').textContent; return t.includes(' rays · ') && t",
        LONG,
    );
    let text = text.as_str().unwrap();
    assert!(
        text.contains("depth")
            && text.contains("tests")
            && text.contains("object")
            && text.contains("cut:"),
        "{text}"
    );
}

/// Four quick switches of the view leave the picture and the legend of the last one.
fn fast_view_switches_end_on_one_view(session: &Session<'_>) {
    session.execute(
        "const s = document.getElementById('view');
         for (const v of ['rays', 'object', 'tests', 'depth']) { s.value = v; s.dispatchEvent(new Event('change')); }",
        json!([]),
    );
    session.wait_for(
        "the depth view's picture and legend",
        "const c = document.getElementById('image-0'), l = document.getElementById('legend');
         return c.dataset.view === 'depth' && l.dataset.view === 'depth' && l.textContent.startsWith('depth reached')",
        LONG,
    );
    std::thread::sleep(Duration::from_millis(300));
    let views = session.execute(
        "return [document.getElementById('image-0').dataset.view, document.getElementById('legend').dataset.view]",
        json!([]),
    );
    assert_eq!(
        views,
        json!(["depth", "depth"]),
        "no late picture of another view"
    );
}

/// While the server answers 503 to the tree, the tree panel names the marked pixel, not
/// the one before; once it answers, both show the new pixel.
fn after_a_503_the_marker_and_the_tree_agree(session: &Session<'_>) {
    session.execute(
        "const real = window.fetch;
         window.busy = true;
         window.fetch = (url, options) => (window.busy && String(url).startsWith('/api/tree'))
           ? Promise.resolve(new Response(JSON.stringify({ error: 'the server is busy' }), { status: 503 }))
           : real(url, options);
         document.getElementById('image-0').focus();",
        json!([]),
    );
    session.keys("\u{E014}");
    let text = session.wait_for(
        "the tree to say the marked pixel is not traced yet",
        "const t = document.getElementById('tree').textContent; return t.startsWith('pixel (161, 60)') && t",
        LONG,
    );
    assert!(text.as_str().unwrap().contains("busy"), "{text}");
    let marker = session.execute(
        "return document.getElementById('marker-0').dataset.pixel",
        json!([]),
    );
    assert_eq!(marker, json!("161,60"));
    session.execute("window.busy = false", json!([]));
    session.wait_for(
        "the tree of the marked pixel",
        "return document.getElementById('tree').dataset.pixel === document.getElementById('marker-0').dataset.pixel && window.whitted.treePixel.join() === '161,60'",
        LONG,
    );
}

/// Without a mouse: Tab to the picture, Enter picks its middle pixel, the arrows move
/// it; the tree is an ARIA tree whose rows the arrows walk, open and close; the scene
/// view orbits and zooms with keys.
fn keyboard_only(driver: &Driver, dir: &Path) {
    let server = Served::start(Path::new("scenes/glass-cube.json"), &[]);
    let session = driver.session(&dir.join("profile-keys"), 1280, 720);
    session.goto(&server.url);
    wait_rendered(&session, &server);
    // Tab until the picture has the focus.
    let mut on_image = false;
    for _ in 0..30 {
        session.keys("\u{E004}");
        let id = session.execute("return document.activeElement.id", json!([]));
        if id == json!("image-0") {
            on_image = true;
            break;
        }
    }
    assert!(on_image, "the picture is in the tab order");
    session.keys("\u{E007}");
    session.wait_for(
        "the middle pixel's tree",
        "const w = window.whitted; return w.treePixel && w.treePixel.join() === '160,120'",
        LONG,
    );
    session.keys("\u{E014}\u{E015}");
    session.wait_for(
        "the tree of (161, 121)",
        "const w = window.whitted; return w.treePixel && w.treePixel.join() === '161,121'",
        LONG,
    );
    let roles = session.execute(
        "const t = document.getElementById('tree'); const items = t.querySelectorAll('[role=treeitem]');
         return [t.getAttribute('role'), items.length, items[0].getAttribute('aria-level'), items[0].tabIndex,
                 items[0].getAttribute('aria-selected'), items[0].getAttribute('aria-expanded')]",
        json!([]),
    );
    assert_eq!(roles[0], "tree");
    assert!(roles[1].as_u64().unwrap() > 1);
    assert_eq!(
        roles.as_array().unwrap()[2..],
        [json!("1"), json!(0), json!("true"), json!("true")]
    );
    // Into the tree: the selected row is the tree's tab stop.
    session.execute(
        "document.querySelector('#tree [role=treeitem][tabindex=\"0\"]').focus()",
        json!([]),
    );
    session.keys("\u{E015}");
    session.wait_for(
        "the second row selected by the Down arrow",
        "return window.whitted.selected === 2 && document.activeElement.dataset.id === '2'",
        LONG,
    );
    session.keys("\u{E012}");
    session.wait_for(
        "the Left arrow to go back to the viewing ray",
        "return window.whitted.selected === 1",
        LONG,
    );
    session.keys("\u{E012}");
    session.wait_for(
        "the Left arrow to close the viewing ray's branch",
        "return document.querySelector('#tree [data-id=\"1\"]').getAttribute('aria-expanded') === 'false'",
        LONG,
    );
    session.keys("\u{E014}");
    session.wait_for(
        "the Right arrow to open it again",
        "return document.querySelector('#tree [data-id=\"1\"]').getAttribute('aria-expanded') === 'true'",
        LONG,
    );
    scene_view_keys(&session);
    no_console_errors(&session, "keyboard only");
    shot(&session, "9-keyboard-1280x720", None);
}

/// The scene view: the arrows orbit, + zooms, 0 goes back to the camera.
fn scene_view_keys(session: &Session<'_>) {
    let before = session.execute("return window.whitted.view3d.view()", json!([]));
    session.execute("document.getElementById('view3d').focus()", json!([]));
    session.keys("\u{E012}\u{E013}+");
    let after = session.execute(
        "return [window.whitted.view3d.view(), window.whitted.view3d.keys]",
        json!([]),
    );
    assert_eq!(after[1], 3, "three keys handled by the scene view");
    assert_ne!(after[0]["yaw"], before["yaw"]);
    assert_ne!(after[0]["pitch"], before["pitch"]);
    assert!(after[0]["dist"].as_f64() < before["dist"].as_f64());
    session.keys("0");
    let home = session.execute("return window.whitted.view3d.view()", json!([]));
    assert_eq!(home, before);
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

/// The panels of the page at one window size: no two overlap, none reaches past the
/// window's width, the page does not scroll sideways, the picture stays in its panel and
/// the first tree row's text is visible (the element at its place is that row).
fn check_layout(session: &Session<'_>, name: &str) {
    let report = session.execute(
        r"const vw = document.documentElement.clientWidth;
          const panels = [...document.querySelectorAll('.panel')].filter((p) => p.offsetParent !== null);
          const rects = panels.map((p) => { const r = p.getBoundingClientRect();
            return { id: p.id, left: r.left, top: r.top + scrollY, right: r.right, bottom: r.bottom + scrollY }; });
          const overlaps = [];
          for (let i = 0; i < rects.length; i++) for (let j = i + 1; j < rects.length; j++) {
            const a = rects[i], b = rects[j];
            if (a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5) overlaps.push(a.id + ' / ' + b.id);
          }
          const outside = rects.filter((r) => r.left < -0.5 || r.right > vw + 0.5).map((r) => r.id);
          const image = document.getElementById('image-0').getBoundingClientRect();
          const panel = document.getElementById('image-panel').getBoundingClientRect();
          const row = document.querySelector('#tree .row[data-id=\'1\'] .line');
          row.scrollIntoView({ block: 'center' });
          const rr = row.getBoundingClientRect();
          const at = document.elementFromPoint(rr.left + 4, rr.top + 4);
          const rowVisible = !!at && row.contains(at) || at === row;
          window.scrollTo(0, 0);
          return { panels: rects.length, overlaps, outside, scroll: document.documentElement.scrollWidth - vw,
                   imageInside: image.left >= panel.left - 0.5 && image.right <= panel.right + 0.5,
                   rowVisible, rowText: row.textContent.slice(0, 30) };",
        json!([]),
    );
    println!("layout {name}: {report}");
    assert!(report["panels"].as_u64().unwrap() >= 6, "{name}: {report}");
    assert_eq!(report["overlaps"], json!([]), "{name}: panels overlap");
    assert_eq!(
        report["outside"],
        json!([]),
        "{name}: panels past the window"
    );
    assert!(
        report["scroll"].as_f64().unwrap() <= 0.5,
        "{name}: the page scrolls sideways: {report}"
    );
    assert_eq!(
        report["imageInside"], true,
        "{name}: the picture spills out of its panel"
    );
    assert_eq!(
        report["rowVisible"], true,
        "{name}: the first tree row is covered: {report}"
    );
    assert!(
        report["rowText"]
            .as_str()
            .unwrap()
            .starts_with("#1 viewing"),
        "{report}"
    );
    shot(session, &format!("layout-{name}"), None);
}

/// A page on another local origin (`http://localhost:PORT`, served here) that tries what
/// an attacker's page would: a no-cors POST that would switch the render, `<img>` tags
/// for costly trees, and a read of the page to steal its token. It writes what happened
/// into `window.result`.
fn attacker(target: &str) -> String {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let html = format!(
        r#"<!doctype html><title>elsewhere</title><body><script>
        window.result = {{}};
        (async () => {{
          try {{ await fetch('{target}api/render?slot=0&samples=16&max_depth=64', {{ method: 'POST', mode: 'no-cors' }}); window.result.post = 'sent'; }}
          catch (e) {{ window.result.post = 'failed'; }}
          for (let i = 0; i < 4; i++) {{ const img = new Image(); img.src = '{target}api/tree?x=' + (100 + i) + '&y=60&samples=16'; document.body.append(img); }}
          try {{ const r = await fetch('{target}'); window.result.read = await r.text(); }}
          catch (e) {{ window.result.read = 'blocked'; }}
          try {{ const r = await fetch('{target}api/status', {{ headers: {{ 'X-Whitted-Session': 'guess' }} }}); window.result.status = r.status; }}
          catch (e) {{ window.result.status = 'blocked'; }}
          window.result.done = true;
        }})();
        </script></body>"#
    );
    // It serves until the test ends.
    std::thread::spawn(move || {
        use std::io::{Read, Write};
        for stream in listener.incoming() {
            let Ok(mut stream) = stream else { continue };
            let mut buf = [0u8; 4096];
            let _ = stream.read(&mut buf);
            let _ = write!(
                stream,
                "HTTP/1.1 200 OK\r\nContent-Type: text/html\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{html}",
                html.len()
            );
        }
    });
    format!("http://localhost:{port}/")
}

/// This tab's render: its session's slot 0, as the server reports it to that session.
fn own_render(session: &Session<'_>, server: &Served) -> Value {
    let token = session.execute(
        "return document.querySelector('meta[name=whitted-session]').content",
        json!([]),
    );
    let client = support::Client {
        addr: server.addr.clone(),
        token: token.as_str().unwrap().to_string(),
    };
    client.get("/api/status").json()["slots"][0].clone()
}

#[test]
fn the_page_lays_out_at_every_width_and_stands_up_to_other_pages_slow_clients_and_big_scenes() {
    let dir = scratch("browser-more");
    let server = Served::start(Path::new("scenes/glass-cube.json"), &[]);
    let driver = Driver::start();
    let session = driver.session(&dir.join("profile"), 1920, 1080);
    let url = format!("{}?x=160&y=60", server.url);
    for (w, h) in [
        (1920, 1080),
        (1400, 900),
        (1024, 768),
        (800, 900),
        (1280, 720),
    ] {
        session.set_size(w, h);
        session.goto(&url);
        wait_rendered(&session, &server);
        session.wait_for(
            "the tree of the pixel in the URL",
            "const w = window.whitted; return w.treePixel && w.treePixel.join() === '160,60'",
            LONG,
        );
        check_layout(&session, &format!("{w}x{h}"));
    }
    no_console_errors(&session, "the layouts");

    let first_tab = session.tab();
    let before = another_origin(&session, &server, &first_tab);
    two_tabs(&session, &server, &first_tab, &before);

    // Slow and stuck clients: the page still answers a click.
    let stuck = slow_clients(&server);
    let ms = click_pixel(&session, 100, 100);
    println!("a click with 12 slow clients connected: tree in {ms:.0} ms");
    drop(stuck);
    no_console_errors(&session, "other pages and slow clients");
    session.goto("about:blank");
    session.console();
    drop(server);

    spd_scenes(&session);
    html_file_offline(&session, &dir);
}

/// A page on another local origin tries to change the render and to read the page: the
/// render of `first_tab` stays as it was, which it returns.
fn another_origin(session: &Session<'_>, server: &Served, first_tab: &str) -> Value {
    let before = own_render(session, server);
    let elsewhere = attacker(&server.url);
    let evil = session.new_tab();
    session.switch_to(&evil);
    session.goto(&elsewhere);
    let result = session.wait_for(
        "the other origin's attempts",
        "return window.result && window.result.done && window.result",
        LONG,
    );
    println!("another origin: {result}");
    assert_eq!(
        result["read"], "blocked",
        "the page and its token cannot be read"
    );
    assert_eq!(
        result["status"], "blocked",
        "a custom header needs a preflight, refused"
    );
    // The browser's console says why: the POST was answered 403, the reads were blocked.
    let said: Vec<String> = session
        .console()
        .iter()
        .map(|m| m["message"].as_str().unwrap_or("").to_string())
        .collect();
    assert!(
        said.iter()
            .any(|m| m.contains("api/render") && m.contains("403")),
        "{said:?}"
    );
    assert!(said.iter().any(|m| m.contains("CORS")), "{said:?}");
    session.close_tab();
    session.switch_to(first_tab);
    let after = own_render(session, server);
    assert_eq!(
        after["generation"], before["generation"],
        "the render was not switched"
    );
    assert_eq!(after["settings"], before["settings"]);
    after
}

/// Two tabs: the second renders with max_depth 1; the first's render (`before`) stays
/// its own.
fn two_tabs(session: &Session<'_>, server: &Served, first_tab: &str, before: &Value) {
    let second = session.new_tab();
    session.switch_to(&second);
    session.goto(&format!("{}?max_depth=1", server.url));
    session.wait_for(
        "the second tab's render at max_depth 1",
        "const r = window.whitted.rendered; return r && r.generation === window.whitted.generations[0]",
        LONG,
    );
    let theirs = own_render(session, server);
    assert_eq!(theirs["settings"]["max_depth"], 1);
    session.close_tab();
    session.switch_to(first_tab);
    let mine = own_render(session, server);
    assert_eq!(mine["generation"], before["generation"]);
    assert!(mine["settings"]["max_depth"].is_null(), "{mine}");
}

/// Four sockets announcing a 10 GiB body, four sending half a request, four asking for
/// costly trees and never reading.
fn slow_clients(server: &Served) -> Vec<std::net::TcpStream> {
    use std::io::Write;
    let mut out = Vec::new();
    for i in 0..12 {
        let mut s = std::net::TcpStream::connect(&server.addr).unwrap();
        let a = &server.addr;
        let t = &server.token;
        let _ = match i / 4 {
            0 => write!(s, "POST /api/render HTTP/1.1\r\nHost: {a}\r\nX-Whitted-Session: {t}\r\nContent-Length: 10737418240\r\n\r\n"),
            1 => write!(s, "GET /api/status HTTP/1.1\r\nHost: {a}\r\n"),
            _ => write!(s, "GET /api/tree?x={}&y=60&samples=16&aa=adaptive&aa_depth=4 HTTP/1.1\r\nHost: {a}\r\nX-Whitted-Session: {t}\r\n\r\n", 150 + i),
        };
        out.push(s);
    }
    out
}

/// Every SPD scene opens and answers a click on its middle pixel; balls5 and gears, the
/// largest, also on their costliest pixel. (How fast: `cargo bench --bench page`.)
fn spd_scenes(session: &Session<'_>) {
    let mut scenes: Vec<_> = std::fs::read_dir(support::root().join("scenes/spd"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "nff"))
        .collect();
    scenes.sort();
    assert_eq!(scenes.len(), 11);
    for path in scenes {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let server = Served::start(&path, &[]);
        session.goto(&server.url);
        let size = session.wait_for(
            "the scene",
            "const w = window.whitted; return w.sceneReady && [document.getElementById('image-0').width, w.errors.length]",
            LONG,
        );
        let scene = server.get("/api/scene").json();
        let (w, h) = (
            scene["width"].as_u64().unwrap(),
            scene["height"].as_u64().unwrap(),
        );
        let _ = size;
        session.execute("document.getElementById('image-0').focus()", json!([]));
        session.keys("\u{E007}");
        let rays = session.wait_for(
            "the middle pixel's tree",
            &format!("const w = window.whitted; return w.treePixel && w.treePixel.join() === '{},{}' && w.tree.nodes", w / 2, h / 2),
            LONG,
        );
        let answer = server.get(&format!("/api/tree?x={}&y={}", w / 2, h / 2));
        println!(
            "{name}: {} objects, middle pixel {rays} rays, /api/tree {} bytes",
            scene["object_count"],
            answer.body.len()
        );
        assert!(
            answer.body.len() < 3 * 1024 * 1024,
            "{name}: the answer is capped"
        );
        if name == "balls5" || name == "gears" {
            let steps = session.wait_for(
                "the folded steps",
                "const t = document.getElementById('steps').textContent; return /\\d+ other objects missed|\\d+ objects missed/.test(t) && t.length",
                LONG,
            );
            assert!(
                steps.as_u64().unwrap() < 200_000,
                "{name}: folded steps are short"
            );
            session.click(&session.find("#misses"));
            session.wait_for(
                "the missed tests listed",
                "return document.getElementById('misses').hidden",
                LONG,
            );
            shot(session, &format!("spd-{name}"), None);
        }
        no_console_errors(session, &name);
        session.goto("about:blank");
        session.console();
    }
}

/// `whitted trace --html` writes a page that works from the disk, with no network.
fn html_file_offline(session: &Session<'_>, dir: &Path) {
    let file = dir.join("tree.html");
    let out = whitted(&[
        "trace",
        "scenes/glass-cube.json",
        "--pixel",
        "160,60",
        "--html",
        file.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    session.goto(&format!("file://{}", file.display()));
    session.wait_for(
        "the file's page",
        "return window.whitted && window.whitted.ready",
        LONG,
    );
    let rows = session.execute(
        "return document.querySelectorAll('#tree .row').length",
        json!([]),
    );
    let cli = trace_json(&[]);
    assert_eq!(rows.as_u64(), Some(count_nodes(&cli) as u64));
    session.click(&session.find("#tree .row[data-id='4']"));
    let steps = session.execute(
        "return document.getElementById('steps').textContent",
        json!([]),
    );
    let explained = whitted(&[
        "explain",
        "scenes/glass-cube.json",
        "--pixel",
        "160,60",
        "--ray",
        "4",
    ]);
    assert_eq!(
        steps.as_str().unwrap(),
        String::from_utf8_lossy(&explained.stdout)
    );
    let offline = session.execute(
        "return [performance.getEntriesByType('resource').length, document.querySelectorAll('#breakdown .seg').length, document.querySelectorAll('#svg-holder svg').length, window.whitted.errors]",
        json!([]),
    );
    assert_eq!(
        offline,
        json!([0, 3, 1, []]),
        "nothing fetched; breakdown and SVG shown"
    );
    shot(session, "html-file", None);
}
