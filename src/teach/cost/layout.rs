//! Where the plot's texts go, worked out before anything is drawn: the room a text takes
//! (estimated from its characters, on the generous side, since the SVG is drawn by whatever
//! font the viewer has), the ticks of the time and RMSE axes, the place of each setting's
//! label beside its point without covering another label or point, and lines broken or
//! shortened to fit their width.

/// A box in pixels: `x0 ≤ x < x1`, `y0 ≤ y < y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge (excluded).
    pub x1: i32,
    /// Bottom edge (excluded).
    pub y1: i32,
}

impl Rect {
    /// The box of size `(w, h)` whose top-left corner is `(x, y)`.
    #[must_use]
    pub fn at(x: i32, y: i32, (w, h): (i32, i32)) -> Self {
        Self {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        }
    }

    /// True when the two boxes are closer than `gap` pixels (overlapping if `gap` is 0).
    #[must_use]
    pub fn near(&self, other: &Rect, gap: i32) -> bool {
        self.x0 < other.x1 + gap
            && other.x0 < self.x1 + gap
            && self.y0 < other.y1 + gap
            && other.y0 < self.y1 + gap
    }

    /// True when the box lies within `area`.
    #[must_use]
    pub fn inside(&self, area: &Rect) -> bool {
        self.x0 >= area.x0 && self.y0 >= area.y0 && self.x1 <= area.x1 && self.y1 <= area.y1
    }

    /// The point of the box nearest to `p`.
    #[must_use]
    pub fn nearest(&self, (x, y): (i32, i32)) -> (i32, i32) {
        (x.clamp(self.x0, self.x1), y.clamp(self.y0, self.y1))
    }

    /// True when the segment from `a` to `b` passes through the box (clipped against each
    /// edge in turn, Liang and Barsky's way).
    #[must_use]
    pub fn crosses(&self, a: (i32, i32), b: (i32, i32)) -> bool {
        let (x, y) = (f64::from(a.0), f64::from(a.1));
        let (dx, dy) = (f64::from(b.0) - x, f64::from(b.1) - y);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (p, q) in [
            (-dx, x - f64::from(self.x0)),
            (dx, f64::from(self.x1) - x),
            (-dy, y - f64::from(self.y0)),
            (dy, f64::from(self.y1) - y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return false;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        t0 <= t1
    }

    /// The distance from `p` to the box (0 inside it).
    fn distance(&self, p: (i32, i32)) -> f64 {
        let q = self.nearest(p);
        f64::from(q.0 - p.0).hypot(f64::from(q.1 - p.1))
    }
}

/// The room a text of font size `size` (in pixels) takes, as the layout reserves it: more
/// than common sans-serif fonts need (their letters average about half the size, capitals
/// about 0.7). The text's top is [`TEXT_TOP`] of the size below the box's top.
///
/// ```text
/// width  = size × (0.9 per capital letter, 0.6 per other character)
/// height = 1.2 × size
/// ```
#[must_use]
pub fn text_size(text: &str, size: f64) -> (i32, i32) {
    let ems: f64 = text
        .chars()
        .map(|c| if c.is_uppercase() { 0.9 } else { 0.6 })
        .sum();
    ((ems * size).ceil() as i32, (1.2 * size).ceil() as i32)
}

/// Where a text drawn from its top goes in the box [`text_size`] reserves: this share of the
/// font size below the box's top, leaving room for accents above the capitals.
pub const TEXT_TOP: f64 = 0.2;

/// The ticks of a log axis from `lo` to `hi` (both positive): a labelled tick at each power
/// of ten, light ones at 2 to 9 times it.
#[must_use]
pub fn decade_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let first = lo.log10().floor() as i32;
    let last = hi.log10().ceil() as i32;
    let mut bold = Vec::new();
    let mut light = Vec::new();
    for k in first..=last {
        let decade = 10f64.powi(k);
        if (lo..=hi).contains(&decade) {
            bold.push(decade);
        }
        light.extend(
            (2..=9)
                .map(|m| f64::from(m) * decade)
                .filter(|v| (lo..=hi).contains(v)),
        );
    }
    (bold, light)
}

/// The ticks of a time axis from 0 to `hi` (positive): labelled ones a step of 1, 2 or 5
/// times a power of ten apart, at most six, none in the last tenth of the axis (where its
/// label would run past the end); light ones a fifth of a step apart; and the decimals the
/// labels need to tell the steps apart.
#[must_use]
pub fn time_ticks(hi: f64) -> (Vec<f64>, Vec<f64>, usize) {
    let raw = hi / 6.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * magnitude);
    let along = |spacing: f64, limit: f64| -> Vec<f64> {
        (0..)
            .map(|i| f64::from(i) * spacing)
            .take_while(|&t| t <= limit)
            .collect()
    };
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    (along(step, 0.9 * hi), along(step / 5.0, hi), decimals)
}

/// A point to label: where it is and the radius of its marker, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Marker {
    /// The centre.
    pub at: (i32, i32),
    /// The marker's radius.
    pub radius: i32,
}

impl Marker {
    fn rect(&self) -> Rect {
        let (x, y) = self.at;
        let r = self.radius;
        Rect {
            x0: x - r,
            y0: y - r,
            x1: x + r + 1,
            y1: y + r + 1,
        }
    }
}

/// Where a label went, and whether it is away from its point (then a leader line joins them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Placed {
    /// The label's box.
    pub rect: Rect,
    /// True when the label is not beside its point.
    pub away: bool,
}

/// A line from one point to another, in pixels.
pub type Segment = ((i32, i32), (i32, i32));

/// The gap kept between two labels, and between a label and a marker, in pixels.
const GAP: i32 = 2;

/// Places label `i` (of size `sizes[i]`) for `markers[i]` inside `area`, the widest labels
/// first (they have the fewest places to go): at the first of eight places around the point
/// (right above first, as a reader looks for it) that keeps its distance from every marker and
/// every label placed before and crosses none of `lines` (the plot's lines, as segments);
/// failing those, at the first that only keeps its distance; failing those, at the free place
/// of the area nearest to the point; failing that, right above.
#[must_use]
pub fn place_labels(
    markers: &[Marker],
    sizes: &[(i32, i32)],
    lines: &[Segment],
    area: Rect,
) -> Vec<Placed> {
    let mut order: Vec<usize> = (0..markers.len().min(sizes.len())).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(sizes[i].0));
    let mut placed: Vec<Option<Placed>> = vec![None; order.len()];
    for i in order {
        let (marker, (w, h)) = (markers[i], sizes[i]);
        let taken: Vec<Rect> = placed.iter().flatten().map(|p| p.rect).collect();
        let free = |rect: &Rect| {
            rect.inside(&area)
                && markers.iter().all(|m| !rect.near(&m.rect(), GAP))
                && taken.iter().all(|t| !rect.near(t, GAP))
        };
        let clear = |rect: &Rect| lines.iter().all(|&(a, b)| !rect.crosses(a, b));
        let ((x, y), r) = (marker.at, marker.radius);
        let (right, left) = (x + r + GAP + 1, x - r - GAP - 1 - w);
        let (above, below) = (y - r - GAP - h, y + r + GAP + 1);
        let beside = [
            (right, above),
            (right, y - h / 2),
            (right, below),
            (x - w / 2, above),
            (x - w / 2, below),
            (left, above),
            (left, y - h / 2),
            (left, below),
        ]
        .map(|(bx, by)| Rect::at(bx, by, (w, h)));
        let near = beside
            .iter()
            .find(|rect| free(rect) && clear(rect))
            .or_else(|| beside.iter().find(|rect| free(rect)));
        let chosen = near.map(|&rect| Placed { rect, away: false }).or_else(|| {
            let mut best: Option<(f64, Rect)> = None;
            for by in (area.y0..=area.y1 - h).step_by(3) {
                for bx in (area.x0..=area.x1 - w).step_by(3) {
                    let rect = Rect::at(bx, by, (w, h));
                    let d = rect.distance(marker.at);
                    if best.is_none_or(|(b, _)| d < b) && free(&rect) {
                        best = Some((d, rect));
                    }
                }
            }
            best.map(|(_, rect)| Placed { rect, away: true })
        });
        placed[i] = Some(chosen.unwrap_or(Placed {
            rect: beside[0],
            away: false,
        }));
    }
    placed.into_iter().flatten().collect()
}

/// `text` broken at spaces into lines no wider than `width` pixels at font size `size` (a
/// word wider than that on a line of its own).
#[must_use]
pub fn wrap(text: &str, size: f64, width: i32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let longer = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if text_size(&longer, size).0 <= width || line.is_empty() {
            line = longer;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// `text` as it is if it fits in `width` pixels at font size `size`, else its end after
/// `…`, as much of it as fits (the end of a path is the file's name).
#[must_use]
pub fn keep_end(text: &str, size: f64, width: i32) -> String {
    if text_size(text, size).0 <= width {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    (1..=chars.len())
        .map(|skip| format!("…{}", chars[skip..].iter().collect::<String>()))
        .find(|short| text_size(short, size).0 <= width)
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_sizes_by_hand() {
        // "1e-3": four characters at 0.6 × 10 px; "RMSE": four capitals at 0.9 × 10 px.
        assert_eq!(text_size("1e-3", 10.0), (24, 12));
        assert_eq!(text_size("RMSE", 10.0), (36, 12));
        assert_eq!(text_size("", 12.0), (0, 15));
    }

    #[test]
    fn boxes_touch_overlap_and_contain() {
        let a = Rect::at(0, 0, (10, 10));
        assert!(!a.near(&Rect::at(10, 0, (5, 5)), 0), "side by side");
        assert!(a.near(&Rect::at(10, 0, (5, 5)), 1));
        assert!(a.near(&Rect::at(9, 9, (5, 5)), 0));
        assert!(a.inside(&Rect::at(0, 0, (10, 10))));
        assert!(!Rect::at(1, 0, (10, 10)).inside(&a));
        assert_eq!(a.nearest((20, 5)), (10, 5));
    }

    #[test]
    fn decades_from_lo_to_hi() {
        let (bold, light) = decade_ticks(2.5e-4, 1.6e-2);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        assert!(bold.len() == 2 && close(bold[0], 1e-3) && close(bold[1], 1e-2));
        // 3…9 × 10⁻⁴ and 2…9 × 10⁻³.
        assert_eq!(light.len(), 7 + 8);
        assert!(close(light[0], 3e-4) && close(light[14], 9e-3));
        assert!(light.iter().all(|&v| (2.5e-4..=1.6e-2).contains(&v)));
        // A range inside one decade has no labelled tick; the plot never asks for one.
        assert!(decade_ticks(2e-3, 8e-3).0.is_empty());
    }

    #[test]
    fn time_steps_are_round_and_few() {
        let (ticks, light, decimals) = time_ticks(52.0);
        assert_eq!(ticks, [0.0, 10.0, 20.0, 30.0, 40.0]);
        assert_eq!(decimals, 0);
        assert_eq!(light[1], 2.0);
        let (ticks, _, decimals) = time_ticks(0.37);
        assert_eq!(ticks.len(), 4, "{ticks:?}");
        assert!((ticks[3] - 0.3).abs() < 1e-12);
        assert_eq!(decimals, 1);
        for hi in [0.013, 0.9, 7.0, 33.0, 1234.0, 98765.0] {
            let (ticks, _, _) = time_ticks(hi);
            assert!(ticks.len() >= 2 && ticks.len() <= 6, "{hi}: {ticks:?}");
            assert!(*ticks.last().unwrap() <= 0.9 * hi);
        }
    }

    #[test]
    fn labels_of_one_spot_spread_out_and_stay_in_the_area() {
        // Ten settings at the same time and error: every label gets its own place.
        let area = Rect::at(0, 0, (300, 250));
        let markers = vec![
            Marker {
                at: (150, 120),
                radius: 4
            };
            10
        ];
        let sizes: Vec<(i32, i32)> = (0..10)
            .map(|i| text_size(&"8".repeat(i + 1), 12.0))
            .collect();
        let placed = place_labels(&markers, &sizes, &[], area);
        for (i, a) in placed.iter().enumerate() {
            assert!(a.rect.inside(&area), "{a:?}");
            assert!(!a.rect.near(&markers[0].rect(), 1), "{a:?}");
            for b in &placed[i + 1..] {
                assert!(!a.rect.near(&b.rect, 1), "{a:?} {b:?}");
            }
        }
        assert!(placed.iter().any(|p| p.away));
        // The widest (the last) goes first, right above its point, clear of the marker.
        assert!(!placed[9].away);
        assert_eq!(placed[9].rect.x0, 150 + 4 + GAP + 1);
        assert!(placed[9].rect.y1 <= 120 - 4 - GAP);
    }

    #[test]
    fn a_label_at_the_right_edge_goes_left() {
        let area = Rect::at(0, 0, (200, 100));
        let markers = [Marker {
            at: (195, 50),
            radius: 4,
        }];
        let placed = place_labels(&markers, &[text_size("adaptive(0.02, 2)", 12.0)], &[], area);
        assert!(placed[0].rect.inside(&area) && placed[0].rect.x1 < 195);
    }

    #[test]
    fn a_label_keeps_off_the_lines_when_it_can() {
        let area = Rect::at(0, 0, (200, 200));
        let markers = [Marker {
            at: (100, 100),
            radius: 4,
        }];
        let size = [text_size("0.01", 12.0)];
        // A line rising to the right through where the label would go first.
        let line = [((100, 100), (200, 0))];
        let placed = place_labels(&markers, &size, &line, area);
        assert!(!placed[0].rect.crosses(line[0].0, line[0].1), "{placed:?}");
        assert!(!placed[0].away);
        let first = place_labels(&markers, &size, &[], area);
        assert!(first[0].rect.crosses(line[0].0, line[0].1));
    }

    #[test]
    fn segments_cross_boxes_or_pass_them() {
        let r = Rect::at(10, 10, (10, 10));
        assert!(r.crosses((0, 15), (30, 15)), "straight through");
        assert!(r.crosses((12, 12), (14, 14)), "inside");
        assert!(!r.crosses((0, 0), (30, 5)), "above");
        assert!(!r.crosses((0, 30), (30, 25)), "below");
        assert!(r.crosses((0, 0), (30, 30)), "diagonal");
        assert!(!r.crosses((0, 15), (15, 0)), "past the corner");
        assert!(r.crosses((0, 25), (25, 0)), "across the corner");
    }

    #[test]
    fn lines_wrap_and_titles_keep_their_end() {
        let lines = wrap("one two three four five", 10.0, 60);
        assert_eq!(lines, ["one two", "three four", "five"]);
        assert!(lines.iter().all(|l| text_size(l, 10.0).0 <= 60));
        assert_eq!(wrap("unbreakable", 10.0, 6), ["unbreakable"]);
        assert_eq!(keep_end("short", 10.0, 100), "short");
        let kept = keep_end("/a/very/long/path/scene.json", 10.0, 80);
        assert!(
            kept.starts_with('…') && kept.ends_with("scene.json"),
            "{kept}"
        );
        assert!(text_size(&kept, 10.0).0 <= 80);
    }
}
