//! Numbers at the edges, end to end: coordinates of 1e9 give exact costs, demands that add up
//! to exactly `u32::MAX` are solved, and one unit more is an error naming line and field.

use nalgebra::Point2;
use nrr_core::{Instance, Metric};
mod common;

use common::{json, nrr, shipped};
use std::path::Path;
use std::process::Output;

fn solve(vrp: &Path, sol: &Path, method: &str) -> Output {
    nrr()
        .arg("solve")
        .arg(vrp)
        .args([
            "--time",
            "60",
            "--iterations",
            "3",
            "--json",
            "--method",
            method,
        ])
        .arg("--out")
        .arg(sol)
        .output()
        .unwrap()
}

/// The cost of `routes` summed in integers (each edge `EUC_2D`-rounded).
fn integer_cost(inst: &Instance, routes: &[Vec<u32>]) -> u64 {
    let edge = |a: u32, b: u32| inst.dist(a, b) as u64;
    routes
        .iter()
        .map(|r| {
            let inner: u64 = r.windows(2).map(|w| edge(w[0], w[1])).sum();
            edge(0, r[0]) + inner + edge(*r.last().unwrap(), 0)
        })
        .sum()
}

#[test]
fn coordinates_of_1e9_give_exact_costs() {
    let dir = tempfile::tempdir().unwrap();
    let base = nrr_data::read_vrp(&shipped("X-n101-k25.vrp")).unwrap();
    // X coordinates lie in [0, 1000]: scaled by 1e6 and centred, they span ±1e9.
    let coords = base
        .coords()
        .iter()
        .map(|p| Point2::new(p.x * 2e6 - 1e9, p.y * 2e6 - 1e9))
        .collect::<Vec<_>>();
    assert!(coords.iter().any(|p| p.x.abs().max(p.y.abs()) >= 9e8));
    let inst = Instance::new(
        "far",
        coords,
        base.demands().to_vec(),
        base.capacity(),
        Metric::RoundedEuclidean,
    )
    .unwrap();
    let (vrp, sol) = (dir.path().join("far.vrp"), dir.path().join("far.sol"));
    nrr_data::write_vrp(&vrp, &inst, "coordinates up to 1e9").unwrap();
    let inst = nrr_data::read_vrp(&vrp).unwrap();
    for method in ["savings", "nrr-heuristic"] {
        let s = json(&solve(&vrp, &sol, method));
        let written = nrr_data::read_sol(&sol).unwrap();
        written.solution.validate(&inst).unwrap();
        let exact = integer_cost(&inst, written.solution.routes());
        assert!(exact > u64::from(u32::MAX), "{exact}");
        assert_eq!(s["cost"].as_f64(), Some(exact as f64), "{method}");
        assert_eq!(s["cost"].as_f64().unwrap() as u64, exact, "{method}");
    }
}

#[test]
fn demands_adding_up_to_u32_max_are_solved_and_one_more_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let base = nrr_data::read_vrp(&shipped("A-n32-k5.vrp")).unwrap();
    let n = base.num_customers() as u32;
    let capacity = u32::MAX;
    // Demands of about capacity / 3, the last one making the sum exactly u32::MAX.
    let each = u32::MAX / n;
    let mut demands = vec![0];
    demands.extend(std::iter::repeat_n(each, n as usize - 1));
    demands.push(u32::MAX - each * (n - 1));
    let inst = Instance::new(
        "heavy",
        base.coords().to_vec(),
        demands.clone(),
        capacity,
        Metric::RoundedEuclidean,
    )
    .unwrap();
    assert_eq!(inst.total_demand(), u64::from(u32::MAX));
    let (vrp, sol) = (dir.path().join("heavy.vrp"), dir.path().join("heavy.sol"));
    nrr_data::write_vrp(&vrp, &inst, "demands summing to u32::MAX").unwrap();
    for method in ["savings", "sweep", "nrr-heuristic", "nrr"] {
        json(&solve(&vrp, &sol, method));
        let written = nrr_data::read_sol(&sol).unwrap();
        written.solution.validate(&inst).unwrap();
    }

    // One unit more: the DEMAND_SECTION line of the last customer is named.
    let text = std::fs::read_to_string(&vrp).unwrap();
    let last = format!("{} {}", n + 1, demands[n as usize]);
    let bumped = format!("{} {}", n + 1, demands[n as usize] + 1);
    assert!(text.contains(&last));
    let over = dir.path().join("over.vrp");
    std::fs::write(&over, text.replace(&last, &bumped)).unwrap();
    let line = text.lines().position(|l| l == last).unwrap() + 1;
    let out_sol = dir.path().join("over.sol");
    let out = solve(&over, &out_sol, "nrr-heuristic");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("over.vrp:{line}: DEMAND_SECTION")) && err.contains("u32"),
        "{err}"
    );
    assert!(!out_sol.exists());
}
