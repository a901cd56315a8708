//! Embeds the git commit the binary is built from as `NRR_COMMIT` (`git rev-parse HEAD`;
//! `unknown` outside a git checkout or without git), with `-dirty` appended when a tracked file
//! the binary is built from ([`BUILT_FROM`]) differs from that commit. Cargo reruns this
//! script when the checked-out commit changes (`HEAD`, the branch it names or `packed-refs`)
//! and when anything under those paths does.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The paths of the workspace (from its root) the binary is built from: a change to a tracked
/// file under them makes the build `-dirty`.
const BUILT_FROM: [&str; 3] = ["crates", "Cargo.toml", "Cargo.lock"];

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let workspace = manifest.join("../..");
    if let Some(git_dir) = find_git_dir(&manifest) {
        for path in watched(&git_dir) {
            println!("cargo:rerun-if-changed={}", path.display());
        }
        for path in BUILT_FROM {
            println!("cargo:rerun-if-changed={}", workspace.join(path).display());
        }
    }
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(&workspace)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
    };
    let commit = git(&["rev-parse", "HEAD"])
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_hexdigit()));
    let commit = match commit {
        Some(c) => {
            let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
            status.extend(BUILT_FROM);
            let dirty = git(&status).is_none_or(|changes| !changes.trim().is_empty());
            if dirty { format!("{c}-dirty") } else { c }
        }
        None => "unknown".to_string(),
    };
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
