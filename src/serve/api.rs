//! The JSON endpoints and the embedded page. Every answer is computed from the scene and
//! the request's checked parameters; nothing is read from a path a request names.
//!
//! | endpoint | answer |
//! |---|---|
//! | `GET /` and `/assets/*` | the page: HTML (with a new page session's token), CSS and JavaScript built into the binary |
//! | `GET /api/status` | the scene's version and error, and each of the session's render slots' progress |
//! | `GET /api/scene` | the scene's camera, bounds, objects (up to [`MAX_SCENE_OBJECTS`]) and lights, its own settings and the limits |
//! | `POST /api/render?slot&SETTINGS` | starts a render in the session's slot 0 or 1, stopping the one under way |
//! | `GET /api/image?slot` | the slot's render so far, PNG (rows not done are transparent) |
//! | `GET /api/aov?slot&kind` | a whole-image view of the slot's render, PNG |
//! | `GET /api/legend?slot&kind` | that view's legend, JSON |
//! | `GET /api/probe?slot&x&y` | one pixel's numbers of every whole-image view |
//! | `GET /api/tree?x&y&node&root&SETTINGS` | the pixel's ray tree (the `whitted trace --json` tree, or the branch below ray `#root`), pruned to [`MAX_TREE_BYTES`], the objects its rays meet, and the steps of ray `#node` (or `#1`) |
//! | `GET /api/explain?x&y&node&misses&SETTINGS` | the steps of ray `#node`, as `whitted explain` prints them, the objects it missed folded (listed with `misses=1`) |
//! | `GET /api/svg?x&y&SETTINGS` | the pixel's SVG (tree and scene slice) |
//! | `GET /api/diff?x&y&SETTINGS&b.SETTINGS` | the pixel's trees under two settings compared as `whitted diff` compares them: the first quantity that differs, then the rest |
//!
//! `SETTINGS` are [`super::settings::NAMES`]; a bad value is `400` with `{"error": "..."}`.
//! Every `/api/` request carries its page session's token ([`super::session`]).

use std::time::Instant;

use serde::Serialize;
use serde_json::{json, Value};

use super::diff::compare_trees;
use super::frames::{Frame, Job, SLOTS};
use super::query::{ApiError, Query};
use super::session::Session;
use super::settings::{is_setting, Settings, NAMES};
use super::steps::{node_steps, Misses};
use super::Context;
use crate::geometry::aabb::Aabb;
use crate::geometry::Shape;
use crate::ground::math::quantize;
use crate::output::text::node_line;
use crate::record::raytree::{PixelTree, RayNode};
use crate::record::recorder::Outcome;
use crate::scene::effects::Effect;
use crate::scene::Scene;
use crate::teach::aov::{paint, AovKind, Cut};
use crate::tracer::render::trace_pixels;
use crate::tracer::Tracer;

/// An answer: status, content type and body.
#[derive(Clone, Debug, PartialEq)]
pub struct Reply {
    /// HTTP status code.
    pub status: u16,
    /// The `Content-Type`.
    pub content_type: &'static str,
    /// The body.
    pub body: Vec<u8>,
}

impl Reply {
    fn ok(content_type: &'static str, body: impl Into<Vec<u8>>) -> Self {
        Self {
            status: 200,
            content_type,
            body: body.into(),
        }
    }

    /// A JSON answer.
    pub fn json(value: &impl Serialize) -> Self {
        match serde_json::to_vec(value) {
            Ok(body) => Self::ok("application/json", body),
            Err(e) => Self::error(&ApiError::status(500, format!("cannot write JSON: {e}"))),
        }
    }

    /// An error as `{"error": "..."}`.
    #[must_use]
    pub fn error(error: &ApiError) -> Self {
        Self {
            status: error.status,
            content_type: "application/json",
            body: json!({ "error": error.message }).to_string().into_bytes(),
        }
    }

    /// An error with a word for the page to act on: `{"error": "...", "code": "..."}`.
    #[must_use]
    pub fn error_with(error: &ApiError, code: &str) -> Self {
        Self {
            status: error.status,
            content_type: "application/json",
            body: json!({ "error": error.message, "code": code })
                .to_string()
                .into_bytes(),
        }
    }
}

/// The page's HTML, with the token of its session in `<meta name="whitted-session">`.
#[must_use]
pub fn page(token: &str) -> Reply {
    let html = include_str!("assets/index.html").replace("{{SESSION}}", token);
    Reply::ok("text/html; charset=utf-8", html)
}

/// One of the page's files (not `/`, which [`page`] answers).
#[must_use]
pub fn asset(method: &str, path: &str) -> Reply {
    match ASSETS.iter().find(|(p, _, _)| *p == path) {
        Some((_, content_type, body)) if method == "GET" || method == "HEAD" => {
            Reply::ok(content_type, body.as_bytes())
        }
        Some(_) => Reply::error(&ApiError::status(405, format!("{path} answers GET only"))),
        None => Reply::error(&ApiError::status(
            404,
            format!("there is nothing at {path}"),
        )),
    }
}

/// The page's files, built into the binary (`/` is [`page`]). The tree panel and the
/// breakdown are shared with the file `whitted trace --html` writes.
const ASSETS: [(&str, &str, &str); 5] = [
    (
        "/assets/style.css",
        "text/css; charset=utf-8",
        include_str!("assets/style.css"),
    ),
    (
        "/assets/app.js",
        "text/javascript; charset=utf-8",
        include_str!("assets/app.js"),
    ),
    (
        "/assets/tree.js",
        "text/javascript; charset=utf-8",
        crate::output::html::TREE_JS,
    ),
    (
        "/assets/breakdown.js",
        "text/javascript; charset=utf-8",
        crate::output::html::BREAKDOWN_JS,
    ),
    (
        "/assets/view3d.js",
        "text/javascript; charset=utf-8",
        include_str!("assets/view3d.js"),
    ),
];

/// Answers one API request of `session`; `replacing` marks a costly request that
/// replaces the session's waiting one of the same endpoint ([`super::gate`]).
#[must_use]
pub fn handle(ctx: &Context, session: &Session, method: &str, url: &str, replacing: bool) -> Reply {
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    let expected = if path == "/api/render" { "POST" } else { "GET" };
    let known = [
        "/api/status",
        "/api/scene",
        "/api/render",
        "/api/image",
        "/api/aov",
        "/api/legend",
        "/api/probe",
        "/api/tree",
        "/api/explain",
        "/api/svg",
        "/api/diff",
    ];
    if !known.contains(&path) {
        return Reply::error(&ApiError::status(
            404,
            format!("there is nothing at {path}"),
        ));
    }
    if method != expected && !(method == "HEAD" && expected == "GET") {
        return Reply::error(&ApiError::status(
            405,
            format!("{path} answers {expected} only"),
        ));
    }
    let costly = ["/api/tree", "/api/explain", "/api/svg", "/api/diff"].contains(&path);
    let answer = Query::parse(query).and_then(|q| {
        let _turn = if costly {
            Some(ctx.gate.enter(&session.token, path, replacing)?)
        } else {
            None
        };
        match path {
            "/api/status" => status(ctx, session, &q),
            "/api/scene" => scene_info(ctx, &q),
            "/api/render" => start_render(ctx, session, &q),
            "/api/image" => image(session, &q),
            "/api/aov" => aov(ctx, session, &q, false),
            "/api/legend" => aov(ctx, session, &q, true),
            "/api/probe" => probe(ctx, session, &q),
            "/api/tree" => tree(ctx, &q),
            "/api/explain" => explain_node(ctx, &q),
            "/api/svg" => svg(ctx, &q),
            _ => diff(ctx, &q),
        }
    });
    answer.unwrap_or_else(|e| Reply::error(&e))
}

/// Refuses parameters other than `extra` and, with `settings`, the settings (and with
/// `compare`, the second set's, prefixed `b.`).
fn accept(q: &Query, extra: &[&str], settings: bool, compare: bool) -> Result<(), ApiError> {
    let mut names: Vec<String> = extra.iter().map(ToString::to_string).collect();
    if settings {
        names.extend(NAMES.iter().map(ToString::to_string));
    }
    if compare {
        names.extend(NAMES.iter().map(|n| format!("b.{n}")));
    }
    let known = |k: &str| {
        extra.contains(&k) || (settings && is_setting(k, "")) || (compare && is_setting(k, "b."))
    };
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    q.only(known, &refs)
}

fn slot_index(q: &Query) -> Result<usize, ApiError> {
    Ok(q.number("slot", 0..=(SLOTS as u64 - 1))?.unwrap_or(0) as usize)
}

fn status(ctx: &Context, session: &Session, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &[], false, false)?;
    let snapshot = ctx.state.snapshot();
    let slots: Vec<_> = session
        .slots
        .iter()
        .map(|s| s.with_frame(Frame::progress))
        .collect();
    Ok(Reply::json(&json!({
        "version": snapshot.version,
        "error": snapshot.error,
        "warnings": snapshot.warnings,
        "slots": slots,
    })))
}

/// The most objects `/api/scene` lists; a larger scene sends its bounds and count, and
/// each tree the objects its rays meet.
pub const MAX_SCENE_OBJECTS: usize = 500;

/// An object as the scene view draws it, in the colour of its material (a texture's
/// mean colour).
fn object_json(scene: &Scene, flat: &Scene, index: usize) -> Value {
    let o = &scene.objects[index];
    let color = flat.materials[o.material].color;
    let mut v = match &o.shape {
        Shape::Sphere(s) => json!({"kind": "sphere", "center": s.center, "radius": s.radius}),
        Shape::Polygon(p) => json!({"kind": "polygon", "vertices": p.vertices}),
        Shape::Triangle(t) => json!({"kind": "polygon", "vertices": t.vertices}),
        Shape::Cylinder(c) => json!({"kind": "tube", "base": c.frame.base,
                                     "u": c.frame.u, "v": c.frame.v, "axis": c.frame.axis,
                                     "height": c.height, "base_radius": c.radius,
                                     "top_radius": c.radius}),
        Shape::Cone(c) => json!({"kind": "tube", "base": c.frame.base,
                                 "u": c.frame.u, "v": c.frame.v, "axis": c.frame.axis,
                                 "height": c.height, "base_radius": c.base_radius,
                                 "top_radius": c.top_radius}),
    };
    v["name"] = json!(o.name);
    v["index"] = json!(index);
    v["color"] = json!(color);
    v
}

/// The box around every object, the lights and the eye.
fn scene_bounds(scene: &Scene) -> Aabb {
    let objects = scene
        .objects
        .iter()
        .fold(Aabb::EMPTY, |b, o| b.union(o.shape.bounds()));
    let points = scene.lights.iter().map(|l| l.position);
    objects.union(Aabb::around(points.chain([scene.camera.eye])))
}

fn scene_info(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &[], false, false)?;
    let snapshot = ctx.state.snapshot();
    let scene = &*snapshot.scene;
    let flat = crate::teach::strip::hit_or_miss(scene);
    let listed = scene.objects.len() <= MAX_SCENE_OBJECTS;
    let objects: Vec<Value> = if listed {
        (0..scene.objects.len())
            .map(|i| object_json(scene, &flat, i))
            .collect()
    } else {
        Vec::new()
    };
    let bounds = scene_bounds(scene);
    let camera = &scene.camera;
    Ok(Reply::json(&json!({
        "file": ctx.state.path().display().to_string(),
        "version": snapshot.version,
        "width": camera.width,
        "height": camera.height,
        "camera": {"eye": camera.eye, "forward": camera.forward, "right": camera.right,
                   "up": camera.up, "fov_deg": camera.fov_deg},
        "background": scene.background,
        "max_depth": scene.max_depth,
        "min_weight": scene.min_weight,
        "max_rays": scene.max_rays,
        "effects": scene.effects.active.iter().map(Effect::name).collect::<Vec<_>>(),
        "effects_off": scene.effects.off.iter()
            .map(|(e, why)| json!({"effect": e.name(), "reason": why.to_string()}))
            .collect::<Vec<_>>(),
        "objects": objects,
        "object_count": scene.objects.len(),
        "objects_listed": listed,
        "bounds": [bounds.min, bounds.max],
        "lights": scene.lights.iter().map(|l| json!({"position": l.position, "color": l.color}))
            .collect::<Vec<_>>(),
        "limits": {"max_depth": crate::scene::MAX_DEPTH_LIMIT,
                   "samples": super::settings::MAX_SAMPLES,
                   "aa_depth": crate::stages::sampling::MAX_ADAPTIVE_DEPTH,
                   "tree_rays": ctx.tree_max_rays},
        "aov": AovKind::ALL.map(AovKind::name),
    })))
}

fn start_render(ctx: &Context, session: &Session, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["slot"], true, false)?;
    let slot = slot_index(q)?;
    let settings = Settings::from_query(q, "")?;
    let snapshot = ctx.state.snapshot();
    let scene = settings.apply(&snapshot.scene, u64::MAX);
    let generation = session.slots[slot].render(Job {
        scene: std::sync::Arc::new(scene),
        settings,
        version: snapshot.version,
    });
    Ok(Reply::json(
        &json!({"slot": slot, "generation": generation}),
    ))
}

/// RGBA PNG bytes of `width × height` pixels.
fn png(width: u32, height: u32, rgba: &[u8]) -> Result<Reply, ApiError> {
    let fail = |e: png::EncodingError| ApiError::status(500, format!("cannot encode the PNG: {e}"));
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder.set_filter(png::Filter::Sub);
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(rgba).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(Reply::ok("image/png", bytes))
}

fn no_render() -> ApiError {
    ApiError::status(404, "nothing has been rendered in this slot yet")
}

fn image(session: &Session, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["slot", "generation"], false, false)?;
    let slot = slot_index(q)?;
    let (w, h, rgba) = session.slots[slot]
        .with_frame(|f| {
            let mut rgba = Vec::with_capacity(f.colors.len() * 4);
            for (i, c) in f.colors.iter().enumerate() {
                let done = f.rows[i / f.width.max(1) as usize];
                rgba.extend([
                    quantize(c.x),
                    quantize(c.y),
                    quantize(c.z),
                    if done { 255 } else { 0 },
                ]);
            }
            (f.width, f.height, rgba)
        })
        .ok_or_else(no_render)?;
    png(w, h, &rgba)
}

fn aov(ctx: &Context, session: &Session, q: &Query, legend: bool) -> Result<Reply, ApiError> {
    accept(q, &["slot", "kind", "generation"], false, false)?;
    let slot = slot_index(q)?;
    let name = q
        .get("kind")
        .ok_or_else(|| ApiError::bad("parameter \"kind\" is missing"))?;
    let kind = AovKind::from_name(name).ok_or_else(|| {
        ApiError::bad(format!(
            "kind = \"{name}\" is unknown; expected one of {}",
            AovKind::ALL.map(AovKind::name).join(", ")
        ))
    })?;
    let scene = ctx.state.snapshot().scene;
    let (view, key) = session.slots[slot]
        .with_frame(|f| paint(kind, &f.counts, f.width, f.height, &scene))
        .ok_or_else(no_render)?;
    if legend {
        return Ok(Reply::json(&key));
    }
    let rgba: Vec<u8> = view
        .pixels
        .iter()
        .flat_map(|c| [quantize(c.x), quantize(c.y), quantize(c.z), 255])
        .collect();
    png(view.width, view.height, &rgba)
}

fn probe(ctx: &Context, session: &Session, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["slot", "x", "y"], false, false)?;
    let slot = slot_index(q)?;
    let x = q.required("x", 0..=u64::from(u32::MAX))?;
    let y = q.required("y", 0..=u64::from(u32::MAX))?;
    let scene = ctx.state.snapshot().scene;
    let answer = session.slots[slot]
        .with_frame(|f| {
            if x >= u64::from(f.width) || y >= u64::from(f.height) {
                return Err(ApiError::bad(format!(
                    "pixel {x},{y} is outside the {}×{} image",
                    f.width, f.height
                )));
            }
            let i = (y * u64::from(f.width) + x) as usize;
            Ok(f.counts[i].map(|c| {
                let object = c.object.and_then(|o| scene.objects.get(o));
                let cuts: Vec<&str> = Cut::BY_PRIORITY
                    .iter()
                    .filter(|&&cut| c.cuts.contains(cut))
                    .map(|cut| cut.label())
                    .collect();
                json!({"depth": c.depth, "rays": c.rays, "tests": c.tests,
                       "object": object.map(|o| o.name.clone()), "cuts": cuts})
            }))
        })
        .ok_or_else(no_render)??;
    Ok(Reply::json(
        &json!({"slot": slot, "x": x, "y": y, "values": answer}),
    ))
}

/// The scene with the request's settings (and the trees' ray budget), and its pixel.
fn prepared(ctx: &Context, q: &Query, prefix: &str) -> Result<(Scene, Settings, u64), ApiError> {
    let settings = Settings::from_query(q, prefix)?;
    let snapshot = ctx.state.snapshot();
    Ok((
        settings.apply(&snapshot.scene, ctx.tree_max_rays),
        settings,
        snapshot.version,
    ))
}

fn pixel(q: &Query, scene: &Scene) -> Result<(u32, u32), ApiError> {
    let x = q.required("x", 0..=u64::from(u32::MAX))? as u32;
    let y = q.required("y", 0..=u64::from(u32::MAX))? as u32;
    scene
        .check_pixel((x, y))
        .map_err(|e| ApiError::bad(e.to_string()))?;
    Ok((x, y))
}

/// The tracer of `settings` for `scene` (of the scene's `version`), with the
/// accelerator of that version built once and shared by every request.
pub(super) fn tracer<'s>(
    ctx: &Context,
    settings: &Settings,
    scene: &'s Scene,
    version: u64,
) -> Tracer<'s> {
    let tracer = settings.tracer(scene);
    let mut cache = ctx
        .accel
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    match &*cache {
        Some((v, shared)) if *v == version => tracer.with_shared_accel(shared),
        _ => {
            *cache = Some((version, tracer.shared_accel()));
            tracer
        }
    }
}

fn trace(tracer: &Tracer<'_>, at: (u32, u32)) -> PixelTree {
    trace_pixels(tracer, &[at]).remove(0)
}

/// The most bytes of tree one `/api/tree` answer carries: deeper branches are sent
/// folded (`"folded": N` rays, `children` empty) and come with `root=ID` when opened.
pub const MAX_TREE_BYTES: usize = 2 * 1024 * 1024;

/// The branch of `tree` below ray `root` (the whole tree for `None`) as JSON, cut to the
/// deepest level at which it fits in `max_bytes` (always at least its first ray and its
/// children); the ids of the rays sent.
fn fitted(tree: &PixelTree, root: Option<u32>, max_bytes: usize) -> (Value, Vec<u32>) {
    let mut value = serde_json::to_value(tree).unwrap_or(Value::Null);
    if let Some(id) = root {
        let node = tree.nodes().find(|n| n.id == id).map_or(Value::Null, |n| {
            serde_json::to_value(n).unwrap_or(Value::Null)
        });
        value["samples"] = json!([node]);
    }
    let mut sizes = Vec::new();
    if let Some(samples) = value["samples"].as_array_mut() {
        for s in samples.iter_mut() {
            level_sizes(s, 0, &mut sizes);
        }
    }
    let keep = deepest_fitting(&sizes, max_bytes);
    let mut ids = Vec::new();
    if let Some(samples) = value["samples"].as_array_mut() {
        for s in samples.iter_mut() {
            cut_below(s, 0, keep, &mut ids);
        }
    }
    (value, ids)
}

/// Adds each ray's own bytes (without its children) to `sizes[its level]`.
fn level_sizes(node: &mut Value, level: usize, sizes: &mut Vec<usize>) {
    let mut children = node["children"].take();
    let own = node.to_string().len() + 2;
    if sizes.len() <= level {
        sizes.resize(level + 1, 0);
    }
    sizes[level] += own;
    if let Some(list) = children.as_array_mut() {
        for child in list {
            level_sizes(child, level + 1, sizes);
        }
    }
    node["children"] = children;
}

/// The deepest level whose rays, with all the levels above, fit in `max_bytes` (`sizes`:
/// the bytes of each level); at least 1, the first ray's children.
fn deepest_fitting(sizes: &[usize], max_bytes: usize) -> usize {
    let mut total = 0;
    let mut keep = 0;
    for (level, bytes) in sizes.iter().enumerate() {
        total += bytes;
        if total > max_bytes {
            break;
        }
        keep = level;
    }
    keep.max(1)
}

/// Folds the branches of `node` below level `keep`: a folded ray keeps no children, and
/// says how many rays were below it (`folded`) and what they gave the pixel
/// (`subtotal`); the ids of the rays kept go to `ids`.
fn cut_below(node: &mut Value, level: usize, keep: usize, ids: &mut Vec<u32>) {
    ids.push(u32::try_from(node["id"].as_u64().unwrap_or(0)).unwrap_or(0));
    let below: usize = node["children"]
        .as_array()
        .map_or(0, |c| c.iter().map(rays_in).sum());
    if below == 0 {
        return;
    }
    if level >= keep {
        let mut total = [0.0; 3];
        add_contributions(node, &mut total);
        node["children"] = json!([]);
        node["folded"] = json!(below);
        node["subtotal"] = json!(total);
        return;
    }
    for child in node["children"].as_array_mut().into_iter().flatten() {
        cut_below(child, level + 1, keep, ids);
    }
}

/// Adds the contributions of a branch (its part of the pixel) to `total`.
fn add_contributions(node: &Value, total: &mut [f64; 3]) {
    for (t, c) in total
        .iter_mut()
        .zip(node["contribution"].as_array().into_iter().flatten())
    {
        *t += c.as_f64().unwrap_or(0.0);
    }
    for child in node["children"].as_array().into_iter().flatten() {
        add_contributions(child, total);
    }
}

/// The rays of a branch, its first included.
fn rays_in(node: &Value) -> usize {
    1 + node["children"]
        .as_array()
        .map_or(0, |c| c.iter().map(rays_in).sum())
}

fn tree(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y", "node", "root"], true, false)?;
    let (scene, settings, version) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let wanted = q.number("node", 1..=u64::from(u32::MAX))?.map(|n| n as u32);
    let root = q.number("root", 1..=u64::from(u32::MAX))?.map(|n| n as u32);
    let started = Instant::now();
    let tracer = tracer(ctx, &settings, &scene, version);
    let tree = trace(&tracer, at);
    let trace_ms = started.elapsed().as_secs_f64() * 1000.0;
    let nodes = tree.nodes().count();
    if let Some(id) = root.filter(|&id| !tree.nodes().any(|n| n.id == id)) {
        return Err(ApiError::bad(format!(
            "pixel {},{} has no ray #{id}: its tree has {nodes} rays",
            at.0, at.1
        )));
    }
    let (sent, ids) = fitted(&tree, root, MAX_TREE_BYTES);
    let kept: std::collections::HashSet<u32> = ids.iter().copied().collect();
    // The steps of the ray asked for, or of the viewing ray when this tree has no such ray,
    // so that one answer fills the tree and the steps.
    let id = wanted
        .filter(|&id| tree.nodes().any(|n| n.id == id))
        .unwrap_or(1);
    let steps = if root.is_none() {
        node_steps(&tracer, &tree, id, Misses::Folded)
            .map(|e| json!({"node": id, "text": crate::teach::explain::to_text(&e)}))
    } else {
        None
    };
    let over_budget = tree.nodes().any(|n| n.outcome == Outcome::Budget);
    let sent_nodes: Vec<&RayNode> = tree.nodes().filter(|n| kept.contains(&n.id)).collect();
    let info: Vec<_> = sent_nodes
        .iter()
        .map(|n| json!({"id": n.id, "line": node_line(n), "cut": cut_reason(n, &scene)}))
        .collect();
    let flat = crate::teach::strip::hit_or_miss(&scene);
    let mut touched: Vec<usize> = sent_nodes
        .iter()
        .filter_map(|n| n.hit.as_ref().map(|h| h.object_index))
        .chain(sent_nodes.iter().filter_map(|n| {
            let name = n.blocker.as_ref()?;
            scene.objects.iter().position(|o| &o.name == name)
        }))
        .collect();
    touched.sort_unstable();
    touched.dedup();
    let objects: Vec<Value> = touched
        .iter()
        .map(|&i| object_json(&scene, &flat, i))
        .collect();
    Ok(Reply::json(&json!({
        "tree": sent,
        "root": root,
        "nodes": nodes,
        "sent": ids.len(),
        "info": info,
        "objects": objects,
        "steps": steps,
        "trace_ms": trace_ms,
        "max_rays": scene.max_rays,
        "over_budget": over_budget,
        "version": version,
        "settings": settings,
    })))
}

/// A number as the cut reasons print it: four decimals, six below 0.01, in exponent form
/// below 1e-4, trailing zeros removed (as the text tree prints weights).
fn short(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a < 1e-4 {
        return format!("{x:.3e}");
    }
    let text = if a != 0.0 && a < 0.01 {
        format!("{x:.6}")
    } else {
        format!("{x:.4}")
    };
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Why a branch was not traced, with its numbers (`None` for a ray that was traced).
#[must_use]
pub fn cut_reason(node: &RayNode, scene: &Scene) -> Option<String> {
    Some(match node.outcome {
        Outcome::BelowMinWeight => format!(
            "its weight {} < min_weight {}",
            short(node.weight),
            short(scene.min_weight)
        ),
        Outcome::MaxDepth => format!(
            "its depth {} > max_depth {}",
            node.depth, scene.max_depth
        ),
        Outcome::TotalInternalReflection => format!(
            "total internal reflection: 1 − ηr²(1 − cos²θi) = {} < 0; the reflection ray carries its weight",
            short(node.snell.map_or(0.0, |s| s.radicand))
        ),
        Outcome::Budget => format!(
            "the pixel had used up its budget of {} rays",
            scene.max_rays
        ),
        Outcome::EffectOff => "its effect is off".to_string(),
        _ => return None,
    })
}

fn explain_node(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y", "node", "misses"], true, false)?;
    let (scene, settings, version) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let id = q.required("node", 1..=u64::from(u32::MAX))? as u32;
    let misses = if q.number("misses", 0..=1)? == Some(1) {
        Misses::Listed
    } else {
        Misses::Folded
    };
    let tracer = tracer(ctx, &settings, &scene, version);
    let tree = trace(&tracer, at);
    let steps = node_steps(&tracer, &tree, id, misses).ok_or_else(|| {
        ApiError::bad(format!(
            "pixel {},{} has no ray #{id}: its tree has {} rays",
            at.0,
            at.1,
            tree.nodes().count()
        ))
    })?;
    Ok(Reply::json(&json!({
        "node": id,
        "misses": misses == Misses::Listed,
        "text": crate::teach::explain::to_text(&steps),
        "steps": steps.steps,
    })))
}

/// The most rays a tree may have for its SVG to be drawn.
pub const SVG_MAX_RAYS: usize = 2000;

fn svg(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y"], true, false)?;
    let (scene, settings, version) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let tree = trace(&tracer(ctx, &settings, &scene, version), at);
    let n = tree.nodes().count();
    if n > SVG_MAX_RAYS {
        return Err(ApiError::bad(format!(
            "this tree has {n} rays; the SVG is drawn for trees of at most {SVG_MAX_RAYS}"
        )));
    }
    Ok(Reply::ok(
        "image/svg+xml",
        crate::output::svg::tree_svg(&tree, &scene),
    ))
}

fn diff(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y"], true, true)?;
    let (scene_a, settings_a, version_a) = prepared(ctx, q, "")?;
    let (scene_b, settings_b, version_b) = prepared(ctx, q, "b.")?;
    let at = pixel(q, &scene_a)?;
    let (a, b) = (
        trace(&tracer(ctx, &settings_a, &scene_a, version_a), at),
        trace(&tracer(ctx, &settings_b, &scene_b, version_b), at),
    );
    Ok(Reply::json(&compare_trees(&a, &b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glass_pixel() -> PixelTree {
        let scene = crate::scene::load(std::path::Path::new("scenes/glass-cube.json")).unwrap();
        trace_pixels(&Tracer::new(&scene), &[(160, 60)]).remove(0)
    }

    #[test]
    fn the_levels_sent_are_the_deepest_that_fit_and_at_least_the_first_rays_children() {
        let sizes = [10, 20, 40];
        assert_eq!(deepest_fitting(&sizes, 100), 2);
        assert_eq!(deepest_fitting(&sizes, 70), 2);
        assert_eq!(deepest_fitting(&sizes, 69), 1);
        assert_eq!(deepest_fitting(&sizes, 30), 1);
        assert_eq!(deepest_fitting(&sizes, 5), 1);
    }

    #[test]
    fn a_tree_over_the_cap_is_cut_and_its_folded_branches_keep_their_rays_and_colour() {
        let tree = glass_pixel();
        let all = tree.nodes().count();
        let (whole, ids) = fitted(&tree, None, usize::MAX);
        assert_eq!(ids.len(), all);
        assert_eq!(whole, serde_json::to_value(&tree).unwrap());
        let size = whole.to_string().len();
        let (cut, ids) = fitted(&tree, None, size / 3);
        assert!(ids.len() > 1 && ids.len() < all, "{} of {all}", ids.len());
        assert!(cut.to_string().len() < size);
        // Each folded ray counts the rays below it, and what they gave the pixel.
        let (mut rays, mut colour) = (0, [0.0; 3]);
        fn walk(n: &Value, rays: &mut usize, colour: &mut [f64; 3]) {
            *rays += 1 + n["folded"].as_u64().unwrap_or(0) as usize;
            let own = n["contribution"].as_array().unwrap();
            let below = n["subtotal"].as_array();
            for k in 0..3 {
                colour[k] += below.map_or(own[k].as_f64().unwrap(), |b| b[k].as_f64().unwrap());
            }
            for c in n["children"].as_array().unwrap() {
                walk(c, rays, colour);
            }
        }
        walk(&cut["samples"][0], &mut rays, &mut colour);
        assert_eq!(rays, all);
        let want: crate::ground::math::Color = tree.nodes().map(|n| n.contribution).sum();
        for k in 0..3 {
            assert!(
                (colour[k] - want[k]).abs() < 1e-12,
                "{colour:?} vs {want:?}"
            );
        }
        // An opened branch comes whole: the rays below #4.
        let (branch, ids) = fitted(&tree, Some(4), usize::MAX);
        assert_eq!(branch["samples"][0]["id"], 4);
        assert_eq!(ids[0], 4);
        assert!(ids.len() > 5 && ids.len() < all);
    }
}
