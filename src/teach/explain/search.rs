//! How the accelerator found a ray's hit (`--stage search`, made only when asked for): the
//! nodes it visited, the bounding volumes it found missed and the objects it tested,
//! against the lecture's loop, which tests every object (slide 13: intersection is the core
//! cost). The other stages explain each test as the lecture computes it; this one says
//! which tests the search spent. Lesson `12-acceleration.md` goes with it.

use crate::ground::ray::{Ray, RayKind};
use crate::record::raytree::RayNode;
use crate::search::{Accel, AccelChoice, Blocker, Traversal};
use crate::stages::shadow::SHADOW_REACH;

use super::formulas::formula;
use super::step::calc;
use super::walk::{At, Walker};
use super::Stage;

impl Walker<'_> {
    /// The search for `node`'s hit, then for what is in the way of each of its shadow rays.
    pub(super) fn search(&mut self, node: &RayNode, at: &At<'_>) {
        if !self.search {
            return;
        }
        if let Some(d) = node.direction {
            let ray = Ray {
                origin: node.origin,
                direction: d,
            };
            let mut cost = Traversal::default();
            crate::with_kernels!(self.kernels, |k| self
                .accel
                .closest_hit(self.scene, k, &ray, &mut cost));
            let verdict = match &node.hit {
                Some(h) => format!("the closest hit: {} at t = {}", h.object, super::num(h.t)),
                None => "nothing is hit".to_string(),
            };
            self.search_step(at, None, "the search for the closest hit", cost, verdict);
        }
        for shadow in node.children.iter().filter(|c| c.kind == RayKind::Shadow) {
            let (Some(d), Some(index)) = (shadow.direction, shadow.light) else {
                continue;
            };
            if shadow.outcome.is_not_traced() {
                continue;
            }
            let ray = Ray {
                origin: shadow.origin,
                direction: d,
            };
            let light = &self.scene.lights[index];
            let t_max = (light.position - shadow.origin).length() * SHADOW_REACH;
            let mut cost = Traversal::default();
            crate::with_kernels!(self.kernels, |k| self.accel.transmittance(
                self.scene,
                k,
                &ray,
                t_max,
                Blocker::Lowest,
                &mut cost
            ));
            let verdict = match &shadow.blocker {
                Some(b) => format!("blocked by {b}"),
                None => format!(
                    "lets through S = {}",
                    super::num(shadow.transmittance.unwrap_or(1.0))
                ),
            };
            self.search_step(
                at,
                Some(shadow.id),
                &format!("the search along the shadow ray to light {index}"),
                cost,
                verdict,
            );
        }
    }

    fn search_step(
        &mut self,
        at: &At<'_>,
        about: Option<u32>,
        title: &str,
        cost: Traversal,
        verdict: String,
    ) {
        let objects = self.scene.objects.len();
        let accel = self.accel_choice;
        let tested = format!("{} of {objects} objects tested", cost.tests);
        let (f, calcs) = match accel {
            AccelChoice::None => {
                let f = formula("accel.list");
                let calcs = vec![calc(
                    f,
                    f.line("tests"),
                    objects.to_string(),
                    tested,
                    vec![cost.tests as f64],
                )];
                (f, calcs)
            }
            AccelChoice::Spheres => {
                let f = formula("accel.spheres");
                let calcs = vec![
                    calc(
                        f,
                        f.line("skip group"),
                        String::new(),
                        format!("{} spheres met, {} missed", cost.nodes, cost.missed),
                        vec![cost.nodes as f64, cost.missed as f64],
                    ),
                    calc(
                        f,
                        f.line("tests"),
                        String::new(),
                        tested,
                        vec![cost.tests as f64],
                    ),
                ];
                (f, calcs)
            }
            AccelChoice::Bvh => {
                let f = formula("accel.bvh");
                let calcs = vec![
                    calc(
                        f,
                        f.line("skip a box"),
                        String::new(),
                        format!("{} nodes visited, {} boxes missed", cost.nodes, cost.missed),
                        vec![cost.nodes as f64, cost.missed as f64],
                    ),
                    calc(
                        f,
                        f.line("tests"),
                        String::new(),
                        tested,
                        vec![cost.tests as f64],
                    ),
                ];
                (f, calcs)
            }
        };
        let first = !self.steps.iter().any(|s| s.stage == Stage::Search);
        let step = self.push(at, Stage::Search, Some(f), title.to_string(), calcs);
        step.about = about;
        step.verdict = Some(verdict);
        if first && accel != AccelChoice::None {
            step.note = Some(format!(
                "--accel {}; the lecture's loop (--accel none) tests all {objects} objects and finds the same",
                accel.name()
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::search::AccelChoice;
    use crate::teach::explain::{explain, explain_with_search, Stage};
    use crate::tracer::render::trace_pixels;
    use crate::tracer::Tracer;

    /// The counts the search steps give are the ones the tracer recorded in the tree, ray
    /// by ray; the lecture's loop tests every object.
    #[test]
    fn the_search_steps_count_what_the_tracer_counted() {
        let scene = crate::search::testing::scattered(60, 4);
        for accel in AccelChoice::ALL {
            let tracer = Tracer::new(&scene).with_accel(accel);
            for pixel in [(8, 8), (3, 11), (12, 2)] {
                let tree = &trace_pixels(&tracer, &[pixel])[0];
                let steps: Vec<_> = explain_with_search(&tracer, tree)
                    .steps
                    .into_iter()
                    .filter(|s| s.stage == Stage::Search)
                    .collect();
                // One search per traced ray, in the tracer's order.
                let traced: Vec<_> = tree
                    .nodes()
                    .filter(|n| !n.outcome.is_not_traced())
                    .collect();
                assert_eq!(steps.len(), traced.len(), "{accel:?} {pixel:?}");
                for (step, node) in steps.iter().zip(&traced) {
                    let tested = step.calcs.last().unwrap().value[0];
                    assert_eq!(
                        tested, node.tests as f64,
                        "{accel:?} {pixel:?} {}",
                        step.title
                    );
                    if accel == AccelChoice::None {
                        assert_eq!(step.calcs.len(), 1);
                        assert_eq!(node.tests, scene.objects.len() as u64);
                    } else {
                        assert_eq!(step.calcs[0].value[0], node.nodes_visited as f64);
                    }
                }
                assert!(explain(&tracer, tree)
                    .steps
                    .iter()
                    .all(|s| s.stage != Stage::Search));
            }
        }
    }
}
