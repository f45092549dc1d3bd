//! What git tracks: sources and text, never build output, and nothing that names a machine.
//!
//! A compiled module or a generated descriptor in git is stale after the next change to the
//! code that makes it, and it carries the paths of the machine that built it. So every tracked
//! file must be text (UTF-8 without NUL bytes), except in the folders that hold test data on
//! purpose: the fuzz corpora and crash inputs (`fuzz/corpus/`, `tests/data/`, and any
//! `tests/data/` of a crate). And no tracked file may name an absolute path of a developer's
//! machine (a home folder, a workplace folder, a temporary build folder).

use std::path::Path;
use std::process::Command;

/// Folders whose files are test data and may be binary.
const DATA_FOLDERS: [&str; 2] = ["fuzz/corpus/", "tests/data/"];

/// Absolute paths that only exist on somebody's machine. A user's clone has none of them.
/// They are put together here from their parts, so that this file does not spell out the
/// very paths it looks for (and no scanner of the repository mistakes it for a leak).
fn machine_paths() -> Vec<String> {
    let mut paths: Vec<String> = ["root", "home", "Users", "work"]
        .iter()
        .map(|d| format!("/{d}/"))
        .collect();
    paths.push(format!("C:{0}Users{0}", '\\'));
    paths.push(format!("/{}/{}", "tmp", "bash_jobs"));
    // The workplace's folder beside the repository: nothing in the product may read it.
    paths.push(format!("{}/{}/", "..", "shared"));
    paths
}

fn tracked_files() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new("git")
        .args(["ls-files", "-z"])
        .current_dir(root)
        .output()
        .expect("git runs (the tests run in a clone)");
    assert!(
        out.status.success(),
        "git ls-files failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
        .split(|&b| b == 0)
        .filter(|p| !p.is_empty())
        .map(|p| String::from_utf8(p.to_vec()).expect("tracked paths are UTF-8"))
        .collect()
}

fn is_test_data(path: &str) -> bool {
    DATA_FOLDERS
        .iter()
        .any(|d| path.starts_with(d) || path.contains(&format!("/{d}")))
}

/// Text: valid UTF-8 with no NUL byte. Compiled modules, archives and protobuf descriptor
/// sets all fail one of the two within their first bytes.
fn is_text(bytes: &[u8]) -> bool {
    !bytes.contains(&0) && std::str::from_utf8(bytes).is_ok()
}

#[test]
fn git_tracks_no_binary_outside_the_test_data() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = tracked_files();
    assert!(
        files.iter().any(|f| f == "Cargo.toml"),
        "the listing is the workspace's"
    );
    let binary: Vec<&String> = files
        .iter()
        .filter(|f| !is_test_data(f))
        .filter(|f| {
            // A file deleted in the work tree but still tracked is reported by git status, not here.
            std::fs::read(root.join(f)).is_ok_and(|b| !is_text(&b))
        })
        .collect();
    assert!(
        binary.is_empty(),
        "git tracks non-text files outside {DATA_FOLDERS:?} (build output belongs in \
         .gitignore, generated at build time): {binary:?}"
    );
}

#[test]
fn no_tracked_file_names_a_machine_path() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let patterns = machine_paths();
    let mut found = Vec::new();
    for f in tracked_files() {
        // Test data is read by its own tests (this file builds its patterns from parts, so
        // it is checked like any other).
        if is_test_data(&f) {
            continue;
        }
        let Ok(bytes) = std::fs::read(root.join(&f)) else {
            continue;
        };
        let text = String::from_utf8_lossy(&bytes);
        for (n, line) in text.lines().enumerate() {
            if let Some(p) = patterns.iter().find(|p| line.contains(p.as_str())) {
                found.push(format!("{f}:{}: {p}", n + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "tracked files name absolute paths of a machine: {found:?}"
    );
}

#[test]
fn the_checks_catch_what_they_look_for() {
    // A compiled module's first bytes (ELF) and a descriptor set's (field 1, a length, a
    // name) are not text; a plain source line is.
    assert!(!is_text(b"\x7fELF\x02\x01\x01\0\0"));
    assert!(!is_text(
        b"\n\x16foxglove/Vector3.proto\x12\x08foxglove\xff"
    ));
    assert!(is_text("heading ψ = 90°\n".as_bytes()));
    assert!(is_test_data("fuzz/corpus/scenario/air.toml"));
    assert!(is_test_data("crates/sins-cli/tests/data/motion.csv"));
    assert!(!is_test_data("crates/sins-py/python/sinsrot/_core.abi3.so"));
    let home = format!("/{}/.cargo/x", "root");
    assert!(machine_paths().iter().any(|p| home.contains(p.as_str())));
}
