//! A shadow ray to each light (slides 23-24: it only needs to know if something is hit),
//! with lesson 5's partially transparent blockers: the shadow ray from a point `p` on the
//! floor to the light, through a ball in its way. Through glass it is filtered by `Kt` at
//! each surface it crosses, `S = Π Kt`; at an opaque ball it stops at the first crossing,
//! `S = 0`.

use crate::geometry::sphere::Sphere;
use crate::ground::math::Vec3;
use crate::ground::ray::Ray;
use crate::scene::light::PointLight;
use crate::stages::intersection::sphere_crossings;
use crate::stages::kernels::Robust;
use crate::stages::shadow::{shadow_ray_from, Shadows};

use super::svg::{Canvas, BLUE, GREEN, GREY, INK, RED};

/// A panel's size in pixels.
const PANEL: (f64, f64) = (330.0, 330.0);

/// The point on the floor, the light, and the ball between them (in the `z = 0` plane).
const P: Vec3 = Vec3::new(0.0, 0.0, 0.0);
const LIGHT: Vec3 = Vec3::new(2.0, 4.6, 0.0);
const BALL: Sphere = Sphere {
    center: Vec3::new(1.15, 2.2, 0.0),
    radius: 0.75,
};

/// What the shadow ray meets: its ray, its `t_max`, each crossing's `t` with what `S` is
/// after it, for a ball of transmission `kt`.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowPath {
    /// The shadow ray from `p`.
    pub ray: Ray,
    /// Where it stops, just short of the light.
    pub t_max: f64,
    /// Each crossing of the ball: `t`, and `S` after it (`S = Π Kt` so far).
    pub crossings: Vec<(f64, f64)>,
}

impl ShadowPath {
    /// The shadow ray of the figure through a ball of transmission `kt`; an opaque ball
    /// (`kt = 0`) ends it at its first crossing.
    #[must_use]
    pub fn new(kt: f64) -> Self {
        let light = PointLight {
            position: LIGHT,
            color: Vec3::ONE,
        };
        let (ray, t_max) = shadow_ray_from(P, &light).expect("p is not at the light");
        let mut ts = Vec::new();
        sphere_crossings(&ray, &BALL, t_max, |t| ts.push(t));
        let mut s = 1.0;
        let mut crossings = Vec::new();
        for t in ts {
            s *= Robust.shadow_filter(kt);
            crossings.push((t, s));
            if s == 0.0 {
                break;
            }
        }
        Self {
            ray,
            t_max,
            crossings,
        }
    }
}

/// Two decimals, with a real minus sign.
fn num(x: f64) -> String {
    format!("{x:.2}").replace('-', "−")
}

/// One panel, its left edge at `left`.
fn panel(canvas: &mut Canvas, left: f64, kt: f64, title: &str) {
    canvas.title((left + 12.0, 22.0), title);
    let path = ShadowPath::new(kt);
    // World (x, y) to the panel: 55 pixels a unit, the floor 40 pixels above the bottom.
    let at = |v: Vec3| (left + 90.0 + 55.0 * v.x, PANEL.1 - 40.0 - 55.0 * v.y);
    canvas.line(
        (left + 20.0, at(P).1),
        (left + PANEL.0 - 20.0, at(P).1),
        GREY,
        false,
    );
    canvas.text(
        (left + PANEL.0 - 22.0, at(P).1 + 18.0),
        "floor",
        GREY,
        "end",
    );
    let ball_color = if kt > 0.0 { BLUE } else { INK };
    canvas.circle(at(BALL.center), 55.0 * BALL.radius, ball_color, false);
    let label = (
        at(BALL.center).0 + 55.0 * BALL.radius + 6.0,
        at(BALL.center).1,
    );
    canvas.text(label, &format!("Kt = {}", num(kt)), ball_color, "start");
    canvas.circle(at(LIGHT), 7.0, "#e0a800", true);
    canvas.text(
        (at(LIGHT).0 + 12.0, at(LIGHT).1 + 4.0),
        "light",
        INK,
        "start",
    );
    canvas.circle(at(P), 3.5, INK, true);
    canvas.text((at(P).0 - 8.0, at(P).1 + 18.0), "p", INK, "end");
    // The shadow ray: up to where it stops, then dashed (not traced) to the light.
    let last = path.crossings.last().copied();
    let stop = match last {
        Some((t, 0.0)) => t,
        _ => path.t_max,
    };
    canvas.arrow(at(P), at(path.ray.at(stop)), GREEN, false);
    if stop < path.t_max {
        canvas.line(at(path.ray.at(stop)), at(LIGHT), GREY, true);
    }
    canvas.text((at(P).0 + 18.0, at(P).1 - 30.0), "L", GREEN, "start");
    for (k, &(t, s)) in path.crossings.iter().enumerate() {
        let color = if s == 0.0 { RED } else { BLUE };
        let c = at(path.ray.at(t));
        canvas.circle(c, 4.5, color, true);
        let text = format!("t = {}: S = {}", num(t), num(s));
        canvas.text(
            (c.0 - 10.0, c.1 + 4.0 - 12.0 * k as f64),
            &text,
            color,
            "end",
        );
    }
    let verdict = match last {
        Some((_, 0.0)) => "S = 0 at the first opaque surface: p is in shadow".to_string(),
        Some((_, s)) => format!("S = Kt · Kt = {}: the light reaches p filtered", num(s)),
        None => "nothing in the way: S = 1".to_string(),
    };
    canvas.text((left + 12.0, PANEL.1 - 10.0), &verdict, INK, "start");
}

/// The figure: the same shadow ray through a glass ball (`Kt = 0.9`) and an opaque one.
#[must_use]
pub fn figure() -> String {
    let mut canvas = Canvas::new(
        (2.0 * PANEL.0) as u32,
        PANEL.1 as u32,
        "A shadow ray to each light (slides 23-24), through a partially transparent blocker and an opaque one",
    );
    panel(&mut canvas, 0.0, 0.9, "glass: filtered at each crossing");
    panel(&mut canvas, PANEL.0, 0.0, "opaque: blocked");
    canvas.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The crossings are where the ray is `R` from the centre (Pythagoras on the foot of
    /// the centre on the ray), and `S` is `Kt` per crossing.
    #[test]
    fn the_crossings_are_on_the_ball_and_each_filters_by_kt() {
        let glass = ShadowPath::new(0.9);
        let f = BALL.center - glass.ray.origin;
        let foot = f.dot(glass.ray.direction);
        let half = (BALL.radius.powi(2) - (f.length_squared() - foot * foot)).sqrt();
        assert_eq!(glass.crossings.len(), 2);
        assert!((glass.crossings[0].0 - (foot - half)).abs() < 1e-12);
        assert!((glass.crossings[1].0 - (foot + half)).abs() < 1e-12);
        assert!((glass.crossings[1].1 - 0.81).abs() < 1e-12);
        let opaque = ShadowPath::new(0.0);
        assert_eq!(opaque.crossings.len(), 1);
        assert_eq!(opaque.crossings[0].1, 0.0);
    }

    #[test]
    fn the_figure_says_filtered_and_blocked() {
        let svg = figure();
        assert!(svg.contains("S = Kt · Kt = 0.81"), "{svg}");
        assert!(svg.contains("S = 0 at the first opaque surface"), "{svg}");
    }
}
