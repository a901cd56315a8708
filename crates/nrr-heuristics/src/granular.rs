//! [`GranularSearch`]: the local search of the sub-solver run on a whole instance, restricted to
//! each customer's nearest neighbours and driven by a work queue, so that it scales to any `n`;
//! and [`Improved`], an initial solution followed by it.

use crate::recreate::{InstanceDistances, LocalSearch, Plan};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{Halt, InitialSolution, NodeId, Problem, Solution, SolverRng, StrategyError};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Granular local search over a whole instance: relocate, swap, 2-opt and 2-opt*, each move
/// joining a customer to one of its `k` nearest neighbours (the lists of [`Problem`]), with
/// distances computed on the fly (no matrix: memory `O(n · k)`).
///
/// The customers are queued in random order; a customer is scanned against its neighbours and
/// every applied move queues the customers next to the edges it changed again, so the work is
/// proportional to the moves made, not to passes over `n` customers. Deterministic given the
/// rng; never returns a costlier solution than it was given.
///
/// ```
/// use nrr_core::{Halt, Problem, SolverRng};
/// use nrr_heuristics::{GranularSearch, Sweep};
/// use nrr_core::InitialSolution;
/// use rand::SeedableRng;
///
/// let inst = nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap();
/// let problem = Problem::new(inst);
/// let mut rng = SolverRng::seed_from_u64(1);
/// let start = Sweep::default().initial(&problem, &Halt::never(), &mut rng).unwrap();
/// let better = GranularSearch::default().improve(&problem, &start, &Halt::never(), &mut rng);
/// better.validate(problem.instance()).unwrap();
/// assert!(better.cost(problem.instance()) < start.cost(problem.instance()));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct GranularSearch {
    params: GranularParams,
}

/// Parameters of [`GranularSearch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GranularParams {
    /// Nearest neighbours per customer that moves are tried with, at least 1 (default 20, as
    /// the sub-solver's local search; capped by the lists of the [`Problem`]).
    pub neighbours: usize,
}

impl Default for GranularParams {
    fn default() -> Self {
        Self { neighbours: 20 }
    }
}

impl Params for GranularParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("neighbours", self.neighbours as u64, 1)
    }
}

impl GranularSearch {
    /// The local search with `params`, or the first value out of range.
    pub fn new(params: GranularParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &GranularParams {
        &self.params
    }

    /// The neighbour lists in the local search's layout (row `c - 1` for customer `c`).
    fn lists(&self, problem: &Problem) -> Vec<Vec<u32>> {
        let nb = problem.neighbours();
        let k = self.params.neighbours.min(nb.k());
        (1..=problem.instance().num_customers() as NodeId)
            .map(|c| nb.of(c)[..k].to_vec())
            .collect()
    }

    /// A locally optimal solution reached from `solution` (a feasible solution of `problem`),
    /// never costlier than it; where `halt` falls due first, the solution reached by then (the
    /// search looks at it every few hundred customers).
    pub fn improve(
        &self,
        problem: &Problem,
        solution: &Solution,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Solution {
        if halt.is_due() {
            return solution.clone();
        }
        let inst = problem.instance();
        let d = InstanceDistances::new(inst);
        let lists = self.lists(problem);
        let mut plan = Plan::from_routes(&d, solution.routes());
        let before = plan.cost;
        let mut order: Vec<u32> = (1..=inst.num_customers() as u32).collect();
        order.shuffle(rng);
        let mut ls = LocalSearch::new(&d, &lists, self.params.neighbours);
        // A queue round ends when no queued customer had a move left; moves that a load
        // change elsewhere made feasible are found by the next round over everybody.
        while !halt.is_due() && ls.run_queue(&mut plan, &order, halt) > 0 {}
        if plan.cost < before {
            plan.to_solution()
        } else {
            solution.clone()
        }
    }
}

/// An initial solution improved by [`GranularSearch`] before the search starts (named
/// `"<init>+ls"`).
///
/// ```
/// use nrr_heuristics::{Improved, Savings};
/// use nrr_core::InitialSolution;
/// assert_eq!(Improved::new(Savings::default()).name(), "savings+ls");
/// ```
#[derive(Debug, Clone)]
pub struct Improved<I> {
    init: I,
    search: GranularSearch,
    name: String,
}

impl<I: InitialSolution> Improved<I> {
    /// `init` followed by the default [`GranularSearch`].
    pub fn new(init: I) -> Self {
        let name = format!("{}+ls", init.name());
        Self {
            init,
            search: GranularSearch::default(),
            name,
        }
    }

    /// Uses this local search instead of the default one.
    pub fn with_search(mut self, search: GranularSearch) -> Self {
        self.search = search;
        self
    }
}

impl<I: InitialSolution> InitialSolution for Improved<I> {
    fn name(&self) -> &str {
        &self.name
    }

    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let start = self.init.initial(problem, halt, rng)?;
        // An infeasible start is left for the engine to report under the init's name.
        if start.validate(problem.instance()).is_err() {
            return Ok(start);
        }
        Ok(self.search.improve(problem, &start, halt, rng))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Savings;
    use rand::SeedableRng;

    #[test]
    fn improves_savings_and_is_reproducible() {
        let inst = nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap();
        let problem = Problem::new(inst);
        let mut rng = SolverRng::seed_from_u64(3);
        let start = Savings::default()
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        let a = GranularSearch::default().improve(
            &problem,
            &start,
            &Halt::never(),
            &mut SolverRng::seed_from_u64(7),
        );
        let b = GranularSearch::default().improve(
            &problem,
            &start,
            &Halt::never(),
            &mut SolverRng::seed_from_u64(7),
        );
        assert_eq!(a, b);
        a.validate(problem.instance()).unwrap();
        let inst = problem.instance();
        assert!(a.cost(inst) <= start.cost(inst));
        // Its result is a local optimum: running it again changes nothing.
        let again = GranularSearch::default().improve(&problem, &a, &Halt::never(), &mut rng);
        assert_eq!(again, a);
    }
}
