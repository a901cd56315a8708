//! `nrr bench`: the paper's evaluation protocol over instances × methods × seeds, each run a
//! child `nrr solve` process, resumable, with a Markdown and JSON summary and every run's
//! solution kept and checked.

use crate::run_spec::{ConfigArgs, RunSpec, Source, StopRule};
use anyhow::{Context, bail};
use clap::Parser as _;
use indicatif::{ProgressBar, ProgressStyle};
use nrr_bench::{
    BenchInstance, Budget, Job, Method, RUNS_FILE, RunKey, RunRecord, SAVINGS_FILE, SUMMARY_JSON,
    SUMMARY_MD, SavingsRef, Solver, all_jobs, append_jsonl, first_per_key, markdown, pending,
    read_jsonl, summarise,
};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// Arguments of `nrr bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Instance files and folders (a folder stands for every `*.vrp` directly inside it).
    #[arg(long, num_args = 1.., required = true, value_name = "DIR_OR_FILE")]
    instances: Vec<PathBuf>,
    /// Only instances with at least this many customers.
    #[arg(long, value_name = "N")]
    min_n: Option<usize>,
    /// Only instances with at most this many customers.
    #[arg(long, value_name = "N")]
    max_n: Option<usize>,
    /// Methods, comma-separated: presets as `nrr solve --method` takes them (`nrr config
    /// list`) and configuration files as `nrr solve --config` takes them (an item ending in
    /// `.toml` or naming an existing file; its runs are labelled with the file's stem);
    /// `-- --set KEY=VALUE` changes them all.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "savings,rr,nrr-heuristic"
    )]
    methods: Vec<String>,
    /// Seeds, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    seeds: Vec<u64>,
    /// Time budget per run: `paper` (N ≤ 500: 60 s, ≤ 1000: 120 s, ≤ 2000: 240 s, else
    /// 480 s) or seconds.
    #[arg(long, default_value = "paper")]
    budget: Budget,
    /// Results folder: runs.jsonl, savings.jsonl, summary.md, summary.json.
    #[arg(long, default_value = "bench-results", value_name = "RESULTS_DIR")]
    out: PathBuf,
    /// Only the K-th of N disjoint slices of the runs (every N-th run, from the K-th), e.g. the
    /// task of a Slurm array: `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, value_name = "K/N")]
    shard: Option<nrr_bench::Shard>,
    /// Other results folders (e.g. those of the shards) whose runs count as done and go into
    /// the summary; they are only read. Same command without `--shard`, plus `--include`
    /// of every shard's folder: nothing left to run, and the summary of all.
    #[arg(long, num_args = 1.., value_name = "RESULTS_DIR")]
    include: Vec<PathBuf>,
    /// Runs at the same time (1 keeps the timings clean: each run has the machine).
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// Extra arguments for every `nrr solve` run, after `--`: the configuration flags
    /// (`--set`, `--scorer` and the other shorthands, `--backend`, `--ort-lib`) and
    /// `--iterations`, e.g. `-- --scorer random`. They are part of each run's key and record:
    /// the same method with other arguments is another run, so several configurations can
    /// share one results folder.
    #[arg(last = true, value_name = "SOLVE_ARGS")]
    solve_args: Vec<String>,
}

/// The extra `nrr solve` arguments of `nrr bench` (after `--`), parsed as `nrr solve` parses
/// them.
#[derive(clap::Parser, Debug)]
#[command(name = "nrr bench ... --", no_binary_name = true)]
struct SolveExtras {
    #[command(flatten)]
    config: ConfigArgs,
    /// Stop after this many iterations as well.
    #[arg(long)]
    iterations: Option<u64>,
}

/// The methods of a benchmark, each resolved before any run starts.
struct Methods {
    /// What the children run, in `--methods` order.
    list: Vec<Method>,
    /// The labels of the methods that only construct (they end as soon as they have a
    /// solution, whatever the budget).
    construction: HashSet<String>,
}

impl Methods {
    /// The labels, in order.
    fn labels(&self) -> Vec<String> {
        self.list.iter().map(|m| m.label.clone()).collect()
    }
}

fn check_args(args: &Args) -> anyhow::Result<()> {
    if args.methods.is_empty() || args.methods.iter().any(|m| m.trim().is_empty()) {
        bail!("--methods needs at least one method name (and no empty ones)");
    }
    if args.seeds.is_empty() {
        bail!("--seeds needs at least one seed");
    }
    if args.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    Ok(())
}

/// Resolves every method of `--methods` with the extra solve arguments as its first run will
/// ([`RunSpec::resolve`], the time budget left to each run), so that an unknown method, a bad
/// file or a bad key fails before anything runs; two methods with the same label are an error.
fn resolve_methods(args: &Args) -> anyhow::Result<Methods> {
    let extras = SolveExtras::try_parse_from(&args.solve_args).map_err(|e| {
        anyhow::anyhow!(
            "the nrr solve arguments after --: {}",
            e.to_string().trim_start_matches("error: ").trim_end()
        )
    })?;
    if extras.config.names_a_method() {
        bail!(
            "--method and --config do not go after --: list presets and configuration files in \
             --methods"
        );
    }
    let stop = StopRule {
        time: None,
        iterations: extras.iterations,
    };
    let mut methods = Methods {
        list: Vec::new(),
        construction: HashSet::new(),
    };
    let mut items: HashMap<String, String> = HashMap::new();
    for item in dedup(&args.methods) {
        let source = Source::parse_item(&item).context("--methods")?;
        let spec = RunSpec::resolve(&extras.config.with_source(source), stop, args.seeds[0])
            .with_context(|| format!("--methods {item}"))?;
        if let Some(other) = items.insert(spec.name.clone(), item.clone()) {
            bail!(
                "--methods {other} and {item} are both labelled {}: runs are recorded by label, \
                 so rename one of the files",
                spec.name
            );
        }
        let config_file = match &spec.source {
            Source::Preset(_) => None,
            Source::File(path) => Some(
                std::fs::canonicalize(path)
                    .with_context(|| format!("--methods {item}: {}", path.display()))?,
            ),
        };
        if spec.config.is_construction() {
            methods.construction.insert(spec.name.clone());
        }
        methods.list.push(Method {
            label: spec.name,
            config_file,
        });
    }
    Ok(methods)
}

fn dedup<T: Clone + Eq + std::hash::Hash>(items: &[T]) -> Vec<T> {
    let mut seen = HashSet::new();
    items
        .iter()
        .filter(|x| seen.insert((*x).clone()))
        .cloned()
        .collect()
}

/// The `.vrp` files named by `paths` (folders expanded, sorted by name, duplicates removed).
fn instance_files(paths: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(path)
                .with_context(|| format!("reading the folder {}", path.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "vrp"))
                .collect();
            if inside.is_empty() {
                bail!("the folder {} has no .vrp files", path.display());
            }
            inside.sort();
            files.extend(inside);
        } else if path.is_file() {
            files.push(path.clone());
        } else {
            bail!("{}: no such instance file or folder", path.display());
        }
    }
    Ok(dedup(&files))
}

fn load_instances(args: &Args) -> anyhow::Result<Vec<BenchInstance>> {
    let files = instance_files(&args.instances)?;
    let mut instances = Vec::with_capacity(files.len());
    for file in files {
        let inst = BenchInstance::load(&file)
            .with_context(|| format!("reading the instance {}", file.display()))?;
        if args.min_n.is_some_and(|m| inst.n < m) || args.max_n.is_some_and(|m| inst.n > m) {
            continue;
        }
        instances.push(inst);
    }
    if instances.is_empty() {
        bail!("no instance left to run (check --instances, --min-n and --max-n)");
    }
    let mut names = HashSet::new();
    for i in &instances {
        if !names.insert((i.dataset.clone(), i.name.clone())) {
            bail!(
                "two instance files are both {}/{}: names must be unique within a data set",
                i.dataset,
                i.name
            );
        }
    }
    Ok(instances)
}

/// The command line as typed, for the summary.
fn command_line() -> String {
    let quote = |a: String| {
        if a.is_empty() || a.contains(|c: char| c.is_whitespace() || "\"'$\\".contains(c)) {
            format!("'{}'", a.replace('\'', r"'\''"))
        } else {
            a
        }
    };
    std::iter::once("nrr".to_string())
        .chain(std::env::args().skip(1).map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

fn warn_bad_lines(path: &Path, lines: &[usize]) {
    if !lines.is_empty() {
        eprintln!(
            "warning: {}: skipped {} unreadable line(s) ({:?}); those runs will be redone",
            path.display(),
            lines.len(),
            lines
        );
    }
}

fn bar_style() -> ProgressStyle {
    ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg} · ETA {eta}")
        .expect("static template")
        .progress_chars("=> ")
}

/// The savings cost of every instance, from `savings.jsonl` or by running savings once.
fn savings_costs(
    solver: &Solver,
    instances: &[BenchInstance],
    path: &Path,
) -> anyhow::Result<HashMap<(String, String), f64>> {
    let cached = read_jsonl::<SavingsRef>(path)?;
    warn_bad_lines(path, &cached.bad_lines);
    let mut costs: HashMap<(String, String), f64> = cached
        .values
        .into_iter()
        .map(|s| ((s.dataset, s.instance), s.cost))
        .collect();
    let missing: Vec<&BenchInstance> = instances
        .iter()
        .filter(|i| !costs.contains_key(&(i.dataset.clone(), i.name.clone())))
        .collect();
    if missing.is_empty() {
        return Ok(costs);
    }
    let bar = ProgressBar::new(missing.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] savings reference {pos}/{len}")
            .expect("static template")
            .progress_chars("=> "),
    );
    for inst in missing {
        let s = solver
            .savings(inst)
            .with_context(|| format!("savings reference run on {}", inst.path.display()))?;
        append_jsonl(path, &s)?;
        costs.insert((s.dataset, s.instance), s.cost);
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(costs)
}

/// Expected milliseconds of a job for the progress bar: its budget, except for construction
/// methods (labels in `construction`), which stop as soon as they have a solution.
fn expected_ms(job: &Job, construction: &HashSet<String>) -> u64 {
    if construction.contains(&job.method) {
        100
    } else {
        (job.budget_s * 1000.0) as u64
    }
}

fn describe(r: &RunRecord) -> String {
    let gap = r
        .gap_percent
        .map_or_else(String::new, |g| format!(" (gap {g:.2} %)"));
    format!(
        "{}/{} {} seed {}: cost {}{gap}, AUSC {:.4}, {} iterations, {:.1} s{}",
        r.dataset,
        r.instance,
        r.method,
        r.seed,
        r.cost,
        r.ausc,
        r.iterations,
        r.wall_s,
        r.peak_rss_kib.map_or_else(String::new, |k| format!(
            ", peak {:.0} MiB",
            k as f64 / 1024.0
        ))
    )
}

/// The new records of [`run_jobs`] and the jobs that failed, with their errors.
type Outcome = (Vec<RunRecord>, Vec<(Job, String)>);

/// Runs `todo` on `workers` threads, appending each record to `runs.jsonl` in `out` as it
/// arrives. Returns the new records and the failed jobs.
fn run_jobs(
    solver: &Solver,
    todo: &[Job],
    construction: &HashSet<String>,
    savings: &HashMap<(String, String), f64>,
    out: &Path,
    workers: usize,
    stop: &AtomicBool,
) -> anyhow::Result<Outcome> {
    let runs_path = out.join(RUNS_FILE);
    let tmp = tempfile::Builder::new()
        .prefix(".runs-")
        .tempdir_in(out)
        .with_context(|| format!("creating a temporary folder in {}", out.display()))?;
    let total_ms: u64 = todo.iter().map(|j| expected_ms(j, construction)).sum();
    let bar = ProgressBar::new(total_ms.max(1));
    bar.set_style(bar_style());
    bar.set_message(format!("0/{} runs", todo.len()));
    bar.enable_steady_tick(Duration::from_secs(1));

    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel();
    let mut records = Vec::new();
    let mut failures = Vec::new();
    let result = std::thread::scope(|scope| {
        for _ in 0..workers.min(todo.len()) {
            let tx = tx.clone();
            let (next, tmp) = (&next, tmp.path());
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = todo.get(i) else { break };
                    let key = (job.instance.dataset.clone(), job.instance.name.clone());
                    let result = solver.run(job, savings[&key], tmp, out);
                    if tx.send((i, result)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for (done, (i, result)) in rx.into_iter().enumerate() {
            let job = &todo[i];
            match result {
                Ok(record) => {
                    if let Err(e) = append_jsonl(&runs_path, &record) {
                        stop.store(true, Ordering::Relaxed);
                        return Err(anyhow::Error::from(e).context("recording a run"));
                    }
                    bar.suspend(|| eprintln!("{}", describe(&record)));
                    records.push(record);
                }
                Err(e) if !stop.load(Ordering::Relaxed) => {
                    let what = format!(
                        "{}/{} {} seed {}",
                        job.instance.dataset, job.instance.name, job.method, job.seed
                    );
                    bar.suspend(|| eprintln!("FAILED {what}: {e}"));
                    failures.push((job.clone(), e.to_string()));
                }
                Err(_) => {} // interrupted: not recorded, redone on the next run
            }
            bar.inc(expected_ms(job, construction));
            bar.set_message(format!("{}/{} runs", done + 1, todo.len()));
        }
        Ok(())
    });
    bar.finish_and_clear();
    result?;
    Ok((records, failures))
}

/// Writes summary.md and summary.json for the runs of `jobs` found in `records`; returns the
/// Markdown.
fn write_summary(
    out: &Path,
    jobs: &[Job],
    records: &[RunRecord],
    methods: &[String],
) -> anyhow::Result<String> {
    let wanted: HashSet<RunKey> = jobs.iter().map(Job::key).collect();
    let mine: Vec<RunRecord> = records
        .iter()
        .filter(|r| wanted.contains(&r.key()))
        .cloned()
        .collect();
    let mut summary = summarise(&mine, methods);
    summary.command = Some(command_line());
    let md = markdown(&summary);
    nrr_data::write_file_atomic(&out.join(SUMMARY_MD), md.as_bytes())?;
    let json = serde_json::to_string_pretty(&summary)?;
    nrr_data::write_file_atomic(&out.join(SUMMARY_JSON), json.as_bytes())?;
    Ok(md)
}

/// Runs `nrr bench`.
pub fn run(args: Args) -> anyhow::Result<()> {
    check_args(&args)?;
    let methods = resolve_methods(&args)?;
    let seeds = dedup(&args.seeds);
    let instances = load_instances(&args)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating the results folder {}", args.out.display()))?;
    nrr_data::check_writable(&args.out.join(RUNS_FILE)).with_context(|| {
        format!(
            "the results folder {} cannot be written",
            args.out.display()
        )
    })?;
    let exe = std::env::current_exe().context("finding the nrr binary")?;
    // A stop request is passed on to the runs in flight, which stop and are not recorded.
    let stop = crate::signals::stop_flag()?;
    let solver = Solver::new(exe).with_cancel(stop.clone());

    let runs_path = args.out.join(RUNS_FILE);
    let existing = read_jsonl::<RunRecord>(&runs_path)?;
    warn_bad_lines(&runs_path, &existing.bad_lines);
    let mut found = existing.values;
    for dir in &args.include {
        let path = dir.join(RUNS_FILE);
        if !path.is_file() {
            bail!("--include {}: no {RUNS_FILE} in it", dir.display());
        }
        let other = read_jsonl::<RunRecord>(&path)?;
        warn_bad_lines(&path, &other.bad_lines);
        found.extend(other.values);
    }
    let (mut records, repeated) = first_per_key(found);
    if repeated > 0 {
        eprintln!(
            "warning: {repeated} record(s) of {} or the --include folders repeat a run already \
             recorded; the first of each is used",
            runs_path.display()
        );
    }
    let budget = args.budget;
    let mut jobs = all_jobs(
        &instances,
        &methods.list,
        &seeds,
        |i| budget.seconds(i.n),
        &args.solve_args,
    );
    if let Some(shard) = args.shard {
        jobs = shard.select(&jobs);
        eprintln!("nrr bench: shard {shard}: {} of the runs", jobs.len());
    }
    let todo = pending(&jobs, &records);
    let expected_s = todo
        .iter()
        .map(|j| expected_ms(j, &methods.construction))
        .sum::<u64>() as f64
        / 1000.0;
    eprintln!(
        "nrr bench: {} instances × {} methods × {} seeds = {} runs; {} already in {}, {} to run \
         (~{:.0} s of budgets, --jobs {})",
        instances.len(),
        methods.list.len(),
        seeds.len(),
        jobs.len(),
        jobs.len() - todo.len(),
        runs_path.display(),
        todo.len(),
        expected_s,
        args.jobs
    );

    let mut failures = Vec::new();
    if !todo.is_empty() {
        // The savings reference only of the instances this invocation runs.
        let needed: HashSet<(&str, &str)> = todo
            .iter()
            .map(|j| (j.instance.dataset.as_str(), j.instance.name.as_str()))
            .collect();
        let used: Vec<BenchInstance> = instances
            .iter()
            .filter(|i| needed.contains(&(i.dataset.as_str(), i.name.as_str())))
            .cloned()
            .collect();
        let savings = savings_costs(&solver, &used, &args.out.join(SAVINGS_FILE))?;
        let (new, failed) = run_jobs(
            &solver,
            &todo,
            &methods.construction,
            &savings,
            &args.out,
            args.jobs,
            &stop,
        )?;
        records.extend(new);
        failures = failed;
    }

    let md = write_summary(&args.out, &jobs, &records, &methods.labels())?;
    let tables = md.split("\n## Per instance").next().unwrap_or(&md);
    println!("{}", tables.trim_end());
    println!(
        "\nsummary: {} and {}",
        args.out.join(SUMMARY_MD).display(),
        args.out.join(SUMMARY_JSON).display()
    );

    let left = pending(&jobs, &records).len();
    if stop.load(Ordering::Relaxed) {
        bail!("interrupted with {left} runs not done; rerun the same command to resume");
    }
    if !failures.is_empty() {
        let list: Vec<String> = failures
            .iter()
            .map(|(j, e)| {
                format!(
                    "  {}/{} {} seed {}: {e}",
                    j.instance.dataset, j.instance.name, j.method, j.seed
                )
            })
            .collect();
        bail!(
            "{} runs failed (not recorded; rerun to retry):\n{}",
            failures.len(),
            list.join("\n")
        );
    }
    Ok(())
}
