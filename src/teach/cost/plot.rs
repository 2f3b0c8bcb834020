//! The plot `cost.svg`: error against trace time, one panel per axis, drawn with plotters'
//! SVG backend; the Pareto front as a line, the cheapest setting within 1/255 ringed, each
//! setting's label placed by [`super::layout`] where it covers no other text or point.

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

/// The picture's size in pixels.
const SIZE: (u32, u32) = (1200, 760);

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

/// The radius of a setting's point and of the ring around the cheapest, in pixels.
const POINT: i32 = 4;
const RING: i32 = 9;

/// What the sixth panel says.
const NOTE: [&str; 4] = [
    "Each panel sweeps one axis from the scene's own settings. x: median trace time; \
     y: RMSE against the reference (log scale).",
    "Red points and line: the Pareto front (no other setting is both faster and closer to \
     the reference); blue: dominated.",
    "Ringed: the cheapest setting within 1/255 (at most 1% of the pixels off by more than \
     1/255). Green line: RMSE = 1/255.",
    "An RMSE below 1e-7 (or 0, identical) is drawn at 1e-7.",
];

/// The SVG plot: error (RMSE, log scale) against trace time, one panel per axis, the Pareto
/// front drawn as a line and the cheapest setting within 1/255 ringed.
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
    let (title, body) = root.split_vertically(40);
    let rest = format!(
        " ({}×{}), median of {} run(s)",
        report.image[0], report.image[1], report.repeat
    );
    let prefix = "Error against time: ";
    let room = SIZE.0 as i32 - 24 - text_size(&format!("{prefix}{rest}"), drawn(TITLE_FONT)).0;
    let scene = keep_end(&report.scene, drawn(TITLE_FONT), room);
    title
        .draw(&Text::new(
            format!("{prefix}{scene}{rest}"),
            (12, 12),
            ("sans-serif", TITLE_FONT),
        ))
        .map_err(|e| text(&e))?;
    let panels = body.split_evenly((2, 3));
    // The accel axis changes the time, never the error: its settings are the table's.
    let plotted = Axis::ALL.into_iter().filter(|&a| a != Axis::Accel);
    for (panel, axis) in panels.iter().zip(plotted) {
        draw_panel(&root, panel, report, axis)?;
    }
    // The sixth panel explains the plot.
    if let Some(note) = panels.get(5) {
        let width = note.dim_in_pixel().0 as i32 - 2 * 20;
        let mut y = 40;
        for paragraph in NOTE {
            for line in wrap(paragraph, drawn(NOTE_FONT), width) {
                note.draw(&Text::new(line, (20, y), ("sans-serif", NOTE_FONT)))
                    .map_err(|e| text(&e))?;
                y += 20;
            }
            y += 8;
        }
    }
    root.present().map_err(|e| text(&e))
}

/// One panel's chart: trace time from 0 along x, RMSE on a log scale along y.
type PanelChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<TimeAxis, WithKeyPoints<LogCoord<f64>>>>;

/// One axis's panel: its settings at their time and RMSE, the 1/255 line, the front, the
/// labels.
fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    report: &CostReport,
    axis: Axis,
) -> Drawn {
    let rows = report.rows(axis);
    if rows.is_empty() {
        return Ok(());
    }
    let points: Vec<(f64, f64)> = rows
        .iter()
        .map(|m| (m.trace_s.median * 1e3, m.error.rmse.max(FLOOR)))
        .collect();
    let x_max = points.iter().map(|p| p.0).fold(0.0, f64::max) * 1.3 + 1e-3;
    let mut chart = panel_chart(panel, axis, &points, x_max)?;
    let front = draw_points(&mut chart, &rows, &points, x_max)?;
    draw_labels(root, &chart, &rows, &points, &front, x_max)
}

/// The chart of `axis`'s panel, its axes and grid drawn: time from 0 to `x_max`, and
/// RMSE from a quarter of the lowest of `points` (or of 1/255) to four times the highest.
fn panel_chart<'a, DB: DrawingBackend>(
    panel: &'a DrawingArea<DB, plotters::coord::Shift>,
    axis: Axis,
    points: &[(f64, f64)],
    x_max: f64,
) -> std::result::Result<PanelChart<'a, DB>, String> {
    let y_max = points.iter().map(|p| p.1).fold(ONE_STEP, f64::max) * 4.0;
    let y_min = (points.iter().map(|p| p.1).fold(ONE_STEP, f64::min) / 4.0).max(FLOOR / 2.0);
    // Labelled ticks at whole decades only: the range always holds 1e-3 and 1e-2 (it
    // reaches a quarter and four times 1/255), and at most eight decades (1e-7 to 1).
    let (decades, minor) = decade_ticks(y_min, y_max);
    let (times, light_times, decimals) = time_ticks(x_max);
    let mut chart = ChartBuilder::on(panel)
        .caption(axis.name(), ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(
            TimeAxis {
                linear: (0.0..x_max).into(),
                ticks: times,
                light: light_times,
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
        .x_desc("trace time (ms)")
        .y_desc("RMSE")
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .draw()
        .map_err(|e| text(&e))?;
    Ok(chart)
}

/// The 1/255 line, the Pareto front of `points`, each point (red on the front, blue off
/// it) and a ring around the cheapest setting's; the front, for the labels to keep off.
fn draw_points<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    rows: &[&Measurement],
    points: &[(f64, f64)],
    x_max: f64,
) -> std::result::Result<Vec<(f64, f64)>, String> {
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
    chart
        .draw_series(points.iter().map(|&p| {
            let color = if front.contains(&p) { RED } else { BLUE };
            Circle::new(p, POINT, color.filled())
        }))
        .map_err(|e| text(&e))?;
    chart
        .draw_series(
            rows.iter()
                .zip(points)
                .filter(|(m, _)| m.cheapest)
                .map(|(_, &p)| Circle::new(p, RING, ShapeStyle::from(&BLACK).stroke_width(2))),
        )
        .map_err(|e| text(&e))?;
    Ok(front)
}

/// Each setting's label, in the root's pixels inside the plotting area, where
/// [`place_labels`] finds it covers no point, no other label, neither the `front` nor the
/// 1/255 line; a grey line joins a label placed away to its point.
fn draw_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    chart: &PanelChart<'_, DB>,
    rows: &[&Measurement],
    points: &[(f64, f64)],
    front: &[(f64, f64)],
    x_max: f64,
) -> Drawn {
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let area = Rect {
        x0: xs.start + 2,
        y0: ys.start + 2,
        x1: xs.end - 2,
        y1: ys.end - 2,
    };
    let markers: Vec<Marker> = rows
        .iter()
        .zip(points)
        .map(|(m, p)| Marker {
            at: chart.backend_coord(p),
            radius: if m.cheapest { RING + 1 } else { POINT },
        })
        .collect();
    let sizes: Vec<(i32, i32)> = rows
        .iter()
        .map(|m| text_size(&m.setting.label, drawn(LABEL_FONT)))
        .collect();
    // The front and the 1/255 line, in the same pixels, for the labels to keep off.
    let mut lines: Vec<Segment> = front
        .windows(2)
        .map(|w| (chart.backend_coord(&w[0]), chart.backend_coord(&w[1])))
        .collect();
    lines.push((
        chart.backend_coord(&(0.0, ONE_STEP)),
        chart.backend_coord(&(x_max, ONE_STEP)),
    ));
    let placed = place_labels(&markers, &sizes, &lines, area);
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

/// The time axis: linear from 0, its ticks where [`time_ticks`] puts them.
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
