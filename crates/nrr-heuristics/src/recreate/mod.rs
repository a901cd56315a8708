//! Recreate strategies: rebuild a batch of ruined sub-graphs, each a standalone CVRP.
//!
//! - [`BestInsertion`]: the paper's RR baseline, cheapest insertion from empty routes;
//! - [`SisrRecreate`]: a strong heuristic sub-solver (SISR under simulated annealing plus a
//!   local search), warm-started from the current tours so that it never makes them worse;
//!   the yardstick a neural recreate has to beat;
//! - [`LocalSearchPolish`]: the sub-solver's local search alone, to polish any solution of a
//!   sub-instance (e.g. a neural construction's tours);
//! - [`DistanceMatrix`]: the dense distance matrix all of them use on sub-instances.
//!
//! Both solve a batch in parallel with rayon, each sub-problem with its own `ChaCha8Rng` seeded
//! from the caller's rng in batch order before the parallel section, so that the results do not
//! depend on the number of threads.

mod insertion;
mod local_search;
mod matrix;
mod plan;
mod polish;
mod savings;
mod subsolver;

pub use insertion::{BestInsertion, BestInsertionParams, InsertionOrder};
pub use matrix::DistanceMatrix;
pub use polish::LocalSearchPolish;
pub use subsolver::{IterationBudget, SisrParams, SisrRecreate};

pub(crate) use local_search::LocalSearch;
pub(crate) use matrix::{Distances, InstanceDistances};
pub(crate) use plan::Plan;

use nrr_core::{Solution, SolverRng, SubProblem};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

/// Solves every sub-problem with `solve`, in parallel, one rng per sub-problem seeded from
/// `rng` in batch order; results in batch order.
fn solve_batch<F>(batch: &[SubProblem], rng: &mut SolverRng, solve: F) -> Vec<Solution>
where
    F: Fn(&SubProblem, &mut SolverRng) -> Solution + Sync,
{
    let seeds: Vec<u64> = batch.iter().map(|_| rng.random()).collect();
    batch
        .par_iter()
        .zip(seeds)
        .map(|(sub, seed)| solve(sub, &mut SolverRng::seed_from_u64(seed)))
        .collect()
}

/// A random instance for the unit tests of this module: `n` customers uniform in
/// [0, 1000)², demands 1–9, capacity 30, rounded Euclidean distances.
#[cfg(test)]
fn random_instance(n: usize, seed: u64) -> nrr_core::Instance {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let coords = (0..=n)
        .map(|_| {
            nalgebra::Point2::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0))
        })
        .collect();
    let mut demands: Vec<u32> = (0..=n).map(|_| rng.random_range(1..10)).collect();
    demands[0] = 0;
    nrr_core::Instance::new(
        "random",
        coords,
        demands,
        30,
        nrr_core::Metric::RoundedEuclidean,
    )
    .expect("a valid instance")
}
