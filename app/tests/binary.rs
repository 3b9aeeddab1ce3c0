//! Makes `cargo test --workspace` build the `furrow` binary (cargo builds a package's
//! binaries for that package's integration tests), which the end-to-end tests in
//! `tests/` then run; and checks the binary answers at all.

use std::process::Command;

#[test]
fn furrow_binary_runs_and_lists_its_commands() {
    let out = Command::new(env!("CARGO_BIN_EXE_furrow"))
        .arg("--help")
        .output()
        .expect("the furrow binary starts");
    assert!(out.status.success(), "furrow --help failed: {out:?}");
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in ["simulate", "verify", "bench"] {
        assert!(
            text.contains(cmd),
            "furrow --help does not list '{cmd}':\n{text}"
        );
    }
}
