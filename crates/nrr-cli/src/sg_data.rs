//! `nrr sg-data`: training data for the neural scoring function.
//!
//! Runs the method of the `--recreate` step (`nrr-heuristic` for SISR, `nrr` for POMO) on each
//! instance for a fixed number of iterations, its SGs chosen by the `--drive` scorer, and, every
//! `--every` iterations, recreates **every** candidate SG with the method's own recreate step,
//! recording the SG's features and the improvement achieved. One `.npz` per instance (format
//! in `training/README.md`); an instance whose file exists is skipped, so a killed run resumes.

use anyhow::{Context, bail};
use ndarray::{Array1, ArrayView1, ArrayView2};
use ndarray_npy::NpzWriter;
use nrr_config::sections::{NsfParams, PotentialParams, RecreateConfig, ScorerConfig};
use nrr_config::{NRR_HEURISTIC_SISR_PER_CUSTOMER, Preset, Resources, SolverConfig};
use nrr_core::{Problem, Recreate, Scorer, Stop};
use nrr_heuristics::{IterationBudget, SisrParams, SisrRecreate};
use nrr_neural::BackendKind;
use nrr_neural::nsf::features::{NODE_FEATURES, NodeGraph, SG_FEATURES};
use nrr_neural::nsf::labels::{LabelSchedule, LabelledSgs, LabellingScorer};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Neighbours per node of the kNN graph stored with the data (the paper's K = 25).
const DATA_K: usize = 25;

/// Arguments of `nrr sg-data`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Instance files (`.vrp`), e.g. made by `nrr generate`; never the evaluation sets.
    #[arg(long, num_args = 1.., required = true)]
    instances: Vec<PathBuf>,
    /// The recreate method whose improvements are recorded, and the method that is run:
    /// `sisr` (nrr-heuristic's sub-solver at its budget per customer, in an nrr-heuristic run)
    /// or `pomo` (nrr's POMO model, in an nrr run).
    #[arg(long, value_enum, default_value_t = Labeller::Sisr)]
    recreate: Labeller,
    /// With `--recreate pomo`: the POMO model of the run and of its labels, a shipped name or
    /// a path prefix [default: nrr's, pomo-n100].
    #[arg(long)]
    pomo_model: Option<String>,
    /// Inference backend of the learned parts (POMO, a `--drive nsf` model): tract (built in)
    /// or onnxruntime [default: tract].
    #[arg(long)]
    backend: Option<BackendKind>,
    /// ONNX Runtime library for `--backend onnxruntime` [default: $ORT_DYLIB_PATH].
    #[arg(long)]
    ort_lib: Option<PathBuf>,
    /// The scorer that chooses the SGs of the run being labelled (which solutions the labels
    /// are taken in): `random` (nrr-heuristic's own), `potential`, or `nsf` (a learned model,
    /// e.g. to label the states a learned scorer leads to).
    #[arg(long, value_enum, default_value_t = Drive::Random)]
    drive: Drive,
    /// With `--drive nsf`: the model, a shipped name or a path prefix.
    #[arg(long)]
    nsf_model: Option<String>,
    /// With `--drive nsf`: exploration noise, W · (std of the scores) · U[0, 1) per score.
    #[arg(long)]
    nsf_exploration: Option<f64>,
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

/// The recreate steps `--recreate` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Labeller {
    /// The SISR sub-solver, in nrr-heuristic's loop.
    Sisr,
    /// The POMO construction model, in nrr's loop.
    Pomo,
}

impl Labeller {
    /// The method whose loop is run and whose recreate step labels.
    fn preset(self) -> Preset {
        match self {
            Labeller::Sisr => Preset::NrrHeuristic,
            Labeller::Pomo => Preset::Nrr,
        }
    }

    /// The code stored in the data (`meta[4]`): 0 SISR, 1 POMO.
    fn code(self) -> i64 {
        match self {
            Labeller::Sisr => 0,
            Labeller::Pomo => 1,
        }
    }
}

/// The scorers `--drive` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Drive {
    /// Uniform random scores (nrr-heuristic's scorer).
    Random,
    /// The hand-made potential score.
    Potential,
    /// A learned NSF model (`--nsf-model`, `--nsf-exploration`).
    Nsf,
}

impl Drive {
    /// The code stored in the data (`meta[3]`): 0 random, 1 potential, 2 NSF.
    fn code(self) -> i64 {
        match self {
            Drive::Random => 0,
            Drive::Potential => 1,
            Drive::Nsf => 2,
        }
    }
}

impl Args {
    /// The `--drive` scorer as a configuration section (NSF flags only with `--drive nsf`; its
    /// values are checked when it is built).
    fn drive_config(&self) -> anyhow::Result<ScorerConfig> {
        if self.drive != Drive::Nsf && (self.nsf_model.is_some() || self.nsf_exploration.is_some())
        {
            bail!("--nsf-model and --nsf-exploration apply to --drive nsf only");
        }
        Ok(match self.drive {
            Drive::Random => ScorerConfig::Random,
            Drive::Potential => ScorerConfig::Potential(PotentialParams::default()),
            Drive::Nsf => {
                let mut params = NsfParams::default();
                if let Some(model) = &self.nsf_model {
                    params.model.clone_from(model);
                }
                if let Some(w) = self.nsf_exploration {
                    params.exploration = w;
                }
                ScorerConfig::Nsf(params)
            }
        })
    }

    /// The method run: the preset of the `--recreate` step, its POMO model `--pomo-model`.
    fn method(&self) -> SolverConfig {
        let mut config = self.recreate.preset().config();
        if let (Some(model), Some(search)) = (&self.pomo_model, config.search.as_mut())
            && let RecreateConfig::Pomo(params) = &mut search.recreate
        {
            params.model.clone_from(model);
        }
        config
    }

    /// The labelling recreate step: SISR at nrr-heuristic's budget per customer (without the
    /// warm-up and deepening of timed runs: the labelled run has an iteration budget), or the
    /// POMO recreate of the run's `method`.
    fn labeller(
        &self,
        method: &SolverConfig,
        resources: &Resources,
    ) -> anyhow::Result<Box<dyn Recreate>> {
        Ok(match self.recreate {
            Labeller::Sisr => Box::new(SisrRecreate::new(SisrParams {
                iterations: IterationBudget::PerCustomer(NRR_HEURISTIC_SISR_PER_CUSTOMER),
                ..SisrParams::default()
            })?),
            Labeller::Pomo => method
                .search
                .as_ref()
                .context("the nrr preset has no loop")?
                .recreate
                .build(resources)
                .context("the --recreate pomo model")?,
        })
    }

    /// What the learned parts need: the backend (only resolved when one is used) and the
    /// model finder.
    fn resources(&self) -> anyhow::Result<Resources<'static>> {
        let neural = self.recreate == Labeller::Pomo || self.drive == Drive::Nsf;
        if !neural && (self.backend.is_some() || self.ort_lib.is_some()) {
            bail!("--backend and --ort-lib apply to --recreate pomo or --drive nsf only");
        }
        crate::models::resources(neural, self.backend, self.ort_lib.as_deref())
    }
}

/// Runs `nrr sg-data`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.iterations == 0 || args.every == 0 || args.max_groups == 0 {
        bail!("--iterations, --every and --max-groups must be at least 1");
    }
    if args.recreate != Labeller::Pomo && args.pomo_model.is_some() {
        bail!("--pomo-model applies to --recreate pomo only");
    }
    let drive = args.drive_config()?;
    let resources = args.resources()?;
    let method = args.method();
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create the output folder {}", args.out.display()))?;
    nrr_data::check_writable(&args.out.join("probe.npz"))
        .with_context(|| format!("the output folder {} cannot be written", args.out.display()))?;
    for path in &args.instances {
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .with_context(|| format!("{} has no file name", path.display()))?;
        let target = args.out.join(format!("{stem}.npz"));
        if target.exists() {
            eprintln!("{stem}: {} exists, skipped", target.display());
            continue;
        }
        let started = Instant::now();
        let instance = nrr_data::read_vrp(path)?;
        let problem = Problem::new(instance);
        let graph = NodeGraph::new(problem.instance(), DATA_K)
            .with_context(|| format!("node graph of {}", path.display()))?;
        let labeller = args.labeller(&method, &resources)?;
        let inner: Box<dyn Scorer> = drive
            .build(&resources)
            .with_context(|| format!("the --drive scorer for {}", path.display()))?;
        let mut scorer = LabellingScorer::new(
            inner,
            labeller,
            graph.clone(),
            LabelSchedule {
                every: args.every,
                max_groups: args.max_groups,
            },
            args.seed,
        );
        let engine = method
            .engine(&problem, &resources)?
            .with_scorer(&mut scorer)
            .with_stop(Stop::Iterations(args.iterations))
            .with_seed(args.seed);
        let result = engine
            .run()
            .with_context(|| format!("labelling {} failed", path.display()))?;
        let data = scorer.into_data();
        let run_codes = [args.seed as i64, args.drive.code(), args.recreate.code()];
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

/// Writes the arrays of one instance into `target` (through a temporary file, so that a
/// killed run leaves no partial file under the final name); `run_codes` (seed, drive,
/// recreate) end `meta`.
fn write_npz(
    target: &Path,
    problem: &Problem,
    graph: &NodeGraph,
    data: &LabelledSgs,
    run_codes: [i64; 3],
) -> anyhow::Result<()> {
    let dir = target.parent().unwrap_or(Path::new("."));
    let tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot create a file in {}", dir.display()))?;
    let file = tmp.reopen()?;
    let mut npz = NpzWriter::new(std::io::BufWriter::new(file));
    let sgs = data.len();
    let err = |e: ndarray_npy::WriteNpzError| anyhow::anyhow!("writing {}: {e}", target.display());
    // Views of the vectors: nothing is copied before it is written.
    fn matrix(rows: usize, cols: usize, v: &[f32]) -> ArrayView2<'_, f32> {
        ArrayView2::from_shape((rows, cols), v).expect("consistent lengths")
    }
    npz.add_array(
        "node_feat",
        &matrix(graph.nodes, NODE_FEATURES.len(), &graph.features),
    )
    .map_err(err)?;
    npz.add_array(
        "knn",
        &ArrayView2::from_shape((graph.nodes, graph.k), &graph.knn[..]).expect("k per node"),
    )
    .map_err(err)?;
    npz.add_array("sg_feat", &matrix(sgs, SG_FEATURES.len(), &data.features))
        .map_err(err)?;
    let ints: [(&str, &[i64]); 4] = [
        ("group", &data.group),
        ("iteration", &data.iteration),
        ("members", &data.members),
        ("offsets", &data.offsets),
    ];
    for (name, v) in ints {
        npz.add_array(name, &ArrayView1::from(v)).map_err(err)?;
    }
    let floats: [(&str, &[f64]); 4] = [
        ("gain", &data.gain),
        ("cost_per_customer", &data.cost_per_customer),
        ("sg_cost", &data.sg_cost),
        ("inner_score", &data.inner_score),
    ];
    for (name, v) in floats {
        npz.add_array(name, &ArrayView1::from(v)).map_err(err)?;
    }
    let inst = problem.instance();
    let meta = Array1::from(vec![
        inst.num_customers() as i64,
        i64::from(inst.capacity()),
        run_codes[0],
        run_codes[1],
        run_codes[2],
    ]);
    npz.add_array("meta", &meta).map_err(err)?;
    npz.finish().map_err(err)?;
    tmp.persist(target)
        .with_context(|| format!("cannot write {}", target.display()))?;
    Ok(())
}
