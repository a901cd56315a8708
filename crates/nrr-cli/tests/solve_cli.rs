//! `nrr solve` end to end: outputs, reproducibility, bad input, Ctrl-C.

mod common;

use common::{json, nrr, shipped};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn writes_a_valid_solution_trajectory_and_json_summary() {
    let dir = tempfile::tempdir().unwrap();
    let (sol, traj) = (dir.path().join("x.sol"), dir.path().join("t.csv"));
    let vrp = shipped("X-n101-k25.vrp");
    let out = nrr()
        .args([
            "solve",
            vrp.to_str().unwrap(),
            "--time",
            "20",
            "--iterations",
            "10",
        ])
        .args(["--json", "--out", sol.to_str().unwrap()])
        .args(["--trajectory", traj.to_str().unwrap()])
        .output()
        .unwrap();
    let summary = json(&out);
    assert_eq!(summary["iterations"], 10);
    assert_eq!(summary["bks"], 27591.0);
    assert!(summary["gap_percent"].as_f64().unwrap() >= 0.0);
    let setup = summary["setup_seconds"].as_f64().unwrap();
    assert!((0.0..summary["seconds"].as_f64().unwrap() + 60.0).contains(&setup));
    if cfg!(target_os = "linux") {
        // The instance alone takes more than a few pages; a bogus early read would give ~0.
        assert!(
            summary["peak_rss_kib"].as_u64().unwrap() > 1024,
            "{summary}"
        );
    }

    let inst = nrr_data::read_vrp(&vrp).unwrap();
    let written = nrr_data::read_sol(&sol).unwrap();
    written.solution.validate(&inst).unwrap();
    let cost = written.solution.cost(&inst);
    assert_eq!(Some(cost), written.cost);
    assert_eq!(summary["cost"].as_f64(), Some(cost));

    let csv = std::fs::read_to_string(&traj).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("seconds,best_cost"));
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(last[1], cost);
}

#[test]
fn same_seed_and_iterations_same_solution_file() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = shipped("A-n32-k5.vrp");
    let run = |file: &str| {
        let path = dir.path().join(file);
        let out = nrr()
            .args([
                "solve",
                vrp.to_str().unwrap(),
                "--iterations",
                "15",
                "--seed",
                "4",
            ])
            .args(["--time", "60", "--json", "--out", path.to_str().unwrap()])
            .output()
            .unwrap();
        json(&out);
        std::fs::read(path).unwrap()
    };
    assert_eq!(run("a.sol"), run("b.sol"));
}

#[test]
fn bad_input_is_a_clear_error_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.vrp");
    std::fs::write(
        &bad,
        "NAME : bad\nTYPE : CVRP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nCAPACITY : 10\n\
         NODE_COORD_SECTION\n1 0 0\n2 1 1\n3 2 x\nDEMAND_SECTION\n1 0\n2 1\n3 1\nDEPOT_SECTION\n1\n-1\nEOF\n",
    )
    .unwrap();
    let sol = dir.path().join("out.sol");
    for (args, needle) in [
        (vec![bad.to_str().unwrap()], "bad.vrp:9"),
        (vec!["/nonexistent/x.vrp"], "/nonexistent/x.vrp"),
    ] {
        let out = nrr()
            .arg("solve")
            .args(&args)
            .args(["--out", sol.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(needle), "{stderr}");
        assert!(!sol.exists());
    }
    let vrp = shipped("A-n32-k5.vrp");
    let out = nrr()
        .args(["solve", vrp.to_str().unwrap(), "--time", "0"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--time"));
}

#[test]
fn ctrl_c_stops_early_and_still_writes_the_best_solution() {
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("int.sol");
    let vrp = shipped("X-n101-k25.vrp");
    let child = nrr()
        .args(["solve", vrp.to_str().unwrap(), "--time", "120", "--json"])
        .args(["--out", sol.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let start = Instant::now();
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    assert!(start.elapsed() < Duration::from_secs(30));
    let summary = json(&out);
    assert_eq!(summary["interrupted"], true);
    let inst = nrr_data::read_vrp(&vrp).unwrap();
    nrr_data::read_sol(&sol)
        .unwrap()
        .solution
        .validate(&inst)
        .unwrap();
}
