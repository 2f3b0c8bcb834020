//! The walk over two trees side by side, in the order the tracer computes each quantity.

use crate::ground::math::UNIT_ROUNDOFF;
use crate::ground::ray::RayKind;
use crate::record::raytree::RayNode;

use super::{ray_label, Difference, Quantity, Tolerances, Value};

/// What a ray's parent decided about it, and how it ended.
const START: [Quantity; 10] = [
    Quantity::Depth,
    Quantity::Weight,
    Quantity::Origin,
    Quantity::Direction,
    Quantity::EtaI,
    Quantity::EtaT,
    Quantity::CosI,
    Quantity::Radicand,
    Quantity::Sample,
    Quantity::Outcome,
];

/// Where a traced ray hit, and what a shadow ray let through.
const HIT: [Quantity; 9] = [
    Quantity::Object,
    Quantity::T,
    Quantity::Point,
    Quantity::Normal,
    Quantity::Inside,
    Quantity::Uv,
    Quantity::SurfaceColor,
    Quantity::Transmittance,
    Quantity::Blocker,
];

/// The value of `quantity` at `node`.
#[must_use]
pub fn value(node: &RayNode, quantity: Quantity) -> Value {
    let hit = node.hit.as_ref();
    let snell = node.snell.as_ref();
    match quantity {
        Quantity::Rays => Value::Text(format!("#{} {}", node.id, ray_label(node))),
        Quantity::Depth => Value::Number(f64::from(node.depth)),
        Quantity::Weight => node.weight.into(),
        Quantity::Origin => node.origin.into(),
        Quantity::Direction => node.direction.into(),
        Quantity::EtaI => snell.map(|s| s.eta_i).into(),
        Quantity::EtaT => snell.map(|s| s.eta_t).into(),
        Quantity::CosI => snell.map(|s| s.cos_i).into(),
        Quantity::Radicand => snell.map(|s| s.radicand).into(),
        Quantity::Sample => node.sample.map_or(Value::None, Value::Pair),
        Quantity::Outcome => Value::Text(node.outcome.name().to_string()),
        Quantity::Object => hit.map_or(Value::None, |h| Value::Text(h.object.clone())),
        Quantity::T => hit.map(|h| h.t).into(),
        Quantity::Point => hit.map(|h| h.point).into(),
        Quantity::Normal => hit.map(|h| h.normal).into(),
        Quantity::Inside => hit.map_or(Value::None, |h| Value::Flag(h.inside)),
        Quantity::Uv => hit.and_then(|h| h.uv).into(),
        Quantity::SurfaceColor => hit.map(|h| h.surface_color).into(),
        Quantity::Transmittance => node.transmittance.into(),
        Quantity::Blocker => node.blocker.clone().map_or(Value::None, Value::Text),
        Quantity::Local => node.local.into(),
        Quantity::Color => node.color.into(),
        Quantity::Contribution => node.contribution.into(),
    }
}

/// The numbers of a value, if it is made of numbers.
fn numbers(value: &Value) -> Option<&[f64]> {
    match value {
        Value::Number(x) => Some(std::slice::from_ref(x)),
        Value::Vector(v) => Some(v),
        Value::Pair(p) => Some(p),
        _ => None,
    }
}

/// The two trees' walk: the tolerances, the scale of positions and what it found.
pub(super) struct Walk<'t> {
    pub(super) tolerances: &'t Tolerances,
    pub(super) extent: f64,
    pub(super) rays: usize,
    pub(super) differences: Vec<Difference>,
}

/// A child of A and the child of B at the same place; `None` where one tree has none.
type Pair<'t> = (Option<&'t RayNode>, Option<&'t RayNode>);

impl Walk<'_> {
    /// The scale of `quantity` for values of magnitude `a` and `b` (see the module docs).
    fn scale(&self, quantity: Quantity, a: f64, b: f64) -> f64 {
        match quantity {
            Quantity::T | Quantity::Origin | Quantity::Point => self.extent,
            Quantity::EtaI
            | Quantity::EtaT
            | Quantity::Uv
            | Quantity::Sample
            | Quantity::SurfaceColor
            | Quantity::Local
            | Quantity::Color
            | Quantity::Contribution => 1f64.max(a).max(b),
            _ => 1.0,
        }
    }

    /// Compares one quantity of two rays; records it if it differs beyond its tolerance.
    fn compare(&mut self, a: &RayNode, b: &RayNode, path: &str, quantity: Quantity) {
        let (va, vb) = (value(a, quantity), value(b, quantity));
        let (delta, tolerance) = match (numbers(&va), numbers(&vb)) {
            (Some(x), Some(y)) if x.len() == y.len() => {
                let magnitude = |v: &[f64]| v.iter().fold(0.0f64, |m, c| m.max(c.abs()));
                let tolerance = self.tolerances.get(quantity)
                    * UNIT_ROUNDOFF
                    * self.scale(quantity, magnitude(x), magnitude(y));
                let delta = x.iter().zip(y).fold(0.0f64, |m, (p, q)| {
                    let d = if p == q { 0.0 } else { (p - q).abs() };
                    if d.is_nan() {
                        f64::INFINITY
                    } else {
                        m.max(d)
                    }
                });
                if delta <= tolerance {
                    return;
                }
                (Some(delta), Some(tolerance))
            }
            _ if va == vb => return,
            _ => (None, None),
        };
        self.differences.push(Difference {
            a_id: Some(a.id),
            b_id: Some(b.id),
            path: path.to_string(),
            quantity,
            a: va,
            b: vb,
            delta,
            tolerance,
        });
    }

    /// One side has a ray the other lacks.
    pub(super) fn missing(&mut self, a: Option<&RayNode>, b: Option<&RayNode>, path: &str) {
        let describe = |n: Option<&RayNode>| {
            n.map_or(Value::None, |n| {
                Value::Text(format!("#{} {} ({})", n.id, ray_label(n), n.outcome.name()))
            })
        };
        self.differences.push(Difference {
            a_id: a.map(|n| n.id),
            b_id: b.map(|n| n.id),
            path: path.to_string(),
            quantity: Quantity::Rays,
            a: describe(a),
            b: describe(b),
            delta: None,
            tolerance: None,
        });
    }

    fn start(&mut self, a: &RayNode, b: &RayNode, path: &str) {
        self.rays += 1;
        for quantity in START {
            self.compare(a, b, path, quantity);
        }
    }

    fn traced(a: &RayNode, b: &RayNode) -> bool {
        !(a.outcome.is_not_traced() || b.outcome.is_not_traced())
    }

    /// Two rays at the same place in their trees, and everything below them.
    pub(super) fn node(&mut self, a: &RayNode, b: &RayNode, path: &str) {
        self.start(a, b, path);
        if Self::traced(a, b) {
            self.body(a, b, path);
        }
    }

    /// Everything of two traced rays after their start.
    fn body(&mut self, a: &RayNode, b: &RayNode, path: &str) {
        for quantity in HIT {
            self.compare(a, b, path, quantity);
        }

        // The shadow rays, then the local intensity they make.
        let pairs = pair_children(a, b);
        let kind_of = |p: &Pair<'_>| p.0.or(p.1).map(|n| n.kind);
        for pair in pairs.iter().filter(|p| kind_of(p) == Some(RayKind::Shadow)) {
            self.child(*pair, path);
        }
        self.compare(a, b, path, Quantity::Local);

        // Refraction is decided before reflection (its total internal reflection adds Kt to
        // the reflection's weight), and traced after it.
        let of_kind = |kind: RayKind| pairs.iter().copied().find(|p| kind_of(p) == Some(kind));
        let refraction = of_kind(RayKind::Refraction);
        if let Some((Some(x), Some(y))) = refraction {
            self.start(x, y, &format!("{path} > {}", ray_label(x)));
        }
        if let Some(pair) = of_kind(RayKind::Reflection) {
            self.child(pair, path);
        }
        match refraction {
            Some((Some(x), Some(y))) if Self::traced(x, y) => {
                self.body(x, y, &format!("{path} > {}", ray_label(x)));
            }
            Some((Some(_), Some(_))) | None => {}
            Some(pair) => self.child(pair, path),
        }
        self.compare(a, b, path, Quantity::Color);
        self.compare(a, b, path, Quantity::Contribution);
    }

    fn child(&mut self, pair: Pair<'_>, path: &str) {
        let label = pair.0.or(pair.1).map(ray_label).unwrap_or_default();
        let child_path = format!("{path} > {label}");
        match pair {
            (Some(x), Some(y)) => self.node(x, y, &child_path),
            (x, y) => self.missing(x, y, &child_path),
        }
    }
}

/// The children of `a` and `b` paired by kind and light, in `a`'s order, then those only
/// `b` has.
fn pair_children<'t>(a: &'t RayNode, b: &'t RayNode) -> Vec<Pair<'t>> {
    let key = |n: &RayNode| (n.kind, n.light);
    let mut pairs: Vec<Pair<'t>> = a
        .children
        .iter()
        .map(|x| (Some(x), b.children.iter().find(|y| key(y) == key(x))))
        .collect();
    for y in &b.children {
        if !a.children.iter().any(|x| key(x) == key(y)) {
            pairs.push((None, Some(y)));
        }
    }
    pairs
}
