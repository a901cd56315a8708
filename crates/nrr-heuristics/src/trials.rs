//! Where the sub-solver was sent: for every customer, the iteration of its last recreation and
//! of its last recreation that gained, and per SG the features of that history beside the
//! potential scorer's signals ([`TrialFeatures`]); [`RecencyScorer`], the hand-made policy
//! that sends the sub-solver where it has not been for longest.
//!
//! The memory is fed by [`Scorer::observe`], so it sees every SG a run recreated, whatever
//! chose it. It costs two `u32` per customer; a call is `O(customers of its SGs)`.

use crate::scoring::{PotentialScorer, standardised_rho};
use nrr_core::{
    Problem, ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError, SubGraph, WorkingSolution,
};
use rand::Rng;

/// Names of the SG features of [`TrialFeatures::features`], in column order.
pub const TRIAL_FEATURES: [&str; 15] = [
    "progress",
    "size_rel",
    "tours_rel",
    "cost_ratio",
    "rho_z",
    "fill",
    "slack",
    "fresh_share",
    "staleness",
    "age",
    "never_tried",
    "since_tried",
    "tried_last",
    "since_gain",
    "gained_last",
];

/// Iterations after which "since" features saturate (their log scale ends at 1 there).
const SINCE_CAP: f64 = 1000.0;

/// `ln(1 + min(d, cap)) / ln(1 + cap)`, in `[0, 1]`.
fn since_scale(iterations: u64) -> f64 {
    (1.0 + (iterations as f64).min(SINCE_CAP)).ln() / (1.0 + SINCE_CAP).ln()
}

/// The trial history of every customer and the potential scorer's memories, turned into one
/// row of [`TRIAL_FEATURES`] per SG.
///
/// Features (all computed from the SG's customers and tours at the call):
/// - `progress`: the run's progress; `size_rel`, `tours_rel`: customers and tours over the
///   call's mean; `cost_ratio`: cost per customer over the solution's; `rho_z`: the
///   standardised cost over radial-trip cost; `fill`: load over its tours' capacity;
///   `slack`, `fresh_share`, `staleness`, `age` (`ln(1 + mean tour age) / 5`): the
///   potential scorer's signals ([`crate::SgSignals`]).
/// - `never_tried`: share of customers never recreated; `since_tried`: mean over customers
///   of `ln(1 + iterations since their last recreation) / ln(1001)` (1 if never);
///   `tried_last`: share recreated in the previous call; `since_gain`: the same scale since
///   their last recreation that gained (1 if none); `gained_last`: share of the customers
///   tried before whose last recreation gained.
#[derive(Debug, Clone, Default)]
pub struct TrialFeatures {
    signals: PotentialScorer,
    /// `1 +` the iteration of each customer's last recreation, 0 if never (depot included).
    last_tried: Vec<u32>,
    /// `1 +` the iteration of each customer's last recreation that gained, 0 if none.
    last_gain: Vec<u32>,
    /// The iteration of the last [`features`](Self::features) call.
    iteration: u64,
}

impl TrialFeatures {
    /// An empty memory.
    pub fn new() -> Self {
        Self::default()
    }

    /// One row of [`TRIAL_FEATURES`] per SG, row-major; updates the potential signals'
    /// memories as [`PotentialScorer::signals`] does.
    pub fn features(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
    ) -> Vec<f32> {
        let nodes = problem.instance().num_customers() + 1;
        if self.last_tried.len() != nodes {
            self.last_tried = vec![0; nodes];
            self.last_gain = vec![0; nodes];
        }
        self.iteration = context.iteration;
        let signals = self
            .signals
            .signals(problem, state, subgraphs, context.iteration);
        let rho_z = standardised_rho(&signals);
        let count = subgraphs.len().max(1) as f64;
        let mean_size = subgraphs.iter().map(|g| g.num_customers()).sum::<usize>() as f64 / count;
        let mean_tours = subgraphs.iter().map(|g| g.tours().len()).sum::<usize>() as f64 / count;
        let per_customer = state.cost() / problem.instance().num_customers().max(1) as f64;
        let capacity = f64::from(problem.instance().capacity().max(1));
        let now = context.iteration;
        let since = |mark: u32| {
            if mark == 0 {
                1.0
            } else {
                since_scale(now.saturating_sub(u64::from(mark - 1)))
            }
        };
        let mut rows = Vec::with_capacity(subgraphs.len() * TRIAL_FEATURES.len());
        for ((g, s), z) in subgraphs.iter().zip(&signals).zip(&rho_z) {
            let (mut cost, mut load) = (0.0, 0u64);
            let (mut never, mut since_tried, mut last, mut since_gain) = (0usize, 0.0, 0usize, 0.0);
            let (mut tried, mut gained) = (0usize, 0usize);
            for &t in g.tours() {
                let tour = state.tour(t);
                cost += tour.cost();
                load += tour.load();
                for &c in tour.customers() {
                    let (tr, ga) = (self.last_tried[c as usize], self.last_gain[c as usize]);
                    since_tried += since(tr);
                    since_gain += since(ga);
                    if tr == 0 {
                        never += 1;
                    } else {
                        tried += 1;
                        if u64::from(tr) == now {
                            last += 1;
                        }
                        if ga == tr {
                            gained += 1;
                        }
                    }
                }
            }
            let customers = g.num_customers().max(1) as f64;
            let row = [
                context.progress,
                g.num_customers() as f64 / mean_size.max(1.0),
                g.tours().len() as f64 / mean_tours.max(1.0),
                cost / customers / per_customer.max(1e-12),
                *z,
                load as f64 / (g.tours().len().max(1) as f64 * capacity),
                s.slack,
                s.fresh_share,
                s.staleness,
                s.mean_age.ln_1p() / 5.0,
                never as f64 / customers,
                since_tried / customers,
                last as f64 / customers,
                since_gain / customers,
                if tried > 0 {
                    gained as f64 / tried as f64
                } else {
                    0.0
                },
            ];
            rows.extend(row.iter().map(|&v| v as f32));
        }
        rows
    }

    /// Records the recreations of the last [`features`](Self::features) call's SGs.
    pub fn observe(
        &mut self,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        let mark = u32::try_from(self.iteration + 1).unwrap_or(u32::MAX);
        for o in outcomes {
            let Some(g) = subgraphs.get(o.subgraph) else {
                continue;
            };
            for &t in g.tours() {
                for &c in state.tour(t).customers() {
                    if let Some(slot) = self.last_tried.get_mut(c as usize) {
                        *slot = mark;
                        if o.gain > 0.0 {
                            self.last_gain[c as usize] = mark;
                        }
                    }
                }
            }
        }
    }
}

/// Index of `since_tried` in [`TRIAL_FEATURES`].
const SINCE_TRIED: usize = 11;

/// Sends the sub-solver where it has not been for longest: each SG's score is its customers'
/// mean `since_tried` ([`TrialFeatures`]; never-recreated customers count most), ties broken
/// by a uniform draw of at most a thousandth of the score scale. The hand-made baseline of
/// the learned delegate scorer.
#[derive(Debug, Clone, Default)]
pub struct RecencyScorer {
    features: TrialFeatures,
}

impl Scorer for RecencyScorer {
    fn name(&self) -> &str {
        "recency"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        let rows = self.features.features(problem, state, subgraphs, context);
        Ok(rows
            .chunks(TRIAL_FEATURES.len())
            .map(|row| f64::from(row[SINCE_TRIED]) + 1e-3 * rng.random::<f64>())
            .collect())
    }

    fn observe(
        &mut self,
        _: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        outcomes: &[SgOutcome],
    ) {
        self.features.observe(state, subgraphs, outcomes);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric, Solution};
    use rand::SeedableRng;

    /// Four tours of two customers each; SG `i` holds tour `i`.
    fn setup() -> (Problem, WorkingSolution, Vec<SubGraph>) {
        let coords = (0..9)
            .map(|i| Point2::new(f64::from(i) * 3.0, f64::from(i % 2)))
            .collect();
        let inst = Instance::new(
            "t",
            coords,
            vec![0, 1, 1, 1, 1, 1, 1, 1, 1],
            10,
            Metric::Euclidean,
        )
        .unwrap();
        let sol = Solution::new(vec![vec![1, 2], vec![3, 4], vec![5, 6], vec![7, 8]]);
        let state = WorkingSolution::from_solution(&inst, &sol);
        let sgs = (0..4).map(|t| SubGraph::new(&state, vec![t])).collect();
        (Problem::new(inst), state, sgs)
    }

    fn column(rows: &[f32], name: &str) -> Vec<f32> {
        let c = TRIAL_FEATURES.iter().position(|&n| n == name).unwrap();
        rows.chunks(TRIAL_FEATURES.len()).map(|r| r[c]).collect()
    }

    #[test]
    fn recreated_customers_are_remembered_with_their_gain() {
        assert_eq!(TRIAL_FEATURES[SINCE_TRIED], "since_tried");
        let (problem, state, sgs) = setup();
        let mut f = TrialFeatures::new();
        let rows = f.features(&problem, &state, &sgs, ScoreContext::new(0, 0.0));
        assert_eq!(rows.len(), 4 * TRIAL_FEATURES.len());
        assert_eq!(column(&rows, "never_tried"), vec![1.0; 4]);
        assert_eq!(column(&rows, "since_tried"), vec![1.0; 4]);
        let outcomes = [
            SgOutcome {
                subgraph: 0,
                gain: 5.0,
            },
            SgOutcome {
                subgraph: 2,
                gain: 0.0,
            },
        ];
        f.observe(&state, &sgs, &outcomes);
        let rows = f.features(&problem, &state, &sgs, ScoreContext::new(1, 0.5));
        assert_eq!(column(&rows, "never_tried"), vec![0.0, 1.0, 0.0, 1.0]);
        assert_eq!(column(&rows, "tried_last"), vec![1.0, 0.0, 1.0, 0.0]);
        assert_eq!(column(&rows, "gained_last"), vec![1.0, 0.0, 0.0, 0.0]);
        let since = column(&rows, "since_tried");
        assert!(since[0] < 0.2 && since[0] > 0.0 && since[0] == since[2]);
        assert_eq!(column(&rows, "since_gain")[2], 1.0, "never gained");
        assert_eq!(column(&rows, "progress"), vec![0.5; 4]);
        // Ten calls later the tried customers are older, and no longer tried last.
        let rows = f.features(&problem, &state, &sgs, ScoreContext::new(11, 0.6));
        assert_eq!(column(&rows, "tried_last"), vec![0.0; 4]);
        assert!(column(&rows, "since_tried")[0] > since[0]);
    }

    #[test]
    fn recency_prefers_what_was_not_recreated_for_longest() {
        let (problem, state, sgs) = setup();
        let mut scorer = RecencyScorer::default();
        let mut rng = SolverRng::seed_from_u64(1);
        let first = scorer
            .score(&problem, &state, &sgs, ScoreContext::new(0, 0.0), &mut rng)
            .unwrap();
        let done = [0, 1, 2].map(|subgraph| SgOutcome {
            subgraph,
            gain: 1.0,
        });
        scorer.observe(&problem, &state, &sgs, &done);
        let scores = scorer
            .score(&problem, &state, &sgs, ScoreContext::new(1, 0.1), &mut rng)
            .unwrap();
        let best = (0..4).max_by(|&a, &b| scores[a].total_cmp(&scores[b]));
        assert_eq!(best, Some(3));
        assert!(first.iter().all(|&s| s >= 1.0), "all untried at first");
    }
}
