//! The top of the picture: the arrow heads every view points its rays with (`<defs>`),
//! then the title (the pixel, its colour and its number of viewing rays), the effects
//! that were on with the sum a hit returns, and the legend: a swatch per kind of ray, the
//! dashed line of a branch not traced, the normal, the light, and two sentences on how to
//! read the scene slice.

use std::fmt::Write;

use crate::ground::ray::RayKind;
use crate::record::raytree::PixelTree;

use super::draw::{c, escape, kind_color, rgb, triple};
use super::MARGIN;

/// The arrow heads, one per kind of ray and one for normals.
pub(super) fn defs(svg: &mut String) {
    svg.push_str("<defs>\n");
    for kind in RayKind::ALL {
        let _ = writeln!(
            svg,
            r#"<marker id="arrow-{}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0 0 L10 5 L0 10 z" fill="{}"/></marker>"#,
            kind.name(),
            kind_color(kind)
        );
    }
    svg.push_str(r##"<marker id="arrow-normal" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" orient="auto-start-reverse"><path d="M0 0 L10 5 L0 10 z" fill="#6b7280"/></marker>"##);
    svg.push('\n');
    svg.push_str("</defs>\n");
}

/// The title, the effects line and the legend, above both views.
pub(super) fn header(svg: &mut String, tree: &PixelTree) {
    title(svg, tree);
    let effects = if tree.effects.is_empty() {
        "none".to_string()
    } else {
        tree.effects.join(", ")
    };
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#444">effects: {}. A hit returns Il + Ks·(reflection) + Kt·(refraction); a shadow ray returns the light that reaches the point.</text>"##,
        c(MARGIN),
        c(MARGIN + 28.0),
        escape(&effects)
    );
    legend(svg, MARGIN + 50.0);
}

/// The title: a swatch of the pixel's colour, then the pixel, its scene, its colour and
/// how many viewing rays it is the mean of.
fn title(svg: &mut String, tree: &PixelTree) {
    let samples = tree.samples.len();
    let title = format!(
        "Pixel ({}, {}) of {}: colour {}, the mean of {samples} viewing ray{}",
        tree.pixel[0],
        tree.pixel[1],
        if tree.scene.is_empty() {
            "the scene"
        } else {
            &tree.scene
        },
        triple(tree.color),
        if samples == 1 { "" } else { "s" }
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="26" height="16" rx="3" fill="{}" stroke="#333"/><text x="{}" y="{}" font-size="15" font-weight="bold" fill="#111">{}</text>"##,
        c(MARGIN),
        c(MARGIN - 2.0),
        rgb(tree.color),
        c(MARGIN + 34.0),
        c(MARGIN + 11.0),
        escape(&title)
    );
}

/// The legend on the line at `y`: one swatch per kind of ray, then the line styles and
/// the light; below it, how to read the scene slice.
fn legend(svg: &mut String, y: f64) {
    let mut x = MARGIN;
    for kind in RayKind::ALL {
        let _ = writeln!(
            svg,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{}" stroke-width="3"/><text x="{}" y="{}">{} ray</text>"#,
            c(x),
            c(y),
            c(x + 26.0),
            c(y),
            kind_color(kind),
            c(x + 32.0),
            c(y + 4.0),
            kind.name()
        );
        x += 120.0;
    }
    line_styles(svg, x, y);
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#444">Scene slice: filled shapes are cross-sections in the plane; dashed circles are spheres off the plane, projected.</text>"##,
        c(MARGIN),
        c(y + 22.0)
    );
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#444">Rays that leave the plane (shadow rays to off-plane lights, reflections) are drawn projected onto it. #n is the same ray in both views; the small square is the colour it returns.</text>"##,
        c(MARGIN),
        c(y + 37.0)
    );
}

/// The rest of the legend's line, from `x`: the dashed line of a branch not traced, the
/// normal at a hit, and a light.
fn line_styles(svg: &mut String, mut x: f64, y: f64) {
    let _ = writeln!(
        svg,
        r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#9ca3af" stroke-width="2" stroke-dasharray="5 4"/><text x="{}" y="{}">not traced (the box says why)</text>"##,
        c(x),
        c(y),
        c(x + 26.0),
        c(y),
        c(x + 32.0),
        c(y + 4.0)
    );
    x += 210.0;
    let _ = writeln!(
        svg,
        r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#6b7280" stroke-width="1.4" marker-end="url(#arrow-normal)"/><text x="{}" y="{}">normal at a hit</text>"##,
        c(x),
        c(y),
        c(x + 22.0),
        c(y),
        c(x + 32.0),
        c(y + 4.0)
    );
    x += 130.0;
    let _ = writeln!(
        svg,
        r##"<circle cx="{}" cy="{}" r="6" fill="#fde047" stroke="#854d0e"/><text x="{}" y="{}">light</text>"##,
        c(x + 8.0),
        c(y),
        c(x + 20.0),
        c(y + 4.0)
    );
}
