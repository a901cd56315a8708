//! Sub-graph (SG) builders: sweep, tour_knn and add_nn, all working on tour summaries.
//!
//! A call costs `O(T log T)` for `T` tours (angles or a kd-tree over tour centres), never
//! `O(n)` in the number of customers. With one tour, every builder returns one SG holding it;
//! with no tour, none.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Problem, SolverRng, StrategyError, SubGraph, SubGraphBuilder, TourId, WorkingSolution,
};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::num::NonZero;

/// Default SG size target in customers (the paper's `N_train = 100`).
pub const DEFAULT_TARGET: usize = 100;

/// Up to this many tours, nearest tours are found by a full scan instead of a kd-tree.
const BRUTE_FORCE_TOURS: usize = 128;

/// Sweep SG construction: tours sorted by the polar angle of their centre around the depot
/// are grouped consecutively (the paper's final NRR uses it with disjoint selection).
///
/// Walking along the angular order, the open SG is closed before the next tour is added once
/// it holds at least `min_tours` tours (default 2) and either its size exceeds
/// `(1 − tol) · n_target` or the next tour would push it past `(1 + tol) · n_target`
/// (`tol = 0.15`, `n_target = 100`, as in the reference). An SG with fewer tours therefore
/// takes the next tour, even if that overshoots the upper bound, unless it has 2 tours or more
/// and the next one would take it past `max_customers` (default: no limit).
///
/// - **Disjoint** (default): one forward sweep from a random start tour partitions all tours
///   into pairwise disjoint SGs. A leftover of fewer than `min_tours` tours at the end of the
///   sweep is merged into the smaller of its two angular neighbours (the last or the first
///   SG) unless that would pass `max_customers` with a leftover of 2 or more tours; any other
///   leftover is kept as its own (possibly small) SG.
/// - **Non-disjoint**: the same sweep from `starts` (default 8) start tours spread evenly
///   around the circle (random offset), each in both directions; duplicate SGs (same
///   [`SubGraph::key`]) are removed.
///
/// Matrix-only instances have no angles: tours are then swept in their id order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SweepSubGraphs {
    params: SweepSgParams,
}

/// Parameters of [`SweepSubGraphs`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepSgParams {
    /// Target SG size in customers, the paper's `n_target`, at least 1 (default 100).
    pub target: usize,
    /// Relative size tolerance around the target, in [0, 1] (default 0.15).
    pub tolerance: f64,
    /// One partitioning sweep (`true`, default) or several overlapping ones (`false`).
    pub disjoint: bool,
    /// Number of start tours in non-disjoint mode, at least 1 (default 8; each swept both
    /// ways).
    pub starts: usize,
    /// Fewest tours an SG is closed with, at least 1 (default 2), whatever its size: on
    /// instances with long tours the size target alone would pair two tours, leaving the
    /// sub-solver almost nothing to exchange; a larger minimum sizes SGs in tours there.
    pub min_tours: usize,
    /// Largest SG in customers that the tour minimum may build, at least 1 (default: no
    /// limit): an SG of at least 2 tours is closed before a tour that would take it past this
    /// size, whatever `min_tours` asks. Sub-solvers keep an `SG²` distance matrix, so this
    /// bounds their memory on instances with very long tours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
    /// Share of the instance's customers up to which the tour minimum may grow an SG past its
    /// size target, in [0, 1] (default 1: no limit). At `1/8`, an instance keeps about 8 SGs
    /// or more: on X instances of 500–1,000 customers the tour minimum then never applies and
    /// their SGs stay at the size target, while 30,000 customers allow SGs of up to 3,750.
    pub max_share: f64,
}

impl Default for SweepSgParams {
    fn default() -> Self {
        Self {
            target: DEFAULT_TARGET,
            tolerance: 0.15,
            disjoint: true,
            starts: 8,
            min_tours: 2,
            max_customers: None,
            max_share: 1.0,
        }
    }
}

impl Params for SweepSgParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        check_closing(
            c,
            self.target,
            self.tolerance,
            self.min_tours,
            self.max_customers,
            self.max_share,
        )?;
        c.at_least("starts", self.starts as u64, 1)
    }
}

/// The ranges of the closing-rule keys shared by the sweep and adjacency SGs.
pub(crate) fn check_closing(
    c: &Check,
    target: usize,
    tolerance: f64,
    min_tours: usize,
    max_customers: Option<usize>,
    max_share: f64,
) -> Result<(), ParamError> {
    c.at_least("target", target as u64, 1)?;
    c.range("tolerance", tolerance, 0.0, 1.0)?;
    c.at_least("min_tours", min_tours as u64, 1)?;
    if let Some(m) = max_customers {
        c.at_least("max_customers", m as u64, 1)?;
    }
    c.range("max_share", max_share, 0.0, 1.0)
}

impl SweepSubGraphs {
    /// The builder with `params`, or the first value out of range.
    pub fn new(params: SweepSgParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &SweepSgParams {
        &self.params
    }

    /// The closing rule for an instance whose tours have `total` customers.
    fn closing_rule(&self, total: usize) -> ClosingRule {
        let p = &self.params;
        ClosingRule::new(
            p.target,
            p.tolerance,
            p.min_tours,
            p.max_customers,
            p.max_share,
            total,
        )
    }

    /// Groups the tour sequence `seq` into SGs (tour-id lists) by the closing rule.
    fn group(&self, seq: impl Iterator<Item = TourId>, sizes: &[usize]) -> Vec<Vec<TourId>> {
        let rule = self.closing_rule(sizes.iter().sum());
        let mut groups: Vec<Vec<TourId>> = Vec::new();
        let mut current: Vec<TourId> = Vec::new();
        let mut size = 0usize;
        for t in seq {
            if rule.closes_before(current.len(), size, sizes[t]) {
                groups.push(std::mem::take(&mut current));
                size = 0;
            }
            current.push(t);
            size += sizes[t];
        }
        if current.is_empty() {
            return groups;
        }
        let weight = |g: &[TourId]| g.iter().map(|&t| sizes[t]).sum::<usize>();
        let Some(last) = groups.len().checked_sub(1) else {
            groups.push(current);
            return groups;
        };
        let into = if weight(&groups[0]) < weight(&groups[last]) {
            0
        } else {
            last
        };
        if rule.keeps_leftover(current.len(), weight(&groups[into]) + weight(&current)) {
            groups.push(current);
        } else {
            groups[into].extend(current);
        }
        groups
    }
}

/// When an SG built tour by tour is closed (shared by the sweep and adjacency builders).
///
/// The open SG is closed before the next tour is added once it holds at least `min_tours`
/// tours (or 2 tours and the next would take it past the share cap) and either its size
/// exceeds `(1 − tol) · n_target` or the next tour would push it past `(1 + tol) · n_target`;
/// an SG of 2 tours or more is always closed before passing `max_customers`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ClosingRule {
    lo: f64,
    hi: f64,
    grow_cap: f64,
    min_tours: usize,
    max_customers: usize,
}

impl ClosingRule {
    pub(crate) fn new(
        target: usize,
        tolerance: f64,
        min_tours: usize,
        max_customers: Option<usize>,
        max_share: f64,
        total: usize,
    ) -> Self {
        let target = target as f64;
        let (lo, hi) = (target * (1.0 - tolerance), target * (1.0 + tolerance));
        Self {
            lo,
            hi,
            // The tour minimum may grow an SG up to this size, the size target always.
            grow_cap: (max_share * total as f64).max(hi),
            min_tours,
            max_customers: max_customers.unwrap_or(usize::MAX),
        }
    }

    /// Whether an open SG of `tours` tours and `size` customers is closed before a tour of
    /// `next` customers.
    pub(crate) fn closes_before(&self, tours: usize, size: usize, next: usize) -> bool {
        let (s, n) = (size as f64, next as f64);
        let full = tours >= 2 && size + next > self.max_customers;
        let enough = tours >= self.min_tours || (tours >= 2 && s + n > self.grow_cap);
        full || enough && (s > self.lo || s + n > self.hi)
    }

    /// Whether a leftover SG of `tours` tours at the end stays on its own rather than being
    /// merged into a neighbour, the merged SG having `merged` customers.
    pub(crate) fn keeps_leftover(&self, tours: usize, merged: usize) -> bool {
        let too_big = merged > self.max_customers || merged as f64 > self.grow_cap;
        tours >= self.min_tours || (tours >= 2 && too_big)
    }
}

/// Tour ids sorted by the polar angle of their centre around the depot (ties by id).
fn angular_tour_order(problem: &Problem, state: &WorkingSolution) -> Vec<TourId> {
    let inst = problem.instance();
    if !inst.has_coordinates() {
        return (0..state.tours().len()).collect();
    }
    let depot = inst.depot();
    let mut keyed: Vec<(f64, TourId)> = state
        .tours()
        .iter()
        .enumerate()
        .map(|(t, tour)| {
            let v = tour.centre() - depot;
            (v.y.atan2(v.x), t)
        })
        .collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    keyed.into_iter().map(|(_, t)| t).collect()
}

/// Turns tour-id lists into SGs, dropping duplicates (same key) but keeping the first order.
fn unique_subgraphs(state: &WorkingSolution, groups: Vec<Vec<TourId>>) -> Vec<SubGraph> {
    let mut seen = HashSet::with_capacity(groups.len());
    groups
        .into_iter()
        .map(|g| SubGraph::new(state, g))
        .filter(|g| seen.insert(g.key()))
        .collect()
}

impl SubGraphBuilder for SweepSubGraphs {
    fn name(&self) -> &str {
        "sweep"
    }

    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let tours = state.tours().len();
        if tours == 0 {
            return Ok(Vec::new());
        }
        let order = angular_tour_order(problem, state);
        let sizes: Vec<usize> = state.tours().iter().map(|t| t.len()).collect();
        let offset = rng.random_range(0..tours);
        let forward = |s: usize| order[s..].iter().chain(&order[..s]).copied();
        if self.params.disjoint {
            return Ok(unique_subgraphs(state, self.group(forward(offset), &sizes)));
        }
        let starts = self.params.starts.min(tours);
        let mut groups = Vec::new();
        for j in 0..starts {
            let s = (offset + j * tours / starts) % tours;
            groups.extend(self.group(forward(s), &sizes));
            let backward = order[..=s].iter().rev().chain(order[s + 1..].iter().rev());
            groups.extend(self.group(backward.copied(), &sizes));
        }
        Ok(unique_subgraphs(state, groups))
    }
}

/// For each tour, up to `k` other tours, closest first (ties by id).
///
/// Tours are compared by the distance between their centres; on matrix-only instances (no
/// centres) by the distance between their middle customers (`customers[len / 2]`).
fn nearest_tours(problem: &Problem, state: &WorkingSolution, k: usize) -> Vec<Vec<TourId>> {
    let tours = state.tours();
    let t = tours.len();
    let k = k.min(t.saturating_sub(1));
    if k == 0 {
        return vec![Vec::new(); t];
    }
    let inst = problem.instance();
    let mut found: Vec<(f64, TourId)> = Vec::with_capacity(t);
    if !inst.has_coordinates() || t <= BRUTE_FORCE_TOURS {
        let dist = |a: TourId, b: TourId| {
            if inst.has_coordinates() {
                (tours[a].centre() - tours[b].centre()).norm_squared()
            } else {
                let mid = |x: TourId| tours[x].customers()[tours[x].len() / 2];
                inst.dist(mid(a), mid(b))
            }
        };
        return (0..t)
            .map(|a| {
                found.clear();
                found.extend((0..t).filter(|&b| b != a).map(|b| (dist(a, b), b)));
                let by =
                    |x: &(f64, TourId), y: &(f64, TourId)| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1));
                found.select_nth_unstable_by(k - 1, by);
                found.truncate(k);
                found.sort_unstable_by(by);
                found.iter().map(|&(_, b)| b).collect()
            })
            .collect();
    }
    let points: Vec<[f64; 2]> = tours
        .iter()
        .map(|tour| [tour.centre().x, tour.centre().y])
        .collect();
    let tree: ImmutableKdTree<f64, 2> = ImmutableKdTree::new_from_slice(&points);
    let want = NonZero::new(k + 1).expect("k + 1 > 0");
    (0..t)
        .map(|a| {
            found.clear();
            found.extend(
                tree.nearest_n::<SquaredEuclidean>(&points[a], want)
                    .into_iter()
                    .map(|nn| (nn.distance, nn.item as TourId))
                    .filter(|&(_, b)| b != a),
            );
            found.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            found.iter().take(k).map(|&(_, b)| b).collect()
        })
        .collect()
}

/// Tour-kNN SG construction (the paper's RR baseline): each tour together with its `k = 8`
/// nearest tours by centre distance; duplicate SGs (same [`SubGraph::key`]) removed.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TourKnn {
    params: TourKnnParams,
}

/// Parameters of [`TourKnn`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TourKnnParams {
    /// Number of neighbouring tours added to each tour (default 8, the reference's).
    pub k: usize,
}

impl Default for TourKnnParams {
    fn default() -> Self {
        Self { k: 8 }
    }
}

impl Params for TourKnnParams {
    fn check(&self, _: &mut Check) -> Result<(), ParamError> {
        Ok(())
    }
}

impl TourKnn {
    /// The builder with `params` (every value is in range).
    pub fn new(params: TourKnnParams) -> Self {
        Self { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &TourKnnParams {
        &self.params
    }
}

impl SubGraphBuilder for TourKnn {
    fn name(&self) -> &str {
        "tour_knn"
    }

    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        _rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let groups = nearest_tours(problem, state, self.params.k)
            .into_iter()
            .enumerate()
            .map(|(t, mut near)| {
                near.push(t);
                near
            })
            .collect();
        Ok(unique_subgraphs(state, groups))
    }
}

/// How [`AddNn`] decides how many neighbouring tours to add.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AddNnRule {
    /// Add nearest tours one at a time while that brings the SG size closer to `n_target`
    /// (i.e. while `size + next / 2 < n_target`), at least one when there is another tour.
    Closest,
    /// The reference's rule: always the `k = ⌈n_target / median tour size⌉ + 1` nearest
    /// tours (its `k` counts the tour itself).
    ReferenceK,
}

/// Add-NN SG construction: each tour plus its nearest tours (by centre distance) until the SG
/// size is close to `n_target`; duplicate SGs (same [`SubGraph::key`]) removed.
///
/// With [`AddNnRule::Closest`] (default, the paper's description) the candidates are the
/// `2 · ⌈n_target / median tour size⌉ + 2` nearest tours; an SG stops early when they run out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AddNn {
    params: AddNnParams,
}

/// Parameters of [`AddNn`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AddNnParams {
    /// Target SG size in customers, at least 1 (default 100).
    pub target: usize,
    /// How many tours are added (default [`AddNnRule::Closest`]).
    pub rule: AddNnRule,
}

impl Default for AddNnParams {
    fn default() -> Self {
        Self {
            target: DEFAULT_TARGET,
            rule: AddNnRule::Closest,
        }
    }
}

impl Params for AddNnParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("target", self.target as u64, 1)
    }
}

impl AddNn {
    /// The builder with `params`, or the first value out of range.
    pub fn new(params: AddNnParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &AddNnParams {
        &self.params
    }
}

impl SubGraphBuilder for AddNn {
    fn name(&self) -> &str {
        "add_nn"
    }

    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        _rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let tours = state.tours();
        if tours.is_empty() {
            return Ok(Vec::new());
        }
        let mut sizes: Vec<usize> = tours.iter().map(|t| t.len()).collect();
        let mid = sizes.len() / 2;
        let median = *sizes.select_nth_unstable(mid).1 as f64;
        let per = (self.params.target as f64 / median.max(1.0)).ceil() as usize;
        let k = match self.params.rule {
            AddNnRule::Closest => 2 * per + 2,
            AddNnRule::ReferenceK => per,
        };
        let target = self.params.target as f64;
        let groups = nearest_tours(problem, state, k)
            .into_iter()
            .enumerate()
            .map(|(t, near)| {
                let mut group = vec![t];
                if self.params.rule == AddNnRule::ReferenceK {
                    group.extend(near);
                    return group;
                }
                let mut size = tours[t].len() as f64;
                for (i, b) in near.into_iter().enumerate() {
                    let next = tours[b].len() as f64;
                    if i > 0 && size + next / 2.0 >= target {
                        break;
                    }
                    group.push(b);
                    size += next;
                }
                group
            })
            .collect();
        Ok(unique_subgraphs(state, groups))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sweep SGs of `params` (valid in every test).
    fn sweep(params: SweepSgParams) -> SweepSubGraphs {
        SweepSubGraphs::new(params).unwrap()
    }
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric, Solution};
    use rand::SeedableRng;

    /// `tours` tours of `per` customers each, arranged in angular sectors around the depot.
    fn sectors(tours: usize, per: usize) -> (Problem, WorkingSolution) {
        let n = tours * per;
        let mut coords = vec![Point2::new(0.0, 0.0)];
        let mut routes = Vec::new();
        for t in 0..tours {
            let mut r = Vec::new();
            for j in 0..per {
                let a = (t as f64 + (j as f64 + 0.5) / per as f64) / tours as f64
                    * std::f64::consts::TAU;
                let rho = 50.0 + 10.0 * j as f64;
                coords.push(Point2::new(rho * a.cos(), rho * a.sin()));
                r.push((t * per + j + 1) as u32);
            }
            routes.push(r);
        }
        let mut demands = vec![1; n + 1];
        demands[0] = 0;
        let inst = Instance::new("sec", coords, demands, per as u32, Metric::Euclidean).unwrap();
        let state = WorkingSolution::from_solution(&inst, &Solution::new(routes));
        (Problem::new(inst), state)
    }

    #[test]
    fn disjoint_sweep_partitions_with_sizes_in_bounds() {
        let (problem, state) = sectors(40, 10);
        let mut rng = SolverRng::seed_from_u64(1);
        let sgs = SweepSubGraphs::default()
            .build(&problem, &state, &mut rng)
            .unwrap();
        let mut count = [0; 40];
        for g in &sgs {
            for &t in g.tours() {
                count[t] += 1;
            }
        }
        assert!(count.iter().all(|&c| c == 1));
        // 4 SGs of 9 tours (closed once over 85 customers) and a leftover of 4 tours.
        let mut sizes: Vec<usize> = sgs.iter().map(SubGraph::num_customers).collect();
        sizes.sort_unstable();
        assert_eq!(sizes, vec![40, 90, 90, 90, 90]);
    }

    #[test]
    fn sweep_sgs_are_angular_neighbours() {
        let (problem, state) = sectors(40, 10);
        let mut rng = SolverRng::seed_from_u64(2);
        for g in SweepSubGraphs::default()
            .build(&problem, &state, &mut rng)
            .unwrap()
        {
            // Tours t..t+9 (mod 40) are angular neighbours.
            let t = g.tours();
            let contiguous = t.windows(2).filter(|w| w[1] != w[0] + 1).count();
            assert!(contiguous <= 1, "{t:?}");
        }
    }

    #[test]
    fn non_disjoint_sweep_has_no_duplicates() {
        let (problem, state) = sectors(40, 10);
        let mut rng = SolverRng::seed_from_u64(3);
        let sgs = sweep(SweepSgParams {
            disjoint: false,
            ..SweepSgParams::default()
        })
        .build(&problem, &state, &mut rng)
        .unwrap();
        assert!(sgs.len() > 4);
        let keys: HashSet<u64> = sgs.iter().map(SubGraph::key).collect();
        assert_eq!(keys.len(), sgs.len());
    }

    #[test]
    fn leftover_single_tour_is_merged() {
        let b = SweepSubGraphs::default();
        let sizes = vec![50; 5];
        let groups = b.group(0..5, &sizes);
        assert_eq!(groups, vec![vec![0, 1], vec![2, 3, 4]]);
    }

    #[test]
    fn min_tours_sizes_sgs_in_tours_when_tours_are_long() {
        // 23 tours of 120 customers: the 200-customer target alone pairs them.
        let (problem, state) = sectors(23, 120);
        let mut rng = SolverRng::seed_from_u64(5);
        let by_size = SweepSgParams {
            target: 200,
            ..SweepSgParams::default()
        };
        let pairs = sweep(by_size.clone())
            .build(&problem, &state, &mut rng)
            .unwrap();
        assert!(pairs.iter().all(|g| g.tours().len() <= 3));
        let five = SweepSgParams {
            min_tours: 5,
            ..by_size.clone()
        };
        let mut by_tours = sweep(five.clone());
        let sgs = by_tours.build(&problem, &state, &mut rng).unwrap();
        let mut count = [0; 23];
        for g in &sgs {
            assert!((5..10).contains(&g.tours().len()), "{:?}", g.tours());
            for &t in g.tours() {
                count[t] += 1;
            }
        }
        assert!(count.iter().all(|&c| c == 1), "a partition: {count:?}");
        // 23 = 4 × 5 + 3: the short leftover joins a neighbour whole.
        let groups = by_tours.group(0..23, &[120; 23]);
        let lens: Vec<usize> = groups.iter().map(Vec::len).collect();
        assert_eq!(lens, vec![5, 5, 5, 8]);
        // A size cap closes SGs before the tour minimum is reached.
        let capped = sweep(SweepSgParams {
            max_customers: Some(400),
            ..five.clone()
        })
        .group(0..23, &[120; 23]);
        let lens: Vec<usize> = capped.iter().map(Vec::len).collect();
        assert_eq!(lens, [vec![3; 7], vec![2]].concat());
        // So does a share of the instance: 23 × 120 / 8 = 345 customers, below 3 tours.
        let shared = sweep(SweepSgParams {
            max_share: 0.125,
            ..five
        });
        let lens: Vec<usize> = shared
            .group(0..23, &[120; 23])
            .iter()
            .map(Vec::len)
            .collect();
        assert_eq!(lens, [vec![2; 10], vec![3]].concat());
    }

    #[test]
    fn tour_knn_takes_nearest_tours() {
        let (problem, state) = sectors(40, 10);
        let mut rng = SolverRng::seed_from_u64(4);
        let sgs = TourKnn::default()
            .build(&problem, &state, &mut rng)
            .unwrap();
        assert_eq!(sgs.len(), 40);
        for g in &sgs {
            assert_eq!(g.tours().len(), 9);
        }
        let mut near = nearest_tours(&problem, &state, 2).swap_remove(5);
        near.sort_unstable();
        assert_eq!(near, vec![4, 6]);
    }

    #[test]
    fn kd_tree_and_scan_agree() {
        let (problem, state) = sectors(200, 3);
        let lists = nearest_tours(&problem, &state, 4);
        for (a, near) in lists.iter().enumerate() {
            let mut scan: Vec<(f64, TourId)> = (0..200)
                .filter(|&b| b != a)
                .map(|b| {
                    (
                        (state.tour(a).centre() - state.tour(b).centre()).norm_squared(),
                        b,
                    )
                })
                .collect();
            scan.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let d = |i: usize| scan[i].0;
            assert_eq!(near.len(), 4);
            for (i, &b) in near.iter().enumerate() {
                let db = (state.tour(a).centre() - state.tour(b).centre()).norm_squared();
                assert!((db - d(i)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn add_nn_sizes_near_target() {
        let (problem, state) = sectors(40, 10);
        let mut rng = SolverRng::seed_from_u64(5);
        for g in AddNn::default().build(&problem, &state, &mut rng).unwrap() {
            assert_eq!(g.num_customers(), 100);
        }
        for g in AddNn::new(AddNnParams {
            rule: AddNnRule::ReferenceK,
            ..AddNnParams::default()
        })
        .unwrap()
        .build(&problem, &state, &mut rng)
        .unwrap()
        {
            assert_eq!(g.num_customers(), 110);
        }
    }

    #[test]
    fn one_and_zero_tours() {
        let (problem, state) = sectors(1, 5);
        let mut rng = SolverRng::seed_from_u64(6);
        let builders: Vec<Box<dyn SubGraphBuilder>> = vec![
            Box::new(SweepSubGraphs::default()),
            Box::new(sweep(SweepSgParams {
                disjoint: false,
                ..SweepSgParams::default()
            })),
            Box::new(TourKnn::default()),
            Box::new(AddNn::default()),
        ];
        let empty = WorkingSolution::from_solution(problem.instance(), &Solution::default());
        for mut b in builders {
            let sgs = b.build(&problem, &state, &mut rng).unwrap();
            assert_eq!(sgs.len(), 1, "{}", b.name());
            assert_eq!(sgs[0].tours(), &[0]);
            assert!(b.build(&problem, &empty, &mut rng).unwrap().is_empty());
        }
    }
}
