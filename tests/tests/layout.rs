//! The runtime's layout: no import cycle between its source files, no file
//! over 600 lines and no function over 150 (generated models apart), and no
//! serde or toml among its dependencies.
//!
//! Imports are read from the source text (`crate::`, `super::`, `self::` and
//! child-module paths, grouped `use` trees included). A path through a
//! folder's `mod.rs` that only re-exports an item is followed to the file that
//! defines it, so the tables of contents do not count as importers.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const SRC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../crates/cable-runtime/src");

/// Source files and their module paths (`model::params`), generated ones apart.
fn modules() -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<Vec<String>, PathBuf>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
        entries.sort_by_key(|e| e.path());
        for e in entries {
            let path = e.path();
            let name = path.file_stem().unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                if name == "generated" {
                    continue;
                }
                let mut p = prefix.to_vec();
                p.push(name);
                walk(&path, &p, out);
            } else if path.extension().is_some_and(|x| x == "rs") {
                let mut p = prefix.to_vec();
                if name != "mod" && name != "lib" {
                    p.push(name);
                }
                out.insert(p, path);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(Path::new(SRC), &[], &mut out);
    out
}

/// Code without comments and string literals (enough for paths).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Every path a file names: `a::b::c`, with `use` groups expanded.
fn paths(text: &str) -> Vec<Vec<String>> {
    let code = code(text);
    let mut out = Vec::new();
    // `use` trees, expanded.
    for stmt in code.split(';') {
        if let Some(i) = stmt.find("use ") {
            let before = stmt[..i].trim_end();
            if before.is_empty() || before.ends_with("pub") || before.ends_with(')') {
                expand(stmt[i + 4..].trim(), &mut Vec::new(), &mut out);
            }
        }
    }
    // Paths in expressions and types.
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let word_start = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        if word_start {
            for head in ["crate::", "super::", "self::"] {
                let h: Vec<char> = head.chars().collect();
                if bytes[i..].starts_with(&h) {
                    let mut j = i;
                    while j < bytes.len()
                        && (bytes[j].is_alphanumeric() || bytes[j] == '_' || bytes[j] == ':')
                    {
                        j += 1;
                    }
                    let s: String = bytes[i..j].iter().collect();
                    out.push(
                        s.split("::")
                            .filter(|p| !p.is_empty())
                            .map(str::to_string)
                            .collect(),
                    );
                    i = j;
                }
            }
        }
        i += 1;
    }
    out
}

fn expand(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let head = tree[..open].trim_end_matches("::").trim();
        let n = prefix.len();
        prefix.extend(
            head.split("::")
                .filter(|s| !s.is_empty())
                .map(|s| s.trim().to_string()),
        );
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        for (k, ch) in inner.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand(&inner[start..k], prefix, out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        expand(&inner[start..], prefix, out);
        prefix.truncate(n);
    } else if !tree.is_empty() {
        let name = tree.split(" as ").next().unwrap().trim();
        let mut p = prefix.clone();
        p.extend(name.split("::").map(|s| s.trim().to_string()));
        out.push(p);
    }
}

/// The module a path names from module `at`, made absolute.
fn absolute(
    at: &[String],
    path: &[String],
    mods: &BTreeMap<Vec<String>, PathBuf>,
) -> Option<Vec<String>> {
    let (mut base, rest): (Vec<String>, &[String]) = match path.first().map(String::as_str) {
        Some("crate") => (vec![], &path[1..]),
        Some("self") => (at.to_vec(), &path[1..]),
        Some("super") => {
            let mut b = at.to_vec();
            let mut r = path;
            while r.first().map(String::as_str) == Some("super") {
                b.pop();
                r = &r[1..];
            }
            (b, r)
        }
        Some(first) => {
            // A child module of `at` (as in a `mod.rs`), else an external crate.
            let mut child = at.to_vec();
            child.push(first.to_string());
            if !mods.contains_key(&child) {
                return None;
            }
            (at.to_vec(), path)
        }
        None => return None,
    };
    base.extend(rest.iter().cloned());
    Some(base)
}

/// The file that defines what `path` names: the longest module prefix, and
/// through a `mod.rs` / `lib.rs` re-export to its source.
fn resolve(
    path: &[String],
    mods: &BTreeMap<Vec<String>, PathBuf>,
    reexports: &BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
    depth: usize,
) -> Option<Vec<String>> {
    let mut k = path.len();
    while k > 0 && !mods.contains_key(&path[..k]) {
        k -= 1;
    }
    let module = path[..k].to_vec();
    if depth < 8
        && let (Some(item), Some(map)) = (path.get(k), reexports.get(&module))
        && let Some(target) = map.get(item)
    {
        return resolve(target, mods, reexports, depth + 1);
    }
    Some(module)
}

fn is_table_of_contents(path: &Path) -> bool {
    matches!(
        path.file_name().and_then(|n| n.to_str()),
        Some("mod.rs" | "lib.rs")
    )
}

#[test]
fn no_import_cycle_between_the_runtime_s_files() {
    let mods = modules();
    // Each module's re-exports: name → absolute path of what it re-exports.
    let mut reexports = BTreeMap::new();
    for (m, file) in &mods {
        let text = std::fs::read_to_string(file).unwrap();
        let mut map = BTreeMap::new();
        for stmt in code(&text).split(';') {
            if let Some(i) = stmt.find("pub use ") {
                let mut found = Vec::new();
                expand(stmt[i + 8..].trim(), &mut Vec::new(), &mut found);
                for p in found {
                    if let Some(abs) = absolute(m, &p, &mods) {
                        map.insert(p.last().unwrap().clone(), abs);
                    }
                }
            }
        }
        reexports.insert(m.clone(), map);
    }
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (m, file) in &mods {
        if file.ends_with("tests.rs") || file.ends_with("_tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        let mut text = text.split("#[cfg(test)]").next().unwrap().to_string();
        // A table of contents' re-exports are not imports; its own code is.
        if is_table_of_contents(file) {
            text = code(&text)
                .split_inclusive(';')
                .filter(|stmt| !stmt.trim_start().starts_with("pub use "))
                .collect();
        }
        for p in paths(&text) {
            let Some(abs) = absolute(m, &p, &mods) else {
                continue;
            };
            let Some(target) = resolve(&abs, &mods, &reexports, 0) else {
                continue;
            };
            if target != *m {
                edges.entry(m.clone()).or_default().insert(target);
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        m: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, u8>,
        stack: &mut Vec<Vec<String>>,
        cycles: &mut Vec<String>,
    ) {
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for t in edges.get(m).into_iter().flatten() {
            match state.get(t) {
                Some(1) => {
                    let from = stack.iter().position(|s| s == t).unwrap();
                    let names: Vec<String> = stack[from..]
                        .iter()
                        .chain([t])
                        .map(|s| s.join("::"))
                        .collect();
                    cycles.push(names.join(" → "));
                }
                Some(_) => {}
                None => visit(t, edges, state, stack, cycles),
            }
        }
        stack.pop();
        state.insert(m.clone(), 2);
    }
    let (mut state, mut cycles) = (BTreeMap::new(), Vec::new());
    for m in mods.keys() {
        if !state.contains_key(m) {
            visit(m, &edges, &mut state, &mut Vec::new(), &mut cycles);
        }
    }
    let count: usize = edges.values().map(BTreeSet::len).sum();
    assert!(count > 20, "only {count} imports found: the scan is broken");
    assert!(cycles.is_empty(), "import cycles:\n{}", cycles.join("\n"));
}

/// Files allowed past 600 lines, and why.
const LONG_FILES: &[(&str, &str)] = &[];

#[test]
fn files_and_functions_are_short() {
    let mut problems = Vec::new();
    for file in modules().values() {
        let text = std::fs::read_to_string(file).unwrap();
        let name = file.strip_prefix(SRC).unwrap_or(file).display().to_string();
        let lines: Vec<&str> = text.lines().collect();
        if lines.len() > 600 && !LONG_FILES.iter().any(|(f, _)| name.ends_with(f)) {
            problems.push(format!("{name}: {} lines", lines.len()));
        }
        // rustfmt puts a function's closing brace alone at the indentation of `fn`.
        for (i, line) in lines.iter().enumerate() {
            let body = line.trim_start();
            let indent = line.len() - body.len();
            let is_fn = [
                "fn ",
                "pub fn ",
                "pub(crate) fn ",
                "pub(super) fn ",
                "const fn ",
                "pub const fn ",
            ]
            .iter()
            .any(|p| body.starts_with(p));
            if !is_fn || body.ends_with(';') {
                continue;
            }
            let close = format!("{}}}", " ".repeat(indent));
            if let Some(len) = lines[i..].iter().position(|l| *l == close)
                && len + 1 > 150
            {
                problems.push(format!("{name}:{}: a function of {} lines", i + 1, len + 1));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_runtime_needs_no_serde_or_toml() {
    let manifest = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../crates/cable-runtime/Cargo.toml"
    ))
    .unwrap();
    let deps = manifest.split("[dependencies]").nth(1).unwrap_or("");
    let deps = deps.split("\n[").next().unwrap_or("");
    for banned in ["serde", "toml"] {
        assert!(
            !deps.lines().any(|l| l.trim_start().starts_with(banned)),
            "cable-runtime depends on {banned}"
        );
    }
}
