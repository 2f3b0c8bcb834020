//! What the tracer reports while it works: the [`recorder::Recorder`] trait it calls,
//! the ray tree that keeps every ray of a pixel ([`raytree`]), and the counts of rays and
//! tests that `--stats` prints ([`stats`]).

pub mod raytree;
pub mod recorder;
pub mod stats;
