//! The small pieces every part of the SVG is drawn with: the colour (and light tint) of
//! each kind of ray, XML escaping, and numbers written for the file: coordinates with two
//! decimals and never NaN, labels with about four significant digits, colours as `rgb()`
//! or as a short triple, and how wide a label will be drawn. The tree, the slice and the
//! legend all use them, so the same ray kind has the same colour and the same number reads
//! the same everywhere in the picture.

use crate::ground::math::Color;
use crate::ground::ray::RayKind;

/// The colour each kind of ray is drawn in.
#[must_use]
pub fn kind_color(kind: RayKind) -> &'static str {
    match kind {
        RayKind::Viewing => "#2563eb",
        RayKind::Shadow => "#ca8a04",
        RayKind::Reflection => "#059669",
        RayKind::Refraction => "#c026d3",
    }
}

/// A light tint of [`kind_color`], for box fills.
pub(super) fn kind_tint(kind: RayKind) -> &'static str {
    match kind {
        RayKind::Viewing => "#eff4ff",
        RayKind::Shadow => "#fdf8e6",
        RayKind::Reflection => "#ecfaf4",
        RayKind::Refraction => "#fbeefd",
    }
}

/// `text` with the five XML special characters escaped.
#[must_use]
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A coordinate for the SVG: two decimals, and 0 for anything not finite (never NaN).
pub(super) fn c(x: f64) -> String {
    if x.is_finite() {
        let text = format!("{x:.2}");
        if text == "-0.00" {
            "0.00".into()
        } else {
            text
        }
    } else {
        "0".into()
    }
}

/// A number for a label: about four significant digits, no exponent for everyday sizes.
pub(super) fn short(x: f64) -> String {
    if !x.is_finite() {
        return "?".into();
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        return format!("{x:.2e}");
    }
    let decimals = if a >= 100.0 {
        1
    } else if a >= 1.0 || a == 0.0 {
        3
    } else {
        // Four significant digits below 1.
        (3 - a.log10().floor() as i32).clamp(3, 6) as usize
    };
    let text = format!("{x:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" {
        "0".into()
    } else {
        text
    }
}

pub(super) fn triple(v: Color) -> String {
    format!("({}, {}, {})", short(v.x), short(v.y), short(v.z))
}

/// A colour as `rgb(r,g,b)`, clamped to what a screen shows.
pub(super) fn rgb(color: Color) -> String {
    let q = |x: f64| {
        if x.is_finite() {
            (x.clamp(0.0, 1.0) * 255.0).round() as u8
        } else {
            0
        }
    };
    format!("rgb({},{},{})", q(color.x), q(color.y), q(color.z))
}

/// At most `max` characters of `text`, with an ellipsis when cut.
pub(super) fn clip_text(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        text.to_string()
    } else {
        let mut cut: String = text.chars().take(max.saturating_sub(1)).collect();
        cut.push('…');
        cut
    }
}

/// How wide `text` is drawn at `size` pixels, a little more than DejaVu Sans (the font the
/// picture asks for first) gives it: digits and most letters about 0.64 em, narrow ones
/// (`i l j t f r`, space and punctuation) less, capitals, `#`, `→` and `×` more; bold 10 %
/// wider. Labels are placed with it so that none covers another.
pub(super) fn text_width(text: &str, size: f64, bold: bool) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            'i' | 'l' | 'j' | '|' | '\'' | '!' => 0.32,
            ' ' | '.' | ',' | ':' | ';' | '·' => 0.34,
            't' | 'f' | 'r' | '(' | ')' | '[' | ']' | '-' => 0.42,
            'm' | 'w' | 'M' | 'W' | '%' | '…' | '✕' => 1.0,
            '#' | '→' | '×' | '≥' | '≤' | '−' | '+' | '=' | '<' | '>' => 0.86,
            c if c.is_ascii_uppercase() => 0.8,
            _ => 0.64,
        })
        .sum();
    em * size * if bold { 1.1 } else { 1.0 }
}

/// A colour in few characters: one number for a grey.
pub(super) fn compact(c: Color) -> String {
    if c.x == c.y && c.y == c.z {
        short(c.x)
    } else {
        triple(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escape_covers_the_xml_specials() {
        assert_eq!(
            escape(r#"a<b & "c" 'd'>"#),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
    }

    #[test]
    fn numbers_are_finite_and_short() {
        assert_eq!(c(f64::NAN), "0");
        assert_eq!(c(f64::INFINITY), "0");
        assert_eq!(c(-0.0001), "0.00");
        assert_eq!(short(0.072), "0.072");
        assert_eq!(short(0.005_76), "0.00576");
        assert_eq!(short(1.0), "1");
        assert_eq!(short(1.530_123), "1.53");
        assert_eq!(short(0.000_012_3), "1.23e-5");
        assert_eq!(short(f64::NAN), "?");
    }
}
