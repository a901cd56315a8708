//! `nrr-core`: the problem model and the generic engine of the Neural Ruin Recreate solver.
//!
//! This crate knows no file format, no model and no heuristic. It owns:
//! - the CVRP [`Instance`] (depot and customers as `nalgebra` points, integer demands, a
//!   capacity and a distance [`Metric`]), the [`Solution`] with its recomputed cost and
//!   feasibility check, and [`NeighbourLists`] that scale to 30,000 customers;
//! - the six strategy traits of the ruin-recreate loop ([`InitialSolution`],
//!   [`SubGraphBuilder`], [`Scorer`] with [`Selector`], [`Recreate`], [`Acceptance`]), the
//!   built-in selection policies ([`select`]), [`FallbackScorer`] (a second scorer where the
//!   first fails), [`ByCountScorer`] (one scorer for calls with few candidate SGs, another for
//!   many), [`Stop`] rules and [`Observer`]s;
//! - [`params`]: the [`Params`](params::Params) trait every built-in strategy's parameter
//!   type implements (serde defaults, one range check that names the key);
//! - the [`Engine`] that runs them ([`WorkingSolution`] keeps tour summaries incremental and
//!   [`SubProblem`] turns a ruined [`SubGraph`] into a standalone CVRP).
#![deny(missing_docs)]

mod by_count;
mod construct;
mod engine;
mod fallback;
mod instance;
mod neighbours;
mod observer;
pub mod params;
mod report;
pub mod select;
mod solution;
mod state;
mod stop;
mod strategy;
mod subgraph;

pub use by_count::{ByCountScorer, ByCountStats};
pub use construct::construct;
pub use engine::{Engine, EngineError, Restart, RestartFrom, RunResult, RunStats};
pub use fallback::{FallbackError, FallbackScorer, FallbackStats};
pub use instance::{DEPOT, ExplicitMatrix, Instance, InstanceError, Metric, NodeId};
pub use neighbours::NeighbourLists;
pub use observer::{Event, Observer, Trajectory, TrajectoryPoint};
pub use report::error_chain;
pub use solution::{Route, Solution, SolutionError, route_cost, route_load};
pub use state::{Problem, Tour, TourId, WorkingSolution};
pub use stop::{Halt, Stop};
pub use strategy::{
    AcceptContext, Acceptance, InitialSolution, Keep, Recreate, ScoreContext, Scorer, Selection,
    Selector, SgOutcome, SolverRng, StrategyError, SubGraphBuilder,
};
pub use subgraph::{SubGraph, SubProblem};
