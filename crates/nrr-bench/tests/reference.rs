//! The AUSC against `shared/tools/ausc.py` on a recorded trajectory, and the BKS lookup of
//! benchmark instances.

use nrr_bench::{BenchInstance, ausc, ausc_exact, dataset_name, summarise};
use nrr_core::TrajectoryPoint;
use std::path::{Path, PathBuf};

/// Recorded with `nrr solve data/X-n101-k25.vrp --time 3 --method nrr-heuristic --seed 7
/// --trajectory t.csv` (debug build, 2 cores, 2026-12-14); savings cost of X-n101-k25: 28986.
const TRAJECTORY: &str = "seconds,best_cost
0.007350,28986
0.176872,27775
0.520380,27756
1.556470,27667
2.878517,27642
";

/// `python3 shared/tools/ausc.py t.csv 28986 3 STEP` (Python 3.11.7), printed with `repr`.
const AUSC_PY: [(f64, f64); 3] = [
    (0.5, 0.11982430389592477),
    (0.25, 0.12530317666417845),
    (0.1, 0.12735061231231842),
];

/// The same with STEP = 0.001, close to the exact integral.
const AUSC_PY_FINE: f64 = 0.12829535784251864;

fn points() -> Vec<TrajectoryPoint> {
    nrr_bench::parse_trajectory_csv(TRAJECTORY, Path::new("t.csv")).unwrap()
}

#[test]
fn ausc_matches_the_reference_script() {
    let pts = points();
    for (step, expected) in AUSC_PY {
        let got = ausc(&pts, 28986.0, 3.0, step);
        assert!(
            (got - expected).abs() < 1e-12,
            "step {step}: {got} vs {expected}"
        );
    }
    let exact = ausc_exact(&pts, 28986.0, 3.0);
    assert!(
        (exact - AUSC_PY_FINE).abs() < 1e-4,
        "{exact} vs {AUSC_PY_FINE}"
    );
    // By hand: cap 31884.6 until 0.00735 s, then each cost until the next point.
    let cap = 1.1 * 28986.0;
    let area = 0.00735 * cap
        + (0.176872 - 0.00735) * 28986.0
        + (0.520380 - 0.176872) * 27775.0
        + (1.556470 - 0.520380) * 27756.0
        + (2.878517 - 1.556470) * 27667.0
        + (3.0 - 2.878517) * 27642.0;
    let by_hand = (3.0 * cap - area) / (3.0 * cap);
    assert!((exact - by_hand).abs() < 1e-12, "{exact} vs {by_hand}");
}

fn shared_x(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/cvrplib/X")
        .join(name)
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

#[test]
fn bks_from_a_sol_beside_the_instance_or_from_bks_csv() {
    let inst = BenchInstance::load(&shipped("X-n101-k25.vrp")).unwrap();
    assert_eq!(
        (inst.name.as_str(), inst.dataset.as_str()),
        ("X-n101-k25", "data")
    );
    assert_eq!((inst.n, inst.bks), (100, Some(27591.0)));
    // bks.csv wins over the .sol (72355) for X-n1001-k43.
    let inst = BenchInstance::load(&shared_x("X-n1001-k43.vrp")).unwrap();
    assert_eq!(
        (inst.dataset.as_str(), inst.n, inst.bks),
        ("X", 1000, Some(72346.0))
    );
}

#[test]
fn without_bks_the_gap_is_to_the_best_found() {
    let dir = tempfile::tempdir().unwrap();
    let set = dir.path().join("mine");
    std::fs::create_dir(&set).unwrap();
    let file = set.join("A-n32-k5.vrp");
    std::fs::copy(shipped("A-n32-k5.vrp"), &file).unwrap();
    let inst = BenchInstance::load(&file).unwrap();
    assert_eq!((inst.bks, inst.dataset.as_str()), (None, "mine"));
    assert_eq!(dataset_name(&file), "mine");

    let json = |method: &str, cost: f64| {
        serde_json::from_value(serde_json::json!({
            "instance": "A-n32-k5", "dataset": "mine", "path": file, "n": 31,
            "method": method, "seed": 1, "budget_s": 1.0, "cost": cost, "routes": 5,
            "bks": null, "gap_percent": null, "savings_cost": 842.0, "ausc": 0.0,
            "ausc_exact": 0.0, "time_to_first_s": 0.001, "setup_s": 0.0, "solve_s": 1.0,
            "wall_s": 1.0, "cpu_s": 1.0, "iterations": 3, "peak_rss_kib": 1000,
            "trajectory": [],
        }))
        .unwrap()
    };
    let records = [json("savings", 842.0), json("rr", 800.0)];
    let s = summarise(&records, &[]);
    assert_eq!(s.instances[0].reference, 800.0);
    assert!(!s.instances[0].reference_is_bks);
    let savings = s.groups.iter().find(|g| g.method == "savings").unwrap();
    assert!((savings.gap_percent.mean - 5.25).abs() < 1e-12);
    assert!(savings.gap_to_best_found);
    // A record without `maxrss_kib` (older files) still reads.
    assert_eq!(records[0].maxrss_kib, None);
}
