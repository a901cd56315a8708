//! Loading an exported neural scoring function (two ONNX graphs + JSON metadata).
//!
//! `training/nsf/export.py` writes, for a scorer named `sisr`:
//! - `models/nsf-sisr.json`: architecture, feature names, normalisation, training facts,
//!   validation metrics and the tensor interface of both graphs;
//! - `models/nsf-sisr-encoder.onnx`: `node_feat f32 [nodes, 9]`, `knn i64 [nodes, k]` →
//!   `node_emb f32 [nodes, d]` (run once per instance);
//! - `models/nsf-sisr-head.onnx`: `node_emb`, `members i64 [sgs, width]` (node ids, padded),
//!   `mask f32 [sgs, width]` (1 member, 0 padding), `sg_feat f32 [sgs, 16]` (raw; the graph
//!   standardises them) → `score f32 [sgs]` (predicted gain over the solution's cost per
//!   customer).

use super::features::{NODE_FEATURES, SG_FEATURES};
use crate::backend::{Backend, environment};
use crate::error::{NeuralError, Result};
use crate::model::{
    RawGraph, check_session, graph_paths, metadata_path, open_session, parse_json, read_text,
};
use ort::session::Session;
use ort::value::{Tensor, TensorRef};
use serde::Deserialize;
use std::path::Path;

/// Node-encoder input names.
pub const NSF_ENCODER_INPUTS: [&str; 2] = ["node_feat", "knn"];
/// SG-head input names.
pub const NSF_HEAD_INPUTS: [&str; 4] = ["node_emb", "members", "mask", "sg_feat"];

/// What the metadata says about a scorer (the parts this crate uses or reports).
#[derive(Debug, Clone, PartialEq)]
pub struct NsfInfo {
    /// The scorer's name (`sisr` for `nsf-sisr`).
    pub name: String,
    /// The recreate method whose improvements it was trained to predict.
    pub recreate: String,
    /// Node-embedding dimension.
    pub dim: usize,
    /// Neighbours per node of the kNN graph.
    pub k: usize,
    /// Validation Spearman rank correlation of predicted and achieved gains (per iteration,
    /// averaged), when the metadata has it.
    pub val_spearman: Option<f64>,
}

impl NsfInfo {
    /// Parses and checks the text of a scorer's JSON metadata as [`NsfModel::load`] does
    /// before it opens the graphs (feature lists, architecture, input names); `path` names the
    /// file in errors. Never panics, whatever the text.
    ///
    /// ```
    /// use nrr_neural::nsf::NsfInfo;
    /// let path = std::path::Path::new("models/nsf-sisr.json");
    /// let text = std::fs::read_to_string(
    ///     std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path),
    /// )?;
    /// assert_eq!(NsfInfo::from_json(&text, path)?.recreate, "sisr");
    /// assert!(NsfInfo::from_json("[]", path).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_json(text: &str, path: &Path) -> Result<Self> {
        parse_meta(text, path).map(|(info, _)| info)
    }
}

/// Parses and checks scorer metadata: the info and the raw parts `load` needs.
fn parse_meta(text: &str, json: &Path) -> Result<(NsfInfo, RawMeta)> {
    let raw: RawMeta = parse_json(text, json)?;
    let meta_err = |message: String| NeuralError::Metadata {
        path: json.to_path_buf(),
        message,
    };
    if raw.features.node != NODE_FEATURES {
        return Err(meta_err(format!(
            "node features are {:?}, this build computes {:?}",
            raw.features.node, NODE_FEATURES
        )));
    }
    if raw.features.sg != SG_FEATURES {
        return Err(meta_err(format!(
            "SG features are {:?}, this build computes {:?}",
            raw.features.sg, SG_FEATURES
        )));
    }
    if raw.architecture.k == 0 || raw.architecture.dim == 0 {
        return Err(meta_err(
            "architecture.k and architecture.dim must be ≥ 1".into(),
        ));
    }
    for (graph, spec, want) in [
        ("encoder", &raw.tensors.encoder, &NSF_ENCODER_INPUTS[..]),
        ("head", &raw.tensors.head, &NSF_HEAD_INPUTS[..]),
    ] {
        let names: Vec<&str> = spec.inputs.iter().map(|t| t.name.as_str()).collect();
        if names != want {
            return Err(meta_err(format!(
                "{graph} inputs are {names:?}, expected {want:?}"
            )));
        }
    }
    let info = NsfInfo {
        name: raw.name.clone(),
        recreate: raw.recreate.clone(),
        dim: raw.architecture.dim,
        k: raw.architecture.k,
        val_spearman: raw.validation.as_ref().and_then(|v| v.spearman),
    };
    Ok((info, raw))
}

#[derive(Deserialize)]
struct RawMeta {
    name: String,
    recreate: String,
    files: RawFiles,
    architecture: RawArch,
    features: RawFeatures,
    #[serde(default)]
    validation: Option<RawValidation>,
    tensors: RawTensors,
}

#[derive(Deserialize)]
struct RawFiles {
    encoder: String,
    head: String,
}

#[derive(Deserialize)]
struct RawArch {
    dim: usize,
    k: usize,
}

#[derive(Deserialize)]
struct RawFeatures {
    node: Vec<String>,
    sg: Vec<String>,
}

#[derive(Deserialize)]
struct RawValidation {
    #[serde(default)]
    spearman: Option<f64>,
}

#[derive(Deserialize)]
struct RawTensors {
    encoder: RawGraph,
    head: RawGraph,
}

/// An exported neural scoring function: node-encoder and SG-head sessions plus metadata.
pub struct NsfModel {
    info: NsfInfo,
    encoder: Session,
    head: Session,
}

impl std::fmt::Debug for NsfModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("NsfModel")
            .field("info", &self.info)
            .finish_non_exhaustive()
    }
}

impl NsfModel {
    /// Loads `<prefix>.json` and the two graphs it names (paths relative to the JSON's folder),
    /// e.g. `NsfModel::load("models/nsf-sisr", &Backend::Tract)`; checks the feature lists and
    /// both graphs' interfaces against what this crate feeds.
    pub fn load(prefix: impl AsRef<Path>, backend: &Backend) -> Result<Self> {
        let json = metadata_path(prefix.as_ref());
        let text = read_text(
            &json,
            "the scorer metadata JSON written by training/nsf/export.py",
        )?;
        let (info, raw) = parse_meta(&text, &json)?;
        let [enc_path, head_path] = graph_paths(
            &json,
            [
                (&raw.files.encoder, "the NSF node-encoder ONNX graph"),
                (&raw.files.head, "the NSF SG-head ONNX graph"),
            ],
        )?;
        let env = environment(backend)?;
        let encoder = open_session(&env, backend, &enc_path)?;
        let head = open_session(&env, backend, &head_path)?;
        check_session("NSF encoder", &enc_path, &encoder, &raw.tensors.encoder)?;
        check_session("NSF head", &head_path, &head, &raw.tensors.head)?;
        Ok(Self {
            info,
            encoder,
            head,
        })
    }

    /// The metadata.
    pub fn info(&self) -> &NsfInfo {
        &self.info
    }

    /// Node embeddings `[nodes, d]` of `node_feat [nodes, 9]` and `knn [nodes, k]`.
    pub fn encode(&mut self, nodes: usize, node_feat: &[f32], knn: &[i64]) -> Result<Tensor<f32>> {
        let (d, k) = (self.info.dim, self.info.k);
        let outputs = self.encoder.run(ort::inputs![
            "node_feat" => TensorRef::from_array_view(([nodes, NODE_FEATURES.len()], node_feat))?,
            "knn" => TensorRef::from_array_view(([nodes, k], knn))?,
        ])?;
        let value = outputs
            .get("node_emb")
            .ok_or_else(|| ort::Error::new("the NSF encoder gave no output node_emb"))?;
        let (shape, data) = value.try_extract_tensor::<f32>()?;
        if shape[..] != [nodes as i64, d as i64] {
            return Err(ort::Error::new(format!(
                "NSF encoder output node_emb has shape {:?}, expected [{nodes}, {d}]",
                &shape[..]
            ))
            .into());
        }
        Ok(Tensor::from_array(([nodes, d], data.to_vec()))?)
    }

    /// One score per SG: `members`/`mask` are `[sgs, width]`, `sg_feat` is `[sgs, 16]`.
    pub fn head(
        &mut self,
        node_emb: &Tensor<f32>,
        sgs: usize,
        width: usize,
        members: &[i64],
        mask: &[f32],
        sg_feat: &[f32],
    ) -> Result<Vec<f32>> {
        let outputs = self.head.run(ort::inputs![
            "node_emb" => node_emb,
            "members" => TensorRef::from_array_view(([sgs, width], members))?,
            "mask" => TensorRef::from_array_view(([sgs, width], mask))?,
            "sg_feat" => TensorRef::from_array_view(([sgs, SG_FEATURES.len()], sg_feat))?,
        ])?;
        let value = outputs
            .get("score")
            .ok_or_else(|| ort::Error::new("the NSF head gave no output score"))?;
        let (shape, data) = value.try_extract_tensor::<f32>()?;
        if shape[..] != [sgs as i64] {
            return Err(ort::Error::new(format!(
                "NSF head output score has shape {:?}, expected [{sgs}]",
                &shape[..]
            ))
            .into());
        }
        Ok(data.to_vec())
    }
}
