//! Customers with demand 0 (a visit that loads nothing): every method and every scorer solves
//! instances that have some of them, only them, or them all on the depot, and the solution
//! visits each of them exactly once.

use nrr_core::Instance;
mod common;

use common::{nrr, shipped};
use std::path::{Path, PathBuf};

/// X-n101-k25 with the demands `demand(customer, original)` gives, written to `dir`.
fn variant(dir: &Path, name: &str, demand: impl Fn(usize, u32) -> u32) -> (PathBuf, Instance) {
    let base = nrr_data::read_vrp(&shipped("X-n101-k25.vrp")).unwrap();
    let mut demands = base.demands().to_vec();
    for (c, d) in demands.iter_mut().enumerate().skip(1) {
        *d = demand(c, *d);
    }
    let inst = Instance::new(
        name,
        base.coords().to_vec(),
        demands,
        base.capacity(),
        base.metric().clone(),
    )
    .unwrap();
    let path = dir.join(format!("{name}.vrp"));
    nrr_data::write_vrp(&path, &inst, "zero-demand test").unwrap();
    (path, inst)
}

/// Runs `nrr solve` and checks the written solution against `inst`; returns its cost and
/// number of routes.
fn solve_and_check(vrp: &Path, inst: &Instance, args: &[&str]) -> (f64, usize) {
    let sol = vrp.with_extension(format!("{}.sol", args.join("_").replace('-', "")));
    let out = nrr()
        .arg("solve")
        .arg(vrp)
        .args(["--time", "60", "--iterations", "3", "--json", "--out"])
        .arg(&sol)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let written = nrr_data::read_sol(&sol).unwrap();
    written.solution.validate(inst).unwrap();
    let cost = written.solution.cost(inst);
    assert_eq!(Some(cost), summary["cost"].as_f64(), "{args:?}");
    (cost, written.solution.num_routes())
}

const RUNS: [&[&str]; 8] = [
    &["--method", "savings"],
    &["--method", "sweep"],
    &["--method", "rr"],
    &["--method", "nrr-heuristic"],
    &["--method", "nrr-heuristic", "--scorer", "potential"],
    &["--method", "nrr-heuristic", "--scorer", "nsf"],
    &["--method", "nrr"],
    &["--method", "nrr", "--scorer", "nsf"],
];

#[test]
fn every_method_visits_zero_demand_customers_once() {
    let dir = tempfile::tempdir().unwrap();
    // Every third customer loads nothing.
    let (vrp, inst) = variant(
        dir.path(),
        "some-zero",
        |c, d| if c % 3 == 0 { 0 } else { d },
    );
    assert_eq!(
        inst.demands().iter().skip(1).filter(|&&d| d == 0).count(),
        33
    );
    for args in RUNS {
        solve_and_check(&vrp, &inst, args);
    }
}

#[test]
fn an_instance_of_only_zero_demands_is_solved() {
    let dir = tempfile::tempdir().unwrap();
    let (vrp, inst) = variant(dir.path(), "all-zero", |_, _| 0);
    assert_eq!(inst.total_demand(), 0);
    for args in RUNS {
        solve_and_check(&vrp, &inst, args);
    }
}

#[test]
fn zero_demand_customers_on_the_depot_are_each_visited_once() {
    let dir = tempfile::tempdir().unwrap();
    let base = nrr_data::read_vrp(&shipped("X-n101-k25.vrp")).unwrap();
    // Ten extra zero-demand customers placed on the depot.
    let depot = base.coords()[0];
    let mut coords = base.coords().to_vec();
    let mut demands = base.demands().to_vec();
    coords.extend(std::iter::repeat_n(depot, 10));
    demands.extend(std::iter::repeat_n(0, 10));
    let inst = Instance::new(
        "on-depot",
        coords,
        demands,
        base.capacity(),
        base.metric().clone(),
    )
    .unwrap();
    let vrp = dir.path().join("on-depot.vrp");
    nrr_data::write_vrp(&vrp, &inst, "zero-demand test").unwrap();
    for args in RUNS {
        solve_and_check(&vrp, &inst, args);
    }
    // Savings merges them into existing routes at zero saving instead of giving each a route
    // of its own: the same cost and routes as without them.
    let savings = ["--method", "savings"];
    let base_copy = dir.path().join("base.vrp");
    std::fs::copy(shipped("X-n101-k25.vrp"), &base_copy).unwrap();
    assert_eq!(
        solve_and_check(&vrp, &inst, &savings),
        solve_and_check(&base_copy, &base, &savings)
    );
}
