//! The notation: every symbol the lessons and the formula catalogue use is in lesson 0's
//! table, and the table gives each one meaning.
//!
//! A symbol is a short name: one or two letters (Latin or Greek), with digits or a prime
//! after them (`k`, `t0`, `Ks`, `ηr`, `Gm`, `d'`); longer words (`weight`, `normalize`,
//! `max_depth`) are names that explain themselves. The symbols are read from the
//! catalogue's formulas, from the lessons' ```` ```text ```` blocks (where they write
//! formulas) and from their code spans that hold a formula (an `=`, `<`, `>`, `≤` or `≥`),
//! leaving out commands, paths and flags. A row of the table may say where its meaning
//! holds, `(camera)` or `(texture)`; one symbol may have several rows only when each is so
//! qualified but one, and no two share a qualifier.

use std::collections::{BTreeMap, BTreeSet};

use super::{lesson_files, root};

/// Words of one or two letters that are words, not symbols, in the formulas' text.
const WORDS: &[&str] = &[
    "a", "an", "as", "at", "be", "by", "do", "if", "in", "is", "it", "no", "of", "on", "or", "to",
    "up", "we", "so", "px", "ms", "π", "kd", "ks", "kt",
];

/// The table of lesson 0: each symbol it defines, with the qualifiers of the rows that
/// define it, and every symbol its first column uses (`pi` in `qi = np × (pi+1 − pi)`).
fn glossary() -> (BTreeMap<String, Vec<Option<String>>>, BTreeSet<String>) {
    let text = std::fs::read_to_string(root().join("lessons/00-notation.md")).unwrap();
    let start = text
        .find("| symbol | meaning |")
        .expect("lesson 0 has its table");
    let mut table = BTreeMap::new();
    let mut used = BTreeSet::new();
    for row in text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
    {
        // `\|` is a bar inside a cell (`|np|`), not the end of the cell.
        let row = row.replace("\\|", "‖");
        let first = row.split('|').nth(1).unwrap_or("");
        let qualifier = first
            .rfind('(')
            .filter(|&at| !first[at..].contains('`'))
            .map(|at| first[at..].trim().to_string());
        let mut defined = BTreeSet::new();
        for span in spans(first) {
            used.extend(symbols(&span));
            // `X = …` and `X ≤ …` define X; a span without either defines its symbols
            // unless it is an expression (`B² − 4C`, the discriminant's own row).
            let lhs = span.split(['=', '≤']).next().unwrap_or("");
            let expression = span.contains(['−', '+', '·', '×']) && lhs.len() == span.len();
            if !expression {
                defined.extend(symbols(lhs));
            }
        }
        // The words of a row outside its code spans (`weight, MinWeight`) name it too.
        let outside: String = spans_removed(first);
        for word in outside
            .split([',', ' '])
            .filter(|w| w.chars().all(char::is_alphabetic))
        {
            if !word.is_empty() {
                defined.insert(word.to_string());
            }
        }
        for symbol in defined {
            table
                .entry(symbol)
                .or_insert_with(Vec::new)
                .push(qualifier.clone());
        }
    }
    used.extend(table.keys().cloned());
    (table, used)
}

/// `text` without its code spans and without the qualifier in brackets after them.
fn spans_removed(text: &str) -> String {
    let outside: String = text
        .split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 0)
        .map(|(_, s)| s)
        .collect();
    outside.split('(').next().unwrap_or("").to_string()
}

/// True when `symbol` is one the table knows: itself, a product of known one-letter
/// symbols (`AC`), or a numbered member of a family the table names (`q2` after `qi` or
/// `q0`, `x1` after `x0`).
fn known(symbol: &str, used: &BTreeSet<String>) -> bool {
    if used.contains(symbol) {
        return true;
    }
    let letters: String = symbol.chars().take_while(|c| c.is_alphabetic()).collect();
    let numbered = letters.len() < symbol.len();
    if numbered && (used.contains(&format!("{letters}0")) || used.contains(&format!("{letters}i")))
    {
        return true;
    }
    !numbered
        && symbol.chars().count() > 1
        && symbol
            .chars()
            .all(|c| c.is_uppercase() && used.contains(&c.to_string()))
}

/// The code spans of `text` (between single backticks).
fn spans(text: &str) -> Vec<String> {
    text.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s.to_string())
        .collect()
}

/// The symbols of a formula: its short names (see the module's documentation).
fn symbols(formula: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut Vec<String>| {
        let w = std::mem::take(word);
        let w = w
            .trim_start_matches(|c: char| c.is_ascii_digit())
            .to_string();
        let letters = w.chars().take_while(|c| c.is_alphabetic()).count();
        let rest_is_index = w
            .chars()
            .skip(letters)
            .all(|c| c.is_ascii_digit() || c == '\'');
        if (1..=2).contains(&letters) && rest_is_index && !WORDS.contains(&w.as_str()) {
            out.push(w.trim_end_matches('\'').to_string());
        }
    };
    for c in formula.chars() {
        // `_` joins a name (`t_max`, `max_depth`); a subscript digit or prime ends one.
        // Σ and Π are the sum and the product, π the number.
        let operator = matches!(c, 'Σ' | 'Π');
        if !operator && (c.is_alphabetic() || c.is_ascii_digit() || c == '_' || c == '\'') {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
        }
    }
    flush(&mut word, &mut out);
    out.retain(|w| !w.contains('_'));
    out
}

/// True when the code span `span` of a lesson's prose is a formula (not a command, a path,
/// a flag, a number or a name).
fn is_formula(span: &str) -> bool {
    let span = span.trim();
    // A path has a slash between two words; a division has spaces round it.
    let path = span.contains('/') && !span.contains(" / ") && !span.contains("/|");
    !path
        && !span.starts_with("whitted")
        && !span.starts_with('-')
        && !span.starts_with('"')
        && !span.starts_with('#')
        && !span.contains("::")
        && !span.contains(".json")
        && !span.contains(".rs")
        && [" = ", " < ", " > ", " ≤ ", " ≥ "]
            .iter()
            .any(|op| span.contains(op))
}

/// Every formula of the lessons and the catalogue, with where it is.
fn formulas() -> Vec<(String, String)> {
    let mut found = Vec::new();
    for f in whitted::teach::explain::formulas::CATALOGUE {
        found.push((format!("the catalogue's {}", f.id), f.text.to_string()));
    }
    for file in lesson_files() {
        let name = file.strip_prefix(root()).unwrap().display().to_string();
        let text = std::fs::read_to_string(&file).unwrap();
        let mut fence: Option<String> = None;
        for (index, line) in text.lines().enumerate() {
            let place = format!("{name}:{}", index + 1);
            if let Some(rest) = line.trim_start().strip_prefix("```") {
                fence = match fence {
                    Some(_) => None,
                    None => Some(rest.to_string()),
                };
                continue;
            }
            match fence.as_deref() {
                Some("text") => found.push((place, line.to_string())),
                Some(_) => {}
                None if !line.trim_start().starts_with('|')
                    || !name.ends_with("00-notation.md") =>
                {
                    for span in spans(line).into_iter().filter(|s| is_formula(s)) {
                        found.push((place.clone(), span));
                    }
                }
                None => {}
            }
        }
    }
    found
}

#[test]
fn every_symbol_is_in_lesson_0_with_one_meaning() {
    let (table, used) = glossary();
    assert!(
        table.len() > 40,
        "{} symbols in lesson 0's table",
        table.len()
    );
    let mut wrong = Vec::new();
    for (symbol, qualifiers) in &table {
        let plain = qualifiers.iter().filter(|q| q.is_none()).count();
        let named: BTreeSet<_> = qualifiers.iter().flatten().collect();
        if plain > 1 || named.len() != qualifiers.len() - plain {
            wrong.push(format!(
                "lesson 0's table gives `{symbol}` {} meanings: {qualifiers:?}",
                qualifiers.len()
            ));
        }
    }
    let mut unknown: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (place, formula) in formulas() {
        for symbol in symbols(&formula) {
            if !known(&symbol, &used) {
                unknown.entry(symbol).or_default().push(place.clone());
            }
        }
    }
    for (symbol, places) in unknown {
        wrong.push(format!(
            "`{symbol}` is not in lesson 0's table: {}",
            places.join(", ")
        ));
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn symbols_are_short_names_and_qualified_rows_count_apart() {
    assert_eq!(
        symbols("k = 1 − ηr² (1 − cos² θi),  t0 ≤ t1, weight' < MinWeight, t_max, 4C, Gm·s"),
        ["k", "ηr", "θi", "t0", "t1", "C", "Gm", "s"]
    );
    assert_eq!(
        symbols("Σj Sj · Ij, S = Π Kt"),
        ["j", "Sj", "Ij", "S", "Kt"]
    );
    assert!(is_formula("f = e − c"));
    assert!(!is_formula("whitted trace a.json --pixel 1,2 > out"));
    assert!(!is_formula("src/search/spheres.rs"));
    let (table, used) = glossary();
    assert!(known("AC", &used) && known("q2", &used) && !known("Q", &used));
    assert_eq!(table["P"].len(), 2, "{:?}", table["P"]);
    assert!(table["P"].contains(&Some("(camera)".to_string())));
    assert_eq!(table["k"].len(), 2, "the radicand and the cone's slope");
    assert!(!table.contains_key("="), "{:?}", table.keys());
}
