//! `nrr config` and `nrr solve --config / --set`: a preset written out and read back runs the
//! same solver, and flags that do not apply to the configuration are errors.

mod common;
use common::{json, nrr, shipped, stderr};
use std::path::Path;
use std::process::Output;

fn show(preset: &str, set: &[&str]) -> String {
    let mut c = nrr();
    c.args(["config", "show", preset]);
    for s in set {
        c.args(["--set", s]);
    }
    let output = c.output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    String::from_utf8(output.stdout).unwrap()
}

fn solve(args: &[&str], out: &Path) -> Output {
    nrr()
        .arg("solve")
        .arg(shipped("X-n101-k25.vrp"))
        .args([
            "--iterations",
            "25",
            "--time",
            "600",
            "--seed",
            "4",
            "--json",
        ])
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn a_preset_written_out_and_read_back_gives_the_identical_solution() {
    let dir = tempfile::tempdir().unwrap();
    for (preset, set) in [
        ("nrr-heuristic", &[][..]),
        (
            "rr",
            &[
                "search.selector.count=4",
                "search.acceptance.kind=threshold",
            ][..],
        ),
        ("sweep", &[][..]),
    ] {
        let file = dir.path().join(format!("{preset}.toml"));
        std::fs::write(&file, show(preset, set)).unwrap();
        let (a, b) = (dir.path().join("a.sol"), dir.path().join("b.sol"));
        let mut direct = vec!["--method", preset];
        for s in set {
            direct.extend(["--set", s]);
        }
        let from_preset = json(&solve(&direct, &a));
        let from_file = json(&solve(&["--config", file.to_str().unwrap()], &b));
        assert_eq!(from_preset["cost"], from_file["cost"], "{preset}");
        assert_eq!(
            std::fs::read(&a).unwrap(),
            std::fs::read(&b).unwrap(),
            "{preset}: the same routes"
        );
        // A file's runs are labelled with its stem.
        assert_eq!(from_file["method"], preset);
        // The effective configuration is in the summary, the same from both ways in, and so
        // is its hash.
        assert_eq!(from_preset["config"], from_file["config"], "{preset}");
        assert_eq!(
            from_preset["config_hash"], from_file["config_hash"],
            "{preset}"
        );
        let toml: toml::Value = toml::from_str(&show(preset, set)).unwrap();
        assert_eq!(
            serde_json::to_value(&toml).unwrap(),
            from_file["config"],
            "{preset}"
        );
    }
    // A changed key changes the run.
    let changed = json(&solve(
        &[
            "--method",
            "nrr-heuristic",
            "--set",
            "search.selector.max=1",
        ],
        &dir.path().join("c.sol"),
    ));
    assert_eq!(changed["config"]["search"]["selector"]["max"], 1);
}

#[test]
fn the_summary_names_the_build_the_machine_and_the_configuration() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str], threads: &str| {
        let mut c = nrr();
        c.arg("solve")
            .arg(shipped("A-n32-k5.vrp"))
            .args(["--iterations", "2", "--json"])
            .args(args)
            .env("RAYON_NUM_THREADS", threads);
        json(&c.output().unwrap())
    };
    let rr = run(&["--method", "rr"], "3");
    assert_eq!(rr["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(rr["threads"], 3, "the rayon pool of the run");
    assert_eq!(run(&["--method", "rr"], "1")["threads"], 1);
    let commit = rr["commit"].as_str().unwrap();
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    match git(&["rev-parse", "HEAD"]) {
        // Built in this checkout: the commit it was built from, which is the one checked out,
        // marked `-dirty` where the sources it is built from differ from it.
        Some(head) => {
            let status = ["status", "--porcelain", "--untracked-files=no", "--"];
            let changes = git(&[&status[..], &["crates", "Cargo.toml", "Cargo.lock"]].concat());
            let dirty = changes.is_none_or(|c| !c.is_empty());
            let expected = if dirty { format!("{head}-dirty") } else { head };
            assert_eq!(commit, expected);
        }
        None => assert_eq!(commit, "unknown"),
    }
    let cpu = rr["cpu"].as_str().unwrap();
    let model = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|t| {
        t.lines()
            .find(|l| l.starts_with("model name"))
            .and_then(|l| l.split_once(':'))
            .map(|(_, v)| v.trim().to_string())
    });
    assert_eq!(cpu, model.as_deref().unwrap_or("unknown"));

    let hash = |summary: &serde_json::Value| summary["config_hash"].as_str().unwrap().to_string();
    let rr_hash = hash(&rr);
    assert_eq!(rr_hash.len(), 16);
    assert!(rr_hash.chars().all(|c| c.is_ascii_hexdigit()), "{rr_hash}");
    // The same configuration, however given, hashes the same; another one differently.
    assert_eq!(hash(&run(&["--method", "rr", "--seed", "9"], "2")), rr_hash);
    let file = dir.path().join("mine.toml");
    std::fs::write(&file, show("rr", &[])).unwrap();
    let from_file = run(&["--config", file.to_str().unwrap()], "2");
    assert_eq!(hash(&from_file), rr_hash);
    assert_eq!(from_file["method"], "mine");
    let changed = run(&["--method", "rr", "--set", "search.selector.count=4"], "2");
    assert_ne!(hash(&changed), rr_hash);
    assert_ne!(hash(&run(&["--method", "nrr-heuristic"], "2")), rr_hash);
}

#[test]
fn config_list_and_check() {
    let output = nrr().args(["config", "list"]).output().unwrap();
    let text = String::from_utf8(output.stdout).unwrap();
    for name in ["savings", "sweep", "rr", "nrr-heuristic", "nrr"] {
        assert!(text.lines().any(|l| l.starts_with(name)), "{text}");
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("short.toml");
    std::fs::write(
        &file,
        "[init.construction]\nkind = \"savings\"\n[search.subgraphs]\nkind = \"sweep\"\n\
         [search.scorer]\nkind = \"random\"\n[search.selector]\nkind = \"disjoint\"\n\
         [search.recreate]\nkind = \"sisr\"\n[search.acceptance]\nkind = \"greedy\"\n",
    )
    .unwrap();
    let output = nrr().args(["config", "check"]).arg(&file).output().unwrap();
    assert!(output.status.success(), "{}", stderr(&output));
    let filled = String::from_utf8(output.stdout).unwrap();
    assert!(filled.contains("avg_removed = 10.0"), "{filled}");
}

#[test]
fn bad_configurations_and_flags_that_do_not_apply_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        show("nrr-heuristic", &[]).replace("max = 16", "max = \"all\""),
    )
    .unwrap();
    let typo = dir.path().join("typo.toml");
    std::fs::write(&typo, show("rr", &[]).replace("count = 8", "cuont = 8")).unwrap();
    let out = dir.path().join("x.sol");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--config", bad.to_str().unwrap()],
            "search.selector.max",
        ),
        (
            vec!["--config", typo.to_str().unwrap()],
            "unknown field `cuont`",
        ),
        (
            vec!["--config", "/nonexistent/c.toml"],
            "/nonexistent/c.toml",
        ),
        (
            vec!["--method", "rr", "--config", typo.to_str().unwrap()],
            "cannot be used with",
        ),
        (
            vec!["--method", "nrr-heuristic", "--pomo-starts", "4"],
            "not to sisr",
        ),
        (
            vec!["--method", "rr", "--sg-target", "50"],
            "not to tour-knn",
        ),
        (
            vec!["--method", "sweep", "--scorer", "random"],
            "loop methods only",
        ),
        (
            vec!["--method", "rr", "--backend", "onnxruntime"],
            "learned parts",
        ),
        (
            vec!["--set", "search.recreate.blink_rate=1.5"],
            "[0, 0.999]",
        ),
        (
            vec!["--set", "search.recreate.starts=4"],
            "unknown field `starts`",
        ),
        (vec!["--set", "nonsense"], "expected KEY=VALUE"),
    ];
    for (args, want) in cases {
        let output = solve(&args, &out);
        assert!(!output.status.success(), "{args:?}");
        let err = stderr(&output);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} left a solution behind");
    }
}
