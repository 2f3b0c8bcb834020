//! The lecture's slides: the number printed under each one and its title, with the phrases
//! a text must use when it cites the slide (what that slide, and no neighbour of it, shows).
//! The code, the formula catalogue and the lessons cite slides by these numbers; the tests
//! below read every `slide N` in `src/` and `lessons/` and check that the slide exists and
//! that the text around the citation speaks of what the slide shows, so that a number off
//! by one (or a slide cited for the wrong stage) is caught.
//!
//! Three runs of slides treat one subject over several pages: the sphere (14–16), the
//! polygon (17–20) and shadows (22–24). A word such as "sphere" fits every slide of its run,
//! so it only backs a citation of the whole run or part of it (`slides 14-16`, its
//! [`Slide::topic`]); a citation of one slide must use a phrase of that slide alone
//! ([`Slide::about`]), and the phrases of neighbours in a run never name each other.

/// One slide of the lecture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slide {
    /// The number printed under the slide.
    pub number: u32,
    /// Its title, as on the slide (the pseudocode slide has none; it is named here).
    pub title: &'static str,
    /// What it is about, and its neighbours are not: a text citing it must use one of these
    /// (case-insensitive, each the start of a word; two-letter symbols such as `Il` whole
    /// words).
    pub about: &'static [&'static str],
    /// The subject it shares with the other slides of its run (the sphere's, the polygon's,
    /// the shadows'): enough for a citation of several slides, never for one alone.
    pub topic: &'static [&'static str],
}

/// The runs of slides on one subject, first and last, where a citation one off would land
/// on a slide of the same title.
pub const RUNS: [(u32, u32); 3] = [(14, 16), (17, 20), (22, 24)];

/// Every slide, in order (slide 2 is a picture without text).
pub const SLIDES: &[Slide] = &[
    Slide {
        number: 1,
        title: "Ray Tracing",
        about: &["ray tracing"],
        topic: &[],
    },
    Slide {
        number: 2,
        title: "(a picture)",
        about: &[],
        topic: &[],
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
            "whitted developed",
            "1981",
        ],
        topic: &[],
    },
    Slide {
        number: 4,
        title: "Principle of Ray Tracing",
        about: &["direct", "indirect", "light interaction"],
        topic: &[],
    },
    Slide {
        number: 5,
        title: "Ray Tracing Algorithm",
        about: &[
            "propagat",
            "opposite",
            "light sources issue",
            "enter the eye",
        ],
        topic: &["ray tracing algorithm"],
    },
    Slide {
        number: 6,
        title: "Ray Tracing Algorithm",
        about: &["view point", "through a pixel", "first object", "issued"],
        topic: &["ray tracing algorithm"],
    },
    Slide {
        number: 7,
        title: "Ray Tracing Algorithm",
        about: &[
            "four kinds",
            "kinds of ray",
            "ray kinds",
            "types of ray",
            "4 types",
            "shading test ray",
        ],
        topic: &[
            "viewing ray",
            "shadow ray",
            "reflection ray",
            "refraction ray",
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
            "3 parts",
        ],
        topic: &["ray tracing algorithm"],
    },
    Slide {
        number: 9,
        title: "Ray Tracing Algorithm",
        about: &["inverse", "ideal surfaces"],
        topic: &["ray tracing algorithm"],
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
        topic: &[],
    },
    Slide {
        number: 11,
        title: "Algorithm",
        about: &[
            "unique ray",
            "each pixel",
            "every pixel",
            "colour of the pixel",
            "color of the pixel",
            "pixel's colour",
            "viewing ray's direction",
        ],
        topic: &["viewing ray", "pixel"],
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
        topic: &[],
    },
    Slide {
        number: 13,
        title: "Ray Intersection",
        about: &[
            "intersection",
            "e + t",
            "core",
            "hit point",
            "closest hit",
            "t > 0",
        ],
        topic: &[],
    },
    Slide {
        number: 14,
        title: "Ray-Sphere Intersection",
        about: &["bounding", "most commonly used"],
        topic: &["sphere", "ray-sphere"],
    },
    Slide {
        number: 15,
        title: "Ray-Sphere Intersection",
        about: &["quadratic", "coefficient", "sphere's equation"],
        topic: &["sphere", "ray-sphere"],
    },
    Slide {
        number: 16,
        title: "Ray-Sphere Intersection",
        about: &[
            "discriminant",
            "root",
            "behind the ray",
            "tangent",
            "t < 0",
            "sphere's normal",
            "sphere's unit normal",
            "unit outward normal",
            "B² − 4",
            "(xi − xc)/R",
        ],
        topic: &["sphere", "ray-sphere"],
    },
    Slide {
        number: 17,
        title: "Ray-Polygon Intersection",
        about: &["two tests", "two steps"],
        topic: &["polygon", "ray-polygon", "plane", "edge"],
    },
    Slide {
        number: 18,
        title: "Ray-Polygon Intersection",
        about: &[
            "plane",
            "normal",
            "np",
            "d · n",
            "parallel",
            "(p1 − p0) × (p2 − p0)",
        ],
        topic: &["polygon", "ray-polygon", "edge"],
    },
    Slide {
        number: 19,
        title: "Ray-Polygon Intersection",
        about: &["half-plane", "perpendicular", "qi =", "convex"],
        topic: &["polygon", "ray-polygon", "plane", "edge"],
    },
    Slide {
        number: 20,
        title: "Ray-Polygon Intersection",
        about: &[
            "inside",
            "inner side",
            "left side",
            "side of",
            "pt",
            "(pt − pi) · qi",
        ],
        topic: &["polygon", "ray-polygon", "plane", "edge"],
    },
    Slide {
        number: 21,
        title: "Ray Tracing with Textures",
        about: &["textur", "texel"],
        topic: &[],
    },
    Slide {
        number: 22,
        title: "Shadows",
        about: &["in shadow", "got blocked", "blocked between"],
        topic: &["shadow"],
    },
    Slide {
        number: 23,
        title: "Shadow Rays",
        about: &[
            "each light",
            "every light",
            "easily be computed",
            "in between",
            "light is only allowed",
        ],
        topic: &["shadow"],
    },
    Slide {
        number: 24,
        title: "Shadow Rays",
        about: &[
            "in front of the surface",
            "light direction",
            "behind the surface",
            "n · L",
            "N · L",
            "negative",
            "partially transparent",
            "more computations",
            "light is behind",
            "only need",
            "whether something",
            "if something is hit",
        ],
        topic: &["shadow"],
    },
    Slide {
        number: 25,
        title: "Refraction Direction",
        about: &[
            "snell",
            "index",
            "indices",
            "ηi",
            "transparent objects refract",
        ],
        topic: &["refract"],
    },
    Slide {
        number: 26,
        title: "Refraction Direction Computation",
        about: &[
            "total internal",
            "critical angle",
            "normalize",
            "radicand",
            "cos θi",
            "n · I",
            "square root",
            "derivation",
        ],
        topic: &["refract"],
    },
];

/// The slide with this number, if the lecture has it.
#[must_use]
pub fn slide(number: u32) -> Option<&'static Slide> {
    SLIDES.iter().find(|s| s.number == number)
}

impl Slide {
    /// True when `text` speaks of what this slide, and no neighbour, is about (see
    /// [`Slide::about`]).
    #[must_use]
    pub fn is_named_in(&self, text: &str) -> bool {
        self.about.iter().any(|word| mentions(text, word))
    }

    /// True when `text` fits a citation of this slide: by one of its own phrases, or, for
    /// a citation of several slides (`among_others`), by the subject of its run too.
    #[must_use]
    pub fn fits(&self, text: &str, among_others: bool) -> bool {
        self.is_named_in(text) || (among_others && self.topic.iter().any(|w| mentions(text, w)))
    }

    /// The run of slides on one subject this slide belongs to, if any ([`RUNS`]).
    #[must_use]
    pub fn run(&self) -> Option<(u32, u32)> {
        RUNS.into_iter()
            .find(|&(first, last)| (first..=last).contains(&self.number))
    }
}

/// True when `word` starts a word of `text` (case-insensitive); a word of two letters or
/// fewer must be the whole word, in the same case (`Il`, `Ks`). A hyphen joins words:
/// `plane` does not start a word of `half-planes`.
fn mentions(text: &str, word: &str) -> bool {
    let short = word.chars().count() <= 2;
    let (hay, needle) = if short {
        (text.to_string(), word.to_string())
    } else {
        (text.to_lowercase(), word.to_lowercase())
    };
    let is_word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '-');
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
    use crate::teach::explain::formulas::{Source, CATALOGUE, LINE_SOURCES};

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
        assert!(
            !slide(18)
                .unwrap()
                .is_named_in("the intersection of half-planes"),
            "a hyphen joins words"
        );
        assert!(slide(19)
            .unwrap()
            .is_named_in("the intersection of half-planes"));
    }

    /// Within a run of slides on one subject, no phrase of a slide names its neighbour:
    /// otherwise a citation of the wrong one of the two would pass.
    #[test]
    fn neighbours_in_a_run_share_no_phrase() {
        for (first, last) in RUNS {
            for n in first..last {
                let (a, b) = (slide(n).unwrap(), slide(n + 1).unwrap());
                for (x, y) in [(a, b), (b, a)] {
                    assert!(!x.about.is_empty(), "slide {} has no phrase", x.number);
                    for phrase in x.about {
                        assert!(
                            !y.is_named_in(phrase),
                            "{phrase:?} of slide {} also names slide {}",
                            x.number,
                            y.number
                        );
                    }
                }
            }
        }
    }

    /// A citation one slide off, within a run, is caught: the subject alone fits a range
    /// but not one slide.
    #[test]
    fn a_citation_one_off_within_a_run_fails() {
        let cases = [
            ("the discriminant B² − 4C", 16, 15),
            ("the quadratic A t² + B t + C = 0", 15, 16),
            ("spheres as bounding volumes", 14, 15),
            (
                "pt = e + t d, the point tested against the edges: inside",
                20,
                19,
            ),
            ("qi = np × (pi+1 − pi), perpendicular to the edge", 19, 20),
            (
                "t = ((p0 − e) · np) / (d · np), parallel when d · np = 0",
                18,
                17,
            ),
            ("a polygon takes two tests", 17, 18),
            ("no shadow ray when n · L ≤ 0", 24, 23),
            ("a shadow ray to each light", 23, 22),
            ("a point is in shadow if the light got blocked", 22, 23),
        ];
        for (text, right, wrong) in cases {
            assert!(slide(right).unwrap().fits(text, false), "{text:?}: {right}");
            assert!(
                !slide(wrong).unwrap().fits(text, false),
                "{text:?}: {wrong}"
            );
        }
        let sphere = "the ray-sphere test";
        assert!((14..=16).all(|n| slide(n).unwrap().fits(sphere, true)));
        assert!((14..=16).all(|n| !slide(n).unwrap().fits(sphere, false)));
        assert_eq!(slide(15).unwrap().run(), Some((14, 16)));
        assert_eq!(slide(21).unwrap().run(), None);
    }

    /// Every slide the catalogue cites exists, and the formula is about what the slide is;
    /// a line cited apart ([`LINE_SOURCES`]) is about its own slide.
    #[test]
    fn the_catalogue_cites_slides_that_show_its_formulas() {
        let mut cited = 0;
        let mut check = |id: &str, source: Source, about: &str| {
            let Source::Slides(first, last) = source else {
                return;
            };
            for n in first..=last {
                let s = slide(n).unwrap_or_else(|| panic!("{id}: no slide {n}"));
                assert!(
                    s.fits(about, first != last),
                    "{id} cites slide {n} ({}), which is about {:?}",
                    s.title,
                    s.about
                );
                cited += 1;
            }
        };
        for f in CATALOGUE {
            let about = format!("{} {} {}", f.id.replace(['.', '_'], " "), f.name, f.text);
            check(f.id, f.source, &about);
        }
        for (id, start, source) in LINE_SOURCES {
            let f = crate::teach::explain::formulas::formula(id);
            check(id, *source, &format!("{} {}", f.name, f.line(start)));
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

    /// A neighbour of `s` in its run that `around` names by one of its own phrases without
    /// citing it: the citation could be one off.
    fn one_off(s: &Slide, around: &str) -> Option<u32> {
        let (first, last) = s.run()?;
        let cited: Vec<u32> = citations(around).into_iter().flat_map(|(_, n)| n).collect();
        [s.number.wrapping_sub(1), s.number + 1]
            .into_iter()
            .filter(|m| (first..=last).contains(m) && !cited.contains(m))
            .find(|&m| slide(m).is_some_and(|m| m.is_named_in(around)))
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
                let several = numbers.len() > 1;
                for &n in &numbers {
                    let place = format!("{}:{line}", path.strip_prefix(root).unwrap().display());
                    match slide(n) {
                        None => wrong.push(format!("{place}: no slide {n}")),
                        Some(s) if !s.fits(around, several) => wrong.push(format!(
                            "{place}: slide {n} ({}) is about {:?}, not {around:?}",
                            s.title, s.about
                        )),
                        Some(s) if !several && one_off(s, around).is_some() => {
                            let m = one_off(s, around).unwrap_or(0);
                            wrong.push(format!(
                                "{place}: the text around slide {n} speaks of slide {m}'s {:?} \
                                 too: cite both, or say which: {around:?}",
                                slide(m).map_or(&[][..], |m| m.about)
                            ));
                        }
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
