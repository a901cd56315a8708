//! [`Alternative`]: two initial solutions, the second kept unless it costs much more;
//! [`Cheapest`]: the cheapest of several.
//!
//! The cheaper start is not always the better one for the search. With a depot at the edge of
//! the customers and long tours, savings (improved by the granular local search) builds compact
//! tours that reach their region over long empty legs; the sweep's angular sectors are
//! petals that serve customers on the way out and back, as the best known solutions do, at a
//! higher cost: Leuven2 (46 tours of 87) 1.6 % above savings, Brussels2 11 %. The SG search
//! keeps the shape it starts from (an SG holds a few neighbouring tours, and moving a tour's
//! customers onto the legs of others needs tours from all over the instance in one SG), so
//! starting from the petals gave 1.3 % instead of 2.4 % on Leuven2 at 60 s (mean of 3 seeds).

use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{Halt, InitialSolution, Problem, Solution, SolverRng, StrategyError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The solution of `alternative` where it costs at most `1 + within` times `init`'s, else
/// `init`'s (named `"<init>|<alternative>"`).
///
/// Both are built on every call (up to [`AlternativeParams::max_customers`]), at the same time:
/// in the rayon pool, so on two threads where it has them (on Molise, 50,000 customers,
/// nrr-heuristic's start took 11–17 s one after the other, 6–7 s side by side). The
/// alternative draws from a copy of the rng taken before `init` runs, so a run that keeps
/// `init`'s solution goes on exactly as a run without the alternative, whatever the thread
/// count. An alternative that fails (the sweep on an instance without coordinates) or returns
/// an infeasible solution leaves `init`'s; an infeasible solution of `init` is returned for the
/// engine to report.
///
/// ```
/// use nrr_core::{InitialSolution, Problem, SolverRng};
/// use nrr_heuristics::{Alternative, AlternativeParams, Savings, Sweep};
/// use rand::SeedableRng;
///
/// let problem = Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap());
/// let within = AlternativeParams { within: 0.5, ..Default::default() };
/// let mut init = Alternative::new(Savings::default(), Sweep::default(), within).unwrap();
/// assert_eq!(init.name(), "savings|sweep");
/// let s = init.initial(&problem, &nrr_core::Halt::never(), &mut SolverRng::seed_from_u64(1)).unwrap();
/// s.validate(problem.instance()).unwrap();
/// ```
#[derive(Debug, Clone)]
pub struct Alternative<I, A> {
    init: I,
    alternative: A,
    params: AlternativeParams,
    name: String,
}

/// Parameters of [`Alternative`].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AlternativeParams {
    /// The alternative is kept while it costs at most this fraction more than the first
    /// solution, >= 0 (default 0: only if no costlier).
    pub within: f64,
    /// The alternative is built only on instances of at most this many customers, >= 1
    /// (default: on every instance). Above it the first solution is returned without building
    /// the alternative, whose time can outweigh what it gives: on a generated 100,000-customer
    /// instance nrr-heuristic's sweep alternative and its local search took ~66 s and lost to
    /// the savings start (`docs/results/gen100k-radial`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
}

impl Params for AlternativeParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.non_negative("within", self.within)?;
        c.at_least_if_set("max_customers", self.max_customers, 1)
    }
}

impl<I: InitialSolution, A: InitialSolution> Alternative<I, A> {
    /// `alternative` kept instead of `init` as `params` say, or the first value out of range.
    pub fn new(init: I, alternative: A, params: AlternativeParams) -> Result<Self, ParamError> {
        params.validate()?;
        let name = format!("{}|{}", init.name(), alternative.name());
        Ok(Self {
            init,
            alternative,
            params,
            name,
        })
    }
}

impl<I: InitialSolution, A: InitialSolution> InitialSolution for Alternative<I, A> {
    fn name(&self) -> &str {
        &self.name
    }

    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let inst = problem.instance();
        let too_large = self
            .params
            .max_customers
            .is_some_and(|max| inst.num_customers() > max);
        if too_large || halt.is_due() {
            return self.init.initial(problem, halt, rng);
        }
        let mut own = rng.clone();
        let (first, other) = rayon::join(
            || self.init.initial(problem, halt, rng),
            || self.alternative.initial(problem, halt, &mut own),
        );
        let first = first?;
        if first.validate(inst).is_err() {
            return Ok(first);
        }
        let Ok(other) = other else {
            return Ok(first);
        };
        let keep_other = other.validate(inst).is_ok()
            && other.cost(inst) <= first.cost(inst) * (1.0 + self.params.within);
        Ok(if keep_other { other } else { first })
    }
}

/// The cheapest feasible solution of several initial solutions, built in parallel (named
/// `"cheapest(<a>,<b>,…)"`; ties go to the earlier one).
///
/// Every start draws from its own copy of the rng, and the rng then goes on as after the
/// first start alone, so the result depends neither on the thread count nor on how many starts
/// follow the first. Starts that fail or return infeasible solutions are passed over; where all
/// do, the first one's result (its error, or its infeasible solution for the engine to report)
/// is returned.
///
/// ```
/// use nrr_core::{InitialSolution, Problem, SolverRng};
/// use nrr_heuristics::savings::{RadialWeights, SavingsParams};
/// use nrr_heuristics::{Cheapest, Savings};
/// use rand::SeedableRng;
///
/// let problem = Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap());
/// let mut init = Cheapest::new(vec![
///     Box::new(Savings::default()),
///     Box::new(Savings::new(SavingsParams { mu: RadialWeights::One(1.0), ..Default::default() })?),
/// ]);
/// assert_eq!(init.name(), "cheapest(savings,savings)");
/// let s = init.initial(&problem, &nrr_core::Halt::never(), &mut SolverRng::seed_from_u64(1)).unwrap();
/// s.validate(problem.instance()).unwrap();
/// # Ok::<(), nrr_core::params::ParamError>(())
/// ```
pub struct Cheapest {
    starts: Vec<Box<dyn InitialSolution>>,
    name: String,
    others_up_to: Option<usize>,
}

impl Cheapest {
    /// The cheapest of `starts` (at least one).
    ///
    /// # Panics
    /// If `starts` is empty.
    pub fn new(starts: Vec<Box<dyn InitialSolution>>) -> Self {
        assert!(!starts.is_empty(), "Cheapest needs at least one start");
        let names: Vec<&str> = starts.iter().map(|s| s.name()).collect();
        let name = format!("cheapest({})", names.join(","));
        Self {
            starts,
            name,
            others_up_to: None,
        }
    }

    /// Builds the starts after the first only on instances of at most `max` customers (`None`:
    /// on all); above, the first start's solution is returned as it is, with its rng.
    pub fn with_others_up_to(mut self, max: Option<usize>) -> Self {
        self.others_up_to = max;
        self
    }
}

impl std::fmt::Debug for Cheapest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Cheapest")
            .field("name", &self.name)
            .field("others_up_to", &self.others_up_to)
            .finish()
    }
}

impl InitialSolution for Cheapest {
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
        let all = match self.others_up_to {
            Some(max) if problem.instance().num_customers() > max => 1,
            _ => self.starts.len(),
        };
        let built: Vec<(Result<Solution, StrategyError>, SolverRng)> = self.starts[..all]
            .par_iter_mut()
            .map(|start| {
                let mut own = origin.clone();
                (start.initial(problem, halt, &mut own), own)
            })
            .collect();
        cheapest_of(problem, built, rng)
    }
}

/// The cheapest feasible of `built` (the first on ties; the first of all where none is
/// feasible), each start with the rng it ended with: `rng` goes on as the first start's did,
/// so adding a start never changes the run where it loses.
pub(crate) fn cheapest_of(
    problem: &Problem,
    mut built: Vec<(Result<Solution, StrategyError>, SolverRng)>,
    rng: &mut SolverRng,
) -> Result<Solution, StrategyError> {
    let inst = problem.instance();
    let cheapest = built
        .iter()
        .enumerate()
        .filter_map(|(k, (r, _))| match r {
            Ok(s) if s.validate(inst).is_ok() => Some((k, s.cost(inst))),
            _ => None,
        })
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map_or(0, |(k, _)| k);
    *rng = built[0].1.clone();
    built.swap_remove(cheapest).0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parameters keeping the alternative up to `fraction` costlier.
    fn within(fraction: f64) -> AlternativeParams {
        AlternativeParams {
            within: fraction,
            ..AlternativeParams::default()
        }
    }
    use crate::{Improved, Savings, Sweep};
    use nrr_core::{ExplicitMatrix, Instance};
    use rand::SeedableRng;

    fn x101() -> Problem {
        Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap())
    }

    fn run(init: &mut impl InitialSolution, problem: &Problem, rng: &mut SolverRng) -> Solution {
        init.initial(problem, &Halt::never(), rng).unwrap()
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
        let mut strict =
            Alternative::new(Savings::default(), Sweep::default(), within(0.0)).unwrap();
        assert_eq!(run(&mut strict, &problem, &mut rng()), savings);
        let mut loose = Alternative::new(
            Savings::default(),
            Sweep::default(),
            within(ratio - 1.0 + 1e-9),
        )
        .unwrap();
        assert_eq!(run(&mut loose, &problem, &mut rng()), sweep);
        let mut short = Alternative::new(
            Savings::default(),
            Sweep::default(),
            within(ratio - 1.0 - 1e-6),
        )
        .unwrap();
        assert_eq!(run(&mut short, &problem, &mut rng()), savings);

        // Not built above `max_customers` (X-n101-k25 has 100), built up to it.
        let capped = |max| AlternativeParams {
            max_customers: Some(max),
            ..within(ratio - 1.0 + 1e-9)
        };
        let mut small_only =
            Alternative::new(Savings::default(), Sweep::default(), capped(99)).unwrap();
        assert_eq!(run(&mut small_only, &problem, &mut rng()), savings);
        let mut up_to =
            Alternative::new(Savings::default(), Sweep::default(), capped(100)).unwrap();
        assert_eq!(run(&mut up_to, &problem, &mut rng()), sweep);
        let zero = Alternative::new(Savings::default(), Sweep::default(), capped(0));
        assert_eq!(zero.err().unwrap().key, "max_customers");
    }

    #[test]
    fn the_rng_goes_on_as_without_the_alternative() {
        let problem = x101();
        let mut with = SolverRng::seed_from_u64(9);
        let mut without = SolverRng::seed_from_u64(9);
        let mut init = Alternative::new(Savings::default(), Sweep::default(), within(1.0)).unwrap();
        run(&mut init, &problem, &mut with);
        run(&mut Savings::default(), &problem, &mut without);
        assert_eq!(with, without);
    }

    #[test]
    fn cheapest_keeps_the_cheapest_and_the_first_ones_rng() {
        let problem = x101();
        let inst = problem.instance();
        let rng = || SolverRng::seed_from_u64(4);
        // Improved by the local search, which draws from the rng.
        let start = |k: usize| -> Box<dyn InitialSolution> {
            match k {
                0 => Box::new(Improved::new(Savings::default())),
                _ => Box::new(Improved::new(Sweep::default())),
            }
        };
        let savings = run(&mut start(0), &problem, &mut rng());
        let sweep = run(&mut start(1), &problem, &mut rng());
        assert!(sweep.cost(inst) > savings.cost(inst));
        for order in [[0, 1], [1, 0]] {
            let mut init = Cheapest::new(order.iter().map(|&k| start(k)).collect());
            let mut with = rng();
            assert_eq!(run(&mut init, &problem, &mut with), savings);
            let mut first_alone = rng();
            run(&mut start(order[0]), &problem, &mut first_alone);
            assert_eq!(with, first_alone);
            assert_ne!(with, rng());
        }
        // A failing start (the sweep without coordinates) is passed over.
        let m = ExplicitMatrix::from_lower_row(4, vec![2.0, 2.0, 1.0, 3.0, 2.0, 1.0]).unwrap();
        let matrix = Problem::new(Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap());
        let mut init = Cheapest::new(vec![
            Box::new(Sweep::default()),
            Box::new(Savings::default()),
        ]);
        let s = run(&mut init, &matrix, &mut rng());
        assert_eq!(s, run(&mut Savings::default(), &matrix, &mut rng()));
        let mut failing = Cheapest::new(vec![Box::new(Sweep::default())]);
        assert!(
            failing
                .initial(&matrix, &nrr_core::Halt::never(), &mut rng())
                .is_err()
        );
    }

    #[test]
    fn cheapest_builds_the_other_starts_only_up_to_its_size() {
        let problem = x101();
        let rng = || SolverRng::seed_from_u64(4);
        let starts = || -> Vec<Box<dyn InitialSolution>> {
            vec![
                Box::new(Improved::new(Sweep::default())),
                Box::new(Improved::new(Savings::default())),
            ]
        };
        let sweep = run(&mut Improved::new(Sweep::default()), &problem, &mut rng());
        let savings = run(&mut Improved::new(Savings::default()), &problem, &mut rng());
        for (max, expected) in [(None, &savings), (Some(100), &savings), (Some(99), &sweep)] {
            let mut init = Cheapest::new(starts()).with_others_up_to(max);
            assert_eq!(&run(&mut init, &problem, &mut rng()), expected, "{max:?}");
        }
    }

    #[test]
    fn a_failing_alternative_leaves_the_first_solution() {
        // No coordinates: the sweep cannot run.
        let m = ExplicitMatrix::from_lower_row(4, vec![2.0, 2.0, 1.0, 3.0, 2.0, 1.0]).unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap();
        let problem = Problem::new(inst);
        let mut init =
            Alternative::new(Savings::default(), Sweep::default(), within(10.0)).unwrap();
        let s = run(&mut init, &problem, &mut SolverRng::seed_from_u64(1));
        let savings = run(
            &mut Savings::default(),
            &problem,
            &mut SolverRng::seed_from_u64(1),
        );
        assert_eq!(s, savings);
    }
}
