//! `nrr solve`: run one method on one CVRPLIB instance.

use crate::run_spec::{ConfigArgs, RunSpec, StopRule};
use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use nrr_bench::RunSummary;
use nrr_core::{Event, Observer, Problem, RunResult};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Arguments of `nrr solve`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The CVRPLIB `.vrp` file.
    instance: PathBuf,
    /// Wall-time budget in seconds (reading the file included).
    #[arg(long, default_value_t = 10.0)]
    time: f64,
    /// Stop after this many iterations as well (for reproducible runs).
    #[arg(long)]
    iterations: Option<u64>,
    /// Seed of the random number generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    config: ConfigArgs,
    /// Write the best solution as a CVRPLIB `.sol` file.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the anytime trajectory as CSV (`seconds,best_cost`).
    #[arg(long)]
    trajectory: Option<PathBuf>,
    /// Print a machine-readable JSON summary instead of text.
    #[arg(long)]
    json: bool,
}

/// Shows the best cost and the budget used on a terminal.
struct ProgressObserver {
    bar: ProgressBar,
}

impl Observer for ProgressObserver {
    fn observe(&mut self, event: &Event) {
        match *event {
            Event::Started { cost, .. } => self.bar.set_message(format!("best {cost:.0}")),
            Event::NewBest { cost, .. } => self.bar.set_message(format!("best {cost:.0}")),
            Event::Iteration { progress, .. } => self.bar.set_position((progress * 1000.0) as u64),
            _ => {}
        }
    }
}

fn check_outputs(args: &Args) -> anyhow::Result<()> {
    // Outputs are checked before the budget is spent, not after.
    for (flag, path) in [("--out", &args.out), ("--trajectory", &args.trajectory)] {
        if let Some(path) = path {
            nrr_data::check_writable(path).with_context(|| format!("{flag} cannot be written"))?;
        }
    }
    if let (Some(out), Some(trajectory)) = (&args.out, &args.trajectory)
        && out == trajectory
    {
        bail!(
            "--out and --trajectory name the same file {}",
            out.display()
        );
    }
    Ok(())
}

/// Runs `nrr solve`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let started = Instant::now();
    // Installed first: a stop request while the file or a model loads stops the search at its
    // first check, and the initial solution is reported.
    let interrupted = crate::signals::stop_flag()?;
    let stop = StopRule {
        time: Some(args.time),
        iterations: args.iterations,
    };
    let spec = RunSpec::resolve(&args.config, stop, args.seed)?;
    check_outputs(&args)?;
    // A stop signal before the engine starts ends the command here: no solution exists yet.
    let stopped = |phase: &str| -> anyhow::Result<()> {
        if interrupted.load(Ordering::Relaxed) {
            bail!(
                "stopped by a signal while {phase} {}, before a first solution existed: \
                 nothing written",
                args.instance.display()
            );
        }
        Ok(())
    };
    let instance = nrr_data::read_vrp(&args.instance)?;
    stopped("reading")?;
    let bks = nrr_data::find_bks(&args.instance)
        .with_context(|| format!("looking up the BKS of {}", args.instance.display()))?;
    let problem = Problem::new(instance);
    stopped("preparing the neighbour lists of")?;

    let setup = started.elapsed();
    let stop = spec.stop.stop(setup, Some(interrupted.clone()));

    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {percent:>3}% {msg}")
            .expect("static template")
            .progress_chars("=> "),
    );
    let observers: Vec<Box<dyn Observer>> = vec![Box::new(ProgressObserver { bar: bar.clone() })];
    let result = spec
        .config
        .solve(&problem, &spec.resources, stop, spec.seed, observers)?;
    bar.finish_and_clear();

    if let Some(path) = &args.out {
        nrr_data::write_sol(path, &result.solution, result.cost)?;
    }
    if let Some(path) = &args.trajectory {
        write_trajectory(path, &result)?;
    }
    let summary = summarise(
        &args,
        &spec,
        &problem,
        &result,
        bks.map(|b| b.cost),
        &interrupted,
        setup,
    )?;
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print_text(&summary);
    }
    Ok(())
}

fn summarise(
    args: &Args,
    spec: &RunSpec,
    problem: &Problem,
    result: &RunResult,
    bks: Option<f64>,
    interrupted: &AtomicBool,
    setup: Duration,
) -> anyhow::Result<RunSummary> {
    let seconds = result.elapsed.as_secs_f64();
    Ok(RunSummary {
        instance: problem.instance().name().to_string(),
        customers: problem.instance().num_customers(),
        method: spec.name.clone(),
        seed: spec.seed,
        cost: result.cost,
        routes: result.solution.num_routes(),
        initial_cost: result.initial_cost,
        iterations: result.stats.iterations,
        seconds,
        iterations_per_second: result.stats.iterations as f64 / seconds.max(1e-9),
        bks,
        gap_percent: bks.map(|b| 100.0 * (result.cost - b) / b),
        interrupted: interrupted.load(Ordering::Relaxed),
        score_seconds: result.stats.time_score.as_secs_f64(),
        solution_file: args.out.clone(),
        setup_seconds: setup.as_secs_f64(),
        peak_rss_kib: peak_rss_kib(),
        provenance: spec.provenance()?,
        config: serde_json::to_value(&spec.config)?,
    })
}

/// This process's resident-memory high-water mark in KiB, from `/proc/self/status` (Linux).
fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn print_text(s: &RunSummary) {
    println!("instance   {} ({} customers)", s.instance, s.customers);
    println!("method     {} (seed {})", s.method, s.seed);
    match (s.bks, s.gap_percent) {
        (Some(bks), Some(gap)) => println!("cost       {} (BKS {bks}, gap {gap:.2} %)", s.cost),
        _ => println!("cost       {}", s.cost),
    }
    println!("routes     {}", s.routes);
    println!("initial    {}", s.initial_cost);
    println!(
        "iterations {} in {:.2} s ({:.1}/s){}",
        s.iterations,
        s.seconds,
        s.iterations_per_second,
        if s.interrupted { ", interrupted" } else { "" }
    );
    if let Some(path) = &s.solution_file {
        println!("solution   {}", path.display());
    }
}

/// Writes `seconds,best_cost` rows (atomically: no partial file on failure).
fn write_trajectory(path: &Path, result: &RunResult) -> anyhow::Result<()> {
    let mut text = String::from("seconds,best_cost\n");
    for p in &result.trajectory.points {
        text.push_str(&format!("{:.6},{}\n", p.seconds, p.best_cost));
    }
    Ok(nrr_data::write_file_atomic(path, text.as_bytes())?)
}
