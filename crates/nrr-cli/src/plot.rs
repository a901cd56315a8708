//! `nrr plot`: SVG pictures of a solution, of the trajectories of a benchmark's runs on one
//! instance, and of a benchmark's per-instance gaps.

use anyhow::{Context, bail};
use nrr_bench::{RUNS_FILE, RunRecord, SUMMARY_JSON, Summary, read_jsonl};
use std::path::{Path, PathBuf};

/// Arguments of `nrr plot`.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(clap::Subcommand, Debug)]
enum What {
    /// The routes of a solution on the plane (depot: black square).
    Solution {
        /// The CVRPLIB `.vrp` file.
        instance: PathBuf,
        /// A CVRPLIB `.sol` file of that instance.
        solution: PathBuf,
        /// The SVG file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Best cost over time (log scale) of the runs on one instance, with 1.1 × savings.
    Trajectories {
        /// A results folder of `nrr bench`.
        results: PathBuf,
        /// Instance name (file stem, e.g. X-n1001-k43).
        #[arg(long)]
        instance: String,
        /// Only these methods (comma-separated; default: all).
        #[arg(long, value_delimiter = ',')]
        methods: Vec<String>,
        /// Only runs with this budget in seconds (default: the largest one present).
        #[arg(long)]
        budget: Option<f64>,
        /// The SVG file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Mean gap per instance and method, from a results folder's summary.json.
    Gaps {
        /// A results folder of `nrr bench`.
        results: PathBuf,
        /// The SVG file to write.
        #[arg(long)]
        out: PathBuf,
    },
}

fn write_svg(path: &Path, svg: &str) -> anyhow::Result<()> {
    nrr_data::write_file_atomic(path, svg.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}

/// Runs `nrr plot`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.what {
        What::Solution {
            instance,
            solution,
            out,
        } => {
            let inst = nrr_data::read_vrp(&instance)?;
            let sol = nrr_data::read_sol(&solution)?.solution;
            sol.validate(&inst).with_context(|| {
                format!(
                    "{} is not a solution of {}",
                    solution.display(),
                    instance.display()
                )
            })?;
            let title = format!(
                "{}: cost {}, {} routes",
                inst.name(),
                sol.cost(&inst),
                sol.num_routes()
            );
            write_svg(&out, &nrr_bench::solution_svg(&inst, &sol, &title)?)
        }
        What::Trajectories {
            results,
            instance,
            methods,
            budget,
            out,
        } => {
            let path = results.join(RUNS_FILE);
            if !path.is_file() {
                bail!("{} does not exist: run `nrr bench` first", path.display());
            }
            let mut runs: Vec<RunRecord> = read_jsonl::<RunRecord>(&path)?
                .values
                .into_iter()
                .filter(|r| r.instance == instance)
                .filter(|r| methods.is_empty() || methods.contains(&r.method))
                .collect();
            if runs.is_empty() {
                bail!("{} has no runs of {instance}", path.display());
            }
            let budget =
                budget.unwrap_or_else(|| runs.iter().map(|r| r.budget_s).fold(0.0, f64::max));
            runs.retain(|r| (r.budget_s - budget).abs() < 1e-6);
            if runs.is_empty() {
                bail!(
                    "{} has no runs of {instance} with budget {budget} s",
                    path.display()
                );
            }
            let title = format!("{instance}: best cost over time ({budget} s budget)");
            write_svg(&out, &nrr_bench::trajectories_svg(&runs, &title)?)
        }
        What::Gaps { results, out } => {
            let path = results.join(SUMMARY_JSON);
            let text = std::fs::read_to_string(&path)
                .with_context(|| format!("reading {} (run `nrr bench` first)", path.display()))?;
            let summary: Summary = serde_json::from_str(&text)
                .with_context(|| format!("{} is not a bench summary", path.display()))?;
            let title = "Gap per instance (%; * = to the best found, no BKS)";
            write_svg(&out, &nrr_bench::gaps_svg(&summary, title)?)
        }
    }
}
