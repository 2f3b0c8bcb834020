//! `whitted accel`: the same scenes rendered with each search for hits, side by side: how
//! many objects each ray tests, how many nodes it visits, and how long it all takes, as a
//! table and as a plot against the number of objects (lesson 12).
//!
//! The picture is the same with every accelerator ([`super`]); what changes is the work.
//! The lecture's loop tests every object for every ray, so its tests per ray grow as the
//! number of objects `N`; the bounding spheres test about `√N` spheres plus the objects of
//! the groups met; the BVH about `log N` boxes plus a few objects.

#[cfg(feature = "cli")]
use plotters::prelude::*;
use serde::Serialize;

use crate::ground::error::Result;
use crate::record::stats::Stats;
use crate::scene::Scene;
use crate::search::{AccelChoice, BuildInfo};
use crate::tracer::render::{render, RenderOptions};
use crate::tracer::Tracer;

/// One scene rendered with one accelerator.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The scene file.
    pub scene: String,
    /// Its objects.
    pub objects: usize,
    /// The accelerator and what building it made and cost.
    pub build: BuildInfo,
    /// Rays traced, all kinds.
    pub rays: u64,
    /// Ray-object intersection tests.
    pub tests: u64,
    /// Accelerator nodes visited.
    pub nodes: u64,
    /// The fastest of the runs' trace times, in seconds (the build not included).
    pub trace_s: f64,
}

impl Row {
    /// Intersection tests per ray.
    #[must_use]
    pub fn tests_per_ray(&self) -> f64 {
        self.tests as f64 / self.rays.max(1) as f64
    }

    /// Nodes visited per ray.
    #[must_use]
    pub fn nodes_per_ray(&self) -> f64 {
        self.nodes as f64 / self.rays.max(1) as f64
    }
}

/// Every scene with every accelerator asked for.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Image size traced, `[width, height]`.
    pub image: [u32; 2],
    /// Worker threads.
    pub threads: usize,
    /// Runs per render (the fastest is kept).
    pub runs: u32,
    /// Scene by scene, accelerator by accelerator.
    pub rows: Vec<Row>,
}

/// Renders each scene with each accelerator, `runs` times on `threads` threads, and keeps
/// the counts and the fastest time. (Every render of a scene gives the same picture:
/// `tests/accel.rs` checks it.)
///
/// # Errors
/// [`Error::Usage`](crate::Error::Usage) if the thread pool cannot be built.
pub fn compare(
    scenes: &[(String, Scene)],
    accels: &[AccelChoice],
    runs: u32,
    threads: usize,
) -> Result<Comparison> {
    let options = RenderOptions {
        threads: Some(threads),
        progress: false,
    };
    let mut rows = Vec::new();
    let mut image = [0, 0];
    for (name, scene) in scenes {
        image = [scene.camera.width, scene.camera.height];
        for &accel in accels {
            let tracer = Tracer::new(scene).with_accel(accel);
            let build = tracer.build(&mut |_, _| {});
            let (_, stats) = render::<Stats>(&tracer, options)?;
            let mut best = f64::INFINITY;
            for _ in 0..runs {
                let started = std::time::Instant::now();
                let _ = render::<crate::record::recorder::NoRecorder>(&tracer, options)?;
                best = best.min(started.elapsed().as_secs_f64());
            }
            rows.push(Row {
                scene: name.clone(),
                objects: scene.objects.len(),
                build,
                rays: stats.rays.total(),
                tests: stats.intersection_tests,
                nodes: stats.nodes_visited,
                trace_s: best,
            });
        }
    }
    Ok(Comparison {
        image,
        threads,
        runs,
        rows,
    })
}

/// The comparison as a table, one line per scene and accelerator.
#[must_use]
pub fn table(c: &Comparison) -> String {
    let mut out = format!(
        "{}×{} pixels, {} thread(s), fastest of {} run(s)\n\n",
        c.image[0], c.image[1], c.threads, c.runs
    );
    out.push_str("scene                          objects  accel      rays  tests/ray  nodes/ray  build ms  trace ms\n");
    for r in &c.rows {
        out.push_str(&format!(
            "{:<30} {:>7}  {:<7} {:>8} {:>10.1} {:>10.1} {:>9.2} {:>9.1}\n",
            r.scene,
            r.objects,
            r.build.accel.name(),
            r.rays,
            r.tests_per_ray(),
            r.nodes_per_ray(),
            r.build.seconds * 1e3,
            r.trace_s * 1e3
        ));
    }
    out
}

#[cfg(feature = "cli")]
/// The picture's size in pixels.
const SIZE: (u32, u32) = (1100, 460);

#[cfg(feature = "cli")]
fn color(accel: AccelChoice) -> RGBColor {
    match accel {
        AccelChoice::None => RGBColor(200, 40, 40),
        AccelChoice::Spheres => RGBColor(230, 150, 0),
        AccelChoice::Bvh => RGBColor(30, 90, 200),
    }
}

#[cfg(feature = "cli")]
/// The plot: tests per ray and trace time against the number of objects, both on log
/// scales, a line per accelerator. Without `times`, the second panel is the nodes visited
/// per ray instead: then every number in it is a count, and the plot is the same on every
/// machine (lesson 12's figure is checked that way).
///
/// # Errors
/// [`Error::Write`](crate::Error::Write) if plotting fails.
pub fn plot_svg(c: &Comparison, times: bool) -> Result<String> {
    let mut svg = String::new();
    draw(c, times, &mut svg).map_err(|e| crate::ground::error::Error::Write {
        path: "accel.svg".into(),
        message: format!("cannot draw the plot: {e}"),
    })?;
    Ok(svg)
}

#[cfg(feature = "cli")]
/// What a panel plots of each row.
type Value = fn(&Row) -> f64;

#[cfg(feature = "cli")]
/// A plotting error, as text.
fn text(e: &dyn std::fmt::Display) -> String {
    e.to_string()
}

#[cfg(feature = "cli")]
fn draw(c: &Comparison, times: bool, svg: &mut String) -> std::result::Result<(), String> {
    let root = SVGBackend::with_string(svg, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| text(&e))?;
    let (title, body) = root.split_vertically(36);
    title
        .draw(&Text::new(
            format!(
                "Work against the number of objects: {}×{} pixels, {} thread(s)",
                c.image[0], c.image[1], c.threads
            ),
            (12, 10),
            ("sans-serif", 18),
        ))
        .map_err(|e| text(&e))?;
    let (left, right) = body.split_horizontally(SIZE.0 / 2);
    let second: (&str, Value) = if times {
        ("trace time, ms", |r: &Row| r.trace_s * 1e3)
    } else {
        (
            "nodes visited per ray (boxes or spheres)",
            Row::nodes_per_ray,
        )
    };
    let panels: [(&str, Value, _); 2] = [
        ("intersection tests per ray", Row::tests_per_ray, left),
        (second.0, second.1, right),
    ];
    for (label, value, panel) in panels {
        draw_panel(c, &panel, label, value)?;
    }
    root.present().map_err(|e| text(&e))
}

#[cfg(feature = "cli")]
/// How many objects a row's scene has, as the x axis counts them (at least 1, for the log
/// scale).
fn objects(r: &Row) -> f64 {
    r.objects.max(1) as f64
}

#[cfg(feature = "cli")]
/// One panel, `label`: each row's `value` against its number of objects, both on log
/// scales, a line per accelerator and their legend.
fn draw_panel<DB: DrawingBackend>(
    c: &Comparison,
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    label: &str,
    value: Value,
) -> std::result::Result<(), String> {
    let x_min = c
        .rows
        .iter()
        .map(objects)
        .fold(f64::INFINITY, f64::min)
        .min(1e9)
        / 2.0;
    let x_max = c.rows.iter().map(objects).fold(1.0, f64::max) * 2.0;
    let y_min = c
        .rows
        .iter()
        .map(value)
        .filter(|&v| v > 0.0)
        .fold(f64::INFINITY, f64::min)
        .clamp(1e-3, 1.0)
        / 2.0;
    let y_max = c.rows.iter().map(value).fold(1.0, f64::max) * 2.0;
    let mut chart = ChartBuilder::on(panel)
        .caption(label, ("sans-serif", 16))
        .margin(14)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d((x_min..x_max).log_scale(), (y_min..y_max).log_scale())
        .map_err(|e| text(&e))?;
    chart
        .configure_mesh()
        // A log axis spanning less than two decades gets a light line per unit: too
        // dense to read through, so only the labelled lines are drawn.
        .light_line_style(TRANSPARENT)
        .x_desc("objects")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&|y| format!("{y}"))
        .draw()
        .map_err(|e| text(&e))?;
    for accel in AccelChoice::ALL {
        draw_line(&mut chart, c, accel, value)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| text(&e))
}

#[cfg(feature = "cli")]
/// The line and points of `accel`'s rows (those with a `value` to put on a log scale), and
/// its entry in the legend.
fn draw_line<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<LogCoord<f64>, LogCoord<f64>>>,
    c: &Comparison,
    accel: AccelChoice,
    value: Value,
) -> std::result::Result<(), String> {
    let points: Vec<(f64, f64)> = c
        .rows
        .iter()
        .filter(|r| r.build.accel == accel && value(r) > 0.0)
        .map(|r| (objects(r), value(r)))
        .collect();
    if points.is_empty() {
        return Ok(());
    }
    let style = color(accel);
    chart
        .draw_series(LineSeries::new(points.clone(), style.stroke_width(2)))
        .map_err(|e| text(&e))?
        .label(format!("--accel {}", accel.name()))
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], style.stroke_width(2)));
    chart
        .draw_series(points.iter().map(|&p| Circle::new(p, 4, style.filled())))
        .map_err(|e| text(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_scene_with_each_search_and_the_plot() {
        let scenes: Vec<(String, Scene)> = [40, 200]
            .into_iter()
            .map(|n| (format!("{n}"), crate::search::testing::scattered(n, 8)))
            .collect();
        let c = compare(&scenes, &AccelChoice::ALL, 1, 1).unwrap();
        assert_eq!(c.rows.len(), 6);
        for pair in c.rows.chunks(3) {
            // Same scene, same rays, whichever search.
            assert!(pair
                .iter()
                .all(|r| r.rays == pair[0].rays && r.objects == pair[0].objects));
            let [list, spheres, bvh] = [&pair[0], &pair[1], &pair[2]];
            assert_eq!(list.nodes, 0);
            assert!(list.tests_per_ray() <= list.objects as f64);
            assert!(bvh.tests_per_ray() < spheres.tests_per_ray());
            assert!(spheres.tests_per_ray() < list.tests_per_ray());
        }
        let text = table(&c);
        assert_eq!(text.lines().count(), 3 + 6);
        for times in [true, false] {
            let svg = plot_svg(&c, times).unwrap();
            let doc = roxmltree::Document::parse(&svg).unwrap();
            let texts: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
            for label in ["--accel none", "--accel spheres", "--accel bvh", "objects"] {
                assert!(texts.iter().any(|t| t.contains(label)), "{label}");
            }
            let panel = if times { "trace time" } else { "nodes visited" };
            assert!(texts.iter().any(|t| t.contains(panel)), "{panel}");
        }
        // Counts only: the same plot from a second comparison, whatever its times.
        let again = compare(&scenes, &AccelChoice::ALL, 1, 2).unwrap();
        let again = Comparison {
            threads: 1,
            ..again
        };
        assert_eq!(
            plot_svg(&again, false).unwrap(),
            plot_svg(&c, false).unwrap()
        );
    }
}
