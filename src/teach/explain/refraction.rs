//! The refraction stage (`--stage refraction`): the refraction ray's weight, Snell's law,
//! the radicand that decides total internal reflection and the refracted direction, or why
//! the ray is not traced (slides 25-26). Lesson `07-refraction.md` goes with it.

use crate::ground::math::Vec3;
use crate::record::raytree::{RayNode, SnellNode};
use crate::record::recorder::Outcome;
use crate::scene::material::Material;
use crate::stages::refraction::refraction_radicand;

use super::format::{num, signed_term, values, vec3};
use super::formulas::formula;
use super::step::{calc, Calc};
use super::walk::{At, Walker};
use super::Stage;

/// Slide 12 spawns both rays at every hit.
const NO_REFRACTION_DEPARTURE: &str =
    "the pseudocode of slide 12 traces a refraction ray at every hit; this \
    project traces none when Kt = 0: it would add Kt·It = 0, and its weight, weight · 0, is \
    below any MinWeight > 0 (with MinWeight = 0 the slide would trace it for nothing)";

impl Walker<'_> {
    /// The refraction ray `refraction` of `node`, or why the surface has none.
    pub(super) fn refraction(
        &mut self,
        node: &RayNode,
        refraction: Option<&RayNode>,
        at: &At<'_>,
        material: &Material,
    ) {
        if let Some(child) = refraction {
            self.refraction_step(node, child, at, material);
        } else {
            let step = self.push(
                at,
                Stage::Refraction,
                None,
                "refraction".to_string(),
                Vec::new(),
            );
            step.verdict = Some("Kt = 0: the surface is opaque, no refraction ray".to_string());
            step.departure = Some(NO_REFRACTION_DEPARTURE.to_string());
        }
    }

    /// The step of `node`'s refraction ray `child`: its weight, then Snell's law and the
    /// radicand that decides total internal reflection, and the direction if it is traced.
    pub(super) fn refraction_step(
        &mut self,
        node: &RayNode,
        child: &RayNode,
        at: &At<'_>,
        material: &Material,
    ) {
        let Some(hit) = &node.hit else { return };
        let d = node.direction.unwrap_or(Vec3::Z);
        let fw = formula("recursion.weight");
        let mut calcs = vec![calc(
            fw,
            fw.line("weight' = weight · Kt"),
            format!("{} · {}", num(node.weight), signed_term(material.kt)),
            num(child.weight),
            vec![child.weight],
        )];
        let title = format!("the refraction ray #{}", child.id);
        let Some(snell) = child.snell else {
            let verdict = self.cut_reason(child, "Kt", material.kt, node.weight);
            let departure = self.cut_departure(child);
            let step = self.push(at, Stage::Refraction, Some(fw), title, calcs);
            step.about = Some(child.id);
            step.verdict = Some(verdict);
            step.departure = departure;
            return;
        };
        let side = if hit.inside {
            "leaving the object"
        } else {
            "entering the object"
        };
        let bend = Bend::new(snell, hit.normal, -d);
        calcs.extend(bend.calcs());
        let k = bend.k;
        let mut note = (k != snell.radicand)
            .then(|| format!("the tracer's radicand: {}", num(snell.radicand)));
        let verdict = if child.outcome == Outcome::TotalInternalReflection {
            format!(
                "{side}: k = {} < 0, total internal reflection: no refraction ray; its share Kt goes to the reflection ray",
                num(k)
            )
        } else if child.outcome.is_not_traced() {
            self.cut_reason(child, "Kt", material.kt, node.weight)
        } else {
            let t = bend.direction(&mut calcs);
            if let Some(traced) = child
                .direction
                .filter(|&traced| (traced - t).length() > 1e-12)
            {
                note = Some(format!("the tracer's T = {}", vec3(traced)));
            }
            format!("{side}: k = {} ≥ 0, the refraction ray is traced", num(k))
        };
        let step = self.push(
            at,
            Stage::Refraction,
            Some(formula("refraction.direction")),
            title,
            calcs,
        );
        step.about = Some(child.id);
        step.verdict = Some(verdict);
        step.note = note;
    }
}

/// A ray meeting a refracting surface, as Snell's law takes it.
struct Bend {
    /// The indices on either side, as the tracer recorded them.
    snell: SnellNode,
    /// The normal, facing the incoming ray.
    n: Vec3,
    /// The direction back along the incoming ray, `I = −d`.
    i: Vec3,
    /// `ηr = ηi / ηt`.
    eta_r: f64,
    /// `cos θi = n · I`.
    cos_i: f64,
    /// The radicand, negative on total internal reflection.
    k: f64,
}

impl Bend {
    /// The ray along `−i` meeting the surface of normal `n`.
    ///
    /// ```text
    /// ηr = ηi / ηt,  cos θi = n · I,  k = 1 − ηr² (1 − cos² θi)
    /// ```
    fn new(snell: SnellNode, n: Vec3, i: Vec3) -> Self {
        let eta_r = snell.eta_i / snell.eta_t;
        let cos_i = n.dot(i);
        Self {
            snell,
            n,
            i,
            eta_r,
            cos_i,
            k: refraction_radicand(cos_i, eta_r),
        }
    }

    /// The calculations of the indices' ratio, the angle of incidence and the radicand.
    fn calcs(&self) -> [Calc; 3] {
        let (snell, eta_r, cos_i, k) = (&self.snell, self.eta_r, self.cos_i, self.k);
        let fe = formula("refraction.indices");
        let fc = formula("refraction.cos_i");
        let fk = formula("refraction.radicand");
        [
            calc(
                fe,
                fe.text,
                format!(
                    "{}, {}, {} / {}",
                    num(snell.eta_i),
                    num(snell.eta_t),
                    num(snell.eta_i),
                    signed_term(snell.eta_t)
                ),
                num(eta_r),
                vec![snell.eta_i, snell.eta_t, eta_r],
            ),
            calc(
                fc,
                fc.text,
                format!("{} · {}", vec3(self.n), vec3(self.i)),
                num(cos_i),
                vec![cos_i],
            ),
            calc(
                fk,
                fk.text,
                format!("1 − {}² (1 − {}²)", signed_term(eta_r), signed_term(cos_i)),
                num(k),
                vec![k],
            ),
        ]
    }

    /// The refracted direction `T` (for `k ≥ 0`), its calculation and Snell's law checked on
    /// it added to `calcs`.
    ///
    /// ```text
    /// T = [ηr (n · I) − √k] n − ηr I
    /// ηi sin θi = ηt sin θt
    /// ```
    fn direction(&self, calcs: &mut Vec<Calc>) -> Vec3 {
        let (snell, n, i) = (&self.snell, self.n, self.i);
        let (eta_r, cos_i, k) = (self.eta_r, self.cos_i, self.k);
        let ft = formula("refraction.direction");
        let t = ((eta_r * cos_i - k.sqrt()) * n - eta_r * i).normalize();
        calcs.push(calc(
            ft,
            ft.text,
            format!(
                "[{}·{} − √{}] {} − {}·{}",
                num(eta_r),
                signed_term(cos_i),
                num(k),
                vec3(n),
                signed_term(eta_r),
                vec3(i)
            ),
            vec3(t),
            values(t),
        ));
        let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
        let cos_t = -t.dot(n);
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let (left, right) = (snell.eta_i * sin_i, snell.eta_t * sin_t);
        let fs = formula("refraction.snell");
        calcs.push(calc(
            fs,
            fs.text,
            format!(
                "{} · {} = {} · {}",
                num(snell.eta_i),
                signed_term(sin_i),
                num(snell.eta_t),
                signed_term(sin_t)
            ),
            format!("{} = {}", num(left), num(right)),
            vec![left, right],
        ));
        t
    }
}
