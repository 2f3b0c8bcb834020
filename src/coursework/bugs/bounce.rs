//! Mistakes in the reflected direction (slide 12's pseudocode names it) and in the
//! refracted one (slide 26's derivation).

use crate::ground::math::Vec3;
use crate::stages::reflection::Reflection;
use crate::stages::refraction::Refraction;

/// The mirror direction with its sign flipped.
pub struct ReflectionFlipped;
impl Reflection for ReflectionFlipped {
    fn reflect(&self, d: Vec3, n: Vec3) -> Vec3 {
        -(d - 2.0 * d.dot(n) * n)
    }
}

crate::reference_stages!(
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

crate::reference_stages!(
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

crate::reference_stages!(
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

crate::reference_stages!(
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

/// The lecture's refraction, the normal turned to face the ray first.
fn lecture_refract(d: Vec3, n: Vec3, eta: f64, ignore_tir: bool) -> Option<Vec3> {
    lecture_refract_with(d, if d.dot(n) > 0.0 { -n } else { n }, eta, ignore_tir)
}

/// The lecture's refraction, the end of slide 26's derivation, with the normal as given:
///
/// ```text
/// I = −d,  k = 1 − ηr² (1 − (n · I)²)
/// T = (ηr (n · I) − √k) n − ηr I       (k < 0: total internal reflection, no T)
/// ```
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

crate::reference_stages!(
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
