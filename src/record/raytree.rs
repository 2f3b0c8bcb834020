//! The ray tree: every ray a pixel spawned, as a tree, recorded by [`TreeRecorder`].
//!
//! Each [`RayNode`] is one ray (or one branch that was not traced, with its reason). Its
//! `color` is what it returns to its parent; a hit node's colour is
//! `local + Ks·(reflection child) + Kt·(refraction child)`, and the pixel's colour is the
//! average of its viewing rays. [`PixelTree`] serialises to the JSON documented in
//! `README.md` ("The ray tree").

use serde::{Deserialize, Serialize};

use crate::ground::math::{Color, Vec2, Vec3};
use crate::ground::ray::RayKind;
use crate::record::recorder::{HitRecord, Outcome, RayStart, Recorder};
use crate::scene::Scene;
use crate::stages::sampling::Sampling;

/// Version of the JSON schema of [`PixelTree`].
///
/// Version 2 added each node's `id` and `contribution`, and the outcome `budget`; version 3
/// each node's `tests` and `nodes_visited`.
pub const SCHEMA_VERSION: u32 = 3;

/// Where a ray hit, with the object named.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HitNode {
    /// Name of the object hit.
    pub object: String,
    /// Its index in the scene's `objects`.
    pub object_index: usize,
    /// Ray parameter of the hit (a distance, since directions are unit).
    pub t: f64,
    /// The hit point.
    pub point: Vec3,
    /// Unit normal, facing the incoming ray.
    pub normal: Vec3,
    /// True when the ray hit the surface from inside the object.
    pub inside: bool,
    /// Texture coordinates, when a texture was looked up.
    pub uv: Option<Vec2>,
    /// The surface colour used in shading (the texel when textured).
    pub surface_color: Color,
}

/// Snell's law at a refraction node.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SnellNode {
    /// Index of the medium the ray leaves.
    pub eta_i: f64,
    /// Index of the medium the ray enters.
    pub eta_t: f64,
    /// `cos θi = n · I`.
    pub cos_i: f64,
    /// `1 − ηr² (1 − cos² θi)`; negative means total internal reflection.
    pub radicand: f64,
}

/// One ray of the tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RayNode {
    /// The ray's number in its pixel, `#1` for the first viewing ray, counted in pre-order
    /// (a ray, then its shadow rays, its reflection subtree, its refraction subtree), across
    /// the pixel's samples. The same number names the ray in the text tree, the JSON, the
    /// SVG, `explain` and the grader.
    pub id: u32,
    /// Viewing, shadow, reflection or refraction.
    pub kind: RayKind,
    /// 1 for the viewing ray, one more per generation.
    pub depth: u32,
    /// Product of the coefficients along the path from the eye.
    pub weight: f64,
    /// Start point.
    pub origin: Vec3,
    /// Unit direction, or `null` for a branch whose direction was never computed.
    pub direction: Option<Vec3>,
    /// Where it hit, or `null`.
    pub hit: Option<HitNode>,
    /// How it ended.
    pub outcome: Outcome,
    /// For shadow rays: the index of the light.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub light: Option<usize>,
    /// For hits: the local intensity `Il`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub local: Option<Color>,
    /// What the ray returns to its parent (for a shadow ray, the light reaching the point).
    pub color: Color,
    /// The part of the pixel's colour that comes from this node's own term, not its
    /// children's: `w · weight · own`, where `own` is the ambient term `Ia·Kd·Cd` for a hit,
    /// its light's share of `Il` for a shadow ray, the background for a miss and 0 for a
    /// branch not traced, and `w` is the sample's weight in the pixel (`1/n²` on an `n × n`
    /// grid). The contributions of all the nodes of a pixel add up to its colour.
    pub contribution: Color,
    /// For shadow rays: the share of the light that passed (1 lit, 0 blocked).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transmittance: Option<f64>,
    /// For blocked shadow rays: the object in the way.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blocker: Option<String>,
    /// The ray-object intersection tests the search for this ray's hit (or, for a shadow
    /// ray, for what is in its way) ran: every object with `--accel none`, far fewer with
    /// an accelerator.
    pub tests: u64,
    /// The accelerator's nodes that search visited (BVH boxes, or bounding spheres whose
    /// objects were tested); 0 with `--accel none`.
    pub nodes_visited: u64,
    /// For refraction rays (and total internal reflection): Snell's law at the boundary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub snell: Option<SnellNode>,
    /// For viewing rays: the image position the ray passes through (pixel units).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<[f64; 2]>,
    /// The rays it spawned: shadow rays, then reflection, then refraction.
    pub children: Vec<RayNode>,
}

impl RayNode {
    fn new(start: &RayStart, outcome: Outcome) -> Self {
        Self {
            id: 0,
            kind: start.kind,
            depth: start.depth,
            weight: start.weight,
            origin: start.origin,
            direction: start.direction,
            hit: None,
            outcome,
            light: start.light,
            local: None,
            color: Color::ZERO,
            contribution: Color::ZERO,
            transmittance: None,
            blocker: None,
            tests: 0,
            nodes_visited: 0,
            snell: start.snell.map(|s| SnellNode {
                eta_i: s.eta_i,
                eta_t: s.eta_t,
                cos_i: s.cos_i,
                radicand: s.radicand,
            }),
            sample: None,
            children: Vec::new(),
        }
    }

    /// This node and all below it, depth first, parents before children.
    pub fn walk(&self) -> impl Iterator<Item = &RayNode> {
        let mut stack = vec![self];
        std::iter::from_fn(move || {
            let node = stack.pop()?;
            stack.extend(node.children.iter().rev());
            Some(node)
        })
    }

    /// Number of nodes in this subtree.
    #[must_use]
    pub fn len(&self) -> usize {
        self.walk().count()
    }

    /// Always false: a node counts itself.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// The whole tree of one pixel; its JSON is the `whitted trace --json` output.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PixelTree {
    /// [`SCHEMA_VERSION`].
    pub schema: u32,
    /// The scene file.
    pub scene: String,
    /// `[x, y]`, from the top-left.
    pub pixel: [u32; 2],
    /// The pixel's colour: the average of the samples' colours.
    pub color: Color,
    /// The effects that ran.
    pub effects: Vec<String>,
    /// One viewing ray per sample, each with its subtree.
    pub samples: Vec<RayNode>,
}

impl PixelTree {
    /// Every node of every sample, depth first.
    pub fn nodes(&self) -> impl Iterator<Item = &RayNode> {
        self.samples.iter().flat_map(RayNode::walk)
    }
}

/// Turns each node's own term (as recorded) into its contribution to the pixel:
/// `w · weight · own`.
fn scale_contributions(node: &mut RayNode, w: f64) {
    node.contribution *= w * node.weight;
    for child in &mut node.children {
        scale_contributions(child, w);
    }
}

/// A recorder that keeps every ray of the pixels it is given as [`PixelTree`]s.
#[derive(Debug)]
pub struct TreeRecorder<'s> {
    scene: &'s Scene,
    open: Vec<RayNode>,
    samples: Vec<RayNode>,
    sample: Option<[f64; 2]>,
    next_id: u32,
    /// The finished pixels, in the order they were traced.
    pub trees: Vec<PixelTree>,
}

impl<'s> TreeRecorder<'s> {
    /// An empty recorder for pixels of `scene`.
    #[must_use]
    pub fn new(scene: &'s Scene) -> Self {
        Self {
            scene,
            open: Vec::new(),
            samples: Vec::new(),
            sample: None,
            next_id: 1,
            trees: Vec::new(),
        }
    }

    fn numbered(&mut self, ray: &RayStart, outcome: Outcome) -> RayNode {
        let mut node = RayNode::new(ray, outcome);
        node.id = self.next_id;
        self.next_id += 1;
        node
    }

    fn attach(&mut self, node: RayNode) {
        match self.open.last_mut() {
            Some(parent) => parent.children.push(node),
            None => self.samples.push(node),
        }
    }
}

impl Recorder for TreeRecorder<'_> {
    fn begin_sample(&mut self, sx: f64, sy: f64) {
        self.sample = Some([sx, sy]);
    }

    fn enter(&mut self, ray: &RayStart) {
        let mut node = self.numbered(ray, Outcome::Hit);
        if ray.kind == RayKind::Viewing {
            node.sample = self.sample.take();
        }
        self.open.push(node);
    }

    fn intersection_tests(&mut self, count: u64) {
        if let Some(node) = self.open.last_mut() {
            node.tests += count;
        }
    }

    fn nodes_visited(&mut self, count: u64) {
        if let Some(node) = self.open.last_mut() {
            node.nodes_visited += count;
        }
    }

    fn hit(&mut self, hit: &HitRecord) {
        let object = self.scene.objects[hit.object].name.clone();
        if let Some(node) = self.open.last_mut() {
            node.hit = Some(HitNode {
                object,
                object_index: hit.object,
                t: hit.t,
                point: hit.point,
                normal: hit.normal,
                inside: hit.inside,
                uv: hit.uv,
                surface_color: hit.color,
            });
        }
    }

    fn local(&mut self, ambient: Color, il: Color) {
        if let Some(node) = self.open.last_mut() {
            node.local = Some(il);
            // The node's own term, scaled to its share of the pixel in `end_pixel`.
            node.contribution = ambient;
        }
    }

    fn light_share(&mut self, share: Color) {
        if let Some(shadow) = self
            .open
            .last_mut()
            .and_then(|parent| parent.children.last_mut())
        {
            shadow.contribution = share;
        }
    }

    fn shadow(&mut self, transmittance: f64, blocker: Option<usize>) {
        let name = blocker.map(|b| self.scene.objects[b].name.clone());
        if let Some(node) = self.open.last_mut() {
            node.transmittance = Some(transmittance);
            node.blocker = name;
        }
    }

    fn leave(&mut self, outcome: Outcome, color: Color) {
        if let Some(mut node) = self.open.pop() {
            node.outcome = outcome;
            node.color = color;
            if outcome == Outcome::Missed {
                node.contribution = color;
            }
            self.attach(node);
        }
    }

    fn not_traced(&mut self, ray: &RayStart, reason: Outcome) {
        let node = self.numbered(ray, reason);
        self.attach(node);
    }

    fn end_pixel(&mut self, x: u32, y: u32, color: Color, sampling: &Sampling) {
        let scene = self
            .scene
            .path
            .as_ref()
            .map_or_else(String::new, |p| p.display().to_string());
        let effects = self
            .scene
            .effects
            .active
            .iter()
            .map(|e| e.name().to_string())
            .collect();
        let mut samples = std::mem::take(&mut self.samples);
        let colors: Vec<Color> = samples.iter().map(|s| s.color).collect();
        for (sample, w) in samples.iter_mut().zip(sampling.sample_weights(&colors)) {
            scale_contributions(sample, w);
        }
        self.next_id = 1;
        self.trees.push(PixelTree {
            schema: SCHEMA_VERSION,
            scene,
            pixel: [x, y],
            color,
            effects,
            samples,
        });
    }
}
