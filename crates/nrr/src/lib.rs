//! `nrr`: Neural Ruin Recreate for capacitated vehicle routing, 100 to 30,000 customers.
//!
//! This crate is the way in: it re-exports the workspace's crates and gathers what a program
//! needs into [`prelude`]. `cargo add nrr`, then
//!
//! ```
//! use nrr::prelude::*;
//!
//! let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/A-n32-k5.vrp");
//! let problem = Problem::new(read_vrp(&path)?);
//! // The `nrr-heuristic` preset as an engine; any strategy of it can be swapped with `with_*`.
//! let result = Preset::NrrHeuristic
//!     .config()
//!     .engine(&problem, &Resources::default())?
//!     .with_stop(Stop::Iterations(20))
//!     .with_seed(1)
//!     .run()?;
//! result.solution.validate(problem.instance())?;
//! assert!(result.cost <= result.initial_cost);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Every step of the loop is a trait ([`InitialSolution`](prelude::InitialSolution),
//! [`SubGraphBuilder`](prelude::SubGraphBuilder), [`Scorer`](prelude::Scorer),
//! [`Selector`](prelude::Selector), [`Recreate`](prelude::Recreate),
//! [`Acceptance`](prelude::Acceptance)); `docs/custom-strategy.md` and this crate's examples
//! (`custom_selector`, `custom_recreate`) show how to write one. A whole configuration is
//! data ([`config::SolverConfig`]): written and read as TOML, changed key by key, the same one
//! that `nrr solve --config` runs.
//!
//! | module | crate | what it has |
//! |---|---|---|
//! | [`core`] | `nrr-core` | the model (instance, solution, sub-graphs), the strategy traits, the engine |
//! | [`heuristics`] | `nrr-heuristics` | savings, sweep, SG builders, scorers, SISR and insertion recreates, acceptance rules |
//! | [`config`] | `nrr-config` | `SolverConfig` (TOML, `set`), the presets (`savings`, `sweep`, `rr`, `nrr-heuristic`, `nrr`), building and running them |
//! | [`data`] | `nrr-data` | CVRPLIB `.vrp`/`.sol` reading and writing, BKS lookup, generators |
//! | `neural` | `nrr-neural` (feature `neural`, off by default: the ONNX backend is a large build) | POMO recreate and the NSF scorer on ONNX models (tract or ONNX Runtime) |
#![deny(missing_docs)]

pub use nrr_config as config;
pub use nrr_core as core;
pub use nrr_data as data;
pub use nrr_heuristics as heuristics;
#[cfg(feature = "neural")]
pub use nrr_neural as neural;

/// The names most programs use: `use nrr::prelude::*;`.
///
/// Public names are unique across the crates, so the glob import is never ambiguous: the
/// selector [`Greedy`](prelude::Greedy) and the acceptance rule
/// [`HillClimbing`](prelude::HillClimbing), a solution's [`Tour`](prelude::Tour) and a POMO
/// rollout's `neural::RolloutTour`.
pub mod prelude {
    pub use nrr_config::{ConfigError, Preset, Resources, SolverConfig};
    pub use nrr_core::select::{Disjoint, Greedy, Multi, Sampling};
    pub use nrr_core::{
        AcceptContext, Acceptance, ByCountScorer, DEPOT, Engine, EngineError, Event,
        FallbackScorer, Halt, InitialSolution, Instance, Keep, Metric, NodeId, Observer, Problem,
        Recreate, Route, RunResult, ScoreContext, Scorer, Selection, Selector, Solution, SolverRng,
        Stop, StrategyError, SubGraph, SubGraphBuilder, SubProblem, Tour, TourId, WorkingSolution,
        construct,
    };
    pub use nrr_data::{read_sol, read_vrp, write_sol};
    pub use nrr_heuristics::accept::{HillClimbing, SimulatedAnnealing, ThresholdAccepting};
    pub use nrr_heuristics::{
        AdjacencySubGraphs, BestInsertion, Improved, PotentialScorer, RandomScorer, Savings,
        SisrRecreate, Sweep, SweepSubGraphs, TourKnn,
    };
    #[cfg(feature = "neural")]
    pub use nrr_neural::{Backend, NsfScorer, PomoModel, PomoRecreate};
}

#[cfg(test)]
mod tests {
    use crate::prelude::*;

    #[test]
    fn the_prelude_names_resolve_without_ambiguity() {
        let _selector: &dyn Selector = &Greedy;
        let _acceptance: &dyn Acceptance = &HillClimbing;
        let _tour: Option<Tour> = None;
        let _preset: SolverConfig = Preset::Rr.config();
    }
}
