//! The scene-slice views, on the page: a square window onto the slice plane around the
//! eye, every ray and every light (the whole), and, when the rays' hits crowd a small part
//! of it, a second window around them alone (the close-up, below the whole or beside it).
//! Each view draws the objects' cross-sections first (a sphere's circle, or its outline
//! dashed when it lies off the plane; a polygon's segment), then the rays with their
//! normals, then the lights and the eye, and the labels on top, each where it covers no
//! other (see `labels`). The close-up frames the hits crowded around the first one, so
//! that one far hit does not shrink the rays inside a glass to a dot.

use std::fmt::Write;

use crate::geometry::{Shape, Sphere};
use crate::ground::math::{Color, Vec3};
use crate::ground::ray::RayKind;
use crate::record::raytree::PixelTree;
use crate::scene::{Object, Scene};

use super::draw::{c, escape, kind_color, rgb, short};
use super::labels::{stepped, Anchor, Labels};
use super::plane::{polygon_section, ray_drawing, slice_plane, Plane, RayDrawing};
use super::tree::Placed;
use super::{MARGIN, SLICE};

/// A point of the slice plane, in its coordinates (scene units along `across` and `up`).
type PlanePoint = (f64, f64);

/// A square window onto the slice plane: its centre and side in scene units.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    cx: f64,
    cy: f64,
    side: f64,
}

impl Window {
    /// The smallest square around `points` (plane coordinates), with a margin.
    fn around(points: &[(f64, f64)]) -> Self {
        let mut bounds: Option<(f64, f64, f64, f64)> = None;
        for &(x, y) in points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
        {
            let b = bounds.get_or_insert((x, x, y, y));
            *b = (b.0.min(x), b.1.max(x), b.2.min(y), b.3.max(y));
        }
        let (min_x, max_x, min_y, max_y) = bounds.unwrap_or((0.0, 0.0, 0.0, 0.0));
        let extent = (max_x - min_x).max(max_y - min_y).max(1e-6);
        Self {
            cx: (min_x + max_x) / 2.0,
            cy: (min_y + max_y) / 2.0,
            side: extent * 1.16,
        }
    }
}

/// The scene-slice views: the whole (eye, rays, lights) and, when the rays' hits crowd a
/// small part of it, a close-up of them below. Returns the height used.
pub(super) fn slice_views(
    svg: &mut String,
    tree: &PixelTree,
    scene: &Scene,
    placed: &[Placed<'_>],
    (x0, y0): (f64, f64),
    beside: bool,
) -> f64 {
    let d = tree
        .samples
        .first()
        .and_then(|s| s.direction)
        .unwrap_or(scene.camera.forward);
    let plane = slice_plane(scene, d);
    let (all, mut near) = view_points(placed, scene, &plane);
    let whole = Window::around(&all);
    let drawings: Vec<RayDrawing> = placed
        .iter()
        .map(|p| ray_drawing(p, scene, &plane, 3.0 * whole.side))
        .collect();
    // Where a blocked shadow ray stops belongs to the close-up too.
    near.extend(
        drawings
            .iter()
            .filter_map(|d| d.mark.map(|(point, _)| point)),
    );
    slice_view(svg, scene, &plane, &drawings, whole, (x0, y0), "whole");
    let mut used = SLICE;
    if let Some(close) = close_up(&near, placed, &plane, whole) {
        // Below the whole, or (when the slice is itself below a deep tree) beside it.
        let (x1, y1, title_y) = if beside {
            (x0 + SLICE + 2.0 * MARGIN, y0, y0 - 16.0)
        } else {
            (x0, y0 + SLICE + 44.0, y0 + SLICE + 34.0)
        };
        let _ = writeln!(
            svg,
            r##"<text x="{}" y="{}" font-size="13" font-weight="bold" fill="#111">Close-up of the hits (×{})</text>"##,
            c(x1),
            c(title_y),
            short((whole.side / close.side * 10.0).round() / 10.0)
        );
        slice_view(svg, scene, &plane, &drawings, close, (x1, y1), "close");
        used = y1 - y0 + SLICE;
    }
    svg.push_str("<style>.halo{paint-order:stroke;stroke:#ffffff;stroke-width:3px;stroke-linejoin:round}</style>\n");
    used + 20.0
}

/// The points each view frames, in plane coordinates: for the whole, the eye, every ray's
/// ends and every light; for the close-up, where the rays start and hit, leaving out the
/// eye and the lights.
fn view_points(
    placed: &[Placed<'_>],
    scene: &Scene,
    plane: &Plane,
) -> (Vec<PlanePoint>, Vec<PlanePoint>) {
    let mut all: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    let mut near: Vec<(f64, f64)> = Vec::new();
    for p in placed {
        let node = p.node;
        let origin = plane.project(node.origin);
        all.push(origin);
        if node.kind != RayKind::Viewing {
            near.push(origin);
        }
        if let Some(hit) = &node.hit {
            all.push(plane.project(hit.point));
            near.push(plane.project(hit.point));
        }
    }
    for light in &scene.lights {
        all.push(plane.project(light.position));
    }
    (all, near)
}

/// The close-up's window: around the points of `near` crowded about the first hit, at
/// least a twelfth of the whole; `None` when fewer than two points are crowded there or
/// the close-up would show little more than the whole (0.6 of its side or more).
fn close_up(
    near: &[(f64, f64)],
    placed: &[Placed<'_>],
    plane: &Plane,
    whole: Window,
) -> Option<Window> {
    // A close-up as soon as something happens past the first hit (a shadow ray leaving it),
    // of the hits crowded around the first one.
    let first_hit = placed
        .first()
        .and_then(|p| p.node.hit.as_ref())
        .map(|h| plane.project(h.point));
    let near = match first_hit {
        Some(first) => crowded(near, first, whole.side / 100.0),
        None => near.to_vec(),
    };
    if near.len() < 2 {
        return None;
    }
    let mut close = Window::around(&near);
    close.side = close.side.max(whole.side / 12.0);
    (close.side < whole.side * 0.6).then_some(close)
}

/// One square view of the slice through `window`, drawn at `(x0, y0)`: the shapes and rays
/// first, then their labels, placed so that none covers another.
fn slice_view(
    svg: &mut String,
    scene: &Scene,
    plane: &Plane,
    drawings: &[RayDrawing],
    window: Window,
    (x0, y0): (f64, f64),
    id: &str,
) {
    let _ = writeln!(
        svg,
        r##"<clipPath id="clip-{id}"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"##,
        c(x0),
        c(y0),
        c(SLICE),
        c(SLICE)
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#fafafa" stroke="#d4d4d8"/>"##,
        c(x0),
        c(y0),
        c(SLICE),
        c(SLICE)
    );
    let _ = writeln!(svg, r#"<g id="slice-{id}" clip-path="url(#clip-{id})">"#);
    let mut view = View::new(window, (x0, y0));
    // The eye and the lights are named first: they matter most and are few.
    view.eye(svg);
    let lights = view.lights(scene, plane);
    // Objects: cross-sections first, so rays are drawn over them.
    for object in &scene.objects {
        view.object(svg, scene, plane, object);
    }
    for drawing in drawings {
        view.ray(svg, drawing);
    }
    for drawing in drawings {
        view.mark(svg, drawing);
    }
    for drawing in drawings {
        view.ray_number(drawing);
    }
    svg.push_str(&lights);
    svg.push_str(&view.texts);
    let _ = writeln!(svg, "</g>");
    let _ = writeln!(
        svg,
        r##"<text x="{}" y="{}" fill="#52525b">{} scene units across; up is the scene's y axis as seen in the plane.</text>"##,
        c(x0),
        c(y0 + SLICE + 16.0),
        short(window.side)
    );
}

/// One square view being drawn: where its window's plane coordinates go on the page, and
/// its labels so far (their text is kept apart, to be written last, on top).
struct View {
    window: Window,
    scale: f64,
    corner: (f64, f64),
    labels: Labels,
    texts: String,
}

impl View {
    /// A view of `window` with its top-left corner at `(x0, y0)`, no label placed yet.
    fn new(window: Window, (x0, y0): (f64, f64)) -> Self {
        Self {
            window,
            scale: SLICE / window.side,
            corner: (x0, y0),
            labels: Labels::new((x0, y0, x0 + SLICE, y0 + SLICE)),
            texts: String::new(),
        }
    }

    /// The page point of the plane point `(x, y)`: the window's centre at the view's
    /// centre, the plane's up axis up the page.
    ///
    /// ```text
    /// X = x0 + SLICE/2 + (x − cx)·scale,   Y = y0 + SLICE/2 − (y − cy)·scale
    /// ```
    fn to_screen(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let Window { cx, cy, .. } = self.window;
        let (x0, y0) = self.corner;
        (
            x0 + SLICE / 2.0 + (x - cx) * self.scale,
            y0 + SLICE / 2.0 - (y - cy) * self.scale,
        )
    }

    /// Writes the label `words` at the first of `places` where it covers no other label,
    /// or nowhere if none is free.
    fn label(
        &mut self,
        words: &str,
        (size, bold): (f64, bool),
        style: &str,
        places: Vec<(f64, f64, Anchor)>,
    ) {
        if let Some((x, y, anchor)) = self.labels.place(words, size, bold, places) {
            let size_attr = if size == 11.0 {
                String::new()
            } else {
                format!(r#" font-size="{size}""#)
            };
            let weight = if bold { r#" font-weight="bold""# } else { "" };
            let _ = writeln!(
                self.texts,
                r#"<text x="{}" y="{}"{}{size_attr}{weight} {style} class="halo">{}</text>"#,
                c(x),
                c(y),
                anchor.attribute(),
                escape(words)
            );
        }
    }

    /// The eye, an arrow head pointing along the viewing ray, and its label.
    fn eye(&mut self, svg: &mut String) {
        let (ex, ey) = self.to_screen((0.0, 0.0));
        let _ = writeln!(
            svg,
            r##"<path d="M{} {} l-12 -7 l0 14 z" fill="#1e3a8a"/>"##,
            c(ex),
            c(ey)
        );
        self.label(
            "eye",
            (11.0, true),
            r##"fill="#1e3a8a""##,
            vec![
                (ex - 12.0, ey + 20.0, Anchor::Start),
                (ex - 12.0, ey - 11.0, Anchor::Start),
                (ex - 16.0, ey + 4.0, Anchor::End),
            ],
        );
    }

    /// The lights' circles, returned to be drawn over the rays, and their labels (with
    /// how far a light is off the plane).
    fn lights(&mut self, scene: &Scene, plane: &Plane) -> String {
        let mut lights = String::new();
        for (index, light) in scene.lights.iter().enumerate() {
            let (lx, ly) = self.to_screen(plane.project(light.position));
            let off = plane.distance(light.position);
            let note = if off.abs() > 1e-9 * self.window.side.max(1.0) {
                format!("light {index} ({} off the plane)", short(off.abs()))
            } else {
                format!("light {index}")
            };
            let _ = writeln!(
                lights,
                r##"<circle cx="{}" cy="{}" r="7" fill="{}" stroke="#854d0e" stroke-width="1.5"/>"##,
                c(lx),
                c(ly),
                rgb(light.color * 0.5 + Color::new(0.5, 0.45, 0.0)),
            );
            let places = stepped(lx + 10.0, ly + 4.0, Anchor::Start, 13.0, 6)
                .chain(stepped(lx - 10.0, ly + 4.0, Anchor::End, 13.0, 6))
                .collect();
            self.label(&note, (11.0, false), r##"fill="#854d0e""##, places);
        }
        lights
    }

    /// The object's cross-section with the plane, tinted with its material, and its label.
    fn object(&mut self, svg: &mut String, scene: &Scene, plane: &Plane, object: &Object) {
        let material = &scene.materials[object.material];
        let tint = if material.texture.is_some() {
            "#d4d4d8".to_string()
        } else {
            rgb(material.color * 0.6 + Color::splat(0.4))
        };
        match &object.shape {
            Shape::Sphere(sphere) => self.sphere(svg, plane, object, sphere, &tint),
            // Not drawn in the slice yet: the tube's section is an ellipse or two lines.
            Shape::Cylinder(_) | Shape::Cone(_) => {}
            Shape::Triangle(triangle) => {
                self.section(svg, plane, object, &triangle.vertices, &tint);
            }
            Shape::Polygon(polygon) => {
                self.section(svg, plane, object, &polygon.vertices, &tint);
            }
        }
    }

    /// A sphere's circle of cross-section, or, when the plane misses it, its outline
    /// projected and dashed; labelled above it, below it or at its centre.
    ///
    /// ```text
    /// r = √(radius² − h²)   (h: the centre's distance from the plane)
    /// ```
    fn sphere(
        &mut self,
        svg: &mut String,
        plane: &Plane,
        object: &Object,
        sphere: &Sphere,
        tint: &str,
    ) {
        let name = escape(&object.name);
        let h = plane.distance(sphere.center);
        let (sx, sy) = self.to_screen(plane.project(sphere.center));
        let (r, words, style) = if h.abs() < sphere.radius {
            let r = (sphere.radius * sphere.radius - h * h).sqrt() * self.scale;
            let _ = writeln!(
                svg,
                r##"<circle cx="{}" cy="{}" r="{}" fill="{tint}" fill-opacity="0.55" stroke="#52525b" stroke-width="1.2"><title>{name}: cross-section</title></circle>"##,
                c(sx),
                c(sy),
                c(r),
            );
            (r, object.name.clone(), r##"fill="#3f3f46""##)
        } else {
            let r = sphere.radius * self.scale;
            let _ = writeln!(
                svg,
                r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#a1a1aa" stroke-width="1" stroke-dasharray="4 3"><title>{name}: off the plane, projected</title></circle>"##,
                c(sx),
                c(sy),
                c(r),
            );
            (
                r,
                format!("{} (off the plane)", object.name),
                r##"fill="#71717a""##,
            )
        };
        let places = stepped(sx, sy - r - 4.0, Anchor::Middle, -13.0, 3)
            .filter(|&(_, y, _)| y <= sy - r - 4.0)
            .chain(stepped(sx, sy + r + 14.0, Anchor::Middle, 13.0, 3))
            .chain([(sx, sy + 4.0, Anchor::Middle)])
            .collect();
        self.label(&words, (11.0, false), style, places);
    }

    /// Where the plane cuts a polygon or a triangle: a thick tinted segment under a thin
    /// one, labelled along it; nothing when the plane misses it.
    fn section(
        &mut self,
        svg: &mut String,
        plane: &Plane,
        object: &Object,
        vertices: &[Vec3],
        tint: &str,
    ) {
        let Some((a, b)) = polygon_section(plane, vertices) else {
            return;
        };
        let name = escape(&object.name);
        let (ax, ay) = self.to_screen(plane.project(a));
        let (bx, by) = self.to_screen(plane.project(b));
        let _ = writeln!(
            svg,
            r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{tint}" stroke-width="5" stroke-linecap="round"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#52525b" stroke-width="1"><title>{name}: cross-section</title></line>"##,
            c(ax),
            c(ay),
            c(bx),
            c(by),
            c(ax),
            c(ay),
            c(bx),
            c(by)
        );
        let (x0, y0) = self.corner;
        let places = along((ax, ay), (bx, by), x0, y0)
            .into_iter()
            .flat_map(|(lx, ly)| {
                [
                    (lx + 4.0, ly - 4.0, Anchor::Start),
                    (lx - 4.0, ly + 12.0, Anchor::End),
                ]
            })
            .collect();
        self.label(&object.name, (10.0, false), r##"fill="#71717a""##, places);
    }

    /// A ray: the faint rest of a blocked shadow ray, its segment (grey and dashed when it
    /// was not traced, with an arrow head otherwise) and the normal where it hits.
    fn ray(&self, svg: &mut String, drawing: &RayDrawing) {
        let color = kind_color(drawing.kind);
        if let Some(beyond) = &drawing.beyond {
            let (ax, ay) = self.to_screen(beyond.from);
            let (bx, by) = self.to_screen(beyond.to);
            let _ = writeln!(
                svg,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{color}" stroke-width="1" stroke-opacity="0.45" stroke-dasharray="2 3"/>"#,
                c(ax),
                c(ay),
                c(bx),
                c(by)
            );
        }
        if let Some(main) = &drawing.main {
            let (ax, ay) = self.to_screen(main.from);
            let (bx, by) = self.to_screen(main.to);
            let (stroke, dash, marker) = if drawing.dashed {
                ("#9ca3af", r#" stroke-dasharray="5 4""#, String::new())
            } else {
                (
                    color,
                    "",
                    format!(r#" marker-end="url(#arrow-{})""#, drawing.kind.name()),
                )
            };
            let _ = writeln!(
                svg,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{stroke}" stroke-width="1.8"{dash}{marker}><title>#{}</title></line>"#,
                c(ax),
                c(ay),
                c(bx),
                c(by),
                drawing.id
            );
        }
        if let Some(((px, py), (nx, ny))) = drawing.hit {
            // The normal, a fixed fraction of the view long.
            let length = 0.06 * self.window.side;
            let (ax, ay) = self.to_screen((px, py));
            let (bx, by) = self.to_screen((px + nx * length, py + ny * length));
            let _ = writeln!(
                svg,
                r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#6b7280" stroke-width="1.2" marker-end="url(#arrow-normal)"/><circle cx="{}" cy="{}" r="2.6" fill="{color}"/>"##,
                c(ax),
                c(ay),
                c(bx),
                c(by),
                c(ax),
                c(ay)
            );
        }
    }

    /// Where a branch stopped: a cross, and what happened, labelled with the ray's number.
    fn mark(&mut self, svg: &mut String, drawing: &RayDrawing) {
        let Some(((mx, my), what)) = drawing.mark else {
            return;
        };
        let (ax, ay) = self.to_screen((mx, my));
        let _ = writeln!(
            svg,
            r##"<path d="M{} {} l8 8 m0 -8 l-8 8" stroke="#b91c1c" stroke-width="2"/>"##,
            c(ax - 4.0),
            c(ay - 4.0),
        );
        let words = format!("#{} {what}", drawing.id);
        let places = stepped(ax + 7.0, ay + 14.0, Anchor::Start, 12.0, 3)
            .chain(stepped(ax - 7.0, ay + 14.0, Anchor::End, 12.0, 3))
            .chain(stepped(ax + 7.0, ay - 8.0, Anchor::Start, -12.0, 3))
            .collect();
        self.label(&words, (10.0, false), r##"fill="#b91c1c""##, places);
    }

    /// The ray's number, at the visible middle of its segment or as near it as there is
    /// room; none for a ray that was not traced.
    fn ray_number(&mut self, drawing: &RayDrawing) {
        if drawing.dashed {
            return;
        }
        let Some(main) = &drawing.main else {
            return;
        };
        let a = self.to_screen(main.from);
        let b = self.to_screen(main.to);
        let (x0, y0) = self.corner;
        let places = along(a, b, x0, y0)
            .into_iter()
            .flat_map(|(lx, ly)| {
                [
                    (lx + 3.0, ly - 3.0, Anchor::Start),
                    (lx - 3.0, ly + 11.0, Anchor::End),
                ]
            })
            .collect();
        let style = format!(r#"fill="{}""#, kind_color(drawing.kind));
        self.label(&format!("#{}", drawing.id), (10.0, true), &style, places);
    }
}

/// Places along the part of segment `a`–`b` inside the slice square at `(x0, y0)`: its
/// middle first, then farther from it towards both ends; none when it is all outside.
fn along(a: (f64, f64), b: (f64, f64), x0: f64, y0: f64) -> Vec<(f64, f64)> {
    let Some((t0, t1)) = visible_part(a, b, x0, y0) else {
        return Vec::new();
    };
    [0.5, 0.38, 0.62, 0.26, 0.74, 0.14, 0.86]
        .iter()
        .map(|f| {
            let t = t0 + f * (t1 - t0);
            (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
        })
        .collect()
}

/// The parameters `(t0, t1)` of the part of segment `a`–`b` inside the slice square at
/// `(x0, y0)` (less a margin), if any (Liang–Barsky clipping).
fn visible_part(a: (f64, f64), b: (f64, f64), x0: f64, y0: f64) -> Option<(f64, f64)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let inset = 12.0;
    for (p, q) in [
        (-dx, a.0 - (x0 + inset)),
        (dx, (x0 + SLICE - inset) - a.0),
        (-dy, a.1 - (y0 + inset)),
        (dy, (y0 + SLICE - inset) - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 || !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    Some((t0, t1))
}

/// The points of `near` that crowd around `first` (the first hit): sorted by distance from
/// it, cut at the first jump to more than three times the distance before (or than
/// `floor`, for points at the hit itself), once at least half are kept. One far hit (a ray
/// leaving the glass for a distant wall) then no longer stretches the close-up of the rays
/// inside the glass.
fn crowded(near: &[(f64, f64)], first: (f64, f64), floor: f64) -> Vec<(f64, f64)> {
    let distance = |p: &(f64, f64)| (p.0 - first.0).hypot(p.1 - first.1);
    let mut sorted: Vec<(f64, f64)> = near
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    sorted.sort_by(|a, b| distance(a).total_cmp(&distance(b)));
    let half = sorted.len().div_ceil(2).max(2);
    let cut = (half..sorted.len())
        .find(|&k| distance(&sorted[k]) > 3.0 * distance(&sorted[k - 1]).max(floor))
        .unwrap_or(sorted.len());
    sorted.truncate(cut);
    sorted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_finds_the_visible_middle() {
        let m = along((-100.0, 100.0), (1000.0, 100.0), 0.0, 0.0)[0];
        assert!((m.0 - SLICE / 2.0).abs() < 1e-9 && m.1 == 100.0);
        assert!(along((-10.0, -10.0), (-5.0, -50.0), 0.0, 0.0).is_empty());
    }

    #[test]
    fn a_far_hit_is_left_out_of_the_crowd() {
        // Five points inside a unit glass, one on a wall 40 units away.
        let near = [
            (0.0, 0.0),
            (0.5, 0.2),
            (1.0, -0.3),
            (0.2, 0.9),
            (0.8, 0.8),
            (40.0, 3.0),
        ];
        let kept = crowded(&near, (0.0, 0.0), 0.4);
        assert_eq!(kept.len(), 5);
        assert!(kept.iter().all(|p| p.0 < 2.0));
        // Points spread evenly are all kept.
        let even: Vec<_> = (0..6).map(|i| (f64::from(i), 0.0)).collect();
        assert_eq!(crowded(&even, (0.0, 0.0), 0.4).len(), 6);
        // Many rays starting at the hit itself do not cut off the glass beyond it.
        let at_hit = [
            (0.0, 0.0),
            (0.0, 0.0),
            (0.0, 0.0),
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
        ];
        assert_eq!(crowded(&at_hit, (0.0, 0.0), 0.4).len(), 6);
    }
}
