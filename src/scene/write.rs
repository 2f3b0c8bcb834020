//! Writing a scene file as JSON (what `whitted convert` produces): the settings one per
//! line, each material and each object on a line of its own, so that a scene of thousands
//! of objects stays readable and diffable. Numbers are written in their shortest form that
//! reads back to the same `f64`, so the written scene builds exactly the scene it came from.

use std::fmt::Write;

use super::file::SceneFile;
use crate::ground::error::{Error, Result};

fn json<T: serde::Serialize>(value: &T) -> Result<String> {
    serde_json::to_string(value)
        .map_err(|e| Error::Usage(format!("cannot write the scene as JSON: {e}")))
}

/// The scene file as JSON text.
///
/// # Errors
/// Only if serde cannot represent a value (which the scene's types rule out).
pub(super) fn scene_json(file: &SceneFile) -> Result<String> {
    let mut out = String::from("{\n");
    if !file.notes.is_empty() {
        out.push_str("  \"notes\": [\n");
        let notes: Result<Vec<String>> = file.notes.iter().map(json).collect();
        let _ = writeln!(out, "    {}\n  ],", notes?.join(",\n    "));
    }
    let _ = writeln!(out, "  \"camera\": {},", json(&file.camera)?);
    let _ = writeln!(out, "  \"background\": {},", json(&file.background)?);
    let _ = writeln!(out, "  \"ambient\": {},", json(&file.ambient)?);
    let _ = writeln!(out, "  \"max_depth\": {},", file.max_depth);
    let _ = writeln!(out, "  \"min_weight\": {},", json(&file.min_weight)?);
    if file.max_rays_per_pixel != super::DEFAULT_MAX_RAYS_PER_PIXEL {
        let _ = writeln!(
            out,
            "  \"max_rays_per_pixel\": {},",
            file.max_rays_per_pixel
        );
    }
    if let Some(effects) = &file.effects {
        let _ = writeln!(out, "  \"effects\": {},", json(effects)?);
    }
    let lights: Result<Vec<String>> = file.lights.iter().map(json).collect();
    let _ = writeln!(
        out,
        "  \"lights\": [\n    {}\n  ],",
        lights?.join(",\n    ")
    );
    let mut materials = Vec::new();
    for (name, m) in &file.materials {
        materials.push(format!("{}: {}", json(name)?, json(m)?));
    }
    let _ = writeln!(
        out,
        "  \"materials\": {{\n    {}\n  }},",
        materials.join(",\n    ")
    );
    let objects: Result<Vec<String>> = file.objects.iter().map(json).collect();
    let _ = writeln!(
        out,
        "  \"objects\": [\n    {}\n  ]",
        objects?.join(",\n    ")
    );
    out.push_str("}\n");
    Ok(out)
}
