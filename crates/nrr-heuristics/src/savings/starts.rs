//! [`SavingsStarts`]: one savings start per radial weight, each improved by the local search.

use super::Savings;
use crate::GranularSearch;
use crate::alternative::cheapest_of;
use nrr_core::{Halt, InitialSolution, Problem, Solution, SolverRng, StrategyError};
use rayon::prelude::*;

/// The savings solution of each radial weight of a [`Savings`], each improved by a
/// [`GranularSearch`], the cheapest kept (named `"savings(mu 0,1)+ls"`).
///
/// The same result as a [`Cheapest`](crate::Cheapest) of one
/// [`Improved`](crate::Improved) savings per weight, rng included, but the candidate pairs
/// (and the long neighbour lists where [`SavingsParams::neighbours`](super::SavingsParams)
/// asks for them) are gathered once for all weights instead of once per weight: on Molise
/// (50,000 customers, 1,000 neighbours, one thread) the starts of μ = 0, 1 and (over 40
/// neighbours) 2, each improved, took 13.6 s instead of 23.8 with this and the per-customer
/// heaps of the merge (most of it this). The weights are merged and improved side by side
/// in the rayon pool.
///
/// ```
/// use nrr_core::{InitialSolution, Problem, SolverRng};
/// use nrr_heuristics::savings::{RadialWeights, SavingsParams, SavingsStarts};
/// use nrr_heuristics::{GranularSearch, Savings};
/// use rand::SeedableRng;
///
/// let problem = Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap());
/// let mu = RadialWeights::Cheapest(vec![0.0, 1.0]);
/// let savings = Savings::new(SavingsParams { mu, ..Default::default() })?;
/// let mut init = SavingsStarts::new(savings, GranularSearch::default());
/// assert_eq!(init.name(), "savings(mu 0,1)+ls");
/// let s = init.initial(&problem, &nrr_core::Halt::never(), &mut SolverRng::seed_from_u64(1)).unwrap();
/// s.validate(problem.instance()).unwrap();
/// # Ok::<(), nrr_core::params::ParamError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SavingsStarts {
    savings: Savings,
    search: GranularSearch,
    name: String,
}

impl SavingsStarts {
    /// One start per radial weight of `savings`, each improved by `search`.
    pub fn new(savings: Savings, search: GranularSearch) -> Self {
        let weights: Vec<String> = savings
            .params()
            .mu
            .values()
            .iter()
            .map(|mu| mu.to_string())
            .collect();
        let name = format!("savings(mu {})+ls", weights.join(","));
        Self {
            savings,
            search,
            name,
        }
    }
}

impl InitialSolution for SavingsStarts {
    fn name(&self) -> &str {
        &self.name
    }

    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let origin = rng.clone();
        let inst = problem.instance();
        let search = &self.search;
        let built: Vec<(Result<Solution, StrategyError>, SolverRng)> = self
            .savings
            .routes_per_weight(problem, halt)
            .into_par_iter()
            .map(|routes| {
                let mut own = origin.clone();
                let start = Solution::new(routes);
                // An infeasible start is left for the engine to report, as `Improved` does.
                let improved = match start.validate(inst) {
                    Ok(()) => search.improve(problem, &start, halt, &mut own),
                    Err(_) => start,
                };
                (Ok(improved), own)
            })
            .collect();
        cheapest_of(problem, built, rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::savings::{RadialWeights, SavingsParams};
    use crate::{Cheapest, Improved};
    use rand::SeedableRng;

    #[test]
    fn same_start_and_rng_as_one_improved_savings_per_weight() {
        let inst = nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap();
        let problem = Problem::new(inst);
        let params = SavingsParams {
            mu: RadialWeights::Cheapest(vec![0.0, 1.0, 2.0]),
            neighbours: Some(60),
            ..SavingsParams::default()
        };
        let savings = Savings::new(params).unwrap();
        for seed in [1, 2] {
            let (mut r1, mut r2) = (
                SolverRng::seed_from_u64(seed),
                SolverRng::seed_from_u64(seed),
            );
            let a = SavingsStarts::new(savings.clone(), GranularSearch::default())
                .initial(&problem, &Halt::never(), &mut r1)
                .unwrap();
            let mut cheapest = Cheapest::new(
                savings
                    .split_weights()
                    .into_iter()
                    .map(|s| Box::new(Improved::new(s)) as Box<dyn InitialSolution>)
                    .collect(),
            );
            let b = cheapest.initial(&problem, &Halt::never(), &mut r2).unwrap();
            assert_eq!(a, b, "seed {seed}");
            assert_eq!(r1, r2, "seed {seed}");
        }
    }
}
