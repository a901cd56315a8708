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
pub use scorer::{NsfScorer, NsfStats};

use std::fmt;
use std::str::FromStr;

/// The SG scorers a loop method can be given by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScorerKind {
    /// [`nrr_heuristics::RandomScorer`].
    Random,
    /// [`nrr_heuristics::PotentialScorer`].
    Potential,
    /// [`NsfScorer`] with a trained model.
    Nsf,
}

impl ScorerKind {
    /// Every kind, in the order above.
    pub const ALL: [ScorerKind; 3] = [ScorerKind::Random, ScorerKind::Potential, ScorerKind::Nsf];

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ScorerKind::Random => "random",
            ScorerKind::Potential => "potential",
            ScorerKind::Nsf => "nsf",
        }
    }
}

impl fmt::Display for ScorerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ScorerKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        ScorerKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| format!("unknown scorer {s:?}; expected random, potential or nsf"))
    }
}
