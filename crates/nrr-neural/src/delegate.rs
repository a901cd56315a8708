//! The learned delegate: a regressor of what recreating an SG gains per customer, from the
//! SG's trial history and shape ([`nrr_heuristics::TrialFeatures`]), after *Learning to
//! Delegate* (Li, Yan & Wu, NeurIPS 2021), as an engine [`Scorer`] ([`DelegateScorer`]).
//!
//! `training/delegate/export.py` writes, for a model named `sisr`:
//! - `models/delegate-sisr.json`: feature names, training facts, validation metrics and the
//!   tensor interface;
//! - `models/delegate-sisr.onnx`: `sg_feat f32 [sgs, 15]` (raw; the graph standardises them)
//!   → `score f32 [sgs]` (predicted `ln(1 + g)`, g the gain per customer recreated in per
//!   mille of the solution's cost per customer).

use crate::backend::{Backend, environment};
use crate::error::{NeuralError, Result};
use crate::model::{
    RawGraph, check_session, graph_paths, metadata_path, open_session, open_session_from_memory,
    parse_json, read_text,
};
use crate::online::{OnlineCorrection, delegate_target};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Problem, ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError, SubGraph, WorkingSolution,
};
use nrr_heuristics::{TRIAL_FEATURES, TrialFeatures};
use ort::session::Session;
use ort::value::TensorRef;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::{Duration, Instant};

/// The graph's input names.
pub const DELEGATE_INPUTS: [&str; 1] = ["sg_feat"];

/// The name of the shipped delegate model, whose files (`models/delegate-sisr.json` and
/// `.onnx`, 25 kB) are also compiled into this crate ([`DelegateModel::built_in`]), so the
/// default preset needs no model folder.
pub const BUILT_IN_DELEGATE: &str = "delegate-sisr";

const BUILT_IN_JSON: &str = include_str!("../../../models/delegate-sisr.json");
const BUILT_IN_ONNX: &[u8] = include_bytes!("../../../models/delegate-sisr.onnx");

/// What the metadata says about a delegate model (the parts this crate uses or reports).
#[derive(Debug, Clone, PartialEq)]
pub struct DelegateInfo {
    /// The model's name (`sisr` for `delegate-sisr`).
    pub name: String,
    /// The recreate method whose gains it was trained to predict.
    pub recreate: String,
    /// Validation Spearman rank correlation of predicted and achieved gains (per iteration,
    /// averaged), when the metadata has it.
    pub val_spearman: Option<f64>,
}

impl DelegateInfo {
    /// Parses and checks the text of a delegate model's JSON metadata as
    /// [`DelegateModel::load`] does before it opens the graph; `path` names the file in
    /// errors. Never panics, whatever the text.
    ///
    /// ```
    /// use nrr_neural::delegate::DelegateInfo;
    /// let path = std::path::Path::new("models/delegate-sisr.json");
    /// let text = std::fs::read_to_string(
    ///     std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path),
    /// )?;
    /// assert_eq!(DelegateInfo::from_json(&text, path)?.recreate, "sisr");
    /// assert!(DelegateInfo::from_json("{}", path).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_json(text: &str, path: &Path) -> Result<Self> {
        parse_meta(text, path).map(|(info, _)| info)
    }
}

#[derive(Deserialize)]
struct RawMeta {
    name: String,
    recreate: String,
    file: String,
    features: Vec<String>,
    #[serde(default)]
    validation: Option<RawValidation>,
    tensors: RawGraph,
}

#[derive(Deserialize)]
struct RawValidation {
    #[serde(default)]
    spearman: Option<f64>,
}

fn parse_meta(text: &str, json: &Path) -> Result<(DelegateInfo, RawMeta)> {
    let raw: RawMeta = parse_json(text, json)?;
    let fail = |message: String| NeuralError::Metadata {
        path: json.to_path_buf(),
        message,
    };
    if raw.features != TRIAL_FEATURES {
        return Err(fail(format!(
            "features are {:?}, this build computes {:?}",
            raw.features, TRIAL_FEATURES
        )));
    }
    let names: Vec<&str> = raw.tensors.inputs.iter().map(|t| t.name.as_str()).collect();
    if names != DELEGATE_INPUTS {
        return Err(fail(format!(
            "inputs are {names:?}, expected {DELEGATE_INPUTS:?}"
        )));
    }
    let info = DelegateInfo {
        name: raw.name.clone(),
        recreate: raw.recreate.clone(),
        val_spearman: raw.validation.as_ref().and_then(|v| v.spearman),
    };
    Ok((info, raw))
}

/// An exported delegate model: one ONNX session plus metadata.
pub struct DelegateModel {
    info: DelegateInfo,
    session: Session,
}

impl std::fmt::Debug for DelegateModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DelegateModel")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl DelegateModel {
    /// Loads `<prefix>.json` and the graph it names (relative to the JSON's folder), e.g.
    /// `DelegateModel::load("models/delegate-sisr", &Backend::Tract)`; checks the feature
    /// list and the graph's interface against what this crate feeds.
    pub fn load(prefix: impl AsRef<Path>, backend: &Backend) -> Result<Self> {
        let json = metadata_path(prefix.as_ref());
        let text = read_text(
            &json,
            "the delegate metadata JSON written by training/delegate/export.py",
        )?;
        let (info, raw) = parse_meta(&text, &json)?;
        let [path] = graph_paths(&json, [(&raw.file, "the delegate ONNX graph")])?;
        let env = environment(backend)?;
        let session = open_session(&env, backend, &path)?;
        check_session("delegate", &path, &session, &raw.tensors)?;
        Ok(Self { info, session })
    }

    /// The shipped model [`BUILT_IN_DELEGATE`] from the copy compiled into this crate (the
    /// files of `models/` when it was built), checked as [`Self::load`] checks a file.
    ///
    /// ```
    /// use nrr_neural::{Backend, DelegateModel};
    /// let model = DelegateModel::built_in(&Backend::Tract)?;
    /// assert_eq!(model.info().name, "sisr");
    /// # Ok::<(), nrr_neural::NeuralError>(())
    /// ```
    pub fn built_in(backend: &Backend) -> Result<Self> {
        let json = Path::new("(built in) models/delegate-sisr.json");
        let (info, raw) = parse_meta(BUILT_IN_JSON, json)?;
        let env = environment(backend)?;
        let session = open_session_from_memory(&env, backend, BUILT_IN_ONNX)?;
        let graph = Path::new("(built in) models/delegate-sisr.onnx");
        check_session("delegate", graph, &session, &raw.tensors)?;
        Ok(Self { info, session })
    }

    /// The metadata.
    pub fn info(&self) -> &DelegateInfo {
        &self.info
    }

    /// One score per row of `sg_feat` (`[sgs, 15]`, row-major).
    pub fn predict(&mut self, sgs: usize, sg_feat: &[f32]) -> Result<Vec<f32>> {
        let outputs = self.session.run(ort::inputs![
            "sg_feat" => TensorRef::from_array_view(([sgs, TRIAL_FEATURES.len()], sg_feat))?,
        ])?;
        let value = outputs
            .get("score")
            .ok_or_else(|| ort::Error::new("the delegate graph gave no output score"))?;
        let (shape, data) = value.try_extract_tensor::<f32>()?;
        if shape[..] != [sgs as i64] {
            return Err(ort::Error::new(format!(
                "delegate output score has shape {:?}, expected [{sgs}]",
                &shape[..]
            ))
            .into());
        }
        Ok(data.to_vec())
    }
}

/// Parameters of [`DelegateScorer`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DelegateParams {
    /// The model, not empty: a shipped model's name (`delegate-sisr`, the default) or the path
    /// prefix of `<prefix>.json` and its ONNX graph, as the caller's model finder resolves it.
    pub model: String,
    /// Random exploration, >= 0 (default 0): `W · σ · U[0, 1)` is added to every score, σ the
    /// standard deviation of the call's scores, drawn from the run's random stream.
    pub exploration: f64,
    /// Memory in engine calls of a per-run correction of the model's scores from the gains
    /// the run observes ([`OnlineCorrection`]); 0 (the default) for none, else at least 2.
    /// The correction learns the error against the shipped model's target
    /// ([`delegate_target`]).
    pub online_memory: f64,
}

impl Default for DelegateParams {
    fn default() -> Self {
        Self {
            model: "delegate-sisr".into(),
            exploration: 0.0,
            online_memory: 0.0,
        }
    }
}

impl Params for DelegateParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        if self.model.is_empty() {
            return Err(c.fail("model", "must name a model"));
        }
        c.non_negative("exploration", self.exploration)?;
        if self.online_memory != 0.0
            && !(self.online_memory >= 2.0 && self.online_memory.is_finite())
        {
            return Err(c.fail("online_memory", "must be 0 (off) or a finite number >= 2"));
        }
        Ok(())
    }
}

/// Scores SGs with a trained [`DelegateModel`] on their [`TrialFeatures`] (the history of
/// where the sub-solver was sent, kept from [`Scorer::observe`]).
///
/// A failed inference or a non-finite score is returned as the call's error; wrap the scorer
/// in a [`FallbackScorer`](nrr_core::FallbackScorer) to answer with another one instead.
pub struct DelegateScorer {
    model: DelegateModel,
    features: TrialFeatures,
    exploration: f64,
    online: Option<OnlineCorrection>,
    /// The last call's feature rows and model scores (before correction), for `observe`.
    last_rows: Vec<f32>,
    last_scores: Vec<f64>,
    time: Duration,
}

impl std::fmt::Debug for DelegateScorer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DelegateScorer")
            .field("model", &self.model)
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl DelegateScorer {
    /// A scorer running `model` with `params` (their `model` names it; it is not read here),
    /// or the first value out of range.
    pub fn new(
        model: DelegateModel,
        params: DelegateParams,
    ) -> std::result::Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            model,
            features: TrialFeatures::new(),
            exploration: params.exploration,
            online: (params.online_memory > 0.0)
                .then(|| OnlineCorrection::new(params.online_memory)),
            last_rows: Vec::new(),
            last_scores: Vec::new(),
            time: Duration::ZERO,
        })
    }

    /// Time spent on features and inference.
    pub fn time(&self) -> Duration {
        self.time
    }
}

impl Scorer for DelegateScorer {
    fn name(&self) -> &str {
        "delegate"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> std::result::Result<Vec<f64>, StrategyError> {
        if subgraphs.is_empty() {
            return Ok(Vec::new());
        }
        let t = Instant::now();
        let rows = self.features.features(problem, state, subgraphs, context);
        let predicted = self.model.predict(subgraphs.len(), &rows);
        let mut scores: Vec<f64> = predicted?.into_iter().map(f64::from).collect();
        if scores.iter().any(|s| !s.is_finite()) {
            return Err(NeuralError::from(ort::Error::new(
                "the delegate graph returned a non-finite score",
            ))
            .into());
        }
        if let Some(online) = &self.online {
            self.last_scores.clone_from(&scores);
            online.correct(&rows, &mut scores);
            self.last_rows = rows;
        }
        self.time += t.elapsed();
        crate::nsf::explore(&mut scores, self.exploration, rng);
        Ok(scores)
    }

    fn observe(
        &mut self,
        _: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        self.features.observe(state, subgraphs, outcomes);
        let Some(online) = &mut self.online else {
            return;
        };
        let t = Instant::now();
        let width = TRIAL_FEATURES.len();
        let (rows, scores) = (&self.last_rows, &self.last_scores);
        online.learn(outcomes.iter().filter_map(|o| {
            let row = rows.get(o.subgraph * width..(o.subgraph + 1) * width)?;
            let sg_cost = subgraphs.get(o.subgraph)?.cost(state);
            Some((
                row,
                delegate_target(o.gain, sg_cost, row) - scores.get(o.subgraph)?,
            ))
        }));
        self.time += t.elapsed();
    }
}
