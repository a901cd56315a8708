//! [`Alternative`]: two initial solutions, the second kept unless it costs much more.
//!
//! The cheaper start is not always the better one for the search. With a depot at the edge of
//! the customers and long tours, savings (improved by the granular local search) builds compact
//! tours that reach their region over long empty legs; the sweep's angular sectors are
//! petals that serve customers on the way out and back, as the best known solutions do, at a
//! higher cost: Leuven2 (46 tours of 87) 1.6 % above savings, Brussels2 11 %. The SG search
//! keeps the shape it starts from (an SG holds a few neighbouring tours, and moving a tour's
//! customers onto the legs of others needs tours from all over the instance in one SG), so
//! starting from the petals gave 1.3 % instead of 2.4 % on Leuven2 at 60 s (mean of 3 seeds).

use nrr_core::{InitialSolution, Problem, Solution, SolverRng, StrategyError};

/// The solution of `alternative` where it costs at most `1 + within` times `init`'s, else
/// `init`'s (named `"<init>|<alternative>"`).
///
/// Both are built on every call. The alternative draws from a copy of the rng, so a run that
/// keeps `init`'s solution goes on exactly as a run without the alternative. An alternative that
/// fails (the sweep on an instance without coordinates) or returns an infeasible solution
/// leaves `init`'s; an infeasible solution of `init` is returned for the engine to report.
///
/// ```
/// use nrr_core::{InitialSolution, Problem, SolverRng};
/// use nrr_heuristics::{Alternative, Savings, Sweep};
/// use rand::SeedableRng;
///
/// let problem = Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap());
/// let mut init = Alternative::new(Savings::default(), Sweep::default()).with_within(0.5);
/// assert_eq!(init.name(), "savings|sweep");
/// let s = init.initial(&problem, &mut SolverRng::seed_from_u64(1)).unwrap();
/// s.validate(problem.instance()).unwrap();
/// ```
#[derive(Debug, Clone)]
pub struct Alternative<I, A> {
    init: I,
    alternative: A,
    within: f64,
    name: String,
}

impl<I: InitialSolution, A: InitialSolution> Alternative<I, A> {
    /// `alternative` kept instead of `init` where it costs no more (`within` 0).
    pub fn new(init: I, alternative: A) -> Self {
        let name = format!("{}|{}", init.name(), alternative.name());
        Self {
            init,
            alternative,
            within: 0.0,
            name,
        }
    }

    /// The alternative is kept while it costs at most this fraction more than `init`'s
    /// solution (default 0: only if no costlier; negative and NaN values are 0).
    pub fn with_within(mut self, within: f64) -> Self {
        self.within = within.max(0.0);
        self
    }
}

impl<I: InitialSolution, A: InitialSolution> InitialSolution for Alternative<I, A> {
    fn name(&self) -> &str {
        &self.name
    }

    fn initial(
        &mut self,
        problem: &Problem,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let first = self.init.initial(problem, rng)?;
        let inst = problem.instance();
        if first.validate(inst).is_err() {
            return Ok(first);
        }
        let Ok(other) = self.alternative.initial(problem, &mut rng.clone()) else {
            return Ok(first);
        };
        let keep_other = other.validate(inst).is_ok()
            && other.cost(inst) <= first.cost(inst) * (1.0 + self.within);
        Ok(if keep_other { other } else { first })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Savings, Sweep};
    use nrr_core::{ExplicitMatrix, Instance};
    use rand::SeedableRng;

    fn x101() -> Problem {
        Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap())
    }

    fn run(init: &mut impl InitialSolution, problem: &Problem, rng: &mut SolverRng) -> Solution {
        init.initial(problem, rng).unwrap()
    }

    #[test]
    fn keeps_the_alternative_only_within_its_margin() {
        let problem = x101();
        let inst = problem.instance();
        let rng = || SolverRng::seed_from_u64(4);
        let savings = run(&mut Savings::default(), &problem, &mut rng());
        let sweep = run(&mut Sweep::default(), &problem, &mut rng());
        let ratio = sweep.cost(inst) / savings.cost(inst);
        assert!(ratio > 1.01, "the sweep is costlier here: {ratio}");
        let mut strict = Alternative::new(Savings::default(), Sweep::default());
        assert_eq!(run(&mut strict, &problem, &mut rng()), savings);
        let mut loose =
            Alternative::new(Savings::default(), Sweep::default()).with_within(ratio - 1.0 + 1e-9);
        assert_eq!(run(&mut loose, &problem, &mut rng()), sweep);
        let mut short =
            Alternative::new(Savings::default(), Sweep::default()).with_within(ratio - 1.0 - 1e-6);
        assert_eq!(run(&mut short, &problem, &mut rng()), savings);
    }

    #[test]
    fn the_rng_goes_on_as_without_the_alternative() {
        let problem = x101();
        let mut with = SolverRng::seed_from_u64(9);
        let mut without = SolverRng::seed_from_u64(9);
        let mut init = Alternative::new(Savings::default(), Sweep::default()).with_within(1.0);
        run(&mut init, &problem, &mut with);
        run(&mut Savings::default(), &problem, &mut without);
        assert_eq!(with, without);
    }

    #[test]
    fn a_failing_alternative_leaves_the_first_solution() {
        // No coordinates: the sweep cannot run.
        let m = ExplicitMatrix::from_lower_row(4, vec![2.0, 2.0, 1.0, 3.0, 2.0, 1.0]).unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap();
        let problem = Problem::new(inst);
        let mut init = Alternative::new(Savings::default(), Sweep::default()).with_within(10.0);
        let s = run(&mut init, &problem, &mut SolverRng::seed_from_u64(1));
        let savings = run(
            &mut Savings::default(),
            &problem,
            &mut SolverRng::seed_from_u64(1),
        );
        assert_eq!(s, savings);
    }
}
