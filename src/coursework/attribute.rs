//! From a difference in a ray tree to the call that caused it.
//!
//! The first quantity that differs between the reference's tree and the student's names a
//! ray and what differs at it; the method that computed it is called again, the student's
//! and the reference's, with the reference's inputs at that ray. If the two answers agree,
//! the difference was a rounding difference upstream that the scene made larger (a ray
//! that grazes an edge, a refraction near the critical angle), and it is no mistake of the
//! student's. If they do not, the call, its inputs and both answers are the finding.

use crate::geometry::polygon::Polygon;
use crate::geometry::{Shape, SurfacePoint};
use crate::ground::math::{Color, Vec3, UNIT_ROUNDOFF};
use crate::ground::ray::{Ray, RayKind};
use crate::record::raytree::{PixelTree, RayNode};
use crate::record::recorder::Outcome;
use crate::scene::light::to_light;
use crate::scene::Scene;
use crate::stages::kernels::Robust;
use crate::stages::refraction::facing;
use crate::stages::shading::LightAtPoint;
use crate::stages::{Shadows, Stages};
use crate::teach::diff::{find, Difference, Quantity, Tolerances};

use super::call::Call;
use super::compare::{compare, Tolerance, Verdict, Wrong};
use super::guard::Guarded;

/// What a difference comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum Blame {
    /// A call whose answer is wrong for the reference's inputs.
    Mistake(Box<Call>, Wrong),
    /// A call whose answer departs from the lecture without changing a colour.
    Note(String),
    /// No call answers differently: rounding, amplified.
    Amplified,
    /// A quantity no method of an assignment computes.
    Unexplained,
}

/// The reference's hit point of `node`, rebuilt from its ray and the object it hit.
#[must_use]
pub fn surface_of(scene: &Scene, node: &RayNode) -> Option<SurfacePoint> {
    let hit = node.hit.as_ref()?;
    let ray = Ray {
        origin: node.origin,
        direction: node.direction?,
    };
    let shape = &scene.objects.get(hit.object_index)?.shape;
    let shape_hit = Robust.intersect(shape, &ray, f64::INFINITY)?;
    Some(Robust.surface_point(shape, &ray, &shape_hit))
}

/// Calls `call` with both stages; the blame if they answer differently.
fn judge<K: Stages>(call: Call, student: &K, tolerance: &Tolerance) -> Option<Blame> {
    let reference = call.run(&Robust);
    let yours = call.run(student);
    match compare(&call, &yours, &reference, false, tolerance) {
        Verdict::Right => None,
        Verdict::Note(text) => Some(Blame::Note(text)),
        Verdict::Wrong(mut wrong) => {
            wrong.hint = super::catch::hint_asking(&call, &yours, &reference, student);
            Some(Blame::Mistake(Box::new(call), wrong))
        }
    }
}

/// The closest-hit search of the ray of `node`, object by object, as the object list runs
/// it: the first object the two stages answer differently for.
fn search<K: Stages>(scene: &Scene, node: &RayNode, student: &K, tolerance: &Tolerance) -> Blame {
    let Some(direction) = node.direction else {
        return Blame::Unexplained;
    };
    let ray = Ray {
        origin: node.origin,
        direction,
    };
    let mut t_max = f64::INFINITY;
    for object in &scene.objects {
        // Cylinders, cones, triangles and concave polygons are no assignment's: no call
        // names a mistake in their tests, but a student's test that answers otherwise is
        // no rounding either.
        let call = match &object.shape {
            Shape::Sphere(sphere) => Some(Call::IntersectSphere {
                ray,
                sphere: *sphere,
                t_max,
            }),
            Shape::Polygon(polygon) if polygon.convex => Some(Call::IntersectPolygon {
                ray,
                polygon: polygon.clone(),
                t_max,
            }),
            _ => None,
        };
        match call {
            Some(call) => {
                if let Some(blame) = judge(call, student, tolerance) {
                    return blame;
                }
            }
            None if !same_hit(&object.shape, &ray, t_max, student) => return Blame::Unexplained,
            None => {}
        }
        if let Some(hit) = Robust.intersect(&object.shape, &ray, t_max) {
            t_max = hit.t;
        }
    }
    Blame::Amplified
}

/// True when the student's stages (behind the guard) and the reference's find the same
/// hit of `shape`, or both none: `t` within the tree diff's tolerance for `t`,
/// `k · u · max(1, |t|)`.
fn same_hit<K: Stages>(shape: &Shape, ray: &Ray, t_max: f64, student: &K) -> bool {
    let guard = Guarded::new(student);
    let yours = guard.intersect(shape, ray, t_max).map(|h| h.t);
    let reference = Robust.intersect(shape, ray, t_max).map(|h| h.t);
    match (yours, reference) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            let k = Tolerances::default().get(Quantity::T);
            (a - b).abs() <= k * UNIT_ROUNDOFF * a.abs().max(b.abs()).max(1.0)
        }
        _ => false,
    }
}

/// The shadow ray of light `light` from the hit of `parent`, as the reference spawns it.
fn reference_shadow_ray(scene: &Scene, parent: &RayNode, light: usize) -> Option<(Ray, f64)> {
    let surface = surface_of(scene, parent)?;
    let light = &scene.lights[light];
    let (towards, _) = to_light(surface.point, light)?;
    Robust.shadow_ray(Robust.spawn(&surface, towards), light)
}

/// The shadow search of a shadow ray: where it goes and stops, the intersection tests along
/// the reference's shadow ray (a wrong test), then along the student's own (a ray that
/// meets the surface it starts on: shadow acne), then the filter of each surface crossed.
fn shadow_search<K: Stages>(
    scene: &Scene,
    parent: &RayNode,
    theirs: Option<&RayNode>,
    light: usize,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let Some((ray, t_max)) = reference_shadow_ray(scene, parent, light) else {
        return Blame::Unexplained;
    };
    let position = scene.lights[light].position;
    let call = Call::ShadowRay {
        origin: ray.origin,
        light: position,
    };
    if let Some(blame) = judge(call, student, tolerance) {
        return blame;
    }
    if let Some(blame) = shadow_tests(scene, &ray, t_max, student, tolerance) {
        return blame;
    }
    if let Some(own) = theirs.and_then(|n| Some(Ray::new(n.origin, n.direction?))) {
        let reach = (position - own.origin).length() * crate::stages::shadow::SHADOW_REACH;
        if let Some(blame) = shadow_tests(scene, &own, reach, student, tolerance) {
            return blame;
        }
    }
    for object in &scene.objects {
        let mut crossed = false;
        Robust.crossings(&object.shape, &ray, t_max, |_| crossed = true);
        if crossed {
            let kt = scene.materials[object.material].kt;
            if let Some(blame) = judge(Call::ShadowFilter { kt }, student, tolerance) {
                return blame;
            }
        }
    }
    Blame::Amplified
}

/// The student's intersection tests of the spheres and convex polygons along a shadow ray.
fn shadow_tests<K: Stages>(
    scene: &Scene,
    ray: &Ray,
    t_max: f64,
    student: &K,
    tolerance: &Tolerance,
) -> Option<Blame> {
    scene.objects.iter().find_map(|object| {
        let call = match &object.shape {
            Shape::Sphere(sphere) => Call::IntersectSphere {
                ray: *ray,
                sphere: *sphere,
                t_max,
            },
            Shape::Polygon(polygon @ Polygon { convex: true, .. }) => Call::IntersectPolygon {
                ray: *ray,
                polygon: polygon.clone(),
                t_max,
            },
            _ => return None,
        };
        judge(call, student, tolerance)
    })
}

/// Where a secondary ray of `parent`'s hit leaving along `direction` starts.
fn spawn<K: Stages>(
    scene: &Scene,
    parent: &RayNode,
    direction: Vec3,
    student: &K,
    tolerance: &Tolerance,
) -> Option<Blame> {
    let surface = surface_of(scene, parent)?;
    judge(Call::SpawnOrigin { surface, direction }, student, tolerance)
}

/// A shadow ray that starts or goes elsewhere: where it starts, then where it goes.
fn shadow_ray<K: Stages>(
    scene: &Scene,
    parent: &RayNode,
    light: usize,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let (Some(hit), Some((ray, _))) = (&parent.hit, reference_shadow_ray(scene, parent, light))
    else {
        return Blame::Unexplained;
    };
    let Some((towards, _)) = to_light(hit.point, &scene.lights[light]) else {
        return Blame::Unexplained;
    };
    if let Some(blame) = spawn(scene, parent, towards, student, tolerance) {
        return blame;
    }
    let call = Call::ShadowRay {
        origin: ray.origin,
        light: scene.lights[light].position,
    };
    judge(call, student, tolerance).unwrap_or(Blame::Amplified)
}

/// The local intensity of `node`: its ambient term, then each light's.
fn local<K: Stages>(scene: &Scene, node: &RayNode, student: &K, tolerance: &Tolerance) -> Blame {
    let (Some(hit), Some(direction)) = (&node.hit, node.direction) else {
        return Blame::Unexplained;
    };
    let material = scene.material_of(hit.object_index);
    let ambient = Call::Ambient {
        ia: scene.ambient,
        kd: material.kd,
        color: hit.surface_color,
    };
    if let Some(blame) = judge(ambient, student, tolerance) {
        return blame;
    }
    for shadow in node.children.iter().filter(|c| c.kind == RayKind::Shadow) {
        let Some(index) = shadow.light else { continue };
        let Some((l, _)) = to_light(hit.point, &scene.lights[index]) else {
            continue;
        };
        if shadow.color == Color::ZERO {
            continue;
        }
        let at = LightAtPoint {
            n: hit.normal,
            l,
            v: -direction,
            kd: material.kd,
            color: hit.surface_color,
            specular: material.specular,
            shininess: material.shininess,
            reaching: shadow.color,
        };
        if let Some(blame) = judge(Call::LightIntensity(at), student, tolerance) {
            return blame;
        }
    }
    Blame::Amplified
}

/// The sum `Il + Ks·Is + Kt·It` at `node`, with the weights the tracer used (on total
/// internal reflection the reflection carries `Ks + Kt`).
fn sum<K: Stages>(scene: &Scene, node: &RayNode, student: &K, tolerance: &Tolerance) -> Blame {
    let (Some(hit), Some(il)) = (&node.hit, node.local) else {
        return Blame::Unexplained;
    };
    let material = scene.material_of(hit.object_index);
    let child = |kind: RayKind| node.children.iter().find(|c| c.kind == kind);
    let tir =
        child(RayKind::Refraction).is_some_and(|c| c.outcome == Outcome::TotalInternalReflection);
    let (ks, kt) = if tir {
        let own = if scene
            .effects
            .is_on(crate::scene::effects::Effect::Reflection)
        {
            material.ks
        } else {
            0.0
        };
        (own + material.kt, 0.0)
    } else {
        (material.ks, material.kt)
    };
    let color_of = |kind| child(kind).map_or(Color::ZERO, |c| c.color);
    let call = Call::Combine {
        il,
        ks,
        is: color_of(RayKind::Reflection),
        kt,
        it: color_of(RayKind::Refraction),
    };
    judge(call, student, tolerance).unwrap_or(Blame::Amplified)
}

/// The rays a difference is about: the ray in the reference's tree (or, when only the
/// student's has it, the student's), its parent in the reference's tree, and the same ray
/// in the student's tree.
struct Place<'t> {
    node: &'t RayNode,
    parent: Option<&'t RayNode>,
    theirs: Option<&'t RayNode>,
}

impl<'t> Place<'t> {
    fn of(difference: &Difference, reference: &'t PixelTree, yours: &'t PixelTree) -> Option<Self> {
        let found = match (difference.a_id, difference.b_id) {
            (Some(id), _) => find(reference, id),
            (None, Some(id)) => find(yours, id),
            (None, None) => None,
        }?;
        // Everything before the first difference agrees, so the parents have the same id.
        let parent = found
            .parent
            .and_then(|p| find(reference, p.id))
            .map(|f| f.node);
        let theirs = difference
            .b_id
            .and_then(|id| find(yours, id))
            .map(|f| f.node);
        Some(Self {
            node: found.node,
            parent,
            theirs,
        })
    }
}

/// The blame for `difference`, the first between `reference` (tree A) and `yours` (B).
pub fn attribute<K: Stages>(
    difference: &Difference,
    reference: &PixelTree,
    yours: &PixelTree,
    scene: &Scene,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let Some(place) = Place::of(difference, reference, yours) else {
        return Blame::Unexplained;
    };
    match place.node.kind {
        RayKind::Shadow => {
            shadow_difference(&place, difference.quantity, scene, student, tolerance)
        }
        kind => ray_difference(&place, kind, difference.quantity, scene, student, tolerance),
    }
}

/// A difference at a shadow ray: whether it is shot, where it starts and goes, what it
/// lets through.
fn shadow_difference<K: Stages>(
    place: &Place<'_>,
    quantity: Quantity,
    scene: &Scene,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let (Some(parent), Some(light)) = (place.parent, place.node.light) else {
        return Blame::Unexplained;
    };
    match quantity {
        Quantity::Rays => {
            let Some(hit) = &parent.hit else {
                return Blame::Unexplained;
            };
            let Some((l, _)) = to_light(hit.point, &scene.lights[light]) else {
                return Blame::Unexplained;
            };
            let call = Call::ShootsShadowRay { n: hit.normal, l };
            judge(call, student, tolerance).unwrap_or(Blame::Amplified)
        }
        Quantity::Origin | Quantity::Direction => {
            shadow_ray(scene, parent, light, student, tolerance)
        }
        Quantity::Outcome | Quantity::Transmittance | Quantity::Blocker | Quantity::Color => {
            shadow_search(scene, parent, place.theirs, light, student, tolerance)
        }
        // What a light adds to the pixel is its term of the local intensity, weighed.
        Quantity::Contribution => local(scene, parent, student, tolerance),
        _ => Blame::Unexplained,
    }
}

/// A difference at a viewing, reflection or refraction ray.
fn ray_difference<K: Stages>(
    place: &Place<'_>,
    kind: RayKind,
    quantity: Quantity,
    scene: &Scene,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let (node, parent) = (place.node, place.parent);
    let tir = Outcome::TotalInternalReflection;
    let tir_either = node.outcome == tir || place.theirs.map(|n| n.outcome) == Some(tir);
    match (kind, quantity) {
        (RayKind::Reflection | RayKind::Refraction, Quantity::Origin) => {
            match (parent, node.direction) {
                (Some(p), Some(d)) => {
                    spawn(scene, p, d, student, tolerance).unwrap_or(Blame::Amplified)
                }
                _ => Blame::Unexplained,
            }
        }
        (RayKind::Reflection, Quantity::Direction) => {
            let Some((d, n)) = parent.and_then(|p| Some((p.direction?, p.hit.as_ref()?.normal)))
            else {
                return Blame::Unexplained;
            };
            judge(Call::Reflect { d, n }, student, tolerance).unwrap_or(Blame::Amplified)
        }
        (RayKind::Refraction, Quantity::Direction) => refraction(parent, node, student, tolerance),
        (RayKind::Refraction, Quantity::Outcome) if tir_either => {
            refraction(parent, node, student, tolerance)
        }
        (_, Quantity::Outcome | Quantity::Object | Quantity::T | Quantity::Point) => {
            search(scene, node, student, tolerance)
        }
        (_, Quantity::Normal | Quantity::Inside) => normal(scene, node, student, tolerance),
        (_, Quantity::Local) => local(scene, node, student, tolerance),
        (_, Quantity::Color | Quantity::Contribution) if node.hit.is_some() => {
            match local(scene, node, student, tolerance) {
                Blame::Amplified => sum(scene, node, student, tolerance),
                other => other,
            }
        }
        (_, Quantity::Weight) => weight(scene, parent, student, tolerance),
        _ => Blame::Unexplained,
    }
}

/// The normal at `node`'s hit: the sphere's normal, or the search that found the hit.
fn normal<K: Stages>(scene: &Scene, node: &RayNode, student: &K, tolerance: &Tolerance) -> Blame {
    let Some(hit) = &node.hit else {
        return Blame::Unexplained;
    };
    match &scene.objects[hit.object_index].shape {
        Shape::Sphere(sphere) => judge(
            Call::SphereNormal {
                sphere: *sphere,
                p: hit.point,
            },
            student,
            tolerance,
        )
        .unwrap_or(Blame::Amplified),
        _ => search(scene, node, student, tolerance),
    }
}

/// A child's weight: the recursion's weights at the parent (again with `Ks + Kt` on total
/// internal reflection), then whether the parent's refraction was a total internal
/// reflection.
fn weight<K: Stages>(
    scene: &Scene,
    parent: Option<&RayNode>,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let Some(p) = parent else {
        return Blame::Unexplained;
    };
    let Some(hit) = &p.hit else {
        return Blame::Unexplained;
    };
    let material = scene.material_of(hit.object_index);
    let (ks, kt) = (material.ks, material.kt);
    let call = Call::Weights {
        weight: p.weight,
        ks,
        kt,
    };
    if let Some(blame) = judge(call, student, tolerance) {
        return blame;
    }
    let tir = p
        .children
        .iter()
        .any(|c| c.kind == RayKind::Refraction && c.outcome == Outcome::TotalInternalReflection);
    if tir {
        let call = Call::Weights {
            weight: p.weight,
            ks: ks + kt,
            kt: 0.0,
        };
        if let Some(blame) = judge(call, student, tolerance) {
            return blame;
        }
    }
    refraction_of_parent(parent, student, tolerance)
}

/// The refraction ray `node` of `parent`: Snell's law at the boundary.
fn refraction<K: Stages>(
    parent: Option<&RayNode>,
    node: &RayNode,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let (Some(p), Some(snell)) = (parent, node.snell) else {
        return Blame::Unexplained;
    };
    let (Some(d), Some(hit)) = (p.direction, &p.hit) else {
        return Blame::Unexplained;
    };
    // The unit is given the normal on the outside of the surface.
    let n = if hit.inside { -hit.normal } else { hit.normal };
    let call = Call::Refract {
        d,
        n,
        eta_i: snell.eta_i,
        eta_t: snell.eta_t,
    };
    judge(call, student, tolerance).unwrap_or(Blame::Amplified)
}

/// A reflection's weight changes when its sibling's refraction is (or is not) a total
/// internal reflection: the parent's refraction decides it.
fn refraction_of_parent<K: Stages>(
    parent: Option<&RayNode>,
    student: &K,
    tolerance: &Tolerance,
) -> Blame {
    let Some(p) = parent else {
        return Blame::Unexplained;
    };
    match p.children.iter().find(|c| c.kind == RayKind::Refraction) {
        Some(node) => refraction(Some(p), node, student, tolerance),
        None => Blame::Unexplained,
    }
}

/// The ray of the reference's tree where `call` was made, if it can be told from the call.
#[must_use]
pub fn ray_of_call<'t>(tree: &'t PixelTree, call: &Call) -> Option<&'t RayNode> {
    let close =
        |a: Vec3, b: Vec3| (a - b).abs().max_element() <= 1e-12 * (1.0 + a.abs().max_element());
    let child_of = |d: Vec3, n: Vec3, kind: RayKind| {
        tree.nodes()
            .find(|p| {
                p.direction.is_some_and(|x| close(x, d))
                    && p.hit.as_ref().is_some_and(|h| close(h.normal, n))
            })
            .and_then(|p| p.children.iter().find(|c| c.kind == kind))
    };
    match call {
        Call::IntersectSphere { ray, .. } | Call::IntersectPolygon { ray, .. } => {
            tree.nodes().find(|n| {
                close(n.origin, ray.origin) && n.direction.is_some_and(|d| close(d, ray.direction))
            })
        }
        Call::SphereNormal { p, .. } => tree
            .nodes()
            .find(|n| n.hit.as_ref().is_some_and(|h| close(h.point, *p))),
        Call::Reflect { d, n } => child_of(*d, *n, RayKind::Reflection),
        Call::Refract { d, n, .. } => child_of(*d, facing(*d, *n), RayKind::Refraction),
        Call::ShadowRay { origin, .. } => tree
            .nodes()
            .find(|n| n.kind == RayKind::Shadow && close(n.origin, *origin)),
        Call::SpawnOrigin { surface, .. } => tree.nodes().find(|n| {
            n.hit
                .as_ref()
                .is_some_and(|h| close(h.point, surface.point))
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::cylinder::Cylinder;
    use crate::search::ObjectList;
    use crate::teach::diff::diff_trees;
    use crate::tracer::Tracer;

    /// A cylinder test that finds the reference's hit a little too far.
    struct FarCylinder;
    crate::reference_stages!(
        FarCylinder: Viewing,
        SphereIntersection,
        PolygonIntersection,
        Spawning,
        Shading,
        Shadows,
        Reflection,
        Refraction,
        Recursion
    );
    impl crate::stages::ShapeIntersection for FarCylinder {
        fn intersect_cylinder(&self, ray: &Ray, cylinder: &Cylinder, t_max: f64) -> Option<f64> {
            Robust
                .intersect_cylinder(ray, cylinder, t_max)
                .map(|t| t + 0.01)
        }
    }

    #[test]
    fn a_students_test_of_a_shape_no_assignment_sets_is_no_rounding() {
        let scene = crate::scene::load(std::path::Path::new("scenes/shapes.json")).unwrap();
        let tracer = Tracer::new(&scene);
        let is_cylinder = |i: usize| matches!(scene.objects[i].shape, Shape::Cylinder(_));
        let (w, h) = (scene.camera.width, scene.camera.height);
        let pixel = (0..h)
            .step_by(4)
            .flat_map(|y| (0..w).step_by(4).map(move |x| (x, y)))
            .find(|&(x, y)| {
                let tree = trace(&tracer, &Robust, x, y);
                tree.samples[0]
                    .hit
                    .as_ref()
                    .is_some_and(|hit| is_cylinder(hit.object_index))
            })
            .expect("a pixel of scenes/shapes.json sees the cylinder");
        let reference = trace(&tracer, &Robust, pixel.0, pixel.1);
        let yours = trace(&tracer, &Guarded::new(&FarCylinder), pixel.0, pixel.1);
        let diff = diff_trees(&reference, &yours, &Tolerances::default());
        let first = diff.first().expect("the hit moved");
        assert_eq!(first.quantity, Quantity::T, "{first}");
        let blame = attribute(
            first,
            &reference,
            &yours,
            &scene,
            &FarCylinder,
            &Tolerance::default(),
        );
        assert_eq!(blame, Blame::Unexplained);
        // The reference's own stages explain nothing either way: they agree everywhere.
        assert!(diff_trees(&reference, &reference, &Tolerances::default()).is_same());
    }

    fn trace<K: Stages>(tracer: &Tracer<'_>, kernels: &K, x: u32, y: u32) -> PixelTree {
        let mut recorder = crate::record::raytree::TreeRecorder::new(tracer.scene);
        tracer.trace_pixel_with(kernels, &ObjectList, x, y, &mut recorder);
        recorder.trees.remove(0)
    }
}
