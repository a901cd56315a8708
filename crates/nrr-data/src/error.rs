//! The error type of `nrr-data`.

use std::path::PathBuf;

/// Everything that can go wrong reading, writing or generating data files.
///
/// Parse errors name the file, the 1-based line and the field so that a user can fix the input.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The text does not follow the format.
    #[error("{}:{line}: {field}: {message}", file.display())]
    Parse {
        /// The file (or a label for in-memory text).
        file: PathBuf,
        /// 1-based line number (0 when the problem is the file as a whole, e.g. a missing section).
        line: usize,
        /// The header field or section concerned, e.g. `DEMAND_SECTION`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The file parsed but describes an invalid instance (e.g. a demand above the capacity).
    #[error("{}: invalid instance: {source}", file.display())]
    Instance {
        /// The file.
        file: PathBuf,
        /// Why the instance is invalid.
        #[source]
        source: nrr_core::InstanceError,
    },
    /// A generator was asked for something it cannot produce.
    #[error("generator: {0}")]
    Generator(String),
}

impl DataError {
    /// Shorthand for a [`DataError::Parse`].
    pub fn parse(
        file: impl Into<PathBuf>,
        line: usize,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        DataError::Parse {
            file: file.into(),
            line,
            field: field.into(),
            message: message.into(),
        }
    }
}
