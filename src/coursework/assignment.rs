//! The assignments a course can set: which unit of the stages ([`crate::stages`]) the
//! student writes, whole, the lesson that teaches it, the formulas of the catalogue it
//! computes and the scenes the student's work is rendered in.

use std::fmt;

use serde::{Deserialize, Serialize};

/// One assignment: a stage of the algorithm the student writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Assignment {
    /// Ray-sphere intersection and the sphere's normal (slides 15-16).
    Sphere,
    /// Ray-polygon intersection: the plane, then the edges (slides 17-20).
    Polygon,
    /// The local intensity: the ambient term and each light's term (slide 8).
    Shading,
    /// Shadow rays: whether to shoot one, and where it goes (slides 22-24).
    Shadows,
    /// The mirror direction: the pseudocode's "compute reflection direction" (slide 12).
    Reflection,
    /// Snell's law and total internal reflection (slides 25-26).
    Refraction,
    /// What a ray brings back: the pseudocode's `color = Il + Ks·Is + Kt·It` (slide 12).
    Recursion,
}

/// One method of a stage's unit ([`crate::stages`]) that an assignment asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// `SphereIntersection::intersect_sphere`.
    IntersectSphere,
    /// `SphereIntersection::sphere_normal`.
    SphereNormal,
    /// `Spawning::spawn_origin`.
    SpawnOrigin,
    /// `PolygonIntersection::intersect_polygon`.
    IntersectPolygon,
    /// `Shading::ambient`.
    Ambient,
    /// `Shading::light_intensity`.
    LightIntensity,
    /// `Shadows::shoots_shadow_ray`.
    ShootsShadowRay,
    /// `Shadows::shadow_ray`.
    ShadowRay,
    /// `Shadows::shadow_filter`.
    ShadowFilter,
    /// `Reflection::reflect`.
    Reflect,
    /// `Refraction::refract`.
    Refract,
    /// `Recursion::weights`.
    Weights,
    /// `Recursion::combine`.
    Combine,
}

impl Method {
    /// Every method, in the order of the lessons.
    pub const ALL: [Method; 13] = [
        Self::IntersectSphere,
        Self::SphereNormal,
        Self::SpawnOrigin,
        Self::IntersectPolygon,
        Self::Ambient,
        Self::LightIntensity,
        Self::ShootsShadowRay,
        Self::ShadowRay,
        Self::ShadowFilter,
        Self::Reflect,
        Self::Refract,
        Self::Weights,
        Self::Combine,
    ];

    /// The method's name in its unit's trait and in case files.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::IntersectSphere => "intersect_sphere",
            Self::SphereNormal => "sphere_normal",
            Self::SpawnOrigin => "spawn_origin",
            Self::IntersectPolygon => "intersect_polygon",
            Self::Ambient => "ambient",
            Self::LightIntensity => "light_intensity",
            Self::ShootsShadowRay => "shoots_shadow_ray",
            Self::ShadowRay => "shadow_ray",
            Self::ShadowFilter => "shadow_filter",
            Self::Reflect => "reflect",
            Self::Refract => "refract",
            Self::Weights => "weights",
            Self::Combine => "combine",
        }
    }

    /// The trait of the stage's unit that the method belongs to.
    #[must_use]
    pub fn unit(self) -> &'static str {
        match self {
            Self::IntersectSphere | Self::SphereNormal => "SphereIntersection",
            Self::SpawnOrigin => "Spawning",
            Self::IntersectPolygon => "PolygonIntersection",
            Self::Ambient | Self::LightIntensity => "Shading",
            Self::ShootsShadowRay | Self::ShadowRay | Self::ShadowFilter => "Shadows",
            Self::Reflect => "Reflection",
            Self::Refract => "Refraction",
            Self::Weights | Self::Combine => "Recursion",
        }
    }

    /// The method named `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The ids of the catalogue's formulas (`src/teach/explain/formulas.rs`) it computes.
    #[must_use]
    pub fn formulas(self) -> &'static [&'static str] {
        match self {
            Self::IntersectSphere => &["sphere.quadratic", "sphere.discriminant", "sphere.roots"],
            Self::SphereNormal => &["sphere.normal"],
            Self::IntersectPolygon => &[
                "polygon.normal",
                "polygon.plane",
                "polygon.edge_normal",
                "polygon.edge_test",
            ],
            Self::Ambient => &["shading.ambient"],
            Self::LightIntensity => &["shading.diffuse", "shading.highlight", "shading.light"],
            Self::ShootsShadowRay => &["shadow.facing"],
            Self::SpawnOrigin => &["ray.spawn"],
            Self::ShadowRay => &["light.direction"],
            Self::ShadowFilter => &["shadow.transmittance"],
            Self::Reflect => &["reflection.direction"],
            Self::Refract => &[
                "refraction.indices",
                "refraction.cos_i",
                "refraction.radicand",
                "refraction.direction",
            ],
            Self::Weights => &["recursion.weight"],
            Self::Combine => &["recursion.sum"],
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Assignment {
    /// Every assignment, in the order of the lessons.
    pub const ALL: [Assignment; 7] = [
        Self::Sphere,
        Self::Polygon,
        Self::Shading,
        Self::Shadows,
        Self::Reflection,
        Self::Refraction,
        Self::Recursion,
    ];

    /// The name used on the command line, in case files and in the template.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Sphere => "sphere",
            Self::Polygon => "polygon",
            Self::Shading => "shading",
            Self::Shadows => "shadows",
            Self::Reflection => "reflection",
            Self::Refraction => "refraction",
            Self::Recursion => "recursion",
        }
    }

    /// The assignment named `name`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }

    /// What the student writes, in a few words.
    #[must_use]
    pub fn title(self) -> &'static str {
        match self {
            Self::Sphere => {
                "ray-sphere intersection, the sphere's normal, and where a secondary ray starts"
            }
            Self::Polygon => "ray-polygon intersection",
            Self::Shading => "the local intensity: ambient and each light's term",
            Self::Shadows => {
                "shadow rays: whether to shoot one, where it goes, and how a transparent blocker \
                 filters the light"
            }
            Self::Reflection => "the mirror direction",
            Self::Refraction => {
                "Snell's law: the normal turned to face the ray, the refracted direction, and \
                 total internal reflection"
            }
            Self::Recursion => {
                "the recursion: the weights of the child rays, and color = Il + Ks·Is + Kt·It"
            }
        }
    }

    /// The methods the student writes: every method of the assignment's unit (the sphere's
    /// test comes with where a secondary ray starts, since the two together decide whether a
    /// ray meets its own surface again).
    #[must_use]
    pub fn methods(self) -> &'static [Method] {
        match self {
            Self::Sphere => &[
                Method::IntersectSphere,
                Method::SphereNormal,
                Method::SpawnOrigin,
            ],
            Self::Polygon => &[Method::IntersectPolygon],
            Self::Shading => &[Method::Ambient, Method::LightIntensity],
            Self::Shadows => &[
                Method::ShootsShadowRay,
                Method::ShadowRay,
                Method::ShadowFilter,
            ],
            Self::Reflection => &[Method::Reflect],
            Self::Refraction => &[Method::Refract],
            Self::Recursion => &[Method::Weights, Method::Combine],
        }
    }

    /// The lesson that teaches it (a file under `lessons/`).
    #[must_use]
    pub fn lesson(self) -> &'static str {
        match self {
            Self::Sphere => "02-ray-sphere-intersection.md",
            Self::Polygon => "03-ray-polygon-intersection.md",
            Self::Shading => "04-local-illumination.md",
            Self::Shadows => "05-shadows.md",
            Self::Reflection => "06-reflection.md",
            Self::Refraction => "07-refraction.md",
            Self::Recursion => "08-recursion-and-the-ray-tree.md",
        }
    }

    /// The scene `render`, `trace` and `explain` use when none is given.
    #[must_use]
    pub fn scene(self) -> &'static str {
        match self {
            Self::Sphere => "scenes/coursework/spheres.json",
            Self::Polygon => "scenes/lessons/03-polygon.json",
            Self::Shading => "scenes/lessons/04-local.json",
            Self::Shadows => "scenes/shadows.json",
            Self::Reflection => "scenes/lessons/06-reflection.json",
            Self::Refraction => "scenes/lessons/07-refraction.json",
            Self::Recursion => "scenes/lessons/08-recursion.json",
        }
    }
}

impl fmt::Display for Assignment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teach::explain::formulas::CATALOGUE;

    #[test]
    fn names_go_both_ways_and_formulas_are_in_the_catalogue() {
        for assignment in Assignment::ALL {
            assert_eq!(Assignment::from_name(assignment.name()), Some(assignment));
            for method in assignment.methods() {
                assert_eq!(Method::from_name(method.name()), Some(*method));
                for id in method.formulas() {
                    assert!(CATALOGUE.iter().any(|f| f.id == *id), "{id}");
                }
            }
        }
        assert_eq!(Assignment::from_name("spheres"), None);
    }

    #[test]
    fn an_assignment_is_whole_units() {
        for assignment in Assignment::ALL {
            for method in assignment.methods() {
                let unit = method.unit();
                for other in Method::ALL.iter().filter(|m| m.unit() == unit) {
                    assert!(
                        assignment.methods().contains(other),
                        "{assignment} sets {method} of {unit} but not {other}"
                    );
                }
            }
        }
    }

    #[test]
    fn every_method_belongs_to_one_assignment() {
        for method in Method::ALL {
            let owners = Assignment::ALL
                .iter()
                .filter(|a| a.methods().contains(&method))
                .count();
            assert_eq!(owners, 1, "{method}");
        }
    }
}
