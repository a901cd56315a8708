//! `nrr-neural`: learned strategies for the `nrr-core` engine, run through ONNX.
//!
//! - [`PomoModel`] loads a POMO CVRP policy exported by `training/export.py` (an encoder graph,
//!   a decoder-step graph and their JSON metadata, e.g. `models/pomo-n50.*`) and checks its
//!   interface;
//! - [`PomoRecreate`] implements [`nrr_core::Recreate`] with that model: every ruined
//!   sub-graph is mapped into the unit square, decoded by greedy multi-start (or sampled)
//!   rollouts, optionally on its 8 symmetric copies, and the cheapest rollout under the real
//!   metric replaces the sub-graph's tours when it is cheaper;
//! - [`NsfScorer`] implements [`nrr_core::Scorer`] with a trained neural scoring function
//!   ([`nsf`]: node encoder once per instance, SG head per iteration);
//! - [`DelegateScorer`] implements [`nrr_core::Scorer`] with a trained regressor of an SG's
//!   gain from where the sub-solver was sent before ([`delegate`]).
//!
//! The paper's `nrr` configuration around them is a preset of `nrr-config`.
//!
//! Inference runs through the `ort` crate on one of two backends chosen at run time
//! ([`Backend`]): `tract` (pure Rust, the default, nothing installed) or Microsoft's ONNX
//! Runtime loaded from the PyPI wheel's `libonnxruntime.so.1.31.1` (faster, ~3–4× here).
//!
//! ```no_run
//! use nrr_neural::{Backend, PomoModel, PomoParams, PomoRecreate};
//! let model = PomoModel::load("models/pomo-n50", &Backend::Tract)?;
//! let params = PomoParams { starts: Some(100), ..PomoParams::default() };
//! let recreate = PomoRecreate::new(model, params)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod backend;
pub mod delegate;
mod error;
mod model;
pub mod nsf;
pub mod online;
mod recreate;
mod rollout;

pub use backend::{Backend, BackendKind, ORT_DYLIB_ENV};
pub use delegate::{DelegateModel, DelegateParams, DelegateScorer};
pub use error::{NeuralError, Result};
pub use model::{
    DECODER_INPUTS, DECODER_OUTPUTS, ENCODER_INPUTS, ENCODER_OUTPUTS, ModelInfo, PomoModel,
    metadata_path,
};
pub use nsf::{NsfModel, NsfParams, NsfScorer};
pub use recreate::{PomoParams, PomoRecreate, augment8, to_frame, tour_to_solution};
pub use rollout::{Decoding, FrameInstance, RolloutStats, RolloutTour};
