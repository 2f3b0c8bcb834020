//! The page's settings, as query parameters: the same options as the command line's
//! (`max_depth`, `min_weight`, `effects`, `samples`, `aa`, `aa_threshold`, `aa_depth`,
//! `kernels`), checked against the same limits. Each request carries its settings, so two
//! sets (the compare view's) never interfere.

use clap::ValueEnum;
use serde::Serialize;

use super::query::{ApiError, Query};
use crate::scene::effects::{Effect, Effects};
use crate::scene::{Scene, MAX_DEPTH_LIMIT};
use crate::stages::choice::KernelChoice;
use crate::stages::sampling::{
    Antialiasing, Sampling, DEFAULT_ADAPTIVE_DEPTH, DEFAULT_ADAPTIVE_THRESHOLD, MAX_ADAPTIVE_DEPTH,
};
use crate::tracer::Tracer;

/// The largest `samples` (an N×N grid), as on the command line.
pub const MAX_SAMPLES: u64 = 16;

/// The names of the settings' parameters.
pub const NAMES: [&str; 8] = [
    "max_depth",
    "min_weight",
    "effects",
    "samples",
    "aa",
    "aa_threshold",
    "aa_depth",
    "kernels",
];

/// How to trace, over the scene's own settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Settings {
    /// Overrides the scene's `max_depth`.
    pub max_depth: Option<u32>,
    /// Overrides the scene's `min_weight`.
    pub min_weight: Option<f64>,
    /// Narrows the scene's effects.
    #[serde(serialize_with = "effect_names")]
    pub effects: Option<Effects>,
    /// N×N viewing rays per pixel (grid sampling).
    pub samples: u32,
    /// Grid or adaptive antialiasing.
    #[serde(serialize_with = "value_name")]
    pub aa: Antialiasing,
    /// Adaptive antialiasing's threshold.
    pub aa_threshold: f64,
    /// Adaptive antialiasing's deepest split.
    pub aa_depth: u32,
    /// The intersection kernels.
    pub kernels: KernelChoice,
}

fn effect_names<S: serde::Serializer>(
    effects: &Option<Effects>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    effects
        .map(|e| e.iter().map(Effect::name).collect::<Vec<_>>())
        .serialize(serializer)
}

fn value_name<T: ValueEnum, S: serde::Serializer>(
    value: &T,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let name = value
        .to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default();
    serializer.serialize_str(&name)
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_depth: None,
            min_weight: None,
            effects: None,
            samples: 1,
            aa: Antialiasing::Grid,
            aa_threshold: DEFAULT_ADAPTIVE_THRESHOLD,
            aa_depth: DEFAULT_ADAPTIVE_DEPTH,
            kernels: KernelChoice::Robust,
        }
    }
}

/// True when `key` is a settings parameter, with `prefix` before its name.
#[must_use]
pub fn is_setting(key: &str, prefix: &str) -> bool {
    key.strip_prefix(prefix).is_some_and(|k| NAMES.contains(&k))
}

fn choice<T: ValueEnum>(key: &str, text: &str) -> Result<T, ApiError> {
    T::from_str(text.trim(), false).map_err(|_| {
        let names: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_string()))
            .collect();
        ApiError::bad(format!(
            "{key} = \"{text}\" is unknown; expected one of {}",
            names.join(", ")
        ))
    })
}

fn real(
    key: &str,
    text: &str,
    valid: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, ApiError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && valid(v) => Ok(v),
        _ => Err(ApiError::bad(format!(
            "{key} = \"{text}\" is not {expected}"
        ))),
    }
}

impl Settings {
    /// Reads the settings from `query`, each name after `prefix` (`""`, or `"b."` for the
    /// second set of the compare view); a parameter not given keeps its default.
    ///
    /// # Errors
    /// A value that is not valid, or over its limit: `400` saying which and why.
    pub fn from_query(query: &Query, prefix: &str) -> Result<Self, ApiError> {
        let key = |name: &str| format!("{prefix}{name}");
        let max_depth = query
            .number(&key("max_depth"), 1..=u64::from(MAX_DEPTH_LIMIT))?
            .map(|n| n as u32);
        let mut settings = Self {
            max_depth,
            ..Self::default()
        };
        if let Some(text) = query.get(&key("min_weight")) {
            settings.min_weight = Some(real(
                &key("min_weight"),
                text,
                |w| (0.0..=1.0).contains(&w),
                "a weight from 0 to 1",
            )?);
        }
        if let Some(text) = query.get(&key("effects")) {
            settings.effects = Some(
                crate::scene::effects::parse_effects(text)
                    .map_err(|e| ApiError::bad(format!("{}: {e}", key("effects"))))?,
            );
        }
        if let Some(n) = query.number(&key("samples"), 1..=MAX_SAMPLES)? {
            settings.samples = n as u32;
        }
        if let Some(text) = query.get(&key("aa")) {
            settings.aa = choice(&key("aa"), text)?;
        }
        if let Some(text) = query.get(&key("aa_threshold")) {
            settings.aa_threshold =
                real(&key("aa_threshold"), text, |t| t >= 0.0, "a threshold ≥ 0")?;
        }
        if let Some(n) = query.number(&key("aa_depth"), 0..=u64::from(MAX_ADAPTIVE_DEPTH))? {
            settings.aa_depth = n as u32;
        }
        if let Some(text) = query.get(&key("kernels")) {
            settings.kernels = choice(&key("kernels"), text)?;
        }
        Ok(settings)
    }

    /// A copy of `scene` with these settings' overrides, and with at most `max_rays` rays
    /// per pixel (the scene's own budget when it is lower).
    #[must_use]
    pub fn apply(&self, scene: &Scene, max_rays: u64) -> Scene {
        let mut out = scene.clone();
        if let Some(depth) = self.max_depth {
            out.max_depth = depth;
        }
        if let Some(weight) = self.min_weight {
            out.min_weight = weight;
        }
        if let Some(allowed) = self.effects {
            out.effects = out.effects.narrowed(allowed);
        }
        out.max_rays = out.max_rays.min(max_rays);
        out
    }

    /// How each pixel is sampled.
    #[must_use]
    pub fn sampling(&self) -> Sampling {
        match self.aa {
            Antialiasing::Grid => Sampling::Grid(self.samples),
            Antialiasing::Adaptive => Sampling::Adaptive {
                threshold: self.aa_threshold,
                depth: self.aa_depth,
            },
        }
    }

    /// The tracer for `scene` (already [`Settings::apply`]'d) with these settings.
    #[must_use]
    pub fn tracer<'s>(&self, scene: &'s Scene) -> Tracer<'s> {
        Tracer::new(scene)
            .with_kernels(self.kernels)
            .with_sampling(self.sampling())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(query: &str) -> Result<Settings, ApiError> {
        Settings::from_query(&Query::parse(query).unwrap(), "")
    }

    #[test]
    fn nothing_given_is_the_default() {
        assert_eq!(settings(""), Ok(Settings::default()));
    }

    #[test]
    fn every_setting_is_read() {
        let s = settings(
            "max_depth=3&min_weight=0.5&effects=shadows,refraction&samples=4&aa=adaptive&aa_threshold=0.1&aa_depth=3&kernels=naive-f32",
        )
        .unwrap();
        assert_eq!(s.max_depth, Some(3));
        assert_eq!(s.min_weight, Some(0.5));
        assert_eq!(
            s.effects,
            Some(Effects::NONE.with(Effect::Shadows).with(Effect::Refraction))
        );
        assert_eq!(s.samples, 4);
        assert_eq!(
            s.sampling(),
            Sampling::Adaptive {
                threshold: 0.1,
                depth: 3
            }
        );
        assert_eq!(s.kernels, KernelChoice::NaiveF32);
        let b = Settings::from_query(&Query::parse("b.max_depth=2&max_depth=5").unwrap(), "b.")
            .unwrap();
        assert_eq!(b.max_depth, Some(2));
    }

    #[test]
    fn values_over_the_limits_are_refused() {
        for query in [
            "max_depth=0",
            "max_depth=65",
            "samples=17",
            "samples=0",
            "min_weight=1.5",
            "min_weight=NaN",
            "aa_threshold=-1",
            "aa_depth=7",
            "effects=shadow",
            "kernels=fast",
            "aa=random",
        ] {
            let err = settings(query).unwrap_err();
            assert_eq!(err.status, 400, "{query}");
        }
        assert!(settings("effects=shadow")
            .unwrap_err()
            .message
            .contains("did you mean \"shadows\""));
    }

    #[test]
    fn apply_overrides_and_narrows() {
        let scene =
            crate::scene::load(std::path::Path::new("scenes/glass-cube.json")).expect("loads");
        let s = settings("max_depth=2&min_weight=0.25&effects=shadows").unwrap();
        let applied = s.apply(&scene, 100);
        assert_eq!(applied.max_depth, 2);
        assert_eq!(applied.min_weight, 0.25);
        assert!(applied.effects.is_on(Effect::Shadows));
        assert!(!applied.effects.is_on(Effect::Refraction));
        assert_eq!(applied.max_rays, 100);
        assert_eq!(Settings::default().apply(&scene, u64::MAX), scene);
        assert!(is_setting("b.kernels", "b.") && !is_setting("kernels", "b."));
    }
}
