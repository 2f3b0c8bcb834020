//! The choices for what NFF leaves open: the intensity of lights and of the ambient light,
//! the field of view from `angle`, and the notes that say them in a converted scene.

use std::path::Path;

use super::lexer::Pos;
use super::spots::Record;

/// The depth SPD's statistics use: the viewing ray and four more generations.
pub const SPD_MAX_DEPTH: u32 = 5;

/// True for a token that is written as a number (digits, sign, point, exponent), not a
/// word that Rust's parser would also take (`inf`, `nan`).
pub(super) fn is_numeral(text: &str) -> bool {
    text.bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'))
}

/// The intensity of each of an NFF scene's `L` lights (times its colour, white when none is
/// given): what SPD's own POV-Ray export writes for its lights, whose renders are the pictures
/// to compare with (SPD 3.14, commit 5c860e2: `lscale = 1 / sqrt(NUM_LIGHTS)` for every format
/// but NFF and RTrace, in `src/balls.c`, `src/gears.c` and the other generators, written by
/// `lib_output_light` in `src/libpr1.c`).
///
/// ```text
/// I = 1 / √L          (1 when there is no light)
/// ```
#[must_use]
pub fn light_intensity(lights: usize) -> f64 {
    1.0 / (lights.max(1) as f64).sqrt()
}

/// The ambient light of an NFF scene: none. NFF has no ambient term, and SPD's POV-Ray export
/// gives the scenes' surfaces an ambient coefficient of 0 (the `ka` its generators pass to
/// `lib_output_color`; only balls' floor has 0.2), so their shadows are black.
pub const AMBIENT: f64 = 0.0;

/// NFF's `angle`, measured between the centres of the first and last of `rows` pixel rows,
/// as the full field of view from the top edge of the image to the bottom one.
///
/// ```text
/// fov = 2 atan(tan(angle / 2) · rows / (rows − 1))
/// ```
/// The angle itself for a single row.
#[must_use]
pub fn edge_to_edge_fov(angle_deg: f64, rows: f64) -> f64 {
    if rows <= 1.0 || !(angle_deg > 0.0 && angle_deg < 180.0) {
        return angle_deg;
    }
    let half = (angle_deg.to_radians() / 2.0).tan() * rows / (rows - 1.0);
    2.0 * half.atan().to_degrees()
}

/// The choices made for what NFF leaves open, as the converted scene's `notes` say them.
pub(super) fn mapping_notes(
    path: &Path,
    lights: usize,
    rows: u32,
    view: Option<&Record>,
    text: &str,
) -> Vec<String> {
    let angle = view
        .and_then(|v| v.numbers.get(9))
        .and_then(|pos| token_at(text, *pos))
        .unwrap_or("?");
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let i = light_intensity(lights);
    vec![
        format!("read from the NFF file {name}; scenes/README.md explains each choice below"),
        format!(
            "lights: NFF gives no intensity; each of the {lights} lights has its colour (white when none is given) times 1/√L = {i}, as SPD's own POV-Ray export writes them"
        ),
        format!("ambient: NFF has none; Ia = {AMBIENT}, as in SPD's POV-Ray export (shadows are black, as in SPD's pictures)"),
        "materials: `f r g b Kd Ks Shine T ior` gives color [r, g, b], kd Kd, ks Ks (the mirror weight) and specular Ks (the highlight weight, as SPD uses Ks for both), shininess Shine, kt T, and ior only where T > 0 (1 otherwise)".to_string(),
        format!(
            "view: `angle {angle}` spans the centres of the first and last of {rows} pixel rows; fov_deg = 2·atan(tan(angle/2)·{rows}/({rows} − 1)) spans the image from edge to edge; `hither` is not used (nothing is clipped)"
        ),
        "surfaces are seen from both sides: `T > 0` materials need it, and a negative radius (\"inside only\") is drawn as the same sphere, cylinder or cone".to_string(),
        "`c` with equal radii is a cylinder, otherwise a cone; `pp` patches are triangles with vertex normals; polygons with a clockwise turn are concave".to_string(),
        format!("max_depth {SPD_MAX_DEPTH} and min_weight 0: SPD's depth, without a weight cut-off; background black unless `b` is given"),
    ]
}

/// The text of the token at `pos`.
fn token_at(text: &str, pos: Pos) -> Option<&str> {
    let line = text.lines().nth(pos.line.checked_sub(1)?)?;
    let start = line.char_indices().nth(pos.column.checked_sub(1)?)?.0;
    line[start..].split_whitespace().next()
}
