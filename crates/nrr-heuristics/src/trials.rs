//! Where the sub-solver was sent: for every customer, the iteration of its last recreation and
//! of its last recreation that gained, and per SG the features of that history beside the
//! potential scorer's signals ([`TrialFeatures`]); [`RecencyScorer`], the hand-made policy
//! that sends the sub-solver where it has not been for longest.
//!
//! The memory is fed by [`Scorer::observe`], so it sees every SG a run recreated, whatever
//! chose it. It costs two `u32` per customer and a few per tour; a call is one pass over the
//! tours in the order of the solution and one over the SGs' tours: each tour's customers are
//! read again only when the tour is new or moved, or its customers were recreated since.

use crate::scoring::{PotentialScorer, standardised_rho};
use nrr_core::{
    Problem, ScoreContext, Scorer, SgOutcome, SolverRng, StrategyError, SubGraph, Tour,
    WorkingSolution,
};
use rand::Rng;
use smallvec::SmallVec;
use std::sync::LazyLock;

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
const SINCE_CAP: u64 = 1000;

/// `ln(1 + min(d, cap)) / ln(1 + cap)` for every `d` up to the cap, in `[0, 1]`.
static SINCE_SCALE: LazyLock<Vec<f64>> = LazyLock::new(|| {
    let end = (1.0 + SINCE_CAP as f64).ln();
    (0..=SINCE_CAP)
        .map(|d| (1.0 + d as f64).ln() / end)
        .collect()
});

/// `ln(1 + min(d, cap)) / ln(1 + cap)`.
fn since_scale(iterations: u64) -> f64 {
    SINCE_SCALE[iterations.min(SINCE_CAP) as usize]
}

/// The trial history of one customer.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord)]
struct Marks {
    /// `1 +` the iteration of its last recreation, 0 if never.
    tried: u32,
    /// `1 +` the iteration of its last recreation that gained, 0 if none.
    gained: u32,
}

/// The distinct [`Marks`] of one tour's customers, with their counts, and the key of the tour
/// they were counted for (`None` before the first count). A tour's customers were mostly
/// recreated together, so it mostly has one or two distinct marks: those are kept inline.
#[derive(Debug, Clone, Default)]
struct TourMarks {
    key: Option<u64>,
    marks: SmallVec<[(Marks, u32); 2]>,
}

/// What one call needs of a tour: its cost and load and the sums over its customers' marks
/// (added up per SG).
#[derive(Debug, Clone, Copy, Default)]
struct TourSums {
    cost: f64,
    load: u64,
    never: u32,
    tried: u32,
    last: u32,
    gained: u32,
    since_tried: f64,
    since_gain: f64,
}

impl std::ops::AddAssign for TourSums {
    fn add_assign(&mut self, other: Self) {
        self.cost += other.cost;
        self.load += other.load;
        self.never += other.never;
        self.tried += other.tried;
        self.last += other.last;
        self.gained += other.gained;
        self.since_tried += other.since_tried;
        self.since_gain += other.since_gain;
    }
}

impl TourMarks {
    /// Recounts the marks of `tour`'s customers.
    fn recount(&mut self, customers: &[Marks], tour: &Tour) {
        self.key = Some(tour.key());
        self.marks.clear();
        let mut all: Vec<Marks> = tour
            .customers()
            .iter()
            .map(|&c| customers[c as usize])
            .collect();
        all.sort_unstable();
        for m in all {
            match self.marks.last_mut() {
                Some((last, count)) if *last == m => *count += 1,
                _ => self.marks.push((m, 1)),
            }
        }
    }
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
///
/// [`observe`](Self::observe) is to be given the state and SGs of the last `features` call
/// (the engine's order): the marks it sets are counted into the tours of that state. An
/// `observe` with no `features` call since the last one (a fallback scorer that did not
/// answer the call) drops every tour's count, so that the next call counts afresh.
#[derive(Debug, Clone, Default)]
pub struct TrialFeatures {
    signals: PotentialScorer,
    /// The marks of every node (the depot's unused).
    customers: Vec<Marks>,
    /// The marks of the tours of the last call, by tour position (positions change only where
    /// tours were replaced, see [`WorkingSolution::replace`]).
    tours: Vec<TourMarks>,
    /// The last call's [`TourSums`] by tour position (kept for its buffer).
    sums: Vec<TourSums>,
    /// The iteration of the last [`features`](Self::features) call.
    iteration: u64,
    /// Whether no `observe` came since the last `features` call.
    observable: bool,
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
        if self.customers.len() != nodes {
            self.customers = vec![Marks::default(); nodes];
            self.tours.clear();
        }
        self.tours
            .resize_with(state.tours().len(), TourMarks::default);
        self.iteration = context.iteration;
        self.observable = true;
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
        // Every tour in the order of the solution (its memory is read in order, not per SG):
        // a tour's count holds while the tour stays at its position, since its customers'
        // marks change only through `observe`, which recounts the tours it marks.
        self.sums.clear();
        for (entry, tour) in self.tours.iter_mut().zip(state.tours()) {
            if entry.key != Some(tour.key()) {
                entry.recount(&self.customers, tour);
            }
            let mut sums = TourSums {
                cost: tour.cost(),
                load: tour.load(),
                ..TourSums::default()
            };
            for &(m, n) in &entry.marks {
                sums.since_tried += f64::from(n) * since(m.tried);
                sums.since_gain += f64::from(n) * since(m.gained);
                if m.tried == 0 {
                    sums.never += n;
                } else {
                    sums.tried += n;
                    if u64::from(m.tried) == now {
                        sums.last += n;
                    }
                    if m.gained == m.tried {
                        sums.gained += n;
                    }
                }
            }
            self.sums.push(sums);
        }
        let mut rows = Vec::with_capacity(subgraphs.len() * TRIAL_FEATURES.len());
        for ((g, s), z) in subgraphs.iter().zip(&signals).zip(&rho_z) {
            let mut sg = TourSums::default();
            for &t in g.tours() {
                sg += self.sums[t];
            }
            let TourSums {
                cost,
                load,
                never,
                tried,
                last,
                gained,
                since_tried,
                since_gain,
            } = sg;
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
                f64::from(never) / customers,
                since_tried / customers,
                f64::from(last) / customers,
                since_gain / customers,
                if tried > 0 {
                    f64::from(gained) / f64::from(tried)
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
        if !std::mem::take(&mut self.observable) {
            self.tours.clear();
        }
        for o in outcomes {
            let Some(g) = subgraphs.get(o.subgraph) else {
                continue;
            };
            for &t in g.tours() {
                let tour = state.tour(t);
                for &c in tour.customers() {
                    if let Some(slot) = self.customers.get_mut(c as usize) {
                        slot.tried = mark;
                        if o.gain > 0.0 {
                            slot.gained = mark;
                        }
                    }
                }
                if let Some(entry) = self.tours.get_mut(t)
                    && entry.key == Some(tour.key())
                {
                    entry.recount(&self.customers, tour);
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
    use rand::seq::SliceRandom;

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

    /// Features of a memory whose tour counts were dropped: counted from every customer.
    fn counted_afresh(
        f: &TrialFeatures,
        problem: &Problem,
        state: &WorkingSolution,
        sgs: &[SubGraph],
        context: ScoreContext,
    ) -> Vec<f32> {
        let mut fresh = f.clone();
        fresh.tours.clear();
        fresh.features(problem, state, sgs, context)
    }

    #[test]
    fn kept_tour_counts_give_the_features_of_a_fresh_count() {
        // 40 customers on a line, 10 tours of 4; SGs of two neighbouring tours.
        let (inst, start) = crate::scoring::line_of_tours(0.0);
        let problem = Problem::new(inst.clone());
        let mut state = start.clone();
        let mut rng = SolverRng::seed_from_u64(4);
        let mut f = TrialFeatures::new();
        for iteration in 0..300 {
            let n = state.tours().len();
            let sgs: Vec<SubGraph> = (0..n)
                .map(|t| SubGraph::new(&state, vec![t, (t + 1) % n]))
                .collect();
            let context = ScoreContext::new(iteration, iteration as f64 / 300.0);
            let expected = counted_afresh(&f, &problem, &state, &sgs, context);
            assert_eq!(f.features(&problem, &state, &sgs, context), expected);
            // Recreate one or two SGs: shuffle their customers into new tours of at most 8.
            let chosen: Vec<usize> = (0..rng.random_range(1..3))
                .map(|_| rng.random_range(0..n))
                .collect();
            let outcomes: Vec<SgOutcome> = chosen
                .iter()
                .map(|&subgraph| SgOutcome {
                    subgraph,
                    gain: f64::from(rng.random_range(-1..2)),
                })
                .collect();
            f.observe(&state, &sgs, &outcomes);
            let g = &sgs[chosen[0]];
            let mut customers: Vec<u32> = g
                .tours()
                .iter()
                .flat_map(|&t| state.tour(t).customers().to_vec())
                .collect();
            customers.shuffle(&mut rng);
            match rng.random_range(0..10) {
                // A restart from the start: its tours come back with their customers' new marks.
                0 => state = start.clone(),
                1..6 => {
                    let routes = customers.chunks(4).map(<[u32]>::to_vec).collect();
                    state.replace(&inst, g.tours(), routes);
                }
                _ => {} // rejected
            }
        }
        // An observe without a features call (a fallback that did not answer) drops the counts.
        let n = state.tours().len();
        let sgs: Vec<SubGraph> = (0..n).map(|t| SubGraph::new(&state, vec![t])).collect();
        // Tours that are in no earlier state: customers 1, 11, 21, 31 and so on.
        let crossed: Vec<Vec<u32>> = (1..=10).map(|c| vec![c, c + 10, c + 20, c + 30]).collect();
        let crossed = WorkingSolution::from_solution(&inst, &Solution::new(crossed));
        let other: Vec<SubGraph> = (0..10).map(|t| SubGraph::new(&crossed, vec![t])).collect();
        let context = ScoreContext::new(300, 1.0);
        f.features(&problem, &state, &sgs, context);
        let done = [SgOutcome {
            subgraph: 0,
            gain: 1.0,
        }];
        f.observe(&state, &sgs, &done);
        let all: Vec<SgOutcome> = (0..10)
            .map(|subgraph| SgOutcome {
                subgraph,
                gain: 1.0,
            })
            .collect();
        f.observe(&crossed, &other, &all);
        let expected = counted_afresh(&f, &problem, &state, &sgs, context);
        assert_eq!(f.features(&problem, &state, &sgs, context), expected);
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
