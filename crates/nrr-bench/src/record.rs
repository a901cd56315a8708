//! Run records (JSON lines in `RESULTS_DIR/runs.jsonl`), the savings reference cache
//! (`RESULTS_DIR/savings.jsonl`) and the resume logic.

use crate::error::BenchError;
use crate::run_summary::{Provenance, config_hash};
use nrr_core::TrajectoryPoint;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::io::{Read as _, Seek as _, SeekFrom, Write as _};
use std::path::{Path, PathBuf};

/// The file of run records inside a results directory.
pub const RUNS_FILE: &str = "runs.jsonl";
/// The file of savings reference costs inside a results directory.
pub const SAVINGS_FILE: &str = "savings.jsonl";
/// The Markdown summary inside a results directory.
pub const SUMMARY_MD: &str = "summary.md";
/// The JSON summary inside a results directory.
pub const SUMMARY_JSON: &str = "summary.json";
/// The folder of the runs' solutions inside a results directory ([`Job::solution_path`]).
pub const SOLUTIONS_DIR: &str = "solutions";

/// One finished run of one method on one instance with one seed and budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// Instance name: the file stem (e.g. `X-n1001-k43`).
    pub instance: String,
    /// Data set: the name of the folder holding the instance file (e.g. `X`).
    pub dataset: String,
    /// The instance file as given on the command line.
    pub path: PathBuf,
    /// Number of customers.
    pub n: usize,
    /// Method name, as `nrr solve --method` takes it.
    pub method: String,
    /// Seed of the run.
    pub seed: u64,
    /// Time budget in seconds (reading the instance included).
    pub budget_s: f64,
    /// The extra `nrr solve` arguments of the run (`nrr bench ... -- ARGS`), part of its key;
    /// empty in records written before they were recorded.
    #[serde(default)]
    pub solve_args: Vec<String>,
    /// Final cost, recomputed from the routes by `nrr solve`.
    pub cost: f64,
    /// Number of routes of the final solution.
    pub routes: usize,
    /// Best known cost, when a `bks.csv` or `.sol` beside the instance has it.
    pub bks: Option<f64>,
    /// Gap to the BKS in percent, `100 · (cost − bks) / bks`; `None` without BKS (the summary
    /// then uses the best cost any method found).
    pub gap_percent: Option<f64>,
    /// Savings cost of the instance; the AUSC cap is 1.1 times this.
    pub savings_cost: f64,
    /// The paper's AUSC: 0.5 s grid, trapezoidal rule ([`crate::ausc`]).
    pub ausc: f64,
    /// The AUSC with the steps integrated exactly ([`crate::ausc_exact`]).
    pub ausc_exact: f64,
    /// Seconds to the first solution, on the trajectory's clock.
    pub time_to_first_s: Option<f64>,
    /// Seconds `nrr solve` reported spending before its engine started (reading the file,
    /// neighbour lists), by which the trajectory was shifted; 0 when it does not report it,
    /// and then the trajectory's clock is the engine's (it starts after reading the file).
    pub setup_s: f64,
    /// Seconds of the engine run as `nrr solve` reports it.
    pub solve_s: f64,
    /// Wall-clock seconds of the child process, start to exit.
    pub wall_s: f64,
    /// CPU seconds (user + system) of the child process.
    pub cpu_s: Option<f64>,
    /// Iterations of the ruin-recreate loop (0 for construction methods).
    pub iterations: u64,
    /// Peak resident memory of the child process in KiB: the larger of the `VmHWM` that
    /// `nrr solve --json` reports at its end and the one sampled every 20 ms while it ran
    /// (Linux; see [`crate::ChildOutcome::peak_rss_kib`]).
    pub peak_rss_kib: Option<u64>,
    /// `ru_maxrss` of the child in KiB from `wait4`: an upper bound that includes the
    /// resident size of the `nrr bench` image it was started from.
    #[serde(default)]
    pub maxrss_kib: Option<u64>,
    /// The effective solver configuration that `nrr solve --json` reported (after the
    /// method's preset and the extra arguments); absent in older records.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub config: Option<serde_json::Value>,
    /// The build, machine and configuration hash that `nrr solve --json` reported (flat in
    /// the JSON line: `version`, `commit`, `threads`, `cpu`, `config_hash`); absent in older
    /// records.
    #[serde(flatten)]
    pub provenance: Option<Provenance>,
    /// The run's best solution as a CVRPLIB `.sol`, relative to the results folder
    /// ([`Job::solution_path`]); absent in older records.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solution_file: Option<PathBuf>,
    /// Whether the solution file was read back and found feasible for the instance, at the
    /// reported cost, before the run was recorded; `false` in older records.
    #[serde(default)]
    pub validated: bool,
    /// The best cost each time it improved: seconds since the engine started, plus
    /// [`RunRecord::setup_s`].
    pub trajectory: Vec<TrajectoryPoint>,
}

impl RunRecord {
    /// The key that identifies this run for resuming.
    pub fn key(&self) -> RunKey {
        RunKey::new(
            &self.dataset,
            &self.instance,
            &self.method,
            self.seed,
            self.budget_s,
        )
        .with_solve_args(&self.solve_args)
    }
}

/// What identifies a run: (dataset, instance, method, seed, budget in milliseconds, extra
/// solve arguments).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RunKey {
    /// Data set (folder name).
    pub dataset: String,
    /// Instance name (file stem).
    pub instance: String,
    /// Method name.
    pub method: String,
    /// Seed.
    pub seed: u64,
    /// Budget in whole milliseconds (so that JSON round trips compare equal).
    pub budget_ms: u64,
    /// The extra `nrr solve` arguments: the same method with other arguments is another run.
    pub solve_args: Vec<String>,
}

impl RunKey {
    /// The key of a run without extra solve arguments; the budget is rounded to
    /// milliseconds.
    pub fn new(dataset: &str, instance: &str, method: &str, seed: u64, budget_s: f64) -> Self {
        Self {
            dataset: dataset.to_string(),
            instance: instance.to_string(),
            method: method.to_string(),
            seed,
            budget_ms: (budget_s * 1000.0).round() as u64,
            solve_args: Vec::new(),
        }
    }

    /// The same key for a run with these extra solve arguments.
    #[must_use]
    pub fn with_solve_args(mut self, args: &[String]) -> Self {
        self.solve_args = args.to_vec();
        self
    }
}

/// The savings cost of one instance: the base of the AUSC cap, computed once per instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavingsRef {
    /// Data set (folder name).
    pub dataset: String,
    /// Instance name (file stem).
    pub instance: String,
    /// Number of customers.
    pub n: usize,
    /// Cost of the Clarke-Wright savings solution (`nrr solve --method savings`).
    pub cost: f64,
    /// Wall-clock seconds of that run.
    pub wall_s: f64,
}

/// One instance of a benchmark: where it is and what the plan needs to know about it.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchInstance {
    /// The `.vrp` file.
    pub path: PathBuf,
    /// Instance name (file stem).
    pub name: String,
    /// Data set (name of the folder holding the file).
    pub dataset: String,
    /// Number of customers.
    pub n: usize,
    /// Best known cost, if known.
    pub bks: Option<f64>,
}

impl BenchInstance {
    /// Reads the instance file (to count its customers) and looks up its BKS.
    pub fn load(path: &Path) -> Result<Self, BenchError> {
        let instance = nrr_data::read_vrp(path)?;
        let bks = nrr_data::find_bks(path)?.map(|b| b.cost);
        Ok(Self {
            path: path.to_path_buf(),
            name: instance_name(path),
            dataset: dataset_name(path),
            n: instance.num_customers(),
            bks,
        })
    }
}

/// The instance name of a file: its stem.
pub fn instance_name(path: &Path) -> String {
    path.file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
}

/// The data set of a file: the name of its parent folder (`.` resolved), or `-` when it has
/// none.
pub fn dataset_name(path: &Path) -> String {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let parent = parent.canonicalize().unwrap_or(parent);
    parent
        .file_name()
        .map_or_else(|| "-".to_string(), |s| s.to_string_lossy().into_owned())
}

/// A method of a benchmark: the label its runs are recorded under and what the child runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Method {
    /// The label in records and summaries: a preset's name, or a configuration file's stem.
    pub label: String,
    /// The configuration file the child reads (`nrr solve --config FILE`, an absolute path);
    /// `None` for a preset (`nrr solve --method LABEL`).
    pub config_file: Option<PathBuf>,
}

impl Method {
    /// The preset `name`.
    pub fn preset(name: &str) -> Self {
        Self {
            label: name.to_string(),
            config_file: None,
        }
    }
}

/// One run to do.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// The instance.
    pub instance: BenchInstance,
    /// Method label ([`Method::label`]).
    pub method: String,
    /// The method's configuration file ([`Method::config_file`]).
    pub config_file: Option<PathBuf>,
    /// Seed.
    pub seed: u64,
    /// Budget in seconds.
    pub budget_s: f64,
    /// Extra arguments for its `nrr solve` command line.
    pub solve_args: Vec<String>,
}

impl Job {
    /// The run's key.
    pub fn key(&self) -> RunKey {
        RunKey::new(
            &self.instance.dataset,
            &self.instance.name,
            &self.method,
            self.seed,
            self.budget_s,
        )
        .with_solve_args(&self.solve_args)
    }

    /// Where the run's best solution is kept, relative to the results folder:
    /// `solutions/DATASET/INSTANCE.METHOD.sSEED.BUDGETms.sol`, with the first 8 hex digits of
    /// the hash of the extra solve arguments before `.sol` when there are any. One file per
    /// run key, so a redone run overwrites its own file only.
    pub fn solution_path(&self) -> PathBuf {
        let key = self.key();
        let args = if self.solve_args.is_empty() {
            String::new()
        } else {
            format!(".{}", &config_hash(&self.solve_args.join("\u{0}"))[..8])
        };
        Path::new(SOLUTIONS_DIR).join(&key.dataset).join(format!(
            "{}.{}.s{}.{}ms{args}.sol",
            key.instance, key.method, key.seed, key.budget_ms
        ))
    }
}

/// Every run of the protocol, instance by instance, then seed by seed, then method by method
/// (so that an interrupted benchmark leaves whole instances done). `budget_s` gives each
/// instance its budget; every run gets the extra `solve_args`.
pub fn all_jobs(
    instances: &[BenchInstance],
    methods: &[Method],
    seeds: &[u64],
    budget_s: impl Fn(&BenchInstance) -> f64,
    solve_args: &[String],
) -> Vec<Job> {
    let mut jobs = Vec::with_capacity(instances.len() * methods.len() * seeds.len());
    for instance in instances {
        let budget = budget_s(instance);
        for &seed in seeds {
            for method in methods {
                jobs.push(Job {
                    instance: instance.clone(),
                    method: method.label.clone(),
                    config_file: method.config_file.clone(),
                    seed,
                    budget_s: budget,
                    solve_args: solve_args.to_vec(),
                });
            }
        }
    }
    jobs
}

/// The jobs of `jobs` whose key is not among `done` (the resume rule), in order.
pub fn pending(jobs: &[Job], done: &[RunRecord]) -> Vec<Job> {
    let done: HashSet<RunKey> = done.iter().map(RunRecord::key).collect();
    jobs.iter()
        .filter(|j| !done.contains(&j.key()))
        .cloned()
        .collect()
}

/// `records` with each run key kept once, at its first record (a results folder that two
/// benchmarks appended to at the same time can hold a run twice), and how many were dropped.
pub fn first_per_key(records: Vec<RunRecord>) -> (Vec<RunRecord>, usize) {
    let mut seen = HashSet::new();
    let total = records.len();
    let kept: Vec<RunRecord> = records
        .into_iter()
        .filter(|r| seen.insert(r.key()))
        .collect();
    let dropped = total - kept.len();
    (kept, dropped)
}

/// What [`read_jsonl`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct JsonLines<T> {
    /// The values of the well-formed lines, in file order.
    pub values: Vec<T>,
    /// The 1-based numbers of the lines that could not be parsed (e.g. a last line cut short by
    /// a crash); they are skipped.
    pub bad_lines: Vec<usize>,
}

/// Reads a JSON-lines file; a missing file is empty. Blank lines are skipped, unparsable ones
/// reported in [`JsonLines::bad_lines`].
pub fn read_jsonl<T: DeserializeOwned>(path: &Path) -> Result<JsonLines<T>, BenchError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(BenchError::io(path, e)),
    };
    let mut out = JsonLines {
        values: Vec::new(),
        bad_lines: Vec::new(),
    };
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str(line) {
            Ok(v) => out.values.push(v),
            Err(_) => out.bad_lines.push(i + 1),
        }
    }
    Ok(out)
}

/// Appends `value` as one JSON line to `path` (created if missing) and syncs it. When the file
/// does not end with a newline (a line cut short), one is written first so that the new line
/// stays parsable.
pub fn append_jsonl<T: Serialize>(path: &Path, value: &T) -> Result<(), BenchError> {
    let io = |e| BenchError::io(path, e);
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .append(true)
        .create(true)
        .open(path)
        .map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    let mut line = String::new();
    if len > 0 {
        let mut last = [0u8; 1];
        file.seek(SeekFrom::Start(len - 1)).map_err(io)?;
        file.read_exact(&mut last).map_err(io)?;
        if last[0] != b'\n' {
            line.push('\n');
        }
    }
    line.push_str(&serde_json::to_string(value).map_err(|e| BenchError::Invalid(e.to_string()))?);
    line.push('\n');
    file.write_all(line.as_bytes()).map_err(io)?;
    file.sync_data().map_err(io)
}

/// Parses a `seconds,best_cost` trajectory CSV as `nrr solve --trajectory` writes it (the
/// header line is optional).
pub fn parse_trajectory_csv(text: &str, path: &Path) -> Result<Vec<TrajectoryPoint>, BenchError> {
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || (i == 0 && line.starts_with("seconds")) {
            continue;
        }
        let parsed = line.split_once(',').and_then(|(t, c)| {
            Some(TrajectoryPoint {
                seconds: t.trim().parse().ok()?,
                best_cost: c.trim().parse().ok()?,
            })
        });
        match parsed {
            Some(p) => points.push(p),
            None => {
                return Err(BenchError::Parse {
                    path: path.to_path_buf(),
                    line: i + 1,
                    message: format!("expected `seconds,best_cost`, got {line:?}"),
                });
            }
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::record;

    fn instance(name: &str, n: usize) -> BenchInstance {
        BenchInstance {
            path: PathBuf::from(format!("X/{name}.vrp")),
            name: name.into(),
            dataset: "X".into(),
            n,
            bks: None,
        }
    }

    #[test]
    fn resume_plans_only_missing_runs() {
        let instances = [instance("a", 100), instance("b", 900)];
        let methods = [Method::preset("savings"), Method::preset("rr")];
        let jobs = all_jobs(
            &instances,
            &methods,
            &[1, 2],
            |i| crate::paper_budget(i.n),
            &[],
        );
        assert_eq!(jobs.len(), 8);
        assert_eq!(jobs[0].key(), RunKey::new("X", "a", "savings", 1, 60.0));
        assert_eq!(jobs[7].key(), RunKey::new("X", "b", "rr", 2, 120.0));

        let mut done = vec![
            record("X", "a", "savings", 1, 60.0, 10.0),
            record("X", "a", "rr", 2, 60.0, 9.0),
            record("X", "b", "rr", 1, 120.0, 9.0),
        ];
        // Same run with another budget, another data set or another method: not done.
        done.push(record("X", "b", "savings", 1, 30.0, 10.0));
        done.push(record("Y", "b", "savings", 2, 120.0, 10.0));
        done.push(record("X", "b", "sweep", 2, 120.0, 10.0));
        let todo: Vec<RunKey> = pending(&jobs, &done).iter().map(Job::key).collect();
        assert_eq!(
            todo,
            [
                RunKey::new("X", "a", "rr", 1, 60.0),
                RunKey::new("X", "a", "savings", 2, 60.0),
                RunKey::new("X", "b", "savings", 1, 120.0),
                RunKey::new("X", "b", "savings", 2, 120.0),
                RunKey::new("X", "b", "rr", 2, 120.0),
            ]
        );
        assert!(pending(&jobs, &jobs_as_records(&jobs)).is_empty());
    }

    fn jobs_as_records(jobs: &[Job]) -> Vec<RunRecord> {
        jobs.iter()
            .map(|j| {
                record(
                    &j.instance.dataset,
                    &j.instance.name,
                    &j.method,
                    j.seed,
                    j.budget_s,
                    1.0,
                )
            })
            .collect()
    }

    #[test]
    fn jsonl_round_trip_and_a_cut_short_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(RUNS_FILE);
        assert!(read_jsonl::<RunRecord>(&path).unwrap().values.is_empty());
        let a = record("X", "a", "rr", 1, 5.0, 10.0);
        append_jsonl(&path, &a).unwrap();
        // A crash in the middle of a line, then another append.
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        f.write_all(b"{\"instance\":\"b\",\"data").unwrap();
        drop(f);
        let b = record("X", "b", "rr", 1, 5.0, 11.0);
        append_jsonl(&path, &b).unwrap();
        let read = read_jsonl::<RunRecord>(&path).unwrap();
        assert_eq!(read.values, [a, b]);
        assert_eq!(read.bad_lines, [2]);
    }

    #[test]
    fn other_solve_args_make_other_runs() {
        let instances = [instance("a", 100)];
        let methods = [Method::preset("rr")];
        let random = ["--scorer".to_string(), "random".to_string()];
        let plain = all_jobs(&instances, &methods, &[1], |_| 5.0, &[]);
        let with_random = all_jobs(&instances, &methods, &[1], |_| 5.0, &random);
        assert_ne!(plain[0].key(), with_random[0].key());
        // A record of the plain run does not count for the configured one, and the other way.
        let done = record("X", "a", "rr", 1, 5.0, 10.0);
        assert_eq!(done.key(), plain[0].key());
        assert!(pending(&plain, std::slice::from_ref(&done)).is_empty());
        assert_eq!(
            pending(&with_random, std::slice::from_ref(&done)),
            with_random
        );
        let mut configured = done;
        configured.solve_args = random.to_vec();
        assert!(pending(&with_random, std::slice::from_ref(&configured)).is_empty());
        assert_eq!(pending(&plain, &[configured]), plain);
    }

    #[test]
    fn records_from_before_solve_args_read_as_plain_runs() {
        let mut json = serde_json::to_value(record("X", "a", "rr", 1, 5.0, 10.0)).unwrap();
        json.as_object_mut().unwrap().remove("solve_args");
        let old: RunRecord = serde_json::from_value(json).unwrap();
        assert!(old.solve_args.is_empty());
    }

    #[test]
    fn records_from_before_provenance_and_solutions_still_load() {
        let mut json = serde_json::to_value(record("X", "a", "rr", 1, 5.0, 10.0)).unwrap();
        let fields = json.as_object_mut().unwrap();
        fields.remove("validated");
        assert!(!fields.contains_key("solution_file") && !fields.contains_key("commit"));
        let old: RunRecord = serde_json::from_value(json).unwrap();
        assert_eq!(
            (old.provenance, old.solution_file, old.validated),
            (None, None, false)
        );
    }

    #[test]
    fn provenance_and_solution_round_trip_flat() {
        let mut r = record("X", "a", "rr", 1, 5.0, 10.0);
        r.provenance = Some(Provenance {
            version: "0.1.0".into(),
            commit: "abc".into(),
            threads: 2,
            cpu: "cpu".into(),
            config_hash: "0123456789abcdef".into(),
        });
        r.solution_file = Some("solutions/X/a.rr.s1.5000ms.sol".into());
        r.validated = true;
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(
            (&json["commit"], &json["threads"]),
            (&"abc".into(), &2.into())
        );
        assert_eq!(serde_json::from_value::<RunRecord>(json).unwrap(), r);
    }

    #[test]
    fn every_run_key_has_its_own_solution_file() {
        let instances = [instance("a", 100)];
        let methods = [Method::preset("rr"), Method::preset("savings")];
        let random = ["--scorer".to_string(), "random".to_string()];
        let mut jobs = all_jobs(&instances, &methods, &[1, 2], |_| 5.0, &[]);
        jobs.extend(all_jobs(&instances, &methods, &[1], |_| 6.0, &[]));
        jobs.extend(all_jobs(&instances, &methods, &[1], |_| 5.0, &random));
        let mut other = jobs[0].clone();
        other.instance.dataset = "Y".into();
        jobs.push(other);
        let paths: HashSet<PathBuf> = jobs.iter().map(Job::solution_path).collect();
        assert_eq!(paths.len(), jobs.len(), "{paths:?}");
        assert_eq!(
            jobs[0].solution_path(),
            Path::new("solutions/X/a.rr.s1.5000ms.sol")
        );
        let with_args = jobs[6].solution_path();
        assert!(with_args.starts_with("solutions/X"), "{with_args:?}");
        assert_eq!(with_args, jobs[6].clone().solution_path(), "deterministic");
    }

    #[test]
    fn a_run_recorded_twice_counts_once() {
        let a = record("X", "a", "rr", 1, 5.0, 10.0);
        let a_again = record("X", "a", "rr", 1, 5.0, 12.0);
        let b = record("X", "a", "rr", 2, 5.0, 11.0);
        let (kept, dropped) = first_per_key(vec![a.clone(), b.clone(), a_again]);
        assert_eq!(kept, [a, b]);
        assert_eq!(dropped, 1);
    }

    #[test]
    fn trajectory_csv() {
        let pts = parse_trajectory_csv("seconds,best_cost\n0.001,100\n1.5,90.5\n", Path::new("t"))
            .unwrap();
        assert_eq!(pts.len(), 2);
        assert_eq!(pts[1].seconds, 1.5);
        assert_eq!(pts[1].best_cost, 90.5);
        let err = parse_trajectory_csv("seconds,best_cost\n1;2\n", Path::new("t.csv"));
        assert!(err.unwrap_err().to_string().contains("t.csv:2"));
    }

    #[test]
    fn names_from_paths() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("Uniform500");
        std::fs::create_dir(&sub).unwrap();
        let file = sub.join("u_001.vrp");
        assert_eq!(instance_name(&file), "u_001");
        assert_eq!(dataset_name(&file), "Uniform500");
    }
}
