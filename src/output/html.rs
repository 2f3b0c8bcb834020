//! One pixel as a page of its own (`whitted trace --html`): a single HTML file with its
//! styles, scripts and data inside, that opens from the disk with no server and no
//! network (its Content-Security-Policy allows none), to send to a teacher or to put in a
//! course page. It shows the ray tree (the panel of `whitted serve`), the steps of the
//! selected ray, the breakdown of the pixel's colour (`color = Il + Ks·Is + Kt·It`, per
//! branch) and the SVG of `whitted trace --svg` (the tree and the scene slice).

use serde::Serialize;

use crate::record::raytree::PixelTree;

/// The tree panel's script, shared with the page of `whitted serve`.
pub const TREE_JS: &str = include_str!("html/tree.js");
/// The breakdown's script, shared with the page of `whitted serve`.
pub const BREAKDOWN_JS: &str = include_str!("html/breakdown.js");
const VIEWER_JS: &str = include_str!("html/viewer.js");
const STYLE: &str = include_str!("html/style.css");

/// One row of the tree panel: the text tree's line, and why the branch was cut.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The ray's number.
    pub id: u32,
    /// Its line in the text tree.
    pub line: String,
    /// Why it was not traced, if it was cut.
    pub cut: Option<String>,
}

/// What the file shows.
#[derive(Clone, Debug)]
pub struct Page<'a> {
    /// The scene file's name, as given.
    pub scene: String,
    /// The pixel's tree.
    pub tree: &'a PixelTree,
    /// A row per ray.
    pub rows: Vec<Row>,
    /// The steps of each ray (as `whitted explain --ray N` prints them), for those that
    /// have them.
    pub steps: Vec<(u32, String)>,
    /// Rays whose steps were left out (the file keeps the steps of the first rays only).
    pub steps_left_out: usize,
    /// The SVG of the tree and the scene slice, or why there is none.
    pub svg: Result<String, String>,
}

#[derive(Serialize)]
struct Data<'a> {
    scene: &'a str,
    tree: &'a PixelTree,
    nodes: usize,
    info: &'a [Row],
    steps: std::collections::BTreeMap<u32, &'a str>,
    steps_left_out: usize,
}

/// Escapes text for HTML.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// JSON that is safe inside a `<script>` element: no `<` (so no `</script>`) appears in
/// it, each one written as the JSON escape `\u003c`.
fn script_json(value: &impl Serialize) -> String {
    serde_json::to_string(value)
        .unwrap_or_else(|_| "null".into())
        .replace('<', "\\u003c")
}

/// A script's text safe inside a `<script>` element.
fn script_text(code: &str) -> String {
    code.replace("</script", "<\\/script")
}

/// The whole file.
#[must_use]
pub fn tree_html(page: &Page<'_>) -> String {
    let [x, y] = page.tree.pixel;
    let data = Data {
        scene: &page.scene,
        tree: page.tree,
        nodes: page.tree.nodes().count(),
        info: &page.rows,
        steps: page.steps.iter().map(|(id, s)| (*id, s.as_str())).collect(),
        steps_left_out: page.steps_left_out,
    };
    let svg = match &page.svg {
        Ok(svg) => svg.clone(),
        Err(why) => format!("<p class=\"empty\">{}</p>", escape(why)),
    };
    let title = format!("whitted: pixel {x},{y} of {}", page.scene);
    format!(
        r#"<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; style-src 'unsafe-inline'; script-src 'unsafe-inline'; img-src data:">
<title>{title}</title>
<style>
{STYLE}</style>
</head>
<body>
<header><h1>{title}</h1><div id="summary"></div></header>
<main>
  <section class="panel" id="tree-panel"><h2>Ray tree</h2><div id="tree" class="empty">The tree needs JavaScript.</div></section>
  <section class="panel" id="why-panel"><h2>Why this colour?</h2><div id="breakdown" class="empty">Select a ray.</div></section>
  <section class="panel" id="steps-panel"><h2>Steps <span id="steps-node"></span></h2><pre id="steps" class="empty">Select a ray of the tree to see its formulas, with the numbers.</pre></section>
  <section class="panel" id="svg-panel"><h2>The tree and the scene slice</h2><div id="svg-holder">{svg}</div></section>
</main>
<script type="application/json" id="data">{data}</script>
<script>{tree_js}</script>
<script>{breakdown_js}</script>
<script>{viewer_js}</script>
</body>
</html>
"#,
        title = escape(&title),
        data = script_json(&data),
        tree_js = script_text(TREE_JS),
        breakdown_js = script_text(BREAKDOWN_JS),
        viewer_js = script_text(VIEWER_JS),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_in_a_script_cannot_end_it() {
        let text = script_json(&"</script><b>");
        assert!(!text.contains('<'), "{text}");
        let back: String = serde_json::from_str(&text).unwrap();
        assert_eq!(back, "</script><b>");
        assert_eq!(escape("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }
}
