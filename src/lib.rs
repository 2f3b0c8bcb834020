//! # whitted: an educational, step-by-step Whitted ray tracer
//!
//! ```text
//! for each pixel, a viewing ray from the eye through the pixel:
//!   trace(ray, weight):
//!     find the closest hit P                          geometry, search
//!     none: the background                            (termination 1, 2)
//!     Il = ambient + Σ lights reached by a shadow ray  stages::{shading, shadow}
//!     Is = trace(reflected ray, weight·Ks)            stages::reflection
//!     It = trace(refracted ray, weight·Kt)            stages::refraction (or total internal reflection)
//!     color = Il + Ks·Is + Kt·It                      tracer
//!   stop when weight < min_weight or depth > max_depth (termination 3, 4)
//! ```
//!
//! ## One stack
//!
//! The crate is built in layers, from the ground up. A layer may use the layers below it,
//! never one above: data flows one way, from the scene through the tracer to what it
//! reports and the outputs. `tests/architecture.rs` reads every `crate::` path in `src/`
//! and fails on one that runs up, or on files of different folders that use each other.
//!
//! ```text
//!   cli            the command line: one file per subcommand           src/cli/
//!   serve          the page: `whitted serve`                           src/serve/
//!   coursework     a student's stages, graded                         src/coursework/
//!   teach          explain, stage strips, views, diff, cost, hard cases src/teach/
//!   output         PNG, JSON, text and SVG, written atomically         src/output/
//!   tracer         the recursion, the ray budget, the whole image      src/tracer/
//!   record         the recorder, the ray tree, the statistics          src/record/
//!   search         the closest hit: list, bounding spheres, BVH        src/search/
//!   stages         the lecture's stages and the kernels that compute them src/stages/
//!   scene          camera, lights, materials, textures; JSON, NFF, OBJ src/scene/
//!   geometry       shapes, their intersection formulas, their bounds   src/geometry/
//!   ground         vectors, rays, errors                              src/ground/
//! ```
//!
//! Vocabulary, used the same way in the code, the lessons and `whitted explain`: `e` ray
//! origin, `d` unit ray direction, `t` ray parameter, `p` hit point, `n` unit normal facing
//! the incoming ray, `L` unit vector to a light, `V` unit vector to the viewer, `R` mirror
//! direction, `T` refracted direction, `ηi`/`ηt` indices of refraction on the incoming and
//! outgoing side, `ηr = ηi/ηt`, `Kd`/`Ks`/`Kt` diffuse, reflection and transmission
//! coefficients.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod ground;

pub mod geometry;

pub mod scene;

pub mod stages;

pub mod search;

pub mod record;

pub mod tracer;

pub mod output;

pub mod teach;

pub mod coursework;

#[cfg(feature = "cli")]
pub mod serve;

#[cfg(feature = "cli")]
pub mod cli;

pub use ground::error::{Error, Result};
pub use record::raytree::{PixelTree, RayNode, TreeRecorder};
pub use record::recorder::{NoRecorder, Recorder};
pub use scene::Scene;
pub use search::Accel;
pub use stages::Stages;
pub use tracer::Tracer;
