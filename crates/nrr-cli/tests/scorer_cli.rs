//! `nrr solve --scorer` on every loop method and `nrr sg-data` end to end.

mod common;

use common::{json, nrr, shipped};
use std::process::Output;

fn solve(args: &[&str]) -> Output {
    let vrp = shipped("X-n101-k25.vrp");
    nrr()
        .args(["solve", vrp.to_str().unwrap(), "--time", "60", "--json"])
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn every_scorer_runs_on_every_loop_method_and_is_reproducible() {
    for method in ["rr", "nrr-heuristic", "nrr"] {
        for scorer in ["random", "potential", "nsf"] {
            let args = [
                "--method",
                method,
                "--scorer",
                scorer,
                "--iterations",
                "2",
                "--seed",
                "3",
            ];
            let a = json(&solve(&args));
            assert_eq!(a["iterations"], 2, "{method} {scorer}");
            assert!(a["cost"].as_f64().unwrap() <= a["initial_cost"].as_f64().unwrap());
            assert!(a["score_seconds"].as_f64().unwrap() >= 0.0);
            if method == "nrr-heuristic" {
                let b = json(&solve(&args));
                assert_eq!(a["cost"], b["cost"], "{method} {scorer}");
            }
        }
    }
}

#[test]
fn scorer_flags_that_do_not_apply_are_errors() {
    let cases: [(&[&str], &str); 5] = [
        (&["--method", "savings", "--scorer", "nsf"], "loop methods"),
        (
            &["--scorer", "potential", "--nsf-model", "x"],
            "nsf and delegate scorer only",
        ),
        (&["--nsf-model", "x"], "nsf and delegate scorer only"),
        (&["--nsf-exploration", "1"], "nsf and delegate scorer only"),
        (&["--scorer", "best"], "unknown variant `best`"),
    ];
    for (args, want) in cases {
        let out = solve(args);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let out = solve(&["--scorer", "nsf", "--nsf-model", "/nonexistent/nsf-x"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/nsf-x.json"), "{err}");
}

#[test]
fn sg_data_labels_every_candidate_and_skips_finished_instances() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = shipped("X-n101-k25.vrp");
    let run = || {
        nrr()
            .args(["sg-data", "--instances", vrp.to_str().unwrap()])
            .args(["--iterations", "4", "--every", "2", "--max-groups", "5"])
            .args(["--out", dir.path().to_str().unwrap()])
            .output()
            .unwrap()
    };
    let out = run();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // Iterations 0 and 2 are labelled.
    assert!(err.contains("in 2 labelled iterations"), "{err}");
    let file = dir.path().join("X-n101-k25.npz");
    let bytes = std::fs::read(&file).unwrap();
    assert_eq!(&bytes[..2], b"PK", "an npz is a zip archive");
    let names = String::from_utf8_lossy(&bytes);
    for array in [
        "node_feat.npy",
        "knn.npy",
        "sg_feat.npy",
        "gain.npy",
        "offsets.npy",
    ] {
        assert!(names.contains(array), "{array} missing");
    }
    let out = run();
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("exists, skipped"));
    assert_eq!(std::fs::read(&file).unwrap(), bytes);

    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[init.construction]\nkind = \"savings\"\nlamda = 2.0\n",
    )
    .unwrap();
    for (flags, message) in [
        (
            &["--nsf-model", "nsf-sisr"][..],
            "nsf and delegate scorer only",
        ),
        (&["--model", "pomo-n50"][..], "pomo recreate only"),
        (
            &["--method", "rr", "--backend", "tract"][..],
            "apply to the learned parts (POMO, NSF, the delegate) only, which rr",
        ),
        (
            &["--method", "nrr", "--model", "/nonexistent/pomo-x"][..],
            "/nonexistent/pomo-x.json",
        ),
        (&["--method", "savings"][..], "savings only constructs"),
        (
            &["--method", "rr"][..],
            "sisr or pomo recreate only, not with best-insertion (rr)",
        ),
        (
            &["--set", "search.selector.maxx=3"][..],
            "search.selector.maxx",
        ),
        (&["--config", bad.to_str().unwrap()][..], "bad.toml"),
    ] {
        let out = nrr()
            .args(["sg-data", "--instances", vrp.to_str().unwrap()])
            .args(flags)
            .args(["--out", dir.path().join("errors").to_str().unwrap()])
            .output()
            .unwrap();
        assert!(!out.status.success(), "{flags:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(message), "{flags:?}: {err}");
    }
    assert!(!dir.path().join("errors/X-n101-k25.npz").exists());
}

/// Reads `arrays` of the `.npz` of `stem` in `dir`.
fn npz_arrays<T: ndarray_npy::ReadableElement + Clone>(
    dir: &std::path::Path,
    stem: &str,
    arrays: &[&str],
) -> Vec<Vec<T>> {
    let file = std::fs::File::open(dir.join(format!("{stem}.npz"))).unwrap();
    let mut npz = ndarray_npy::NpzReader::new(file).unwrap();
    arrays
        .iter()
        .map(|name| {
            let a: ndarray::Array1<T> = npz.by_name(&format!("{name}.npy")).unwrap();
            a.to_vec()
        })
        .collect()
}

#[test]
fn sg_data_labels_pomo_recreations_in_an_nrr_run() {
    let dir = tempfile::tempdir().unwrap();
    let vrp = shipped("X-n101-k25.vrp");
    let out = nrr()
        .args(["sg-data", "--instances", vrp.to_str().unwrap()])
        .args(["--method", "nrr", "--model", "pomo-n50"])
        .args(["--iterations", "3", "--every", "1", "--max-groups", "2"])
        .args(["--out", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("in 2 labelled iterations"), "{err}");
    let [meta] = &npz_arrays::<i64>(dir.path(), "X-n101-k25", &["meta"])[..] else {
        unreachable!()
    };
    // n, capacity, seed, scorer (nrr's own: potential), recreate (POMO)
    assert_eq!(meta, &[100, 206, 1, 1, 1]);
    let floats = npz_arrays::<f64>(dir.path(), "X-n101-k25", &["gain", "sg_cost"]);
    assert!(!floats[0].is_empty());
    for (gain, cost) in floats[0].iter().zip(&floats[1]) {
        assert!(
            (0.0..=*cost).contains(gain),
            "gain {gain} of an SG costing {cost}"
        );
    }
}

#[test]
fn sg_data_records_the_scores_of_the_runs_scorer() {
    let vrp = shipped("X-n101-k25.vrp");
    let inner_scores = |flags: &[&str], scorer_code: i64| {
        let dir = tempfile::tempdir().unwrap();
        let out = nrr()
            .args(["sg-data", "--instances", vrp.to_str().unwrap()])
            .args(flags)
            .args(["--iterations", "3", "--every", "2", "--max-groups", "5"])
            .args(["--out", dir.path().to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{flags:?}: {err}");
        let meta = npz_arrays::<i64>(dir.path(), "X-n101-k25", &["meta"]).remove(0);
        // n, capacity, seed, scorer code, recreate code (SISR)
        assert_eq!(meta, [100, 206, 1, scorer_code, 0], "{flags:?}");
        npz_arrays::<f64>(dir.path(), "X-n101-k25", &["inner_score"]).remove(0)
    };
    // nrr-heuristic's own scorer is by-count (code 3): random on X-n101's few SGs.
    let random = inner_scores(&["--method", "nrr-heuristic"], 3);
    assert_eq!(inner_scores(&["--scorer", "random"], 0), random);
    let potential = inner_scores(&["--scorer", "potential"], 1);
    let nsf = inner_scores(&["--scorer", "nsf"], 2);
    assert!(!random.is_empty());
    assert!(random.iter().all(|s| (0.0..1.0).contains(s)), "{random:?}");
    assert_ne!(random, potential);
    assert_ne!(random, nsf);
    assert_ne!(potential, nsf);
}
