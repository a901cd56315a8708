//! Embeds the git commit the binary is built from as `NRR_COMMIT` (`git rev-parse HEAD`;
//! `unknown` outside a git checkout or without git), and has cargo rerun this script when the
//! checked-out commit changes: when `HEAD`, the branch it names or `packed-refs` changes.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    if let Some(git_dir) = find_git_dir(&manifest) {
        for path in watched(&git_dir) {
            println!("cargo:rerun-if-changed={}", path.display());
        }
    }
    let commit = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(&manifest)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_hexdigit()))
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=NRR_COMMIT={commit}");
}

/// The git directory of the checkout holding `dir`: the nearest `.git` above it, a folder in
/// a plain clone, or in a worktree (or submodule) a file `gitdir: PATH` naming it.
fn find_git_dir(dir: &Path) -> Option<PathBuf> {
    for d in dir.ancestors() {
        let dot = d.join(".git");
        if dot.is_dir() {
            return Some(dot);
        }
        if dot.is_file() {
            let text = fs::read_to_string(&dot).ok()?;
            let path = text.strip_prefix("gitdir:")?.trim();
            // A relative path is relative to the folder of the `.git` file.
            return Some(d.join(path));
        }
    }
    None
}

/// The files whose change means another commit is checked out: `HEAD` of `git_dir`, the
/// branch it names and `packed-refs` (both in the common directory of a worktree, which its
/// `commondir` file names). A branch that is only packed is watched through its folder, where
/// the next commit writes it. Only existing paths are given: cargo reruns a script whose
/// watched path is missing on every build.
fn watched(git_dir: &Path) -> Vec<PathBuf> {
    let common = fs::read_to_string(git_dir.join("commondir"))
        .map(|c| git_dir.join(c.trim()))
        .unwrap_or_else(|_| git_dir.to_path_buf());
    let head = git_dir.join("HEAD");
    let mut paths = vec![head.clone(), common.join("packed-refs")];
    if let Ok(text) = fs::read_to_string(&head)
        && let Some(branch) = text.strip_prefix("ref:")
    {
        let branch = common.join(branch.trim());
        match (branch.exists(), branch.parent()) {
            (true, _) => paths.push(branch),
            (false, Some(folder)) => paths.push(folder.to_path_buf()),
            (false, None) => {}
        }
    }
    paths.retain(|p| p.exists());
    paths
}
