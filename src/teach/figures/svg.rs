//! A small SVG writer for the lessons' figures: lines, arrows, circles, arcs and text, every
//! coordinate written with one decimal, so that a figure is the same bytes on every machine.

use std::fmt::Write;

/// The colours of the figures, by what they draw.
pub(super) const INK: &str = "#222222";
/// A vector the lecture names.
pub(super) const BLUE: &str = "#1f5fbf";
/// The refracted or reflected ray.
pub(super) const GREEN: &str = "#1d8a3a";
/// What is wrong: the slide's slip, a root that is rejected.
pub(super) const RED: &str = "#c0392b";
/// Surfaces and construction lines.
pub(super) const GREY: &str = "#8a8a8a";

/// An SVG document being written: panels side by side, each with its own title.
pub(super) struct Canvas {
    out: String,
}

impl Canvas {
    /// A canvas `width` × `height` pixels, titled `title` (the SVG's `<title>`).
    pub(super) fn new(width: u32, height: u32, title: &str) -> Self {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
             viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\" font-size=\"13\">"
        );
        let _ = writeln!(out, "<title>{}</title>", escape(title));
        out.push_str("<defs>\n");
        for (name, color) in [
            ("ink", INK),
            ("blue", BLUE),
            ("green", GREEN),
            ("red", RED),
            ("grey", GREY),
        ] {
            let _ = writeln!(
                out,
                "<marker id=\"{name}\" viewBox=\"0 0 10 10\" refX=\"9\" refY=\"5\" \
                 markerWidth=\"7\" markerHeight=\"7\" orient=\"auto-start-reverse\">\
                 <path d=\"M0,0 L10,5 L0,10 z\" fill=\"{color}\"/></marker>"
            );
        }
        out.push_str("</defs>\n");
        let _ = writeln!(
            out,
            "<rect x=\"0\" y=\"0\" width=\"{width}\" height=\"{height}\" fill=\"white\"/>"
        );
        Self { out }
    }

    /// A straight line; `dashed` for construction lines and what is not traced.
    pub(super) fn line(&mut self, a: (f64, f64), b: (f64, f64), color: &str, dashed: bool) {
        let dash = if dashed {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let _ = writeln!(
            self.out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{color}\" \
             stroke-width=\"2\"{dash}/>",
            a.0, a.1, b.0, b.1
        );
    }

    /// An arrow from `a` to `b` in `color` (one of the marker colours above).
    pub(super) fn arrow(&mut self, a: (f64, f64), b: (f64, f64), color: &str, dashed: bool) {
        let marker = marker_of(color);
        let dash = if dashed {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let _ = writeln!(
            self.out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{color}\" \
             stroke-width=\"2\"{dash} marker-end=\"url(#{marker})\"/>",
            a.0, a.1, b.0, b.1
        );
    }

    /// A circle, outlined, or filled when `filled`.
    pub(super) fn circle(&mut self, c: (f64, f64), r: f64, color: &str, filled: bool) {
        let fill = if filled { color } else { "none" };
        let _ = writeln!(
            self.out,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r:.1}\" stroke=\"{color}\" \
             stroke-width=\"2\" fill=\"{fill}\"/>",
            c.0, c.1
        );
    }

    /// The arc of radius `r` around `c` from the direction `a0` to `a1` (angles in radians,
    /// in the picture's own frame: x right, y down), the short way round.
    pub(super) fn arc(&mut self, c: (f64, f64), r: f64, a0: f64, a1: f64, color: &str) {
        let p0 = (c.0 + r * a0.cos(), c.1 + r * a0.sin());
        let p1 = (c.0 + r * a1.cos(), c.1 + r * a1.sin());
        let mut turn = a1 - a0;
        while turn > std::f64::consts::PI {
            turn -= std::f64::consts::TAU;
        }
        while turn < -std::f64::consts::PI {
            turn += std::f64::consts::TAU;
        }
        let sweep = u8::from(turn > 0.0);
        let _ = writeln!(
            self.out,
            "<path d=\"M{:.1},{:.1} A{r:.1},{r:.1} 0 0 {sweep} {:.1},{:.1}\" stroke=\"{color}\" \
             stroke-width=\"1.5\" fill=\"none\"/>",
            p0.0, p0.1, p1.0, p1.1
        );
    }

    /// A text at `at`, anchored `start`, `middle` or `end`; `bold` for a panel's title.
    pub(super) fn text(&mut self, at: (f64, f64), text: &str, color: &str, anchor: &str) {
        let _ = writeln!(
            self.out,
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{color}\" text-anchor=\"{anchor}\">{}</text>",
            at.0,
            at.1,
            escape(text)
        );
    }

    /// A panel's title, bold, at `at`.
    pub(super) fn title(&mut self, at: (f64, f64), text: &str) {
        let _ = writeln!(
            self.out,
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{INK}\" font-weight=\"bold\">{}</text>",
            at.0,
            at.1,
            escape(text)
        );
    }

    /// Starts a group drawn only inside the rectangle at `corner` of `size`, framed in
    /// grey; [`Canvas::end_clip`] ends it.
    pub(super) fn begin_clip(&mut self, id: &str, corner: (f64, f64), size: (f64, f64)) {
        let _ = writeln!(
            self.out,
            "<clipPath id=\"{id}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" \
             height=\"{:.1}\"/></clipPath>\n<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" \
             height=\"{:.1}\" stroke=\"{GREY}\" fill=\"none\"/>\n<g clip-path=\"url(#{id})\">",
            corner.0, corner.1, size.0, size.1, corner.0, corner.1, size.0, size.1
        );
    }

    /// Ends the group [`Canvas::begin_clip`] started.
    pub(super) fn end_clip(&mut self) {
        self.out.push_str("</g>\n");
    }

    /// The finished document.
    pub(super) fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

/// The arrowhead marker drawn in `color`.
fn marker_of(color: &str) -> &'static str {
    match color {
        BLUE => "blue",
        GREEN => "green",
        RED => "red",
        GREY => "grey",
        _ => "ink",
    }
}

/// `text` with the characters XML reserves escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_canvas_writes_each_shape_with_one_decimal() {
        let mut c = Canvas::new(100, 50, "a < b");
        c.arrow((0.0, 0.0), (10.04, 20.06), BLUE, false);
        c.arc((0.0, 0.0), 10.0, 0.0, std::f64::consts::FRAC_PI_2, RED);
        c.text((1.0, 2.0), "t0 < 0 & t1", INK, "start");
        let svg = c.finish();
        assert!(svg.contains("<title>a &lt; b</title>"), "{svg}");
        assert!(
            svg.contains("x2=\"10.0\" y2=\"20.1\" stroke=\"#1f5fbf\""),
            "{svg}"
        );
        assert!(svg.contains("marker-end=\"url(#blue)\""), "{svg}");
        // A quarter turn clockwise on screen (y down) sweeps with flag 1, to (0, 10).
        assert!(svg.contains("M10.0,0.0 A10.0,10.0 0 0 1 0.0,10.0"), "{svg}");
        assert!(svg.contains(">t0 &lt; 0 &amp; t1</text>"), "{svg}");
        assert!(svg.ends_with("</svg>\n"));
    }
}
