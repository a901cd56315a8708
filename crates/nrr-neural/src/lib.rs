//! `nrr-neural`: learned strategies for the `nrr-core` engine.
//!
//! This crate will hold the POMO recreate and the GNN scorer running ONNX models through the
//! `ort` crate (issue 5). The models are trained and exported by `training/` into `models/`;
//! the Rust side is not written yet, so the crate is empty for now.
#![deny(missing_docs)]
