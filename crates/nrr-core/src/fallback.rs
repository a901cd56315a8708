//! [`FallbackScorer`]: a scorer that answers with a second scorer where the first one fails.

use crate::state::{Problem, WorkingSolution};
use crate::strategy::{ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError};
use crate::subgraph::SubGraph;

/// What a [`FallbackScorer`] did so far.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct FallbackStats {
    /// Scoring calls.
    pub calls: u64,
    /// Calls the primary scorer failed, answered by the fallback scorer.
    pub fallbacks: u64,
    /// The message of the primary scorer's first error, if it ever failed.
    pub first_error: Option<String>,
}

/// Both scorers of a [`FallbackScorer`] failed on the same call.
#[derive(Debug, thiserror::Error)]
#[error("the primary scorer failed ({primary}), and so did the fallback scorer: {fallback}")]
pub struct FallbackError {
    /// The primary scorer's error.
    pub primary: StrategyError,
    /// The fallback scorer's error.
    #[source]
    pub fallback: StrategyError,
}

/// Scores with `primary`; on a call where it returns an error, answers with `fallback` instead
/// (for that call only: the next call asks `primary` again).
///
/// The fallbacks are counted and the primary's first error is kept in [`Self::stats`], so a
/// caller that lends the scorer to the engine (`with_scorer(&mut scorer)`) can report them after
/// the run. A call both scorers fail returns a [`FallbackError`] (the run then ends with it).
///
/// ```
/// use nrr_core::*;
/// use rand::SeedableRng;
///
/// /// A scorer whose model is missing.
/// struct Broken;
/// impl Scorer for Broken {
///     fn name(&self) -> &str {
///         "broken"
///     }
///     fn score(
///         &mut self,
///         _: &Problem,
///         _: &WorkingSolution,
///         _: &[SubGraph],
///         _: ScoreContext,
///         _: &mut SolverRng,
///     ) -> Result<Vec<f64>, StrategyError> {
///         Err("no model loaded".into())
///     }
/// }
///
/// /// Every SG scores its number of customers.
/// struct Size;
/// impl Scorer for Size {
///     fn name(&self) -> &str {
///         "size"
///     }
///     fn score(
///         &mut self,
///         _: &Problem,
///         _: &WorkingSolution,
///         subgraphs: &[SubGraph],
///         _: ScoreContext,
///         _: &mut SolverRng,
///     ) -> Result<Vec<f64>, StrategyError> {
///         Ok(subgraphs.iter().map(|g| g.num_customers() as f64).collect())
///     }
/// }
///
/// // Depot and three customers, two tours.
/// let matrix = ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0])?;
/// let problem = Problem::new(Instance::from_matrix("tiny", matrix, vec![0, 1, 1, 1], 2)?);
/// let solution = Solution::new(vec![vec![1, 2], vec![3]]);
/// let state = WorkingSolution::from_solution(problem.instance(), &solution);
/// let subgraphs = [SubGraph::new(&state, vec![0]), SubGraph::new(&state, vec![1])];
///
/// let mut scorer = FallbackScorer::new(Broken, Size);
/// let mut rng = SolverRng::seed_from_u64(1);
/// let scores = scorer.score(&problem, &state, &subgraphs, ScoreContext::new(0, 0.0), &mut rng)?;
/// assert_eq!(scores, [2.0, 1.0]);
/// assert_eq!(scorer.stats().fallbacks, 1);
/// assert_eq!(scorer.stats().first_error.as_deref(), Some("no model loaded"));
/// # Ok::<(), StrategyError>(())
/// ```
#[derive(Debug, Clone)]
pub struct FallbackScorer<P, F> {
    primary: P,
    fallback: F,
    stats: FallbackStats,
}

impl<P: Scorer, F: Scorer> FallbackScorer<P, F> {
    /// Scores with `primary`, and with `fallback` where `primary` fails.
    pub fn new(primary: P, fallback: F) -> Self {
        Self {
            primary,
            fallback,
            stats: FallbackStats::default(),
        }
    }

    /// Calls, fallbacks and the primary's first error.
    pub fn stats(&self) -> &FallbackStats {
        &self.stats
    }

    /// The primary scorer (e.g. to read its own statistics).
    pub fn primary(&self) -> &P {
        &self.primary
    }

    /// The fallback scorer.
    pub fn fallback(&self) -> &F {
        &self.fallback
    }
}

impl<P: Scorer, F: Scorer> Scorer for FallbackScorer<P, F> {
    fn name(&self) -> &str {
        "fallback"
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
        let primary = match self.primary.score(problem, state, subgraphs, context, rng) {
            Ok(scores) => return Ok(scores),
            Err(e) => e,
        };
        self.stats.fallbacks += 1;
        if self.stats.first_error.is_none() {
            self.stats.first_error = Some(primary.to_string());
        }
        self.fallback
            .score(problem, state, subgraphs, context, rng)
            .map_err(|fallback| FallbackError { primary, fallback }.into())
    }

    /// Both scorers see every outcome, so that either one's memory is current whichever
    /// answered the call.
    fn observe(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        self.primary.observe(problem, state, subgraphs, outcomes);
        self.fallback.observe(problem, state, subgraphs, outcomes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ExplicitMatrix, Instance, Solution};
    use rand::SeedableRng;

    /// Scores every SG `value`; fails on the calls listed in `fail_on` (counted from 0).
    struct Scripted {
        value: f64,
        fail_on: Vec<u64>,
        calls: u64,
    }

    impl Scripted {
        fn new(value: f64, fail_on: &[u64]) -> Self {
            Self {
                value,
                fail_on: fail_on.to_vec(),
                calls: 0,
            }
        }
    }

    impl Scorer for Scripted {
        fn name(&self) -> &str {
            "scripted"
        }

        fn score(
            &mut self,
            _: &Problem,
            _: &WorkingSolution,
            subgraphs: &[SubGraph],
            _: ScoreContext,
            _: &mut SolverRng,
        ) -> Result<Vec<f64>, StrategyError> {
            let call = self.calls;
            self.calls += 1;
            if self.fail_on.contains(&call) {
                return Err(format!("call {call} failed").into());
            }
            Ok(vec![self.value; subgraphs.len()])
        }
    }

    fn tiny() -> (Problem, WorkingSolution) {
        let m = ExplicitMatrix::from_lower_row(4, vec![3.0, 4.0, 5.0, 3.0, 4.0, 5.0]).unwrap();
        let problem = Problem::new(Instance::from_matrix("m", m, vec![0, 1, 1, 1], 2).unwrap());
        let solution = Solution::new(vec![vec![1, 2], vec![3]]);
        let state = WorkingSolution::from_solution(problem.instance(), &solution);
        (problem, state)
    }

    #[test]
    fn the_fallback_answers_only_the_calls_the_primary_fails() {
        let (problem, state) = tiny();
        let sgs = [
            SubGraph::new(&state, vec![0]),
            SubGraph::new(&state, vec![1]),
        ];
        let mut scorer = FallbackScorer::new(Scripted::new(1.0, &[1, 3]), Scripted::new(7.0, &[]));
        let mut rng = SolverRng::seed_from_u64(0);
        let scores: Vec<Vec<f64>> = (0..5)
            .map(|i| {
                let ctx = ScoreContext::new(i, 0.0);
                scorer.score(&problem, &state, &sgs, ctx, &mut rng).unwrap()
            })
            .collect();
        let (one, seven) = ([1.0; 2], [7.0; 2]);
        assert_eq!(scores, [one, seven, one, seven, one]);
        let stats = scorer.stats();
        assert_eq!((stats.calls, stats.fallbacks), (5, 2));
        assert_eq!(stats.first_error.as_deref(), Some("call 1 failed"));
        assert_eq!(scorer.primary().calls, 5);
        assert_eq!(scorer.fallback().calls, 2);
        assert_eq!(scorer.name(), "fallback");
    }

    #[test]
    fn a_call_both_scorers_fail_returns_both_errors() {
        let (problem, state) = tiny();
        let sgs = [SubGraph::new(&state, vec![0])];
        let mut scorer = FallbackScorer::new(Scripted::new(1.0, &[0]), Scripted::new(7.0, &[0]));
        let mut rng = SolverRng::seed_from_u64(0);
        let ctx = ScoreContext::new(0, 0.0);
        let err = scorer
            .score(&problem, &state, &sgs, ctx, &mut rng)
            .unwrap_err();
        let both = err.downcast_ref::<FallbackError>().unwrap();
        assert_eq!(both.primary.to_string(), "call 0 failed");
        assert_eq!(both.fallback.to_string(), "call 0 failed");
        assert_eq!(scorer.stats().fallbacks, 1);
        // The next call is the primary's again.
        let s = scorer.score(&problem, &state, &sgs, ctx, &mut rng).unwrap();
        assert_eq!(s, [1.0]);
    }
}
