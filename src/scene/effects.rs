//! Which effects the tracer simulates, and why the others are off.
//!
//! A scene lists the effects it wants (`"effects": [...]`); without that list it gets the
//! ones it uses (a transparent material calls for refraction, a light for shadows, ...).
//! The command line can only narrow the set. An effect that is off spawns no ray and costs
//! no intersection test.

use std::fmt;

use serde::{Deserialize, Serialize};

/// One optional effect of the Whitted algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Shadow rays towards each light (slides 22-24).
    Shadows,
    /// Reflection rays, weighted by `Ks` (slide 8).
    Reflection,
    /// Refraction rays, weighted by `Kt`, and total internal reflection (slides 25-26).
    Refraction,
    /// Texture lookups replacing the surface colour (slide 21).
    Textures,
}

impl Effect {
    /// Every effect, in the order the lessons add them.
    pub const ALL: [Effect; 4] = [
        Self::Shadows,
        Self::Reflection,
        Self::Refraction,
        Self::Textures,
    ];

    /// The name used in scene files and on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Shadows => "shadows",
            Self::Reflection => "reflection",
            Self::Refraction => "refraction",
            Self::Textures => "textures",
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

impl fmt::Display for Effect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of effects.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Effects(u8);

impl Effects {
    /// No effect at all: viewing rays and local intensity without shadows.
    pub const NONE: Effects = Effects(0);
    /// Every effect.
    pub const ALL: Effects = Effects(0b1111);

    /// True when `effect` is in the set.
    #[must_use]
    pub fn contains(self, effect: Effect) -> bool {
        self.0 & effect.bit() != 0
    }

    /// The set with `effect` added.
    #[must_use]
    pub fn with(self, effect: Effect) -> Self {
        Self(self.0 | effect.bit())
    }

    /// The set with `effect` removed.
    #[must_use]
    pub fn without(self, effect: Effect) -> Self {
        Self(self.0 & !effect.bit())
    }

    /// The effects in both sets.
    #[must_use]
    pub fn intersection(self, other: Self) -> Self {
        Self(self.0 & other.0)
    }

    /// The effects in the set, in [`Effect::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = Effect> {
        Effect::ALL.into_iter().filter(move |&e| self.contains(e))
    }
}

impl FromIterator<Effect> for Effects {
    fn from_iter<I: IntoIterator<Item = Effect>>(iter: I) -> Self {
        iter.into_iter().fold(Self::NONE, Self::with)
    }
}

/// Why an effect is off.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum OffReason {
    /// Nothing in the scene would use it; the text says what is missing.
    Unused(&'static str),
    /// The scene's `effects` list leaves it out.
    NotListed,
    /// `--effects` on the command line leaves it out.
    CommandLine,
}

impl fmt::Display for OffReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unused(why) => f.write_str(why),
            Self::NotListed => f.write_str("not in the scene's \"effects\" list"),
            Self::CommandLine => f.write_str("left out by --effects"),
        }
    }
}

/// The effects a render simulates and the reason for each one that is off.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EffectPlan {
    /// The effects that run.
    pub active: Effects,
    /// For each effect that is off, why.
    pub off: Vec<(Effect, OffReason)>,
}

impl EffectPlan {
    /// The plan for a scene that uses `used` and lists `listed` (or nothing).
    ///
    /// `unused_reason(effect)` says what the scene lacks for an effect it does not use.
    #[must_use]
    pub fn new(
        used: Effects,
        listed: Option<Effects>,
        unused_reason: impl Fn(Effect) -> &'static str,
    ) -> Self {
        let mut plan = Self {
            active: Effects::NONE,
            off: Vec::new(),
        };
        for effect in Effect::ALL {
            if listed.is_some_and(|l| !l.contains(effect)) {
                plan.off.push((effect, OffReason::NotListed));
            } else if !used.contains(effect) {
                plan.off
                    .push((effect, OffReason::Unused(unused_reason(effect))));
            } else {
                plan.active = plan.active.with(effect);
            }
        }
        plan
    }

    /// The plan narrowed to the effects `allowed` by the command line.
    #[must_use]
    pub fn narrowed(mut self, allowed: Effects) -> Self {
        for effect in self.active.iter() {
            if !allowed.contains(effect) {
                self.active = self.active.without(effect);
                self.off.push((effect, OffReason::CommandLine));
            }
        }
        self.off.sort_by_key(|(e, _)| *e);
        self
    }

    /// True when `effect` runs.
    #[must_use]
    pub fn is_on(&self, effect: Effect) -> bool {
        self.active.contains(effect)
    }

    /// One line per effect: `shadows: on` or `refraction: off (no material has kt > 0)`.
    #[must_use]
    pub fn describe(&self) -> Vec<String> {
        Effect::ALL
            .iter()
            .map(|&e| match self.off.iter().find(|(o, _)| *o == e) {
                Some((_, why)) => format!("{e}: off ({why})"),
                None => format!("{e}: on"),
            })
            .collect()
    }
}

/// The effects a command line names: a comma-separated list of [`Effect::name`]s, or
/// `none`.
///
/// # Errors
/// An unknown name, with the closest known one when there is one.
pub fn parse_effects(text: &str) -> std::result::Result<Effects, String> {
    if text.trim() == "none" {
        return Ok(Effects::NONE);
    }
    text.split(',')
        .map(|name| {
            let name = name.trim();
            let expected = "expected shadows, reflection, refraction, textures or none";
            if name == "none" {
                return Err(format!(
                    "\"none\" cannot be listed with other effects (\"{text}\"); \
                     give --effects none alone for no effect, or list only the effects wanted"
                ));
            }
            Effect::ALL
                .into_iter()
                .find(|e| e.name() == name)
                .ok_or_else(|| {
                    let names = Effect::ALL.map(Effect::name);
                    match crate::ground::error::closest(name, names.into_iter().chain(["none"])) {
                        Some(best) => {
                            format!(
                                "unknown effect \"{name}\", did you mean \"{best}\"? ({expected})"
                            )
                        }
                        None => format!("unknown effect \"{name}\"; {expected}"),
                    }
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reason(_: Effect) -> &'static str {
        "unused"
    }

    #[test]
    fn none_with_other_effects_says_what_is_wrong() {
        let message = parse_effects("none,shadows").unwrap_err();
        assert!(
            message.contains("\"none\" cannot be listed with other effects"),
            "{message}"
        );
        assert!(!message.contains("did you mean \"none\""), "{message}");
        let message = parse_effects("shadows, none").unwrap_err();
        assert!(message.contains("cannot be listed"), "{message}");
        assert_eq!(parse_effects(" none ").unwrap(), Effects::NONE);
        assert!(parse_effects("shadow")
            .unwrap_err()
            .contains("did you mean \"shadows\""));
    }

    #[test]
    fn an_unlisted_scene_gets_what_it_uses() {
        let used: Effects = [Effect::Shadows, Effect::Reflection].into_iter().collect();
        let plan = EffectPlan::new(used, None, reason);
        assert_eq!(plan.active, used);
        assert_eq!(plan.off.len(), 2);
    }

    #[test]
    fn the_list_and_the_command_line_only_narrow() {
        let used = Effects::ALL.without(Effect::Textures);
        let listed = Some(
            [Effect::Shadows, Effect::Textures, Effect::Refraction]
                .into_iter()
                .collect(),
        );
        let plan = EffectPlan::new(used, listed, reason);
        // Textures are listed but unused; reflection is used but not listed.
        assert_eq!(
            plan.active,
            [Effect::Shadows, Effect::Refraction].into_iter().collect()
        );
        let narrowed = plan.narrowed([Effect::Shadows].into_iter().collect());
        assert_eq!(narrowed.active, [Effect::Shadows].into_iter().collect());
        assert!(narrowed
            .off
            .contains(&(Effect::Refraction, OffReason::CommandLine)));
        assert_eq!(
            narrowed.describe()[2],
            "refraction: off (left out by --effects)"
        );
    }
}
