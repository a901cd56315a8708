//! The methods of `nrr solve`: the heuristic ones of `nrr_heuristics::methods` plus `nrr`,
//! which needs a POMO model (`nrr-neural`) and so cannot live in that crate.

use anyhow::Context;
use nrr_core::{Observer, Problem, RunResult, Stop};
use nrr_heuristics::methods::{self, Method};
use nrr_neural::{BackendKind, PomoModel, PomoRecreate, ScorerKind};
use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;

/// A method name accepted by `nrr solve --method`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveMethod {
    /// A method of `nrr_heuristics::methods`.
    Heuristic(Method),
    /// The paper's NRR: savings, sweep SGs, POMO recreate, disjoint selection, SA.
    Nrr,
}

impl FromStr for SolveMethod {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "nrr" {
            return Ok(SolveMethod::Nrr);
        }
        s.parse().map(SolveMethod::Heuristic).map_err(|_| {
            let names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
            format!(
                "unknown method {s:?}; expected one of {}, nrr",
                names.join(", ")
            )
        })
    }
}

impl fmt::Display for SolveMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveMethod::Heuristic(m) => m.fmt(f),
            SolveMethod::Nrr => f.write_str("nrr"),
        }
    }
}

/// The options of the neural method (ignored by the others).
#[derive(clap::Args, Debug)]
pub struct NeuralArgs {
    /// POMO model for `--method nrr`: path prefix of `<prefix>.json` and its two ONNX graphs
    /// [default: the shipped pomo-n100 (trained at n = 100, partly on sub-graph-shaped
    /// instances) from $NRR_MODELS, else models/ beside the binary, ../share/nrr/models, the
    /// repository of a binary in target/, or ./models]
    #[arg(long)]
    model: Option<PathBuf>,
    /// Inference backend of the neural parts (`--method nrr`, `--scorer nsf`): tract (built
    /// in) or onnxruntime.
    #[arg(long, default_value = "tract")]
    backend: BackendKind,
    /// ONNX Runtime library for `--backend onnxruntime` (libonnxruntime.so.1.31.1 from the
    /// PyPI wheel onnxruntime==1.31.1) [default: $ORT_DYLIB_PATH]
    #[arg(long)]
    ort_lib: Option<PathBuf>,
    /// Customers per sub-graph for `--method nrr` (the paper's n_target).
    #[arg(long, default_value_t = nrr_neural::methods::NRR_SG_TARGET, value_name = "N")]
    sg_target: usize,
    /// POMO start customers per sub-graph for `--method nrr` [default: all]
    #[arg(long, value_name = "K")]
    pomo_starts: Option<usize>,
    /// Sampled instead of greedy POMO decoding for `--method nrr`: this many rollouts per
    /// sub-graph (and per augmented copy).
    #[arg(long, value_name = "N")]
    pomo_samples: Option<usize>,
    /// Also decode the 8 symmetric copies of every sub-graph (×8 work) for `--method nrr`.
    #[arg(long)]
    pomo_aug: bool,
    /// Improve the K cheapest rollouts of every sub-graph with a local search (relocate, swap,
    /// 2-opt, 2-opt*) before choosing, for `--method nrr` [default: 0, the model's tours as
    /// they are]
    #[arg(long, value_name = "K", default_value_t = 0)]
    pomo_polish: usize,
}

/// The SG scorer of the loop methods.
#[derive(clap::Args, Debug)]
pub struct ScorerArgs {
    /// SG scorer of a loop method (rr, nrr-heuristic, nrr): random, potential or nsf
    /// [default: the method's own: random for rr and nrr-heuristic, potential for nrr]
    #[arg(long)]
    scorer: Option<ScorerKind>,
    /// Neural scoring function for `--scorer nsf`: path prefix of `<prefix>.json` and its two
    /// ONNX graphs [default: the shipped nsf-sisr (trained on the SISR sub-solver's
    /// improvements), found as for --model]
    #[arg(long, value_name = "PREFIX")]
    nsf_model: Option<PathBuf>,
    /// Random exploration of `--scorer nsf`: W · (std of the scores) · U[0, 1) added to each
    /// score.
    #[arg(long, value_name = "W", default_value_t = 0.0)]
    nsf_exploration: f64,
}

/// The scorer asked for, if any.
fn chosen_scorer(
    method: SolveMethod,
    scorer: &ScorerArgs,
    neural: &NeuralArgs,
) -> anyhow::Result<Option<Box<dyn nrr_core::Scorer>>> {
    if let SolveMethod::Heuristic(m) = method
        && m.is_construction()
    {
        if scorer.scorer.is_some() || scorer.nsf_model.is_some() || scorer.nsf_exploration != 0.0 {
            anyhow::bail!("--scorer and --nsf-* apply to loop methods only, not to {m}");
        }
        return Ok(None);
    }
    let Some(kind) = scorer.scorer else {
        if scorer.nsf_model.is_some() || scorer.nsf_exploration != 0.0 {
            anyhow::bail!("--nsf-model and --nsf-exploration need --scorer nsf");
        }
        return Ok(None);
    };
    if kind != ScorerKind::Nsf && scorer.nsf_model.is_some() {
        anyhow::bail!("--nsf-model applies to --scorer nsf only, not to --scorer {kind}");
    }
    let path = match &scorer.nsf_model {
        Some(path) => path.clone(),
        None if kind == ScorerKind::Nsf => crate::models::find_model("nsf-sisr")?,
        None => PathBuf::new(), // not read by the other scorers
    };
    let backend = neural.backend.resolve(neural.ort_lib.as_deref())?;
    if !(scorer.nsf_exploration.is_finite() && scorer.nsf_exploration >= 0.0) {
        anyhow::bail!("--nsf-exploration must be a number >= 0");
    }
    if kind != ScorerKind::Nsf && scorer.nsf_exploration != 0.0 {
        anyhow::bail!("--nsf-exploration applies to --scorer nsf only");
    }
    let built = nrr_neural::methods::scorer(kind, &path, &backend, scorer.nsf_exploration)
        .with_context(|| format!("loading the NSF model {}", path.display()))?;
    Ok(Some(built))
}

/// Runs `method` on `problem` until `stop` and returns the validated best solution.
pub fn solve<'a>(
    method: SolveMethod,
    neural: &NeuralArgs,
    scorer_args: &ScorerArgs,
    problem: &'a Problem,
    stop: Stop,
    seed: u64,
    observers: Vec<Box<dyn Observer + 'a>>,
) -> anyhow::Result<RunResult> {
    let scorer = chosen_scorer(method, scorer_args, neural)?;
    let SolveMethod::Heuristic(method) = method else {
        if neural.sg_target == 0 || neural.pomo_starts == Some(0) || neural.pomo_samples == Some(0)
        {
            anyhow::bail!("--sg-target, --pomo-starts and --pomo-samples must be at least 1");
        }
        let path = match &neural.model {
            Some(path) => path.clone(),
            None => crate::models::find_model("pomo-n100")?,
        };
        let backend = neural.backend.resolve(neural.ort_lib.as_deref())?;
        let model = PomoModel::load(&path, &backend)
            .with_context(|| format!("loading the POMO model {}", path.display()))?;
        let mut recreate = PomoRecreate::new(model)
            .with_augmentation(neural.pomo_aug)
            .with_polish(neural.pomo_polish);
        if let Some(k) = neural.pomo_starts {
            recreate = recreate.with_starts(k);
        }
        if let Some(n) = neural.pomo_samples {
            recreate = recreate.sampling(n);
        }
        let mut engine =
            nrr_neural::methods::engine_with_target(problem, recreate, neural.sg_target);
        if let Some(s) = scorer {
            engine = engine.with_scorer(s);
        }
        for o in observers {
            engine = engine.add_observer(o);
        }
        return Ok(engine.with_stop(stop).with_seed(seed).run()?);
    };
    // `chosen_scorer` gives a scorer for loop methods only, which all have an engine.
    let engine = scorer.and_then(|s| methods::engine(method, problem).map(|e| e.with_scorer(s)));
    match engine {
        Some(mut engine) => {
            for o in observers {
                engine = engine.add_observer(o);
            }
            Ok(engine.with_stop(stop).with_seed(seed).run()?)
        }
        None => Ok(methods::solve(method, problem, stop, seed, observers)?),
    }
}
