//! `nrr-core`: the problem model of the Neural Ruin Recreate solver.
//!
//! This crate knows no file format, no model and no heuristic. It owns the CVRP
//! [`Instance`] (depot and customers as `nalgebra` points, integer demands, a capacity and a
//! distance [`Metric`]), the [`Solution`] with its recomputed cost and feasibility check, and
//! [`NeighbourLists`] for nearest-neighbour queries that scale to 30,000 customers.
#![deny(missing_docs)]

mod instance;
mod neighbours;
mod solution;

pub use instance::{DEPOT, ExplicitMatrix, Instance, InstanceError, Metric, NodeId};
pub use neighbours::NeighbourLists;
pub use solution::{Route, Solution, SolutionError, route_cost, route_load};
