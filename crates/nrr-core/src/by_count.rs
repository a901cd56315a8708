//! [`ByCountScorer`]: one scorer where a call's count of candidate SGs is in a range (until
//! it has recreated them all a given number of times), another outside it.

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
    /// SGs recreated from `many`'s scores.
    pub many_recreations: u64,
    /// The call from which `few` answers every call because `many`'s recreations reached
    /// [`ByCountScorer::with_max_recreations`] times the candidates (1-based; `None`: not yet).
    pub saturated_at: Option<u64>,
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
/// With [`with_max_recreations`](Self::with_max_recreations)`(r)`, `few` also answers every
/// call from the first one whose SGs `many`'s picks have recreated `r` times over (recreations
/// so far ≥ `r` × the call's count): a choice that pays while part of the solution was left
/// alone can stop paying once every candidate was rebuilt many times.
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
///
/// // Once `many`'s calls recreated 1.5 times the two SGs (3 recreations), `few` answers.
/// let mut scorer = ByCountScorer::new(2..=5, Constant(1.0), Constant(9.0)).with_max_recreations(1.5);
/// let outcomes = [SgOutcome { subgraph: 0, gain: 0.0 }, SgOutcome { subgraph: 1, gain: 0.0 }];
/// for expected in [9.0, 9.0, 1.0, 1.0] {
///     assert_eq!(scorer.score(&problem, &state, &two, context, &mut rng)?[0], expected);
///     scorer.observe(&problem, &state, &two, &outcomes);
/// }
/// assert_eq!(scorer.stats().saturated_at, Some(3));
/// # Ok::<(), StrategyError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ByCountScorer<F, M> {
    candidates: RangeInclusive<usize>,
    /// `many` answers while its recreations are below this many times the candidates.
    max_recreations: f64,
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
            max_recreations: f64::INFINITY,
            few,
            many,
            many_last: false,
            stats: ByCountStats::default(),
        }
    }

    /// `few` answers every call from the first one whose candidates `many`'s picks have
    /// recreated `times` over (`many`'s recreations so far ≥ `times` × the call's SG count).
    /// Without it `many` answers every call in the range.
    pub fn with_max_recreations(mut self, times: f64) -> Self {
        self.max_recreations = times;
        self
    }

    /// Calls, how many of them `many` answered, and whether it stopped.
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
        let count = subgraphs.len();
        let in_range = self.candidates.contains(&count);
        if in_range
            && self.stats.saturated_at.is_none()
            && self.stats.many_recreations as f64 >= self.max_recreations * count as f64
        {
            self.stats.saturated_at = Some(self.stats.calls);
        }
        self.many_last = in_range && self.stats.saturated_at.is_none();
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
            self.stats.many_recreations += outcomes.len() as u64;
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

    /// Depot and three customers in two tours.
    fn two_tours() -> (Problem, WorkingSolution) {
        let m = ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0]).unwrap();
        let problem = Problem::new(Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap());
        let state = WorkingSolution::from_solution(
            problem.instance(),
            &Solution::new(vec![vec![1, 2], vec![3]]),
        );
        (problem, state)
    }

    #[test]
    fn each_call_goes_by_its_count_and_its_outcomes_follow_it() {
        let (problem, state) = two_tours();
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
                many_calls: 2,
                many_recreations: 2,
                saturated_at: None,
            }
        );
        assert_eq!(scorer.name(), "by-count");
    }

    #[test]
    fn many_stops_once_its_recreations_reach_the_bound_counted_on_calls_in_range() {
        let (problem, state) = two_tours();
        let one = vec![SubGraph::new(&state, vec![0])];
        let four = vec![one[0].clone(); 4];
        let outcomes = [0, 1].map(|subgraph| SgOutcome {
            subgraph,
            gain: 0.0,
        });
        // Bound 1.0 on calls of four SGs: `many` answers until it has recreated four SGs
        // (two calls of two); the calls of one SG between them go to `few` and neither count
        // towards the bound nor trip it (two recreations are more than one SG).
        let mut scorer = ByCountScorer::new(4..=4, Counting::new(1.0), Counting::new(9.0))
            .with_max_recreations(1.0);
        let mut rng = SolverRng::seed_from_u64(0);
        let mut answers = Vec::new();
        for sgs in [&four, &one, &four, &one, &four, &four] {
            let ctx = ScoreContext::new(0, 0.0);
            answers.push(scorer.score(&problem, &state, sgs, ctx, &mut rng).unwrap()[0]);
            scorer.observe(&problem, &state, sgs, &outcomes);
        }
        assert_eq!(answers, [9.0, 1.0, 9.0, 1.0, 1.0, 1.0]);
        assert_eq!(scorer.many().observed, [4, 4]);
        assert_eq!(scorer.few().observed, [1, 1, 4, 4]);
        let stats = scorer.stats();
        assert_eq!(
            (stats.many_calls, stats.many_recreations, stats.saturated_at),
            (2, 4, Some(5))
        );
    }
}
