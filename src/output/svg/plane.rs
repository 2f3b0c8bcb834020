//! The scene slice in scene units: the plane through the eye that holds the (first)
//! viewing ray and the camera's up vector, points projected onto it, where it cuts a
//! polygon, and what each ray becomes in it: a segment from its origin to its hit (or to
//! the light, or far out for a miss), the normal at the hit, a faint rest of a blocked
//! shadow ray beyond its blocker, or a mark where a branch stopped. Nothing here knows
//! about pixels; the views in `slice` scale it onto the page.

use crate::ground::math::Vec3;
use crate::ground::ray::{Ray, RayKind};
use crate::record::raytree::RayNode;
use crate::record::recorder::Outcome;
use crate::scene::Scene;
use crate::stages::choice::KernelChoice;

use super::tree::Placed;

/// The plane of the slice: origin (the eye), right axis (the viewing ray), up axis.
#[derive(Clone, Copy)]
pub(super) struct Plane {
    pub(super) origin: Vec3,
    pub(super) across: Vec3,
    pub(super) up: Vec3,
    pub(super) normal: Vec3,
}

impl Plane {
    pub(super) fn project(&self, p: Vec3) -> (f64, f64) {
        let r = p - self.origin;
        (r.dot(self.across), r.dot(self.up))
    }

    /// The point `s` along the ray from `origin` in direction `d`, projected: the same as
    /// `project(origin + s·d)` on paper, but `origin + s·d` is never formed, so a ray far
    /// from the scene's origin keeps the digits of its short stretch.
    ///
    /// ```text
    /// project(o + s·d) = project(o) + s·(d · across, d · up)
    /// ```
    pub(super) fn project_along(&self, origin: Vec3, d: Vec3, s: f64) -> (f64, f64) {
        let (x, y) = self.project(origin);
        (x + s * d.dot(self.across), y + s * d.dot(self.up))
    }

    pub(super) fn distance(&self, p: Vec3) -> f64 {
        (p - self.origin).dot(self.normal)
    }
}

/// The plane through the eye that contains the viewing ray `d` and the camera's up vector.
///
/// Drawn with the scene's `y` axis (projected) pointing up, so that floors stay level, and
/// the viewing ray going to the right.
pub(super) fn slice_plane(scene: &Scene, d: Vec3) -> Plane {
    let camera = &scene.camera;
    let d = d.try_normalize().unwrap_or(camera.forward);
    let normal = d.cross(camera.up).try_normalize().unwrap_or(camera.right);
    let up = (Vec3::Y - Vec3::Y.dot(normal) * normal)
        .try_normalize()
        .unwrap_or(camera.up);
    let mut across = up.cross(normal);
    if across.dot(d) < 0.0 {
        across = -across;
    }
    Plane {
        origin: camera.eye,
        across,
        up,
        normal: across.cross(up),
    }
}

/// A segment to draw in the slice, in plane coordinates.
pub(super) struct Segment {
    pub(super) from: (f64, f64),
    pub(super) to: (f64, f64),
}

/// What one ray looks like in the slice.
pub(super) struct RayDrawing {
    pub(super) id: u32,
    pub(super) kind: RayKind,
    pub(super) dashed: bool,
    pub(super) main: Option<Segment>,
    /// A faint continuation (a blocked shadow ray, beyond its blocker, to the light).
    pub(super) beyond: Option<Segment>,
    pub(super) hit: Option<((f64, f64), (f64, f64))>,
    /// A mark at the origin for a branch that has no direction (e.g. TIR).
    pub(super) mark: Option<((f64, f64), &'static str)>,
}

/// How one ray is drawn in the slice.
pub(super) fn ray_drawing(p: &Placed<'_>, scene: &Scene, plane: &Plane, far: f64) -> RayDrawing {
    let node = p.node;
    let origin = plane.project(node.origin);
    let mut drawing = RayDrawing {
        id: p.id,
        kind: node.kind,
        dashed: false,
        main: None,
        beyond: None,
        hit: None,
        mark: None,
    };
    let to = |q: Vec3| Segment {
        from: origin,
        to: plane.project(q),
    };
    let light_at = node
        .light
        .and_then(|i| scene.lights.get(i))
        .map(|l| l.position);
    match (node.outcome, node.direction) {
        (Outcome::Hit, _) => {
            if let Some(hit) = &node.hit {
                drawing.main = Some(to(hit.point));
                let normal = projected_normal(hit.normal, plane);
                drawing.hit = Some((plane.project(hit.point), normal));
            }
        }
        (Outcome::Missed, Some(d)) => {
            drawing.main = Some(Segment {
                from: origin,
                to: plane.project_along(node.origin, d, far),
            });
        }
        (Outcome::Lit | Outcome::Filtered, _) => {
            if let Some(light_at) = light_at {
                drawing.main = Some(to(light_at));
            }
        }
        (Outcome::Blocked, Some(d)) => match (blocker_stop(node, d, scene, light_at), light_at) {
            (Some(stop), Some(light_at)) => {
                drawing.main = Some(to(stop));
                drawing.beyond = Some(Segment {
                    from: plane.project(stop),
                    to: plane.project(light_at),
                });
                drawing.mark = Some((plane.project(stop), "blocked"));
            }
            (None, Some(light_at)) => drawing.main = Some(to(light_at)),
            _ => {}
        },
        (outcome, Some(d)) if outcome.is_not_traced() => {
            drawing.dashed = true;
            drawing.main = Some(Segment {
                from: origin,
                to: plane.project_along(node.origin, d, 0.05 * far),
            });
        }
        (Outcome::TotalInternalReflection, None) => {
            drawing.mark = Some((origin, "total internal reflection"));
        }
        _ => {}
    }
    drawing
}

/// The unit direction of the normal `n` as seen in the plane; `(0, 0)` for a normal
/// (nearly) perpendicular to it.
///
/// ```text
/// (nx, ny) = (n · across, n · up) / |(n · across, n · up)|
/// ```
fn projected_normal(n: Vec3, plane: &Plane) -> (f64, f64) {
    let (nx, ny) = (n.dot(plane.across), n.dot(plane.up));
    let length = (nx * nx + ny * ny).sqrt();
    if length > 1e-9 {
        (nx / length, ny / length)
    } else {
        (0.0, 0.0)
    }
}

/// Where the blocked shadow ray `node` (direction `d`) meets its blocker, found again
/// with the robust kernels up to its light at `light_at`; `None` when the blocker is not
/// in the scene or the ray misses it.
fn blocker_stop(node: &RayNode, d: Vec3, scene: &Scene, light_at: Option<Vec3>) -> Option<Vec3> {
    let blocker = node
        .blocker
        .as_deref()
        .and_then(|name| scene.objects.iter().find(|o| o.name == name))?;
    let t_max = light_at.map_or(f64::INFINITY, |l| (l - node.origin).length());
    KernelChoice::Robust
        .intersect(&blocker.shape, &Ray::new(node.origin, d), t_max)
        .map(|hit| node.origin + hit.t * d)
}

/// Where the plane cuts a convex polygon: a segment, or `None` if it misses it. A polygon
/// lying in the plane gives its longest diagonal's ends.
pub(super) fn polygon_section(plane: &Plane, vertices: &[Vec3]) -> Option<(Vec3, Vec3)> {
    let distances: Vec<f64> = vertices.iter().map(|&v| plane.distance(v)).collect();
    let mut points = Vec::new();
    for i in 0..vertices.len() {
        let j = (i + 1) % vertices.len();
        let (a, b) = (distances[i], distances[j]);
        if a == 0.0 {
            points.push(vertices[i]);
        } else if (a < 0.0) != (b < 0.0) && b != 0.0 {
            let s = a / (a - b);
            points.push(vertices[i] + s * (vertices[j] - vertices[i]));
        }
    }
    if points.len() < 2 {
        return None;
    }
    // The two points farthest apart (a convex section has two, or the in-plane outline).
    let mut best = (points[0], points[1], -1.0);
    for (i, &a) in points.iter().enumerate() {
        for &b in &points[i + 1..] {
            let d = (a - b).length_squared();
            if d > best.2 {
                best = (a, b, d);
            }
        }
    }
    Some((best.0, best.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_through_a_square_cuts_a_segment() {
        let plane = Plane {
            origin: Vec3::ZERO,
            across: Vec3::Z,
            up: Vec3::Y,
            normal: Vec3::Z.cross(Vec3::Y),
        };
        // The unit square in y = 0.5 cut by the plane x = 0: the segment z = 0..1.
        let square = [
            Vec3::new(-1.0, 0.5, 0.0),
            Vec3::new(1.0, 0.5, 0.0),
            Vec3::new(1.0, 0.5, 1.0),
            Vec3::new(-1.0, 0.5, 1.0),
        ];
        let (a, b) = polygon_section(&plane, &square).unwrap();
        let mut ends = [a.z, b.z];
        ends.sort_by(f64::total_cmp);
        assert_eq!(ends, [0.0, 1.0]);
        assert_eq!(a.x, 0.0);
        let far = square.map(|v| v + Vec3::new(5.0, 0.0, 0.0));
        assert!(polygon_section(&plane, &far).is_none());
    }
}
