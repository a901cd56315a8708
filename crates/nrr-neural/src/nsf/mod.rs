//! The neural scoring function (NSF): a learned estimate of each sub-graph's improvement under
//! a given recreate method, the paper's second learned component.
//!
//! - [`features`]: node features and kNN graph of an instance, SG meta features of a solution;
//! - [`NsfModel`]: the exported node encoder (run once per instance) and SG head (run on the
//!   padded batch of an iteration's SGs);
//! - [`NsfScorer`]: both as an engine [`nrr_core::Scorer`], embeddings cached per instance;
//! - [`labels`]: the training data, every candidate SG of sampled iterations labelled with the
//!   improvement its recreation achieves (`nrr sg-data`).

pub mod features;
pub mod labels;
mod model;
mod scorer;

pub use model::{NSF_ENCODER_INPUTS, NSF_HEAD_INPUTS, NsfInfo, NsfModel};
pub(crate) use scorer::explore;
pub use scorer::{NsfParams, NsfScorer, NsfStats};
