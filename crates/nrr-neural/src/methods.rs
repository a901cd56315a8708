//! The `nrr` configuration: the paper's NRR loop with POMO as the recreate step.
//!
//! Savings init, disjoint sweep SGs, potential scores (the paper's neural scoring function is
//! not trained yet), disjoint selection of 16 SGs recreated in one batch by [`PomoRecreate`],
//! simulated annealing with the restart rule of the heuristic methods. It lives here rather
//! than in `nrr_heuristics::methods` because that crate cannot depend on this one.

use crate::recreate::PomoRecreate;
use nrr_core::select::Disjoint;
use nrr_core::{Engine, Problem};
use nrr_heuristics::accept::SimulatedAnnealing;
use nrr_heuristics::methods::RESTART;
use nrr_heuristics::{PotentialScorer, Savings, SweepSubGraphs};

/// SG size of `nrr`: the paper's `n_target = 100`.
pub const NRR_SG_TARGET: usize = 100;

/// The engine of `nrr` with `recreate` as its sub-solver, without stop rule, seed or
/// observers.
pub fn engine(problem: &Problem, recreate: PomoRecreate) -> Engine<'_> {
    engine_with_target(problem, recreate, NRR_SG_TARGET)
}

/// [`engine`] with another SG size.
pub fn engine_with_target(problem: &Problem, recreate: PomoRecreate, target: usize) -> Engine<'_> {
    Engine::new(problem)
        .with_init(Box::new(Savings::default()))
        .with_subgraphs(Box::new(SweepSubGraphs::default().with_target(target)))
        .with_scorer(Box::new(PotentialScorer::default()))
        .with_selector(Box::new(Disjoint::default()))
        .with_recreate(Box::new(recreate))
        .with_acceptance(Box::new(SimulatedAnnealing::default()))
        .with_restart(Some(RESTART))
}
