//! Two ray trees compared node by node, and two pictures pixel by pixel.
//!
//! [`diff_trees`] walks two trees of one pixel (two settings, two kernels, a student's stages
//! against the reference) side by side and lists every quantity that differs by more than
//! its tolerance, each with the ray's id in both trees and its path (`viewing > refraction`).
//! The walk follows the order in which the tracer computes the quantities, so the first
//! difference is a cause and the ones after it are mostly its consequences:
//!
//! ```text
//! for each ray:  how it starts      depth, weight, origin, direction, Snell at its boundary
//!                how it ends        outcome (hit, missed, lit, ..., or why it was not traced)
//!                its hit            object, t, point, normal, inside, uv, surface colour
//!                a shadow ray's     transmittance, blocker
//!                its shadow rays, then its local intensity Il
//!                whether its refraction ray is traced (decided before the reflection)
//!                its reflection subtree, its refraction subtree
//!                its colour and its contribution to the pixel
//! ```
//! Children are matched by kind (and shadow rays by light); a ray that one tree has and the
//! other does not is one difference of [`Quantity::Rays`], and nothing below it is compared.
//!
//! Each quantity has its own tolerance, in units of the rounding error times the scale of
//! the numbers it is computed from:
//!
//! ```text
//! |a − b| ≤ k · u · scale          u = 2⁻⁵³ (f64), k per quantity (Tolerances)
//! scale = the trees' extent (their largest coordinate)   for t, origin and point
//!       = 1                                             for unit vectors, cos θi, radicand,
//!                                                       weight, transmittance
//!       = max(1, |a|, |b|)                              for ηi, ηt, uv and colours
//! ```
//! Vectors and colours compare by their largest component difference. [`diff_images`]
//! compares two pictures: RMSE, PSNR, the largest channel difference and a heat map.

use std::fmt::{self, Write};

use serde::Serialize;

mod image;
mod value;
mod walk;

use crate::ground::ray::RayKind;
use crate::record::raytree::{PixelTree, RayNode};

pub use image::{diff_images, ImageDiff};
pub use value::Value;
pub use walk::value;
use walk::Walk;

/// A quantity of a ray node that the diff compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// A ray that one tree has and the other does not.
    Rays,
    /// Depth in the tree.
    Depth,
    /// Product of the coefficients along the path.
    Weight,
    /// Start point `e`.
    Origin,
    /// Unit direction `d` (or whether it was computed at all).
    Direction,
    /// `ηi`, the index of the medium the ray leaves.
    EtaI,
    /// `ηt`, the index of the medium the ray enters.
    EtaT,
    /// `cos θi = n · I`.
    CosI,
    /// `1 − ηr² (1 − cos² θi)`.
    Radicand,
    /// The image position of a viewing ray.
    Sample,
    /// How the ray ended.
    Outcome,
    /// The object hit.
    Object,
    /// Ray parameter of the hit.
    T,
    /// The hit point.
    Point,
    /// The unit normal at the hit.
    Normal,
    /// Whether the ray hit from inside.
    Inside,
    /// Texture coordinates.
    Uv,
    /// The surface colour used in shading.
    SurfaceColor,
    /// What a shadow ray let through.
    Transmittance,
    /// The object that blocked a shadow ray.
    Blocker,
    /// The local intensity `Il`.
    Local,
    /// What the ray returns to its parent.
    Color,
    /// The part of the pixel from the node's own term.
    Contribution,
}

impl Quantity {
    /// Every quantity, in the order of the walk within one node.
    pub const ALL: [Quantity; 23] = [
        Self::Rays,
        Self::Depth,
        Self::Weight,
        Self::Origin,
        Self::Direction,
        Self::EtaI,
        Self::EtaT,
        Self::CosI,
        Self::Radicand,
        Self::Sample,
        Self::Outcome,
        Self::Object,
        Self::T,
        Self::Point,
        Self::Normal,
        Self::Inside,
        Self::Uv,
        Self::SurfaceColor,
        Self::Transmittance,
        Self::Blocker,
        Self::Local,
        Self::Color,
        Self::Contribution,
    ];

    /// The name used in reports, in JSON and by `--tolerance NAME=K`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Rays => "rays",
            Self::Depth => "depth",
            Self::Weight => "weight",
            Self::Origin => "origin",
            Self::Direction => "direction",
            Self::EtaI => "eta_i",
            Self::EtaT => "eta_t",
            Self::CosI => "cos_i",
            Self::Radicand => "radicand",
            Self::Sample => "sample",
            Self::Outcome => "outcome",
            Self::Object => "object",
            Self::T => "t",
            Self::Point => "point",
            Self::Normal => "normal",
            Self::Inside => "inside",
            Self::Uv => "uv",
            Self::SurfaceColor => "surface_color",
            Self::Transmittance => "transmittance",
            Self::Blocker => "blocker",
            Self::Local => "local",
            Self::Color => "color",
            Self::Contribution => "contribution",
        }
    }

    /// The quantity named `name` ([`Quantity::name`]).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    fn index(self) -> usize {
        Self::ALL.iter().position(|&q| q == self).unwrap_or(0)
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The `k` of each quantity's tolerance `k · u · scale` (see the module documentation).
/// Quantities that are not numbers (outcome, object, ...) must be equal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    k: [f64; Quantity::ALL.len()],
}

impl Default for Tolerances {
    /// 2¹² = 4096 rounding errors for every number: two computations of one formula in
    /// different but sound ways agree far better than that, and a mistake is off by far more.
    fn default() -> Self {
        Self::uniform(4096.0)
    }
}

impl Tolerances {
    /// The same `k` for every quantity.
    #[must_use]
    pub fn uniform(k: f64) -> Self {
        Self {
            k: [k; Quantity::ALL.len()],
        }
    }

    /// Exact comparison: `k = 0` for every quantity.
    #[must_use]
    pub fn exact() -> Self {
        Self::uniform(0.0)
    }

    /// The `k` of `quantity`.
    #[must_use]
    pub fn get(&self, quantity: Quantity) -> f64 {
        self.k[quantity.index()]
    }

    /// The same tolerances with `k` for `quantity`.
    #[must_use]
    pub fn with(mut self, quantity: Quantity, k: f64) -> Self {
        self.k[quantity.index()] = k;
        self
    }
}

/// One quantity that differs between tree A and tree B.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difference {
    /// The ray's id in tree A (`None` when only B has it).
    pub a_id: Option<u32>,
    /// The ray's id in tree B (`None` when only A has it).
    pub b_id: Option<u32>,
    /// Where the ray is: `viewing > reflection > shadow (light 1)`.
    pub path: String,
    /// What differs.
    pub quantity: Quantity,
    /// Its value in A.
    pub a: Value,
    /// Its value in B.
    pub b: Value,
    /// `|a − b|` (the largest component's) for numbers; `None` for names and absences.
    pub delta: Option<f64>,
    /// The tolerance it exceeds, `k · u · scale`; `None` for names and absences.
    pub tolerance: Option<f64>,
}

impl Difference {
    /// The ray as `#4 viewing > refraction` (with B's id too when it differs from A's).
    #[must_use]
    pub fn ray(&self) -> String {
        match (self.a_id, self.b_id) {
            (Some(a), Some(b)) if a == b => format!("#{a} {}", self.path),
            (Some(a), Some(b)) => format!("#{a} (B: #{b}) {}", self.path),
            (Some(a), None) => format!("#{a} {}", self.path),
            (None, Some(b)) => format!("(B: #{b}) {}", self.path),
            (None, None) => self.path.clone(),
        }
    }
}

impl fmt::Display for Difference {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}: A {} ≠ B {}",
            self.ray(),
            self.quantity,
            self.a,
            self.b
        )?;
        if let (Some(delta), Some(tolerance)) = (self.delta, self.tolerance) {
            write!(f, " (|Δ| = {delta:.3e} > {tolerance:.3e})")?;
        }
        Ok(())
    }
}

/// Everything that differs between two trees of one pixel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TreeDiff {
    /// The pixel of tree A.
    pub pixel: [u32; 2],
    /// The scale of positions: the largest coordinate in the two trees.
    pub extent: f64,
    /// The rays compared (pairs found in both trees).
    pub rays_compared: usize,
    /// Every difference, in the order of the walk (the first is the likeliest cause).
    pub differences: Vec<Difference>,
}

impl TreeDiff {
    /// True when nothing differs.
    #[must_use]
    pub fn is_same(&self) -> bool {
        self.differences.is_empty()
    }

    /// The first difference, if any.
    #[must_use]
    pub fn first(&self) -> Option<&Difference> {
        self.differences.first()
    }
}

/// The largest coordinate of any origin or hit point of the tree: the scale of its positions.
#[must_use]
pub fn extent(tree: &PixelTree) -> f64 {
    tree.nodes()
        .flat_map(|n| [Some(n.origin), n.hit.as_ref().map(|h| h.point)])
        .flatten()
        .filter(|p| crate::ground::math::is_finite3(*p))
        .map(|p| p.abs().max_element())
        .fold(1.0, f64::max)
}

/// The name of a child ray in a path.
#[must_use]
pub fn ray_label(node: &RayNode) -> String {
    match (node.kind, node.light) {
        (RayKind::Shadow, Some(light)) => format!("shadow (light {light})"),
        (kind, _) => kind.name().to_string(),
    }
}

/// The path of every sample's viewing ray: `viewing`, or `viewing 2` when there are several.
fn sample_label(index: usize, count: usize) -> String {
    if count > 1 {
        format!("viewing {}", index + 1)
    } else {
        "viewing".to_string()
    }
}

/// Compares tree `a` with tree `b` (see the module documentation).
///
/// ```
/// use whitted::teach::diff::{diff_trees, Quantity, Tolerances};
/// use whitted::tracer::render::trace_pixels;
/// use whitted::{scene, Tracer};
///
/// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/lessons/07-refraction.json");
/// let deep = scene::load(std::path::Path::new(path)).unwrap();
/// let shallow = whitted::Scene { max_depth: 2, ..deep.clone() };
/// let a = trace_pixels(&Tracer::new(&deep), &[(80, 60)]).remove(0);
/// let b = trace_pixels(&Tracer::new(&shallow), &[(80, 60)]).remove(0);
/// let diff = diff_trees(&a, &b, &Tolerances::default());
/// // The second refraction is cut at max_depth 2 before its direction is computed.
/// let first = diff.first().unwrap();
/// assert_eq!(first.path, "viewing > refraction > refraction");
/// assert_eq!(first.quantity, Quantity::Direction);
/// assert!(diff_trees(&a, &a, &Tolerances::exact()).is_same());
/// ```
#[must_use]
pub fn diff_trees(a: &PixelTree, b: &PixelTree, tolerances: &Tolerances) -> TreeDiff {
    let extent = extent(a).max(extent(b));
    let mut walk = Walk {
        tolerances,
        extent,
        rays: 0,
        differences: Vec::new(),
    };
    let count = a.samples.len().max(b.samples.len());
    for index in 0..count {
        let path = sample_label(index, count);
        match (a.samples.get(index), b.samples.get(index)) {
            (Some(x), Some(y)) => walk.node(x, y, &path),
            (x, y) => walk.missing(x, y, &path),
        }
    }
    TreeDiff {
        pixel: a.pixel,
        extent,
        rays_compared: walk.rays,
        differences: walk.differences,
    }
}

/// The ray with id `id` in `tree`, its parent and its path.
#[must_use]
pub fn find(tree: &PixelTree, id: u32) -> Option<Found<'_>> {
    fn search<'t>(
        node: &'t RayNode,
        parent: Option<&'t RayNode>,
        path: String,
        id: u32,
    ) -> Option<Found<'t>> {
        if node.id == id {
            return Some(Found { node, parent, path });
        }
        node.children
            .iter()
            .find_map(|c| search(c, Some(node), format!("{path} > {}", ray_label(c)), id))
    }
    let count = tree.samples.len();
    tree.samples
        .iter()
        .enumerate()
        .find_map(|(i, s)| search(s, None, sample_label(i, count), id))
}

/// A ray found in a tree by [`find`].
#[derive(Clone, Debug)]
pub struct Found<'t> {
    /// The ray.
    pub node: &'t RayNode,
    /// The ray that spawned it (`None` for a viewing ray).
    pub parent: Option<&'t RayNode>,
    /// Its path, as in [`Difference::path`].
    pub path: String,
}

/// The differences as text, one per line, after a line saying how many there are.
#[must_use]
pub fn to_text(diff: &TreeDiff) -> String {
    let mut text = String::new();
    if diff.is_same() {
        let _ = writeln!(
            text,
            "the trees agree: {} rays compared, every quantity within its tolerance",
            diff.rays_compared
        );
        return text;
    }
    let _ = writeln!(
        text,
        "{} difference(s) in {} rays compared; the first is the likeliest cause:",
        diff.differences.len(),
        diff.rays_compared
    );
    for d in &diff.differences {
        let _ = writeln!(text, "  {d}");
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::math::{Vec3, UNIT_ROUNDOFF};
    use crate::scene;
    use crate::tracer::render::trace_pixels;
    use crate::tracer::Tracer;
    use std::path::Path;

    fn tree(scene: &str, pixel: (u32, u32)) -> PixelTree {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = scene::load(&root.join(scene)).unwrap();
        trace_pixels(&Tracer::new(&scene), &[pixel]).remove(0)
    }

    #[test]
    fn a_tree_agrees_with_itself_exactly() {
        let a = tree("scenes/lessons/07-refraction.json", (80, 60));
        let diff = diff_trees(&a, &a.clone(), &Tolerances::exact());
        assert!(diff.is_same(), "{}", to_text(&diff));
        assert_eq!(diff.rays_compared, a.nodes().count());
    }

    #[test]
    fn a_changed_direction_is_found_at_its_ray_before_its_consequences() {
        let a = tree("scenes/lessons/07-refraction.json", (80, 60));
        let mut b = a.clone();
        // Tilt the refraction ray of the viewing ray (and change its colour, as it would).
        let refraction = b.samples[0]
            .children
            .iter_mut()
            .find(|c| c.kind == RayKind::Refraction)
            .unwrap();
        let d = refraction.direction.unwrap();
        refraction.direction = Some((d + Vec3::new(1e-6, 0.0, 0.0)).normalize());
        refraction.color += Vec3::splat(0.01);
        let id = refraction.id;
        b.samples[0].color += Vec3::splat(0.01);
        let diff = diff_trees(&a, &b, &Tolerances::default());
        let first = diff.first().unwrap();
        assert_eq!(first.quantity, Quantity::Direction);
        assert_eq!(first.a_id, Some(id));
        assert_eq!(first.path, "viewing > refraction");
        // Its colour differs too, and so does the viewing ray's; both come after.
        let later: Vec<_> = diff.differences[1..]
            .iter()
            .map(|d| (d.a_id, d.quantity))
            .collect();
        assert!(later.contains(&(Some(id), Quantity::Color)), "{later:?}");
        assert!(later.contains(&(Some(1), Quantity::Color)), "{later:?}");
        assert_eq!(diff.differences.last().unwrap().a_id, Some(1));
    }

    #[test]
    fn tolerances_are_rounding_errors_times_the_scale() {
        let a = tree("scenes/lessons/02-sphere.json", (80, 60));
        let mut b = a.clone();
        let t = a.samples[0].hit.as_ref().unwrap().t;
        // 100 ulps of t: within 4096 u · extent, beyond 10 u · extent.
        b.samples[0].hit.as_mut().unwrap().t = t + 100.0 * UNIT_ROUNDOFF * t;
        assert!(diff_trees(&a, &b, &Tolerances::default()).is_same());
        let strict = Tolerances::default().with(Quantity::T, 10.0);
        let diff = diff_trees(&a, &b, &strict);
        assert_eq!(diff.first().unwrap().quantity, Quantity::T);
        let expected = 10.0 * UNIT_ROUNDOFF * extent(&a);
        assert_eq!(diff.first().unwrap().tolerance, Some(expected));
    }

    #[test]
    fn a_missing_ray_is_one_difference_and_nothing_below_it() {
        let a = tree("scenes/lessons/05-shadows.json", (90, 80));
        let mut b = a.clone();
        let shadow = b.samples[0]
            .children
            .iter()
            .position(|c| c.kind == RayKind::Shadow)
            .unwrap();
        let removed = b.samples[0].children.remove(shadow);
        let diff = diff_trees(&a, &b, &Tolerances::default());
        let first = diff.first().unwrap();
        assert_eq!(first.quantity, Quantity::Rays);
        assert_eq!(first.a_id, Some(removed.id));
        assert_eq!(first.b_id, None);
        assert_eq!(
            first.path,
            format!("viewing > shadow (light {})", removed.light.unwrap())
        );
    }

    #[test]
    fn total_internal_reflection_is_named_before_the_reflection_weight_it_changes() {
        // Pixel 160,60 of the glass cube meets the back face beyond the critical angle.
        let a = tree("scenes/glass-cube.json", (160, 60));
        let tir = a
            .nodes()
            .find(|n| n.outcome == crate::record::recorder::Outcome::TotalInternalReflection)
            .expect("a total internal reflection")
            .id;
        let mut b = a.clone();
        fn untir(node: &mut RayNode, id: u32) {
            if node.id == id {
                node.outcome = crate::record::recorder::Outcome::Missed;
            }
            let parent_of_tir = node.children.iter().any(|c| c.id == id);
            for child in &mut node.children {
                if child.kind == RayKind::Reflection && parent_of_tir {
                    child.weight *= 0.5;
                }
                untir(child, id);
            }
        }
        for sample in &mut b.samples {
            untir(sample, tir);
        }
        let first = diff_trees(&a, &b, &Tolerances::default()).differences[0].clone();
        assert_eq!((first.a_id, first.quantity), (Some(tir), Quantity::Outcome));
    }

    #[test]
    fn find_gives_the_parent_and_the_path() {
        let a = tree("scenes/lessons/07-refraction.json", (80, 60));
        let refraction = a.samples[0]
            .children
            .iter()
            .find(|c| c.kind == RayKind::Refraction)
            .unwrap();
        let found = find(&a, refraction.id).unwrap();
        assert_eq!(found.path, "viewing > refraction");
        assert_eq!(found.parent.map(|p| p.id), Some(1));
        assert!(find(&a, 10_000).is_none());
    }
}
