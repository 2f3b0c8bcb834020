//! The drawings a lecturer makes on the board, drawn by the project from its own numbers:
//! each figure is an SVG computed with the tracer's formulas, so that it cannot disagree
//! with what `whitted explain` prints: the vectors of slide 26's derivation of `T` with
//! its total internal reflection, the roots of the ray-sphere quadratic (slides 15-16), and
//! a shadow ray through a partially transparent blocker (slide 24). `tests/lessons` compares each with the copy under `lessons/images/` byte for
//! byte.

mod camera;
mod polygon;
mod refraction;
mod roots;
mod shadow;
mod svg;

pub use refraction::Boundary;
pub use roots::Case;
pub use shadow::ShadowPath;

use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::Scene;

/// A figure: its file name under `lessons/images/` and its SVG text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Figure {
    /// The file name, `07-refraction-geometry.svg`.
    pub name: &'static str,
    /// The SVG document.
    pub svg: String,
}

/// Lesson 1's camera seen from above, for `scenes/lessons/01-camera.json`: the image's
/// right is the world's `−x`.
#[must_use]
pub fn camera_axes(scene: &Scene) -> Figure {
    Figure {
        name: "01-camera-axes.svg",
        svg: camera::figure(&scene.camera),
    }
}

/// The edge tests of lesson 3 (`scenes/lessons/03-polygon.json`) drawn in the plane of its
/// first polygon, the triangle: the points `pt` of pixels `(103, 67)` (inside), `(103, 15)`
/// (beyond the top vertex) and `(91, 25)` (beside it). `None` when the scene has no
/// polygon.
#[must_use]
pub fn polygon_edges(scene: &Scene) -> Option<Figure> {
    let polygon = scene.objects.iter().find_map(|o| match &o.shape {
        crate::geometry::Shape::Polygon(p) => Some(p),
        _ => None,
    })?;
    let rays: Vec<(String, Ray)> = [(103, 67), (103, 15), (91, 25)]
        .into_iter()
        .map(|(x, y): (u32, u32)| {
            let ray = scene
                .camera
                .viewing_ray(f64::from(x) + 0.5, f64::from(y) + 0.5);
            (format!("pixel ({x}, {y})"), ray)
        })
        .collect();
    Some(Figure {
        name: "03-polygon-edges.svg",
        svg: polygon::figure(polygon, &rays),
    })
}

/// Slide 26's figure: air to glass at 45°, glass to air at 50°.
#[must_use]
pub fn refraction_geometry() -> Figure {
    Figure {
        name: "07-refraction-geometry.svg",
        svg: refraction::figure(),
    }
}

/// The roots of the sphere quadratic for lesson 2's scene (`scenes/lessons/02-sphere.json`):
/// the viewing ray of pixel `(80, 60)`, a ray that starts half a radius above the ball's
/// centre, and the viewing ray shifted up by 1.2 radii, past the ball. `None` when the
/// scene's first object is not a sphere.
#[must_use]
pub fn sphere_roots(scene: &Scene) -> Option<Figure> {
    let crate::geometry::Shape::Sphere(sphere) = &scene.objects.first()?.shape else {
        return None;
    };
    let sphere = *sphere;
    let hit = scene.camera.viewing_ray(80.5, 60.5);
    let inside = Ray::new(
        sphere.center + Vec3::new(0.0, 0.5 * sphere.radius, 0.0),
        hit.direction,
    );
    let miss = Ray::new(
        hit.origin + Vec3::new(0.0, 1.2 * sphere.radius, 0.0),
        hit.direction,
    );
    Some(Figure {
        name: "02-sphere-roots.svg",
        svg: roots::figure(sphere, hit, inside, miss),
    })
}

/// Lesson 5's shadow ray from a floor point to the light through a ball in its way: glass
/// (`Kt = 0.9`) filters it at each of its two crossings, an opaque ball stops it.
#[must_use]
pub fn shadow_through_glass() -> Figure {
    Figure {
        name: "05-shadow-through-glass.svg",
        svg: shadow::figure(),
    }
}
