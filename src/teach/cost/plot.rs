//! The plot `cost.svg`: error against cost, one row of panels per axis, drawn with
//! plotters' SVG backend. The row's three panels put the same settings at three costs:
//! their median trace time (with the interval that holds the median with 95% confidence
//! as an error bar), the rays they trace per pixel and the intersection tests they make
//! per pixel (counted, the same on every machine). Each panel's Pareto front is a line, the
//! cheapest setting within 1/255 is ringed, and each setting's label is placed by
//! [`super::layout`] where it covers no other text, point or line.

use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::ground::error::{Error, Result};

use super::axes::Axis;
use super::layout::{decade_ticks, keep_end, place_labels, text_size, time_ticks, wrap};
use super::layout::{Marker, Rect, Segment, TEXT_TOP};
use super::metrics::{pareto_front, ONE_STEP};
use super::report::{CostReport, Measurement};

/// RMSE below this (including 0, identical) is drawn on the bottom edge.
const FLOOR: f64 = 1e-7;

/// The picture's width, the title's height, each row's height and the notes' height, in
/// pixels.
const WIDTH: u32 = 1200;
const TITLE: u32 = 40;
const ROW: u32 = 250;
const NOTES: u32 = 190;

/// The picture's size: the title, a row per axis, the notes.
const SIZE: (u32, u32) = (WIDTH, TITLE + ROW * Axis::ALL.len() as u32 + NOTES);

/// Font sizes as plotters takes them: the title, the notes and the settings' labels.
const TITLE_FONT: u32 = 18;
const NOTE_FONT: u32 = 13;
const LABEL_FONT: u32 = 12;

/// The size a font is drawn at: plotters' SVG backend writes each size divided by 1.24.
fn drawn(size: u32) -> f64 {
    f64::from(size) / 1.24
}

/// How far below its box's top a text of this size is drawn from (see [`TEXT_TOP`]).
fn top_gap(size: u32) -> i32 {
    (TEXT_TOP * drawn(size)).ceil() as i32
}

/// The radius of a setting's point and of the ring around the cheapest, in pixels; half
/// the height of an error bar's end.
const POINT: i32 = 4;
const RING: i32 = 9;
const CAP: i32 = 5;

/// What a panel puts along x.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cost {
    /// The median trace time, in ms, with its interval as an error bar.
    Time,
    /// Rays of every kind per pixel.
    Rays,
    /// Intersection tests per pixel.
    Tests,
}

impl Cost {
    /// The three, in the order of a row's panels.
    pub const ALL: [Cost; 3] = [Cost::Time, Cost::Rays, Cost::Tests];

    /// The panel's caption after the axis's name, and the x axis's description.
    fn words(self) -> (&'static str, &'static str) {
        match self {
            Cost::Time => ("time", "trace time (ms): median, bar: its 95% interval"),
            Cost::Rays => ("rays", "rays per pixel"),
            Cost::Tests => ("tests", "intersection tests per pixel"),
        }
    }
}

/// Where a setting goes on a panel of `cost`: its cost along x (the median in ms for
/// time), its RMSE (at least 1e-7) along y, and for time the interval's ends (ms).
#[must_use]
pub fn panel_point(m: &Measurement, cost: Cost) -> ((f64, f64), Option<(f64, f64)>) {
    let y = m.error.rmse.max(FLOOR);
    match cost {
        Cost::Time => (
            (m.trace_s.median * 1e3, y),
            Some((m.trace_s.interval[0] * 1e3, m.trace_s.interval[1] * 1e3)),
        ),
        Cost::Rays => ((m.rays_per_pixel, y), None),
        Cost::Tests => ((m.tests_per_pixel, y), None),
    }
}

/// What the notes under the panels say, with the report's threads and runs.
fn notes(report: &CostReport) -> [String; 3] {
    let plan = &report.runs;
    let runs = if plan.least >= plan.most {
        format!("each setting ran {} time(s)", plan.most)
    } else {
        format!(
            "each setting ran until the bar was within ±{:.0}% of the median or {} runs",
            100.0 * plan.spread,
            plan.most
        )
    };
    [
        format!(
            "Each row sweeps one axis from the scene's own settings; y: RMSE against the \
             reference (log scale). Left: median trace time ({}, {} thread(s)), the bar the \
             interval that holds the median with 95% confidence (the settings' runs \
             interleaved; {runs}). Middle and right: rays and intersection tests per pixel, \
             counted: the same on every machine, so a setting that traces more rays never \
             sits further left there.",
            report.clock.name(),
            report.threads
        ),
        "Red points and line: the panel's Pareto front (no other setting is both cheaper by \
         the panel's measure and closer to the reference); blue: dominated. On the time \
         panels the front moves with the timing noise; on the rays and tests panels it does \
         not."
            .to_string(),
        "Ringed: the cheapest setting within 1/255 (of those with at most 1% of the pixels \
         off by more than 1/255, the fewest rays, then tests, then time). Green line: RMSE = 1/255. An RMSE below 1e-7 \
         (or 0, identical) is drawn at 1e-7."
            .to_string(),
    ]
}

/// The SVG plot: error (RMSE, log scale) against time, rays and tests per pixel, a row of
/// three panels per axis, the Pareto fronts drawn as lines and the cheapest setting
/// within 1/255 ringed.
///
/// # Errors
/// [`Error::Write`] if plotting fails.
pub fn plot_svg(report: &CostReport) -> Result<String> {
    let mut svg = String::new();
    draw(report, &mut svg).map_err(|e| Error::Write {
        path: "cost.svg".into(),
        message: format!("cannot draw the plot: {e}"),
    })?;
    Ok(svg)
}

/// A drawing failure, as text.
type Drawn = std::result::Result<(), String>;

/// A plotting error, as the text of a [`Drawn`] failure.
fn text(e: &dyn std::fmt::Display) -> String {
    e.to_string()
}

fn draw(report: &CostReport, svg: &mut String) -> Drawn {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| text(&e))?;
    let (title, body) = root.split_vertically(TITLE);
    let (rows, note) = body.split_vertically(ROW * Axis::ALL.len() as u32);
    let rest = format!(
        " ({}×{}), times on {} thread(s)",
        report.image[0], report.image[1], report.threads
    );
    let prefix = "Error against cost: ";
    let room = SIZE.0 as i32 - 24 - text_size(&format!("{prefix}{rest}"), drawn(TITLE_FONT)).0;
    let scene = keep_end(&report.scene, drawn(TITLE_FONT), room);
    title
        .draw(&Text::new(
            format!("{prefix}{scene}{rest}"),
            (12, 12),
            ("sans-serif", TITLE_FONT),
        ))
        .map_err(|e| text(&e))?;
    let panels = rows.split_evenly((Axis::ALL.len(), Cost::ALL.len()));
    let cells = Axis::ALL
        .into_iter()
        .flat_map(|axis| Cost::ALL.map(|cost| (axis, cost)));
    for (panel, (axis, cost)) in panels.iter().zip(cells) {
        draw_panel(&root, panel, report, axis, cost)?;
    }
    let width = WIDTH as i32 - 2 * 20;
    let mut y = 8;
    for paragraph in notes(report) {
        for line in wrap(&paragraph, drawn(NOTE_FONT), width) {
            note.draw(&Text::new(line, (20, y), ("sans-serif", NOTE_FONT)))
                .map_err(|e| text(&e))?;
            y += 20;
        }
        y += 6;
    }
    root.present().map_err(|e| text(&e))
}

/// One panel's chart: a cost from 0 along x, RMSE on a log scale along y.
type PanelChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<TimeAxis, WithKeyPoints<LogCoord<f64>>>>;

/// One axis's panel at one cost: its settings at their cost and RMSE (with their
/// intervals for time), the 1/255 line, the front, the labels.
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    report: &CostReport,
    axis: Axis,
    cost: Cost,
) -> Drawn {
    let rows = report.rows(axis);
    if rows.is_empty() {
        return Ok(());
    }
    let placed: Vec<_> = rows.iter().map(|m| panel_point(m, cost)).collect();
    let points: Vec<(f64, f64)> = placed.iter().map(|p| p.0).collect();
    let bars: Vec<(f64, f64, f64)> = placed
        .iter()
        .filter_map(|(p, bar)| bar.map(|(lo, hi)| (lo, hi, p.1)))
        .collect();
    let x_max = points
        .iter()
        .map(|p| p.0)
        .chain(bars.iter().map(|b| b.1))
        .fold(0.0, f64::max)
        * 1.3
        + 1e-3;
    let mut chart = panel_chart(panel, axis, cost, &points, x_max)?;
    let lines = draw_points(root, &mut chart, &rows, &points, &bars, x_max)?;
    draw_labels(root, &chart, &rows, &points, &lines)
}

/// The chart of `axis`'s panel at `cost`, its axes and grid drawn: the cost from 0 to
/// `x_max`, and RMSE from a quarter of the lowest of `points` (or of 1/255) to four times
/// the highest.
fn panel_chart<'a, DB: DrawingBackend>(
    panel: &'a DrawingArea<DB, plotters::coord::Shift>,
    axis: Axis,
    cost: Cost,
    points: &[(f64, f64)],
    x_max: f64,
) -> std::result::Result<PanelChart<'a, DB>, String> {
    let y_max = points.iter().map(|p| p.1).fold(ONE_STEP, f64::max) * 4.0;
    let y_min = (points.iter().map(|p| p.1).fold(ONE_STEP, f64::min) / 4.0).max(FLOOR / 2.0);
    // Labelled ticks at whole decades only: the range always holds 1e-3 and 1e-2 (it
    // reaches a quarter and four times 1/255), and at most eight decades (1e-7 to 1).
    let (decades, minor) = decade_ticks(y_min, y_max);
    let (ticks, light_ticks, decimals) = time_ticks(x_max);
    let (caption, x_desc) = cost.words();
    let mut chart = ChartBuilder::on(panel)
        .caption(format!("{}: {caption}", axis.name()), ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(
            TimeAxis {
                linear: (0.0..x_max).into(),
                ticks,
                light: light_ticks,
            },
            (y_min..y_max)
                .log_scale()
                .with_key_points(decades)
                .with_light_points(minor),
        )
        .map_err(|e| text(&e))?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| format!("{x:.decimals$}"))
        .x_desc(x_desc)
        .y_desc("RMSE")
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()
        .map_err(|e| text(&e))?;
    Ok(chart)
}

/// The 1/255 line, the Pareto front of `points`, the error `bars` (`(low, high, y)`), each
/// point (blue off the front, then red on it) and a ring around the cheapest setting's; the
/// lines drawn, in the root's pixels, for the labels to keep off.
fn draw_points<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &mut PanelChart<'_, DB>,
    rows: &[&Measurement],
    points: &[(f64, f64)],
    bars: &[(f64, f64, f64)],
    x_max: f64,
) -> std::result::Result<Vec<Segment>, String> {
    chart
        .draw_series(LineSeries::new(
            [(0.0, ONE_STEP), (x_max, ONE_STEP)],
            ShapeStyle::from(&RGBColor(0, 150, 60)).stroke_width(2),
        ))
        .map_err(|e| text(&e))?;
    let front: Vec<(f64, f64)> = pareto_front(points)
        .into_iter()
        .map(|i| points[i])
        .collect();
    chart
        .draw_series(LineSeries::new(
            front.clone(),
            ShapeStyle::from(&RED).stroke_width(2),
        ))
        .map_err(|e| text(&e))?;
    let mut lines: Vec<Segment> = front
        .windows(2)
        .map(|w| (chart.backend_coord(&w[0]), chart.backend_coord(&w[1])))
        .collect();
    lines.push((
        chart.backend_coord(&(0.0, ONE_STEP)),
        chart.backend_coord(&(x_max, ONE_STEP)),
    ));
    let bar_style = ShapeStyle::from(&RGBColor(40, 40, 40)).stroke_width(2);
    for &(low, high, y) in bars {
        let (a, b) = (
            chart.backend_coord(&(low, y)),
            chart.backend_coord(&(high, y)),
        );
        for path in [
            vec![a, b],
            vec![(a.0, a.1 - CAP), (a.0, a.1 + CAP)],
            vec![(b.0, b.1 - CAP), (b.0, b.1 + CAP)],
        ] {
            root.draw(&PathElement::new(path, bar_style))
                .map_err(|e| text(&e))?;
        }
        lines.push((a, b));
        lines.push(((a.0, a.1 - CAP), (a.0, a.1 + CAP)));
        lines.push(((b.0, b.1 - CAP), (b.0, b.1 + CAP)));
    }
    // The front's points last, on top of a dominated twin at the same place (a setting that
    // costs exactly as much, a hair less accurate).
    for on_front in [false, true] {
        let color = if on_front { RED } else { BLUE };
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| front.contains(p) == on_front)
                    .map(|&p| Circle::new(p, POINT, color.filled())),
            )
            .map_err(|e| text(&e))?;
    }
    chart
        .draw_series(
            rows.iter()
                .zip(points)
                .filter(|(m, _)| m.cheapest)
                .map(|(_, &p)| Circle::new(p, RING, ShapeStyle::from(&BLACK).stroke_width(2))),
        )
        .map_err(|e| text(&e))?;
    Ok(lines)
}

/// Each setting's label, in the root's pixels inside the plotting area, where
/// [`place_labels`] finds it covers no point, no other label and none of `lines`; a grey
/// line joins a label placed away to its point.
fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &PanelChart<'_, DB>,
    rows: &[&Measurement],
    points: &[(f64, f64)],
    lines: &[Segment],
) -> Drawn {
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let area = Rect {
        x0: xs.start + 2,
        y0: ys.start + 2,
        x1: xs.end - 2,
        y1: ys.end - 2,
    };
    // A point under the ring keeps its label off the ring too, whichever of two settings
    // of equal cost the ring is on: on the rays and tests panels, where such twins sit at
    // one place, the labels then do not depend on which of them ran faster.
    let at: Vec<(i32, i32)> = points.iter().map(|p| chart.backend_coord(p)).collect();
    let ringed: Vec<(i32, i32)> = rows
        .iter()
        .zip(&at)
        .filter(|(m, _)| m.cheapest)
        .map(|(_, &a)| a)
        .collect();
    let under_ring = |a: (i32, i32)| {
        ringed
            .iter()
            .any(|r| (r.0 - a.0).abs() <= RING && (r.1 - a.1).abs() <= RING)
    };
    let markers: Vec<Marker> = at
        .iter()
        .map(|&a| Marker {
            at: a,
            radius: if under_ring(a) { RING + 1 } else { POINT },
        })
        .collect();
    let sizes: Vec<(i32, i32)> = rows
        .iter()
        .map(|m| text_size(&m.setting.label, drawn(LABEL_FONT)))
        .collect();
    let placed = place_labels(&markers, &sizes, lines, area);
    for ((m, marker), label) in rows.iter().zip(&markers).zip(&placed) {
        if label.away {
            let end = label.rect.nearest(marker.at);
            root.draw(&PathElement::new(
                vec![marker.at, end],
                ShapeStyle::from(&RGBColor(120, 120, 120)).stroke_width(1),
            ))
            .map_err(|e| text(&e))?;
        }
        root.draw(&Text::new(
            m.setting.label.clone(),
            (label.rect.x0, label.rect.y0 + top_gap(LABEL_FONT)),
            ("sans-serif", LABEL_FONT),
        ))
        .map_err(|e| text(&e))?;
    }
    Ok(())
}

/// A cost axis (time, rays or tests): linear from 0, its ticks where [`time_ticks`] puts
/// them.
struct TimeAxis {
    linear: RangedCoordf64,
    ticks: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for TimeAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.linear.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.linear.range()
    }
}
