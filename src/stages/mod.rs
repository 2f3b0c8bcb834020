//! The lecture's stages, one file each, and the kernels that compute them.
//!
//! Each stage is one step of the algorithm as the lecture teaches it: the viewing rays and
//! how a pixel is sampled ([`sampling`]), the local intensity ([`shading`]), shadow rays
//! ([`shadow`]), the mirror direction ([`reflection`]) and Snell's law ([`refraction`]).
//! The intersection tests themselves are geometry ([`crate::geometry`]); the
//! [`kernels::Kernels`] trait gathers every formula a course may replace, with the
//! reference ([`kernels::Robust`]), the lecture's formulas as printed
//! ([`kernels::Naive`]) and their single-precision versions.

pub mod choice;
pub mod intersection;
pub mod kernels;
pub mod reflection;
pub mod refraction;
pub mod sampling;
pub mod shading;
pub mod shadow;
