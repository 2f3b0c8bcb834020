//! A render's statistics report, as `whitted render --stats` prints it and `--stats-json`
//! writes it: the rays by kind, the intersection tests, what the accelerator cost and
//! saved, how the rays ended, the effects on and off, and the time of each step.

use serde::Serialize;

use crate::record::stats::Stats;
use crate::scene::effects::Effect;
use crate::scene::Scene;
use crate::search::{AccelChoice, BuildInfo};
use crate::stages::choice::KernelChoice;

/// The seconds each step of a render took: loading the scene, tracing the image (the
/// accelerator's build included), writing the outputs.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Timing {
    /// Reading and checking the scene and the options.
    pub load: f64,
    /// Building the accelerator and tracing the image.
    pub trace: f64,
    /// Tracing the recorded trees and writing every output.
    pub write: f64,
}

/// An effect that was off, and why.
#[derive(Serialize)]
struct EffectOff {
    effect: &'static str,
    reason: String,
}

/// The statistics of one render, with what it was a render of.
#[derive(Serialize)]
pub struct StatsReport {
    #[serde(flatten)]
    stats: Stats,
    effects: Vec<&'static str>,
    effects_off: Vec<EffectOff>,
    image: [u32; 2],
    samples: u32,
    kernels: KernelChoice,
    accel: BuildInfo,
    time_s: Timing,
}

impl StatsReport {
    /// The report of a render of `scene`: its `stats`, the image's size, the side of each
    /// pixel's grid of `samples`, the `kernels`, the accelerator `accel` and the `time_s`
    /// of each step.
    #[must_use]
    pub fn new(
        stats: Stats,
        scene: &Scene,
        image: [u32; 2],
        samples: u32,
        kernels: KernelChoice,
        accel: BuildInfo,
        time_s: Timing,
    ) -> Self {
        Self {
            stats,
            effects: scene.effects.active.iter().map(Effect::name).collect(),
            effects_off: scene
                .effects
                .off
                .iter()
                .map(|(e, why)| EffectOff {
                    effect: e.name(),
                    reason: why.to_string(),
                })
                .collect(),
            image,
            samples,
            kernels,
            accel,
            time_s,
        }
    }

    /// The report for the terminal: one line per subject, each named in a first column.
    #[must_use]
    pub fn to_text(&self) -> String {
        let s = &self.stats;
        let mut lines = vec![
            format!("image           {}×{}, {} sample(s) per pixel, {:?} kernels", self.image[0], self.image[1], self.samples * self.samples, self.kernels),
            format!(
                "rays            {} viewing, {} shadow, {} reflection, {} refraction ({} in all)",
                s.rays.viewing,
                s.rays.shadow,
                s.rays.reflection,
                s.rays.refraction,
                s.rays.total()
            ),
            format!("tests           {} ray-object intersection tests", s.intersection_tests),
            accel_line(&self.accel, s),
            format!(
                "shadow rays     {} lit, {} blocked, {} filtered",
                s.shadow_rays.lit, s.shadow_rays.blocked, s.shadow_rays.filtered
            ),
            format!(
                "terminated      {} missed, {} below min_weight, {} at max_depth, {} total internal reflection, {} effect off, {} over the ray budget ({} pixels)",
                s.terminated.missed,
                s.terminated.below_min_weight,
                s.terminated.max_depth,
                s.terminated.total_internal_reflection,
                s.terminated.effect_off,
                s.terminated.budget,
                s.pixels_over_budget
            ),
            format!("deepest ray     depth {}", s.max_depth_reached),
        ];
        let on = if self.effects.is_empty() {
            "none".to_string()
        } else {
            self.effects.join(", ")
        };
        lines.push(format!("effects         {on}"));
        for off in &self.effects_off {
            lines.push(format!(
                "                {} off: {}",
                off.effect, off.reason
            ));
        }
        lines.push(format!(
            "time            load {:.3} s, trace {:.3} s, write {:.3} s",
            self.time_s.load, self.time_s.trace, self.time_s.write
        ));
        lines.join("\n") + "\n"
    }
}

/// What the accelerator is, what it cost to build, and what it saved.
fn accel_line(info: &BuildInfo, s: &Stats) -> String {
    let built = format!(
        "{:.1} KiB, built in {:.3} s",
        info.bytes as f64 / 1024.0,
        info.seconds
    );
    let per_ray = |n: u64| n as f64 / s.rays.total().max(1) as f64;
    match info.accel {
        AccelChoice::None => format!(
            "accel           none: every ray tests all {} objects",
            info.objects
        ),
        AccelChoice::Spheres => format!(
            "accel           spheres: {} groups, {} bounding spheres, {built}; {} spheres entered ({:.1} a ray)",
            info.leaves,
            info.volumes,
            s.nodes_visited,
            per_ray(s.nodes_visited)
        ),
        AccelChoice::Bvh => format!(
            "accel           bvh: {} boxes, {} leaves, depth {}, {built}; {} nodes visited ({:.1} a ray)",
            info.volumes,
            info.leaves,
            info.depth,
            s.nodes_visited,
            per_ray(s.nodes_visited)
        ),
    }
}
