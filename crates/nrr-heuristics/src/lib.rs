//! `nrr-heuristics`: heuristic strategies for the `nrr-core` engine.
//!
//! Initial solutions (Clarke-Wright savings, sweep), sub-graph construction (sweep, adjacency,
//! tour_knn, add_nn), scoring without a model, recreate heuristics (best insertion, a strong
//! sub-solver) and acceptance rules (simulated annealing, greedy, threshold accepting).
#![deny(missing_docs)]
pub mod accept;
pub mod adjacency;
pub mod alternative;
pub use adjacency::{AdjacencyParams, AdjacencySubGraphs};
pub use alternative::{Alternative, AlternativeParams, Cheapest};
pub mod fleet;
pub use fleet::{FewerRoutes, FewerRoutesParams};
pub mod granular;
pub use granular::{GranularParams, GranularSearch, Improved};
pub mod recreate;
pub use recreate::{
    BestInsertion, BestInsertionParams, InsertionOrder, IterationBudget, SisrParams, SisrRecreate,
};
pub mod savings;
pub mod scoring;
pub mod subgraphs;
pub mod sweep;
pub mod trials;
pub use savings::{RadialWeights, Savings, SavingsParams, SavingsStarts};
pub use scoring::{PotentialParams, PotentialScorer, RandomScorer, SgSignals};
pub use subgraphs::{
    AddNn, AddNnParams, AddNnRule, SweepSgParams, SweepSubGraphs, TourKnn, TourKnnParams,
};
pub use sweep::{Sweep, SweepDirection, SweepParams};
pub use trials::{RecencyScorer, TRIAL_FEATURES, TrialFeatures};
