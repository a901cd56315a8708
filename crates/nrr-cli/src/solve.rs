//! `nrr solve`: run one method on one CVRPLIB instance.

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use nrr_config::SolverConfig;
use nrr_core::{Event, Observer, Problem, RunResult, Stop};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

mod config;
use config::{Chosen, ConfigArgs};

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

/// The machine-readable summary printed with `--json`.
#[derive(Serialize)]
struct Summary<'a> {
    instance: &'a str,
    customers: usize,
    /// The preset's name, or `config` for `--config FILE`.
    method: &'a str,
    seed: u64,
    cost: f64,
    routes: usize,
    initial_cost: f64,
    iterations: u64,
    seconds: f64,
    iterations_per_second: f64,
    bks: Option<f64>,
    gap_percent: Option<f64>,
    interrupted: bool,
    /// Seconds the engine spent scoring SGs (included in `seconds`).
    score_seconds: f64,
    solution_file: Option<&'a Path>,
    /// Seconds from the start of the command to the start of the engine (reading the file,
    /// neighbour lists, loading a model).
    setup_seconds: f64,
    /// Peak resident memory of this process in KiB (`VmHWM`, Linux only).
    peak_rss_kib: Option<u64>,
    /// The effective configuration (after `--set` and the shorthand flags).
    config: &'a SolverConfig,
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

fn check_args(args: &Args) -> anyhow::Result<()> {
    if !(args.time.is_finite() && args.time > 0.0) {
        bail!(
            "--time must be a positive number of seconds, got {}",
            args.time
        );
    }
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
    check_args(&args)?;
    let chosen = args.config.chosen()?;
    let resources = args.config.resources(&chosen.config)?;
    let instance = nrr_data::read_vrp(&args.instance)?;
    let bks = nrr_data::find_bks(&args.instance)
        .with_context(|| format!("looking up the BKS of {}", args.instance.display()))?;
    let problem = Problem::new(instance);

    let setup = started.elapsed();
    let budget = Duration::from_secs_f64(args.time).saturating_sub(setup);
    let mut rules = vec![Stop::Time(budget), Stop::Interrupt(interrupted.clone())];
    rules.extend(args.iterations.map(Stop::Iterations));

    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {percent:>3}% {msg}")
            .expect("static template")
            .progress_chars("=> "),
    );
    let observers: Vec<Box<dyn Observer>> = vec![Box::new(ProgressObserver { bar: bar.clone() })];
    let result =
        chosen
            .config
            .solve(&problem, &resources, Stop::any(rules), args.seed, observers)?;
    bar.finish_and_clear();

    if let Some(path) = &args.out {
        nrr_data::write_sol(path, &result.solution, result.cost)?;
    }
    if let Some(path) = &args.trajectory {
        write_trajectory(path, &result)?;
    }
    let summary = summarise(
        &args,
        &chosen,
        &problem,
        &result,
        bks.map(|b| b.cost),
        &interrupted,
        setup,
    );
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print_text(&summary);
    }
    Ok(())
}

fn summarise<'a>(
    args: &'a Args,
    chosen: &'a Chosen,
    problem: &'a Problem,
    result: &RunResult,
    bks: Option<f64>,
    interrupted: &AtomicBool,
    setup: Duration,
) -> Summary<'a> {
    let seconds = result.elapsed.as_secs_f64();
    Summary {
        instance: problem.instance().name(),
        customers: problem.instance().num_customers(),
        method: &chosen.name,
        seed: args.seed,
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
        solution_file: args.out.as_deref(),
        setup_seconds: setup.as_secs_f64(),
        peak_rss_kib: peak_rss_kib(),
        config: &chosen.config,
    }
}

/// This process's resident-memory high-water mark in KiB, from `/proc/self/status` (Linux).
fn peak_rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn print_text(s: &Summary) {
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
    if let Some(path) = s.solution_file {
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
