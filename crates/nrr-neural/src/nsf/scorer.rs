//! [`NsfScorer`]: the neural scoring function as an engine [`Scorer`].

use super::features::{NodeGraph, sg_features, sg_members};
use super::model::NsfModel;
use crate::error::NeuralError;
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Problem, ScoreContext, Scorer, SolverRng, StrategyError, SubGraph, WorkingSolution,
};
use nrr_heuristics::PotentialScorer;
use ort::value::Tensor;
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::hash::{DefaultHasher, Hash, Hasher};
use std::time::{Duration, Instant};

/// The node embeddings of one instance, kept while the scorer sees that instance.
struct Cached {
    fingerprint: u64,
    graph: NodeGraph,
    embeddings: Tensor<f32>,
}

/// Time and call counts of an [`NsfScorer`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct NsfStats {
    /// Node-encoder runs (one per instance seen, unless the cache is off).
    pub encodes: u64,
    /// SG-head runs.
    pub heads: u64,
    /// Time spent building node graphs and running the encoder.
    pub encode_time: Duration,
    /// Time spent on SG features and the head.
    pub head_time: Duration,
}

/// Scores SGs with a trained neural scoring function ([`NsfModel`]).
///
/// Node embeddings depend only on the instance: they are computed on the first call for an
/// instance and reused while the same instance comes back (recognised by a fingerprint of its
/// coordinates, demands and capacity). Every call then computes the SGs' meta features and
/// runs the SG head once on the padded batch of all SGs.
///
/// On an instance without coordinates, or if inference fails or gives a non-finite score, the
/// call returns the [`NeuralError`] (and the run ends with it). To answer such calls with
/// another scorer instead, wrap it in a [`FallbackScorer`](nrr_core::FallbackScorer), e.g.
/// `FallbackScorer::new(nsf, PotentialScorer::default())` (`kind = "fallback"` in a
/// configuration).
pub struct NsfScorer {
    model: NsfModel,
    signals: PotentialScorer,
    cache: Option<Cached>,
    use_cache: bool,
    exploration: f64,
    stats: NsfStats,
}

impl std::fmt::Debug for NsfScorer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NsfScorer")
            .field("model", &self.model)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// Parameters of [`NsfScorer`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NsfParams {
    /// The model, not empty: a shipped model's name (e.g. `nsf-sisr`, the default) or the path
    /// prefix of `<prefix>.json` and its two ONNX graphs, as the caller's model finder resolves
    /// it (`nrr_config::Resources`; [`NsfScorer::new`] takes the loaded model).
    pub model: String,
    /// Random exploration, >= 0 (default 0: the model's scores as they are): `W · σ · U[0, 1)`
    /// is added to every score, σ the standard deviation of the call's scores, the noise drawn
    /// from the run's random stream, so runs stay reproducible.
    pub exploration: f64,
}

impl Default for NsfParams {
    fn default() -> Self {
        Self {
            model: "nsf-sisr".into(),
            exploration: 0.0,
        }
    }
}

impl Params for NsfParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        if self.model.is_empty() {
            return Err(c.fail("model", "must name a model"));
        }
        c.non_negative("exploration", self.exploration)
    }
}

impl NsfScorer {
    /// A scorer running `model` with `params` (their `model` names it; it is not read here)
    /// and the embedding cache on, or the first value out of range.
    pub fn new(model: NsfModel, params: NsfParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            model,
            signals: PotentialScorer::default(),
            cache: None,
            use_cache: true,
            exploration: params.exploration,
            stats: NsfStats::default(),
        })
    }

    /// Turns the embedding cache off (`false`: the encoder runs on every call; for tests and
    /// timing only, the scores are the same).
    pub fn with_cache(mut self, on: bool) -> Self {
        self.use_cache = on;
        self
    }

    /// Call counts and time spent.
    pub fn stats(&self) -> NsfStats {
        self.stats
    }

    /// The loaded model.
    pub fn model(&self) -> &NsfModel {
        &self.model
    }

    fn fingerprint(problem: &Problem) -> u64 {
        let inst = problem.instance();
        let mut h = DefaultHasher::new();
        inst.name().hash(&mut h);
        inst.capacity().hash(&mut h);
        inst.demands().hash(&mut h);
        for p in inst.coords() {
            p.x.to_bits().hash(&mut h);
            p.y.to_bits().hash(&mut h);
        }
        h.finish()
    }

    /// Fills the cache with the embeddings of `problem` unless it holds them already.
    fn ensure_embeddings(&mut self, problem: &Problem) -> Result<(), NeuralError> {
        let fingerprint = Self::fingerprint(problem);
        let hit = self.use_cache
            && self
                .cache
                .as_ref()
                .is_some_and(|c| c.fingerprint == fingerprint);
        if !hit {
            let t = Instant::now();
            let graph = NodeGraph::new(problem.instance(), self.model.info().k)?;
            let embeddings = self
                .model
                .encode(graph.nodes, &graph.features, &graph.knn)?;
            self.stats.encodes += 1;
            self.stats.encode_time += t.elapsed();
            self.cache = Some(Cached {
                fingerprint,
                graph,
                embeddings,
            });
        }
        Ok(())
    }

    fn try_score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
    ) -> Result<Vec<f64>, NeuralError> {
        self.ensure_embeddings(problem)?;
        let t = Instant::now();
        let cached = self.cache.as_ref().expect("filled above");
        let features = sg_features(
            problem,
            state,
            subgraphs,
            context,
            &cached.graph,
            &mut self.signals,
        );
        let (members, mask, width) = sg_members(state, subgraphs);
        let result = self.model.head(
            &cached.embeddings,
            subgraphs.len(),
            width,
            &members,
            &mask,
            &features,
        );
        self.stats.heads += 1;
        self.stats.head_time += t.elapsed();
        let scores: Vec<f64> = result?.into_iter().map(f64::from).collect();
        if scores.iter().any(|s| !s.is_finite()) {
            return Err(ort::Error::new("the NSF head returned a non-finite score").into());
        }
        Ok(scores)
    }
}

impl Scorer for NsfScorer {
    fn name(&self) -> &str {
        "nsf"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        if subgraphs.is_empty() {
            return Ok(Vec::new());
        }
        let mut scores = self.try_score(problem, state, subgraphs, context)?;
        explore(&mut scores, self.exploration, rng);
        Ok(scores)
    }
}

/// Adds `weight · σ · U[0, 1)` to every score (σ their standard deviation), drawn from the
/// run's stream; nothing, and no draw, at weight 0. The exploration of both learned scorers.
pub(crate) fn explore(scores: &mut [f64], weight: f64, rng: &mut SolverRng) {
    if weight <= 0.0 || scores.is_empty() {
        return;
    }
    let n = scores.len() as f64;
    let mean = scores.iter().sum::<f64>() / n;
    let var = scores.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n;
    let amplitude = weight * var.sqrt();
    for s in scores {
        *s += amplitude * rng.random::<f64>();
    }
}
