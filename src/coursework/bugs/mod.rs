//! The classic mistakes of the coursework, each written as a student writes it: stages
//! with one unit wrong and every other unit the reference's. The coursework gallery
//! (`tests/coursework_gallery`) grades each one and checks that the grader names the
//! quantity it gets wrong; lesson 14 renders them beside the reference ([`gallery`]).

pub mod bounce;
pub mod gallery;
pub mod intersection;
pub mod recursion;
pub mod shading;
pub mod shadows;
