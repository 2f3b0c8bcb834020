//! Stage 7: refraction by Snell's law (slides 25-26), total internal reflection, and the
//! stack of media a ray travels through.

use crate::ground::math::Vec3;

/// The quantities of Snell's law at one boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snell {
    /// `ηi`: index of the medium the light is leaving (the ray's side).
    pub eta_i: f64,
    /// `ηt`: index of the medium the light is entering.
    pub eta_t: f64,
    /// `cos θi = n · I`, with `I` the unit vector back along the incoming ray and `n` the
    /// unit normal on the incoming side.
    pub cos_i: f64,
    /// `k = 1 − ηr² (1 − cos² θi)`, with `ηr = ηi / ηt`: `cos² θt` if it is ≥ 0; total
    /// internal reflection if it is negative.
    pub radicand: f64,
}

/// The radicand of the refraction formula.
///
/// ```text
/// k = 1 − ηr² (1 − cos² θi),    ηr = ηi / ηt
/// ```
/// Total internal reflection when `k < 0` (the square root would be imaginary).
/// Computed once and used for both the test and the square root, so the two can never
/// disagree near the critical angle.
#[must_use]
pub fn refraction_radicand(cos_i: f64, eta_r: f64) -> f64 {
    1.0 - eta_r * eta_r * (1.0 - cos_i * cos_i)
}

impl Snell {
    /// Snell's quantities for the incoming direction `d` (towards the surface) and the unit
    /// normal `n` facing it (`d · n ≤ 0`), going from index `eta_i` to `eta_t`.
    ///
    /// ```text
    /// cos θi = n · I,  I = −d
    /// ```
    #[must_use]
    pub fn new(d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Self {
        let cos_i = (-d).dot(n).clamp(-1.0, 1.0);
        Self {
            eta_i,
            eta_t,
            cos_i,
            radicand: refraction_radicand(cos_i, eta_i / eta_t),
        }
    }

    /// The ratio of the two indices of refraction (slides 25-26).
    ///
    /// ```text
    /// ηi, ηt, ηr = ηi / ηt
    /// ```
    #[must_use]
    pub fn eta_r(&self) -> f64 {
        self.eta_i / self.eta_t
    }

    /// True when the light cannot leave: total internal reflection.
    #[must_use]
    pub fn is_total_internal_reflection(&self) -> bool {
        self.radicand < 0.0
    }

    /// `sin θi`, from `cos θi`: the left-hand side of Snell's law is `ηi · sin θi`.
    ///
    /// ```text
    /// ηi sin θi = ηt sin θt
    /// ```
    #[must_use]
    pub fn sin_i(&self) -> f64 {
        (1.0 - self.cos_i * self.cos_i).max(0.0).sqrt()
    }
}

/// The refracted direction, by the lecture's vector form of Snell's law.
///
/// ```text
/// T = [ηr (n · I) − √(1 − ηr² (1 − (n · I)²))] n − ηr I,     I = −d
/// ```
/// `d`: unit incoming direction (towards the surface); `n`: unit normal on the incoming
/// side (`d · n ≤ 0`); `eta_r = ηi / ηt`. Returns `None` on total internal reflection
/// (negative radicand). The result is normalised ("don't forget to normalize!").
///
/// See `lessons/07-refraction.md`.
#[must_use]
pub fn refract(d: Vec3, n: Vec3, eta_r: f64) -> Option<Vec3> {
    let i = -d;
    let cos_i = n.dot(i);
    let k = refraction_radicand(cos_i, eta_r);
    refract_with(i, n, eta_r, cos_i, k)
}

/// [`refract`] when `cos θi` and the radicand `k` are already known (see [`Snell`]).
#[must_use]
pub fn refract_with(i: Vec3, n: Vec3, eta_r: f64, cos_i: f64, k: f64) -> Option<Vec3> {
    if k < 0.0 {
        return None;
    }
    let t = ((eta_r * cos_i - k.sqrt()) * n - eta_r * i).try_normalize();
    debug_assert!(
        t.is_none_or(crate::ground::math::is_finite3),
        "refract: the direction must be finite"
    );
    t
}

/// The refracted direction with the test and the square root written as two separate
/// formulas, as textbook code often has them: the naive variant, kept to show what
/// computing the radicand once buys.
///
/// ```text
/// TIR  if  ηr sin θi > 1,   sin θi = |n × I|
/// cos θt = √(1 − ηr² (1 − (n · I)²)),   T = (ηr (n · I) − cos θt) n − ηr I
/// ```
/// Within a few rounding errors of the critical angle the two formulas disagree: the test
/// says "refract" while the radicand is negative, and `cos θt` (and `T`) is NaN. The tracer
/// never calls it.
#[must_use]
pub fn refract_naive(d: Vec3, n: Vec3, eta_r: f64) -> Option<Vec3> {
    let i = -d;
    let cos_i = n.dot(i);
    let sin_i = n.cross(i).length();
    if eta_r * sin_i > 1.0 {
        return None;
    }
    let cos_t = (1.0 - eta_r * eta_r * (1.0 - cos_i * cos_i)).sqrt();
    Some(((eta_r * cos_i - cos_t) * n - eta_r * i).normalize())
}

/// Snell's law at a boundary, a unit a course may replace: the pseudocode's "compute
/// refraction direction T" (slide 12), with every decision slides 25-26 make.
pub trait Refraction {
    /// The refracted direction of the incoming direction `d` at a surface whose unit
    /// normal on its outside is `n`, for a ray in a medium of index `eta_i` going into one
    /// of index `eta_t`; `None` on total internal reflection.
    ///
    /// ```text
    /// n' = −n if d · n > 0, else n        (inside the object the normal is turned to face the ray)
    /// ηr = ηi / ηt,   I = −d,   cos θi = n' · I
    /// T = [ηr (n' · I) − √(1 − ηr² (1 − (n' · I)²))] n' − ηr I      (normalised)
    /// total internal reflection when the square root is imaginary
    /// ```
    /// `eta_i` is the index of the medium the ray is in, `eta_t` of the one beyond the
    /// surface (the tracer keeps the stack of media, [`MediumStack`]). Reference:
    /// [`Snell::new`] then [`refract_with`] (the radicand computed once).
    #[inline]
    fn refract(&self, d: Vec3, n: Vec3, eta_i: f64, eta_t: f64) -> Option<Vec3> {
        let n = facing(d, n);
        let snell = Snell::new(d, n, eta_i, eta_t);
        refract_with(-d, n, snell.eta_r(), snell.cos_i, snell.radicand)
    }
}

/// The normal `n` turned to face the incoming direction `d`: a ray that meets a surface
/// from behind (`d · n > 0`) is inside the object, and Snell's law wants the normal on the
/// ray's side.
///
/// ```text
/// n = −n if d · n > 0
/// ```
#[inline]
#[must_use]
pub fn facing(d: Vec3, n: Vec3) -> Vec3 {
    if d.dot(n) > 0.0 {
        -n
    } else {
        n
    }
}

/// The transparent objects a ray is inside, innermost last; each is a material index.
///
/// At a boundary the ray leaves the medium it is in (the innermost one) and enters the
/// other: entering object O pushes O; leaving O removes O. The index of refraction outside
/// everything is 1 (air). This gets the ratio right for nested objects (an air bubble in
/// glass, glass in water) where a single "inside or outside" flag cannot (Ray Tracing Gems
/// ch. 11). A fixed-size `Copy` value: no allocation per ray.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MediumStack {
    media: [u16; MediumStack::CAPACITY],
    len: u8,
}

impl MediumStack {
    /// The deepest nesting tracked; a ray nested deeper ignores the extra boundaries' media.
    pub const CAPACITY: usize = 8;

    /// The innermost medium, if the ray is inside any.
    #[must_use]
    pub fn innermost(&self) -> Option<usize> {
        (self.len > 0).then(|| usize::from(self.media[usize::from(self.len) - 1]))
    }

    /// True when the ray is inside `medium`.
    #[must_use]
    pub fn contains(&self, medium: usize) -> bool {
        self.media[..usize::from(self.len)]
            .iter()
            .any(|&m| usize::from(m) == medium)
    }

    /// The stack after entering `medium`.
    #[must_use]
    pub fn entered(mut self, medium: usize) -> Self {
        if usize::from(self.len) < Self::CAPACITY {
            if let Ok(m) = u16::try_from(medium) {
                self.media[usize::from(self.len)] = m;
                self.len += 1;
            }
        }
        self
    }

    /// The stack after leaving `medium` (its innermost occurrence; unchanged if absent).
    #[must_use]
    pub fn left(mut self, medium: usize) -> Self {
        let len = usize::from(self.len);
        if let Some(pos) = self.media[..len]
            .iter()
            .rposition(|&m| usize::from(m) == medium)
        {
            self.media.copy_within(pos + 1..len, pos);
            self.len -= 1;
        }
        self
    }

    /// Number of media the ray is inside.
    #[must_use]
    pub fn depth(&self) -> usize {
        usize::from(self.len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_goes_straight_through() {
        let t = refract(Vec3::NEG_Y, Vec3::Y, 1.0 / 1.5).unwrap();
        assert!((t - Vec3::NEG_Y).length() < 1e-15);
    }

    #[test]
    fn snell_by_hand_at_45_degrees() {
        // Air to glass at 45°: sin θt = sin 45° / 1.5 = 0.4714, θt = 28.13°.
        let d = Vec3::new(1.0, -1.0, 0.0).normalize();
        let t = refract(d, Vec3::Y, 1.0 / 1.5).unwrap();
        let sin_t = t.x;
        assert!((sin_t - 45f64.to_radians().sin() / 1.5).abs() < 1e-15);
        assert!(t.y < 0.0, "the refracted ray goes on to the other side");
        assert!((t.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn total_internal_reflection_beyond_the_critical_angle() {
        // Glass to air: θc = asin(1/1.5) = 41.81°. At 45° the radicand is negative.
        let s = Snell::new(Vec3::new(1.0, -1.0, 0.0).normalize(), Vec3::Y, 1.5, 1.0);
        // k = 1 − 1.5² (1 − 0.5) = 1 − 1.125 = −0.125.
        assert!((s.radicand + 0.125).abs() < 1e-15);
        assert!(s.is_total_internal_reflection());
        assert!(refract(Vec3::new(1.0, -1.0, 0.0).normalize(), Vec3::Y, 1.5).is_none());
        let below = 40f64.to_radians();
        assert!(refract(Vec3::new(below.sin(), -below.cos(), 0.0), Vec3::Y, 1.5).is_some());
    }

    #[test]
    fn refracting_back_returns_the_incident_direction() {
        let d = Vec3::new(0.3, -0.9, 0.2).normalize();
        let t = refract(d, Vec3::Y, 1.0 / 1.5).unwrap();
        // Leaving the glass along −t, the normal on that side is −y... reversing the path:
        let back = refract(-t, Vec3::NEG_Y, 1.5).unwrap();
        assert!((back + d).length() < 1e-15);
    }

    #[test]
    fn the_two_formula_variant_agrees_away_from_the_critical_angle_only() {
        let d = Vec3::new(0.3, -0.9, 0.2).normalize();
        let (a, b) = (
            refract(d, Vec3::Y, 1.0 / 1.5),
            refract_naive(d, Vec3::Y, 1.0 / 1.5),
        );
        assert!((a.unwrap() - b.unwrap()).length() < 1e-15);
        // Glass to air within 5·10⁻¹⁵ rad of θc = asin(1/1.5), about non-axis normals: the
        // test and the square root of the naive form disagree for some rays (NaN), the
        // single radicand never does.
        let theta_c = (1.0f64 / 1.5).asin();
        let mut nan = 0;
        for j in -500..=500 {
            let theta = theta_c + f64::from(j) * 1e-17;
            let n = Vec3::new(0.3 + 1e-3 * f64::from(j), 0.8, -0.52).normalize();
            let tangent = n.cross(Vec3::new(0.6, 0.1, 0.8)).normalize();
            let d = (theta.sin() * tangent - theta.cos() * n).normalize();
            assert!(refract(d, n, 1.5).is_none_or(|t| t.is_finite()));
            nan += usize::from(refract_naive(d, n, 1.5).is_some_and(|t| t.is_nan()));
        }
        assert!(nan > 0, "the naive form should produce NaN in the band");
    }

    #[test]
    fn medium_stack_nests_and_unwinds() {
        let air_in_glass = MediumStack::default().entered(3).entered(7);
        assert_eq!(air_in_glass.innermost(), Some(7));
        assert_eq!(air_in_glass.left(7).innermost(), Some(3));
        assert_eq!(air_in_glass.left(3).innermost(), Some(7));
        assert_eq!(MediumStack::default().left(2), MediumStack::default());
        assert!(air_in_glass.contains(3) && !air_in_glass.contains(4));
    }
}
