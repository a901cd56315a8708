//! The time limit and the scheduler's `SIGTERM` hold while a large instance is still being
//! constructed: a 100,000-customer instance takes minutes to construct in this (debug) build,
//! and the run still ends within seconds of its limit or of the signal, with a complete,
//! feasible solution written.

mod common;

use common::{generate_mixed, nrr, send_signal, stderr};
use std::path::Path;
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};

/// The solution `out` wrote is complete and feasible for `vrp`, at the cost the summary says.
fn check_written(vrp: &Path, sol: &Path, out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{:?}: {}", out.status, stderr(out));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let inst = nrr_data::read_vrp(vrp).unwrap();
    let written = nrr_data::read_sol(sol).unwrap();
    written.solution.validate(&inst).unwrap();
    assert_eq!(written.cost, summary["cost"].as_f64());
    summary
}

#[test]
fn the_time_limit_holds_while_a_large_instance_is_constructed() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = generate_mixed(dir.path(), 100_000);
    let sol = dir.path().join("timed.sol");
    let start = Instant::now();
    let out = nrr()
        .arg("solve")
        .arg(&vrp)
        .args(["--time", "8", "--json", "--out"])
        .arg(&sol)
        .output()
        .unwrap();
    let wall = start.elapsed();
    let summary = check_written(&vrp, &sol, &out);
    assert_eq!(summary["interrupted"], false);
    // The whole construction takes minutes here; the limit holds within a few seconds.
    assert!(wall < Duration::from_secs(30), "{wall:?} for --time 8");
}

#[test]
fn sigterm_while_a_large_instance_is_constructed_writes_a_complete_solution() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = generate_mixed(dir.path(), 100_000);
    let sol = dir.path().join("term.sol");
    let child = nrr()
        .arg("solve")
        .arg(&vrp)
        .args(["--time", "600", "--json", "--out"])
        .arg(&sol)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Past reading and the neighbour lists (about 3 s alone; more than 8 s was seen in a debug
    // build with the other test of this file beside it), inside the construction.
    std::thread::sleep(Duration::from_secs(14));
    let start = Instant::now();
    send_signal(&child, "TERM");
    let out = child.wait_with_output().unwrap();
    let after = start.elapsed();
    let summary = check_written(&vrp, &sol, &out);
    assert_eq!(summary["interrupted"], true);
    assert_eq!(
        summary["iterations"], 0,
        "still constructing when the signal came"
    );
    assert!(
        after < Duration::from_secs(20),
        "{after:?} after the signal"
    );
}
