//! The public API of sins-core against its committed snapshot (`tests/public-api.txt`), so
//! that the API grows or changes only on purpose.
//!
//! The API is read from rustdoc's JSON output (a nightly-only rustdoc option, built into a
//! target folder of its own): every public item reachable from the crate root, under the
//! path a caller names it by, with its kind, a function's signature, a struct's public fields,
//! an enum's variants, a type's inherent methods and the traits it implements. After an
//! intended change, re-bless the snapshot:
//!
//! ```text
//! SINSROT_BLESS=1 cargo test -p sins-core --test public_api
//! ```
//!
//! The test fails, saying why, when the nightly toolchain is missing: it does not pass
//! silently on a machine that cannot check.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

const BLESS: &str = "SINSROT_BLESS=1 cargo test -p sins-core --test public_api";

/// rustdoc's JSON of the crate, built with the nightly toolchain.
fn rustdoc_json() -> Value {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    let target = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("public-api");
    let mut cmd = Command::new("cargo");
    cmd.arg("+nightly")
        .args(["rustdoc", "-q", "--lib", "--manifest-path"])
        .arg(&manifest)
        .arg("--target-dir")
        .arg(&target)
        .args(["--", "-Zunstable-options", "--output-format", "json"]);
    // The outer cargo's toolchain and flags are not the nightly rustdoc's.
    for var in [
        "RUSTUP_TOOLCHAIN",
        "RUSTC",
        "RUSTDOC",
        "RUSTC_WRAPPER",
        "RUSTFLAGS",
        "RUSTDOCFLAGS",
        "CARGO_ENCODED_RUSTFLAGS",
        "CARGO_ENCODED_RUSTDOCFLAGS",
        "CARGO_TARGET_DIR",
        "CARGO_BUILD_TARGET_DIR",
    ] {
        cmd.env_remove(var);
    }
    let out = cmd.output().unwrap_or_else(|e| {
        panic!("the public API check runs `cargo +nightly rustdoc`, which did not start ({e})")
    });
    assert!(
        out.status.success(),
        "the public API check needs the nightly toolchain's rustdoc (JSON output); install it \
         with `rustup toolchain install nightly`. `cargo +nightly rustdoc` said:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let path = target.join("doc").join("sins_core.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("rustdoc JSON")
}

/// Reads the index of rustdoc's JSON and lists the public items.
struct Api<'a> {
    index: &'a serde_json::Map<String, Value>,
    lines: BTreeSet<String>,
}

fn id_key(id: &Value) -> String {
    id.as_u64()
        .map_or_else(|| id.to_string(), |n| n.to_string())
}

impl<'a> Api<'a> {
    fn item(&self, id: &Value) -> Option<&'a Value> {
        self.index.get(&id_key(id))
    }

    /// The items of module `m`, named under `path`.
    fn module(&mut self, path: &str, m: &'a Value, seen: &mut BTreeSet<String>) {
        for id in m["inner"]["module"]["items"]
            .as_array()
            .into_iter()
            .flatten()
        {
            let Some(it) = self.item(id) else { continue };
            if it["visibility"] != "public" {
                continue;
            }
            if let Some(u) = it["inner"].get("use") {
                let target = u.get("id").and_then(|i| self.item(i));
                match target {
                    Some(t) if u["is_glob"] == true => self.module(path, t, seen),
                    Some(t) => {
                        let name = u["name"].as_str().unwrap_or_default();
                        self.named(&format!("{path}::{name}"), t, seen);
                    }
                    None => {
                        self.lines.insert(format!(
                            "pub use {path}::{}",
                            u["source"].as_str().unwrap_or("?")
                        ));
                    }
                }
            } else {
                let name = it["name"].as_str().unwrap_or_default();
                self.named(&format!("{path}::{name}"), it, seen);
            }
        }
    }

    /// One item under the path a caller names it by.
    fn named(&mut self, path: &str, it: &'a Value, seen: &mut BTreeSet<String>) {
        let inner = &it["inner"];
        let (kind, body) = inner
            .as_object()
            .and_then(|o| o.iter().next())
            .map(|(k, v)| (k.as_str(), v))
            .unwrap_or(("?", &Value::Null));
        match kind {
            "module" => {
                self.lines.insert(format!("pub mod {path}"));
                // A module re-exported twice is listed under each name.
                if seen.insert(path.to_string()) {
                    self.module(path, it, seen);
                }
            }
            "function" => {
                self.lines
                    .insert(format!("pub fn {path}{}", sig(&body["sig"])));
            }
            "struct" => {
                self.lines.insert(format!("pub struct {path}"));
                let fields = &body["kind"];
                for f in fields["plain"]["fields"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .chain(fields["tuple"].as_array().into_iter().flatten())
                {
                    if let Some(f) = self.item(f) {
                        if f["visibility"] == "public" {
                            let name = f["name"].as_str().unwrap_or("_");
                            self.lines.insert(format!(
                                "pub field {path}::{name}: {}",
                                ty(&f["inner"]["struct_field"])
                            ));
                        }
                    }
                }
                self.impls(path, &body["impls"]);
            }
            "enum" => {
                self.lines.insert(format!("pub enum {path}"));
                for v in body["variants"].as_array().into_iter().flatten() {
                    if let Some(v) = self.item(v) {
                        self.lines.insert(format!(
                            "variant {path}::{}",
                            v["name"].as_str().unwrap_or("?")
                        ));
                    }
                }
                self.impls(path, &body["impls"]);
            }
            "trait" => {
                self.lines.insert(format!("pub trait {path}"));
                for i in body["items"].as_array().into_iter().flatten() {
                    if let Some(i) = self.item(i) {
                        self.lines.insert(format!(
                            "trait item {path}::{}",
                            i["name"].as_str().unwrap_or("?")
                        ));
                    }
                }
            }
            "constant" => {
                self.lines
                    .insert(format!("pub const {path}: {}", ty(&body["type"])));
            }
            "static" => {
                self.lines
                    .insert(format!("pub static {path}: {}", ty(&body["type"])));
            }
            "type_alias" => {
                self.lines
                    .insert(format!("pub type {path} = {}", ty(&body["type"])));
            }
            other => {
                self.lines.insert(format!("pub {other} {path}"));
            }
        }
    }

    /// A type's inherent public items and the traits it implements (not blanket or auto
    /// implementations, which follow from the rest).
    fn impls(&mut self, path: &str, impls: &Value) {
        for i in impls.as_array().into_iter().flatten() {
            let Some(imp) = self.item(i) else { continue };
            let imp = &imp["inner"]["impl"];
            if imp["is_synthetic"] == true || !imp["blanket_impl"].is_null() {
                continue;
            }
            if let Some(t) = imp["trait"].as_object() {
                let name = t["path"].as_str().unwrap_or("?");
                self.lines.insert(format!("impl {} for {path}", last(name)));
                continue;
            }
            for m in imp["items"].as_array().into_iter().flatten() {
                let Some(m) = self.item(m) else { continue };
                if m["visibility"] != "public" {
                    continue;
                }
                let name = m["name"].as_str().unwrap_or("?");
                if let Some(f) = m["inner"].get("function") {
                    self.lines
                        .insert(format!("pub fn {path}::{name}{}", sig(&f["sig"])));
                } else if let Some(c) = m["inner"].get("assoc_const") {
                    self.lines
                        .insert(format!("pub const {path}::{name}: {}", ty(&c["type"])));
                } else {
                    self.lines.insert(format!("pub item {path}::{name}"));
                }
            }
        }
    }
}

fn last(path: &str) -> &str {
    path.rsplit("::").next().unwrap_or(path)
}

/// A function signature, `(a: T, …) -> R`.
fn sig(s: &Value) -> String {
    let inputs: Vec<String> = s["inputs"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|p| format!("{}: {}", p[0].as_str().unwrap_or("_"), ty(&p[1])))
        .collect();
    let out = if s["output"].is_null() {
        String::new()
    } else {
        format!(" -> {}", ty(&s["output"]))
    };
    format!("({}){out}", inputs.join(", "))
}

/// A type as written, well enough to see it change (paths by their last segment).
fn ty(t: &Value) -> String {
    let Some((kind, v)) = t.as_object().and_then(|o| o.iter().next()) else {
        return "_".into();
    };
    match kind.as_str() {
        "primitive" | "generic" => v.as_str().unwrap_or("_").into(),
        "resolved_path" => {
            let mut s = last(v["path"].as_str().unwrap_or("_")).to_string();
            if let Some(args) = v["args"]["angle_bracketed"]["args"].as_array() {
                let a: Vec<String> = args
                    .iter()
                    .map(|a| {
                        if let Some(t) = a.get("type") {
                            ty(t)
                        } else if let Some(l) = a.get("lifetime") {
                            l.as_str().unwrap_or("'_").into()
                        } else if let Some(c) = a.get("const") {
                            c["expr"].as_str().unwrap_or("_").into()
                        } else {
                            "_".into()
                        }
                    })
                    .collect();
                if !a.is_empty() {
                    s = format!("{s}<{}>", a.join(", "));
                }
            }
            s
        }
        "borrowed_ref" => format!(
            "&{}{}",
            if v["is_mutable"] == true { "mut " } else { "" },
            ty(&v["type"])
        ),
        "raw_pointer" => format!(
            "*{} {}",
            if v["is_mutable"] == true {
                "mut"
            } else {
                "const"
            },
            ty(&v["type"])
        ),
        "slice" => format!("[{}]", ty(v)),
        "array" => format!("[{}; {}]", ty(&v["type"]), v["len"].as_str().unwrap_or("_")),
        "tuple" => {
            let a: Vec<String> = v.as_array().into_iter().flatten().map(ty).collect();
            format!("({})", a.join(", "))
        }
        "qualified_path" => format!(
            "{}::{}",
            ty(&v["self_type"]),
            v["name"].as_str().unwrap_or("_")
        ),
        "impl_trait" => "impl _".into(),
        "dyn_trait" => {
            let traits: Vec<&str> = v["traits"]
                .as_array()
                .into_iter()
                .flatten()
                .map(|t| last(t["trait"]["path"].as_str().unwrap_or("_")))
                .collect();
            format!("dyn {}", traits.join(" + "))
        }
        "function_pointer" => format!("fn{}", sig(&v["sig"])),
        other => other.to_string(),
    }
}

#[test]
fn the_public_api_is_the_committed_snapshot() {
    let doc = rustdoc_json();
    let index = doc["index"].as_object().expect("rustdoc JSON has an index");
    let root = index
        .get(&id_key(&doc["root"]))
        .expect("rustdoc JSON names its root module");
    let mut api = Api {
        index,
        lines: BTreeSet::new(),
    };
    api.module("sins_core", root, &mut BTreeSet::new());
    let mut got: String = api.lines.iter().map(|l| format!("{l}\n")).collect();
    got.insert_str(
        0,
        &format!(
            "# The public API of sins-core, one item a line (tests/public_api.rs).\n\
             # Re-bless after an intended change: {BLESS}\n"
        ),
    );
    let snapshot = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/public-api.txt");
    if std::env::var_os("SINSROT_BLESS").is_some() {
        std::fs::write(&snapshot, &got).expect("snapshot written");
        return;
    }
    let want = std::fs::read_to_string(&snapshot).unwrap_or_default();
    if got != want {
        let old: BTreeSet<&str> = want.lines().collect();
        let new: BTreeSet<&str> = got.lines().collect();
        let mut diff = String::new();
        for l in old.difference(&new) {
            diff.push_str(&format!("- {l}\n"));
        }
        for l in new.difference(&old) {
            diff.push_str(&format!("+ {l}\n"));
        }
        panic!(
            "the public API of sins-core differs from tests/public-api.txt (- gone, + new):\n\
             {diff}\nIf the change is intended, re-bless the snapshot: {BLESS}"
        );
    }
    // The snapshot is not vacuous: the entry points are in it.
    for must in [
        "pub fn sins_core::run(",
        "pub struct sins_core::scenario::Scenario",
    ] {
        assert!(got.contains(must), "{must} is missing from the API");
    }
}
