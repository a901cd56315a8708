//! Every preset's solution at a fixed seed and iteration count, pinned: a change to how runs
//! are assembled (configuration, strategy parameters, the run path) must not change what a
//! preset computes. The values were recorded at commit `88a40b7`, before the parameters moved
//! into the strategies' own `Params` types; change them only with a change of behaviour that
//! is meant and measured. Changed since: `nrr-heuristic` (117,783 before) when its sweep
//! alternative came to be built beside the savings starts and so to draw from the rng as it is
//! before them (commit after `b47c522`, `docs/experiments/2026-12-21-italy-filo2.md`). Added:
//! `nrr-heuristic` on one thread (its whole-instance anneal, recorded when it was introduced,
//! `docs/experiments/2026-12-21-one-core.md`); every pin names its thread count.

mod common;

use common::{json, nrr};
use std::path::Path;

/// `nrr solve INSTANCE --method METHOD --seed 3 --iterations ITERATIONS EXTRA...` on
/// `threads` rayon threads: the cost and the `.sol` it wrote. The thread count is set, not the
/// machine's: `nrr-heuristic` anneals small instances whole on one thread only.
fn run(
    instance: &str,
    method: &str,
    iterations: u64,
    extra: &[&str],
    threads: u32,
) -> (f64, String) {
    let vrp = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X")
        .join(format!("{instance}.vrp"));
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("out.sol");
    let out = nrr()
        .arg("solve")
        .arg(&vrp)
        .args(["--method", method, "--seed", "3", "--time", "600", "--json"])
        .args(extra)
        .args(["--iterations", &iterations.to_string(), "--out"])
        .arg(&sol)
        .env("RAYON_NUM_THREADS", threads.to_string())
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
    routes(sol)
        .join("\n")
        .bytes()
        .fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
}

/// A pinned run: instance, method, extra flags, iterations, threads; then its cost and
/// fingerprint.
type Pin = (
    &'static str,
    &'static str,
    &'static [&'static str],
    u64,
    u32,
    f64,
    u64,
);

#[test]
fn every_preset_computes_what_it_computed_before() {
    // rr never improves on its savings start in these budgets (best insertion of whole tours);
    // rr with SISR exercises its loop (tour kNN SGs, multi selection, annealing) and the SISR
    // defaults a `kind` reset brings.
    let sisr: &[&str] = &["--set", "search.recreate.kind=sisr"];
    let pinned: [Pin; 7] = [
        (
            "X-n219-k73",
            "savings",
            &[],
            0,
            2,
            118364.0,
            4689201839290333608,
        ),
        (
            "X-n219-k73",
            "sweep",
            &[],
            0,
            2,
            145710.0,
            15976818281771196148,
        ),
        (
            "X-n219-k73",
            "rr",
            &[],
            300,
            2,
            118364.0,
            4689201839290333608,
        ),
        (
            "X-n101-k25",
            "rr",
            sisr,
            30,
            2,
            27591.0,
            3020165291314251555,
        ),
        (
            "X-n219-k73",
            "nrr-heuristic",
            &[],
            4,
            2,
            118044.0,
            12275219314344220778,
        ),
        // One thread: the whole instance as one SG, annealed over the run.
        (
            "X-n219-k73",
            "nrr-heuristic",
            &[],
            4,
            1,
            118767.0,
            12206862077328561104,
        ),
        ("X-n101-k25", "nrr", &[], 3, 2, 28986.0, 3896828405350413746),
    ];
    let mut found: Vec<Pin> = Vec::new();
    for (instance, method, extra, iterations, threads, _, _) in pinned {
        let (cost, sol) = run(instance, method, iterations, extra, threads);
        let print = fingerprint(&sol);
        found.push((instance, method, extra, iterations, threads, cost, print));
    }
    assert_eq!(
        found, pinned,
        "(instance, method, extra, iterations, threads, cost, fingerprint)"
    );
}
