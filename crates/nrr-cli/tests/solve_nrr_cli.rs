//! `nrr solve --method nrr`: the POMO method end to end on the shipped model.

mod common;

use common::{json, nrr, shipped};
use std::path::Path;
use std::process::Command;

fn solve_nrr(extra: &[&str]) -> serde_json::Value {
    let vrp = shipped("A-n32-k5.vrp");
    let out = nrr()
        .args(["solve", vrp.to_str().unwrap(), "--method", "nrr"])
        .args(["--time", "60", "--iterations", "3", "--json"])
        .args(extra)
        .output()
        .unwrap();
    json(&out)
}

#[test]
fn nrr_runs_with_the_default_model_on_tract() {
    let s = solve_nrr(&[]);
    assert_eq!(s["method"], "nrr");
    assert_eq!(s["iterations"], 3);
    assert!(s["cost"].as_f64().unwrap() <= s["initial_cost"].as_f64().unwrap());
}

#[test]
fn nrr_runs_on_onnxruntime_when_the_library_is_known() {
    if std::env::var_os("ORT_DYLIB_PATH").is_none() {
        eprintln!("SKIPPED: ORT_DYLIB_PATH is not set");
        return;
    }
    let s = solve_nrr(&["--backend", "onnxruntime"]);
    assert_eq!(s["iterations"], 3);
}

#[test]
fn a_missing_model_is_a_clear_error() {
    let vrp = shipped("A-n32-k5.vrp");
    let out = nrr()
        .args(["solve", vrp.to_str().unwrap(), "--method", "nrr"])
        .args(["--model", "/nonexistent/pomo-x", "--iterations", "1"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/pomo-x.json"), "{err}");
}

#[test]
fn nrr_with_polished_rollouts_improves_the_savings_start() {
    let s = solve_nrr(&["--pomo-polish", "4", "--pomo-starts", "8"]);
    assert_eq!(s["iterations"], 3);
    assert!(s["cost"].as_f64().unwrap() < s["initial_cost"].as_f64().unwrap());
}

#[cfg(unix)]
#[test]
fn a_binary_outside_the_repository_finds_its_models_or_says_where_it_looked() {
    // The binary, linked (or copied) into a folder of its own, run from another folder.
    let dir = tempfile::tempdir().unwrap();
    let bin_dir = dir.path().join("bin");
    let elsewhere = dir.path().join("work");
    std::fs::create_dir_all(&bin_dir).unwrap();
    std::fs::create_dir_all(&elsewhere).unwrap();
    let exe = bin_dir.join("nrr");
    if std::fs::hard_link(env!("CARGO_BIN_EXE_nrr"), &exe).is_err() {
        std::fs::copy(env!("CARGO_BIN_EXE_nrr"), &exe).unwrap();
    }
    let vrp = shipped("A-n32-k5.vrp");
    let repo_models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models");
    let run = |models_env: Option<&Path>| {
        let mut c = Command::new(&exe);
        c.current_dir(&elsewhere)
            .args(["solve", vrp.to_str().unwrap(), "--method", "nrr"])
            .args(["--iterations", "1", "--json"])
            .env_remove("NRR_MODELS");
        if let Some(m) = models_env {
            c.env("NRR_MODELS", m);
        }
        c.output().unwrap()
    };

    let out = run(None);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("pomo-n100") && err.contains("NRR_MODELS"),
        "{err}"
    );
    assert!(
        err.contains(&bin_dir.join("models").display().to_string()),
        "{err}"
    );

    assert!(run(Some(&repo_models)).status.success());
    let out = run(Some(&elsewhere));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("only NRR_MODELS"),
        "{err}"
    );

    // models/ beside the binary.
    std::os::unix::fs::symlink(repo_models.canonicalize().unwrap(), bin_dir.join("models"))
        .unwrap();
    let out = run(None);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
