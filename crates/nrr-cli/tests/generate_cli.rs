//! `nrr generate` end to end: runs the built binary into temporary directories.

use std::path::Path;
use std::process::{Command, Output};

fn nrr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nrr"))
        .args(args)
        .output()
        .expect("the nrr binary runs")
}

fn generate(dir: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["generate", "--out", dir.to_str().unwrap()];
    args.extend_from_slice(extra);
    nrr(&args)
}

fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn writes_the_requested_files() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("new/sub"); // created on demand
    let out = generate(
        &dir,
        &[
            "--dist", "mixed", "--n", "50", "--count", "3", "--seed", "333",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(
        listing(&dir),
        [
            "mixed_n50_s333_000.vrp",
            "mixed_n50_s333_001.vrp",
            "mixed_n50_s333_002.vrp"
        ]
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.contains("3 mixed instances"), "{stdout}");
    let inst = nrr_data::read_vrp(&dir.join("mixed_n50_s333_001.vrp")).unwrap();
    assert_eq!(inst.name(), "mixed_n50_s333_001");
    assert_eq!(inst.num_customers(), 50);
    assert_eq!(inst.capacity(), 50);
    // The file holds exactly what the library generates for that index.
    let config = nrr_data::GeneratorConfig::new(nrr_data::Distribution::Mixed, 50, 333);
    assert_eq!(inst, nrr_data::generate(&config, 1).unwrap().instance);

    let out = generate(&dir, &["--dist", "uniform", "--n", "20"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let inst = nrr_data::read_vrp(&dir.join("uniform_n20_s0_000.vrp")).unwrap();
    assert_eq!(inst.capacity(), 30);
    assert_eq!(listing(&dir).len(), 4);
}

#[test]
fn same_seed_gives_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    let args = ["--n", "100", "--count", "2", "--seed", "9"];
    assert!(generate(&a, &args).status.success());
    assert!(generate(&b, &args).status.success());
    let other = ["--n", "100", "--count", "2", "--seed", "10"];
    assert!(generate(&c, &other).status.success());
    for i in 0..2 {
        let read = |d: &Path, seed: u32| {
            std::fs::read(d.join(format!("mixed_n100_s{seed}_00{i}.vrp"))).unwrap()
        };
        assert_eq!(read(&a, 9), read(&b, 9));
        assert_ne!(read(&a, 9)[200..], read(&c, 10)[200..]);
    }
}

#[test]
fn bad_arguments_fail_cleanly() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("out");
    let cases: [(&[&str], &str); 4] = [
        (&["--n", "0"], "--n must be at least 1"),
        (&["--n", "10", "--count", "0"], "--count must be at least 1"),
        (&["--n", "10", "--dist", "gaussian"], "possible values"),
        (&["--n", "-3"], "--n"),
    ];
    for (args, message) in cases {
        let out = generate(&dir, args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = stderr(&out);
        assert!(err.contains(message), "{args:?}: {err}");
        assert!(!dir.exists(), "{args:?} created the output directory");
    }
    // An output "directory" that is a file: an error naming it, nothing written.
    let file = tmp.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    let out = generate(&file.join("sub"), &["--n", "10"]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("cannot create the output directory"),
        "{}",
        stderr(&out)
    );
    assert_eq!(listing(tmp.path()), ["plain"]);
    // Missing required arguments.
    assert!(!nrr(&["generate", "--n", "5"]).status.success());
}

#[test]
fn a_failed_write_removes_the_files_of_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Index 2's file name is taken by a directory, so writing it fails after 0 and 1 are done.
    std::fs::create_dir(dir.join("mixed_n10_s0_002.vrp")).unwrap();
    // A file that existed before the run is left in place.
    std::fs::write(dir.join("mixed_n10_s0_000.vrp"), "old").unwrap();
    let out = generate(dir, &["--n", "10", "--count", "4"]);
    assert!(!out.status.success());
    let err = stderr(&out);
    assert!(
        err.contains("cannot write") && err.contains("mixed_n10_s0_002.vrp"),
        "{err}"
    );
    assert_eq!(
        listing(dir),
        ["mixed_n10_s0_000.vrp", "mixed_n10_s0_002.vrp"],
        "instance 1 was removed, nothing after 2 was written, no temporary file is left"
    );
}

#[cfg(unix)]
#[test]
fn unwritable_directory_leaves_no_partial_files() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("ro");
    std::fs::create_dir(&dir).unwrap();
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    // Root ignores permissions; the check is meaningful only when the directory is read-only.
    if std::fs::write(dir.join("probe"), "x").is_ok() {
        std::fs::remove_file(dir.join("probe")).unwrap();
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
        return;
    }
    let out = generate(&dir, &["--n", "10", "--count", "3"]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("cannot write"), "{}", stderr(&out));
    assert!(listing(&dir).is_empty());
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
}
