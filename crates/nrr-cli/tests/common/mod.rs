//! Helpers shared by the `nrr` end-to-end tests (each test file uses some of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};

/// The `nrr` binary under test.
pub fn nrr() -> Command {
    Command::new(env!("CARGO_BIN_EXE_nrr"))
}

/// A CVRPLIB file of the repository's `data/` folder.
pub fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

/// What a process wrote to standard error.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The one JSON object a successful `nrr solve --json` printed.
pub fn json(output: &Output) -> serde_json::Value {
    assert!(output.status.success(), "stderr: {}", stderr(output));
    serde_json::from_slice(&output.stdout).expect("one JSON object on stdout")
}

/// A JSON file, e.g. a bench folder's `summary.json`.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Sends `signal` (a `kill` name: `TERM`, `INT`, `KILL`) to `child`.
pub fn send_signal(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// `nrr generate --n N` into `dir` (the `mixed` generator, seed 0); the file written.
pub fn generate_mixed(dir: &Path, n: usize) -> PathBuf {
    let output = nrr()
        .args(["generate", "--n", &n.to_string(), "--out"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    dir.join(format!("mixed_n{n}_s0_000.vrp"))
}
