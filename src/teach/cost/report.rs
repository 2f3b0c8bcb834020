//! The report: what each setting cost and lost ([`Measurement`]), gathered in a
//! [`CostReport`] (which is `cost.json`), and the two ways it is printed as text: the table
//! `whitted cost` shows and `cost.csv`, one row per setting.

use std::fmt::Write as _;

use serde::Serialize;

use crate::record::stats::{RayCounts, ShadowCounts, Terminations};
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::Sampling;

use super::axes::{Axis, RunPlan, Setting, Settings, Timing};
use super::clock::Clock;
use super::metrics::ImageError;

/// What one setting cost and what it lost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measurement {
    /// The setting.
    #[serde(flatten)]
    pub setting: Setting,
    /// Render time alone.
    pub trace_s: Timing,
    /// Load + render + PNG encoding.
    pub whole_s: Timing,
    /// The trace time's spread is at most the plan's (with 95% confidence): false when the
    /// budget of runs ran out first.
    pub spread_within_target: bool,
    /// Rays of every kind, per pixel: the cost that does not depend on the machine.
    pub rays_per_pixel: f64,
    /// Ray-object intersection tests, per pixel.
    pub tests_per_pixel: f64,
    /// Rays by kind.
    pub rays: RayCounts,
    /// Ray-object intersection tests.
    pub intersection_tests: u64,
    /// Branches cut, by reason.
    pub terminated: Terminations,
    /// Shadow-ray outcomes.
    pub shadow_rays: ShadowCounts,
    /// Error against the reference.
    pub error: ImageError,
    /// The largest channel difference from the picture at the scene's own settings.
    pub own_max_difference: f64,
    /// At most 1% of the pixels differ from the reference by more than 1/255.
    pub within_one_step: bool,
    /// The cheapest setting of its axis within 1/255.
    pub cheapest: bool,
}

/// A reference picture: its settings, what it took and traced.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// What the reference is for.
    pub role: &'static str,
    /// Its settings.
    #[serde(flatten)]
    pub settings: Settings,
    /// Time of its one run (with ray counting on).
    pub trace_s: f64,
    /// Rays by kind.
    pub rays: RayCounts,
}

/// The whole report: `cost.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostReport {
    /// [`SCHEMA_VERSION`](super::SCHEMA_VERSION).
    pub schema: u32,
    /// The scene file.
    pub scene: String,
    /// Image size traced.
    pub image: [u32; 2],
    /// `--quick`.
    pub quick: bool,
    /// How many timed runs each setting got.
    pub runs: RunPlan,
    /// Worker threads of the timed runs.
    pub threads: usize,
    /// The clock the timed runs read.
    pub clock: Clock,
    /// The scene's own settings, from which each axis is swept.
    pub base: Settings,
    /// The references: for the samples axis, and at the scene's sampling for the others.
    pub references: Vec<Reference>,
    /// Every setting, axis by axis.
    pub settings: Vec<Measurement>,
    /// The heat maps written, per axis: the least accurate setting of the axis.
    pub heat_maps: Vec<HeatMap>,
}

impl CostReport {
    /// The settings measured on one axis, in sweep order.
    #[must_use]
    pub fn rows(&self, axis: Axis) -> Vec<&Measurement> {
        self.settings
            .iter()
            .filter(|m| m.setting.axis == axis)
            .collect()
    }
}

/// Marks, on each axis, the setting within 1/255 that traces the fewest rays; between
/// settings tracing as many, the one making the fewest intersection tests; between those,
/// the faster.
pub fn mark_cheapest(measurements: &mut [Measurement]) {
    for axis in Axis::ALL {
        let best = measurements
            .iter()
            .enumerate()
            .filter(|(_, m)| m.setting.axis == axis && m.within_one_step)
            .min_by(|(_, a), (_, b)| {
                a.rays
                    .total()
                    .cmp(&b.rays.total())
                    .then(a.intersection_tests.cmp(&b.intersection_tests))
                    .then(a.trace_s.median.total_cmp(&b.trace_s.median))
            })
            .map(|(i, _)| i);
        if let Some(i) = best {
            measurements[i].cheapest = true;
        }
    }
}

/// A heat map file: which setting it shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeatMap {
    /// The axis.
    pub axis: Axis,
    /// The setting on that axis.
    pub label: String,
    /// The file name, in the output folder.
    pub file: String,
}

fn settings_text(s: &Settings) -> String {
    let kernels = match s.kernels {
        KernelChoice::Robust => "robust f64",
        KernelChoice::Naive => "naive f64",
        KernelChoice::RobustF32 => "robust f32",
        KernelChoice::NaiveF32 => "naive f32",
    };
    let samples = match s.sampling {
        Sampling::Grid(1) => "1 sample".to_string(),
        Sampling::Grid(n) => format!("{n}x{n} samples"),
        adaptive => adaptive.label(),
    };
    format!(
        "max_depth {}, min_weight {}, {samples}, {kernels} kernels",
        s.max_depth, s.min_weight
    )
}

fn ms(seconds: f64) -> String {
    format!("{:.1}", seconds * 1e3)
}

/// The table `whitted cost` prints.
#[must_use]
pub fn table_text(report: &CostReport) -> String {
    let mut out = preamble(report);
    let header = column_header();
    for axis in Axis::ALL {
        let rows = report.rows(axis);
        if rows.is_empty() {
            continue;
        }
        let _ = writeln!(out, "{}", axis.name());
        let _ = writeln!(out, "{header}");
        for m in rows {
            let _ = writeln!(out, "{}", table_row(m));
        }
        if !report
            .settings
            .iter()
            .any(|m| m.setting.axis == axis && m.cheapest)
        {
            let _ = writeln!(out, "  (no setting of this axis is within 1/255)");
        }
    }
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "* the cheapest setting of its axis within 1/255 of the reference (≤ 1% of pixels off by more than 1/255; fewest rays, then fewest tests, then fastest)"
    );
    let _ = writeln!(
        out,
        "! after its {1} run(s), the spread of its times is above ±{0:.0}%, or the runs are too few for a 95% interval: differences smaller than its ± are noise",
        100.0 * report.runs.spread,
        report.runs.most
    );
    out
}

/// The lines above the table: the scene, its own settings, the references and how the
/// times were taken, then a blank line.
fn preamble(report: &CostReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "cost of accuracy for {}, {}×{} pixels{}",
        report.scene,
        report.image[0],
        report.image[1],
        if report.quick { " (quick sweep)" } else { "" }
    );
    let _ = writeln!(out, "scene's own settings: {}", settings_text(&report.base));
    for reference in &report.references {
        let _ = writeln!(
            out,
            "reference for the {}: {} ({} rays)",
            reference.role,
            settings_text(&reference.settings),
            reference.rays.total()
        );
    }
    let plan = &report.runs;
    let runs = if plan.least >= plan.most {
        format!("{} run(s) of each setting", plan.most)
    } else {
        format!(
            "each setting run {} to {} times, until ± ≤ {:.0}%",
            plan.least,
            plan.most,
            100.0 * plan.spread
        )
    };
    let _ = writeln!(
        out,
        "times: {} in ms, on {} thread(s), {runs}, the settings' runs interleaved; fastest run and median; ± is half the interval holding the median with 95% confidence, relative to it",
        report.clock.name(),
        report.threads
    );
    let _ = writeln!(out);
    out
}

/// The table's column names, printed above each axis's rows: counts, then errors, then
/// times.
fn column_header() -> String {
    format!(
        "  {:<17} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>9} {:>9} {:>7} {:>7} {:>8} {:>8} {:>9} | {:>8} {:>8} {:>5} {:>4} {:>8}",
        "setting",
        "viewing",
        "shadow",
        "reflect",
        "refract",
        "cut:dep",
        "cut:wt",
        "RMSE",
        "PSNR dB",
        "max",
        ">1/255",
        "own max",
        "rays/px",
        "tests/px",
        "min",
        "median",
        "±",
        "runs",
        "whole"
    )
}

/// One setting's row of the table, starred when it is the cheapest of its axis; its `±`
/// marked `!` when the spread is above the plan's.
fn table_row(m: &Measurement) -> String {
    let psnr = m
        .error
        .psnr_db
        .map_or_else(|| "identical".to_string(), |p| format!("{p:.1}"));
    let spread = format!(
        "{:.0}%{}",
        100.0 * m.trace_s.spread(),
        if m.spread_within_target { "" } else { "!" }
    );
    format!(
        "{} {:<17} {:>8} {:>8} {:>8} {:>8} {:>7} {:>7} {:>9.3e} {:>9} {:>7.4} {:>6.2}% {:>8.1e} {:>8.2} {:>9.1} | {:>8} {:>8} {:>5} {:>4} {:>8}",
        if m.cheapest { "*" } else { " " },
        m.setting.label,
        m.rays.viewing,
        m.rays.shadow,
        m.rays.reflection,
        m.rays.refraction,
        m.terminated.max_depth,
        m.terminated.below_min_weight,
        m.error.rmse,
        psnr,
        m.error.max_difference,
        100.0 * m.error.share_over_one_step,
        m.own_max_difference,
        m.rays_per_pixel,
        m.tests_per_pixel,
        ms(m.trace_s.min),
        ms(m.trace_s.median),
        spread,
        m.trace_s.runs,
        ms(m.whole_s.median),
    )
}

/// A CSV field: as it is, or between double quotes (each quote doubled) when it holds a
/// comma, a quote or a line break (RFC 4180), as the label `adaptive(0.02, 2)` does.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The report as CSV: one row per setting.
#[must_use]
pub fn csv_text(report: &CostReport) -> String {
    let mut out = String::from(
        "axis,setting,max_depth,min_weight,sampling,kernels,accel,trace_median_s,trace_min_s,trace_max_s,\
trace_low_s,trace_high_s,trace_confidence,trace_spread,spread_within_target,\
whole_median_s,whole_min_s,whole_max_s,runs,viewing_rays,shadow_rays,reflection_rays,\
refraction_rays,intersection_tests,rays_per_pixel,tests_per_pixel,missed,cut_max_depth,cut_below_min_weight,\
total_internal_reflection,effect_off,rmse,psnr_db,max_difference,share_over_1_255,\
own_max_difference,within_1_255,cheapest\n",
    );
    for m in &report.settings {
        let s = &m.setting.settings;
        let t = &m.terminated;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.4},{:.4},{},{:.6},{:.6},{:.6},{},{},{},{},{},{},{:.4},{:.4},{},{},{},{},{},{:.6e},{},{:.6e},{:.6},{:.6e},{},{}",
            m.setting.axis.name(),
            csv_field(&m.setting.label),
            s.max_depth,
            s.min_weight,
            s.sampling.label().replace(", ", " "),
            serde_json::to_value(s.kernels)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default(),
            s.accel.name(),
            m.trace_s.median,
            m.trace_s.min,
            m.trace_s.max,
            m.trace_s.interval[0],
            m.trace_s.interval[1],
            m.trace_s.confidence,
            m.trace_s.spread(),
            m.spread_within_target,
            m.whole_s.median,
            m.whole_s.min,
            m.whole_s.max,
            m.trace_s.runs,
            m.rays.viewing,
            m.rays.shadow,
            m.rays.reflection,
            m.rays.refraction,
            m.intersection_tests,
            m.rays_per_pixel,
            m.tests_per_pixel,
            t.missed,
            t.max_depth,
            t.below_min_weight,
            t.total_internal_reflection,
            t.effect_off,
            m.error.rmse,
            m.error.psnr_db.map_or_else(String::new, |p| format!("{p:.3}")),
            m.error.max_difference,
            m.error.share_over_one_step,
            m.own_max_difference,
            m.within_one_step,
            m.cheapest,
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_only_when_they_must_be() {
        assert_eq!(csv_field("4x4"), "4x4");
        assert_eq!(csv_field("adaptive(0.02, 2)"), "\"adaptive(0.02, 2)\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
