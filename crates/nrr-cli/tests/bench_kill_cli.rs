//! `nrr bench` stopped the hard ways: `SIGKILL` between two runs and in the middle of writing a
//! record, and `SIGTERM` during a run. The next invocation resumes with every run recorded
//! exactly once.

mod common;

use common::{nrr, read_json, send_signal, shipped};
use std::collections::HashSet;
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `nrr bench` on A-n32-k5 with `nrr-heuristic`, the given seeds and budget.
fn bench(out: &Path, seeds: &str, budget: &str) -> Command {
    let mut c = nrr();
    c.arg("bench")
        .arg("--instances")
        .arg(shipped("A-n32-k5.vrp"))
        .args(["--methods", "nrr-heuristic", "--seeds", seeds])
        .args(["--budget", budget, "--out"])
        .arg(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn ok(output: &Output) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{:?}: {stderr}", output.status);
    stderr
}

/// The well-formed records of runs.jsonl (a line cut short is skipped, as `nrr bench` does).
fn records(out: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(out.join("runs.jsonl"))
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect()
}

fn seeds_once(records: &[serde_json::Value], want: &[u64]) {
    let seeds: Vec<u64> = records
        .iter()
        .map(|r| r["seed"].as_u64().unwrap())
        .collect();
    let unique: HashSet<u64> = seeds.iter().copied().collect();
    assert_eq!(seeds.len(), unique.len(), "a run recorded twice: {seeds:?}");
    assert_eq!(unique, want.iter().copied().collect(), "{seeds:?}");
}

fn wait_for_records(out: &Path, child: &mut Child, at_least: usize) {
    let deadline = Instant::now() + Duration::from_secs(120);
    while records(out).len() < at_least {
        assert!(child.try_wait().unwrap().is_none(), "bench ended early");
        assert!(Instant::now() < deadline, "no record after 120 s");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn sigkill_between_runs_then_resume_records_each_run_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let mut child = bench(&out, "1,2,3,4", "1").spawn().unwrap();
    wait_for_records(&out, &mut child, 1);
    send_signal(&child, "KILL");
    child.wait().unwrap();
    let before = records(&out);
    assert!((1..4).contains(&before.len()), "{}", before.len());

    let resumed = bench(&out, "1,2,3,4", "1").output().unwrap();
    let stderr = ok(&resumed);
    assert!(
        stderr.contains(&format!("{} already in", before.len())),
        "{stderr}"
    );
    let after = records(&out);
    seeds_once(&after, &[1, 2, 3, 4]);
    assert_eq!(
        after[..before.len()],
        before[..],
        "old records kept as they were"
    );
}

#[test]
fn a_record_cut_short_by_a_kill_is_redone_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    ok(&bench(&out, "1,2", "1").output().unwrap());
    let runs = out.join("runs.jsonl");
    let text = std::fs::read_to_string(&runs).unwrap();
    let first_line = text.lines().next().unwrap().len() + 1;
    let second_line = text.len() - first_line;
    // A kill in the middle of appending the second record leaves half a line.
    std::fs::write(&runs, &text[..first_line + second_line / 2]).unwrap();

    let resumed = bench(&out, "1,2", "1").output().unwrap();
    let stderr = ok(&resumed);
    assert!(stderr.contains("skipped 1 unreadable line"), "{stderr}");
    assert!(stderr.contains("1 already in"), "{stderr}");
    seeds_once(&records(&out), &[1, 2]);
    let summary: serde_json::Value = read_json(&out.join("summary.json"));
    assert_eq!(summary["runs"], 2);

    // A record appended twice (two benchmarks on one folder) counts once.
    let text = std::fs::read_to_string(&runs).unwrap();
    let last = text.lines().last().unwrap().to_string();
    std::fs::write(&runs, format!("{text}{last}\n")).unwrap();
    let again = bench(&out, "1,2", "1").output().unwrap();
    let stderr = ok(&again);
    assert!(stderr.contains(", 0 to run"), "{stderr}");
    assert!(
        stderr.contains("1 record(s) of") && stderr.contains("repeat a run"),
        "{stderr}"
    );
    let summary: serde_json::Value = read_json(&out.join("summary.json"));
    assert_eq!(summary["runs"], 2);
}

#[test]
fn sigterm_stops_the_run_in_flight_and_records_nothing_for_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let child = bench(&out, "1", "60").spawn().unwrap();
    // Past the savings reference run, into the 60 s run.
    let deadline = Instant::now() + Duration::from_secs(60);
    while !out.join("savings.jsonl").exists() {
        assert!(Instant::now() < deadline, "no savings reference after 60 s");
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(500));
    let start = Instant::now();
    send_signal(&child, "TERM");
    let output = child.wait_with_output().unwrap();
    // The child run is told to stop too; without that the bench would wait for its minute.
    assert!(
        start.elapsed() < Duration::from_secs(30),
        "{:?}",
        start.elapsed()
    );
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("interrupted with 1 runs not done"),
        "{stderr}"
    );
    assert!(records(&out).is_empty());
}
