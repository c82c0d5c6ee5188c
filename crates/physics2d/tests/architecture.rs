//! The crate's layout: no import loop among its source files (the 800-line limit on every
//! file of the repository is `tests/layout.rs` at the root).
//!
//! A file imports another when it names an item of it through `crate::` or `super::` (or, for
//! a folder's `mod.rs`, through one of its child modules). Imports of `World` are left aside:
//! each concept extends the world with its own `impl World` block, and those blocks name the
//! world they extend. Test modules at the end of a file are left aside too.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Source files by module path (`joint::rows` -> `joint/rows.rs`), with their text.
fn sources() -> BTreeMap<Vec<String>, (PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out = BTreeMap::new();
    let mut dirs = vec![root.clone()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("src readable") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                dirs.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(&root).expect("under src");
            let mut module: Vec<String> = rel
                .with_extension("")
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if module.last().is_some_and(|m| m == "mod" || m == "lib") {
                module.pop();
            }
            let text = std::fs::read_to_string(&path).expect("source readable");
            out.insert(module, (rel.to_path_buf(), text));
        }
    }
    out
}

/// The text without line comments and without the test module at the end.
fn code(text: &str) -> String {
    let body = match text.find("#[cfg(test)]\nmod tests") {
        Some(i) => &text[..i],
        None => text,
    };
    body.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

fn ident_end(s: &str) -> usize {
    s.find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len())
}

/// Every path named after `crate::` or `super::` (use groups one level deep expanded).
fn paths(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().last();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let mut path = Vec::new();
        let mut s = rest;
        loop {
            let n = ident_end(s);
            if n == 0 {
                break;
            }
            path.push(s[..n].to_string());
            s = &s[n..];
            if let Some(t) = s.strip_prefix("::") {
                s = t;
            } else {
                break;
            }
        }
        if let Some(group) = s.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let head: String = item.trim().split("::").next().unwrap_or("").to_string();
                let mut p = path.clone();
                if !head.is_empty() && head != "self" {
                    p.push(head);
                }
                out.push(p);
            }
        } else {
            out.push(path);
        }
    }
    out
}

/// The file (module path) that defines what `path` names: its longest module prefix.
fn resolve<'a>(
    files: &'a BTreeMap<Vec<String>, (PathBuf, String)>,
    path: &[String],
) -> Option<&'a Vec<String>> {
    (1..=path.len())
        .rev()
        .find_map(|k| files.get_key_value(&path[..k]).map(|(m, _)| m))
}

fn import_graph(
    files: &BTreeMap<Vec<String>, (PathBuf, String)>,
) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let mut graph = BTreeMap::new();
    for (module, (path, text)) in files {
        let code = code(text);
        let is_folder = path.ends_with("mod.rs") || path.ends_with("lib.rs");
        let parent: Vec<String> = module[..module.len().saturating_sub(1)].to_vec();
        let mut named: Vec<Vec<String>> = paths(&code, "crate::");
        for p in paths(&code, "super::") {
            // A folder's `mod.rs` is its module: `super` is the folder's parent either way.
            named.push(parent.iter().cloned().chain(p).collect());
        }
        if is_folder {
            for line in code.lines() {
                let line = line.trim_start();
                let line = line
                    .strip_prefix("pub(crate) ")
                    .or_else(|| line.strip_prefix("pub "))
                    .unwrap_or(line);
                if let Some(u) = line.strip_prefix("use ") {
                    let child = &u[..ident_end(u)];
                    if u[child.len()..].starts_with("::") {
                        named.push(module.iter().cloned().chain([child.to_string()]).collect());
                    }
                }
            }
        }
        let edges: BTreeSet<Vec<String>> = named
            .iter()
            .filter(|p| p.last().is_none_or(|last| last != "World"))
            .filter_map(|p| resolve(files, p))
            .filter(|target| *target != module && !target.is_empty())
            .cloned()
            .collect();
        graph.insert(module.clone(), edges);
    }
    graph
}

/// A loop through `start`, if any (depth-first search over the graph).
fn find_loop(
    graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
    start: &Vec<String>,
) -> Option<Vec<Vec<String>>> {
    let mut stack = vec![(start.clone(), vec![start.clone()])];
    let mut seen = BTreeSet::new();
    while let Some((node, trail)) = stack.pop() {
        for next in &graph[&node] {
            if next == start {
                return Some(trail.clone());
            }
            if seen.insert(next.clone()) {
                let mut t = trail.clone();
                t.push(next.clone());
                stack.push((next.clone(), t));
            }
        }
    }
    None
}

#[test]
fn no_source_file_imports_itself_through_a_loop() {
    let files = sources();
    assert!(files.len() > 20, "the sources were found: {}", files.len());
    let graph = import_graph(&files);
    // The test sees the imports it is meant to see.
    let solver = graph[&vec!["solver".to_string()]].clone();
    assert!(solver.contains(&vec!["step".to_string()]), "{solver:?}");
    let loops: Vec<String> = files
        .keys()
        .filter_map(|m| find_loop(&graph, m))
        .map(|trail| {
            let names: Vec<String> = trail.iter().map(|m| m.join("::")).collect();
            format!("{} -> {}", names.join(" -> "), names[0])
        })
        .collect();
    assert!(loops.is_empty(), "import loops:\n{}", loops.join("\n"));
}
