//! The tree view: one box per ray, a column per depth, an edge from each ray to the rays
//! it spawned. [`place`] lays the tree out (leaves on consecutive rows, a parent centred
//! on its children); each ray keeps its number in the tree ([`RayNode::id`], the same in
//! the text tree, the JSON, `explain` and the scene slice). Each box says what the ray
//! did, the lecture's sum `Il + Ks·Is + Kt·It` with its children's numbers, what it
//! returned and its contribution to the pixel; a branch that was not traced is a dashed
//! grey box that says why.

use std::fmt::Write;

use crate::ground::ray::RayKind;
use crate::record::raytree::RayNode;
use crate::record::recorder::Outcome;
use crate::scene::Scene;

use super::draw::{
    c, clip_text, compact, escape, kind_color, kind_tint, rgb, short, text_width, triple,
};
use super::{COLUMN, HEADER, MARGIN, NODE_H, NODE_W, ROW};
use crate::output::text::node_line;

/// A node of the tree with its place in the drawing.
pub(super) struct Placed<'a> {
    pub(super) node: &'a RayNode,
    /// Its number in the tree ([`RayNode::id`]), shared by both views.
    pub(super) id: u32,
    /// Column (the virtual pixel node is column 0).
    pub(super) column: usize,
    /// Row of its centre, in leaf units.
    pub(super) row: f64,
    /// Index (in the placed list) of its parent, `None` under the pixel node.
    pub(super) parent: Option<usize>,
    /// Numbers of its children, in order.
    pub(super) children: Vec<u32>,
}

/// Lays the tree out: leaves on consecutive rows, a parent centred on its children.
pub(super) fn place<'a>(
    node: &'a RayNode,
    column: usize,
    parent: Option<usize>,
    next_row: &mut f64,
    placed: &mut Vec<Placed<'a>>,
) -> f64 {
    let index = placed.len();
    placed.push(Placed {
        node,
        id: node.id,
        column,
        row: 0.0,
        parent,
        children: Vec::new(),
    });
    let row = if node.children.is_empty() {
        let row = *next_row;
        *next_row += 1.0;
        row
    } else {
        let mut rows = Vec::with_capacity(node.children.len());
        for child in &node.children {
            placed[index].children.push(child.id);
            rows.push(place(child, column + 1, Some(index), next_row, placed));
        }
        (rows[0] + rows[rows.len() - 1]) / 2.0
    };
    placed[index].row = row;
    row
}

/// The reason a branch was not traced, in words.
fn reason_words(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::BelowMinWeight => "below min_weight",
        Outcome::MaxDepth => "beyond max_depth",
        Outcome::TotalInternalReflection => "total internal reflection",
        Outcome::EffectOff => "effect switched off",
        _ => "",
    }
}

/// How wide a line of a box may be drawn.
const LINE_ROOM: f64 = NODE_W - 14.0;

/// `text` cut (with an ellipsis) to be drawn at most `room` pixels wide.
fn fit(text: &str, bold: bool, room: f64) -> String {
    if text_width(text, 11.0, bold) <= room {
        return text.to_string();
    }
    let mut cut: String = text.to_string();
    while !cut.is_empty() && text_width(&format!("{cut}…"), 11.0, bold) > room {
        cut.pop();
    }
    format!("{}…", cut.trim_end())
}

/// The lines of a node's label: title, what happened, (for a hit) the lecture's sum
/// `Il + Ks·Is + Kt·It` with the children's numbers, what it returns, and its contribution
/// to the pixel. (The weight is drawn apart, right-aligned; the depth is the column.)
fn node_label(p: &Placed<'_>, scene: &Scene) -> Vec<String> {
    let (node, id) = (p.node, p.id);
    let mut title = format!("#{id} {}", node.kind.name());
    if let Some(light) = node.light {
        let _ = write!(title, " → light {light}");
    }
    if let Some([sx, sy]) = node.sample {
        let _ = write!(title, " ({}, {})", short(sx), short(sy));
    }
    let what = match (&node.hit, node.outcome) {
        (Some(hit), _) => {
            let side = if hit.inside { " · inside" } else { "" };
            format!(
                "hit \"{}\" · t {}{side}",
                clip_text(&hit.object, 20),
                short(hit.t)
            )
        }
        (None, Outcome::Missed) => "missed: background".into(),
        (None, Outcome::Lit) => "lit: reaches the light".into(),
        (None, Outcome::Blocked) => format!(
            "blocked by \"{}\"",
            clip_text(node.blocker.as_deref().unwrap_or("?"), 22)
        ),
        (None, Outcome::Filtered) => format!(
            "filtered: {} of the light passes",
            short(node.transmittance.unwrap_or(0.0))
        ),
        (None, outcome) if outcome.is_not_traced() => {
            format!("✕ not traced: {}", reason_words(outcome))
        }
        (None, outcome) => outcome.name().to_string(),
    };
    let last = match node.outcome {
        Outcome::BelowMinWeight => format!(
            "weight {} < min_weight {}",
            short(node.weight),
            short(scene.min_weight)
        ),
        Outcome::MaxDepth => format!("depth {} > max_depth {}", node.depth, scene.max_depth),
        Outcome::TotalInternalReflection => match &node.snell {
            Some(s) => format!("1 − ηr²(1 − cos²θi) = {} < 0", short(s.radicand)),
            None => "no refracted ray".into(),
        },
        Outcome::EffectOff => "off for this run".into(),
        _ => {
            let mut text = format!("→ {}", triple(node.color));
            if let Some(s) = &node.snell {
                let _ = write!(text, " · η {}→{}", short(s.eta_i), short(s.eta_t));
            }
            text
        }
    };
    let mut lines = vec![title, what];
    if let Some(local) = node.local {
        // color = Il + Ks·Is + Kt·It; the factors are the children's weights over this one's
        // (on total internal reflection the refraction's share rides on the reflection).
        let mut terms = String::new();
        for (child, child_id) in node.children.iter().zip(&p.children) {
            let counts = matches!(child.kind, RayKind::Reflection | RayKind::Refraction)
                && child.outcome != Outcome::TotalInternalReflection;
            if counts && node.weight > 0.0 {
                let k = child.weight / node.weight;
                let _ = write!(terms, " + {}·#{child_id}", short(k));
            }
        }
        // Il's value when it fits in the box (the tooltip always has it).
        let sum = format!("= Il {}{terms}", compact(local));
        if text_width(&sum, 11.0, false) <= LINE_ROOM {
            lines.push(sum);
        } else {
            lines.push(format!("= Il{terms}"));
        }
    }
    lines.push(last);
    lines.push(format!("contribution {}", compact(node.contribution)));
    lines
}

/// View 1: the tree, its heading and a "depth" label over each column, the edges, then
/// the boxes, whose first row starts at `top`.
pub(super) fn draw_tree(
    svg: &mut String,
    placed: &[Placed<'_>],
    columns: usize,
    top: f64,
    scene: &Scene,
) {
    // View 1: the tree, one column per depth.
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" font-size="13" font-weight="bold" fill="#111">The ray tree: every ray the pixel spawned</text>"##,
        c(MARGIN),
        c(HEADER + 8.0)
    );
    let _ = writeln!(svg, r#"<g id="tree">"#);
    for column in 1..columns {
        let _ = writeln!(
            svg,
            r##"<text x="{}" y="{}" text-anchor="middle" fill="#71717a">depth {column}</text>"##,
            c(MARGIN + (column as f64 - 1.0) * COLUMN + NODE_W / 2.0),
            c(top - 2.0)
        );
    }
    let position = |p: &Placed<'_>| {
        (
            MARGIN + (p.column as f64 - 1.0) * COLUMN,
            top + p.row * ROW + (ROW - NODE_H) / 2.0,
        )
    };
    for p in placed {
        if let Some(parent) = p.parent {
            let (px, py) = position(&placed[parent]);
            let (x, y) = position(p);
            let (x0, y0) = (px + NODE_W, py + NODE_H / 2.0);
            let (x1, y1) = (x, y + NODE_H / 2.0);
            let mid = (x0 + x1) / 2.0;
            let dash = if p.node.outcome.is_not_traced() {
                r#" stroke-dasharray="5 4""#
            } else {
                ""
            };
            let _ = writeln!(
                svg,
                r#"<path d="M{} {} C{} {} {} {} {} {}" fill="none" stroke="{}" stroke-width="1.6"{dash}/>"#,
                c(x0),
                c(y0),
                c(mid),
                c(y0),
                c(mid),
                c(y1),
                c(x1),
                c(y1),
                kind_color(p.node.kind)
            );
        }
    }
    for p in placed {
        let (x, y) = position(p);
        draw_node(svg, p, x, y, scene);
    }
    let _ = writeln!(svg, "</g>");
}

/// One box of the tree, its top-left corner at `(x, y)`.
fn draw_node(svg: &mut String, p: &Placed<'_>, x: f64, y: f64, scene: &Scene) {
    let node = p.node;
    let not_traced = node.outcome.is_not_traced();
    let (fill, stroke, dash) = if not_traced {
        ("#f4f4f5", "#9ca3af", r#" stroke-dasharray="5 4""#)
    } else {
        (kind_tint(node.kind), kind_color(node.kind), "")
    };
    let mut lines = node_label(p, scene);
    let weight = format!("w {}", short(node.weight));
    // The title must end clear of the weight drawn right-aligned on its line: a viewing
    // ray's long image position is left out (the tooltip still has it).
    let room = NODE_W - 26.0 - text_width(&weight, 11.0, false) - 6.0 - 7.0;
    if text_width(&lines[0], 11.0, true) > room {
        lines[0] = format!("#{} {}", p.id, node.kind.name());
    }
    lines[0] = fit(&lines[0], true, room);
    for line in &mut lines[1..] {
        *line = fit(line, false, LINE_ROOM);
    }
    let _ = writeln!(
        svg,
        r#"<g class="node {kind}"><title>{tip}</title><rect x="{}" y="{}" width="{}" height="{}" rx="6" fill="{fill}" stroke="{stroke}" stroke-width="1.5"{dash}/>"#,
        c(x),
        c(y),
        c(NODE_W),
        c(NODE_H),
        kind = node.kind.name(),
        tip = escape(&node_line(node)),
    );
    if !not_traced {
        let _ = write!(
            svg,
            r##"<rect x="{}" y="{}" width="14" height="14" rx="2" fill="{}" stroke="#333" stroke-width="0.8"/>"##,
            c(x + NODE_W - 20.0),
            c(y + 6.0),
            rgb(node.color)
        );
    }
    let _ = write!(
        svg,
        r##"<text x="{}" y="{}" text-anchor="end" fill="#52525b">{}</text>"##,
        c(x + NODE_W - 26.0),
        c(y + 16.0),
        escape(&weight)
    );
    let what_color = if not_traced {
        "#b91c1c"
    } else if node.outcome == Outcome::Blocked {
        "#7c2d12"
    } else {
        "#111"
    };
    let title_color = if not_traced {
        "#6b7280"
    } else {
        kind_color(node.kind)
    };
    for (i, line) in lines.iter().enumerate() {
        let (fill, weight) = match i {
            0 => (title_color, r#" font-weight="bold""#),
            1 => (what_color, ""),
            _ => ("#374151", ""),
        };
        let _ = write!(
            svg,
            r#"<text x="{}" y="{}" fill="{fill}"{weight}>{}</text>"#,
            c(x + 7.0),
            c(y + 16.0 + 14.5 * i as f64),
            escape(line)
        );
    }
    svg.push_str("</g>\n");
}
