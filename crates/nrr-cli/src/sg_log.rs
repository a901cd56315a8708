//! `nrr sg-log`: training data for the learned delegate from the SGs a run recreated.
//!
//! Runs a loop method (the shared configuration flags) on each instance under `--time` and/or
//! `--iterations`, and records, for every SG the run itself recreated, its trial features
//! ([`nrr_heuristics::TrialFeatures`], computed at the call that chose it) and what its
//! recreation gained. Driven by random scores (nrr-heuristic's own below 300 candidate SGs, as
//! on every training instance of `training/delegate`), the recorded SGs are a uniform sample
//! of the candidates; driven by a learned scorer, they are the states
//! that scorer leads to. No extra recreation is run, so a run costs what the solve costs.
//! One `.npz` per instance (format in `training/README.md`); an instance whose file exists is
//! skipped, so a killed run resumes.

use crate::npz_out;
use crate::run_spec::{ConfigArgs, RunSpec, StopRule};
use anyhow::{Context, bail};
use ndarray::{Array1, ArrayView2};
use nrr_core::{
    Problem, ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError, SubGraph, WorkingSolution,
};
use nrr_heuristics::{TRIAL_FEATURES, TrialFeatures};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `nrr sg-log`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Instance files (`.vrp`), e.g. made by `nrr generate`; never the evaluation sets.
    #[arg(long, num_args = 1.., required = true)]
    instances: Vec<PathBuf>,
    /// The run whose recreated SGs are recorded (a loop method; its scorer chooses them).
    #[command(flatten)]
    config: ConfigArgs,
    /// Wall-time budget per instance in seconds (the run's progress counts time).
    #[arg(long)]
    time: Option<f64>,
    /// Iteration budget per instance (alone: progress counts iterations, runs reproducible).
    #[arg(long)]
    iterations: Option<u64>,
    /// Seed of the runs.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder: one `<instance>.npz` per instance.
    #[arg(long)]
    out: PathBuf,
}

/// What the recorder keeps of every recreated SG.
#[derive(Debug, Default)]
struct Records {
    features: Vec<f32>,
    gain: Vec<f64>,
    sg_cost: Vec<f64>,
    customers: Vec<i64>,
    group: Vec<i64>,
    iteration: Vec<i64>,
    candidates: Vec<i64>,
    groups: i64,
}

/// The run's scorer, with the trial features of each call's SGs kept until the engine reports
/// which were recreated and what they gained.
struct Recorder<'a> {
    inner: Box<dyn Scorer + 'a>,
    features: TrialFeatures,
    pending: Vec<f32>,
    iteration: u64,
    data: Records,
}

impl Scorer for Recorder<'_> {
    fn name(&self) -> &str {
        "recorder"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        self.pending = self.features.features(problem, state, subgraphs, context);
        self.iteration = context.iteration;
        self.inner.score(problem, state, subgraphs, context, rng)
    }

    fn observe(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        let width = TRIAL_FEATURES.len();
        let d = &mut self.data;
        for o in outcomes {
            let Some(row) = self
                .pending
                .get(o.subgraph * width..(o.subgraph + 1) * width)
            else {
                continue;
            };
            let g = &subgraphs[o.subgraph];
            d.features.extend_from_slice(row);
            d.gain.push(o.gain);
            d.sg_cost.push(g.cost(state));
            d.customers.push(g.num_customers() as i64);
            d.group.push(d.groups);
            d.iteration.push(self.iteration as i64);
            d.candidates.push(subgraphs.len() as i64);
        }
        d.groups += 1;
        self.features.observe(state, subgraphs, outcomes);
        self.inner.observe(problem, state, subgraphs, outcomes);
    }
}

/// Runs `nrr sg-log`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.time.is_none() && args.iterations.is_none() {
        bail!("give --time, --iterations or both");
    }
    let stop = StopRule {
        time: args.time,
        iterations: args.iterations,
    };
    let spec = RunSpec::resolve(&args.config, stop, args.seed)?;
    let Some(search) = &spec.config.search else {
        bail!(
            "sg-log records the SGs of a loop method, and {} only constructs",
            spec.name
        );
    };
    npz_out::prepare(&args.out)?;
    for path in &args.instances {
        let Some((stem, target)) = npz_out::target(&args.out, path)? else {
            continue;
        };
        let started = Instant::now();
        let problem = Problem::new(nrr_data::read_vrp(path)?);
        let inner = search
            .scorer
            .build(&spec.resources)
            .with_context(|| format!("the scorer of {}", spec.name))?;
        let mut recorder = Recorder {
            inner,
            features: TrialFeatures::new(),
            pending: Vec::new(),
            iteration: 0,
            data: Records::default(),
        };
        let result = spec
            .config
            .engine(&problem, &spec.resources)?
            .with_scorer(&mut recorder)
            .with_stop(spec.stop.stop(started.elapsed(), None))
            .with_seed(spec.seed)
            .run()
            .with_context(|| format!("the run on {} failed", path.display()))?;
        write_npz(&target, &problem, &recorder.data, spec.seed)?;
        let d = &recorder.data;
        let improving = d.gain.iter().filter(|&&g| g > 0.0).count();
        eprintln!(
            "{stem}: {} customers, {} recreated SGs in {} iterations ({improving} improving), \
             cost {:.0} -> {:.0}, {:.1} s",
            problem.instance().num_customers(),
            d.gain.len(),
            d.groups,
            result.initial_cost,
            result.cost,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// Writes the records of one instance into `target` ([`npz_out::write`]).
fn write_npz(target: &Path, problem: &Problem, d: &Records, seed: u64) -> anyhow::Result<()> {
    let rows = d.gain.len();
    let feat = ArrayView2::from_shape((rows, TRIAL_FEATURES.len()), &d.features[..])
        .expect("one row per record");
    npz_out::write(target, |npz| {
        npz.add_array("sg_feat", &feat)?;
        npz_out::add_columns(
            npz,
            [
                ("customers", &d.customers),
                ("group", &d.group),
                ("iteration", &d.iteration),
                ("candidates", &d.candidates),
            ],
        )?;
        npz_out::add_columns(npz, [("gain", &d.gain), ("sg_cost", &d.sg_cost)])?;
        let inst = problem.instance();
        let meta = Array1::from(vec![
            inst.num_customers() as i64,
            i64::from(inst.capacity()),
            seed as i64,
        ]);
        npz.add_array("meta", &meta)
    })
}
