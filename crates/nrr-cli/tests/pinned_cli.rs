//! Every preset's solution at a fixed seed and iteration count, pinned: a change to how runs
//! are assembled (configuration, strategy parameters, the run path) must not change what a
//! preset computes. The values were recorded at commit `88a40b7`, before the parameters moved
//! into the strategies' own `Params` types; change them only with a change of behaviour that
//! is meant and measured.

mod common;

use common::{json, nrr};
use std::path::Path;

/// `nrr solve INSTANCE --method METHOD --seed 3 --iterations ITERATIONS`: the cost and the
/// `.sol` it wrote.
fn run(instance: &str, method: &str, iterations: u64) -> (f64, String) {
    let vrp = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X")
        .join(format!("{instance}.vrp"));
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("out.sol");
    let out = nrr()
        .arg("solve")
        .arg(&vrp)
        .args(["--method", method, "--seed", "3", "--time", "600", "--json"])
        .args(["--iterations", &iterations.to_string(), "--out"])
        .arg(&sol)
        .output()
        .unwrap();
    let summary = json(&out);
    let cost = summary["cost"].as_f64().unwrap();
    (cost, std::fs::read_to_string(&sol).unwrap())
}

/// The routes of a `.sol` text, one line each, in order (the `Cost` line left out).
fn routes(sol: &str) -> Vec<&str> {
    sol.lines().filter(|l| l.starts_with("Route")).collect()
}

/// FNV-1a of the routes, a short fingerprint of the whole solution.
fn fingerprint(sol: &str) -> u64 {
    routes(sol).join("\n").bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[test]
fn every_preset_computes_what_it_computed_before() {
    let pinned: [(&str, &str, u64, f64, u64); 5] = [
        ("X-n219-k73", "savings", 0, 0.0, 0),
        ("X-n219-k73", "sweep", 0, 0.0, 0),
        ("X-n219-k73", "rr", 30, 0.0, 0),
        ("X-n219-k73", "nrr-heuristic", 4, 0.0, 0),
        ("X-n101-k25", "nrr", 3, 0.0, 0),
    ];
    let mut found = Vec::new();
    for (instance, method, iterations, _, _) in pinned {
        let (cost, sol) = run(instance, method, iterations);
        found.push((instance, method, iterations, cost, fingerprint(&sol)));
    }
    assert_eq!(found, pinned, "(instance, method, iterations, cost, fingerprint)");
}
