//! The page's speed on every shipped scene, in headless Chromium: the first picture within
//! 1 s of opening the page, and a click on the costliest pixel showing its tree within
//! 100 ms (best of three clicks). On the Standard Procedural Databases scenes (up to the
//! 7381 objects of balls5) a click shows its tree within 200 ms, and no task keeps the
//! tab busy longer than 200 ms while it does. `cargo bench --bench page` fails when a
//! scene misses a target; the browser test (`tests/browser.rs`) checks that the same steps
//! work, without timing them.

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
/// Longest time from a click to its tree on an SPD scene.
const SPD_CLICK_MS: f64 = 200.0;
/// Longest task of the tab during the clicks on an SPD scene.
const SPD_TASK_MS: f64 = 200.0;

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
    let spd = page::open_scenes(&session, &page::spd_scenes());
    let slow_spd: Vec<String> = spd
        .iter()
        .filter(|t| t.click_ms > SPD_CLICK_MS || t.longest_task_ms > SPD_TASK_MS)
        .map(|t| {
            format!(
                "{}: click {:.1} ms, longest task {:.0} ms",
                t.scene.display(),
                t.click_ms,
                t.longest_task_ms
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
        slow_spd.is_empty(),
        "over the SPD targets (click {SPD_CLICK_MS} ms, longest task {SPD_TASK_MS} ms): {slow_spd:#?}"
    );
    assert!(
        slow.is_empty(),
        "over the targets (first render {FIRST_RENDER_MS} ms, click {CLICK_MS} ms): {slow:#?}"
    );
}
