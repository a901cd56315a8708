//! The strategy traits: one per decision of the ruin-recreate loop.
//!
//! Every trait takes `&mut self` so strategies may keep state (caches, temperatures, models),
//! and an explicit [`SolverRng`] so that a run is reproducible from its seed.
//!
//! Every trait requires `Send`, so that an engine (and the strategies in it) can be moved to
//! or run on another thread, e.g. one run per seed with `std::thread::scope`. The traits are
//! also implemented for `&mut T` and `Box<T>`: hand the engine `&mut my_strategy` to keep it
//! and read its statistics after the run.

use crate::solution::Solution;
use crate::state::{Problem, WorkingSolution};
use crate::stop::Halt;
use crate::subgraph::{SubGraph, SubProblem};
use std::time::Instant;

/// The random number generator handed to every strategy (seeded once per run).
pub type SolverRng = rand_chacha::ChaCha8Rng;

/// The error a strategy may return; the engine wraps it with the stage's name.
pub type StrategyError = Box<dyn std::error::Error + Send + Sync>;

/// Builds the first solution (and, on restarts from scratch, fresh ones).
pub trait InitialSolution: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// Returns a feasible solution of `problem` (the engine validates it).
    ///
    /// A builder that can take long (a million customers) checks `halt` about every second or
    /// more often and, once it is due, returns the best complete solution it has (the routes
    /// merged so far, a local search's current solution), or an error where it has none: the
    /// run's time limit and stop signals then hold in this phase too.
    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError>;
}

/// Cuts the current solution into candidate sub-graphs.
pub trait SubGraphBuilder: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// The candidate SGs of `state` (each a set of whole tours); an error ends the run.
    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError>;
}

/// What a scorer knows about the search besides the SGs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct ScoreContext {
    /// Iterations done so far.
    pub iteration: u64,
    /// Fraction of the budget used, in `[0, 1]`.
    pub progress: f64,
}

impl ScoreContext {
    /// The context after `iteration` iterations with `progress` of the budget used.
    pub fn new(iteration: u64, progress: f64) -> Self {
        Self {
            iteration,
            progress,
        }
    }
}

/// Estimates each SG's improvement potential (higher = more promising).
pub trait Scorer: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// One score per SG, in the same order; an error ends the run (wrap the scorer in a
    /// [`FallbackScorer`](crate::FallbackScorer) to answer with another one instead).
    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError>;

    /// Called once the SGs chosen from the last call's scores were recreated, with what each
    /// recreation gained, before the candidate is accepted or rejected; `state` and
    /// `subgraphs` are those of that call. The default ignores it; a scorer that remembers
    /// where the sub-solver was sent, or learns from its own run, keeps it.
    fn observe(
        &mut self,
        _problem: &Problem,
        _state: &WorkingSolution,
        _subgraphs: &[SubGraph],
        _outcomes: &[SgOutcome],
    ) {
    }
}

/// What one recreated SG gave (see [`Scorer::observe`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SgOutcome {
    /// Its index in the SG list of the call.
    pub subgraph: usize,
    /// Its cost before less its cost after the recreation (negative when the recreation is
    /// dearer).
    pub gain: f64,
}

/// Which recreated SGs go into the candidate solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Keep {
    /// Only the single best recreated SG (largest gain, possibly negative).
    Best,
    /// Every SG whose recreation improved it (the chosen SGs must be disjoint); when none
    /// improved, the least bad one, so that the acceptance rule can still take a worse step.
    AllImproving,
}

/// The SGs chosen for one iteration and how to combine their recreations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Selection {
    /// Indices into the SG list.
    pub chosen: Vec<usize>,
    /// How the recreated SGs are inserted.
    pub keep: Keep,
}

/// Picks the SGs to ruin and recreate from their scores.
pub trait Selector: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// Chooses among `subgraphs` (never empty) of `state` given their `scores`; an error ends
    /// the run.
    fn select(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng,
    ) -> Result<Selection, StrategyError>;
}

/// Rebuilds a batch of ruined SGs, each as a standalone CVRP.
pub trait Recreate: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// One feasible solution per sub-problem, in sub-instance ids, in the same order.
    ///
    /// `deadline` is the run's time limit: long-running recreators should return their best
    /// so far when it passes.
    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError>;
}

/// The costs an acceptance rule decides on.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct AcceptContext {
    /// Cost of the candidate solution.
    pub candidate: f64,
    /// Cost of the current solution.
    pub current: f64,
    /// Best cost found so far.
    pub best: f64,
    /// Fraction of the budget used, in `[0, 1]`.
    pub progress: f64,
    /// Number of customers of the instance (for scaling to cost per customer).
    pub num_customers: usize,
}

impl AcceptContext {
    /// The context of one decision.
    pub fn new(
        candidate: f64,
        current: f64,
        best: f64,
        progress: f64,
        num_customers: usize,
    ) -> Self {
        Self {
            candidate,
            current,
            best,
            progress,
            num_customers,
        }
    }
}

/// Decides whether the candidate replaces the current solution.
pub trait Acceptance: Send {
    /// A short name for logs and summaries.
    fn name(&self) -> &str;

    /// `true` to move to the candidate.
    fn accept(&mut self, context: AcceptContext, rng: &mut SolverRng) -> bool;

    /// Called when the engine restarts the search; rules with a schedule may reset it.
    fn restarted(&mut self) {}
}

/// `impl Trait for &mut T` and `impl Trait for Box<T>` forwarding every method.
macro_rules! forward {
    ($trait:ident { $(fn $method:ident(&mut self $(, $arg:ident: $ty:ty)*) -> $ret:ty;)* }) => {
        impl<T: $trait + ?Sized> $trait for &mut T {
            fn name(&self) -> &str {
                (**self).name()
            }
            $(fn $method(&mut self $(, $arg: $ty)*) -> $ret {
                (**self).$method($($arg),*)
            })*
        }
        impl<T: $trait + ?Sized> $trait for Box<T> {
            fn name(&self) -> &str {
                (**self).name()
            }
            $(fn $method(&mut self $(, $arg: $ty)*) -> $ret {
                (**self).$method($($arg),*)
            })*
        }
    };
}

forward!(InitialSolution {
    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng
    ) -> Result<Solution, StrategyError>;
});
forward!(SubGraphBuilder {
    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        rng: &mut SolverRng
    ) -> Result<Vec<SubGraph>, StrategyError>;
});
forward!(Scorer {
    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng
    ) -> Result<Vec<f64>, StrategyError>;
    fn observe(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome]
    ) -> ();
});
forward!(Selector {
    fn select(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        scores: &[f64],
        rng: &mut SolverRng
    ) -> Result<Selection, StrategyError>;
});
forward!(Recreate {
    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng
    ) -> Result<Vec<Solution>, StrategyError>;
});
forward!(Acceptance {
    fn accept(&mut self, context: AcceptContext, rng: &mut SolverRng) -> bool;
    fn restarted(&mut self) -> ();
});
