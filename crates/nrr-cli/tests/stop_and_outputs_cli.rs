//! `nrr solve` under the signals schedulers send and with outputs that cannot be written:
//! `SIGTERM` behaves like Ctrl-C, a second signal ends the process at once, an unwritable
//! `--out` or `--trajectory` fails before the search, a full disk leaves no truncated file.

mod common;

use common::{generate_mixed, nrr, send_signal, shipped, stderr};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn_solve(vrp: &Path, extra: &[&str]) -> Child {
    nrr()
        .arg("solve")
        .arg(vrp)
        .args(["--time", "120", "--json"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn sigterm_stops_early_and_still_writes_the_best_solution() {
    let dir = tempfile::tempdir().unwrap();
    let (sol, traj) = (dir.path().join("term.sol"), dir.path().join("term.csv"));
    let vrp = shipped("X-n101-k25.vrp");
    let child = spawn_solve(
        &vrp,
        &[
            "--out",
            sol.to_str().unwrap(),
            "--trajectory",
            traj.to_str().unwrap(),
        ],
    );
    std::thread::sleep(Duration::from_millis(1500));
    let start = Instant::now();
    send_signal(&child, "TERM");
    let out = child.wait_with_output().unwrap();
    assert!(start.elapsed() < Duration::from_secs(30));
    assert!(out.status.success(), "{:?}: {}", out.status, stderr(&out));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["interrupted"], true);
    let inst = nrr_data::read_vrp(&vrp).unwrap();
    let written = nrr_data::read_sol(&sol).unwrap();
    written.solution.validate(&inst).unwrap();
    assert_eq!(written.cost, summary["cost"].as_f64());
    assert!(std::fs::read_to_string(&traj).unwrap().lines().count() >= 2);
}

#[test]
fn a_second_signal_ends_the_process_at_once() {
    // The neighbour lists of a 200,000-customer instance keep the process busy for seconds
    // before its first stop check after reading (the construction checks its stop, the
    // neighbour lists do not yet), so the second signal comes while the first one is pending.
    let dir = tempfile::tempdir().unwrap();
    let vrp = generate_mixed(dir.path(), 200_000);
    let sol = dir.path().join("never.sol");
    let mut child = spawn_solve(&vrp, &["--out", sol.to_str().unwrap()]);
    // Long enough for the handlers to be installed however busy the machine (a signal before
    // that kills the process by default), well inside the neighbour lists.
    std::thread::sleep(Duration::from_millis(1000));
    send_signal(&child, "TERM");
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run ended before the second signal: the test needs a slower start"
    );
    let start = Instant::now();
    send_signal(&child, "INT");
    let out = child.wait_with_output().unwrap();
    assert!(
        start.elapsed() < Duration::from_secs(3),
        "{:?}",
        start.elapsed()
    );
    // 128 + SIGINT: the second signal decides the status.
    assert_eq!(out.status.code(), Some(130), "{}", stderr(&out));
    assert!(out.stdout.is_empty());
    assert!(!sol.exists());
}

#[test]
fn unwritable_outputs_fail_before_the_search_starts() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = shipped("X-n101-k25.vrp");
    let missing = dir.path().join("no-such-folder/best.sol");
    let a_file = dir.path().join("a-file");
    std::fs::write(&a_file, b"").unwrap();
    let under_a_file = a_file.join("t.csv");
    let cases: [(&str, &Path, &str); 3] = [
        ("--out", &missing, "does not exist"),
        ("--out", dir.path(), "folder"),
        ("--trajectory", &under_a_file, "a-file"),
    ];
    for (flag, path, says) in cases {
        let start = Instant::now();
        let out = nrr()
            .arg("solve")
            .arg(&vrp)
            .args(["--time", "60", flag])
            .arg(path)
            .output()
            .unwrap();
        // The budget is a minute; failing fast means long before it.
        assert!(start.elapsed() < Duration::from_secs(20));
        assert!(!out.status.success());
        let text = stderr(&out);
        assert!(text.contains(flag) && text.contains(says), "{flag}: {text}");
    }
    assert!(!missing.exists() && !under_a_file.exists());
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "only a-file: {left:?}");
}

#[cfg(unix)]
#[test]
fn a_full_disk_leaves_the_old_file_and_no_partial_one() {
    // RLIMIT_FSIZE of 1 KiB makes every write past it fail (EFBIG) like a full disk; SIGXFSZ
    // is ignored so that the write reports the error instead of killing the process.
    let dir = tempfile::tempdir().unwrap();
    let sol = dir.path().join("best.sol");
    let traj = dir.path().join("best.csv");
    std::fs::write(&sol, b"old solution\n").unwrap();
    let vrp = generate_mixed(dir.path(), 1000);
    let script = format!(
        "trap '' XFSZ; ulimit -f 1; exec '{}' solve '{}' --method savings --out '{}' --trajectory '{}'",
        env!("CARGO_BIN_EXE_nrr"),
        vrp.display(),
        sol.display(),
        traj.display()
    );
    let out = Command::new("bash").args(["-c", &script]).output().unwrap();
    assert!(!out.status.success(), "a 1000-customer .sol is over 1 KiB");
    let text = stderr(&out);
    assert!(text.contains("best.sol"), "{text}");
    assert_eq!(std::fs::read(&sol).unwrap(), b"old solution\n");
    // The trajectory is written after the solution, so it is not there either.
    assert!(!traj.exists());
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(
        left.len(),
        2,
        "the instance and the old file, no temporary one: {left:?}"
    );
}
