//! Outputs: the PNG of a render, the ray tree as text, JSON and SVG, statistics.
//! Every file is written atomically ([`atomic::write_atomic`]).

pub mod atomic;
pub mod json;
pub mod mark;
pub mod png;
pub mod svg;
pub mod text;
