//! Loading an exported POMO model (two ONNX graphs + JSON metadata) and running its graphs.
//!
//! `training/export.py` writes, for a model named `n50`:
//! - `models/pomo-n50.json`: architecture, training facts, input normalisation and the exact
//!   tensor interface of both graphs;
//! - `models/pomo-n50-encoder.onnx`: `depot_xy [B,2]`, `cust_xy [B,n,2]`, `demand [B,n]`
//!   (demand / capacity) → `node_emb [B,n+1,d]`, `keys`, `values [B,H,n+1,d/H]`,
//!   `single_head_key [B,d,n+1]`;
//! - `models/pomo-n50-decoder.onnx`: one decoding step, the four encoder outputs plus
//!   `current_node i64 [B,P]`, `load [B,P]` (remaining / capacity) and `ninf_mask [B,P,n+1]`
//!   (0 allowed, −∞ forbidden) → `log_probs [B,P,n+1]`.
//!
//! [`PomoModel::load`] checks the graphs' inputs and outputs against the metadata and against
//! the names this crate feeds, so a stale or foreign model fails at load time with a message
//! naming what was expected.

use crate::backend::{Backend, environment};
use crate::error::{NeuralError, Result};
use ort::session::Session;
use ort::session::builder::GraphOptimizationLevel;
use ort::value::{Tensor, TensorElementType, TensorRef, ValueType};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Encoder input names, in the order the metadata lists them.
pub const ENCODER_INPUTS: [&str; 3] = ["depot_xy", "cust_xy", "demand"];
/// Encoder output names (= the first four decoder inputs).
pub const ENCODER_OUTPUTS: [&str; 4] = ["node_emb", "keys", "values", "single_head_key"];
/// Decoder input names.
pub const DECODER_INPUTS: [&str; 7] = [
    "node_emb",
    "keys",
    "values",
    "single_head_key",
    "current_node",
    "load",
    "ninf_mask",
];
/// Decoder output names.
pub const DECODER_OUTPUTS: [&str; 1] = ["log_probs"];

/// What the metadata says about a model (the parts this crate uses or reports).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// The model's name (`n50` for `pomo-n50`).
    pub name: String,
    /// Embedding dimension `d`.
    pub dim: usize,
    /// Encoder layers.
    pub layers: usize,
    /// Attention heads `H`.
    pub heads: usize,
    /// Number of customers of the training instances (`N_train`).
    pub n_train: usize,
    /// Training steps behind the exported weights.
    pub training_steps: u64,
    /// Validation improvement over Clarke–Wright savings with ×8 augmentation, in percent
    /// (positive = better than savings), when the metadata has it.
    pub improvement_vs_savings_pct_aug8: Option<f64>,
}

#[derive(Deserialize)]
struct RawMeta {
    name: String,
    files: RawFiles,
    architecture: RawArch,
    training: RawTraining,
    #[serde(default)]
    validation: Option<RawValidation>,
    tensors: RawTensors,
}

#[derive(Deserialize)]
struct RawFiles {
    encoder: String,
    decoder: String,
}

#[derive(Deserialize)]
struct RawArch {
    dim: usize,
    layers: usize,
    heads: usize,
}

#[derive(Deserialize)]
struct RawTraining {
    n_train: usize,
    #[serde(default)]
    steps: u64,
}

#[derive(Deserialize)]
struct RawValidation {
    #[serde(default)]
    improvement_vs_savings_pct_aug8: Option<f64>,
}

#[derive(Deserialize)]
struct RawTensors {
    encoder: RawGraph,
    decoder: RawGraph,
}

#[derive(Deserialize)]
pub(crate) struct RawGraph {
    pub(crate) inputs: Vec<RawTensor>,
    pub(crate) outputs: Vec<RawTensor>,
}

#[derive(Deserialize, Clone)]
pub(crate) struct RawTensor {
    pub(crate) name: String,
    dtype: String,
    /// Each dimension is a number (fixed) or a string (symbolic).
    shape: Vec<serde_json::Value>,
}

impl RawTensor {
    fn describe(&self) -> String {
        let dims: Vec<String> = self
            .shape
            .iter()
            .map(|d| match d {
                serde_json::Value::String(s) => s.clone(),
                other => other.to_string(),
            })
            .collect();
        format!("{} {} [{}]", self.name, self.dtype, dims.join(", "))
    }
}

/// The encoder's outputs for a batch of instances of one size, as flat row-major buffers.
#[derive(Debug, Clone)]
pub(crate) struct Encoding {
    /// Instances in the batch.
    pub batch: usize,
    /// Nodes per instance (`n + 1`).
    pub nodes: usize,
    /// `[batch, nodes, d]`.
    pub node_emb: Vec<f32>,
    /// `[batch, H, nodes, d/H]`.
    pub keys: Vec<f32>,
    /// `[batch, H, nodes, d/H]`.
    pub values: Vec<f32>,
    /// `[batch, d, nodes]`.
    pub single_head_key: Vec<f32>,
}

/// The four encoder tensors of a (possibly padded) decoder batch, created once per batch.
pub(crate) struct DecoderContext {
    pub batch: usize,
    pub nodes: usize,
    tensors: [Tensor<f32>; 4],
}

/// An exported POMO CVRP policy: encoder and decoder-step sessions plus metadata.
pub struct PomoModel {
    info: ModelInfo,
    backend: Backend,
    encoder: Session,
    decoder: Session,
}

impl std::fmt::Debug for PomoModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PomoModel")
            .field("info", &self.info)
            .field("backend", &self.backend)
            .finish_non_exhaustive()
    }
}

impl PomoModel {
    /// Loads `<prefix>.json` and the two graphs it names (paths relative to the JSON's folder),
    /// e.g. `PomoModel::load("models/pomo-n50", &Backend::Tract)`. A trailing `.json` on
    /// `prefix` is accepted too.
    pub fn load(prefix: impl AsRef<Path>, backend: &Backend) -> Result<Self> {
        let json = metadata_path(prefix.as_ref());
        let text = read_text(
            &json,
            "the model metadata JSON written by training/export.py",
        )?;
        let (info, raw) = parse_meta(&text, &json)?;
        let [enc_path, dec_path] = graph_paths(
            &json,
            [
                (&raw.files.encoder, "the POMO encoder ONNX graph"),
                (&raw.files.decoder, "the POMO decoder-step ONNX graph"),
            ],
        )?;

        let env = environment(backend)?;
        let session = |path: &Path| open_session(&env, backend, path);
        let encoder = session(&enc_path)?;
        let decoder = session(&dec_path)?;
        check_session("encoder", &enc_path, &encoder, &raw.tensors.encoder)?;
        check_session("decoder", &dec_path, &decoder, &raw.tensors.decoder)?;
        Ok(Self {
            info,
            backend: backend.clone(),
            encoder,
            decoder,
        })
    }

    /// The metadata.
    pub fn info(&self) -> &ModelInfo {
        &self.info
    }

    /// The backend running the graphs.
    pub fn backend(&self) -> &Backend {
        &self.backend
    }

    /// Runs the encoder on `batch` instances of `n` customers each, already in the model's
    /// frame: `depot [batch·2]`, `cust [batch·n·2]`, `demand [batch·n]` (demand / capacity).
    pub(crate) fn encode(
        &mut self,
        batch: usize,
        n: usize,
        depot: &[f32],
        cust: &[f32],
        demand: &[f32],
    ) -> Result<Encoding> {
        let nodes = n + 1;
        let (d, h) = (self.info.dim, self.info.heads);
        let outputs = self.encoder.run(ort::inputs![
            "depot_xy" => TensorRef::from_array_view(([batch, 2], depot))?,
            "cust_xy" => TensorRef::from_array_view(([batch, n, 2], cust))?,
            "demand" => TensorRef::from_array_view(([batch, n], demand))?,
        ])?;
        let take = |name: &str, dims: &[usize]| -> Result<Vec<f32>> {
            let value = outputs
                .get(name)
                .ok_or_else(|| ort::Error::new(format!("the encoder gave no output {name}")))?;
            let (shape, data) = value.try_extract_tensor::<f32>()?;
            let want: Vec<i64> = dims.iter().map(|&x| x as i64).collect();
            if shape[..] != want[..] {
                return Err(ort::Error::new(format!(
                    "encoder output {name} has shape {:?}, expected {want:?}",
                    &shape[..]
                ))
                .into());
            }
            Ok(data.to_vec())
        };
        Ok(Encoding {
            batch,
            nodes,
            node_emb: take("node_emb", &[batch, nodes, d])?,
            keys: take("keys", &[batch, h, nodes, d / h])?,
            values: take("values", &[batch, h, nodes, d / h])?,
            single_head_key: take("single_head_key", &[batch, d, nodes])?,
        })
    }

    /// Concatenates encodings (of any sizes) into one decoder batch of `nodes` nodes per
    /// instance (at least the largest), padding with zeros; padded nodes must stay masked.
    pub(crate) fn context(&self, parts: &[&Encoding], nodes: usize) -> Result<DecoderContext> {
        let (d, h) = (self.info.dim, self.info.heads);
        let dk = d / h;
        let batch: usize = parts.iter().map(|e| e.batch).sum();
        let mut emb = Vec::with_capacity(batch * nodes * d);
        let mut keys = Vec::with_capacity(batch * h * nodes * dk);
        let mut values = Vec::with_capacity(batch * h * nodes * dk);
        let mut shk = Vec::with_capacity(batch * d * nodes);
        for e in parts {
            let m = e.nodes;
            debug_assert!(m <= nodes);
            for b in 0..e.batch {
                emb.extend_from_slice(&e.node_emb[b * m * d..(b + 1) * m * d]);
                emb.resize(emb.len() + (nodes - m) * d, 0.0);
                for hh in 0..h {
                    let at = (b * h + hh) * m * dk;
                    keys.extend_from_slice(&e.keys[at..at + m * dk]);
                    keys.resize(keys.len() + (nodes - m) * dk, 0.0);
                    values.extend_from_slice(&e.values[at..at + m * dk]);
                    values.resize(values.len() + (nodes - m) * dk, 0.0);
                }
                for row in 0..d {
                    let at = (b * d + row) * m;
                    shk.extend_from_slice(&e.single_head_key[at..at + m]);
                    shk.resize(shk.len() + (nodes - m), 0.0);
                }
            }
        }
        Ok(DecoderContext {
            batch,
            nodes,
            tensors: [
                Tensor::from_array(([batch, nodes, d], emb))?,
                Tensor::from_array(([batch, h, nodes, dk], keys))?,
                Tensor::from_array(([batch, h, nodes, dk], values))?,
                Tensor::from_array(([batch, d, nodes], shk))?,
            ],
        })
    }

    /// One decoding step for `ctx.batch × p` rollouts; writes the log-probabilities
    /// `[batch, p, nodes]` into `out`.
    pub(crate) fn decode(
        &mut self,
        ctx: &DecoderContext,
        p: usize,
        current: &[i64],
        load: &[f32],
        mask: &[f32],
        out: &mut Vec<f32>,
    ) -> Result<()> {
        let (b, nodes) = (ctx.batch, ctx.nodes);
        let [emb, keys, values, shk] = &ctx.tensors;
        let outputs = self.decoder.run(ort::inputs![
            "node_emb" => emb,
            "keys" => keys,
            "values" => values,
            "single_head_key" => shk,
            "current_node" => TensorRef::from_array_view(([b, p], current))?,
            "load" => TensorRef::from_array_view(([b, p], load))?,
            "ninf_mask" => TensorRef::from_array_view(([b, p, nodes], mask))?,
        ])?;
        let value = outputs
            .get("log_probs")
            .ok_or_else(|| ort::Error::new("the decoder gave no output log_probs"))?;
        let (shape, data) = value.try_extract_tensor::<f32>()?;
        let want = [b as i64, p as i64, nodes as i64];
        if shape[..] != want[..] {
            return Err(ort::Error::new(format!(
                "decoder output log_probs has shape {:?}, expected {want:?}",
                &shape[..]
            ))
            .into());
        }
        out.clear();
        out.extend_from_slice(data);
        Ok(())
    }
}

/// The metadata file a model's `load(prefix, ..)` reads: `<prefix>.json`, or `prefix` itself
/// when it already ends in `.json`.
///
/// ```
/// use std::path::Path;
/// let file = nrr_neural::metadata_path(Path::new("models/delegate-sisr"));
/// assert_eq!(file, Path::new("models/delegate-sisr.json"));
/// ```
pub fn metadata_path(prefix: &Path) -> PathBuf {
    if prefix.extension().is_some_and(|e| e == "json") {
        prefix.to_path_buf()
    } else {
        let mut s = prefix.as_os_str().to_owned();
        s.push(".json");
        PathBuf::from(s)
    }
}

/// The graph files the metadata `json` names (relative to its folder), each checked to exist;
/// `what` describes a file in the [`NeuralError::MissingFile`] error.
pub(crate) fn graph_paths<const N: usize>(
    json: &Path,
    files: [(&str, &'static str); N],
) -> Result<[PathBuf; N]> {
    let dir = json.parent().unwrap_or(Path::new("."));
    let paths = files.map(|(file, what)| (dir.join(file), what));
    for (path, what) in &paths {
        if !path.is_file() {
            return Err(NeuralError::MissingFile {
                path: path.clone(),
                what,
            });
        }
    }
    Ok(paths.map(|(path, _)| path))
}

/// A session of the graph at `path` on `backend` (one intra-op thread on ONNX Runtime).
pub(crate) fn open_session(
    env: &ort::environment::Environment,
    backend: &Backend,
    path: &Path,
) -> Result<Session> {
    Ok(session_builder(env, backend)?.commit_from_file(path)?)
}

/// A session of the ONNX graph `bytes` on `backend`, as [`open_session`] opens a file.
pub(crate) fn open_session_from_memory(
    env: &ort::environment::Environment,
    backend: &Backend,
    bytes: &[u8],
) -> Result<Session> {
    Ok(session_builder(env, backend)?.commit_from_memory(bytes)?)
}

fn session_builder(
    env: &ort::environment::Environment,
    backend: &Backend,
) -> Result<ort::session::builder::SessionBuilder> {
    let mut builder = Session::builder(env)?
        .with_optimization_level(GraphOptimizationLevel::Level3)
        .map_err(ort::Error::from)?;
    if backend.is_onnxruntime() {
        // Measured: one intra-op thread beats two on this 2-core machine.
        builder = builder
            .with_intra_threads(1)
            .map_err(ort::Error::from)?
            .with_inter_threads(1)
            .map_err(ort::Error::from)?;
    }
    Ok(builder)
}

impl ModelInfo {
    /// Parses and checks the text of a POMO model's JSON metadata as [`PomoModel::load`] does
    /// before it opens the graphs (the tensor names, `dim` a multiple of `heads`); `path` names
    /// the file in errors. Never panics, whatever the text.
    ///
    /// ```
    /// use nrr_neural::ModelInfo;
    /// let path = std::path::Path::new("models/pomo-n100.json");
    /// let text = std::fs::read_to_string(
    ///     std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path),
    /// )?;
    /// assert_eq!(ModelInfo::from_json(&text, path)?.name, "n100");
    /// assert!(ModelInfo::from_json("{}", path).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_json(text: &str, path: &Path) -> Result<Self> {
        parse_meta(text, path).map(|(info, _)| info)
    }
}

/// Parses and checks POMO metadata: the info and the raw parts `load` needs.
fn parse_meta(text: &str, json: &Path) -> Result<(ModelInfo, RawMeta)> {
    let raw: RawMeta = parse_json(text, json)?;
    check_meta_names(json, &raw)?;
    let arch = &raw.architecture;
    if arch.heads == 0 || !arch.dim.is_multiple_of(arch.heads) {
        return Err(NeuralError::Metadata {
            path: json.to_path_buf(),
            message: format!("dim {} is not a multiple of heads {}", arch.dim, arch.heads),
        });
    }
    let info = ModelInfo {
        name: raw.name.clone(),
        dim: arch.dim,
        layers: arch.layers,
        heads: arch.heads,
        n_train: raw.training.n_train,
        training_steps: raw.training.steps,
        improvement_vs_savings_pct_aug8: raw
            .validation
            .as_ref()
            .and_then(|v| v.improvement_vs_savings_pct_aug8),
    };
    Ok((info, raw))
}

/// Reads a model's JSON metadata file; `what` names the file in the not-found error.
pub(crate) fn read_text(json: &Path, what: &'static str) -> Result<String> {
    std::fs::read_to_string(json).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            NeuralError::MissingFile {
                path: json.to_path_buf(),
                what,
            }
        } else {
            NeuralError::Io {
                path: json.to_path_buf(),
                source: e,
            }
        }
    })
}

/// Parses a model's JSON metadata; `json` names the file in errors.
pub(crate) fn parse_json<T: serde::de::DeserializeOwned>(text: &str, json: &Path) -> Result<T> {
    serde_json::from_str(text).map_err(|e| NeuralError::Metadata {
        path: json.to_path_buf(),
        message: e.to_string(),
    })
}

/// The metadata must describe exactly the tensors this crate feeds and reads.
fn check_meta_names(json: &Path, raw: &RawMeta) -> Result<()> {
    let lists: [(&str, &[RawTensor], &[&str]); 4] = [
        (
            "encoder inputs",
            &raw.tensors.encoder.inputs,
            &ENCODER_INPUTS,
        ),
        (
            "encoder outputs",
            &raw.tensors.encoder.outputs,
            &ENCODER_OUTPUTS,
        ),
        (
            "decoder inputs",
            &raw.tensors.decoder.inputs,
            &DECODER_INPUTS,
        ),
        (
            "decoder outputs",
            &raw.tensors.decoder.outputs,
            &DECODER_OUTPUTS,
        ),
    ];
    for (what, got, want) in lists {
        let names: Vec<&str> = got.iter().map(|t| t.name.as_str()).collect();
        let mut sorted = names.clone();
        sorted.sort_unstable();
        let mut expected = want.to_vec();
        expected.sort_unstable();
        if sorted != expected {
            return Err(NeuralError::Metadata {
                path: json.to_path_buf(),
                message: format!(
                    "{what} are [{}], expected [{}]",
                    names.join(", "),
                    want.join(", ")
                ),
            });
        }
    }
    Ok(())
}

pub(crate) fn dtype_name(ty: TensorElementType) -> &'static str {
    match ty {
        TensorElementType::Float32 => "float32",
        TensorElementType::Int64 => "int64",
        TensorElementType::Int32 => "int32",
        TensorElementType::Float64 => "float64",
        TensorElementType::Bool => "bool",
        _ => "another type",
    }
}

/// Compares a session's inputs and outputs with the metadata's: names, element types, ranks
/// and fixed dimensions.
pub(crate) fn check_session(
    graph: &'static str,
    path: &Path,
    session: &Session,
    spec: &RawGraph,
) -> Result<()> {
    let fail = |message: String| NeuralError::Interface {
        graph,
        path: path.to_path_buf(),
        message,
    };
    let sides = [
        ("input", session.inputs(), &spec.inputs),
        ("output", session.outputs(), &spec.outputs),
    ];
    for (side, outlets, specs) in sides {
        let expected: Vec<String> = specs.iter().map(RawTensor::describe).collect();
        let found: Vec<&str> = outlets.iter().map(|o| o.name()).collect();
        if outlets.len() != specs.len() {
            return Err(fail(format!(
                "{side}s are [{}], expected [{}]",
                found.join(", "),
                expected.join("; ")
            )));
        }
        for want in specs.iter() {
            let Some(outlet) = outlets.iter().find(|o| o.name() == want.name) else {
                return Err(fail(format!(
                    "no {side} named {}; {side}s are [{}], expected [{}]",
                    want.name,
                    found.join(", "),
                    expected.join("; ")
                )));
            };
            let ValueType::Tensor { ty, shape, .. } = outlet.dtype() else {
                return Err(fail(format!(
                    "{side} {} is not a tensor, expected {}",
                    want.name,
                    want.describe()
                )));
            };
            if dtype_name(*ty) != want.dtype {
                return Err(fail(format!(
                    "{side} {} has element type {}, expected {}",
                    want.name,
                    dtype_name(*ty),
                    want.describe()
                )));
            }
            if shape.len() != want.shape.len() {
                return Err(fail(format!(
                    "{side} {} has rank {}, expected {}",
                    want.name,
                    shape.len(),
                    want.describe()
                )));
            }
            for (axis, (&got, dim)) in shape.iter().zip(&want.shape).enumerate() {
                if let Some(fixed) = dim.as_i64()
                    && got >= 0
                    && got != fixed
                {
                    return Err(fail(format!(
                        "{side} {} has size {got} on axis {axis}, expected {}",
                        want.name,
                        want.describe()
                    )));
                }
            }
        }
    }
    Ok(())
}
