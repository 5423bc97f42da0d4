//! The library's top-level modules form a layered, acyclic graph (docs/architecture.md, "Layers"),
//! and so do the modules one level below them.
//!
//! The test reads every `src/**/*.rs` of the library (not `src/main.rs` or `src/cli/`, which belong
//! to the binary), collects the top-level module each file names through `crate::X` (including
//! grouped `crate::{X, Y}`) and through `super::` chains that climb to the crate root, and builds the
//! graph "module A imports module B". It then checks two things:
//!
//! 1. the graph has no cycle (a cycle is printed as `a -> b -> a`);
//! 2. every import points to a lower layer of the table [`LAYERS`], which is the table of
//!    docs/architecture.md; modules of the base layer may import each other (the cycle check still
//!    applies between them).
//!
//! Decisions: comments do not count. Lines whose first non-blank characters are `//` (including
//! `///` and `//!` docs) are skipped, and a trailing ` // ...` is cut, so an intra-doc link such as
//! ``[`crate::aero::wake`]`` in a lower module is not a dependency: rustdoc resolves it but the
//! compiled code does not depend on it. `super::` is resolved from the innermost module, inline
//! `mod name { ... }` blocks (such as `mod tests`) included: in `src/model/parts.rs`'s tests,
//! `super::super::rotor` is `model::rotor`, not the top-level `rotor`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Layers from the bottom (0) up; a module may import only modules of a lower layer (or, in the
/// base layer 0, each other). Every `pub mod` of `src/lib.rs` must appear here.
const LAYERS: &[(&str, usize)] = &[
    ("error", 0),
    ("verify", 0),
    ("io", 0),
    ("model", 0),
    ("compute", 1),
    ("structure", 2),
    ("aero", 2),
    ("control", 2),
    ("cms", 3),
    ("rotor", 4),
    ("report", 5),
    ("hhc", 6),
    ("sweep", 7),
    ("registry", 8),
];

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Module path of a file below `src/`: `aero/wake/tree/mod.rs` -> `[aero, wake, tree]`.
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("file name");
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// The file's code with comment lines removed and trailing ` // ` comments cut.
fn code_of(text: &str) -> String {
    let mut code = String::with_capacity(text.len());
    for line in text.lines() {
        if line.trim_start().starts_with("//") {
            continue;
        }
        let line = match line.find(" // ") {
            Some(i) => &line[..i],
            None => line,
        };
        code.push_str(line);
        code.push('\n');
    }
    code
}

fn ident_at(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

fn is_ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Expand the use tree (or plain path) at the start of `s`: `a::b::{c, d::{e, f}}` gives
/// `[a, b, c]`, `[a, b, d, e]`, `[a, b, d, f]`. Returns the paths and the bytes consumed.
fn use_tree(s: &str) -> (Vec<Vec<String>>, usize) {
    let mut prefix = Vec::new();
    let mut i = 0;
    loop {
        let rest = &s[i..];
        let trimmed = rest.trim_start();
        i += rest.len() - trimmed.len();
        if let Some(group) = trimmed.strip_prefix('{') {
            i += 1;
            let mut out = Vec::new();
            let mut j = 0;
            loop {
                let g = &group[j..];
                let t = g.trim_start();
                j += g.len() - t.len();
                if t.starts_with('}') || t.is_empty() {
                    j += 1;
                    break;
                }
                if let Some(t2) = t.strip_prefix(',') {
                    j += t.len() - t2.len();
                    continue;
                }
                let (paths, used) = use_tree(t);
                j += used.max(1);
                for p in paths {
                    out.push(prefix.iter().cloned().chain(p).collect());
                }
            }
            return (out, i + j);
        }
        let id = ident_at(trimmed);
        if id.is_empty() {
            return (vec![prefix], i);
        }
        prefix.push(id.to_string());
        i += id.len();
        match s[i..].strip_prefix("::") {
            Some(_) => i += 2,
            None => return (vec![prefix], i),
        }
    }
}

/// Absolute module paths named by `crate::` paths and `super::` chains (use trees expanded),
/// `super::` resolved from the innermost module (inline `mod name { ... }` blocks included).
fn full_paths(code: &str, module: &[String]) -> BTreeSet<Vec<String>> {
    let mut found = BTreeSet::new();
    let bytes = code.as_bytes();
    // Inline modules open at this point: (name, brace depth inside them).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut i = 0;
    while i < code.len() {
        let rest = &code[i..];
        let preceded_by_ident = i > 0 && is_ident_char(bytes[i - 1] as char);
        match bytes[i] {
            b'{' => depth += 1,
            b'}' => {
                if inline.last().is_some_and(|(_, d)| *d == depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
            }
            _ => {}
        }
        if !preceded_by_ident && rest.starts_with("mod ") {
            let name = ident_at(rest["mod ".len()..].trim_start());
            let after = rest["mod ".len()..].trim_start()[name.len()..].trim_start();
            if !name.is_empty() && after.starts_with('{') {
                inline.push((name.to_string(), depth + 1));
            }
        }
        let (base, tail) = if !preceded_by_ident && rest.starts_with("crate::") {
            (Vec::new(), &rest["crate::".len()..])
        } else if !preceded_by_ident && rest.starts_with("super::") {
            let here: Vec<String> = module
                .iter()
                .cloned()
                .chain(inline.iter().map(|(n, _)| n.clone()))
                .collect();
            let mut level = here.len();
            let mut tail = rest;
            while let Some(t) = tail.strip_prefix("super::") {
                level = level.saturating_sub(1);
                tail = t;
            }
            (here[..level].to_vec(), tail)
        } else {
            i += rest.chars().next().map_or(1, char::len_utf8);
            continue;
        };
        let (paths, used) = use_tree(tail);
        for p in paths {
            let full: Vec<String> = base.iter().cloned().chain(p).collect();
            if !full.is_empty() {
                found.insert(full);
            }
        }
        // step over the prefix only: a group's braces still count for the inline-module depth
        i += rest.len() - tail.len() + used.min(tail.find('{').unwrap_or(used));
    }
    found
}

/// Top-level modules named by `crate::` paths and by `super::` chains, other than the file's own.
fn imports(code: &str, module: &[String]) -> BTreeSet<String> {
    full_paths(code, module)
        .into_iter()
        .map(|p| p[0].clone())
        .filter(|m| m != "self" && m != "super" && Some(m) != module.first())
        .collect()
}

/// Graph of top-level modules: importer -> (imported -> files that import it).
fn graph() -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    let known: BTreeSet<&str> = LAYERS.iter().map(|(m, _)| *m).collect();
    let mut g: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(&src).expect("below src");
        let module = module_path(rel);
        let Some(top) = module.first() else { continue }; // lib.rs
        if top == "main" || top == "cli" {
            continue; // the binary
        }
        let text = fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for m in imports(&code_of(&text), &module) {
            if &m != top && known.contains(m.as_str()) {
                g.entry(top.clone())
                    .or_default()
                    .entry(m)
                    .or_default()
                    .insert(rel.display().to_string());
            }
        }
    }
    g
}

/// Graph of the second-level modules inside each top-level module (`aero::rotor`,
/// `aero::wake`, ...): importer -> (imported -> files), named `top::child`. A file's child is the
/// second segment of its module path; the parent's own `mod.rs` (its re-exports and shared
/// types) is not a node.
fn child_graph() -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    let modules: Vec<(PathBuf, Vec<String>)> = files
        .iter()
        .map(|f| {
            let rel = f.strip_prefix(&src).expect("below src").to_path_buf();
            let m = module_path(&rel);
            (rel, m)
        })
        .collect();
    let children: BTreeSet<(String, String)> = modules
        .iter()
        .filter(|(_, m)| m.len() >= 2)
        .map(|(_, m)| (m[0].clone(), m[1].clone()))
        .collect();
    let mut g: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for ((rel, module), f) in modules.iter().zip(&files) {
        if module.len() < 2 || module[0] == "main" || module[0] == "cli" {
            continue;
        }
        let text = fs::read_to_string(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for p in full_paths(&code_of(&text), module) {
            if p.len() >= 2
                && p[0] == module[0]
                && p[1] != module[1]
                && children.contains(&(p[0].clone(), p[1].clone()))
            {
                g.entry(format!("{}::{}", module[0], module[1]))
                    .or_default()
                    .entry(format!("{}::{}", p[0], p[1]))
                    .or_default()
                    .insert(rel.display().to_string());
            }
        }
    }
    g
}

fn find_cycles(g: &BTreeMap<String, BTreeMap<String, BTreeSet<String>>>) -> Vec<Vec<String>> {
    // Every elementary cycle through each edge a -> b is reported once as its shortest path b ~> a.
    let mut cycles = BTreeSet::new();
    for (a, targets) in g {
        for b in targets.keys() {
            // breadth-first from b back to a
            let mut prev: BTreeMap<&str, &str> = BTreeMap::new();
            let mut queue = std::collections::VecDeque::from([b.as_str()]);
            let mut seen = BTreeSet::from([b.as_str()]);
            while let Some(n) = queue.pop_front() {
                if n == a {
                    break;
                }
                for m in g.get(n).map(|t| t.keys()).into_iter().flatten() {
                    if seen.insert(m.as_str()) {
                        prev.insert(m.as_str(), n);
                        queue.push_back(m.as_str());
                    }
                }
            }
            if seen.contains(a.as_str()) {
                let mut path = vec![a.clone()];
                let mut n = a.as_str();
                while n != b {
                    n = prev[n];
                    path.push(n.to_string());
                }
                path.reverse(); // b ... a
                path.insert(0, a.clone()); // a -> b ... a
                                           // canonical rotation so each cycle is listed once
                let body = &path[..path.len() - 1];
                let start = (0..body.len())
                    .min_by_key(|&k| &body[k])
                    .expect("non-empty");
                let mut canon: Vec<String> = body[start..]
                    .iter()
                    .chain(&body[..start])
                    .cloned()
                    .collect();
                canon.push(canon[0].clone());
                cycles.insert(canon);
            }
        }
    }
    cycles.into_iter().collect()
}

fn describe(
    g: &BTreeMap<String, BTreeMap<String, BTreeSet<String>>>,
    from: &str,
    to: &str,
) -> String {
    let files: Vec<&str> = g[from][to].iter().map(String::as_str).collect();
    format!("{from} -> {to} ({})", files.join(", "))
}

/// Every cycle with the files behind each of its imports.
fn cycle_report(
    g: &BTreeMap<String, BTreeMap<String, BTreeSet<String>>>,
    cycles: &[Vec<String>],
) -> String {
    let mut msg = String::new();
    for c in cycles {
        msg.push_str(&format!("cycle: {}\n", c.join(" -> ")));
        for w in c.windows(2) {
            msg.push_str(&format!("    {}\n", describe(g, &w[0], &w[1])));
        }
    }
    msg
}

#[test]
fn every_library_module_has_a_layer() {
    let lib = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs"))
        .expect("src/lib.rs");
    let known: BTreeSet<&str> = LAYERS.iter().map(|(m, _)| *m).collect();
    let declared: BTreeSet<&str> = lib
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';').trim())
        .collect();
    assert_eq!(
        declared, known,
        "src/lib.rs's modules and the LAYERS table of tests/module_layers.rs (docs/architecture.md) differ"
    );
}

#[test]
fn no_cycles_between_top_level_modules() {
    let g = graph();
    let cycles = find_cycles(&g);
    let msg = cycle_report(&g, &cycles);
    assert!(
        cycles.is_empty(),
        "dependency cycles between modules:\n{msg}"
    );
}

/// No cycles between the modules one level down either (inside `aero`, `structure`, `hhc`, ...).
/// Broken to get there: `aero::rotor` ran the free wake whose coupling takes `aero::rotor`'s
/// result types (the driver choice now lives above both, in `aero::isolated`);
/// `structure::assembly` and the elements (the element outputs moved to `structure::contrib`, the
/// sparse matrices to `structure::sparse`); `rotor::build` and `rotor::swashplate`
/// (`rotor::error`); `sweep::spec` and `sweep::cases` (the raw `[[axis]]` went to `cases`);
/// `aero::airfoil` and `aero::c81` (the name resolver of the tables went to the reader);
/// `model::parts` and `model::rotor` (the rotor file's loading went to `rotor`).
#[test]
fn no_cycles_between_second_level_modules() {
    let g = child_graph();
    assert!(
        g.get("aero::wake")
            .is_some_and(|t| t.contains_key("aero::rotor")),
        "the graph sees aero::wake::coupled's import of aero::rotor"
    );
    let cycles = find_cycles(&g);
    let msg = cycle_report(&g, &cycles);
    assert!(
        cycles.is_empty(),
        "dependency cycles between second-level modules:\n{msg}"
    );
}

#[test]
fn imports_point_down_the_layers() {
    let g = graph();
    let rank: BTreeMap<&str, usize> = LAYERS.iter().copied().collect();
    let mut wrong = Vec::new();
    for (from, targets) in &g {
        for to in targets.keys() {
            let (rf, rt) = (rank[from.as_str()], rank[to.as_str()]);
            if rt > rf || (rt == rf && rf != 0) {
                wrong.push(format!(
                    "{} (layer {rf} imports layer {rt})",
                    describe(&g, from, to)
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports that point up or sideways in the layers:\n{}",
        wrong.join("\n")
    );
}

/// The parser itself: each kind of path it must see, and the comments it must not.
#[test]
fn parser_sees_paths_and_skips_comments() {
    let module = vec!["aero".to_string(), "wake".to_string()];
    let code = code_of(
        "use crate::compute::x;\n\
         /// [`crate::report::svg`]\n\
         //! crate::hhc\n\
         let a = 1; // crate::sweep\n\
         use crate::{io::write_atomic, model::{a, b},\n  error::InputError};\n\
         use super::super::verify::Case;\n\
         use super::study;\n\
         let x = subcrate::rotor::f();\n\
         mod tests { use super::super::rotor::X; }\n\
         fn f() { let s = \"{}\"; }\n\
         use super::super::sweep::Y;\n",
    );
    let got = imports(&code, &module);
    // `rotor` inside `mod tests` is `aero::rotor`; after the block, `super::super::sweep` climbs
    // from `aero::wake` to the root again.
    let want: BTreeSet<String> = ["compute", "io", "model", "error", "verify", "sweep"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    assert_eq!(got, want);
    let paths = full_paths(&code, &module);
    for p in [
        "model::a",
        "model::b",
        "io::write_atomic",
        "aero::study",
        "aero::rotor::X",
        "sweep::Y",
        "verify::Case",
    ] {
        let v: Vec<String> = p.split("::").map(String::from).collect();
        assert!(paths.contains(&v), "{p} not in {paths:?}");
    }
}
