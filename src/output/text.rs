//! The ray tree as an indented text tree, for the terminal.

use std::fmt::Write;

use crate::ground::math::{Color, Vec3};
use crate::record::raytree::{PixelTree, RayNode};
use crate::record::recorder::Outcome;

fn color(c: Color) -> String {
    format!("({:.4}, {:.4}, {:.4})", c.x, c.y, c.z)
}

fn vector(v: Vec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// A hit point: as [`vector`], unless every coordinate is too small to show in four
/// decimals but not all are zero (a point beside the origin), when each non-zero one is
/// written with an exponent, so that `(-1.9e-6, 0, -4.5e-5)` does not read
/// `(-0.0000, 0.0000, -0.0000)`.
fn point(p: Vec3) -> String {
    let tiny = |x: f64| x.abs() < 5e-5;
    if p == Vec3::ZERO || !(tiny(p.x) && tiny(p.y) && tiny(p.z)) {
        return vector(p);
    }
    let c = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{x:.1e}")
        }
    };
    format!("({}, {}, {})", c(p.x), c(p.y), c(p.z))
}

/// A hit's `t`: four decimals, or three significant digits below 0.01 (a hit that close
/// to the ray's start is where rounding matters).
fn distance(t: f64) -> String {
    if t != 0.0 && t.abs() < 0.01 {
        format!("{t:.2e}")
    } else {
        format!("{t:.4}")
    }
}

/// One line describing a node (without the tree drawing): its id, kind, depth and weight,
/// what it hit, how it ended, the colour it returns and its contribution to the pixel.
#[must_use]
pub fn node_line(node: &RayNode) -> String {
    let mut line = heading(node);
    if !outcome(&mut line, node) {
        return line;
    }
    if let Some(local) = node.local {
        let _ = write!(line, ", local {}", color(local));
    }
    let _ = write!(
        line,
        " → {}, contribution {}",
        color(node.color),
        color(node.contribution)
    );
    line
}

/// The start of a node's line: `#id kind (depth, weight[, Snell's law])[ to light i]`.
fn heading(node: &RayNode) -> String {
    let mut line = format!(
        "#{} {} (depth {}, weight {}",
        node.id,
        node.kind.name(),
        node.depth,
        trim(node.weight)
    );
    // Snell's law at the boundary the refraction ray crosses as it starts.
    if let Some(snell) = &node.snell {
        let _ = write!(
            line,
            ", ηi {} → ηt {}, cos θi {:.4}",
            trim(snell.eta_i),
            trim(snell.eta_t),
            snell.cos_i
        );
    }
    line.push(')');
    if let Some(light) = node.light {
        let _ = write!(line, " to light {light}");
    }
    line
}

/// Adds to `line` what the ray met: its hit, its blocker, the transmittance that filtered
/// it, or how it ended. False when it was not traced, and the line ends there.
fn outcome(line: &mut String, node: &RayNode) -> bool {
    match (&node.hit, node.outcome) {
        (Some(hit), _) => {
            let side = if hit.inside { ", from inside" } else { "" };
            let _ = write!(
                line,
                ": hit \"{}\" at t = {}{side}, p = {}",
                hit.object,
                distance(hit.t),
                point(hit.point)
            );
            if let Some(uv) = hit.uv {
                let _ = write!(line, ", uv = ({:.4}, {:.4})", uv.x, uv.y);
            }
        }
        (None, Outcome::Blocked) => {
            let _ = write!(
                line,
                ": blocked by \"{}\"",
                node.blocker.as_deref().unwrap_or("?")
            );
        }
        (None, Outcome::Filtered) => {
            let _ = write!(
                line,
                ": filtered, transmittance {:.4}",
                node.transmittance.unwrap_or(0.0)
            );
        }
        (None, Outcome::TotalInternalReflection) => {
            let radicand = node.snell.map_or(0.0, |s| s.radicand);
            let _ = write!(
                line,
                ": not traced (total_internal_reflection: 1 − ηr²(1 − cos²θi) = {radicand:.4} < 0)"
            );
            return false;
        }
        (None, outcome) if outcome.is_not_traced() => {
            let _ = write!(line, ": not traced ({})", outcome.name());
            // A shadow ray of an effect that is off still brings its light's share.
            if node.contribution != Color::ZERO {
                let _ = write!(line, ", contribution {}", color(node.contribution));
            }
            return false;
        }
        (None, outcome) => {
            let _ = write!(line, ": {}", outcome.name());
        }
    }
    true
}

/// `x` with four decimals, or six when it is small (a weight near `min_weight`), or in
/// exponent form when it is smaller still; trailing zeros removed.
fn trim(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a < 1e-4 {
        return format!("{x:.3e}");
    }
    let text = if a != 0.0 && a < 0.01 {
        format!("{x:.6}")
    } else {
        format!("{x:.4}")
    };
    let text = text.trim_end_matches('0').trim_end_matches('.');
    text.to_string()
}

/// The whole tree, drawn with box characters, one node per line.
#[must_use]
pub fn tree_text(tree: &PixelTree) -> String {
    let mut out = format!(
        "pixel ({}, {}) of {}: color {}\n",
        tree.pixel[0],
        tree.pixel[1],
        tree.scene,
        color(tree.color)
    );
    let count = tree.samples.len();
    for (i, sample) in tree.samples.iter().enumerate() {
        draw(&mut out, sample, "", i + 1 == count);
    }
    out
}

fn draw(out: &mut String, node: &RayNode, prefix: &str, last: bool) {
    let (branch, more) = if last {
        ("└─ ", "   ")
    } else {
        ("├─ ", "│  ")
    };
    let _ = writeln!(out, "{prefix}{branch}{}", node_line(node));
    let child_prefix = format!("{prefix}{more}");
    let count = node.children.len();
    for (i, child) in node.children.iter().enumerate() {
        draw(out, child, &child_prefix, i + 1 == count);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_beside_the_origin_and_near_hits_keep_their_digits() {
        assert_eq!(
            point(Vec3::new(-1.94e-6, 0.0, -4.5e-5)),
            "(-1.9e-6, 0, -4.5e-5)"
        );
        assert_eq!(point(Vec3::new(0.5, 1e-9, 0.0)), "(0.5000, 0.0000, 0.0000)");
        assert_eq!(point(Vec3::ZERO), "(0.0000, 0.0000, 0.0000)");
        assert_eq!(distance(4.52e-4), "4.52e-4");
        assert_eq!(distance(4.0), "4.0000");
    }

    #[test]
    fn small_weights_keep_their_digits() {
        assert_eq!(trim(1.0), "1");
        assert_eq!(trim(0.08), "0.08");
        assert_eq!(trim(0.005_76), "0.00576");
        assert_eq!(trim(0.000_576), "0.000576");
        assert_eq!(trim(0.000_057_6), "5.760e-5");
        assert_eq!(trim(0.0), "0");
    }
}
