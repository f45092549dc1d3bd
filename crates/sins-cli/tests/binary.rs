//! The binary as built by cargo. (Its presence also makes `cargo test` build the `sinsrot`
//! binary before any test runs, which the workspace's end-to-end tests in `tests/` use.)

use std::process::Command;

#[test]
fn version_and_help_exit_zero() {
    let bin = env!("CARGO_BIN_EXE_sinsrot");
    let out = Command::new(bin)
        .arg("--version")
        .output()
        .expect("run sinsrot");
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        text.trim(),
        format!("sinsrot {}", env!("CARGO_PKG_VERSION"))
    );
    let out = Command::new(bin)
        .arg("--help")
        .output()
        .expect("run sinsrot");
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    for cmd in ["run", "sweep", "plot", "reproduce", "import-motion"] {
        assert!(help.contains(cmd), "--help lists {cmd}");
    }
    // No subcommand is a usage error: status 2.
    let out = Command::new(bin).output().expect("run sinsrot");
    assert_eq!(out.status.code(), Some(2));
}
