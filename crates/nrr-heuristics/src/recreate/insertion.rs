//! Best insertion from scratch: the recreate step of the paper's RR baseline.

use super::matrix::DistanceMatrix;
use super::plan::{Blinker, Plan};
use super::solve_batch;
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{Instance, Recreate, Solution, SolverRng, StrategyError, SubProblem};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// In which order [`BestInsertion`] inserts the customers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InsertionOrder {
    /// A uniformly random permutation (the reference RR baseline).
    #[default]
    Random,
    /// By decreasing distance to the depot (ties by id), i.e. farthest first.
    FarthestFirst,
}

/// Rebuilds each sub-problem from empty routes by cheapest insertion.
///
/// The customers are taken in [`InsertionOrder`]; each goes to its cheapest feasible position
/// over all routes, or onto a new route when no route has room. The warm start
/// ([`SubProblem::current`]) is ignored, so the result may be worse than before (the engine
/// then keeps the old tours, or lets its acceptance rule decide). Deterministic given the rng;
/// the batch is solved in parallel with rayon, one rng per sub-problem seeded from `rng`.
///
/// ```
/// use nrr_core::Recreate;
/// use nrr_heuristics::recreate::{BestInsertion, BestInsertionParams, InsertionOrder};
///
/// let recreate = BestInsertion::new(BestInsertionParams {
///     order: InsertionOrder::FarthestFirst,
/// });
/// assert_eq!(recreate.name(), "best_insertion");
/// ```
#[derive(Debug, Clone, Default)]
pub struct BestInsertion {
    params: BestInsertionParams,
}

/// Parameters of [`BestInsertion`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BestInsertionParams {
    /// The order customers are inserted in (default [`InsertionOrder::Random`]).
    pub order: InsertionOrder,
}

impl Params for BestInsertionParams {
    fn check(&self, _: &mut Check) -> Result<(), ParamError> {
        Ok(())
    }
}

impl BestInsertion {
    /// Best insertion with `params` (every value is in range).
    pub fn new(params: BestInsertionParams) -> Self {
        Self { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &BestInsertionParams {
        &self.params
    }

    /// Builds a solution of `instance` by best insertion.
    pub fn solve(&self, instance: &Instance, rng: &mut SolverRng) -> Solution {
        let m = DistanceMatrix::new(instance);
        let mut customers: Vec<u32> = (1..=m.num_customers() as u32).collect();
        match self.params.order {
            InsertionOrder::Random => customers.shuffle(rng),
            InsertionOrder::FarthestFirst => {
                customers.sort_by(|&a, &b| m.get(0, b).total_cmp(&m.get(0, a)).then(a.cmp(&b)))
            }
        }
        let mut plan = Plan::empty(&m);
        let mut never = Blinker::never();
        for c in customers {
            plan.insert_cheapest(&m, c, &mut never, rng);
        }
        plan.to_solution()
    }
}

impl Recreate for BestInsertion {
    fn name(&self) -> &str {
        "best_insertion"
    }

    fn recreate(
        &mut self,
        batch: &[SubProblem],
        _deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        Ok(solve_batch(batch, rng, |sub, rng| {
            self.solve(sub.instance(), rng)
        }))
    }
}
