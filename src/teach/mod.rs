//! The teaching tools: what the command line and the page show about a render beyond the
//! picture itself.
//!
//! [`explain`] works one pixel out formula by formula; [`strip`] renders the scene stage
//! by stage; [`aov`] paints whole-image views (depth, rays, cuts); [`diff`] compares two
//! ray trees or two pictures; [`render`] renders the whole image with the trees, the
//! views and the statistics asked for beside it; [`cost`] measures what accuracy costs in time;
//! [`robustness`] runs the catalogue of numerical hard cases; [`accelerators`] compares
//! the searches for hits; [`figures`] draws the lecture's diagrams from the tracer's numbers.

pub mod accelerators;
pub mod aov;
pub mod cost;
pub mod diff;
pub mod explain;
pub mod figures;
pub mod render;
pub mod robustness;
pub mod strip;
