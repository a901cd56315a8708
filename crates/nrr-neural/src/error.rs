//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong when loading or running a neural model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NeuralError {
    /// A model file (graph or metadata) does not exist.
    #[error("model file {path} not found (expected {what}; export one with training/export.py)")]
    MissingFile {
        /// The path that was looked for.
        path: PathBuf,
        /// What the file should contain.
        what: &'static str,
    },
    /// A file exists but could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The JSON metadata beside the model is malformed or lacks a field.
    #[error("bad model metadata {path}: {message}")]
    Metadata {
        /// The metadata file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A graph's inputs or outputs differ from what the metadata (and this crate) expect.
    #[error("{graph} graph {path} does not match the expected interface: {message}")]
    Interface {
        /// `"encoder"` or `"decoder"`.
        graph: &'static str,
        /// The ONNX file.
        path: PathBuf,
        /// The first mismatch found, naming what was expected.
        message: String,
    },
    /// The ONNX Runtime shared library could not be loaded.
    #[error(
        "cannot load the ONNX Runtime library {path}: {message} (expected libonnxruntime.so.1.31.1 \
         from the PyPI wheel onnxruntime==1.31.1, e.g. \
         <venv>/lib/python3.X/site-packages/onnxruntime/capi/libonnxruntime.so.1.31.1)"
    )]
    Library {
        /// The library path.
        path: PathBuf,
        /// What failed.
        message: String,
    },
    /// `ORT_DYLIB_PATH` is not set and no library path was given.
    #[error(
        "the ONNX Runtime backend needs the path of libonnxruntime.so.1.31.1: set ORT_DYLIB_PATH \
         or pass it explicitly"
    )]
    NoLibraryPath,
    /// The backend asked for is not compiled into this build.
    #[error("{0}")]
    Unavailable(String),
    /// A second, different backend was requested in the same process (`ort` allows one).
    #[error(
        "the {active} backend is already active in this process; {requested} cannot be used as well \
         (ort's backend can be chosen only once per process)"
    )]
    BackendConflict {
        /// The backend in use.
        active: String,
        /// The backend asked for.
        requested: String,
    },
    /// A sub-instance cannot be given to the model.
    #[error("sub-instance {name} cannot be recreated by the model: {message}")]
    Unsupported {
        /// The sub-instance's name.
        name: String,
        /// Why.
        message: String,
    },
    /// The inference backend failed.
    #[error("inference failed: {0}")]
    Ort(#[from] ort::Error),
}

/// Shorthand for results of this crate.
pub type Result<T, E = NeuralError> = std::result::Result<T, E>;
