//! The catalogue of hard cases: each [`Case`] with its id (S1 … F5, the numbering of the
//! numerical hard-case catalogue), its title as the table prints it, whether it has a
//! naive variant, and the check that runs it. What each case sets up and the criterion a
//! trial must meet are stated on its check function, beside the code that does both:
//! spheres (S) in `spheres.rs`, spawned rays (R) in `spawning.rs`, polygons (T) in
//! `polygons.rs` and `concave.rs`, cylinders and cones (Q) in `quadrics.rs`, refraction (F)
//! in `refraction.rs`, the camera (C) in `camera.rs`.

use super::camera::check_c1;
use super::concave::check_t7;
use super::polygons::{check_t1, check_t2, check_t3, check_t4, check_t5};
use super::quadrics::{check_q1, check_q2};
use super::refraction::{check_f1, check_f2, check_f3, check_f4, check_f5};
use super::spawning::{check_r1, check_r2, check_r3, check_r4, check_r5, check_r6, check_r7};
use super::spheres::{check_s1, check_s2, check_s3, check_s4, check_s5, check_s6, check_s7};
use super::trial::{Effort, Tally};
use crate::stages::choice::KernelChoice;

/// One hard case of the catalogue.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// The catalogue's number (S1, R2, T1, F1, ...).
    pub id: &'static str,
    /// What is set up.
    pub name: &'static str,
    /// Whether the case has a naive variant to compare with.
    pub has_naive: bool,
    /// Runs the case with the given kernels.
    pub check: fn(KernelChoice, Effort) -> Tally,
}

/// What the table says under its rows: where a case runs only part of the catalogue's.
pub const NOTES: &[&str] = &[
    "F4: reflection and refraction are weighted by the lecture's constants Ks and Kt, with no Fresnel term,",
    "    so the catalogue's R(0), R + T = 1 and Schlick checks do not apply; F4 checks that no light is lost",
    "    at total internal reflection, on both sides of the critical angle, through the tracer itself.",
];

/// Every case, in the catalogue's order.
pub const CASES: &[Case] = &[
    Case {
        id: "S1",
        name: "far (D = 1e2..1e7) and tiny (r = 1e-4) spheres, band 1e-6 r",
        has_naive: true,
        check: check_s1,
    },
    Case {
        id: "S2",
        name: "origin just outside the sphere, near root",
        has_naive: true,
        check: check_s2,
    },
    Case {
        id: "S3",
        name: "ground sphere R = 1e6 seen from 1.7 above",
        has_naive: true,
        check: check_s3,
    },
    Case {
        id: "S4",
        name: "tangent band r(1 -/+ 1e-k), k <= 15, side where resolvable",
        has_naive: true,
        check: check_s4,
    },
    Case {
        id: "S5",
        name: "origin at the centre; ray through the centre",
        has_naive: true,
        check: check_s5,
    },
    Case {
        id: "S6",
        name: "origin inside the sphere",
        has_naive: true,
        check: check_s6,
    },
    Case {
        id: "S7",
        name: "sphere behind the ray",
        has_naive: true,
        check: check_s7,
    },
    Case {
        id: "R1",
        name: "self-hits, scale 1e-3..1e4, moved up to 1e5",
        has_naive: true,
        check: check_r1,
    },
    Case {
        id: "R2",
        name: "light leaks through the surface left",
        has_naive: true,
        check: check_r2,
    },
    Case {
        id: "R3",
        name: "grazing outgoing rays (n.l < 1e-3)",
        has_naive: true,
        check: check_r3,
    },
    Case {
        id: "R4",
        name: "contact shadow under a resting sphere",
        has_naive: true,
        check: check_r4,
    },
    Case {
        id: "R5",
        name: "shadow ray ending on a lamp on the ceiling",
        has_naive: true,
        check: check_r5,
    },
    Case {
        id: "R6",
        name: "origin offset to the side the ray leaves on",
        has_naive: false,
        check: check_r6,
    },
    Case {
        id: "R7",
        name: "hit points with zero coordinates",
        has_naive: true,
        check: check_r7,
    },
    Case {
        id: "T1",
        name: "rays at shared edges and vertices of a mesh",
        has_naive: true,
        check: check_t1,
    },
    Case {
        id: "T2",
        name: "tiny and huge polygons (edge 1e-5..1e5)",
        has_naive: true,
        check: check_t2,
    },
    Case {
        id: "T3",
        name: "re-hits of the polygon a ray leaves",
        has_naive: true,
        check: check_t3,
    },
    Case {
        id: "T4",
        name: "rays parallel to or in a polygon's plane",
        has_naive: true,
        check: check_t4,
    },
    Case {
        id: "T5",
        name: "degenerate polygons rejected at load",
        has_naive: false,
        check: check_t5,
    },
    Case {
        id: "T7",
        name: "rays at the edges a concave polygon shares",
        has_naive: true,
        check: check_t7,
    },
    Case {
        id: "Q1",
        name: "far (D = 1e2..1e7) thin (r = 1e-4) cylinders and cones",
        has_naive: true,
        check: check_q1,
    },
    Case {
        id: "Q2",
        name: "inward rays across thin tubes (R = 1e-6..1e2)",
        has_naive: true,
        check: check_q2,
    },
    Case {
        id: "F1",
        name: "total internal reflection near the critical angle",
        has_naive: true,
        check: check_f1,
    },
    Case {
        id: "F2",
        name: "Snell's invariant both ways; refracting back",
        has_naive: false,
        check: check_f2,
    },
    Case {
        id: "F3",
        name: "1000 chained reflections and refractions",
        has_naive: false,
        check: check_f3,
    },
    Case {
        id: "F4",
        name: "TIR hands Kt to the reflection ray (no Fresnel)",
        has_naive: false,
        check: check_f4,
    },
    Case {
        id: "F5",
        name: "radial ray through hollow glass spheres",
        has_naive: false,
        check: check_f5,
    },
    Case {
        id: "C1",
        name: "viewing rays from an eye at 1e0..1e29",
        has_naive: true,
        check: check_c1,
    },
];
