//! [`ByCountScorer`]: one scorer where a call's count of candidate SGs is in a range, another
//! outside it.

use crate::state::{Problem, WorkingSolution};
use crate::strategy::{ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError};
use crate::subgraph::SubGraph;
use std::ops::RangeInclusive;

/// What a [`ByCountScorer`] did so far.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct ByCountStats {
    /// Scoring calls.
    pub calls: u64,
    /// Calls with a candidate count in the range, answered by the `many` scorer.
    pub many_calls: u64,
}

/// Scores a call's SGs with `many` when their count is in `candidates` (e.g. `300..=1500`),
/// and with `few` otherwise: a learned choice where there are many candidates to choose from
/// and scoring them all stays cheap, a uniform one where the selection takes most of them
/// anyway or where there are too many to score.
///
/// Each outcome goes to the scorer that answered the call it follows (a scorer's memory is
/// kept from its own calls), so a run whose candidate count never enters the range is exactly
/// a run of `few`.
///
/// ```
/// use nrr_core::*;
/// use rand::SeedableRng;
///
/// /// Every SG scores `self.0`.
/// struct Constant(f64);
/// impl Scorer for Constant {
///     fn name(&self) -> &str {
///         "constant"
///     }
///     fn score(
///         &mut self,
///         _: &Problem,
///         _: &WorkingSolution,
///         subgraphs: &[SubGraph],
///         _: ScoreContext,
///         _: &mut SolverRng,
///     ) -> Result<Vec<f64>, StrategyError> {
///         Ok(vec![self.0; subgraphs.len()])
///     }
/// }
///
/// // Depot and three customers, two tours.
/// let matrix = ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0])?;
/// let problem = Problem::new(Instance::from_matrix("tiny", matrix, vec![0, 1, 1, 1], 2)?);
/// let solution = Solution::new(vec![vec![1, 2], vec![3]]);
/// let state = WorkingSolution::from_solution(problem.instance(), &solution);
/// let one = [SubGraph::new(&state, vec![0])];
/// let two = [SubGraph::new(&state, vec![0]), SubGraph::new(&state, vec![1])];
///
/// let mut scorer = ByCountScorer::new(2..=5, Constant(1.0), Constant(9.0));
/// let mut rng = SolverRng::seed_from_u64(1);
/// let context = ScoreContext::new(0, 0.0);
/// assert_eq!(scorer.score(&problem, &state, &one, context, &mut rng)?, [1.0]);
/// assert_eq!(scorer.score(&problem, &state, &two, context, &mut rng)?, [9.0, 9.0]);
/// assert_eq!((scorer.stats().calls, scorer.stats().many_calls), (2, 1));
/// # Ok::<(), StrategyError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ByCountScorer<F, M> {
    candidates: RangeInclusive<usize>,
    few: F,
    many: M,
    /// Whether `many` answered the last call (it then gets that call's outcomes).
    many_last: bool,
    stats: ByCountStats,
}

impl<F: Scorer, M: Scorer> ByCountScorer<F, M> {
    /// Scores with `many` on calls with a count of SGs in `candidates`, with `few` on the rest.
    pub fn new(candidates: RangeInclusive<usize>, few: F, many: M) -> Self {
        Self {
            candidates,
            few,
            many,
            many_last: false,
            stats: ByCountStats::default(),
        }
    }

    /// Calls, and how many of them `many` answered.
    pub fn stats(&self) -> &ByCountStats {
        &self.stats
    }

    /// The scorer of the calls with a candidate count outside the range.
    pub fn few(&self) -> &F {
        &self.few
    }

    /// The scorer of the calls with a candidate count in the range.
    pub fn many(&self) -> &M {
        &self.many
    }
}

impl<F: Scorer, M: Scorer> Scorer for ByCountScorer<F, M> {
    fn name(&self) -> &str {
        "by-count"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        self.stats.calls += 1;
        self.many_last = self.candidates.contains(&subgraphs.len());
        if self.many_last {
            self.stats.many_calls += 1;
            self.many.score(problem, state, subgraphs, context, rng)
        } else {
            self.few.score(problem, state, subgraphs, context, rng)
        }
    }

    fn observe(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        if self.many_last {
            self.many.observe(problem, state, subgraphs, outcomes);
        } else {
            self.few.observe(problem, state, subgraphs, outcomes);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ExplicitMatrix, Instance, Solution};
    use rand::SeedableRng;

    /// Scores every SG `value`; counts its calls and the outcomes it was shown.
    struct Counting {
        value: f64,
        calls: usize,
        observed: Vec<usize>,
    }

    impl Counting {
        fn new(value: f64) -> Self {
            Self {
                value,
                calls: 0,
                observed: Vec::new(),
            }
        }
    }

    impl Scorer for Counting {
        fn name(&self) -> &str {
            "counting"
        }

        fn score(
            &mut self,
            _: &Problem,
            _: &WorkingSolution,
            subgraphs: &[SubGraph],
            _: ScoreContext,
            _: &mut SolverRng,
        ) -> Result<Vec<f64>, StrategyError> {
            self.calls += 1;
            Ok(vec![self.value; subgraphs.len()])
        }

        fn observe(&mut self, _: &Problem, _: &WorkingSolution, sgs: &[SubGraph], _: &[SgOutcome]) {
            self.observed.push(sgs.len());
        }
    }

    #[test]
    fn each_call_goes_by_its_count_and_its_outcomes_follow_it() {
        let m = ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0]).unwrap();
        let problem = Problem::new(Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap());
        let state = WorkingSolution::from_solution(
            problem.instance(),
            &Solution::new(vec![vec![1, 2], vec![3]]),
        );
        let one = vec![SubGraph::new(&state, vec![0])];
        let two = vec![one[0].clone(), SubGraph::new(&state, vec![1])];
        let three = vec![two[0].clone(), two[1].clone(), two[1].clone()];
        let mut scorer = ByCountScorer::new(2..=2, Counting::new(1.0), Counting::new(9.0));
        let mut rng = SolverRng::seed_from_u64(0);
        let outcome = [SgOutcome {
            subgraph: 0,
            gain: 1.0,
        }];
        for sgs in [&one, &two, &three, &two, &one] {
            let ctx = ScoreContext::new(0, 0.0);
            let scores = scorer.score(&problem, &state, sgs, ctx, &mut rng).unwrap();
            assert_eq!(scores.len(), sgs.len());
            assert_eq!(scores[0], if sgs.len() == 2 { 9.0 } else { 1.0 });
            scorer.observe(&problem, &state, sgs, &outcome);
        }
        assert_eq!((scorer.few().calls, scorer.many().calls), (3, 2));
        assert_eq!(scorer.few().observed, [1, 3, 1]);
        assert_eq!(scorer.many().observed, [2, 2]);
        assert_eq!(
            scorer.stats(),
            &ByCountStats {
                calls: 5,
                many_calls: 2
            }
        );
        assert_eq!(scorer.name(), "by-count");
    }
}
