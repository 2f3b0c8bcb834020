//! Hard cases: the checks that tell numerically robust kernels from naive ones.
//!
//! Each [`Case`] sets up one situation where a textbook tracer goes wrong (a far sphere, a
//! ray starting on a surface, a ray aimed at a shared polygon edge, refraction at the
//! critical angle, ...), runs many seeded random trials through the tracer's own code
//! (`Shape::intersect`, `SurfacePoint::spawn_origin`, `shadow_ray`, `refract`, the tracer
//! itself) and counts the trials that break the case's pass criterion. `whitted
//! robustness` prints the counts for both kernel variants; `tests/hard_cases.rs` asserts
//! that the robust ones make no mistake and the naive ones do.
//!
//! Tolerances are stated in units of the unit roundoff `u` ([`UNIT_ROUNDOFF`]) times the
//! magnitudes involved. Where a criterion needs the exact answer, it comes from an
//! evaluation of the same rounded inputs in double-double arithmetic ([`Dd`], about 106
//! bits), so that only the kernel's own error is measured.
//!
//! The catalogue of cases is in `catalogue.rs`; their checks, one file per family, in
//! `spheres.rs` (S), `spawning.rs` (R), `polygons.rs` (T; concave polygons in
//! `concave.rs`), `quadrics.rs` (Q: cylinders and cones), `refraction.rs` (F) and
//! `camera.rs` (C), with
//! the pieces of scene they share in `setup.rs`; the oracle in `oracle.rs`, the seeded
//! generator in `rng.rs`, and the table in `report.rs`. This module runs them.

mod camera;
mod catalogue;
mod concave;
mod oracle;
mod polygons;
mod quadrics;
mod refraction;
mod report;

mod setup;
mod spawning;
mod spheres;
mod trial;

use std::time::{Duration, Instant};

pub use crate::ground::rng::Rng;
pub use catalogue::{Case, CASES};
pub use oracle::{radicand_oracle, sphere_roots_oracle, Dd};
pub use refraction::{critical_angle, hollow_glass_scene, refraction_chain};
pub use report::{table, Row};
pub use spheres::sphere_t_tolerance;
pub use trial::{Effort, Tally};

use crate::ground::math::UNIT_ROUNDOFF;
use crate::stages::choice::KernelChoice;

const U: f64 = UNIT_ROUNDOFF;

/// The case with the given id.
#[must_use]
pub fn case(id: &str) -> Option<&'static Case> {
    CASES.iter().find(|c| c.id == id)
}

fn timed(case: &Case, kernels: KernelChoice, effort: Effort) -> (Tally, Duration) {
    let start = Instant::now();
    let tally = (case.check)(kernels, effort);
    (tally, start.elapsed())
}

/// Runs every case with both kernel variants.
#[must_use]
pub fn run_all(effort: Effort) -> Vec<Row> {
    CASES
        .iter()
        .map(|case| Row {
            case,
            naive: case
                .has_naive
                .then(|| timed(case, KernelChoice::Naive, effort)),
            robust: timed(case, KernelChoice::Robust, effort),
        })
        .collect()
}
