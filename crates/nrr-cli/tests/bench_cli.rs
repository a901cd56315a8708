//! `nrr bench` and `nrr plot` end to end: a tiny benchmark, its records and summary, a rerun
//! that runs nothing, the three plots, and bad arguments.

mod common;

use common::{nrr, read_json, shipped};
use std::path::Path;
use std::process::Output;

fn ok(output: &Output) {
    assert!(
        output.status.success(),
        "status {:?}\nstdout: {}\nstderr: {}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

fn failure(output: &Output) -> String {
    assert!(!output.status.success(), "expected a failure");
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn bench(out: &Path) -> Output {
    nrr()
        .arg("bench")
        .arg("--instances")
        .arg(shipped("A-n32-k5.vrp"))
        .arg(shipped("X-n101-k25.vrp"))
        .args(["--methods", "savings,nrr-heuristic", "--seeds", "1,2"])
        .args(["--budget", "1", "--out"])
        .arg(out)
        .output()
        .unwrap()
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

#[test]
fn bench_records_summarises_resumes_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let first = bench(&out);
    ok(&first);

    let runs = lines(&out.join("runs.jsonl"));
    assert_eq!(runs.len(), 8, "2 instances × 2 methods × 2 seeds");
    for r in &runs {
        assert_eq!(r["dataset"], "data");
        assert_eq!(r["budget_s"], 1.0);
        let cost = r["cost"].as_f64().unwrap();
        let bks = r["bks"].as_f64().unwrap();
        assert!(cost >= bks);
        assert!(r["gap_percent"].as_f64().unwrap() >= 0.0);
        let ausc = r["ausc"].as_f64().unwrap();
        let savings = r["savings_cost"].as_f64().unwrap();
        assert!(cost <= savings, "{r}");
        assert!(ausc > 0.0 && ausc < 1.0, "{r}");
        assert!(r["time_to_first_s"].as_f64().unwrap() >= 0.0);
        assert!(r["peak_rss_kib"].as_u64().unwrap() > 0);
        let traj = r["trajectory"].as_array().unwrap();
        assert!(!traj.is_empty());
        if r["method"] == "savings" {
            // Constant at the savings cost from (almost) the start: the exact AUSC is just
            // below 1 − 1/1.1; on the paper's 0.5 s grid the first cell ramps down from the
            // cap, which costs a quarter of the area over a 1 s budget.
            assert_eq!(cost, savings);
            let exact = r["ausc_exact"].as_f64().unwrap();
            let full = 1.0 - 1.0 / 1.1;
            assert!(exact > 0.07 && exact <= full + 1e-9, "{exact}");
            assert!((ausc - 0.75 * full).abs() < 1e-9, "{ausc}");
            assert_eq!(r["iterations"], 0);
        } else {
            assert!(r["iterations"].as_u64().unwrap() >= 1);
        }
    }
    let savings = lines(&out.join("savings.jsonl"));
    assert_eq!(savings.len(), 2);

    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("## Table 1: cost and gap"), "{md}");
    assert!(md.contains("## Table 2: AUSC"), "{md}");
    assert!(md.contains("| data | savings | 2 | 2 |"), "{md}");
    assert!(md.contains("| data | nrr-heuristic | 2 | 2 |"), "{md}");
    assert!(
        md.contains("| data | X-n101-k25 | 100 | 1 | 27591 |"),
        "{md}"
    );
    let summary: serde_json::Value = read_json(&out.join("summary.json"));
    assert_eq!(summary["runs"], 8);
    assert_eq!(summary["groups"].as_array().unwrap().len(), 2);
    assert!(String::from_utf8_lossy(&first.stdout).contains("Table 1"));

    // Rerunning runs nothing and leaves the records as they were.
    let before = std::fs::read(out.join("runs.jsonl")).unwrap();
    let again = bench(&out);
    ok(&again);
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("8 already in"),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert!(String::from_utf8_lossy(&again.stderr).contains(", 0 to run"));
    assert_eq!(std::fs::read(out.join("runs.jsonl")).unwrap(), before);
    assert_eq!(lines(&out.join("savings.jsonl")).len(), 2);
    assert!(
        std::fs::read_dir(&out).unwrap().all(|e| !e
            .unwrap()
            .file_name()
            .to_string_lossy()
            .starts_with(".runs-")),
        "the temporary folder is removed"
    );

    // The three plots.
    let svg = |name: &str| dir.path().join(name);
    let plots: [Vec<std::ffi::OsString>; 3] = [
        vec![
            "solution".into(),
            shipped("X-n101-k25.vrp").into(),
            shipped("X-n101-k25.sol").into(),
            "--out".into(),
            svg("routes.svg").into(),
        ],
        vec![
            "trajectories".into(),
            out.clone().into(),
            "--instance".into(),
            "X-n101-k25".into(),
            "--out".into(),
            svg("traj.svg").into(),
        ],
        vec![
            "gaps".into(),
            out.clone().into(),
            "--out".into(),
            svg("gaps.svg").into(),
        ],
    ];
    for args in plots {
        ok(&nrr().arg("plot").args(&args).output().unwrap());
    }
    for name in ["routes.svg", "traj.svg", "gaps.svg"] {
        let text = std::fs::read_to_string(svg(name)).unwrap();
        assert!(text.starts_with("<svg"), "{name}");
        assert!(text.len() > 1000, "{name}: {} bytes", text.len());
    }
    let traj = std::fs::read_to_string(svg("traj.svg")).unwrap();
    assert!(traj.contains("1.1 × savings"));
    assert!(traj.contains("nrr-heuristic (seeds 1, 2)"));
    let gaps = std::fs::read_to_string(svg("gaps.svg")).unwrap();
    assert!(gaps.contains("A-n32-k5") && gaps.contains("X-n101-k25"));
}

#[test]
fn bad_arguments_fail_before_running_anything() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let vrp = shipped("A-n32-k5.vrp");
    let run = |extra: &[&str], instances: &[&Path]| {
        let mut c = nrr();
        c.arg("bench").arg("--instances").args(instances);
        if !extra.contains(&"--budget") {
            c.args(["--budget", "1"]);
        }
        c.args(["--seeds", "1", "--out"]).arg(&out).args(extra);
        c.output().unwrap()
    };
    let err = failure(&run(&["--methods", "savings,bogus"], &[&vrp]));
    assert!(err.contains("unknown method \"bogus\""), "{err}");

    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let err = failure(&run(&[], &[&empty]));
    assert!(err.contains("has no .vrp files"), "{err}");

    let missing = dir.path().join("missing.vrp");
    let err = failure(&run(&[], &[&missing]));
    assert!(
        err.contains("missing.vrp") && err.contains("no such"),
        "{err}"
    );

    let broken = dir.path().join("broken.vrp");
    std::fs::write(&broken, "NAME : broken\nTYPE : CVRP\nDIMENSION : oops\n").unwrap();
    let err = failure(&run(&[], &[&broken]));
    assert!(
        err.contains("reading the instance") && err.contains("broken.vrp"),
        "{err}"
    );

    let err = failure(&run(&["--min-n", "1000"], &[&vrp]));
    assert!(err.contains("no instance left"), "{err}");

    let err = failure(&run(&["--budget", "0"], &[&vrp]));
    assert!(
        err.contains("neither `paper` nor a positive number"),
        "{err}"
    );

    assert!(!out.exists(), "nothing was written");

    // A results folder that cannot be created fails before the savings or any run.
    let a_file = dir.path().join("a-file");
    std::fs::write(&a_file, b"").unwrap();
    let start = std::time::Instant::now();
    let output = nrr()
        .arg("bench")
        .arg("--instances")
        .arg(&vrp)
        .args(["--budget", "60", "--seeds", "1", "--out"])
        .arg(a_file.join("results"))
        .output()
        .unwrap();
    let err = failure(&output);
    assert!(
        err.contains("results folder") && err.contains("a-file"),
        "{err}"
    );
    assert!(start.elapsed() < std::time::Duration::from_secs(30));

    let err = failure(
        &nrr()
            .args(["plot", "gaps"])
            .arg(dir.path())
            .arg("--out")
            .arg(dir.path().join("g.svg"))
            .output()
            .unwrap(),
    );
    assert!(err.contains("summary.json"), "{err}");
}

#[test]
fn runs_with_other_solve_args_are_other_runs() {
    // Regression: the extra solve arguments were left out of the resume key, so a second
    // configuration in the same folder was taken as done.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let run = |extra: &[&str]| {
        let output = nrr()
            .arg("bench")
            .arg("--instances")
            .arg(shipped("A-n32-k5.vrp"))
            .args([
                "--methods",
                "nrr-heuristic",
                "--seeds",
                "1",
                "--budget",
                "1",
            ])
            .arg("--out")
            .arg(&out)
            .arg("--")
            .args(extra)
            .output()
            .unwrap();
        ok(&output);
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    assert!(run(&["--scorer", "random"]).contains("0 already in"));
    let second = run(&["--scorer", "potential"]);
    assert!(
        second.contains("0 already in") && second.contains("1 to run"),
        "{second}"
    );
    assert!(run(&["--scorer", "random"]).contains(", 0 to run"));
    let runs = lines(&out.join("runs.jsonl"));
    let args: Vec<&serde_json::Value> = runs.iter().map(|r| &r["solve_args"]).collect();
    assert_eq!(
        args,
        [
            &serde_json::json!(["--scorer", "random"]),
            &serde_json::json!(["--scorer", "potential"])
        ]
    );
    // Every record carries the effective configuration its run reported.
    let kinds: Vec<&serde_json::Value> = runs
        .iter()
        .map(|r| &r["config"]["search"]["scorer"]["kind"])
        .collect();
    assert_eq!(kinds, ["random", "potential"]);
    // Each invocation's summary counts its own configuration only.
    let summary: serde_json::Value = read_json(&out.join("summary.json"));
    assert_eq!(summary["runs"], 1);
}

#[test]
fn two_shards_cover_the_runs_once_and_include_merges_them() {
    let dir = tempfile::tempdir().unwrap();
    let bench = |extra: &[&str], out: &Path| {
        let output = nrr()
            .arg("bench")
            .arg("--instances")
            .arg(shipped("A-n32-k5.vrp"))
            .arg(shipped("X-n101-k25.vrp"))
            .args(["--methods", "savings,nrr-heuristic", "--seeds", "1"])
            .args(["--budget", "1", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .unwrap();
        ok(&output);
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    let (a, b, all) = (
        dir.path().join("a"),
        dir.path().join("b"),
        dir.path().join("all"),
    );
    assert!(bench(&["--shard", "1/2"], &a).contains("shard 1/2: 2 of the runs"));
    assert!(bench(&["--shard", "2/2"], &b).contains("shard 2/2: 2 of the runs"));
    let key = |r: &serde_json::Value| format!("{} {} {}", r["instance"], r["method"], r["seed"]);
    let mut keys: Vec<String> = lines(&a.join("runs.jsonl"))
        .iter()
        .chain(&lines(&b.join("runs.jsonl")))
        .map(key)
        .collect();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), 4, "disjoint and complete: {keys:?}");

    let merged = bench(
        &["--include", a.to_str().unwrap(), b.to_str().unwrap()],
        &all,
    );
    assert!(
        merged.contains("4 already in") && merged.contains(", 0 to run"),
        "{merged}"
    );
    let summary: serde_json::Value = read_json(&all.join("summary.json"));
    assert_eq!(summary["runs"], 4);
    assert!(
        !all.join("runs.jsonl").exists(),
        "the included folders are only read"
    );

    let err = failure(
        &nrr()
            .args(["bench", "--instances"])
            .arg(shipped("A-n32-k5.vrp"))
            .args(["--shard", "3/2", "--out"])
            .arg(&all)
            .output()
            .unwrap(),
    );
    assert!(err.contains("1 ≤ K ≤ N"), "{err}");
}

/// `nrr config show PRESET --set ...` written to `path`.
fn write_config(path: &Path, preset: &str, set: &[&str]) {
    let mut c = nrr();
    c.args(["config", "show", preset]);
    for s in set {
        c.args(["--set", s]);
    }
    let output = c.output().unwrap();
    ok(&output);
    std::fs::write(path, output.stdout).unwrap();
}

#[test]
fn a_config_file_is_a_method_and_every_run_keeps_a_checked_solution() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let file = dir.path().join("mine.toml");
    write_config(&file, "nrr-heuristic", &["search.selector.max=4"]);
    let vrp = shipped("A-n32-k5.vrp");
    let run = || {
        let output = nrr()
            .arg("bench")
            .arg("--instances")
            .arg(&vrp)
            .arg("--methods")
            .arg(format!("savings,{}", file.display()))
            .args(["--seeds", "1", "--budget", "1", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        ok(&output);
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    run();
    let runs = lines(&out.join("runs.jsonl"));
    let labels: Vec<&serde_json::Value> = runs.iter().map(|r| &r["method"]).collect();
    assert_eq!(
        labels,
        ["savings", "mine"],
        "a file is labelled with its stem"
    );
    assert_eq!(
        runs[1]["config"]["search"]["selector"]["max"], 4,
        "the file ran"
    );
    assert!(runs[1]["iterations"].as_u64().unwrap() >= 1);

    let instance = nrr_data::read_vrp(&vrp).unwrap();
    for r in &runs {
        assert_eq!(r["validated"], true, "{r}");
        let relative = r["solution_file"].as_str().unwrap();
        assert!(relative.starts_with("solutions/"), "{relative}");
        let sol = nrr_data::read_sol(&out.join(relative)).unwrap();
        sol.solution.validate(&instance).unwrap();
        assert_eq!(sol.solution.cost(&instance), r["cost"].as_f64().unwrap());
        assert_eq!(r["version"], env!("CARGO_PKG_VERSION"));
        assert!(r["commit"].as_str().is_some_and(|c| !c.is_empty()), "{r}");
        assert!(r["threads"].as_u64().unwrap() >= 1);
        assert!(r["cpu"].as_str().is_some_and(|c| !c.is_empty()), "{r}");
        assert_eq!(r["config_hash"].as_str().unwrap().len(), 16);
    }
    assert_ne!(runs[0]["solution_file"], runs[1]["solution_file"]);
    assert_ne!(runs[0]["config_hash"], runs[1]["config_hash"]);
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("| data | mine | 1 | 1 |"), "{md}");

    // Resuming: the file's run is found by its label.
    let again = run();
    assert!(
        again.contains("2 already in") && again.contains(", 0 to run"),
        "{again}"
    );
}

#[test]
fn bad_methods_and_solve_arguments_fail_before_any_run_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    let bench = |methods: &str, extra: &[&str]| {
        let output = nrr()
            .arg("bench")
            .arg("--instances")
            .arg(shipped("A-n32-k5.vrp"))
            .args([
                "--methods",
                methods,
                "--seeds",
                "1",
                "--budget",
                "1",
                "--out",
            ])
            .arg(&out)
            .arg("--")
            .args(extra)
            .output()
            .unwrap();
        failure(&output)
    };
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[init.construction]\nkind = \"savings\"\nlamda = 2.0\n",
    )
    .unwrap();
    let err = bench(&format!("savings,{}", bad.display()), &[]);
    assert!(err.contains("bad.toml") && err.contains("lamda"), "{err}");
    let err = bench(&dir.path().join("missing.toml").display().to_string(), &[]);
    assert!(err.contains("missing.toml"), "{err}");

    std::fs::create_dir(dir.path().join("a")).unwrap();
    std::fs::create_dir(dir.path().join("b")).unwrap();
    let (a, b) = (
        dir.path().join("a/mine.toml"),
        dir.path().join("b/mine.toml"),
    );
    write_config(&a, "rr", &[]);
    write_config(&b, "nrr-heuristic", &[]);
    let err = bench(&format!("{},{}", a.display(), b.display()), &[]);
    assert!(err.contains("both labelled mine"), "{err}");

    // The arguments after `--` go through the same checks as `nrr solve`'s.
    let err = bench("nrr-heuristic", &["--set", "search.selector.maxx=3"]);
    assert!(err.contains("search.selector.maxx"), "{err}");
    let err = bench("savings", &["--scorer", "random"]);
    assert!(err.contains("loop methods only"), "{err}");
    let err = bench("nrr-heuristic", &["--method", "rr"]);
    assert!(err.contains("do not go after --"), "{err}");
    let err = bench("nrr-heuristic", &["--out", "x.sol"]);
    assert!(err.contains("--out"), "{err}");
    assert!(!out.exists(), "nothing was run or written");
}
