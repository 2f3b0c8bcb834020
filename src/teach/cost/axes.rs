//! The axes of the sweep: what each varies, the settings it takes ([`sweep`]), and how a
//! setting's time is summarised ([`Timing`]).

use serde::Serialize;

use crate::search::AccelChoice;
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::Sampling;

use super::QUICK_WIDTH;

/// The six axes of the sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// The deepest ray traced.
    MaxDepth,
    /// The lecture's MinWeight.
    MinWeight,
    /// Viewing rays per pixel.
    Samples,
    /// Naive or robust intersection kernels.
    Kernels,
    /// `f32` or `f64` intersection kernels.
    Precision,
    /// The search for hits: the lecture's loop, bounding spheres or the BVH. The picture is
    /// the same with each (`tests/accel.rs`): this axis changes the time only.
    Accel,
}

impl Axis {
    /// Every axis, in the report's order.
    pub const ALL: [Axis; 6] = [
        Self::MaxDepth,
        Self::MinWeight,
        Self::Samples,
        Self::Kernels,
        Self::Precision,
        Self::Accel,
    ];

    /// The snake_case name used in the table, the JSON, the CSV and file names.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::MaxDepth => "max_depth",
            Self::MinWeight => "min_weight",
            Self::Samples => "samples",
            Self::Kernels => "kernels",
            Self::Precision => "precision",
            Self::Accel => "accel",
        }
    }
}

/// Everything that decides how a picture is traced, apart from the scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Settings {
    /// Deepest ray.
    pub max_depth: u32,
    /// MinWeight.
    pub min_weight: f64,
    /// How pixels are sampled.
    #[serde(serialize_with = "serialize_sampling")]
    pub sampling: Sampling,
    /// Intersection kernels (and their precision).
    pub kernels: KernelChoice,
    /// The search for hits.
    pub accel: AccelChoice,
}

fn serialize_sampling<S: serde::Serializer>(
    sampling: &Sampling,
    serializer: S,
) -> std::result::Result<S::Ok, S::Error> {
    serializer.serialize_str(&sampling.label())
}

/// The `f32` twin of a kernel choice (and back with [`in_f64`]).
#[must_use]
pub fn in_f32(kernels: KernelChoice) -> KernelChoice {
    match kernels {
        KernelChoice::Robust | KernelChoice::RobustF32 => KernelChoice::RobustF32,
        KernelChoice::Naive | KernelChoice::NaiveF32 => KernelChoice::NaiveF32,
    }
}

/// The `f64` twin of a kernel choice.
#[must_use]
pub fn in_f64(kernels: KernelChoice) -> KernelChoice {
    match kernels {
        KernelChoice::Robust | KernelChoice::RobustF32 => KernelChoice::Robust,
        KernelChoice::Naive | KernelChoice::NaiveF32 => KernelChoice::Naive,
    }
}

fn is_f32(kernels: KernelChoice) -> bool {
    matches!(kernels, KernelChoice::RobustF32 | KernelChoice::NaiveF32)
}

/// One point of the sweep: an axis and the value it takes there.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Setting {
    /// The axis swept.
    pub axis: Axis,
    /// The value on that axis, as the table prints it.
    pub label: String,
    /// The full settings.
    #[serde(flatten)]
    pub settings: Settings,
}

/// The settings swept, axis by axis, from `base` (the scene's own settings).
#[must_use]
pub fn sweep(base: Settings, quick: bool, adaptive: Sampling) -> Vec<Setting> {
    let mut out = Vec::new();
    let mut push = |axis: Axis, label: String, settings: Settings| {
        out.push(Setting {
            axis,
            label,
            settings,
        });
    };
    let depths: Vec<u32> = if quick {
        vec![1, 2, 3, 4, 6, 10]
    } else {
        (1..=10).collect()
    };
    for max_depth in depths {
        push(
            Axis::MaxDepth,
            max_depth.to_string(),
            Settings { max_depth, ..base },
        );
    }
    let weights: &[f64] = if quick {
        &[0.5, 0.1, 0.01, 0.0]
    } else {
        &[0.5, 0.1, 0.03, 0.01, 0.001, 0.0]
    };
    for &min_weight in weights {
        push(
            Axis::MinWeight,
            min_weight.to_string(),
            Settings { min_weight, ..base },
        );
    }
    let grids: &[u32] = if quick { &[1, 2, 4] } else { &[1, 2, 3, 4] };
    for sampling in grids.iter().map(|&n| Sampling::Grid(n)).chain([adaptive]) {
        push(
            Axis::Samples,
            sampling.label(),
            Settings { sampling, ..base },
        );
    }
    let precision = if is_f32(base.kernels) { in_f32 } else { in_f64 };
    for (label, kernels) in [
        ("naive", KernelChoice::Naive),
        ("robust", KernelChoice::Robust),
    ] {
        let kernels = precision(kernels);
        push(
            Axis::Kernels,
            label.to_string(),
            Settings { kernels, ..base },
        );
    }
    for (label, kernels) in [("f32", in_f32(base.kernels)), ("f64", in_f64(base.kernels))] {
        push(
            Axis::Precision,
            label.to_string(),
            Settings { kernels, ..base },
        );
    }
    for accel in AccelChoice::ALL {
        push(
            Axis::Accel,
            accel.name().to_string(),
            Settings { accel, ..base },
        );
    }
    out
}

/// How many timed runs each setting gets: at least `least`, then more, round by round,
/// until the spread of its trace times is at most `spread` or it has had `most`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RunPlan {
    /// Runs every setting gets (at least 1).
    pub least: usize,
    /// The budget: no setting gets more runs than this (at least `least`).
    pub most: usize,
    /// The spread ([`Timing::spread`]) at which a setting needs no more runs.
    pub spread: f64,
}

impl RunPlan {
    /// Exactly `runs` runs per setting, whatever their spread (which is still judged
    /// against [`TARGET_SPREAD`](super::TARGET_SPREAD) in the report).
    #[must_use]
    pub fn exactly(runs: usize) -> Self {
        let runs = runs.max(1);
        Self {
            least: runs,
            most: runs,
            spread: super::TARGET_SPREAD,
        }
    }

    /// True when a setting timed `times` (trace times, in seconds) needs no more runs: it
    /// has had the budget, or at least `least` runs and a spread at most `spread`.
    #[must_use]
    pub fn done(&self, times: &[f64]) -> bool {
        let n = times.len();
        n >= self.most.max(self.least.max(1))
            || (n >= self.least.max(1) && Timing::of(times).within(self.spread))
    }
}

/// The confidence the median's interval must reach.
pub const CONFIDENCE: f64 = 0.95;

/// The interval of order statistics that holds the true median of the runs' distribution
/// with at least [`CONFIDENCE`]: its lower rank `j` (1-based; the interval is
/// `[x(j), x(n+1−j)]`) and the confidence it has. Whatever the distribution, a run falls
/// below the median with probability 1/2, so the count below it is binomial:
///
/// ```text
/// x(1) ≤ … ≤ x(n) the sorted runs,  B ~ Binomial(n, 1/2)
/// P( x(j) ≤ median ≤ x(n+1−j) ) = 1 − 2 P(B ≤ j − 1)
/// j = the largest with 1 − 2 P(B ≤ j − 1) ≥ 0.95;  n < 6 has none: j = 1, [min, max]
/// ```
///
/// Source: J.-Y. Le Boudec, *Performance Evaluation of Computer and Communication
/// Systems*, EPFL Press 2010, Theorem 2.1 (confidence interval for the median).
#[must_use]
pub fn median_interval(n: usize) -> (usize, f64) {
    // P(B ≤ i) for i = 0, 1, …, each term C(n, i) / 2ⁿ from the one before.
    let mut term = 0.5f64.powi(n.min(1074) as i32);
    let mut below = 0.0;
    let mut best = (1, 1.0 - 2.0 * term);
    for j in 1..=n / 2 {
        // `below` is P(B ≤ j − 1) once the term of i = j − 1 is added.
        below += term;
        let confidence = 1.0 - 2.0 * below;
        if j == 1 {
            best = (1, confidence);
        } else if confidence >= CONFIDENCE {
            best = (j, confidence);
        } else {
            break;
        }
        term *= (n - (j - 1)) as f64 / j as f64;
    }
    best
}

/// The times of a setting's runs, in seconds: their median, their extremes and the
/// interval that holds the median with 95% confidence ([`median_interval`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// The median.
    pub median: f64,
    /// The fastest run.
    pub min: f64,
    /// The slowest run.
    pub max: f64,
    /// The median's interval: `[x(j), x(n+1−j)]`.
    pub interval: [f64; 2],
    /// The interval's confidence (below 0.95 for fewer than 6 runs).
    pub confidence: f64,
    /// How many runs.
    pub runs: usize,
}

impl Timing {
    /// The median, extremes and the median's interval of `seconds` (none: all 0).
    #[must_use]
    pub fn of(seconds: &[f64]) -> Self {
        let mut sorted = seconds.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        if n == 0 {
            return Self {
                median: 0.0,
                min: 0.0,
                max: 0.0,
                interval: [0.0, 0.0],
                confidence: 0.0,
                runs: 0,
            };
        }
        let median = if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        let (j, confidence) = median_interval(n);
        Self {
            median,
            min: sorted[0],
            max: sorted[n - 1],
            interval: [sorted[j - 1], sorted[n - j]],
            confidence,
            runs: n,
        }
    }

    /// The spread: half the median's interval, relative to the median (0 when it is 0).
    ///
    /// ```text
    /// spread = (x(n+1−j) − x(j)) / (2 × median)
    /// ```
    #[must_use]
    pub fn spread(&self) -> f64 {
        if self.median > 0.0 {
            (self.interval[1] - self.interval[0]) / (2.0 * self.median)
        } else {
            0.0
        }
    }

    /// True when the interval has its 95% confidence and a spread at most `spread`.
    #[must_use]
    pub fn within(&self, spread: f64) -> bool {
        self.confidence >= CONFIDENCE && self.spread() <= spread
    }
}

/// The image size `--quick` traces: at most [`QUICK_WIDTH`] wide, same aspect ratio.
#[must_use]
pub fn quick_size(width: u32, height: u32) -> (u32, u32) {
    if width <= QUICK_WIDTH {
        (width, height)
    } else {
        let h = (u64::from(height) * u64::from(QUICK_WIDTH) / u64::from(width)).max(1);
        (QUICK_WIDTH, h as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_moves_one_axis_at_a_time() {
        let base = Settings {
            max_depth: 6,
            min_weight: 0.001,
            sampling: Sampling::Grid(1),
            kernels: KernelChoice::Robust,
            accel: AccelChoice::Bvh,
        };
        let adaptive = Sampling::Adaptive {
            threshold: 0.02,
            depth: 2,
        };
        let full = sweep(base, false, adaptive);
        assert_eq!(full.len(), 10 + 6 + 5 + 2 + 2 + 3);
        for s in &full {
            let changed = [
                s.settings.max_depth != base.max_depth,
                s.settings.min_weight != base.min_weight,
                s.settings.sampling != base.sampling,
                s.settings.kernels != base.kernels,
                s.settings.accel != base.accel,
            ];
            assert!(changed.iter().filter(|&&c| c).count() <= 1, "{s:?}");
        }
        let precision: Vec<KernelChoice> = full
            .iter()
            .filter(|s| s.axis == Axis::Precision)
            .map(|s| s.settings.kernels)
            .collect();
        assert_eq!(precision, [KernelChoice::RobustF32, KernelChoice::Robust]);
        assert!(sweep(base, true, adaptive).len() < full.len());
        assert_eq!(quick_size(320, 240), (160, 120));
        assert_eq!(quick_size(100, 50), (100, 50));
    }

    #[test]
    fn median_and_its_interval() {
        let t = Timing::of(&[3.0, 1.0, 2.0]);
        assert_eq!((t.median, t.min, t.max, t.runs), (2.0, 1.0, 3.0, 3));
        // Three runs: [min, max] holds the median with 1 − 2/8 = 75%, not enough.
        assert_eq!((t.interval, t.confidence), ([1.0, 3.0], 0.75));
        assert_eq!(t.spread(), 0.5);
        assert!(!t.within(1.0));
        assert_eq!(Timing::of(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
        // Ten runs, 1…10 shuffled: [x(2), x(9)], 1 − 2 × 11/1024.
        let ten = Timing::of(&[5.0, 9.0, 1.0, 10.0, 2.0, 8.0, 3.0, 7.0, 4.0, 6.0]);
        assert_eq!(ten.interval, [2.0, 9.0]);
        assert_eq!(ten.confidence, 1.0 - 22.0 / 1024.0);
        assert_eq!(ten.spread(), 7.0 / 11.0);
        // A slow outlier leaves the interval alone: [x(2), x(9)] of steady runs.
        let steady = [1.0, 1.01, 0.99, 1.0, 1.02, 0.98, 1.0, 1.01, 0.99, 9.0];
        assert!(
            Timing::of(&steady).within(0.03),
            "{:?}",
            Timing::of(&steady)
        );
        assert!(!Timing::of(&steady).within(0.01));
    }

    #[test]
    fn median_interval_ranks_by_hand() {
        // n = 5: 1 − 2/32 = 0.9375 < 0.95, the best there is; n = 6: 1 − 2/64.
        assert_eq!(median_interval(5), (1, 0.9375));
        assert_eq!(median_interval(6), (1, 0.96875));
        // n = 20: P(B ≤ 5) = 21700/2²⁰ = 0.0207 (j = 6); P(B ≤ 6) = 0.0577 is too much.
        let (j, c) = median_interval(20);
        assert_eq!(j, 6);
        assert!((c - (1.0 - 2.0 * 21700.0 / 1048576.0)).abs() < 1e-15, "{c}");
        // Large n: near Le Boudec's normal approximation j ≈ n/2 − 0.98√n.
        let (j, c) = median_interval(1000);
        assert!((468..=470).contains(&j) && c >= 0.95, "{j} {c}");
        assert_eq!(median_interval(1), (1, 0.0));
    }

    #[test]
    fn a_plan_runs_until_steady_or_out_of_budget() {
        let plan = RunPlan {
            least: 6,
            most: 10,
            spread: 0.05,
        };
        let steady = [1.0; 6];
        assert!(!plan.done(&steady[..5]), "fewer than the least");
        assert!(plan.done(&steady));
        let noisy = [1.0, 2.0, 1.0, 2.0, 1.0, 2.0, 1.0, 2.0, 1.0];
        assert!(!plan.done(&noisy));
        assert!(
            plan.done(&[noisy.as_slice(), &[2.0]].concat()),
            "the budget"
        );
        let exact = RunPlan::exactly(2);
        assert!(!exact.done(&[9.0]) && exact.done(&[1.0, 9.0]));
    }
}
