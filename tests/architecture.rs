//! One stack: `src/` is built in layers from the ground up, and this test keeps it so.
//!
//! It reads every `crate::`, `super::` and `self::` path in `src/` (in `use` lines and in
//! code, tests included; comments are not read), finds the module each one names, and
//! fails on
//! - an import that runs up: a file may use its own layer and the layers below it;
//! - a loop: files or folders that use each other, at any level of the tree;
//! - a path through the crate root's re-exports (`crate::Scene`): inside the crate, a
//!   path names the layer it comes from;
//! - a top-level module that is not a layer, or a picture in `src/lib.rs` that does not
//!   list the layers in this order.
//!
//! Each failure names the file, the line and the rule.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The layers, from the ground up: the one place their order is written.
const LAYERS: [&str; 12] = [
    "ground",
    "geometry",
    "scene",
    "stages",
    "search",
    "record",
    "tracer",
    "output",
    "teach",
    "coursework",
    "serve",
    "cli",
];

/// A module's path below the crate root: `["stages", "kernels"]`.
type Module = Vec<String>;

/// One use of a module by a file.
#[derive(Clone, Debug)]
struct Use {
    from: Module,
    to: Module,
    file: String,
    line: usize,
    path: String,
}

/// The module a file under `src/` defines.
fn module_of(file: &str) -> Module {
    let rel = file.trim_start_matches("src/").trim_end_matches(".rs");
    let mut parts: Vec<String> = rel.split('/').map(str::to_string).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    if parts == ["lib"] || parts == ["main"] {
        parts.clear();
    }
    parts
}

/// The text with comments blanked out (line breaks kept, so that lines still count) and
/// string literals emptied.
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            i += 2;
            while i + 1 < chars.len() && !(chars[i] == '*' && chars[i + 1] == '/') {
                if chars[i] == '\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 2;
        } else if c == '"' {
            out.push('"');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    i += 1;
                }
                if chars.get(i) == Some(&'\n') {
                    out.push('\n');
                }
                i += 1;
            }
            out.push('"');
            i += 1;
        } else if c == '\'' && chars.get(i + 2) == Some(&'\'') {
            // A character literal such as '"': skipped whole.
            out.push_str("' '");
            i += 3;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// `a::{b, c::{d, e}}` as `["a::b", "a::c::d", "a::c::e"]`.
fn expand(tree: &str) -> Vec<String> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        return vec![tree.to_string()];
    };
    let prefix = tree[..open].trim_end_matches("::");
    let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
    let (mut parts, mut depth, mut current) = (Vec::new(), 0, String::new());
    for c in body.chars() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            parts.push(std::mem::take(&mut current));
        } else {
            current.push(c);
        }
    }
    parts.push(current);
    parts
        .iter()
        .filter(|p| !p.trim().is_empty())
        .flat_map(|p| expand(p))
        .map(|p| {
            if prefix.is_empty() {
                p
            } else {
                format!("{prefix}::{p}")
            }
        })
        .collect()
}

/// The inline modules of `code` (`mod tests { ... }`): each one's name and the byte range
/// of its body.
fn inline_modules(code: &str) -> Vec<(String, std::ops::Range<usize>)> {
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    let mut at = 0;
    while let Some(i) = code[at..].find("mod ") {
        let i = at + i;
        at = i + 4;
        if i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_') {
            continue;
        }
        let name: String = code[i + 4..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let after = code[i + 4 + name.len()..].trim_start();
        if name.is_empty() || !after.starts_with('{') {
            continue;
        }
        let open = code.len() - after.len();
        let mut depth = 0;
        for (j, c) in code[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        found.push((name.clone(), open..open + j));
                        break;
                    }
                }
                _ => {}
            }
        }
    }
    found
}

/// Every path in `code` that starts at `crate`, `super` or `self`, with its line and the
/// inline modules it stands in (outermost first).
fn paths(code: &str) -> Vec<(usize, String, Vec<String>)> {
    let inline = inline_modules(code);
    let inside = |at: usize| -> Vec<String> {
        inline
            .iter()
            .filter(|(_, r)| r.contains(&at))
            .map(|(n, _)| n.clone())
            .collect()
    };
    let line_of = |at: usize| code[..at].matches('\n').count() + 1;
    let mut found = Vec::new();
    let mut in_use = Vec::new();
    let mut at = 0;
    while let Some(start) = code[at..].find("use ") {
        let start = at + start;
        at = start + 4;
        let before = code[..start].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let Some(end) = code[start..].find(';') else {
            break;
        };
        let tree = code[start + 4..start + end].trim();
        if ["crate::", "super::", "self::"]
            .iter()
            .any(|r| tree.starts_with(r))
        {
            for p in expand(tree) {
                let p = p.split(" as ").next().unwrap_or("").trim().to_string();
                found.push((line_of(start), p, inside(start)));
            }
            in_use.push(start..start + end);
        }
    }
    let bytes = code.as_bytes();
    for root in ["crate::", "super::", "self::"] {
        let mut at = 0;
        while let Some(i) = code[at..].find(root) {
            let i = at + i;
            at = i + root.len();
            if in_use.iter().any(|r| r.contains(&i)) {
                continue;
            }
            let before = if i == 0 { b' ' } else { bytes[i - 1] };
            if before.is_ascii_alphanumeric()
                || before == b'_'
                || (before == b':' && root != "crate::")
            {
                continue;
            }
            let end = code[i..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(code.len(), |e| i + e);
            let path = code[i..end].trim_end_matches(':').to_string();
            found.push((line_of(i), path, inside(i)));
        }
    }
    found
}

/// The module a path names (its longest prefix that is a module), from the module `from`
/// (a file's, and the inline modules the path stands in: `super` and `self` are relative
/// to it).
fn resolve(path: &str, from: &Module, modules: &BTreeSet<Module>) -> Option<Module> {
    let mut segments = path.split("::").filter(|s| !s.is_empty()).peekable();
    let mut base: Module = match segments.next()? {
        "crate" => Vec::new(),
        "self" => from.clone(),
        "super" => {
            let mut m = from.clone();
            m.pop();
            m
        }
        _ => return None,
    };
    while segments.peek() == Some(&"super") {
        segments.next();
        base.pop();
    }
    let rest: Vec<&str> = segments.filter(|s| *s != "self" && *s != "*").collect();
    let mut best = None;
    for n in 0..=rest.len() {
        let mut m = base.clone();
        m.extend(rest[..n].iter().map(|s| s.to_string()));
        if modules.contains(&m) {
            best = Some(m);
        }
    }
    best
}

/// The layer of a module: its top-level folder's place in [`LAYERS`]; `None` for the root.
fn layer(m: &Module) -> Option<usize> {
    m.first()
        .map(|top| LAYERS.iter().position(|l| l == top).unwrap_or(usize::MAX))
}

/// The names the crate root re-exports (`pub use ...::{Scene, ...}` in lib.rs) and the
/// macros it exports (`#[macro_export]`), each with the module it comes from.
fn root_names(files: &[(String, String)]) -> BTreeMap<String, Option<Module>> {
    let mut names = BTreeMap::new();
    for (file, text) in files {
        let code = code_only(text);
        if file == "src/lib.rs" {
            for line in code.lines() {
                if let Some(tree) = line.trim().strip_prefix("pub use ") {
                    for p in expand(tree.trim_end_matches(';')) {
                        if let Some(name) = p.rsplit("::").next() {
                            names.insert(name.to_string(), None);
                        }
                    }
                }
            }
        }
        let mut rest = code.as_str();
        while let Some(i) = rest.find("#[macro_export]") {
            rest = &rest[i..];
            if let Some(j) = rest.find("macro_rules!") {
                let name: String = rest[j + 12..]
                    .trim_start()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                names.insert(name, Some(module_of(file)));
            }
            rest = &rest[1..];
        }
    }
    names
}

/// Every problem of the tree `files` (each `(path under the repository, text)`).
fn problems(files: &[(String, String)]) -> Vec<String> {
    let modules: BTreeSet<Module> = files.iter().map(|(f, _)| module_of(f)).collect();
    let roots = root_names(files);
    let mut problems = Vec::new();
    let mut uses = Vec::new();
    for m in &modules {
        if m.len() == 1 && layer(m) == Some(usize::MAX) {
            problems.push(format!(
                "src/{}: `{}` is not a layer; the layers are {}",
                m[0],
                m[0],
                LAYERS.join(" < ")
            ));
        }
    }
    for (file, text) in files {
        let from = module_of(file);
        for (line, path, inline) in paths(&code_only(text)) {
            let name = path.split("::").nth(1).unwrap_or("");
            if path.starts_with("crate::")
                && path.matches("::").count() >= 1
                && roots.contains_key(name)
                && !modules.contains(&vec![name.to_string()])
            {
                match &roots[name] {
                    Some(home) => uses.push(Use {
                        from: from.clone(),
                        to: home.clone(),
                        file: file.clone(),
                        line,
                        path: path.clone(),
                    }),
                    None if !from.is_empty() => problems.push(format!(
                        "{file}:{line}: `{path}` goes through the crate root's re-export; \
                         name the layer the item comes from"
                    )),
                    None => {}
                }
                continue;
            }
            let here: Module = from.iter().cloned().chain(inline).collect();
            if let Some(to) = resolve(&path, &here, &modules) {
                if to != from && !to.is_empty() {
                    uses.push(Use {
                        from: from.clone(),
                        to,
                        file: file.clone(),
                        line,
                        path,
                    });
                }
            }
        }
    }
    for u in &uses {
        if let (Some(a), Some(b)) = (layer(&u.from), layer(&u.to)) {
            if b > a {
                problems.push(format!(
                    "{}:{}: `{}` runs up the stack: {} may use only the layers below it \
                     ({}), not {}",
                    u.file,
                    u.line,
                    u.path,
                    LAYERS[a],
                    LAYERS[..=a].join(" < "),
                    LAYERS[b]
                ));
            }
        }
    }
    problems.extend(loops(&modules, &uses));
    problems
}

/// The loops of `uses` at every level of the tree: for each folder, its children (files
/// and sub-folders) must not use each other in a circle.
fn loops(modules: &BTreeSet<Module>, uses: &[Use]) -> Vec<String> {
    let mut folders: BTreeSet<Module> = modules
        .iter()
        .filter(|m| !m.is_empty())
        .map(|m| m[..m.len() - 1].to_vec())
        .collect();
    folders.insert(Vec::new());
    let mut found = Vec::new();
    for folder in &folders {
        let n = folder.len();
        let mut edges: BTreeMap<Module, BTreeMap<Module, &Use>> = BTreeMap::new();
        for u in uses {
            if u.from.len() <= n
                || u.to.len() <= n
                || u.from[..n] != folder[..]
                || u.to[..n] != folder[..]
            {
                continue;
            }
            let (a, b) = (u.from[..=n].to_vec(), u.to[..=n].to_vec());
            if a != b {
                edges.entry(a).or_default().entry(b).or_insert(u);
            }
        }
        for cycle in cycles(&edges) {
            let mut text = format!(
                "{}: these use each other in a loop: ",
                if folder.is_empty() {
                    "src".to_string()
                } else {
                    format!("src/{}", folder.join("/"))
                }
            );
            let steps: Vec<String> = cycle
                .iter()
                .zip(cycle.iter().cycle().skip(1))
                .map(|(a, b)| {
                    let u = edges[a][b];
                    format!(
                        "{} -> {} ({}:{} `{}`)",
                        a.join("::"),
                        b.join("::"),
                        u.file,
                        u.line,
                        u.path
                    )
                })
                .collect();
            text.push_str(&steps.join("; "));
            found.push(text);
        }
    }
    found
}

/// One cycle through each strongly connected group of more than one node (Tarjan).
fn cycles(edges: &BTreeMap<Module, BTreeMap<Module, &Use>>) -> Vec<Vec<Module>> {
    let nodes: BTreeSet<&Module> = edges
        .keys()
        .chain(edges.values().flat_map(|m| m.keys()))
        .collect();
    let mut result = Vec::new();
    let mut done: BTreeSet<&Module> = BTreeSet::new();
    for &start in &nodes {
        if done.contains(start) {
            continue;
        }
        // The nodes reachable from `start` that reach back to it form its group.
        let reach = |from: &Module, forward: bool| -> BTreeSet<Module> {
            let mut seen = BTreeSet::new();
            let mut stack = vec![from.clone()];
            while let Some(m) = stack.pop() {
                let next: Vec<Module> = if forward {
                    edges
                        .get(&m)
                        .map(|e| e.keys().cloned().collect())
                        .unwrap_or_default()
                } else {
                    edges
                        .iter()
                        .filter(|(_, to)| to.contains_key(&m))
                        .map(|(f, _)| f.clone())
                        .collect()
                };
                for n in next {
                    if seen.insert(n.clone()) {
                        stack.push(n);
                    }
                }
            }
            seen
        };
        let group: BTreeSet<Module> = reach(start, true)
            .intersection(&reach(start, false))
            .cloned()
            .collect();
        for m in &group {
            if let Some(k) = nodes.iter().find(|n| **n == m) {
                done.insert(k);
            }
        }
        done.insert(start);
        if group.len() > 1 || group.contains(start) && group.len() > 1 {
            // Walk from `start` inside the group until a node repeats.
            let mut path = vec![start.clone()];
            loop {
                let last = path.last().unwrap();
                let next = edges[last]
                    .keys()
                    .find(|n| group.contains(*n))
                    .unwrap()
                    .clone();
                if let Some(i) = path.iter().position(|p| *p == next) {
                    result.push(path[i..].to_vec());
                    break;
                }
                path.push(next);
            }
        }
    }
    result
}

/// Every `.rs` file under `src/`, as `(path, text)`.
fn source_files() -> Vec<(String, String)> {
    fn walk(dir: &Path, out: &mut Vec<(String, String)>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(env!("CARGO_MANIFEST_DIR")).unwrap();
                out.push((
                    rel.to_string_lossy().replace('\\', "/"),
                    std::fs::read_to_string(&path).unwrap(),
                ));
            }
        }
    }
    let mut out = Vec::new();
    walk(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut out);
    out
}

#[test]
fn src_is_one_stack_with_no_import_running_up_and_no_loop() {
    let files = source_files();
    assert!(files.len() > 100, "read {} files", files.len());
    let problems = problems(&files);
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn the_picture_in_lib_rs_lists_the_layers_in_this_order() {
    let lib =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    let picture: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!   "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|w| LAYERS.contains(w))
        .collect();
    let mut top_down = LAYERS.to_vec();
    top_down.reverse();
    assert_eq!(
        picture, top_down,
        "src/lib.rs draws the layers from the top down"
    );
    for layer in LAYERS {
        assert!(
            lib.contains(&format!("pub mod {layer};")),
            "src/lib.rs declares the layer {layer}"
        );
    }
}

/// The checker itself: each rule fails on a tree that breaks it.
#[test]
fn each_rule_fails_on_a_tree_that_breaks_it() {
    let file = |path: &str, text: &str| (path.to_string(), text.to_string());
    let base = vec![
        file(
            "src/lib.rs",
            "pub mod ground;\npub mod geometry;\npub use geometry::Shape;\n",
        ),
        file("src/ground/mod.rs", "pub mod math;\n"),
        file("src/ground/math.rs", "pub struct Vec3;\n"),
        file(
            "src/geometry/mod.rs",
            "pub mod sphere;\npub mod polygon;\nuse crate::ground::math::Vec3;\n",
        ),
        file("src/geometry/sphere.rs", "use super::polygon::Polygon;\n"),
        file(
            "src/geometry/polygon.rs",
            "// use super::sphere::Sphere; in a comment does not count\npub struct Polygon;\n",
        ),
    ];
    assert_eq!(problems(&base), Vec::<String>::new());

    let mut up = base.clone();
    up[3] = file("src/geometry/mod.rs", "pub mod sphere;\npub mod polygon;\n");
    up[2] = file(
        "src/ground/math.rs",
        "pub struct Vec3;\nfn f() { let _ = crate::geometry::sphere::S; }\n",
    );
    let found = problems(&up);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0]
            .starts_with("src/ground/math.rs:2: `crate::geometry::sphere::S` runs up the stack"),
        "{}",
        found[0]
    );

    let mut circle = base.clone();
    circle[5] = file(
        "src/geometry/polygon.rs",
        "use super::{sphere::Sphere, other};\n",
    );
    let found = problems(&circle);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].starts_with("src/geometry: these use each other in a loop:")
            && found[0].contains("src/geometry/polygon.rs:1")
            && found[0].contains("src/geometry/sphere.rs:1"),
        "{}",
        found[0]
    );

    let mut root = base.clone();
    root[4] = file("src/geometry/sphere.rs", "fn f(s: crate::Shape) {}\n");
    let found = problems(&root);
    assert!(
        found
            .iter()
            .any(|p| p
                .contains("src/geometry/sphere.rs:1: `crate::Shape` goes through the crate root")),
        "{found:?}"
    );

    let mut stray = base;
    stray.push(file("src/helpers.rs", ""));
    let found = problems(&stray);
    assert!(
        found
            .iter()
            .any(|p| p.starts_with("src/helpers: `helpers` is not a layer")),
        "{found:?}"
    );
}
