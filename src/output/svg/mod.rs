//! The ray tree as one self-contained SVG, in two views:
//!
//! 1. the tree: one box per ray, coloured by kind, labelled with its number in the tree,
//!    the object hit, `t`, the weight, the outcome and its contribution to the pixel; edges
//!    from parent to child; a branch that was not traced is a dashed box that says why;
//! 2. the scene slice: the plane that contains the (first) viewing ray and the camera's up
//!    vector, with the objects' cross-sections in it (a sphere's circle, a polygon's
//!    segment), the lights, the rays and the normals at their hits, scaled to fit.
//!    Rays that leave the plane are drawn projected onto it.
//!
//! A tree of four levels or more gets the slice below it instead of beside it, so that the
//! picture stays narrow. When the rays' hits crowd a small part of the slice, a close-up
//! of them follows (below the whole, or beside it under a deep tree).
//!
//! Each ray has the same number (`#3`) in both views. Every number written is finite and
//! every text is escaped for XML, so the file opens in any browser.
//!
//! The parts, each in its own file: `tree` lays out and draws the tree view, `plane`
//! projects the scene and the rays onto the slice plane, `slice` draws the slice views
//! (the whole and the close-up), `labels` places their labels so that none covers another,
//! `legend` the title and legend above them, and `draw` holds the colours, number formats
//! and text widths they share. This file puts them on one page.

mod draw;
mod labels;
mod legend;
mod plane;
mod slice;
mod tree;

use std::fmt::Write;

use crate::record::raytree::PixelTree;
use crate::scene::Scene;

pub use draw::{escape, kind_color};

use draw::c;
use legend::{defs, header};
use slice::slice_views;
use tree::{draw_tree, place};

/// Width of a node box in the tree view.
const NODE_W: f64 = 252.0;
/// Height of a node box.
const NODE_H: f64 = 80.0;
/// Horizontal distance between tree levels.
const COLUMN: f64 = 284.0;
/// Vertical distance between leaves.
const ROW: f64 = 88.0;
/// Side of the square scene-slice view.
const SLICE: f64 = 620.0;
/// Outer margin.
const MARGIN: f64 = 20.0;
/// Height of the title and legend above both views.
const HEADER: f64 = 126.0;
/// Trees with more columns than this (the pixel's own column 0 included) get the scene
/// slice below them instead of beside them.
const STACK_DEPTH: usize = 4;

/// The SVG of one pixel's tree: the tree view and the scene slice, with a legend.
#[must_use]
pub fn tree_svg(tree: &PixelTree, scene: &Scene) -> String {
    let mut placed = Vec::new();
    let mut next_row = 0.0;
    for sample in &tree.samples {
        place(sample, 1, None, &mut next_row, &mut placed);
    }
    let rows = next_row.max(1.0);
    let columns = placed.iter().map(|p| p.column).max().unwrap_or(0) + 1;
    // Column 0 is the pixel itself, which is not drawn: depth 1 is the first column.
    let tree_w = (columns as f64 - 2.0).max(0.0) * COLUMN + NODE_W;
    let tree_h = rows * ROW;
    let top = HEADER + 24.0;
    // A deep tree (four levels or more) puts the slice below it, the whole and the close-up
    // side by side, so that the picture stays narrow enough to read when shown scaled down.
    let stacked = columns > STACK_DEPTH;
    // Wide enough for the legend even when the tree is small.
    let width = if stacked {
        (MARGIN + tree_w.max(2.0 * SLICE + 2.0 * MARGIN) + MARGIN).max(1200.0)
    } else {
        (MARGIN + tree_w + 2.0 * MARGIN + SLICE + MARGIN).max(1200.0)
    };

    // View 2, drawn first to know its height: the scene slice.
    let (slice_x, slice_y) = if stacked {
        (MARGIN, top + tree_h + 44.0)
    } else {
        // At the right edge: clear of the tree's heading when the tree is one box wide.
        (width - MARGIN - SLICE, top)
    };
    let mut slice = String::new();
    let _ = writeln!(
        slice,
        r##"<text x="{}" y="{}" font-size="13" font-weight="bold" fill="#111">The scene slice: the plane of the viewing ray and the camera's up vector</text>"##,
        c(slice_x),
        c(slice_y - 16.0)
    );
    let slice_h = slice_views(
        &mut slice,
        tree,
        scene,
        &placed,
        (slice_x, slice_y),
        stacked,
    );
    let height = if stacked {
        slice_y + slice_h + MARGIN
    } else {
        top + tree_h.max(slice_h) + MARGIN
    };

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif" font-size="11">"#,
        w = c(width),
        h = c(height)
    );
    let _ = writeln!(
        svg,
        "<title>{}</title>",
        escape(&format!(
            "Ray tree of pixel ({}, {}) of {}",
            tree.pixel[0], tree.pixel[1], tree.scene
        ))
    );
    defs(&mut svg);
    let _ = writeln!(
        svg,
        r##"<rect width="{}" height="{}" fill="#ffffff"/>"##,
        c(width),
        c(height)
    );
    header(&mut svg, tree);

    draw_tree(&mut svg, &placed, columns, top, scene);

    svg.push_str(&slice);
    svg.push_str("</svg>\n");
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `y` of the scene slice's heading and the lowest bottom of a node box.
    fn slice_heading_and_lowest_box(svg: &str) -> (f64, f64) {
        let number = |piece: &str, key: &str| -> f64 {
            let start = piece.find(key).unwrap() + key.len();
            let end = start + piece[start..].find('"').unwrap();
            piece[start..end].parse().unwrap()
        };
        let heading = svg
            .lines()
            .find(|l| l.contains(">The scene slice:"))
            .map(|l| number(l, " y=\""))
            .unwrap();
        let lowest = svg
            .lines()
            .filter(|l| l.starts_with("<g class=\"node"))
            .map(|l| {
                let rect = &l[l.find("<rect").unwrap()..];
                number(rect, " y=\"") + number(rect, "height=\"")
            })
            .fold(f64::MIN, f64::max);
        (heading, lowest)
    }

    fn lesson_svg(name: &str, x: u32, y: u32) -> String {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let scene = crate::scene::load(&path).unwrap();
        let tracer = crate::tracer::Tracer::new(&scene);
        tree_svg(
            &crate::tracer::render::trace_pixels(&tracer, &[(x, y)])[0],
            &scene,
        )
    }

    #[test]
    fn a_deep_tree_has_the_slice_below_it_and_a_shallow_one_beside_it() {
        // Five levels: the slice comes after every box, and the picture is narrower than
        // the tree and a slice side by side would be.
        let deep = lesson_svg("scenes/lessons/08-recursion.json", 65, 61);
        let (heading, lowest) = slice_heading_and_lowest_box(&deep);
        assert!(heading > lowest, "{heading} <= {lowest}");
        let tree_w = 4.0 * COLUMN + NODE_W;
        let side_by_side = MARGIN + tree_w + 2.0 * MARGIN + SLICE + MARGIN;
        let width = MARGIN + tree_w.max(2.0 * SLICE + 2.0 * MARGIN) + MARGIN;
        assert!(width < side_by_side);
        assert!(deep.starts_with(&format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}""#,
            c(width)
        )));
        // Two levels: the slice is beside the tree, its heading level with the tree's.
        let shallow = lesson_svg("scenes/lessons/02-sphere.json", 80, 60);
        let (heading, lowest) = slice_heading_and_lowest_box(&shallow);
        assert_eq!(heading, HEADER + 8.0);
        assert!(heading < lowest);
    }
}
