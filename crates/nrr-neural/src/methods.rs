//! The `nrr` configuration: the paper's NRR loop with POMO as the recreate step.
//!
//! Savings init, disjoint sweep SGs, potential scores (the shipped neural scoring function was
//! trained on the SISR sub-solver's improvements, not POMO's; see [`scorer`]), disjoint selection of 16 SGs recreated in one batch by [`PomoRecreate`],
//! simulated annealing with the restart rule of the heuristic methods. It lives here rather
//! than in `nrr_heuristics::methods` because that crate cannot depend on this one.

use crate::backend::Backend;
use crate::error::Result;
use crate::nsf::{NsfModel, NsfScorer, ScorerKind};
use crate::recreate::PomoRecreate;
use nrr_core::select::Disjoint;
use nrr_core::{Engine, Problem, Scorer};
use nrr_heuristics::accept::SimulatedAnnealing;
use nrr_heuristics::methods::RESTART;
use nrr_heuristics::{PotentialScorer, RandomScorer, Savings, SweepSubGraphs};
use std::path::Path;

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

/// The scorer of `kind`; `nsf_model` (a path prefix, see [`NsfModel::load`]), `backend` and
/// `exploration` ([`NsfScorer::with_exploration`]) are used by [`ScorerKind::Nsf`] only. Give it to any loop method's engine with
/// [`Engine::with_scorer`].
pub fn scorer(
    kind: ScorerKind,
    nsf_model: &Path,
    backend: &Backend,
    exploration: f64,
) -> Result<Box<dyn Scorer + 'static>> {
    Ok(match kind {
        ScorerKind::Random => Box::new(RandomScorer),
        ScorerKind::Potential => Box::new(PotentialScorer::default()),
        ScorerKind::Nsf => Box::new(
            NsfScorer::new(NsfModel::load(nsf_model, backend)?).with_exploration(exploration),
        ),
    })
}
