//! The ground every other layer stands on: vectors and colours with their rounding-error
//! tools ([`math`]), the ray `e + t·d` ([`ray`]), the crate's errors ([`error`]) and a
//! small seeded generator for the tests and the hard cases ([`rng`]). Nothing here knows
//! about scenes, shapes or the tracer.

pub mod error;
pub mod math;
pub mod ray;
pub mod rng;
