//! The lecture's slides: the number printed under each one and its title, with the words a
//! text must use when it cites the slide (what the slide is about). The code, the formula
//! catalogue and the lessons cite slides by these numbers; the tests below read every
//! `slide N` in `src/` and `lessons/` and check that the slide exists and that the text
//! around the citation speaks of what the slide shows, so that a number off by one (or a
//! slide cited for the wrong stage) is caught.

/// One slide of the lecture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slide {
    /// The number printed under the slide.
    pub number: u32,
    /// Its title, as on the slide (the pseudocode slide has none; it is named here).
    pub title: &'static str,
    /// What it is about: a text citing it must use one of these (case-insensitive, each
    /// the start of a word; two-letter symbols such as `Il` whole words).
    pub about: &'static [&'static str],
}

/// Every slide, in order (slide 2 is a picture without text).
pub const SLIDES: &[Slide] = &[
    Slide {
        number: 1,
        title: "Ray Tracing",
        about: &["ray tracing"],
    },
    Slide {
        number: 2,
        title: "(a picture)",
        about: &[],
    },
    Slide {
        number: 3,
        title: "Ray Tracing – Global Illumination Model",
        about: &[
            "global illumination",
            "history",
            "appel",
            "kay",
            "greenberg",
            "whitted",
        ],
    },
    Slide {
        number: 4,
        title: "Principle of Ray Tracing",
        about: &["direct", "indirect"],
    },
    Slide {
        number: 5,
        title: "Ray Tracing Algorithm",
        about: &["propagat", "opposite", "light sources", "enter the eye"],
    },
    Slide {
        number: 6,
        title: "Ray Tracing Algorithm",
        about: &["view point", "through a pixel", "first object"],
    },
    Slide {
        number: 7,
        title: "Ray Tracing Algorithm",
        about: &[
            "four kinds",
            "kinds of ray",
            "ray kinds",
            "types of ray",
            "viewing ray",
            "shading test ray",
        ],
    },
    Slide {
        number: 8,
        title: "Ray Tracing Algorithm",
        about: &[
            "local",
            "intensity",
            "Il",
            "Is",
            "It",
            "Ks",
            "Kt",
            "weighted",
            "three parts",
        ],
    },
    Slide {
        number: 9,
        title: "Ray Tracing Algorithm",
        about: &["inverse", "ideal surfaces"],
    },
    Slide {
        number: 10,
        title: "Termination Criterion",
        about: &[
            "terminat",
            "criteri",
            "stop",
            "ended",
            "not traced",
            "min_weight",
            "max_depth",
            "depth",
            "hits nothing",
            "hit nothing",
            "background",
        ],
    },
    Slide {
        number: 11,
        title: "Algorithm",
        about: &["pixel", "view point", "unique ray"],
    },
    Slide {
        number: 12,
        title: "RayTracing (start, direction, weight, color) — the pseudocode",
        about: &[
            "pseudocode",
            "raytracing",
            "recurs",
            "tracer",
            "weight",
            "Ws",
            "Wt",
            "minweight",
            "color = Il",
            "closest",
            "all surfaces",
            "every object",
            "search",
            "black",
        ],
    },
    Slide {
        number: 13,
        title: "Ray Intersection",
        about: &["intersection", "e + t", "core", "hit point", "closest hit"],
    },
    Slide {
        number: 14,
        title: "Ray-Sphere Intersection",
        about: &["sphere", "bounding volume"],
    },
    Slide {
        number: 15,
        title: "Ray-Sphere Intersection",
        about: &["sphere", "quadratic", "coefficient"],
    },
    Slide {
        number: 16,
        title: "Ray-Sphere Intersection",
        about: &["sphere", "root", "discriminant", "behind the ray"],
    },
    Slide {
        number: 17,
        title: "Ray-Polygon Intersection",
        about: &["polygon"],
    },
    Slide {
        number: 18,
        title: "Ray-Polygon Intersection",
        about: &["polygon", "plane"],
    },
    Slide {
        number: 19,
        title: "Ray-Polygon Intersection",
        about: &["polygon", "edge", "half-plane"],
    },
    Slide {
        number: 20,
        title: "Ray-Polygon Intersection",
        about: &["polygon", "edge", "inside", "side of"],
    },
    Slide {
        number: 21,
        title: "Ray Tracing with Textures",
        about: &["textur", "texel"],
    },
    Slide {
        number: 22,
        title: "Shadows",
        about: &["shadow"],
    },
    Slide {
        number: 23,
        title: "Shadow Rays",
        about: &["shadow"],
    },
    Slide {
        number: 24,
        title: "Shadow Rays",
        about: &[
            "shadow",
            "light direction",
            "behind the surface",
            "n · L",
            "partially transparent",
        ],
    },
    Slide {
        number: 25,
        title: "Refraction Direction",
        about: &["refract", "snell", "index", "indices", "ηi"],
    },
    Slide {
        number: 26,
        title: "Refraction Direction Computation",
        about: &[
            "refract",
            "total internal",
            "normalize",
            "radicand",
            "cos θi",
            "n · I",
        ],
    },
];

/// The slide with this number, if the lecture has it.
#[must_use]
pub fn slide(number: u32) -> Option<&'static Slide> {
    SLIDES.iter().find(|s| s.number == number)
}

impl Slide {
    /// True when `text` speaks of what the slide is about (see [`Slide::about`]).
    #[must_use]
    pub fn is_named_in(&self, text: &str) -> bool {
        self.about.iter().any(|word| mentions(text, word))
    }
}

/// True when `word` starts a word of `text` (case-insensitive); a word of two letters or
/// fewer must be the whole word, in the same case (`Il`, `Ks`).
fn mentions(text: &str, word: &str) -> bool {
    let short = word.chars().count() <= 2;
    let (hay, needle) = if short {
        (text.to_string(), word.to_string())
    } else {
        (text.to_lowercase(), word.to_lowercase())
    };
    let is_word = |c: Option<char>| c.is_some_and(char::is_alphanumeric);
    hay.match_indices(&needle).any(|(at, _)| {
        let before = hay[..at].chars().next_back();
        let after = hay[at + needle.len()..].chars().next();
        !is_word(before) && (!short || !is_word(after))
    })
}

/// The slide numbers a citation starts with, such as `slide 15`, `slides 14-16` or
/// `slides 8 and 12`, from the text just after the word `slide` or `slides`.
#[must_use]
pub fn cited_numbers(after: &str) -> Vec<u32> {
    let mut numbers = Vec::new();
    let mut rest = after.trim_start();
    let mut range = false;
    loop {
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        let Ok(n) = digits.parse::<u32>() else { break };
        match numbers.last() {
            Some(&first) if range => numbers.extend(first + 1..=n),
            _ => numbers.push(n),
        }
        rest = &rest[digits.len()..];
        range = rest.starts_with('-') || rest.starts_with('–');
        if range {
            rest = &rest[rest.chars().next().map_or(0, char::len_utf8)..];
        } else if let Some(more) = rest.strip_prefix(" and ") {
            rest = more;
        } else if let Some(more) = rest
            .strip_prefix(", ")
            .filter(|m| m.starts_with(char::is_numeric))
        {
            rest = more;
        } else {
            break;
        }
    }
    numbers
}

/// Every citation in `text`: where it is (the byte offset of `slide`) and the slides cited.
#[must_use]
pub fn citations(text: &str) -> Vec<(usize, Vec<u32>)> {
    let mut found = Vec::new();
    for (at, _) in text.match_indices("slide") {
        let before = text[..at].chars().next_back();
        if before.is_some_and(char::is_alphanumeric) {
            continue;
        }
        // `slide 15` in backticks or brackets is an example of the format, not a citation.
        if before.is_some_and(|c| c == '`' || c == '[') {
            continue;
        }
        let after = &text[at + "slide".len()..];
        let after = after.strip_prefix('s').unwrap_or(after);
        if !after.starts_with(' ') {
            continue;
        }
        let numbers = cited_numbers(after);
        if !numbers.is_empty() {
            found.push((at, numbers));
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teach::explain::formulas::{Source, CATALOGUE};

    #[test]
    fn the_table_is_the_lecture_in_order() {
        for (i, s) in SLIDES.iter().enumerate() {
            assert_eq!(s.number as usize, i + 1);
        }
        assert_eq!(SLIDES.len(), 26);
        assert_eq!(slide(15).unwrap().title, "Ray-Sphere Intersection");
        assert_eq!(slide(25).unwrap().title, "Refraction Direction");
        assert!(slide(27).is_none());
    }

    #[test]
    fn citations_are_read_with_their_ranges() {
        assert_eq!(cited_numbers(" 15."), vec![15]);
        assert_eq!(cited_numbers(" 14-16)"), vec![14, 15, 16]);
        assert_eq!(cited_numbers(" 8 and 12"), vec![8, 12]);
        assert_eq!(cited_numbers(" 10, criterion 3"), vec![10]);
        let text = "the quadratic (slide 15), slides 25-26 and a slideshow 3";
        let found: Vec<_> = citations(text).into_iter().map(|(_, n)| n).collect();
        assert_eq!(found, vec![vec![15], vec![25, 26]]);
    }

    #[test]
    fn words_are_matched_at_word_starts() {
        let s = slide(8).unwrap();
        assert!(s.is_named_in("the local intensity"));
        assert!(s.is_named_in("weighted by Ks"));
        assert!(
            !s.is_named_in("until it is still"),
            "Il and It are whole words"
        );
        assert!(slide(25).unwrap().is_named_in("Refraction by Snell's law"));
        assert!(!slide(15).unwrap().is_named_in("a hemispherical dome"));
    }

    /// Every slide the catalogue cites exists, and the formula is about what the slide is.
    #[test]
    fn the_catalogue_cites_slides_that_show_its_formulas() {
        let mut cited = 0;
        for f in CATALOGUE {
            let Source::Slides(first, last) = f.source else {
                continue;
            };
            for n in first..=last {
                let s = slide(n).unwrap_or_else(|| panic!("{}: no slide {n}", f.id));
                let about = format!("{} {} {}", f.id.replace(['.', '_'], " "), f.name, f.text);
                assert!(
                    s.is_named_in(&about),
                    "{} cites slide {n} ({}), which is about {:?}",
                    f.id,
                    s.title,
                    s.about
                );
                cited += 1;
            }
        }
        assert!(cited >= 20, "{cited} citations");
    }

    /// The text before a citation, back to the start of its sentence (at most 160
    /// characters), with the citation's own parenthesis or clause.
    fn context(text: &str, at: usize) -> &str {
        let mut start = at.saturating_sub(160);
        while !text.is_char_boundary(start) {
            start += 1;
        }
        let before = &text[start..at];
        let from = [". ", ".\n", "\n\n", "//!\n", "///\n"]
            .iter()
            .filter_map(|end| before.rfind(end).map(|i| i + end.len()))
            .max()
            .unwrap_or(0);
        let mut end = (at + 80).min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let after = &text[at..end];
        let stop = after.find(['.', ';', '\n']).unwrap_or(after.len());
        &text[start + from..at + stop]
    }

    fn files(dir: &std::path::Path, ext: &str, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                files(&path, ext, out);
            } else if path.extension().is_some_and(|e| e == ext) {
                out.push(path);
            }
        }
    }

    /// Every `slide N` in the code and the lessons names a slide the lecture has, and the
    /// text around it speaks of what that slide shows; a title quoted after it is the
    /// slide's.
    #[test]
    fn every_citation_in_the_code_and_lessons_fits_its_slide() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut paths = Vec::new();
        files(&root.join("src"), "rs", &mut paths);
        files(&root.join("lessons"), "md", &mut paths);
        paths.push(root.join("README.md"));
        let mut checked = 0;
        let mut wrong = Vec::new();
        for path in paths {
            if path.ends_with("src/teach/explain/slides.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for (at, numbers) in citations(&text) {
                let line = text[..at].lines().count().max(1);
                let around = context(&text, at);
                for n in numbers {
                    let place = format!("{}:{line}", path.strip_prefix(root).unwrap().display());
                    match slide(n) {
                        None => wrong.push(format!("{place}: no slide {n}")),
                        Some(s) if !s.is_named_in(around) => wrong.push(format!(
                            "{place}: slide {n} ({}) is about {:?}, not {around:?}",
                            s.title, s.about
                        )),
                        Some(s) => {
                            let after = &text[at..];
                            if let Some(quoted) = after
                                .split_once(", \"")
                                .filter(|(cited, _)| cited.len() < 12)
                                .and_then(|(_, q)| q.split_once('"'))
                                .map(|(q, _)| q)
                            {
                                if !s.title.starts_with(quoted) {
                                    wrong.push(format!(
                                        "{place}: slide {n} is {:?}, not {quoted:?}",
                                        s.title
                                    ));
                                }
                            }
                        }
                    }
                    checked += 1;
                }
            }
        }
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
        assert!(checked >= 40, "{checked} citations checked");
    }
}
