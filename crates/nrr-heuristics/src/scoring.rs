//! Model-free SG scorers: uniform random (the RR baseline) and a cheap heuristic potential.

use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    DEPOT, Problem, ScoreContext, Scorer, SolverRng, StrategyError, SubGraph, WorkingSolution,
};
use rand::Rng;
use rustc_hash::FxHashMap;
use serde::{Deserialize, Serialize};

/// Uniform random scores in `[0, 1)`: the paper's RR baseline (`scoring_method = "rnd"`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RandomScorer;

impl Scorer for RandomScorer {
    fn name(&self) -> &str {
        "random"
    }

    fn score(
        &mut self,
        _: &Problem,
        _: &WorkingSolution,
        subgraphs: &[SubGraph],
        _: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        Ok(subgraphs.iter().map(|_| rng.random::<f64>()).collect())
    }
}

/// What the potential scorer remembers about a tour (by [`nrr_core::Tour::key`]).
#[derive(Debug, Clone, Copy)]
struct TourMemo {
    /// `2 · mean_c d(0, c)` over the tour's customers.
    radial: f64,
    /// Iteration the tour first appeared, `None` for tours of a start or restart solution.
    first_seen: Option<u64>,
    /// Iteration the tour was first seen, start solutions included.
    born: u64,
    last_seen: u64,
}

/// What one call of the potential scorer knows about a tour of the current solution (read in
/// the solution's order, so that the pass over the SGs reads this, not the tours).
#[derive(Debug, Clone, Copy)]
struct TourInfo {
    radial: f64,
    cost: f64,
    load: u64,
    len: usize,
    fresh: bool,
    born: u64,
}

/// What the potential scorer remembers about an SG (by [`SubGraph::key`]).
#[derive(Debug, Clone, Copy)]
struct SgMemo {
    count: f64,
    last_seen: u64,
}

/// A model-free estimate of each SG's improvement potential, from four cheap signals.
///
/// For an SG `g` with tours `t` (cost `c_t`, load `L_t`, customers `n_t`):
///
/// ```text
/// score(g) = w_geo   · z(ρ_g)                      geometric inefficiency
///          + w_mix   · 4 · p_g · (1 − p_g)         mix of fresh and settled tours
///          − w_stale · min(1, s_g / 4)             staleness
///          + w_slack · [⌈Σ L_t / Q⌉ < |g|]         a vehicle could be saved
///          + w_noise · U[0, 1)                     random tie-breaking
/// ```
///
/// - `ρ_g = Σ c_t / Σ r_t` with `r_t = 2 · mean_{i ∈ t} d(0, i)`, the cost of serving each
///   customer by its own radial trip averaged over the tour: `ρ ≥ 1`, and large values mean
///   a lot of lateral travel. `z` standardises `ρ` over the SGs of the call (mean 0, std 1).
/// - `p_g` is the share of `g`'s customers in *fresh* tours, first seen less than
///   `fresh_window` (default 5) iterations ago: an SG mixing just-recreated tours with old
///   neighbours is where a recent change may now pay off; an SG made only of fresh tours was
///   just optimised, one made only of old tours has not changed.
/// - `s_g` counts the earlier calls in which this very SG (same key, hence unchanged tours)
///   was offered, decayed by half every `half_life` (default 20) iterations.
/// - The slack indicator is 1 when the SG's load fits in fewer vehicles than it has tours.
///
/// Default weights: `w_geo = 1`, `w_mix = 1`, `w_stale = 1`, `w_slack = 0.5`,
/// `w_noise = 0.5`. Selectors standardise scores, so only their ratios matter.
///
/// Cost per call: one pass over the tours in the order of the solution (`O(T)`; a hash
/// look-up only for a tour not at its previous call's position, plus `O(len)` the first time
/// a tour is seen, to compute `r_t`) and `O(|g|)` tours per SG; memories are pruned when they
/// outgrow the current solution.
#[derive(Debug, Clone, Default)]
pub struct PotentialScorer {
    params: PotentialParams,
    /// The memory of the tour at each position of the last call's solution, with its key
    /// (positions change only where tours were replaced, see [`WorkingSolution::replace`]).
    placed: Vec<(u64, TourMemo)>,
    /// The memories of the tours seen before that are at no position of the last call.
    spare: FxHashMap<u64, TourMemo>,
    sgs: FxHashMap<u64, SgMemo>,
}

/// Parameters of [`PotentialScorer`]: the weights of its terms (selectors standardise scores,
/// so only their ratios matter) and its two memories.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PotentialParams {
    /// Weight of the geometric-inefficiency term `w_geo`, >= 0 (default 1).
    pub geometry_weight: f64,
    /// Weight of the fresh/settled mix term `w_mix`, >= 0 (default 1).
    pub mix_weight: f64,
    /// Weight of the staleness penalty `w_stale`, >= 0 (default 1).
    pub staleness_weight: f64,
    /// Weight of the spare-vehicle indicator `w_slack`, >= 0 (default 0.5).
    pub slack_weight: f64,
    /// Amplitude of the uniform random noise `w_noise`, >= 0 (default 0.5).
    pub noise: f64,
    /// Iterations during which a new tour counts as fresh (default 5).
    pub fresh_window: u64,
    /// Half-life of the staleness count, in iterations, > 0 (default 20).
    pub half_life: f64,
}

impl Default for PotentialParams {
    fn default() -> Self {
        Self {
            geometry_weight: 1.0,
            mix_weight: 1.0,
            staleness_weight: 1.0,
            slack_weight: 0.5,
            noise: 0.5,
            fresh_window: 5,
            half_life: 20.0,
        }
    }
}

impl Params for PotentialParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.non_negative("geometry_weight", self.geometry_weight)?;
        c.non_negative("mix_weight", self.mix_weight)?;
        c.non_negative("staleness_weight", self.staleness_weight)?;
        c.non_negative("slack_weight", self.slack_weight)?;
        c.non_negative("noise", self.noise)?;
        c.positive("half_life", self.half_life)
    }
}

impl PotentialScorer {
    /// The scorer with `params`, or the first value out of range.
    pub fn new(params: PotentialParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            placed: Vec::new(),
            spare: FxHashMap::default(),
            sgs: FxHashMap::default(),
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &PotentialParams {
        &self.params
    }

    /// Records the current tours; returns `(radial, fresh)` per tour id.
    fn observe_tours(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        iteration: u64,
    ) -> Vec<TourInfo> {
        let inst = problem.instance();
        let tours = state.tours();
        // The memories whose position now holds another tour, or none, wait by key.
        for (t, &(key, memo)) in self.placed.iter().enumerate() {
            if tours.get(t).is_none_or(|tour| tour.key() != key) {
                self.spare.insert(key, memo);
            }
        }
        self.placed.truncate(tours.len());
        let mut new = Vec::new();
        let mut info = Vec::with_capacity(tours.len());
        for (t, tour) in tours.iter().enumerate() {
            let key = tour.key();
            if self.placed.get(t).is_none_or(|&(k, _)| k != key) {
                let memo = self.spare.remove(&key).unwrap_or_else(|| {
                    new.push(t);
                    let sum: f64 = tour.customers().iter().map(|&c| inst.dist(DEPOT, c)).sum();
                    TourMemo {
                        radial: 2.0 * sum / tour.len().max(1) as f64,
                        first_seen: Some(iteration),
                        born: iteration,
                        last_seen: iteration,
                    }
                });
                match self.placed.get_mut(t) {
                    Some(slot) => *slot = (key, memo),
                    None => self.placed.push((key, memo)),
                }
            }
            let memo = &mut self.placed[t].1;
            memo.last_seen = iteration;
            let fresh = memo
                .first_seen
                .is_some_and(|f| iteration < f + self.params.fresh_window);
            info.push(TourInfo {
                radial: memo.radial,
                cost: tour.cost(),
                load: tour.load(),
                len: tour.len(),
                fresh,
                born: memo.born,
            });
        }
        // Mostly new tours: a start or restart solution, not a local change.
        if 2 * new.len() > tours.len() {
            for t in new {
                self.placed[t].1.first_seen = None;
                info[t].fresh = false;
            }
        }
        if self.placed.len() + self.spare.len() > 4 * tours.len() + 1024 {
            // Every placed memory was seen in this call.
            let keep = 4 * self.params.fresh_window.max(10);
            self.spare.retain(|_, m| m.last_seen + keep >= iteration);
        }
        info
    }
}

/// The raw signals the potential scorer combines, per SG (also the hand-made features of
/// learned scorers, see `nrr_neural::NsfScorer`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SgSignals {
    /// `ρ_g = Σ c_t / Σ r_t`, the SG's cost over its radial-trip cost (`≥ 1` on metric
    /// instances; large = much lateral travel).
    pub rho: f64,
    /// Share of the SG's customers in tours first seen less than `fresh_window` iterations ago.
    pub fresh_share: f64,
    /// `min(1, s_g / 4)`, the decayed count of earlier calls that offered this very SG.
    pub staleness: f64,
    /// 1 when the SG's load fits in fewer vehicles than it has tours, else 0.
    pub slack: f64,
    /// Customer-weighted mean age of the SG's tours in iterations (tours of a start or
    /// restart solution count from iteration 0).
    pub mean_age: f64,
}

impl PotentialScorer {
    /// The signals of every SG of `state` at `iteration`, updating the scorer's memories (tour
    /// first-seen iterations, SG offer counts) exactly as [`Scorer::score`] does.
    pub fn signals(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        iteration: u64,
    ) -> Vec<SgSignals> {
        let info = self.observe_tours(problem, state, iteration);
        let capacity = problem.instance().capacity() as u64;
        let signals = subgraphs
            .iter()
            .map(|g| {
                let (mut cost, mut radial, mut fresh, mut load) = (0.0, 0.0, 0usize, 0u64);
                let mut age = 0.0;
                for &t in g.tours() {
                    let tour = &info[t];
                    cost += tour.cost;
                    radial += tour.radial;
                    load += tour.load;
                    if tour.fresh {
                        fresh += tour.len;
                    }
                    age += tour.len as f64 * iteration.saturating_sub(tour.born) as f64;
                }
                let rho = if radial > 0.0 { cost / radial } else { 1.0 };
                let customers = g.num_customers().max(1) as f64;
                let memo = self.sgs.entry(g.key()).or_insert(SgMemo {
                    count: 0.0,
                    last_seen: iteration,
                });
                let since = iteration.saturating_sub(memo.last_seen) as f64;
                let earlier = memo.count * (-since / self.params.half_life).exp2();
                memo.count = earlier + 1.0;
                memo.last_seen = iteration;
                let vehicles = load.div_ceil(capacity) as usize;
                SgSignals {
                    rho,
                    fresh_share: fresh as f64 / customers,
                    staleness: (earlier / 4.0).min(1.0),
                    slack: f64::from(u8::from(vehicles < g.tours().len())),
                    mean_age: age / customers,
                }
            })
            .collect();
        if self.sgs.len() > 4 * subgraphs.len() + 1024 {
            let keep = (8.0 * self.params.half_life) as u64;
            self.sgs.retain(|_, m| m.last_seen + keep >= iteration);
        }
        signals
    }
}

/// `(ρ − mean) / std` of each SG's `ρ` over the SGs of one call (0 when all are equal).
pub fn standardised_rho(signals: &[SgSignals]) -> Vec<f64> {
    let n = signals.len().max(1) as f64;
    let mean = signals.iter().map(|s| s.rho).sum::<f64>() / n;
    let std = (signals.iter().map(|s| (s.rho - mean).powi(2)).sum::<f64>() / n).sqrt();
    signals
        .iter()
        .map(|s| {
            if std > 1e-12 {
                (s.rho - mean) / std
            } else {
                0.0
            }
        })
        .collect()
}

impl Scorer for PotentialScorer {
    fn name(&self) -> &str {
        "potential"
    }

    fn score(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        subgraphs: &[SubGraph],
        context: ScoreContext,
        rng: &mut SolverRng,
    ) -> Result<Vec<f64>, StrategyError> {
        let signals = self.signals(problem, state, subgraphs, context.iteration);
        let z = standardised_rho(&signals);
        Ok(signals
            .iter()
            .zip(z)
            .map(|(s, z)| {
                let p = s.fresh_share;
                self.params.geometry_weight * z + self.params.mix_weight * 4.0 * p * (1.0 - p)
                    - self.params.staleness_weight * s.staleness
                    + self.params.slack_weight * s.slack
                    + self.params.noise * rng.random::<f64>()
            })
            .collect())
    }
}

/// Test data shared by the scorers' tests: 40 customers on the line at height `y`, demand 1,
/// capacity 8, and the solution of 10 tours of 4 neighbours.
#[cfg(test)]
pub(crate) fn line_of_tours(y: f64) -> (nrr_core::Instance, WorkingSolution) {
    let coords = (0..41)
        .map(|i| nalgebra::Point2::new(f64::from(i), y))
        .collect();
    let mut demands = vec![1; 41];
    demands[0] = 0;
    let inst = nrr_core::Instance::new("line", coords, demands, 8, nrr_core::Metric::Euclidean)
        .expect("a valid instance");
    let tours: Vec<Vec<u32>> = (0..10).map(|t| (4 * t + 1..=4 * t + 4).collect()).collect();
    let start = WorkingSolution::from_solution(&inst, &nrr_core::Solution::new(tours));
    (inst, start)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric, Solution};
    use rand::SeedableRng;

    fn setup(capacity: u32) -> (Problem, WorkingSolution) {
        // Four customers around (10, 0), two tidy tours and two criss-crossing ones.
        let coords = vec![
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 1.0),
            Point2::new(11.0, 1.0),
            Point2::new(10.0, -1.0),
            Point2::new(11.0, -1.0),
            Point2::new(-10.0, 1.0),
            Point2::new(-11.0, -1.0),
            Point2::new(-10.0, -1.0),
            Point2::new(-11.0, 1.0),
        ];
        let inst = Instance::new(
            "p",
            coords,
            vec![0, 1, 1, 1, 1, 1, 1, 1, 1],
            capacity,
            Metric::Euclidean,
        )
        .unwrap();
        let sol = Solution::new(vec![vec![1, 2], vec![3, 4], vec![5, 6], vec![7, 8]]);
        let state = WorkingSolution::from_solution(&inst, &sol);
        (Problem::new(inst), state)
    }

    fn ctx(iteration: u64) -> ScoreContext {
        ScoreContext::new(iteration, 0.0)
    }

    #[test]
    fn random_scores_are_uniform() {
        let (problem, state) = setup(2);
        let sgs = vec![SubGraph::new(&state, vec![0, 1]); 1000];
        let mut rng = SolverRng::seed_from_u64(0);
        let s = RandomScorer
            .score(&problem, &state, &sgs, ctx(0), &mut rng)
            .unwrap();
        assert_eq!(s.len(), 1000);
        assert!(s.iter().all(|&x| (0.0..1.0).contains(&x)));
        let mean = s.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05);
    }

    #[test]
    fn crossing_tours_score_higher_and_staleness_lowers_scores() {
        let (problem, state) = setup(2);
        let sgs = vec![
            SubGraph::new(&state, vec![0, 1]),
            SubGraph::new(&state, vec![2, 3]),
        ];
        let mut scorer = PotentialScorer::new(PotentialParams {
            noise: 0.0,
            ..PotentialParams::default()
        })
        .unwrap();
        let mut rng = SolverRng::seed_from_u64(0);
        let first = scorer
            .score(&problem, &state, &sgs, ctx(0), &mut rng)
            .unwrap();
        assert!(first[1] > first[0], "{first:?}");
        let mut last = first.clone();
        for it in 1..6 {
            let s = scorer
                .score(&problem, &state, &sgs, ctx(it), &mut rng)
                .unwrap();
            assert!(s[0] <= last[0] && s[1] <= last[1]);
            last = s;
        }
        assert!(last[1] < first[1]);
    }

    #[test]
    fn fresh_tours_next_to_old_ones_score_higher() {
        let (problem, mut state) = setup(2);
        let mut scorer = PotentialScorer::new(PotentialParams {
            noise: 0.0,
            geometry_weight: 0.0,
            staleness_weight: 0.0,
            slack_weight: 0.0,
            ..PotentialParams::default()
        })
        .unwrap();
        let mut rng = SolverRng::seed_from_u64(0);
        let all = vec![SubGraph::new(&state, vec![0, 1, 2, 3])];
        assert_eq!(
            scorer
                .score(&problem, &state, &all, ctx(0), &mut rng)
                .unwrap(),
            vec![0.0]
        );
        // Recreate tours {1, 2} and {3, 4} as {1, 3} and {2, 4}.
        state.replace(problem.instance(), &[0, 1], vec![vec![1, 3], vec![2, 4]]);
        let find = |c: u32| {
            (0..4)
                .find(|&t| state.tour(t).customers().contains(&c))
                .unwrap()
        };
        let sgs = vec![
            SubGraph::new(&state, vec![find(1), find(5)]), // fresh + old
            SubGraph::new(&state, vec![find(1), find(2)]), // fresh + fresh
            SubGraph::new(&state, vec![find(5), find(7)]), // old + old
        ];
        let s = scorer
            .score(&problem, &state, &sgs, ctx(1), &mut rng)
            .unwrap();
        assert_eq!(s, vec![1.0, 0.0, 0.0]);
        // After the fresh window, nothing is fresh any more.
        let s = scorer
            .score(&problem, &state, &sgs, ctx(10), &mut rng)
            .unwrap();
        assert_eq!(s, vec![0.0, 0.0, 0.0]);
    }

    #[test]
    fn memories_follow_tours_not_their_positions() {
        // 40 customers on a line, 10 tours of 4; SGs of two neighbouring tours. One scorer
        // sees the solution as it evolves, the other the same tours in reverse order.
        let (inst, start) = line_of_tours(1.0);
        let problem = Problem::new(inst.clone());
        let mut state = start.clone();
        let mut rng = SolverRng::seed_from_u64(5);
        let (mut forward, mut backward) = (PotentialScorer::default(), PotentialScorer::default());
        for iteration in 0..300 {
            let n = state.tours().len();
            let pairs: Vec<[usize; 2]> = (0..n).map(|t| [t, (t + 1) % n]).collect();
            let sgs: Vec<SubGraph> = pairs
                .iter()
                .map(|p| SubGraph::new(&state, p.to_vec()))
                .collect();
            let routes = state.tours().iter().rev().map(|t| t.customers().to_vec());
            let reversed = WorkingSolution::from_solution(&inst, &Solution::new(routes.collect()));
            let reversed_sgs: Vec<SubGraph> = pairs
                .iter()
                .map(|p| SubGraph::new(&reversed, p.iter().map(|&t| n - 1 - t).collect()))
                .collect();
            assert_eq!(
                forward.signals(&problem, &state, &sgs, iteration),
                backward.signals(&problem, &reversed, &reversed_sgs, iteration),
                "iteration {iteration}"
            );
            // Recreate one SG as tours of 1 to 4 customers, keep the solution, or restart.
            let g = &sgs[rng.random_range(0..n)];
            let mut customers: Vec<u32> = g
                .tours()
                .iter()
                .flat_map(|&t| state.tour(t).customers().to_vec())
                .collect();
            let shift = rng.random_range(0..customers.len());
            customers.rotate_left(shift);
            match rng.random_range(0..10) {
                0 => state = start.clone(),
                1..6 => {
                    let size = rng.random_range(1..5);
                    let routes = customers.chunks(size).map(<[u32]>::to_vec).collect();
                    state.replace(&inst, g.tours(), routes);
                }
                _ => {}
            }
        }
    }

    #[test]
    fn slack_indicator() {
        let mut rng = SolverRng::seed_from_u64(0);
        for (capacity, expected) in [(2, 0.0), (4, 0.5)] {
            let (problem, state) = setup(capacity);
            let sgs = vec![SubGraph::new(&state, vec![0, 1])];
            let mut scorer = PotentialScorer::new(PotentialParams {
                noise: 0.0,
                geometry_weight: 0.0,
                staleness_weight: 0.0,
                mix_weight: 0.0,
                ..PotentialParams::default()
            })
            .unwrap();
            let s = scorer
                .score(&problem, &state, &sgs, ctx(0), &mut rng)
                .unwrap();
            assert_eq!(s, vec![expected]);
        }
    }
}
