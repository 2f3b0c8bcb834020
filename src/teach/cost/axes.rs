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

/// Median and spread of a few timings, in seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// The median.
    pub median: f64,
    /// The fastest run.
    pub min: f64,
    /// The slowest run.
    pub max: f64,
    /// How many runs.
    pub runs: usize,
}

impl Timing {
    /// The median, minimum and maximum of `seconds` (at least one value).
    #[must_use]
    pub fn of(seconds: &[f64]) -> Self {
        let mut sorted = seconds.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let median = if n == 0 {
            0.0
        } else if n % 2 == 1 {
            sorted[n / 2]
        } else {
            0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
        };
        Self {
            median,
            min: sorted.first().copied().unwrap_or(0.0),
            max: sorted.last().copied().unwrap_or(0.0),
            runs: n,
        }
    }

    /// `(max − min) / median`, as a fraction (0 when the median is 0).
    #[must_use]
    pub fn spread(&self) -> f64 {
        if self.median > 0.0 {
            (self.max - self.min) / self.median
        } else {
            0.0
        }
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
    fn median_and_spread() {
        let t = Timing::of(&[3.0, 1.0, 2.0]);
        assert_eq!((t.median, t.min, t.max, t.runs), (2.0, 1.0, 3.0, 3));
        assert_eq!(t.spread(), 1.0);
        assert_eq!(Timing::of(&[4.0, 1.0, 2.0, 3.0]).median, 2.5);
    }
}
