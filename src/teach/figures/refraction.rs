//! Slide 26's drawing: the vectors of the refraction formula at one boundary, `I`, `n`,
//! `m` and `T` with the angles `θi` and `θt`, the slide's slip (its `m` has the wrong sign,
//! and so would the `T` it gives), and, from the glass side beyond the critical angle, the
//! total internal reflection where there is no `T`.

use crate::ground::math::Vec3;
use crate::stages::reflection::reflect;
use crate::stages::refraction::{refract_with, Snell};

use super::svg::{Canvas, BLUE, GREEN, GREY, INK, RED};

/// A panel's size in pixels.
const PANEL: (f64, f64) = (420.0, 395.0);

/// The length of a unit vector, in pixels.
const UNIT: f64 = 120.0;

/// The numbers of one boundary, all computed by the tracer's own functions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boundary {
    /// `ηi` and `ηt`.
    pub eta: (f64, f64),
    /// The angle of incidence, in degrees.
    pub theta_i_deg: f64,
    /// `d`: the incoming direction, in the plane `z = 0`, towards the surface `y = 0`.
    pub d: Vec3,
    /// `n = (0, 1, 0)`: the unit normal on the incoming side.
    pub n: Vec3,
    /// `I = −d`.
    pub i: Vec3,
    /// `m = (n cos θi − I) / sin θi`: the unit vector in the surface.
    pub m: Vec3,
    /// Snell's quantities (`cos θi`, the radicand `k`).
    pub snell: Snell,
    /// `T`, or `None` on total internal reflection.
    pub t: Option<Vec3>,
    /// `Rs = d − 2 (d · n) n`, the reflected direction.
    pub rs: Vec3,
}

impl Boundary {
    /// The boundary between indices `eta_i` (above, where the ray comes from) and `eta_t`,
    /// met at `theta_i_deg` from the normal.
    #[must_use]
    pub fn new(eta_i: f64, eta_t: f64, theta_i_deg: f64) -> Self {
        let (s, c) = theta_i_deg.to_radians().sin_cos();
        let d = Vec3::new(s, -c, 0.0);
        let n = Vec3::Y;
        let i = -d;
        let snell = Snell::new(d, n, eta_i, eta_t);
        let m = (n * snell.cos_i - i) / snell.sin_i();
        Self {
            eta: (eta_i, eta_t),
            theta_i_deg,
            d,
            n,
            i,
            m,
            snell,
            t: refract_with(i, n, snell.eta_r(), snell.cos_i, snell.radicand),
            rs: reflect(d, n),
        }
    }

    /// `θt` in degrees, from `T`: the angle between `T` and `−n`.
    #[must_use]
    pub fn theta_t_deg(&self) -> Option<f64> {
        self.t
            .map(|t| t.dot(-self.n).clamp(-1.0, 1.0).acos().to_degrees())
    }

    /// The slide's `m = (I − n cos θi) / sin θi`, and the `T` it would lead to:
    /// `−[ηr cos θi + cos θt] n + ηr I`.
    #[must_use]
    pub fn slip(&self) -> (Vec3, Option<Vec3>) {
        let eta_r = self.snell.eta_r();
        let wrong_t = self.t.map(|_| {
            -(eta_r * self.snell.cos_i + self.snell.radicand.sqrt()) * self.n + eta_r * self.i
        });
        (-self.m, wrong_t)
    }
}

/// A point of the panel whose boundary point is at `o`: `v` units along the world vector.
fn at(o: (f64, f64), v: Vec3, length: f64) -> (f64, f64) {
    (o.0 + length * v.x, o.1 - length * v.y)
}

/// The direction of `v` in the picture's frame (y down), in radians.
fn angle(v: Vec3) -> f64 {
    (-v.y).atan2(v.x)
}

/// Four decimals, with a real minus sign.
fn num(x: f64) -> String {
    let s = format!("{x:.4}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        return s.trim_start_matches('-').to_string();
    }
    s.replace('-', "−")
}

/// One panel, its top-left corner at `left`.
fn panel(canvas: &mut Canvas, left: f64, b: &Boundary, title: &str) {
    let o = (left + PANEL.0 / 2.0, 185.0);
    canvas.title((left + 12.0, 22.0), title);
    // The two media.
    canvas.line(
        (left + 12.0, o.1),
        (left + PANEL.0 - 12.0, o.1),
        GREY,
        false,
    );
    canvas.text(
        (left + 16.0, o.1 - 60.0),
        &format!("ηi = {}", b.eta.0),
        GREY,
        "start",
    );
    canvas.text(
        (left + 16.0, o.1 + 70.0),
        &format!("ηt = {}", b.eta.1),
        GREY,
        "start",
    );
    // The normal, both ways, and the incoming ray.
    canvas.arrow(o, at(o, b.n, UNIT), BLUE, false);
    canvas.text(at(o, b.n, UNIT + 14.0), "n", BLUE, "middle");
    canvas.line(o, at(o, -b.n, UNIT), GREY, true);
    canvas.text(at(o, -b.n, UNIT + 16.0), "−n", GREY, "middle");
    canvas.arrow(at(o, b.i, 1.6 * UNIT), at(o, b.i, 1.2 * UNIT), INK, false);
    canvas.text(at(o, b.i, 1.6 * UNIT + 14.0), "d", INK, "middle");
    canvas.arrow(o, at(o, b.i, UNIT), BLUE, false);
    let label = at(o, b.i, 0.8 * UNIT);
    canvas.text((label.0 - 12.0, label.1 + 16.0), "I = −d", BLUE, "end");
    canvas.arc(o, 42.0, angle(b.n), angle(b.i), BLUE);
    let mid_i = (b.n + b.i).normalize();
    canvas.text(at(o, mid_i, 56.0), "θi", BLUE, "middle");
    match (b.t, b.theta_t_deg()) {
        (Some(t), Some(_)) => {
            canvas.arrow(o, at(o, b.m, UNIT), BLUE, false);
            canvas.text(at(o, b.m, UNIT + 12.0), "m", BLUE, "start");
            let (wrong_m, wrong_t) = b.slip();
            canvas.arrow(o, at(o, wrong_m, UNIT), RED, true);
            canvas.text(at(o, wrong_m, UNIT + 8.0), "slide's m", RED, "end");
            if let Some(wrong_t) = wrong_t {
                canvas.arrow(o, at(o, wrong_t, UNIT), RED, true);
                canvas.text(at(o, wrong_t, UNIT + 14.0), "its T", RED, "end");
            }
            canvas.arrow(o, at(o, t, UNIT), GREEN, false);
            canvas.text(at(o, t, UNIT + 14.0), "T", GREEN, "start");
            canvas.arc(o, 42.0, angle(-b.n), angle(t), GREEN);
            let mid_t = (t - b.n).normalize();
            canvas.text(at(o, mid_t, 60.0), "θt", GREEN, "middle");
        }
        _ => {
            canvas.arrow(o, at(o, b.rs, UNIT), GREEN, false);
            canvas.text(at(o, b.rs, UNIT + 14.0), "Rs", GREEN, "start");
        }
    }
    let lines = numbers(b);
    for (k, line) in lines.iter().enumerate() {
        canvas.text((left + 12.0, 345.0 + 18.0 * k as f64), line, INK, "start");
    }
}

/// The numbers printed under a panel.
fn numbers(b: &Boundary) -> Vec<String> {
    let eta_r = b.snell.eta_r();
    let k = b.snell.radicand;
    let angles = match b.theta_t_deg() {
        Some(theta_t) => format!("θi = {:.1}°, θt = {theta_t:.1}°", b.theta_i_deg),
        None => format!("θi = {:.1}°", b.theta_i_deg),
    };
    let mut lines = vec![format!(
        "{angles}:  cos θi = n · I = {},  ηr = ηi / ηt = {}",
        num(b.snell.cos_i),
        num(eta_r)
    )];
    match b.t {
        Some(t) => {
            lines.push(format!("k = 1 − ηr² (1 − cos² θi) = {} = cos² θt", num(k)));
            lines.push(format!(
                "T = [ηr cos θi − √k] n − ηr I = ({}, {})",
                num(t.x),
                num(t.y)
            ));
        }
        None => {
            let critical = (b.eta.1 / b.eta.0).asin().to_degrees();
            lines.push(format!(
                "k = 1 − ηr² (1 − cos² θi) = {} < 0: no real √k",
                num(k)
            ));
            lines.push(format!(
                "θi > θc = {critical:.1}°: total internal reflection, only Rs"
            ));
        }
    }
    lines
}

/// The figure: air to glass at 45° (with the slide's slip drawn dashed), and glass to air
/// at 50°, beyond the critical angle.
#[must_use]
pub fn figure() -> String {
    let mut canvas = Canvas::new(
        (2.0 * PANEL.0) as u32,
        PANEL.1 as u32,
        "Slide 26: the vectors of the refraction formula",
    );
    panel(
        &mut canvas,
        0.0,
        &Boundary::new(1.0, 1.5, 45.0),
        "air to glass: T bends towards −n",
    );
    panel(
        &mut canvas,
        PANEL.0,
        &Boundary::new(1.5, 1.0, 50.0),
        "glass to air beyond θc: no T",
    );
    canvas.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The figure's numbers obey Snell's law, worked out apart from the tracer's formula.
    #[test]
    fn the_drawn_vectors_obey_snells_law() {
        let b = Boundary::new(1.0, 1.5, 45.0);
        let theta_t = b.theta_t_deg().unwrap();
        let expected = (45f64.to_radians().sin() / 1.5).asin().to_degrees();
        assert!((theta_t - expected).abs() < 1e-9, "{theta_t} {expected}");
        assert!((theta_t - 28.1255).abs() < 1e-4, "{theta_t}");
        // m lies in the surface, the way the ray travels.
        assert!((b.m - Vec3::X).length() < 1e-12, "{:?}", b.m);
        // The slide's T is the right one mirrored about the normal.
        let (wrong_m, wrong_t) = b.slip();
        let t = b.t.unwrap();
        assert_eq!(wrong_m, -b.m);
        let wrong_t = wrong_t.unwrap();
        assert!((wrong_t - Vec3::new(-t.x, t.y, 0.0)).length() < 1e-12);
        // Beyond the critical angle (41.8°) there is no T.
        let tir = Boundary::new(1.5, 1.0, 50.0);
        assert!(tir.t.is_none() && tir.snell.radicand < 0.0);
        let k = 1.0 - 2.25 * 50f64.to_radians().sin().powi(2);
        assert!((tir.snell.radicand - k).abs() < 1e-12);
    }

    #[test]
    fn the_figure_prints_its_numbers() {
        let svg = figure();
        assert!(svg.contains("θt = 28.1°"), "{svg}");
        assert!(svg.contains("= 0.7778 = cos² θt"), "{svg}");
        assert!(svg.contains("(0.4714, −0.8819)"), "{svg}");
        assert!(svg.contains("= −0.3204 &lt; 0"), "{svg}");
        assert!(svg.contains("θc = 41.8°"), "{svg}");
    }
}
