//! The page's speed on every shipped scene, in headless Chromium: the first picture within
//! 1 s of opening the page, and a click on the costliest pixel showing its tree within
//! 100 ms (best of three clicks). `cargo bench --bench page` fails when a scene misses
//! either target; the browser test (`tests/browser.rs`) checks that the same steps work,
//! without timing them.

#[path = "../tests/support/page.rs"]
mod page;
#[path = "../tests/support/mod.rs"]
mod support;
#[allow(dead_code)]
#[path = "../tests/support/webdriver.rs"]
mod webdriver;

/// Longest time from the click on a pixel to its tree shown.
const CLICK_MS: f64 = 100.0;
/// Longest time from opening the page to its first finished render.
const FIRST_RENDER_MS: f64 = 1000.0;

fn main() {
    let dir = support::scratch("page-bench");
    let driver = webdriver::Driver::start();
    let session = driver.session(&dir.join("profile"), 1600, 1150);
    let timings = page::open_every_scene(&session);
    let slow: Vec<String> = timings
        .iter()
        .filter(|t| t.click_ms > CLICK_MS || t.first_render_ms > FIRST_RENDER_MS)
        .map(|t| {
            format!(
                "{}: first render {:.0} ms, click {:.1} ms",
                t.scene.display(),
                t.first_render_ms,
                t.click_ms
            )
        })
        .collect();
    let worst_click = timings.iter().map(|t| t.click_ms).fold(0.0, f64::max);
    let worst_render = timings
        .iter()
        .map(|t| t.first_render_ms)
        .fold(0.0, f64::max);
    println!(
        "slowest click-to-tree {worst_click:.1} ms, slowest first render {worst_render:.0} ms"
    );
    assert!(
        slow.is_empty(),
        "over the targets (first render {FIRST_RENDER_MS} ms, click {CLICK_MS} ms): {slow:#?}"
    );
}
