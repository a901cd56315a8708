//! `nrr sg-data`: training data for the neural scoring function.
//!
//! Runs a loop method (the shared configuration flags: `--method`, default nrr-heuristic,
//! `--config`, `--set`, `--scorer` …) on each instance for a fixed number of iterations, and,
//! every `--every` iterations, recreates **every** candidate SG with the run's own recreate
//! step as configured, recording the SG's features, the score the run's own scorer gave it and
//! the improvement achieved. One `.npz` per instance (format in `training/README.md`); an
//! instance whose file exists is skipped, so a killed run resumes.

use crate::npz_out;
use crate::run_spec::{ConfigArgs, RunSpec, StopRule};
use anyhow::{Context, bail};
use ndarray::{Array1, ArrayView2};
use nrr_config::SearchConfig;
use nrr_core::{Problem, Scorer};
use nrr_neural::nsf::features::{NODE_FEATURES, NodeGraph, SG_FEATURES};
use nrr_neural::nsf::labels::{LabelSchedule, LabelledSgs, LabellingScorer};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Neighbours per node of the kNN graph stored with the data (the paper's K = 25).
const DATA_K: usize = 25;

/// The scorer kinds of `meta[3]`, by their code: the scorer that chose the labelled run's SGs
/// (`by-count`: nrr-heuristic's own, random on calls outside its `min_candidates` to `max_candidates` SGs).
const SCORER_CODES: [&str; 4] = ["random", "potential", "nsf", "by-count"];
/// The recreate kinds of `meta[4]`, by their code: the recreate step whose gains are the labels.
const RECREATE_CODES: [&str; 2] = ["sisr", "pomo"];

/// Arguments of `nrr sg-data`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Instance files (`.vrp`), e.g. made by `nrr generate`; never the evaluation sets.
    #[arg(long, num_args = 1.., required = true)]
    instances: Vec<PathBuf>,
    /// The run whose SGs are labelled: a loop method whose scorer (random, potential, nsf or
    /// nrr-heuristic's by-count) chooses the SGs of the run and whose recreate step (sisr or pomo), as configured,
    /// labels every candidate.
    #[command(flatten)]
    config: ConfigArgs,
    /// Engine iterations per instance.
    #[arg(long, default_value_t = 60)]
    iterations: u64,
    /// Label the SGs of every this-many-th iteration (from iteration 0).
    #[arg(long, default_value_t = 3)]
    every: u64,
    /// At most this many labelled iterations per instance.
    #[arg(long, default_value_t = 20)]
    max_groups: usize,
    /// Seed of the engine (and, mixed with the iteration, of the labelling).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder: one `<instance>.npz` per instance.
    #[arg(long)]
    out: PathBuf,
}

/// The code of `kind` in `codes` (its index), or an error naming the section and the kinds the
/// data can record.
fn code(codes: &[&str], section: &str, kind: &str, method: &str) -> anyhow::Result<i64> {
    match codes.iter().position(|c| *c == kind) {
        Some(i) => Ok(i as i64),
        None => bail!(
            "sg-data runs with a {} {section} only, not with {kind} ({method})",
            codes.join(" or ")
        ),
    }
}

/// The run's loop and its `meta` codes (scorer, recreate).
fn labelled_loop(spec: &RunSpec) -> anyhow::Result<(&SearchConfig, [i64; 2])> {
    let Some(search) = &spec.config.search else {
        bail!(
            "sg-data labels the SGs of a loop method, and {} only constructs",
            spec.name
        );
    };
    let scorer = code(&SCORER_CODES, "scorer", search.scorer.kind(), &spec.name)?;
    let recreate = code(
        &RECREATE_CODES,
        "recreate",
        search.recreate.kind(),
        &spec.name,
    )?;
    Ok((search, [scorer, recreate]))
}

/// Runs `nrr sg-data`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.iterations == 0 || args.every == 0 || args.max_groups == 0 {
        bail!("--iterations, --every and --max-groups must be at least 1");
    }
    let stop = StopRule {
        time: None,
        iterations: Some(args.iterations),
    };
    let spec = RunSpec::resolve(&args.config, stop, args.seed)?;
    let (search, codes) = labelled_loop(&spec)?;
    let resources = &spec.resources;
    npz_out::prepare(&args.out)?;
    for path in &args.instances {
        let Some((stem, target)) = npz_out::target(&args.out, path)? else {
            continue;
        };
        let started = Instant::now();
        let instance = nrr_data::read_vrp(path)?;
        let problem = Problem::new(instance);
        let graph = NodeGraph::new(problem.instance(), DATA_K)
            .with_context(|| format!("node graph of {}", path.display()))?;
        let labeller = search
            .recreate
            .build(resources)
            .with_context(|| format!("the recreate step of {}", spec.name))?;
        let inner: Box<dyn Scorer> = search
            .scorer
            .build(resources)
            .with_context(|| format!("the scorer of {}", spec.name))?;
        let mut scorer = LabellingScorer::new(
            inner,
            labeller,
            graph.clone(),
            LabelSchedule {
                every: args.every,
                max_groups: args.max_groups,
            },
            spec.seed,
        );
        let engine = spec
            .config
            .engine(&problem, resources)?
            .with_scorer(&mut scorer)
            .with_stop(spec.stop.stop(started.elapsed(), None))
            .with_seed(spec.seed);
        let result = engine
            .run()
            .with_context(|| format!("labelling {} failed", path.display()))?;
        let data = scorer.into_data();
        let run_codes = [spec.seed as i64, codes[0], codes[1]];
        write_npz(&target, &problem, &graph, &data, run_codes)?;
        let gains: f64 = data.gain.iter().sum();
        eprintln!(
            "{stem}: {} customers, {} SGs in {} labelled iterations, mean gain {:.1}, \
             cost {:.0} -> {:.0}, {:.1} s",
            problem.instance().num_customers(),
            data.len(),
            data.groups,
            gains / data.len().max(1) as f64,
            result.initial_cost,
            result.cost,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Writes the arrays of one instance into `target` ([`npz_out::write`]); `run_codes` (seed,
/// scorer, recreate) end `meta`.
fn write_npz(
    target: &Path,
    problem: &Problem,
    graph: &NodeGraph,
    data: &LabelledSgs,
    run_codes: [i64; 3],
) -> anyhow::Result<()> {
    let sgs = data.len();
    // Views of the vectors: nothing is copied before it is written.
    fn matrix(rows: usize, cols: usize, v: &[f32]) -> ArrayView2<'_, f32> {
        ArrayView2::from_shape((rows, cols), v).expect("consistent lengths")
    }
    npz_out::write(target, |npz| {
        npz.add_array(
            "node_feat",
            &matrix(graph.nodes, NODE_FEATURES.len(), &graph.features),
        )?;
        npz.add_array(
            "knn",
            &ArrayView2::from_shape((graph.nodes, graph.k), &graph.knn[..]).expect("k per node"),
        )?;
        npz.add_array("sg_feat", &matrix(sgs, SG_FEATURES.len(), &data.features))?;
        npz_out::add_columns(
            npz,
            [
                ("group", &data.group),
                ("iteration", &data.iteration),
                ("members", &data.members),
                ("offsets", &data.offsets),
            ],
        )?;
        npz_out::add_columns(
            npz,
            [
                ("gain", &data.gain),
                ("cost_per_customer", &data.cost_per_customer),
                ("sg_cost", &data.sg_cost),
                ("inner_score", &data.inner_score),
            ],
        )?;
        let inst = problem.instance();
        let meta = Array1::from(vec![
            inst.num_customers() as i64,
            i64::from(inst.capacity()),
            run_codes[0],
            run_codes[1],
            run_codes[2],
        ]);
        npz.add_array("meta", &meta)
    })
}
