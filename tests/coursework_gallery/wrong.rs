//! Stages with the common mistakes, one each: every one must fail, with the quantity it
//! gets wrong named at the place it goes wrong. Two more neither fail nor end: one panics,
//! one never returns; and one departs from the lecture without changing a colour.

use whitted::coursework::prelude::*;

/// The roots of the ray-sphere quadratic, near first (the lecture's formula).
fn roots(ray: &Ray, sphere: &Sphere) -> Option<(f64, f64)> {
    let f = ray.origin - sphere.center;
    let a = ray.direction.dot(ray.direction);
    let b = 2.0 * ray.direction.dot(f);
    let c = f.dot(f) - sphere.radius * sphere.radius;
    let disc = b * b - 4.0 * a * c;
    (disc >= 0.0).then(|| {
        (
            (-b - disc.sqrt()) / (2.0 * a),
            (-b + disc.sqrt()) / (2.0 * a),
        )
    })
}

/// Takes the far root.
pub struct FarRoot;
impl SphereIntersection for FarRoot {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (_, far) = roots(ray, sphere)?;
        (far > 1e-4 && far < t_max).then_some(far)
    }
}

whitted::reference_stages!(
    FarRoot: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Takes the near root even when it is behind the ray.
pub struct NegativeT;
impl SphereIntersection for NegativeT {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (near, _) = roots(ray, sphere)?;
        (near < t_max).then_some(near)
    }
}

whitted::reference_stages!(
    NegativeT: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Leaves `A` out, as if every direction were unit.
pub struct ForgotA;
impl SphereIntersection for ForgotA {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let f = ray.origin - sphere.center;
        let b = 2.0 * ray.direction.dot(f);
        let c = f.dot(f) - sphere.radius * sphere.radius;
        let disc = b * b - 4.0 * c;
        if disc < 0.0 {
            return None;
        }
        [(-b - disc.sqrt()) / 2.0, (-b + disc.sqrt()) / 2.0]
            .into_iter()
            .find(|&t| t > 1e-4 && t < t_max)
    }
}

whitted::reference_stages!(
    ForgotA: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The lecture's polygon test, with each edge's `qi` turned the wrong way (`edge × n`).
pub struct EdgesReversed;
impl PolygonIntersection for EdgesReversed {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let t = (p[0] - ray.origin).dot(n) / ray.direction.dot(n);
        if !(t > 1e-9 && t < t_max) {
            return None;
        }
        let pt = ray.at(t);
        let inside =
            (0..p.len()).all(|i| (pt - p[i]).dot((p[(i + 1) % p.len()] - p[i]).cross(n)) >= 0.0);
        inside.then(|| ShapeHit::at(t))
    }
}

whitted::reference_stages!(
    EdgesReversed: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Counts a point on an edge as outside (`> 0` for `≥ 0`).
pub struct StrictEdges;
impl PolygonIntersection for StrictEdges {
    fn intersect_polygon(&self, ray: &Ray, polygon: &Polygon, t_max: f64) -> Option<ShapeHit> {
        let p = &polygon.vertices;
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let d_dot_n = ray.direction.dot(n);
        if d_dot_n == 0.0 {
            return None;
        }
        let t = (p[0] - ray.origin).dot(n) / d_dot_n;
        if !(t > 1e-9 && t < t_max) {
            return None;
        }
        let pt = ray.at(t);
        let inside =
            (0..p.len()).all(|i| (pt - p[i]).dot(n.cross(p[(i + 1) % p.len()] - p[i])) > 0.0);
        inside.then(|| ShapeHit::at(t))
    }
}

whitted::reference_stages!(
    StrictEdges: Viewing,
    SphereIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Forgets the ambient term.
pub struct NoAmbient;
impl Shading for NoAmbient {
    fn ambient(&self, _ia: Color, _kd: f64, _color: Color) -> Color {
        Color::ZERO
    }
}

whitted::reference_stages!(
    NoAmbient: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Phong's highlight with the light mirrored the wrong way, `L − 2 (n · L) n` (that is
/// `−Rl`): the highlight lands on the far side of the ball.
pub struct MirroredWrongSign;
impl Shading for MirroredWrongSign {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l);
        let rl = at.l - 2.0 * n_dot_l * at.n;
        let rv = rl.dot(at.v);
        let highlight = if rv > 0.0 {
            at.specular * rv.powf(at.shininess)
        } else {
            0.0
        };
        at.reaching * (at.kd * at.color * n_dot_l.max(0.0) + Color::splat(highlight))
    }
}

whitted::reference_stages!(
    MirroredWrongSign: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Phong's highlight without the test `Rl · V > 0`: a viewer on the far side of the mirror
/// direction gets `(Rl · V)^α` all the same.
pub struct RvUnclamped;
impl Shading for RvUnclamped {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l);
        let rl = 2.0 * n_dot_l * at.n - at.l;
        let highlight = at.specular * rl.dot(at.v).powf(at.shininess);
        at.reaching * (at.kd * at.color * n_dot_l.max(0.0) + Color::splat(highlight))
    }
}

whitted::reference_stages!(
    RvUnclamped: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// Forgets that the light's colour and its shadow ray weigh each light's term.
pub struct NoReaching;
impl Shading for NoReaching {
    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let n_dot_l = at.n.dot(at.l).max(0.0);
        let rl = 2.0 * at.n.dot(at.l) * at.n - at.l;
        let rv = rl.dot(at.v);
        let highlight = if rv > 0.0 {
            at.specular * rv.powf(at.shininess)
        } else {
            0.0
        };
        at.kd * at.color * n_dot_l + Color::splat(highlight)
    }
}

whitted::reference_stages!(
    NoReaching: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// The lecture's test taking any root `t > 0`, and every secondary ray started on the hit
/// point itself: a shadow ray meets the surface it starts on about half the time (shadow
/// acne).
pub struct NoOffset;
impl SphereIntersection for NoOffset {
    fn intersect_sphere(&self, ray: &Ray, sphere: &Sphere, t_max: f64) -> Option<f64> {
        let (near, far) = roots(ray, sphere)?;
        [near, far].into_iter().find(|&t| t > 0.0 && t < t_max)
    }

    fn sphere_normal(&self, sphere: &Sphere, p: Vec3) -> Vec3 {
        (p - sphere.center) / sphere.radius
    }
}

impl Spawning for NoOffset {
    fn spawn_origin(&self, surface: &SurfacePoint, _direction: Vec3) -> Vec3 {
        surface.point
    }
}

whitted::reference_stages!(
    NoOffset: Viewing,
    PolygonIntersection,
    ShapeIntersection,
    Shading,
    Shadows,
    Reflection,
    Refraction,
    Recursion
);

/// A shadow ray that never stops: it goes on past its light, and what is behind the light
/// shades the point.
pub struct PastTheLight;
impl Shadows for PastTheLight {
    fn shadow_ray(&self, origin: Vec3, light: &PointLight) -> Option<(Ray, f64)> {
        let v = light.position - origin;
        (v.length() > 0.0).then(|| (Ray::new(origin, v / v.length()), f64::INFINITY))
    }
}

whitted::reference_stages!(
    PastTheLight: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);

/// Filters the light through a blocker by `1 − Kt`: opaque blockers let everything through,
/// clear glass almost nothing.
pub struct OneMinusKt;
impl Shadows for OneMinusKt {
    fn shadow_filter(&self, kt: f64) -> f64 {
        1.0 - kt
    }
}

whitted::reference_stages!(
    OneMinusKt: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);

/// Shoots a shadow ray to every light, also to those behind the surface: a departure from
/// the lecture that changes no colour.
pub struct AlwaysShoots;
impl Shadows for AlwaysShoots {
    fn shoots_shadow_ray(&self, _n: Vec3, _l: Vec3) -> bool {
        true
    }
}

whitted::reference_stages!(
    AlwaysShoots: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Reflection,
    Refraction,
    Recursion
);

/// The mirror direction with its sign flipped.
pub struct ReflectionFlipped;
impl Reflection for ReflectionFlipped {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        -(d - 2.0 * d.dot(n) * n)
    }
}

whitted::reference_stages!(
    ReflectionFlipped: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Refraction,
    Recursion
);

/// `ηr = ηt / ηi`, upside down.
pub struct EtaInverted;
impl Refraction for EtaInverted {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        lecture_refract(d, n, eta_t / eta_i, false)
    }
}

whitted::reference_stages!(
    EtaInverted: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// Takes the square root of `max(k, 0)`: total internal reflection never happens.
pub struct TirIgnored;
impl Refraction for TirIgnored {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        lecture_refract(d, n, eta_i / eta_t, true)
    }
}

whitted::reference_stages!(
    TirIgnored: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// Takes `I = d` instead of `I = −d`, the way back along the incoming ray.
pub struct IncomingNotReversed;
impl Refraction for IncomingNotReversed {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        let n = if d.dot(n) > 0.0 { -n } else { n };
        let (i, eta) = (d, eta_i / eta_t);
        let cos_i = n.dot(i);
        let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
        (k >= 0.0).then(|| ((eta * cos_i - k.sqrt()) * n - eta * i).normalize())
    }
}

whitted::reference_stages!(
    IncomingNotReversed: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// The lecture's refraction, the normal turned to face the ray first (unless `facing` is
/// false: the normal as given).
fn lecture_refract(d: Vec3, n: Vec3, eta: f64, ignore_tir: bool) -> Option<Vec3> {
    lecture_refract_with(d, if d.dot(n) > 0.0 { -n } else { n }, eta, ignore_tir)
}

fn lecture_refract_with(d: Vec3, n: Vec3, eta: f64, ignore_tir: bool) -> Option<Vec3> {
    let i = -d;
    let cos_i = n.dot(i);
    let mut k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        if !ignore_tir {
            return None;
        }
        k = 0.0;
    }
    Some(((eta * cos_i - k.sqrt()) * n - eta * i).normalize())
}

/// Forgets to turn the normal inside the glass: leaving the object, the normal points the
/// way the ray goes.
pub struct NormalNotTurned;
impl Refraction for NormalNotTurned {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        lecture_refract_with(d, n, eta_i / eta_t, false)
    }
}

whitted::reference_stages!(
    NormalNotTurned: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Recursion
);

/// Weighs both children by `Ks`: the refraction ray gets the reflection's weight.
pub struct BothByKs;
impl Recursion for BothByKs {
    fn weights(&self, weight: f64, ks: f64, _kt: f64) -> (f64, f64) {
        (weight * ks, weight * ks)
    }
}

whitted::reference_stages!(
    BothByKs: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction
);

/// Multiplies what should be added.
pub struct WeightsMultiplied;
impl Recursion for WeightsMultiplied {
    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        il * (ks * is) * (kt * it)
    }
}

whitted::reference_stages!(
    WeightsMultiplied: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Reflection,
    Refraction
);

/// Panics on the first ray it meets.
pub struct Panics;
impl Reflection for Panics {
    fn reflect(&self, d: Vec3, _n: Vec3) -> Vec3 {
        let directions = [d];
        directions[directions.len() + usize::from(d.x.is_nan())]
    }
}

whitted::reference_stages!(
    Panics: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Refraction,
    Recursion
);

/// Never returns for a ray that grazes the surface.
pub struct Loops;
impl Reflection for Loops {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        let mut r = d - 2.0 * d.dot(n) * n;
        // "Improve" a grazing reflection until it is steep enough: it never is.
        while r.dot(n).abs() < 1e-3 {
            r = (r + 0.0 * n).normalize();
        }
        r
    }
}

whitted::reference_stages!(
    Loops: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Shading,
    Shadows,
    Refraction,
    Recursion
);

/// A change of one reference stage: a comparison flipped, a term dropped or a clamp removed.
/// Each must fail a unit case, so that every branch of the reference is exercised without
/// the scene cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mutation {
    AmbientWithoutKd,
    AmbientWithoutColor,
    DiffuseUnclamped,
    DiffuseDropped,
    HighlightDropped,
    RvFlipped,
    RvUnclamped,
    ReachingDropped,
    ShootsFlipped,
    FilterDropped,
    ReflectionWeightWithoutKs,
    RefractionWeightWithoutKt,
    WeightsWithoutParent,
    CombineWithoutIs,
    CombineWithoutIt,
    CombineWithoutIl,
    NormalNotFaced,
    TirFlipped,
    TirIgnored,
}

impl Mutation {
    /// Every mutation, with its name in the gallery.
    pub const ALL: &'static [(&'static str, Mutation)] = &[
        ("mutant: ambient without Kd", Mutation::AmbientWithoutKd),
        ("mutant: ambient without Cd", Mutation::AmbientWithoutColor),
        ("mutant: n · L unclamped", Mutation::DiffuseUnclamped),
        ("mutant: diffuse dropped", Mutation::DiffuseDropped),
        ("mutant: highlight dropped", Mutation::HighlightDropped),
        ("mutant: Rl · V > 0 flipped", Mutation::RvFlipped),
        ("mutant: Rl · V unclamped", Mutation::RvUnclamped),
        ("mutant: Sj · Ij dropped", Mutation::ReachingDropped),
        ("mutant: n · L > 0 flipped", Mutation::ShootsFlipped),
        ("mutant: Kt filter dropped", Mutation::FilterDropped),
        (
            "mutant: Ks dropped from Ws",
            Mutation::ReflectionWeightWithoutKs,
        ),
        (
            "mutant: Kt dropped from Wt",
            Mutation::RefractionWeightWithoutKt,
        ),
        (
            "mutant: parent weight dropped",
            Mutation::WeightsWithoutParent,
        ),
        ("mutant: Ks·Is dropped", Mutation::CombineWithoutIs),
        ("mutant: Kt·It dropped", Mutation::CombineWithoutIt),
        ("mutant: Il dropped", Mutation::CombineWithoutIl),
        ("mutant: normal not faced", Mutation::NormalNotFaced),
        ("mutant: k < 0 flipped", Mutation::TirFlipped),
        ("mutant: k < 0 ignored", Mutation::TirIgnored),
    ];

    /// The mutation named `name` in [`Mutation::ALL`].
    pub fn named(name: &str) -> Mutation {
        Self::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, m)| *m)
            .unwrap_or_else(|| panic!("no mutant named {name:?}"))
    }
}

/// The reference's stages with one [`Mutation`].
pub struct Mutant(pub Mutation);

impl Shading for Mutant {
    fn ambient(&self, ia: Color, kd: f64, color: Color) -> Color {
        match self.0 {
            Mutation::AmbientWithoutKd => ia * color,
            Mutation::AmbientWithoutColor => ia * kd,
            _ => ia * kd * color,
        }
    }

    fn light_intensity(&self, at: &LightAtPoint) -> Color {
        let m = self.0;
        let n_dot_l = at.n.dot(at.l);
        let cos = if m == Mutation::DiffuseUnclamped {
            n_dot_l
        } else {
            n_dot_l.max(0.0)
        };
        let diffuse = if m == Mutation::DiffuseDropped {
            Color::ZERO
        } else {
            at.kd * at.color * cos
        };
        let rv = (2.0 * n_dot_l * at.n - at.l).dot(at.v);
        let lit = match m {
            Mutation::RvFlipped => rv < 0.0,
            Mutation::RvUnclamped => true,
            _ => rv > 0.0,
        };
        let highlight = if m == Mutation::HighlightDropped || at.specular == 0.0 || !lit {
            0.0
        } else {
            at.specular * rv.powf(at.shininess)
        };
        let term = diffuse + Color::splat(highlight);
        if m == Mutation::ReachingDropped {
            term
        } else {
            at.reaching * term
        }
    }
}

impl Shadows for Mutant {
    fn shoots_shadow_ray(&self, n: Vec3, l: Vec3) -> bool {
        if self.0 == Mutation::ShootsFlipped {
            n.dot(l) < 0.0
        } else {
            n.dot(l) > 0.0
        }
    }

    fn shadow_filter(&self, kt: f64) -> f64 {
        if self.0 == Mutation::FilterDropped {
            1.0
        } else {
            kt
        }
    }
}

impl Recursion for Mutant {
    fn weights(&self, weight: f64, ks: f64, kt: f64) -> (f64, f64) {
        match self.0 {
            Mutation::ReflectionWeightWithoutKs => (weight, weight * kt),
            Mutation::RefractionWeightWithoutKt => (weight * ks, weight),
            Mutation::WeightsWithoutParent => (ks, kt),
            _ => (weight * ks, weight * kt),
        }
    }

    fn combine(&self, il: Color, ks: f64, is: Color, kt: f64, it: Color) -> Color {
        match self.0 {
            Mutation::CombineWithoutIs => il + kt * it,
            Mutation::CombineWithoutIt => il + ks * is,
            Mutation::CombineWithoutIl => ks * is + kt * it,
            _ => il + ks * is + kt * it,
        }
    }
}

impl Refraction for Mutant {
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        use whitted::stages::refraction::{facing, refract};
        let eta_r = eta_i / eta_t;
        match self.0 {
            Mutation::NormalNotFaced => refract(d, n, eta_r),
            Mutation::TirFlipped => match refract(d, facing(d, n), eta_r) {
                Some(_) => None,
                None => Some(d),
            },
            Mutation::TirIgnored => {
                refract(d, facing(d, n), eta_r).or(Some(d - 2.0 * d.dot(n) * n))
            }
            _ => refract(d, facing(d, n), eta_r),
        }
    }
}

whitted::reference_stages!(
    Mutant: Viewing,
    SphereIntersection,
    PolygonIntersection,
    ShapeIntersection,
    Spawning,
    Reflection
);
