//! What cylinders and cones share: the outline of their surface in the plane through the
//! axis (the wall from radius `rb` at `z = 0` to `rt` at `z = h`, and with caps the two end
//! discs), the roots of their quadratic solved from a well-placed origin, the crossings of
//! the end discs, and the point of the surface nearest a point (the hit point moved onto
//! it).
//!
//! **Open and capped.** An open cylinder or cone is a *surface*: a sheet with no inside,
//! which a ray crosses in one point, entering and leaving it there (a refraction ray through
//! an open glass tube goes on unbent, in the medium it was in). A capped one (`capped: true`)
//! is a closed *solid*, its wall closed by a disc at each end (none at a pointed tip): a ray
//! that enters it is inside until it leaves through the wall or a cap.
//!
//! **Where the roots are solved from.** The quadratic is first set up from the point of the
//! ray nearest the middle of the axis, so that far shapes keep their digits. When its two
//! roots come out close together (a ray grazing the wall, a ray into a flat cone, whose two
//! nappes meet at the tip), the difference of the two nearly equal terms of the discriminant
//! loses them; the quadratic is then set up again from the point of the ray where it is
//! smallest, midway between the roots, the point of the ray nearest the surface (as for far
//! spheres, [`super::sphere`]): there `b` is about 0 and `c` is the small distance to the
//! surface, and the roots keep their digits. A discriminant within its own rounding error
//! of 0 there is a tangent ray, which touches the surface (a double root).

use crate::ground::math::{gamma, Vec3};
use crate::ground::ray::Ray;

/// An orthonormal frame along an axis: the base point `b`, two unit vectors `u`, `v`
/// across the axis and the unit axis `a`, right-handed (`u × v = a`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisFrame {
    /// The base point `b`, the origin of the frame.
    pub base: Vec3,
    /// First unit vector across the axis (local `x`).
    pub u: Vec3,
    /// Second unit vector across the axis (local `y`), `a × u`.
    pub v: Vec3,
    /// The unit axis `a` (local `z`).
    pub axis: Vec3,
}

impl AxisFrame {
    /// The frame at `base` along the unit vector `axis`; `u` is the axis crossed with the
    /// coordinate axis it is least aligned with, so it is never a short vector.
    #[must_use]
    pub fn new(base: Vec3, axis: Vec3) -> Self {
        let a = axis.abs();
        let helper = if a.x <= a.y && a.x <= a.z {
            Vec3::X
        } else if a.y <= a.z {
            Vec3::Y
        } else {
            Vec3::Z
        };
        let u = axis.cross(helper).normalize();
        let v = axis.cross(u);
        Self { base, u, v, axis }
    }

    /// A point in the frame's coordinates `(x, y, z)`.
    #[must_use]
    pub fn to_local(&self, p: Vec3) -> Vec3 {
        let f = p - self.base;
        Vec3::new(f.dot(self.u), f.dot(self.v), f.dot(self.axis))
    }

    /// A direction in the frame's coordinates.
    #[must_use]
    pub fn direction_to_local(&self, d: Vec3) -> Vec3 {
        Vec3::new(d.dot(self.u), d.dot(self.v), d.dot(self.axis))
    }

    /// The world point of local coordinates `(x, y, z)` and a componentwise bound on its
    /// rounding error: `p = b + x u + y v + z a`, `|error| ≤ γ8 (|b| + |x u| + |y v| + |z a|)`.
    #[must_use]
    pub fn to_world(&self, local: Vec3) -> (Vec3, Vec3) {
        let (xu, yv, za) = (local.x * self.u, local.y * self.v, local.z * self.axis);
        let point = self.base + xu + yv + za;
        let error = gamma(8) * (self.base.abs() + xu.abs() + yv.abs() + za.abs());
        (point, error)
    }

    /// A local direction back in world coordinates.
    #[must_use]
    pub fn direction_to_world(&self, d: Vec3) -> Vec3 {
        d.x * self.u + d.y * self.v + d.z * self.axis
    }
}

/// The ray moved next to an axial shape: the local origin and direction after moving the
/// origin along the ray to `t_c`, the point of the ray's line closest to `centre`.
pub(crate) struct Shifted {
    /// How far the origin moved along the ray.
    pub(crate) t_c: f64,
    /// The moved origin in the shape's frame.
    pub(crate) e: Vec3,
    /// The direction in the shape's frame.
    pub(crate) d: Vec3,
}

impl Shifted {
    pub(crate) fn new(ray: &Ray, frame: &AxisFrame, centre: Vec3) -> Self {
        let t_c = (centre - ray.origin).dot(ray.direction);
        Self {
            t_c,
            e: frame.to_local(ray.origin + t_c * ray.direction),
            d: frame.direction_to_local(ray.direction),
        }
    }
}

/// The two roots of `a t² + 2 b t + c = 0` by the stable formula (no subtraction of nearly
/// equal numbers), smaller first; the one root when `a = 0`, the double root `−b / a` when
/// `b² − a c = 0`; `None` when there is none. The
/// quarter discriminant `b² − a c` is given (computed, or set to 0 for a tangent ray, by the
/// caller).
pub(crate) fn stable_roots_of(
    a: f64,
    b: f64,
    c: f64,
    quarter_discriminant: f64,
) -> Option<(f64, f64)> {
    if a == 0.0 {
        return (b != 0.0).then(|| {
            let t = -c / (2.0 * b);
            (t, t)
        });
    }
    if quarter_discriminant < 0.0 {
        return None;
    }
    if quarter_discriminant == 0.0 {
        // A tangent ray: the double root −b / a (c / q would divide two roundings of 0).
        let t = -b / a;
        return Some((t, t));
    }
    let q = -(b + quarter_discriminant.sqrt().copysign(b));
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (q / a, c / q);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// Which part of an axial shape's surface a point is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The wall (the tube, or the cone's slanted side).
    Wall,
    /// The disc closing the base end (`z = 0`), on a capped shape.
    Base,
    /// The disc closing the top end (`z = h`), on a capped shape with `rt > 0`.
    Top,
}

/// The outline of an axial shape in the plane through its axis, in its frame: radius `rb`
/// at `z = 0`, `rt` at `z = h`, with the end discs when `capped`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outline {
    /// Length of the axis `h`.
    pub height: f64,
    /// Radius at the base `rb`.
    pub rb: f64,
    /// Radius at the top `rt`.
    pub rt: f64,
    /// Whether the ends are closed by discs.
    pub capped: bool,
}

/// The point of the segment from `a` to `b` nearest `q`, all in a plane as `(ρ, z)`.
///
/// ```text
/// λ = clamp((q − a) · (b − a) / |b − a|², 0, 1),   a + λ (b − a)
/// ```
fn nearest_on_segment(q: (f64, f64), a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let length = dx * dx + dy * dy;
    if length == 0.0 {
        return a;
    }
    let lambda = (((q.0 - a.0) * dx + (q.1 - a.1) * dy) / length).clamp(0.0, 1.0);
    (a.0 + lambda * dx, a.1 + lambda * dy)
}

impl Outline {
    /// The point of the surface nearest `(ρ, z)` (a distance from the axis and a height),
    /// and the part it is on.
    ///
    /// ```text
    /// wall: the segment (rb, 0)–(rt, h);   caps: (0, 0)–(rb, 0) and (0, h)–(rt, h)
    /// the nearest point of the nearest of them
    /// ```
    /// For a cylinder's wall this is `(R, z)`, the point moved straight out from the axis;
    /// for a cone's, the point moved along the wall's normal (not out from the axis, which
    /// on a flat cone would move it far).
    #[must_use]
    pub fn nearest(&self, rho: f64, z: f64) -> (f64, f64, Part) {
        let wall = if self.rb == self.rt {
            (self.rb, z.clamp(0.0, self.height))
        } else {
            nearest_on_segment((rho, z), (self.rb, 0.0), (self.rt, self.height))
        };
        let mut best = (wall.0, wall.1, Part::Wall);
        if self.capped {
            let distance = |p: (f64, f64)| (p.0 - rho).hypot(p.1 - z);
            let mut closest = distance(wall);
            let base = (rho.min(self.rb), 0.0);
            if distance(base) < closest {
                closest = distance(base);
                best = (base.0, base.1, Part::Base);
            }
            let top = (rho.min(self.rt), self.height);
            if self.rt > 0.0 && distance(top) < closest {
                best = (top.0, top.1, Part::Top);
            }
        }
        best
    }

    /// The part of the surface the local point `p` is on (nearest to).
    #[must_use]
    pub fn part(&self, p: Vec3) -> Part {
        self.nearest(p.x.hypot(p.y), p.z).2
    }
}

/// The hit point at `t` moved onto the surface ([`Outline::nearest`]), and a bound on its
/// rounding error.
///
/// ```text
/// (x, y, z) = the point in the frame,  (ρ', z') = the nearest point of the outline to (√(x² + y²), z)
/// (x, y) ← ρ' (x, y) / √(x² + y²),  z ← z'
/// p' = b + x u + y v + z a,   |error| ≤ γ8 (|b| + |x u| + |y v| + |z a|)
/// ```
#[must_use]
pub fn hit_point(ray: &Ray, frame: &AxisFrame, outline: &Outline, t: f64) -> (Vec3, Vec3) {
    let mut local = frame.to_local(ray.at(t));
    let across = (local.x * local.x + local.y * local.y).sqrt();
    let (rho, z, _) = outline.nearest(across, local.z);
    if across > 0.0 && across.is_finite() {
        let scale = rho / across;
        local.x *= scale;
        local.y *= scale;
    }
    local.z = z;
    frame.to_world(local)
}

/// The coefficients of an axial shape's quadratic `a t² + 2 b t + c = 0` from a local origin
/// `e` along the local direction `d`, and a bound on the rounding error of its quarter
/// discriminant `b² − a c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadratic {
    /// `a`.
    pub a: f64,
    /// Half the lecture's `B`.
    pub b: f64,
    /// `c`.
    pub c: f64,
    /// A bound on the rounding error of `b² − a c` (with that of `e` itself).
    pub error: f64,
}

/// How close (relative to `b² + |a c|`) the quarter discriminant must be to 0 for the roots
/// to be solved again from the point of the ray between them: below it, they share fewer than
/// about 43 of their 53 bits.
pub const NEAR_TANGENT: f64 = 1.0 / (1u64 << 20) as f64;

/// The roots of an axial shape's quadratic, from a well-placed origin: the parameter of the
/// ray's point the roots are measured from, that point in the frame, and the roots `r` (the
/// ray's `t = t0 + r`), smaller first; `None` when the line misses the surface.
pub struct Roots {
    /// The ray's parameter at the origin the roots are measured from.
    pub t0: f64,
    /// That origin in the frame.
    pub e: Vec3,
    /// The direction in the frame.
    pub d: Vec3,
    /// The quarter discriminant `b² − a c` there (0 for a tangent ray).
    pub discriminant: f64,
    /// The roots measured from `t0`, smaller first (one twice for a tangent ray or `a = 0`).
    pub roots: Option<(f64, f64)>,
}

/// Solves an axial shape's quadratic for `ray` (see the module's documentation): first from
/// the point of the ray nearest `centre` (the axis's middle), and again from the point where
/// the quadratic is smallest when its roots come out close together (wherever they are: two
/// close roots just outside a flat cone, found a little wrong, would fall inside it).
///
/// ```text
/// t_c = (m − e) · d                           the point nearest the axis's middle m
/// b² − a c < NEAR_TANGENT (b² + |a c|):  t_c ← t_c − b / a,  the coefficients again from there
/// b² − a c < 0 but within its rounding error:  0 (a tangent ray)
/// ```
pub fn solve(
    ray: &Ray,
    frame: &AxisFrame,
    centre: Vec3,
    quadratic: impl Fn(Vec3, Vec3, f64) -> Quadratic,
) -> Roots {
    let s = Shifted::new(ray, frame, centre);
    let (mut t0, mut e) = (s.t_c, s.e);
    let mut q = quadratic(e, s.d, t0);
    let mut discriminant = q.b * q.b - q.a * q.c;
    if q.a != 0.0 && discriminant.abs() < NEAR_TANGENT * (q.b * q.b + (q.a * q.c).abs()) {
        let shift = -q.b / q.a;
        if shift.is_finite() {
            t0 = s.t_c + shift;
            e = frame.to_local(ray.at(t0));
            q = quadratic(e, s.d, t0);
            discriminant = q.b * q.b - q.a * q.c;
            if discriminant < 0.0 && -discriminant <= q.error {
                discriminant = 0.0;
            }
        }
    }
    Roots {
        t0,
        e,
        d: s.d,
        discriminant,
        roots: stable_roots_of(q.a, q.b, q.c, discriminant),
    }
}

/// A bound on the absolute rounding error of each coordinate of the local point `e` of the
/// ray at `t0`, from the ray's origin, the frame's base and `t0`.
///
/// ```text
/// ε = γ8 (|e_ray|₁ + |t0| + |b|₁)
/// ```
#[must_use]
pub fn point_error(ray: &Ray, frame: &AxisFrame, t0: f64) -> f64 {
    gamma(8) * (ray.origin.abs().element_sum() + t0.abs() + frame.base.abs().element_sum())
}

/// The ray's crossings with the end discs of a capped shape, from the local origin `e` along
/// `d` (the roots `r` measured from it), for each disc the ray meets.
///
/// ```text
/// t = (z_cap − ez) / dz
/// (ex + t dx)² + (ey + t dy)² ≤ r_cap²
/// ```
pub fn cap_roots(outline: &Outline, e: Vec3, d: Vec3, mut root: impl FnMut(f64)) {
    if !outline.capped || d.z == 0.0 {
        return;
    }
    for (z, radius) in [(0.0, outline.rb), (outline.height, outline.rt)] {
        if radius <= 0.0 {
            continue;
        }
        let r = (z - e.z) / d.z;
        let (x, y) = (e.x + r * d.x, e.y + r * d.y);
        if x * x + y * y <= radius * radius {
            root(r);
        }
    }
}

/// The roots of a solved quadratic whose points lie between the ends, and the caps'
/// crossings, as the ray's `t`, smaller first.
pub fn emit(solved: &Roots, outline: &Outline, mut root: impl FnMut(f64)) {
    let mut found = [0.0_f64; 4];
    let mut len = 0;
    if let Some((r0, r1)) = solved.roots {
        let count = if r0 == r1 { 1 } else { 2 };
        for r in [r0, r1].into_iter().take(count) {
            let z = solved.e.z + r * solved.d.z;
            if (0.0..=outline.height).contains(&z) {
                found[len] = r;
                len += 1;
            }
        }
    }
    cap_roots(outline, solved.e, solved.d, |r| {
        found[len] = r;
        len += 1;
    });
    let found = &mut found[..len];
    if len > 2 {
        found.sort_by(f64::total_cmp);
    } else if len == 2 && found[1] < found[0] {
        found.swap(0, 1);
    }
    for r in found {
        root(solved.t0 + *r);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_point_of_the_outline_by_hand() {
        // A cone from radius 2 at z = 0 to 1 at z = 1: the wall's line is ρ = 2 − z.
        let cone = Outline {
            height: 1.0,
            rb: 2.0,
            rt: 1.0,
            capped: false,
        };
        // (2, 1) is √2/2 from the wall, at its point (1.5, 0.5).
        let (rho, z, part) = cone.nearest(2.0, 1.0);
        assert!(
            (rho - 1.5).abs() < 1e-15 && (z - 0.5).abs() < 1e-15,
            "{rho} {z}"
        );
        assert_eq!(part, Part::Wall);
        // Capped, a point just inside the base is on the base disc.
        let capped = Outline {
            capped: true,
            ..cone
        };
        assert_eq!(capped.nearest(1.0, 0.01), (1.0, 0.0, Part::Base));
        assert_eq!(capped.nearest(0.5, 0.98), (0.5, 1.0, Part::Top));
        // A cylinder's wall: straight out from the axis, the height kept.
        let tube = Outline {
            height: 3.0,
            rb: 1.0,
            rt: 1.0,
            capped: false,
        };
        assert_eq!(tube.nearest(0.9, 2.0), (1.0, 2.0, Part::Wall));
    }

    #[test]
    fn a_flat_wall_moves_the_point_along_its_normal_not_out_from_the_axis() {
        // Radius 1, height 1e-8: a point 1e-12 above the wall at ρ = 0.5 stays at ρ ≈ 0.5.
        let flat = Outline {
            height: 1e-8,
            rb: 1.0,
            rt: 0.0,
            capped: false,
        };
        let z = 0.5e-8 + 1e-12;
        let (rho, z2, _) = flat.nearest(0.5, z);
        assert!((rho - 0.5).abs() < 1e-11, "{rho}");
        assert!((z2 - 0.5e-8).abs() < 1e-12, "{z2}");
    }

    #[test]
    fn caps_are_crossed_inside_their_discs() {
        let outline = Outline {
            height: 2.0,
            rb: 1.0,
            rt: 0.5,
            capped: true,
        };
        let mut roots = Vec::new();
        // Down the axis from z = 5: the top disc at r = 3, the base disc at r = 5.
        cap_roots(&outline, Vec3::new(0.1, 0.0, 5.0), Vec3::NEG_Z, |r| {
            roots.push(r)
        });
        assert_eq!(roots, vec![5.0, 3.0]);
        roots.clear();
        // At ρ = 0.8: inside the base disc only.
        cap_roots(&outline, Vec3::new(0.8, 0.0, 5.0), Vec3::NEG_Z, |r| {
            roots.push(r)
        });
        assert_eq!(roots, vec![5.0]);
    }
}
