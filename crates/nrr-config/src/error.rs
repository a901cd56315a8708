//! Errors of reading, changing, building and running a configuration.

use std::path::PathBuf;

/// Why a configuration could not be read, changed, built or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A configuration file could not be read.
    #[error("cannot read the configuration {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML text is malformed or does not describe a configuration (unknown key or kind,
    /// wrong type); the message names the line and key.
    #[error("{}{message}", file.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    Parse {
        /// The file, when the text came from one.
        file: Option<PathBuf>,
        /// What is wrong, as the TOML parser reports it.
        message: String,
    },
    /// A value is out of its range.
    #[error("{key}: {message}")]
    Invalid {
        /// The dotted key (e.g. `search.subgraphs.target`).
        key: String,
        /// The allowed range and the value found.
        message: String,
    },
    /// A method name that is not a [`Preset`](crate::Preset).
    #[error("unknown method {name:?}; expected one of savings, sweep, rr, nrr-heuristic, nrr")]
    UnknownPreset {
        /// The name given.
        name: String,
    },
    /// `KEY=VALUE` could not be applied.
    #[error("--set {assignment}: {message}")]
    Set {
        /// The assignment as given.
        assignment: String,
        /// What is wrong.
        message: String,
    },
    /// The configuration has no loop where one was needed.
    #[error("the configuration only constructs a solution (it has no [search] section)")]
    NoSearch,
    /// A learned part was asked for in a build without the `neural` feature.
    #[error("the {part} needs the learned models: build nrr-config with the feature \"neural\"")]
    NeuralDisabled {
        /// The part, e.g. `POMO recreate`.
        part: &'static str,
    },
    /// A model could not be found or loaded.
    #[error("{what} {name}: {message}")]
    Model {
        /// Which model (`POMO model`, `NSF model`).
        what: &'static str,
        /// The model's name or path as configured.
        name: String,
        /// Why it failed.
        message: String,
    },
    /// The run failed.
    #[error(transparent)]
    Engine(#[from] nrr_core::EngineError),
}
