//! `nrr-heuristics`: heuristic strategies for the `nrr-core` engine.
//!
//! Initial solutions (Clarke-Wright savings, sweep), sub-graph construction (sweep, adjacency,
//! tour_knn, add_nn), scoring without a model, recreate heuristics (best insertion, a strong
//! sub-solver) and acceptance rules (simulated annealing, greedy, threshold accepting).
#![deny(missing_docs)]
pub mod accept;
pub mod adjacency;
pub mod alternative;
pub use adjacency::AdjacencySubGraphs;
pub use alternative::{Alternative, Cheapest};
pub mod fleet;
pub use fleet::FewerRoutes;
pub mod granular;
pub use granular::{GranularSearch, Improved};
pub mod recreate;
pub use recreate::{BestInsertion, InsertionOrder, IterationBudget, SisrRecreate};
pub mod savings;
pub mod scoring;
pub mod subgraphs;
pub mod sweep;
pub use savings::Savings;
pub use scoring::{PotentialScorer, RandomScorer, SgSignals};
pub use subgraphs::{AddNn, AddNnRule, SweepSubGraphs, TourKnn};
pub use sweep::{Sweep, SweepDirection};

/// `x` clamped into `[lo, hi]`, NaN counting as `lo` (the setters' documented rule).
pub(crate) fn clamp_nan_low(x: f64, lo: f64, hi: f64) -> f64 {
    if x.is_nan() { lo } else { x.clamp(lo, hi) }
}
