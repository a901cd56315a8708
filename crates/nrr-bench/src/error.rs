//! The error type of the benchmark library.

use std::path::PathBuf;

/// What can go wrong while benchmarking, reading results or drawing.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A line of a results file is not what it should be.
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading an instance or solution file failed.
    #[error(transparent)]
    Data(#[from] nrr_data::DataError),
    /// A child process could not be run or failed.
    #[error("{0}")]
    Process(String),
    /// An argument or an input is not valid.
    #[error("{0}")]
    Invalid(String),
    /// Drawing a plot failed.
    #[error("drawing the plot: {0}")]
    Plot(String),
}

impl BenchError {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        BenchError::Io {
            path: path.into(),
            source,
        }
    }
}
