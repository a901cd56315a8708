//! The summary of one `nrr solve` run: what `nrr solve --json` prints and `nrr bench` reads
//! back, one type for both sides, with the build and machine the run was made on.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

/// Hex digits of [`config_hash`] (64 bits of SHA-256).
pub const CONFIG_HASH_DIGITS: usize = 16;

/// What made a run: the build of the binary, the machine and the configuration (by its
/// hash). `nrr solve --json` reports it and every [`crate::RunRecord`] keeps it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// The version of the `nrr` binary (its crate version).
    pub version: String,
    /// The git commit the binary was built from (`git rev-parse HEAD` at build time), with
    /// `-dirty` appended when tracked files under `crates/`, `Cargo.toml` or `Cargo.lock`
    /// differed from it, or `unknown` for a build outside a git checkout or without git.
    pub commit: String,
    /// Threads of the rayon pool the run used.
    pub threads: usize,
    /// The CPU model ([`cpu_model`]).
    pub cpu: String,
    /// [`config_hash`] of the effective configuration's canonical TOML.
    pub config_hash: String,
}

/// The machine-readable summary of one run (`nrr solve --json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Instance name (the `NAME` of the `.vrp`).
    pub instance: String,
    /// Number of customers.
    pub customers: usize,
    /// The method's label: the preset's name, or the stem of the `--config` file.
    pub method: String,
    /// Seed of the run.
    pub seed: u64,
    /// Final cost, recomputed from the routes.
    pub cost: f64,
    /// Number of routes of the final solution.
    pub routes: usize,
    /// Cost of the initial solution.
    pub initial_cost: f64,
    /// Iterations of the ruin-recreate loop (0 for construction methods).
    pub iterations: u64,
    /// Seconds of the engine run.
    pub seconds: f64,
    /// `iterations / seconds`.
    pub iterations_per_second: f64,
    /// Best known cost, when a `bks.csv` or `.sol` beside the instance has it.
    pub bks: Option<f64>,
    /// Gap to the BKS in percent.
    pub gap_percent: Option<f64>,
    /// Whether a stop signal (Ctrl-C, `SIGTERM`) ended the run early.
    pub interrupted: bool,
    /// Seconds the engine spent scoring SGs (included in `seconds`).
    pub score_seconds: f64,
    /// The `.sol` file written (`--out`), if any.
    pub solution_file: Option<PathBuf>,
    /// Seconds from the start of the command to the start of the engine (reading the file,
    /// neighbour lists, loading a model).
    pub setup_seconds: f64,
    /// Peak resident memory of the process in KiB (`VmHWM`, Linux only).
    pub peak_rss_kib: Option<u64>,
    /// The build, machine and configuration hash of the run.
    #[serde(flatten)]
    pub provenance: Provenance,
    /// The effective configuration (after `--set` and the shorthand flags), as JSON.
    pub config: serde_json::Value,
}

/// The first [`CONFIG_HASH_DIGITS`] hex digits of the SHA-256 of `canonical`, the
/// configuration as `SolverConfig::to_toml` writes it: equal configurations hash equal
/// however they were given (preset, file, `--set`).
pub fn config_hash(canonical: &str) -> String {
    let digest = Sha256::digest(canonical.as_bytes());
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    hex[..CONFIG_HASH_DIGITS].to_string()
}

/// The CPU model of this machine: the first `model name` of `/proc/cpuinfo` (Linux), or
/// `unknown` where there is none.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|text| model_name(&text))
        .unwrap_or_else(|| "unknown".to_string())
}

/// The value of the first `model name : VALUE` line of a `/proc/cpuinfo` text.
fn model_name(cpuinfo: &str) -> Option<String> {
    cpuinfo.lines().find_map(|line| {
        let (key, value) = line.split_once(':')?;
        let value = value.trim();
        (key.trim() == "model name" && !value.is_empty()).then(|| value.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_is_short_hex_and_tells_texts_apart() {
        let a = config_hash("[init.construction]\nkind = \"savings\"\n");
        assert_eq!(a.len(), CONFIG_HASH_DIGITS);
        assert!(a.chars().all(|c| c.is_ascii_hexdigit()), "{a}");
        assert_eq!(a, config_hash("[init.construction]\nkind = \"savings\"\n"));
        assert_ne!(a, config_hash("[init.construction]\nkind = \"sweep\"\n"));
        // SHA-256 of the empty string.
        assert_eq!(config_hash(""), "e3b0c44298fc1c14");
    }

    #[test]
    fn the_model_name_of_a_cpuinfo() {
        let text = "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R) \
                    CPU @ 2.20GHz\n\nprocessor\t: 1\nmodel name\t: other\n";
        assert_eq!(
            model_name(text).as_deref(),
            Some("Intel(R) Xeon(R) CPU @ 2.20GHz")
        );
        assert_eq!(model_name("processor : 0\nmodel name :\n"), None);
        assert_eq!(model_name(""), None);
    }

    #[test]
    fn a_summary_round_trips_flat() {
        let summary = RunSummary {
            instance: "A-n32-k5".into(),
            customers: 31,
            method: "mine".into(),
            seed: 2,
            cost: 784.0,
            routes: 5,
            initial_cost: 800.0,
            iterations: 3,
            seconds: 0.5,
            iterations_per_second: 6.0,
            bks: Some(784.0),
            gap_percent: Some(0.0),
            interrupted: false,
            score_seconds: 0.0,
            solution_file: Some("a.sol".into()),
            setup_seconds: 0.01,
            peak_rss_kib: Some(1024),
            provenance: Provenance {
                version: "0.1.0".into(),
                commit: "unknown".into(),
                threads: 2,
                cpu: "unknown".into(),
                config_hash: config_hash("x"),
            },
            config: serde_json::json!({"init": {}}),
        };
        let json = serde_json::to_value(&summary).unwrap();
        assert_eq!(
            json["threads"], 2,
            "the provenance fields are top-level: {json}"
        );
        assert_eq!(json["config_hash"], summary.provenance.config_hash);
        let back: RunSummary = serde_json::from_value(json).unwrap();
        assert_eq!(back, summary);
    }
}
