//! The report: a [`Row`] per case with both kernel
//! variants and their times, and the [`table`] that `whitted robustness` prints.

use std::time::Duration;

use super::catalogue::{Case, NOTES};
use super::trial::Tally;

/// One row of the table: a case run with both kernel variants.
#[derive(Clone, Copy, Debug)]
pub struct Row {
    /// The case.
    pub case: &'static Case,
    /// With naive kernels (`None` when the case has no naive variant).
    pub naive: Option<(Tally, Duration)>,
    /// With robust kernels.
    pub robust: (Tally, Duration),
}

fn per_trial(tally: Tally, time: Duration) -> String {
    if tally.trials == 0 {
        return "-".to_string();
    }
    format!("{:.0} ns", time.as_secs_f64() * 1e9 / tally.trials as f64)
}

/// The table as text: case, trials, failures with naive and robust kernels, then the
/// time per trial of each (the only columns that change from run to run are the last two).
/// Cases without a naive variant are marked "only" (robust only) and counted apart from
/// the naive-against-robust comparisons. The catalogue's notes (`catalogue::NOTES`) follow.
#[must_use]
pub fn table(rows: &[Row]) -> String {
    let mut out = format!(
        "{:<4} {:<62} {:>8} {:>8} {:>8}  {:>12} {:>12}\n",
        "case", "what", "trials", "naive", "robust", "naive/trial", "robust/trial"
    );
    for row in rows {
        let (robust, robust_time) = row.robust;
        let (naive_failures, naive_time) = match row.naive {
            Some((t, time)) => (t.failures.to_string(), per_trial(t, time)),
            None => ("only".to_string(), "-".to_string()),
        };
        out += &format!(
            "{:<4} {:<62} {:>8} {:>8} {:>8}  {:>12} {:>12}\n",
            row.case.id,
            row.case.name,
            robust.trials,
            naive_failures,
            robust.failures,
            naive_time,
            per_trial(robust, robust_time)
        );
    }
    let failing =
        |pick: fn(&Row) -> Option<u64>| rows.iter().filter_map(pick).filter(|&f| f > 0).count();
    let compared = rows.iter().filter(|r| r.naive.is_some()).count();
    let failing_robust = |naive: bool| {
        rows.iter()
            .filter(|r| r.naive.is_some() == naive && r.robust.0.failures > 0)
            .count()
    };
    out += &format!(
        "cases failed: naive {} of {compared}, robust {} of {compared} (compared with both)\n",
        failing(|r| r.naive.map(|(t, _)| t.failures)),
        failing_robust(true),
    );
    out += &format!(
        "robust only (no naive variant: \"only\" in the naive column): failed {} of {}\n",
        failing_robust(false),
        rows.len() - compared
    );
    for note in NOTES {
        out += note;
        out.push('\n');
    }
    out
}
