//! The JSON endpoints and the embedded page. Every answer is computed from the scene and
//! the request's checked parameters; nothing is read from a path a request names.
//!
//! | endpoint | answer |
//! |---|---|
//! | `GET /` and `/assets/*` | the page: HTML, CSS and JavaScript built into the binary |
//! | `GET /api/status` | the scene's version and error, and each render slot's progress |
//! | `GET /api/scene` | the scene's camera, objects and lights, its own settings and the limits |
//! | `POST /api/render?slot&SETTINGS` | starts a render in slot 0 or 1, stopping the one under way |
//! | `GET /api/image?slot` | the slot's render so far, PNG (rows not done are transparent) |
//! | `GET /api/aov?slot&kind` | a whole-image view of the slot's render, PNG |
//! | `GET /api/legend?slot&kind` | that view's legend, JSON |
//! | `GET /api/tree?x&y&node&SETTINGS` | the pixel's ray tree (the `whitted trace --json` tree), and the steps of ray `#node` (or `#1`) |
//! | `GET /api/explain?x&y&node&SETTINGS` | the steps of ray `#node`, as `whitted explain` prints them |
//! | `GET /api/svg?x&y&SETTINGS` | the pixel's SVG (tree and scene slice) |
//! | `GET /api/diff?x&y&SETTINGS&b.SETTINGS` | the pixel's trees under two settings compared as `whitted diff` compares them: the first quantity that differs, then the rest |
//!
//! `SETTINGS` are [`super::settings::NAMES`]; a bad value is `400` with `{"error": "..."}`.

use std::time::Instant;

use serde::Serialize;
use serde_json::json;

use super::diff::compare_trees;
use super::frames::{Frame, Job, SLOTS};
use super::query::{ApiError, Query};
use super::settings::{is_setting, Settings, NAMES};
use super::steps::node_steps;
use super::Context;
use crate::geometry::Shape;
use crate::ground::math::quantize;
use crate::output::text::node_line;
use crate::record::raytree::{PixelTree, RayNode};
use crate::record::recorder::Outcome;
use crate::scene::effects::Effect;
use crate::scene::Scene;
use crate::teach::aov::{paint, AovKind};
use crate::tracer::render::trace_pixels;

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
}

/// The page's files, built into the binary.
const ASSETS: [(&str, &str, &str); 5] = [
    (
        "/",
        "text/html; charset=utf-8",
        include_str!("assets/index.html"),
    ),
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
        include_str!("assets/tree.js"),
    ),
    (
        "/assets/view3d.js",
        "text/javascript; charset=utf-8",
        include_str!("assets/view3d.js"),
    ),
];

/// Answers one request.
#[must_use]
pub fn handle(ctx: &Context, method: &str, url: &str) -> Reply {
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    if let Some((_, content_type, body)) = ASSETS.iter().find(|(p, _, _)| *p == path) {
        return if method == "GET" || method == "HEAD" {
            Reply::ok(content_type, body.as_bytes())
        } else {
            Reply::error(&ApiError::status(405, format!("{path} answers GET only")))
        };
    }
    let expected = if path == "/api/render" { "POST" } else { "GET" };
    let known = [
        "/api/status",
        "/api/scene",
        "/api/render",
        "/api/image",
        "/api/aov",
        "/api/legend",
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
    if method != expected {
        return Reply::error(&ApiError::status(
            405,
            format!("{path} answers {expected} only"),
        ));
    }
    let answer = Query::parse(query).and_then(|q| match path {
        "/api/status" => status(ctx, &q),
        "/api/scene" => scene_info(ctx, &q),
        "/api/render" => start_render(ctx, &q),
        "/api/image" => image(ctx, &q),
        "/api/aov" => aov(ctx, &q, false),
        "/api/legend" => aov(ctx, &q, true),
        "/api/tree" => tree(ctx, &q),
        "/api/explain" => explain_node(ctx, &q),
        "/api/svg" => svg(ctx, &q),
        _ => diff(ctx, &q),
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

fn status(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &[], false, false)?;
    let snapshot = ctx.state.snapshot();
    let slots: Vec<_> = ctx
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

fn scene_info(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &[], false, false)?;
    let snapshot = ctx.state.snapshot();
    let scene = &*snapshot.scene;
    // A textured material is shown in its texture's mean colour.
    let flat = crate::teach::strip::hit_or_miss(scene);
    let objects: Vec<_> = scene
        .objects
        .iter()
        .map(|o| {
            let color = flat.materials[o.material].color;
            match &o.shape {
                Shape::Sphere(s) => json!({"name": o.name, "kind": "sphere", "center": s.center,
                                           "radius": s.radius, "color": color}),
                Shape::Polygon(p) => json!({"name": o.name, "kind": "polygon",
                                            "vertices": p.vertices, "color": color}),
                Shape::Triangle(t) => json!({"name": o.name, "kind": "polygon",
                                             "vertices": t.vertices, "color": color}),
                Shape::Cylinder(c) => json!({"name": o.name, "kind": "tube", "base": c.frame.base,
                                             "u": c.frame.u, "v": c.frame.v, "axis": c.frame.axis,
                                             "height": c.height, "base_radius": c.radius,
                                             "top_radius": c.radius, "color": color}),
                Shape::Cone(c) => json!({"name": o.name, "kind": "tube", "base": c.frame.base,
                                         "u": c.frame.u, "v": c.frame.v, "axis": c.frame.axis,
                                         "height": c.height, "base_radius": c.base_radius,
                                         "top_radius": c.top_radius, "color": color}),
            }
        })
        .collect();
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
        "lights": scene.lights.iter().map(|l| json!({"position": l.position, "color": l.color}))
            .collect::<Vec<_>>(),
        "limits": {"max_depth": crate::scene::MAX_DEPTH_LIMIT,
                   "samples": super::settings::MAX_SAMPLES,
                   "aa_depth": crate::stages::sampling::MAX_ADAPTIVE_DEPTH,
                   "tree_rays": ctx.tree_max_rays},
        "aov": AovKind::ALL.map(AovKind::name),
    })))
}

fn start_render(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["slot"], true, false)?;
    let slot = slot_index(q)?;
    let settings = Settings::from_query(q, "")?;
    let snapshot = ctx.state.snapshot();
    let scene = settings.apply(&snapshot.scene, u64::MAX);
    let generation = ctx.slots[slot].render(Job {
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

fn image(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["slot", "generation"], false, false)?;
    let slot = slot_index(q)?;
    let (w, h, rgba) = ctx.slots[slot]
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

fn aov(ctx: &Context, q: &Query, legend: bool) -> Result<Reply, ApiError> {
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
    let (view, key) = ctx.slots[slot]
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

fn trace(scene: &Scene, settings: &Settings, at: (u32, u32)) -> PixelTree {
    trace_pixels(&settings.tracer(scene), &[at]).remove(0)
}

fn tree(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y", "node"], true, false)?;
    let (scene, settings, version) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let wanted = q.number("node", 1..=u64::from(u32::MAX))?.map(|n| n as u32);
    let started = Instant::now();
    let tree = trace(&scene, &settings, at);
    let trace_ms = started.elapsed().as_secs_f64() * 1000.0;
    // The steps of the ray asked for, or of the viewing ray when this tree has no such ray,
    // so that one answer fills the tree and the steps.
    let id = wanted
        .filter(|&id| tree.nodes().any(|n| n.id == id))
        .unwrap_or(1);
    let steps = node_steps(&settings.tracer(&scene), &tree, id)
        .map(|e| json!({"node": id, "text": crate::teach::explain::to_text(&e)}));
    let nodes = tree.nodes().count();
    let over_budget = tree.nodes().any(|n| n.outcome == Outcome::Budget);
    let info: Vec<_> = tree
        .nodes()
        .map(|n| json!({"id": n.id, "line": node_line(n), "cut": cut_reason(n, &scene)}))
        .collect();
    Ok(Reply::json(&json!({
        "tree": tree,
        "nodes": nodes,
        "info": info,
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
    accept(q, &["x", "y", "node"], true, false)?;
    let (scene, settings, _) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let id = q.required("node", 1..=u64::from(u32::MAX))? as u32;
    let tree = trace(&scene, &settings, at);
    let steps = node_steps(&settings.tracer(&scene), &tree, id).ok_or_else(|| {
        ApiError::bad(format!(
            "pixel {},{} has no ray #{id}: its tree has {} rays",
            at.0,
            at.1,
            tree.nodes().count()
        ))
    })?;
    Ok(Reply::json(&json!({
        "node": id,
        "text": crate::teach::explain::to_text(&steps),
        "steps": steps.steps,
    })))
}

/// The most rays a tree may have for its SVG to be drawn.
pub const SVG_MAX_RAYS: usize = 2000;

fn svg(ctx: &Context, q: &Query) -> Result<Reply, ApiError> {
    accept(q, &["x", "y"], true, false)?;
    let (scene, settings, _) = prepared(ctx, q, "")?;
    let at = pixel(q, &scene)?;
    let tree = trace(&scene, &settings, at);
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
    let (scene_a, settings_a, _) = prepared(ctx, q, "")?;
    let (scene_b, settings_b, _) = prepared(ctx, q, "b.")?;
    let at = pixel(q, &scene_a)?;
    let (a, b) = (
        trace(&scene_a, &settings_a, at),
        trace(&scene_b, &settings_b, at),
    );
    Ok(Reply::json(&compare_trees(&a, &b)))
}
