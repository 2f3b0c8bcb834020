//! The scene: what the tracer sees, built from a JSON scene file or an NFF file (see
//! `scenes/README.md`).
//!
//! Data flows one way: [`load`] turns a file into a checked [`Scene`]; the tracer only
//! reads it.
//!
//! The loading, a file each: `file` is the format as serde reads it, `check` the limits
//! and the collector of problems and warnings, `build` the checked runtime scene, `image`
//! the reading of image textures within their limits, `read`
//! the reading and parsing with every error located in the file, and [`spans`] where each
//! JSON path's value stands in the text. `nff` reads Haines' Neutral File Format into the
//! same serde types; `shapes` builds the triangles, cylinders and cones, `mesh` the
//! triangles of an OBJ file.

mod build;
pub mod camera;
mod check;
pub mod effects;
mod file;
pub mod image;
pub mod light;
pub mod material;
mod mesh;
pub mod nff;
mod obj;
mod read;
mod shapes;
pub mod spans;
pub mod texture;
mod write;

use std::path::PathBuf;

use crate::geometry::Shape;
use crate::ground::error::{Error, Problem, Result};
use crate::ground::math::Color;
use crate::scene::camera::Camera;
use crate::scene::effects::{Effect, EffectPlan, Effects};
use crate::scene::light::PointLight;
use crate::scene::material::Material;

pub use check::{
    LoadOptions, MAX_COEFFICIENT, MAX_COORDINATE, MAX_DEPTH_LIMIT, MAX_INTENSITY, MAX_IOR,
    MAX_MESH_BYTES, MAX_PIXELS, MAX_PIXELS_LIMIT, MAX_POLYGON_VERTICES, MAX_SCENE_BYTES,
    MAX_TEXTURE_PIXELS, MAX_TRIANGLES,
};
pub use read::{load, load_with, parse, parse_with, read_limited, read_text, read_text_limited};

/// The default ray budget of a pixel (`max_rays_per_pixel`): far more than any shipped
/// scene needs (the deepest takes a few thousand), small enough that an exploding tree
/// ends in seconds.
pub const DEFAULT_MAX_RAYS_PER_PIXEL: u64 = 1_000_000;

/// One object of the scene: a named shape made of a material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// Its name (from the file, or `"sphere 2"` after its kind and index).
    pub name: String,
    /// Its geometry.
    pub shape: Shape,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// A checked scene, ready to trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it came from, if any.
    pub path: Option<PathBuf>,
    /// The camera and image size.
    pub camera: Camera,
    /// Colour of rays that hit nothing.
    pub background: Color,
    /// Ambient light `Ia`.
    pub ambient: Color,
    /// Deepest ray allowed; the viewing ray has depth 1.
    pub max_depth: u32,
    /// Rays whose weight falls below this are not traced (the lecture's MinWeight).
    pub min_weight: f64,
    /// The most rays one pixel may trace, all kinds and samples together; branches beyond
    /// it are not traced ([`crate::record::recorder::Outcome::Budget`]).
    pub max_rays: u64,
    /// The effects simulated, and why the others are off.
    pub effects: EffectPlan,
    /// Point lights.
    pub lights: Vec<PointLight>,
    /// Materials, referenced by index.
    pub materials: Vec<Material>,
    /// The objects.
    pub objects: Vec<Object>,
    /// The OBJ files the meshes were read from, each with the JSON path of its object
    /// (`objects[2]`).
    pub mesh_files: Vec<(PathBuf, String)>,
    /// What looks wrong but does not stop the render (kd + ks + kt > 1, a light inside an
    /// opaque object, ...), located in the file; the command line prints them as
    /// `warning: ...`.
    pub warnings: Vec<Problem>,
}

impl Scene {
    /// Checks that pixel `(x, y)` is in the image.
    ///
    /// # Errors
    /// [`Error::Usage`] naming the pixel and the image's size.
    pub fn check_pixel(&self, (x, y): (u32, u32)) -> Result<()> {
        let (w, h) = (self.camera.width, self.camera.height);
        if x >= w || y >= h {
            return Err(Error::Usage(format!(
                "pixel {x},{y} is outside the {w}×{h} image; x must be 0..={} and y 0..={}",
                w.saturating_sub(1),
                h.saturating_sub(1)
            )));
        }
        Ok(())
    }

    /// The material of object `index`.
    #[must_use]
    pub fn material_of(&self, index: usize) -> &Material {
        &self.materials[self.objects[index].material]
    }

    /// The effects this scene's contents call for, whatever it lists.
    #[must_use]
    pub fn used_effects(lights: &[PointLight], materials: &[&Material]) -> Effects {
        let mut used = Effects::NONE;
        if !lights.is_empty() {
            used = used.with(Effect::Shadows);
        }
        if materials.iter().any(|m| m.ks > 0.0) {
            used = used.with(Effect::Reflection);
        }
        if materials.iter().any(|m| m.kt > 0.0) {
            used = used.with(Effect::Refraction);
        }
        if materials.iter().any(|m| m.texture.is_some()) {
            used = used.with(Effect::Textures);
        }
        used
    }

    /// What a scene lacks when it does not use `effect`.
    #[must_use]
    pub fn unused_reason(effect: Effect) -> &'static str {
        match effect {
            Effect::Shadows => "the scene has no light",
            Effect::Reflection => "no material has ks > 0",
            Effect::Refraction => "no material has kt > 0",
            Effect::Textures => "no material has a texture",
        }
    }

    /// Every file the scene was read from, with what it is: the scene file itself, each
    /// image texture (in material order), then each mesh's OBJ file. An output must not be
    /// any of them.
    #[must_use]
    pub fn inputs(&self) -> Vec<(PathBuf, String)> {
        let mut inputs: Vec<(PathBuf, String)> = self
            .path
            .iter()
            .map(|p| (p.clone(), "the scene file".to_string()))
            .collect();
        for m in &self.materials {
            if let Some(crate::scene::texture::Texture::Image(image)) = &m.texture {
                inputs.push((
                    image.path.clone(),
                    format!("the texture of material \"{}\"", m.name),
                ));
            }
        }
        for (path, at) in &self.mesh_files {
            inputs.push((path.clone(), format!("the OBJ file of {at}")));
        }
        inputs
    }

    /// A copy with the image resized (the camera's field of view is kept).
    #[must_use]
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.camera.width = width;
        self.camera.height = height;
        self
    }
}
