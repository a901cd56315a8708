//! One benchmark run as a child process of the `nrr` binary: the command line, reading back
//! its JSON summary, trajectory and solution (checked against the instance), and turning them
//! into a [`RunRecord`].

use crate::ausc::{PAPER_GRID_STEP, ausc, ausc_exact};
use crate::error::BenchError;
use crate::process::{ChildOutcome, run_child};
use crate::record::{BenchInstance, Job, RunRecord, SavingsRef, parse_trajectory_csv};
use crate::run_summary::RunSummary;
use nrr_core::TrajectoryPoint;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// Extra seconds a child may run past its budget before it is killed: the larger of 60 s and
/// the budget itself (the budget is checked between iterations, so one long iteration may
/// overrun it a little; this only catches runs that hang).
pub fn grace(budget_s: f64) -> Duration {
    Duration::from_secs_f64(budget_s.max(60.0))
}

/// Runs `nrr solve` through the binary at `exe` (normally `std::env::current_exe()`).
#[derive(Debug, Clone)]
pub struct Solver {
    exe: PathBuf,
    cancel: Option<Arc<AtomicBool>>,
}

impl Solver {
    /// A solver that starts `exe` as `exe solve ...`.
    pub fn new(exe: impl Into<PathBuf>) -> Self {
        Self {
            exe: exe.into(),
            cancel: None,
        }
    }

    /// Once `cancel` is set, each run in flight is asked to stop (`SIGTERM`, Unix only): it
    /// reports itself interrupted and [`Solver::run`] returns an error for it, so that it is
    /// not recorded.
    pub fn with_cancel(mut self, cancel: Arc<AtomicBool>) -> Self {
        self.cancel = Some(cancel);
        self
    }

    /// The command line of one run: `solve FILE (--method M | --config FILE) --seed S --time T
    /// --json --trajectory TRAJECTORY --out SOLUTION`, then the job's extra arguments.
    pub fn solve_command(&self, job: &Job, trajectory: &Path, solution: &Path) -> Command {
        let mut c = Command::new(&self.exe);
        c.arg("solve").arg(&job.instance.path);
        match &job.config_file {
            Some(file) => c.arg("--config").arg(file),
            None => c.args(["--method", &job.method]),
        };
        c.args(["--seed", &job.seed.to_string()])
            .args(["--time", &job.budget_s.to_string()])
            .arg("--json")
            .arg("--trajectory")
            .arg(trajectory)
            .arg("--out")
            .arg(solution)
            .args(&job.solve_args);
        c
    }

    fn run_json(
        &self,
        command: Command,
        limit: Duration,
    ) -> Result<(RunSummary, ChildOutcome), BenchError> {
        let what = format!("{command:?}");
        let outcome = run_child(command, limit, self.cancel.as_deref())?;
        if !outcome.success() {
            let stderr = String::from_utf8_lossy(&outcome.stderr);
            return Err(BenchError::Process(format!(
                "{what} {}: {}",
                outcome.describe(),
                stderr.trim()
            )));
        }
        let json: RunSummary = serde_json::from_slice(&outcome.stdout).map_err(|e| {
            BenchError::Process(format!(
                "{what} printed no JSON summary ({e}): {:?}",
                String::from_utf8_lossy(&outcome.stdout)
            ))
        })?;
        if json.interrupted {
            return Err(BenchError::Process(format!("{what} was interrupted")));
        }
        Ok((json, outcome))
    }

    /// Runs one job and returns its record. Its trajectory goes to a file in `tmp_dir`
    /// (removed afterwards), its best solution to [`Job::solution_path`] in `results_dir`,
    /// which is read back and checked (feasible for the instance, at the reported cost)
    /// before the record is made; a solution that fails the check is an error. `savings_cost`
    /// is the instance's savings cost (the AUSC cap base).
    pub fn run(
        &self,
        job: &Job,
        savings_cost: f64,
        tmp_dir: &Path,
        results_dir: &Path,
    ) -> Result<RunRecord, BenchError> {
        let key = job.key();
        let trajectory = tmp_dir.join(format!(
            "{}--{}--{}--s{}--{}ms.csv",
            key.dataset, key.instance, key.method, key.seed, key.budget_ms
        ));
        let relative = job.solution_path();
        let solution = results_dir.join(&relative);
        if let Some(dir) = solution.parent() {
            std::fs::create_dir_all(dir).map_err(|e| BenchError::io(dir, e))?;
        }
        let command = self.solve_command(job, &trajectory, &solution);
        let result = self.run_json(
            command,
            Duration::from_secs_f64(job.budget_s) + grace(job.budget_s),
        );
        let text = std::fs::read_to_string(&trajectory);
        let _ = std::fs::remove_file(&trajectory);
        let (json, outcome) = match result {
            Ok(done) => done,
            Err(e) => {
                // Not recorded: no solution file is left without its record.
                let _ = std::fs::remove_file(&solution);
                return Err(e);
            }
        };
        let text = text.map_err(|e| BenchError::io(&trajectory, e))?;
        let points = parse_trajectory_csv(&text, &trajectory)?;
        check_solution(&job.instance.path, &solution, json.cost)?;
        let mut record = make_record(job, &json, &points, savings_cost, &outcome);
        record.solution_file = Some(relative);
        record.validated = true;
        Ok(record)
    }

    /// Runs the savings construction on `instance` once (seed 1) for its cost.
    pub fn savings(&self, instance: &BenchInstance) -> Result<SavingsRef, BenchError> {
        let mut c = Command::new(&self.exe);
        c.arg("solve").arg(&instance.path).args([
            "--method", "savings", "--seed", "1", "--time", "86400", "--json",
        ]);
        let (json, outcome) = self.run_json(c, Duration::from_secs(3600))?;
        Ok(SavingsRef {
            dataset: instance.dataset.clone(),
            instance: instance.name.clone(),
            n: json.customers,
            cost: json.cost,
            wall_s: outcome.wall_s,
        })
    }
}

/// Checks the `.sol` file `solution` against the instance file `instance`: every customer
/// visited once within the capacity, and the cost recomputed from its routes equal to `cost`
/// (to a relative 1e-9, for instances with real-valued distances).
fn check_solution(instance: &Path, solution: &Path, cost: f64) -> Result<(), BenchError> {
    let inst = nrr_data::read_vrp(instance)?;
    let sol = nrr_data::read_sol(solution)?;
    let invalid = |what: String| {
        BenchError::Invalid(format!(
            "the solution {} of {}: {what}",
            solution.display(),
            instance.display()
        ))
    };
    sol.solution
        .validate(&inst)
        .map_err(|e| invalid(format!("not feasible: {e}")))?;
    let recomputed = sol.solution.cost(&inst);
    if (recomputed - cost).abs() > 1e-9 * cost.abs().max(1.0) {
        return Err(invalid(format!(
            "its routes cost {recomputed}, the run reported {cost}"
        )));
    }
    Ok(())
}

/// Builds the record of a finished run: the trajectory shifted by the reported setup time (so
/// that its clock starts with `nrr solve`, like the budget), the AUSC in both conventions, the
/// gap to the BKS, the child's usage and its provenance. The solution fields are left empty
/// ([`Solver::run`] sets them once the solution is checked).
pub fn make_record(
    job: &Job,
    json: &RunSummary,
    points: &[TrajectoryPoint],
    savings_cost: f64,
    outcome: &ChildOutcome,
) -> RunRecord {
    let trajectory: Vec<TrajectoryPoint> = points
        .iter()
        .map(|p| TrajectoryPoint {
            seconds: p.seconds + json.setup_seconds,
            best_cost: p.best_cost,
        })
        .collect();
    let bks = job.instance.bks.or(json.bks);
    RunRecord {
        instance: job.instance.name.clone(),
        dataset: job.instance.dataset.clone(),
        path: job.instance.path.clone(),
        n: job.instance.n,
        method: job.method.clone(),
        seed: job.seed,
        budget_s: job.budget_s,
        solve_args: job.solve_args.clone(),
        cost: json.cost,
        routes: json.routes,
        bks,
        gap_percent: bks.map(|b| 100.0 * (json.cost - b) / b),
        savings_cost,
        ausc: ausc(&trajectory, savings_cost, job.budget_s, PAPER_GRID_STEP),
        ausc_exact: ausc_exact(&trajectory, savings_cost, job.budget_s),
        time_to_first_s: trajectory.first().map(|p| p.seconds),
        setup_s: json.setup_seconds,
        solve_s: json.seconds,
        wall_s: outcome.wall_s,
        cpu_s: outcome.cpu_s,
        iterations: json.iterations,
        peak_rss_kib: json.peak_rss_kib.max(outcome.peak_rss_kib),
        maxrss_kib: outcome.maxrss_kib,
        config: Some(json.config.clone()),
        provenance: Some(json.provenance.clone()),
        solution_file: None,
        validated: false,
        trajectory,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_shifts_the_trajectory_and_computes_gap_and_ausc() {
        let job = Job {
            instance: BenchInstance {
                path: "X/a.vrp".into(),
                name: "a".into(),
                dataset: "X".into(),
                n: 10,
                bks: Some(90.0),
            },
            method: "rr".into(),
            config_file: None,
            seed: 3,
            budget_s: 2.0,
            solve_args: vec!["--scorer".into(), "random".into()],
        };
        let json: RunSummary = serde_json::from_str(
            r#"{"instance":"a","customers":10,"method":"rr","seed":3,"cost":99.0,"routes":2,
                "initial_cost":110.0,"iterations":7,"seconds":1.9,"iterations_per_second":3.7,
                "bks":90.0,"gap_percent":10.0,"interrupted":false,"score_seconds":0.1,
                "solution_file":null,"setup_seconds":0.5,"peak_rss_kib":null,
                "version":"0.1.0","commit":"abc","threads":4,"cpu":"some cpu",
                "config_hash":"0123456789abcdef","config":{"init":{}}}"#,
        )
        .unwrap();
        let points = [
            TrajectoryPoint {
                seconds: 0.0,
                best_cost: 110.0,
            },
            TrajectoryPoint {
                seconds: 0.5,
                best_cost: 99.0,
            },
        ];
        let outcome = ChildOutcome {
            exit_code: Some(0),
            signal: None,
            timed_out: false,
            stdout: vec![],
            stderr: vec![],
            wall_s: 2.1,
            cpu_s: Some(3.0),
            peak_rss_kib: Some(4096),
            maxrss_kib: Some(8192),
        };
        let r = make_record(&job, &json, &points, 100.0, &outcome);
        assert_eq!(r.trajectory[0].seconds, 0.5);
        assert_eq!(r.trajectory[1].seconds, 1.0);
        assert_eq!(r.time_to_first_s, Some(0.5));
        assert!((r.gap_percent.unwrap() - 10.0).abs() < 1e-12);
        // Cap 110 until 1 s, then 99: (220 − 110 − 99) / 220 = 0.05. On the 0.5 s grid the
        // cell [0.5, 1] ramps from 110 to 99: (220 − 55 − 52.25 − 99) / 220 = 0.0625.
        assert!((r.ausc_exact - 0.05).abs() < 1e-12);
        assert!((r.ausc - 0.0625).abs() < 1e-12);
        assert_eq!(
            (r.iterations, r.peak_rss_kib, r.wall_s),
            (7, Some(4096), 2.1)
        );
        assert_eq!(r.key(), job.key());
        let provenance = r.provenance.as_ref().unwrap();
        assert_eq!((provenance.threads, provenance.commit.as_str()), (4, "abc"));
        assert_eq!(r.config, Some(serde_json::json!({"init": {}})));
        assert_eq!((r.solution_file.as_ref(), r.validated), (None, false));
    }

    #[test]
    fn a_solution_is_checked_against_its_instance_and_cost() {
        let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data");
        let vrp = data.join("A-n32-k5.vrp");
        check_solution(&vrp, &data.join("A-n32-k5.sol"), 784.0).unwrap();
        let e = check_solution(&vrp, &data.join("A-n32-k5.sol"), 790.0).unwrap_err();
        assert!(
            e.to_string().contains("cost 784, the run reported 790"),
            "{e}"
        );
        let dir = tempfile::tempdir().unwrap();
        let short = dir.path().join("short.sol");
        std::fs::write(&short, "Route #1: 1 2 3\nCost 10\n").unwrap();
        let e = check_solution(&vrp, &short, 10.0).unwrap_err().to_string();
        assert!(e.contains("short.sol") && e.contains("not feasible"), "{e}");
        let missing = dir.path().join("missing.sol");
        let e = check_solution(&vrp, &missing, 10.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing.sol"), "{e}");
    }
}
