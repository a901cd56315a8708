//! `nrr-bench`: the paper's evaluation protocol for `nrr`.
//!
//! - [`paper_budget`] / [`Budget`]: the time budget per instance size (60 / 120 / 240 / 480 s);
//! - [`ausc`] and [`ausc_exact`]: the area under the search curve with the 1.1 × savings cap;
//! - [`RunSummary`]: one run as `nrr solve --json` prints it, with its [`Provenance`] (build,
//!   machine, [`config_hash`]);
//! - [`RunRecord`]: one run as a JSON line of `RESULTS_DIR/runs.jsonl`, with [`pending`]
//!   deciding which runs of a protocol are still to do (resuming);
//! - [`Solver`]: one run as a child `nrr solve` process, with its peak memory
//!   ([`run_child`]) and its solution kept and checked;
//! - [`summarise`] and [`markdown`]: mean ± std over seeds per method and data set (the paper's
//!   Table 1 and Table 2) and a per-instance table;
//! - [`solution_svg`], [`trajectories_svg`], [`gaps_svg`]: pictures.
//!
//! Nothing here prints; `nrr-cli` drives it (`nrr bench`, `nrr plot`).
#![deny(missing_docs)]

mod ausc;
mod budget;
mod error;
mod plot;
mod process;
mod record;
mod run;
mod run_summary;
mod shard;
mod summary;

pub use ausc::{CAP_FACTOR, PAPER_GRID_STEP, ausc, ausc_exact, cap, step_curve};
pub use budget::{Budget, paper_budget};
pub use error::BenchError;
pub use plot::{gaps_svg, solution_svg, trajectories_svg};
pub use process::{ChildOutcome, SAMPLE_EVERY, run_child};
pub use record::{
    BenchInstance, Job, JsonLines, Method, RUNS_FILE, RunKey, RunRecord, SAVINGS_FILE,
    SOLUTIONS_DIR, SUMMARY_JSON, SUMMARY_MD, SavingsRef, all_jobs, append_jsonl, dataset_name,
    first_per_key, instance_name, parse_trajectory_csv, pending, read_jsonl,
};
pub use run::{Solver, grace, make_record};
pub use run_summary::{CONFIG_HASH_DIGITS, Provenance, RunSummary, config_hash, cpu_model};
pub use shard::Shard;
pub use summary::{
    GroupStats, InstanceMethodStats, InstanceStats, MeanStd, Summary, markdown, summarise,
};

#[cfg(test)]
pub(crate) mod test_support {
    use crate::RunRecord;

    /// A record with the given identity and cost and neutral values elsewhere.
    pub fn record(
        dataset: &str,
        instance: &str,
        method: &str,
        seed: u64,
        budget_s: f64,
        cost: f64,
    ) -> RunRecord {
        RunRecord {
            instance: instance.into(),
            dataset: dataset.into(),
            path: format!("{dataset}/{instance}.vrp").into(),
            n: 10,
            method: method.into(),
            seed,
            budget_s,
            solve_args: Vec::new(),
            cost,
            routes: 1,
            bks: None,
            gap_percent: None,
            savings_cost: 100.0,
            ausc: 0.0,
            ausc_exact: 0.0,
            time_to_first_s: Some(0.01),
            setup_s: 0.0,
            solve_s: budget_s,
            wall_s: budget_s,
            cpu_s: None,
            iterations: 0,
            peak_rss_kib: None,
            maxrss_kib: None,
            config: None,
            provenance: None,
            solution_file: None,
            validated: false,
            trajectory: vec![],
        }
    }
}
