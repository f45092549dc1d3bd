//! The layering of the crates: data flows one way, so no module of a crate may import a
//! module that imports it back, directly or through others.
//!
//! The graph is read from the sources: a top-level module `m` (the file `src/m.rs` or the
//! folder `src/m/`) depends on `n` when any of its lines outside comments names `crate::n`
//! (a `use`, a path in code, a test module's import: tests count, since a test that needs a
//! module above it is the same knot). A cycle is reported with its path, e.g.
//! `analytic → sweep → analytic`.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The Rust files of one top-level module: `src/m.rs` and everything under `src/m/`.
fn files_of(src: &Path, module: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let file = src.join(format!("{module}.rs"));
    if file.is_file() {
        out.push(file);
    }
    let mut stack = vec![src.join(module)];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out
}

/// The top-level modules of a crate: every `src/*.rs` but the crate root and `main.rs`, and
/// every folder of `src/`.
fn modules(src: &Path) -> BTreeSet<String> {
    let mut m = BTreeSet::new();
    for e in fs::read_dir(src).expect("src folder").flatten() {
        let p = e.path();
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        if p.is_dir()
            || (p.extension().is_some_and(|x| x == "rs") && stem != "lib" && stem != "main")
        {
            m.insert(stem.to_string());
        }
    }
    m
}

/// The modules named as `crate::<name>` in one line of code (comments removed).
fn crate_refs(line: &str, known: &BTreeSet<String>) -> Vec<String> {
    let code = line.split("//").next().unwrap_or_default();
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        // `use crate::{a, b::c}` names several modules at once.
        let names: Vec<&str> = if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            group[..end]
                .split(',')
                .map(|s| s.trim().split("::").next().unwrap_or_default())
                .collect()
        } else {
            vec![rest
                .split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .next()
                .unwrap_or_default()]
        };
        for n in names {
            if known.contains(n) {
                out.push(n.to_string());
            }
        }
    }
    out
}

/// module → the other modules it names.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let known = modules(src);
    let mut g = BTreeMap::new();
    for m in &known {
        let mut deps = BTreeSet::new();
        for f in files_of(src, m) {
            let text = fs::read_to_string(&f).expect("readable source");
            for line in text.lines() {
                let t = line.trim_start();
                if t.starts_with("//") {
                    continue;
                }
                deps.extend(crate_refs(line, &known).into_iter().filter(|d| d != m));
            }
        }
        g.insert(m.clone(), deps);
    }
    g
}

/// A cycle of `g` as the path of module names, if there is one (depth-first search).
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    fn visit(
        m: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        marks: &mut BTreeMap<String, Mark>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        marks.insert(m.to_string(), Mark::Open);
        path.push(m.to_string());
        for d in g.get(m).into_iter().flatten() {
            match marks.get(d.as_str()).copied().unwrap_or(Mark::New) {
                Mark::Open => {
                    let start = path.iter().position(|p| p == d).unwrap_or(0);
                    let mut cycle = path[start..].to_vec();
                    cycle.push(d.clone());
                    return Some(cycle);
                }
                Mark::New => {
                    if let Some(c) = visit(d, g, marks, path) {
                        return Some(c);
                    }
                }
                Mark::Done => {}
            }
        }
        path.pop();
        marks.insert(m.to_string(), Mark::Done);
        None
    }
    let mut marks = BTreeMap::new();
    for m in g.keys() {
        if marks.get(m.as_str()).copied().unwrap_or(Mark::New) == Mark::New {
            if let Some(c) = visit(m, g, &mut marks, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

fn assert_acyclic(crate_dir: &str) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(crate_dir)
        .join("src");
    let g = graph(&src);
    assert!(g.len() > 3, "{crate_dir}: found only {:?}", g.keys());
    if let Some(c) = find_cycle(&g) {
        panic!(
            "{crate_dir}: modules import each other back: {}",
            c.join(" → ")
        );
    }
}

#[test]
fn sins_core_modules_form_no_cycle() {
    assert_acyclic("crates/sins-core");
}

#[test]
fn sins_cli_modules_form_no_cycle() {
    assert_acyclic("crates/sins-cli");
}

#[test]
fn sins_mcap_modules_form_no_cycle() {
    assert_acyclic("crates/sins-mcap");
}

/// The crates' own layering: core → log (sins-mcap) → {cli, py}. The log crate and the
/// Python binding name no crate above them, so the extension module links no CLI (clap,
/// rayon, indicatif, ctrlc).
#[test]
fn the_log_crate_and_the_binding_do_not_depend_on_the_cli() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (krate, above) in [
        ("crates/sins-mcap", &["sins-cli", "sins-py", "clap"][..]),
        ("crates/sins-py", &["sins-cli"][..]),
        (
            "crates/sins-core",
            &["sins-mcap", "sins-cli", "sins-py"][..],
        ),
    ] {
        let manifest = fs::read_to_string(root.join(krate).join("Cargo.toml")).expect("manifest");
        for line in manifest
            .lines()
            .filter(|l| !l.trim_start().starts_with('#'))
        {
            for name in above {
                assert!(
                    !line.trim_start().starts_with(&format!("{name} ")),
                    "{krate} depends on {name}: {line}"
                );
            }
        }
    }
}

/// The Python binding's Rust side (its Python modules are checked by
/// `crates/sins-py/tests/test_layering.py`).
#[test]
fn sins_py_modules_form_no_cycle() {
    assert_acyclic("crates/sins-py");
}

/// The checker itself: it must see a cycle where there is one, and read grouped imports.
#[test]
fn the_checker_finds_a_planted_cycle() {
    let known: BTreeSet<String> = ["a", "b", "c"].iter().map(|s| s.to_string()).collect();
    assert_eq!(crate_refs("use crate::{a, b::X};", &known), ["a", "b"]);
    assert_eq!(
        crate_refs("let x = crate::c::f(); // crate::a", &known),
        ["c"]
    );
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["c".to_string()]));
    g.insert("c".to_string(), BTreeSet::new());
    assert_eq!(find_cycle(&g), None);
    g.get_mut("c").unwrap().insert("a".to_string());
    assert_eq!(
        find_cycle(&g),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
}
