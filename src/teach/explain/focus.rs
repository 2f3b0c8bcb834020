//! Explaining part of a pixel: one ray (`--ray N`), or the rays down to a depth of the tree
//! (`--depth D`). Both keep the steps in the tracer's order and say, under the header, what
//! was left out, so that a deep tree can be read a ray at a time.

use std::fmt::Write;

use crate::ground::error::{Error, Result};
use crate::record::raytree::{PixelTree, RayNode};

use super::step::Explanation;

/// The path from a viewing ray down to ray `id`: the rays, the first the viewing ray.
fn path_to<'t>(node: &'t RayNode, id: u32, path: &mut Vec<&'t RayNode>) -> bool {
    path.push(node);
    if node.id == id || node.children.iter().any(|c| path_to(c, id, path)) {
        return true;
    }
    path.pop();
    false
}

/// Ray numbers as short ranges: `#5-#9, #12`.
fn ranges(ids: &[u32]) -> String {
    let mut out = String::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        if !out.is_empty() {
            out.push_str(", ");
        }
        if j == i {
            let _ = write!(out, "#{}", ids[i]);
        } else {
            let _ = write!(out, "#{}-#{}", ids[i], ids[j]);
        }
        i = j + 1;
    }
    out
}

impl Explanation {
    /// Only ray `id` of `tree` (the tree explained): its own steps and the steps of its
    /// parent that spawn it or decide it is not traced, with its path from the viewing ray
    /// as context.
    ///
    /// # Errors
    /// [`Error::Usage`] when the tree has no ray `id`.
    pub fn ray(mut self, tree: &PixelTree, id: u32) -> Result<Self> {
        let mut path = Vec::new();
        if !tree.samples.iter().any(|s| path_to(s, id, &mut path)) {
            return Err(Error::Usage(format!(
                "--ray {id}: pixel {},{} has rays #1 to #{}",
                tree.pixel[0], tree.pixel[1], self.rays
            )));
        }
        let mut line = format!("ray #{id} of {}: ", self.rays);
        for (i, node) in path.iter().enumerate() {
            if i > 0 {
                line.push_str(" > ");
            }
            let _ = write!(line, "#{} {}", node.id, node.kind.name());
            if let (Some(hit), true) = (&node.hit, i + 1 < path.len()) {
                let _ = write!(line, " (hit \"{}\")", hit.object);
            }
        }
        let _ = write!(line, ", depth {}", path.last().map_or(0, |n| n.depth));
        self.context.push(line);
        self.steps
            .retain(|s| s.id == Some(id) || s.about == Some(id));
        Ok(self)
    }

    /// Only the rays down to `depth` (1: the viewing rays), with the rays left out named
    /// as context. The pixel's own step stays.
    #[must_use]
    pub fn down_to(mut self, depth: u32) -> Self {
        let mut left_out: Vec<u32> = self
            .steps
            .iter()
            .filter(|s| s.depth > depth)
            .filter_map(|s| s.id)
            .collect();
        left_out.sort_unstable();
        left_out.dedup();
        self.steps.retain(|s| s.depth <= depth);
        if !left_out.is_empty() {
            let shown = if left_out.len() > 40 {
                format!("{}, …", ranges(&left_out[..40]))
            } else {
                ranges(&left_out)
            };
            self.context.push(format!(
                "rays deeper than depth {depth} are not explained ({} of {}: {shown}); \
                 --ray N explains one of them",
                left_out.len(),
                self.rays
            ));
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_numbers_are_shown_as_ranges() {
        assert_eq!(ranges(&[5, 6, 7, 9, 12, 13]), "#5-#7, #9, #12-#13");
        assert_eq!(ranges(&[3]), "#3");
        assert_eq!(ranges(&[]), "");
    }
}
