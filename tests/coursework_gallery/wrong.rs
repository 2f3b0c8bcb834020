//! Stages with the common mistakes, one each: every one must fail, with the quantity it
//! gets wrong named at the place it goes wrong (the library's
//! `whitted::coursework::bugs`, which lesson 14 renders). Two more neither fail nor end:
//! one panics, one never returns; and one departs from the lecture without changing a
//! colour.

use whitted::coursework::prelude::*;

pub use whitted::coursework::bugs::bounce::{
    EtaInverted, IncomingNotReversed, NormalNotTurned, ReflectionFlipped, TirIgnored,
};
pub use whitted::coursework::bugs::intersection::{
    EdgesReversed, FarRoot, ForgotA, NegativeT, NoOffset, StrictEdges,
};
pub use whitted::coursework::bugs::recursion::{BothByKs, WeightsMultiplied};
pub use whitted::coursework::bugs::shading::{
    MirroredWrongSign, NoAmbient, NoReaching, RvUnclamped,
};
pub use whitted::coursework::bugs::shadows::{AlwaysShoots, OneMinusKt, PastTheLight};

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
