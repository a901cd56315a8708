//! Adjacency SGs: tours grouped by the near-neighbour links between their customers, so that
//! an SG holds tours that actually interleave, whatever their centres' angles.

use crate::subgraphs::{ClosingRule, SweepSgParams, check_closing};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Problem, SolverRng, StrategyError, SubGraph, SubGraphBuilder, TourId, WorkingSolution,
};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::collections::BinaryHeap;

/// Partitions the tours into disjoint SGs grown along the tour adjacency graph.
///
/// Two tours are linked by every customer of one that has a customer of the other among its
/// `links` nearest neighbours ([`Problem::neighbours`], default 5); the weight of a pair of
/// tours is the number of such links. An SG starts at a random tour and grows by the unplaced
/// tour with the most links into it (ties in a random order drawn per call) until the sweep
/// builder's closing rule closes it ([`SweepSubGraphs`]: size target and tolerance, tour
/// minimum, share cap, customer cap); the tour that did not fit starts the next SG, so SGs
/// tile the plane like a growing front. When no unplaced tour is linked to the open SG, the
/// next one in a random order is taken. A leftover of fewer than the tour minimum at the end is
/// merged into the SG it has the most links with, within the same caps as the sweep.
///
/// Unlike the sweep, whose SGs are runs of tours in the angular order of their centres, the
/// SGs change shape from one call to the next and follow interleaved tours, e.g. long tours
/// from a depot at the edge of the customers. A call makes one pass over the customers and
/// sorts their links (`O(n · links · log(n · links))`: at most 300,000 pairs at 30,000
/// customers), then grows the SGs in `O(L log L)` for the `L` distinct tour pairs.
///
/// On large instances a partition can serve several calls
/// ([`AdjacencyParams::keep_partition_per`]): between two full builds a call only regroups the
/// current tours by the SG their customers belong to (`O(n)`, no sorting, no random draw), so
/// the tours a recreation made form the SG it recreated.
///
/// ```
/// use nrr_heuristics::adjacency::{AdjacencyParams, AdjacencySubGraphs};
/// use nrr_core::SubGraphBuilder;
///
/// let builder = AdjacencySubGraphs::new(AdjacencyParams {
///     target: 200,
///     min_tours: 16,
///     ..AdjacencyParams::default()
/// })?;
/// assert_eq!(builder.name(), "adjacency");
/// # Ok::<(), nrr_core::params::ParamError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AdjacencySubGraphs {
    params: AdjacencyParams,
    kept: Option<KeptPartition>,
}

/// A partition kept for later calls ([`AdjacencyParams::keep_partition_per`]).
#[derive(Debug, Clone, PartialEq, Default)]
struct KeptPartition {
    /// The SG of every node as the last full build grouped them (the depot: `u32::MAX`).
    sg_of: Vec<u32>,
    /// Number of SGs of that build.
    count: usize,
    /// Calls it may still serve.
    calls_left: usize,
}

impl KeptPartition {
    /// The partition of `groups` (tour ids of `state`), for `calls` more calls.
    fn new(state: &WorkingSolution, groups: &[Vec<TourId>], nodes: usize, calls: usize) -> Self {
        let mut sg_of = vec![u32::MAX; nodes];
        for (g, tours) in groups.iter().enumerate() {
            for &t in tours {
                for &c in state.tour(t).customers() {
                    sg_of[c as usize] = g as u32;
                }
            }
        }
        Self {
            sg_of,
            count: groups.len(),
            calls_left: calls,
        }
    }

    /// The current tours grouped by the SG of their customers, or `None` when the partition
    /// has served its calls, belongs to another instance, or a tour now spans two SGs (or
    /// holds a customer it did not place).
    fn regroup(&mut self, state: &WorkingSolution, nodes: usize) -> Option<Vec<Vec<TourId>>> {
        if self.calls_left == 0 || self.sg_of.len() != nodes {
            return None;
        }
        let mut groups = vec![Vec::new(); self.count];
        for (t, tour) in state.tours().iter().enumerate() {
            let (&first, rest) = tour.customers().split_first()?;
            let g = self.sg_of[first as usize];
            if g == u32::MAX || rest.iter().any(|&c| self.sg_of[c as usize] != g) {
                return None;
            }
            groups[g as usize].push(t);
        }
        self.calls_left -= 1;
        groups.retain(|g| !g.is_empty());
        Some(groups)
    }
}

/// Parameters of [`AdjacencySubGraphs`]: the closing rule's as in [`SweepSgParams`], and the
/// links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AdjacencyParams {
    /// Target SG size in customers, at least 1 (default 100; see [`SweepSgParams::target`]).
    pub target: usize,
    /// Relative size tolerance, in [0, 1] (default 0.15; see [`SweepSgParams::tolerance`]).
    pub tolerance: f64,
    /// Fewest tours an SG is closed with, at least 1 (default 2; see
    /// [`SweepSgParams::min_tours`]).
    pub min_tours: usize,
    /// Largest SG the tour minimum may build, at least 1 (default: no limit; see
    /// [`SweepSgParams::max_customers`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
    /// Share of the customers up to which the tour minimum may grow an SG, in [0, 1]
    /// (default 1; see [`SweepSgParams::max_share`]).
    pub max_share: f64,
    /// Nearest neighbours per customer that count as links, at least 1 (default 5; capped at
    /// the problem's neighbour lists).
    pub links: usize,
    /// On one thread, instances of at most this many customers form a single SG of every
    /// tour (default: never). SGs run in parallel; on one thread they buy no parallelism, and
    /// the whole instance's sub-problem can be annealed over the run
    /// ([`SisrParams::whole_run_anneal`](crate::SisrParams::whole_run_anneal)). The thread
    /// count is rayon's, at the call.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub one_thread_whole_up_to: Option<usize>,
    /// Instances of more customers than this keep a partition for several calls, at least 1
    /// (default: a new partition every call): one full build serves `⌈customers /
    /// keep_partition_per⌉` calls, as long as every tour stays within one of its SGs. A full
    /// build is `O(n log n)` and serial, while an iteration recreates a fixed number of SGs:
    /// at 1,000,000 customers the build took half of an iteration's time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub keep_partition_per: Option<usize>,
}

impl Default for AdjacencyParams {
    fn default() -> Self {
        let sweep = SweepSgParams::default();
        Self {
            target: sweep.target,
            tolerance: sweep.tolerance,
            min_tours: sweep.min_tours,
            max_customers: sweep.max_customers,
            max_share: sweep.max_share,
            links: 5,
            one_thread_whole_up_to: None,
            keep_partition_per: None,
        }
    }
}

impl Params for AdjacencyParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        check_closing(
            c,
            self.target,
            self.tolerance,
            self.min_tours,
            self.max_customers,
            self.max_share,
        )?;
        c.at_least("links", self.links as u64, 1)?;
        c.at_least_if_set("keep_partition_per", self.keep_partition_per, 1)
    }
}

impl AdjacencySubGraphs {
    /// The builder with `params`, or the first value out of range.
    pub fn new(params: AdjacencyParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params, kept: None })
    }

    /// Its parameters.
    pub fn params(&self) -> &AdjacencyParams {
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
}

/// The tour adjacency graph: for every tour, its linked tours and link counts, by tour id.
fn tour_links(problem: &Problem, state: &WorkingSolution, links: usize) -> Vec<Vec<(TourId, u32)>> {
    let tours = state.tours();
    let mut tour_of = vec![TourId::MAX; problem.instance().num_nodes()];
    for (t, tour) in tours.iter().enumerate() {
        for &c in tour.customers() {
            tour_of[c as usize] = t;
        }
    }
    let nb = problem.neighbours();
    let mut pairs: Vec<(TourId, TourId)> = Vec::new();
    for (t, tour) in tours.iter().enumerate() {
        for &c in tour.customers() {
            let near = nb.of(c);
            for &u in &near[..links.min(near.len())] {
                let o = tour_of[u as usize];
                if o != t && o != TourId::MAX {
                    pairs.push((t, o));
                    pairs.push((o, t));
                }
            }
        }
    }
    pairs.sort_unstable();
    let mut adjacency = vec![Vec::new(); tours.len()];
    for run in pairs.chunk_by(|a, b| a == b) {
        let (a, b) = run[0];
        adjacency[a].push((b, run.len() as u32));
    }
    adjacency
}

impl SubGraphBuilder for AdjacencySubGraphs {
    fn name(&self) -> &str {
        "adjacency"
    }

    fn build(
        &mut self,
        problem: &Problem,
        state: &WorkingSolution,
        rng: &mut SolverRng,
    ) -> Result<Vec<SubGraph>, StrategyError> {
        let t = state.tours().len();
        if t == 0 {
            return Ok(Vec::new());
        }
        let sizes: Vec<usize> = state.tours().iter().map(|x| x.len()).collect();
        let customers: usize = sizes.iter().sum();
        if self
            .params
            .one_thread_whole_up_to
            .is_some_and(|max| customers <= max && rayon::current_num_threads() == 1)
        {
            return Ok(vec![SubGraph::new(state, (0..t).collect())]);
        }
        let nodes = problem.instance().num_nodes();
        let calls = self
            .params
            .keep_partition_per
            .map_or(1, |per| customers.div_ceil(per));
        let kept = self.kept.as_mut().and_then(|k| k.regroup(state, nodes));
        let groups = match kept {
            Some(groups) => groups,
            None => {
                let groups = self.partition(problem, state, &sizes, rng);
                self.kept =
                    (calls > 1).then(|| KeptPartition::new(state, &groups, nodes, calls - 1));
                groups
            }
        };
        Ok(groups
            .into_iter()
            .map(|g| SubGraph::new(state, g))
            .collect())
    }
}

impl AdjacencySubGraphs {
    /// A fresh partition of the tours (`sizes`: their customer counts), grown along their links.
    fn partition(
        &self,
        problem: &Problem,
        state: &WorkingSolution,
        sizes: &[usize],
        rng: &mut SolverRng,
    ) -> Vec<Vec<TourId>> {
        let t = sizes.len();
        let rule = self.closing_rule(sizes.iter().sum());
        let adjacency = tour_links(problem, state, self.params.links);
        // Random tie-breaks and a random order of fresh starts, drawn once per call.
        let tie: Vec<u32> = (0..t).map(|_| rng.random()).collect();
        let mut starts: Vec<TourId> = (0..t).collect();
        starts.sort_unstable_by_key(|&x| tie[x]);
        let mut starts = starts.into_iter();

        let mut placed = vec![false; t];
        let mut weight = vec![0u32; t];
        let mut touched: Vec<TourId> = Vec::new();
        let mut frontier: BinaryHeap<(u32, u32, TourId)> = BinaryHeap::new();
        let mut group_of = vec![usize::MAX; t];
        let mut groups: Vec<Vec<TourId>> = Vec::new();
        let mut current: Vec<TourId> = Vec::new();
        let mut size = 0usize;
        loop {
            // The unplaced tour with the most links into the open SG, else a fresh start.
            // Heap entries of placed tours, or with a weight that has grown since, are stale.
            let next = std::iter::from_fn(|| frontier.pop())
                .find(|&(w, _, x)| !placed[x] && w == weight[x])
                .map(|(_, _, x)| x)
                .or_else(|| starts.find(|&x| !placed[x]));
            let Some(next) = next else { break };
            if rule.closes_before(current.len(), size, sizes[next]) {
                groups.push(std::mem::take(&mut current));
                size = 0;
                for &x in &touched {
                    weight[x] = 0;
                }
                touched.clear();
                frontier.clear();
            }
            placed[next] = true;
            group_of[next] = groups.len();
            current.push(next);
            size += sizes[next];
            for &(x, w) in &adjacency[next] {
                if !placed[x] {
                    if weight[x] == 0 {
                        touched.push(x);
                    }
                    weight[x] += w;
                    frontier.push((weight[x], tie[x], x));
                }
            }
        }
        if !current.is_empty() {
            merge_leftover(&mut groups, current, &group_of, &adjacency, sizes, rule);
        }
        groups
    }
}

/// Adds the last, still open SG: on its own, or merged into the closed SG it has the most
/// links with (ties: the smaller one) when the closing rule says so.
fn merge_leftover(
    groups: &mut Vec<Vec<TourId>>,
    leftover: Vec<TourId>,
    group_of: &[usize],
    adjacency: &[Vec<(TourId, u32)>],
    sizes: &[usize],
    rule: crate::subgraphs::ClosingRule,
) {
    let own = groups.len();
    let weight = |g: &[TourId]| g.iter().map(|&x| sizes[x]).sum::<usize>();
    let mut links = vec![0u64; own];
    for &x in &leftover {
        for &(y, w) in &adjacency[x] {
            if group_of[y] < own {
                links[group_of[y]] += u64::from(w);
            }
        }
    }
    let into = (0..own).filter(|&g| links[g] > 0).max_by(|&a, &b| {
        links[a]
            .cmp(&links[b])
            .then(weight(&groups[b]).cmp(&weight(&groups[a])))
            .then(b.cmp(&a))
    });
    match into {
        Some(g) if !rule.keeps_leftover(leftover.len(), weight(&groups[g]) + weight(&leftover)) => {
            groups[g].extend(leftover)
        }
        _ => groups.push(leftover),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Adjacency SGs of `target` customers and at least `min_tours` tours.
    fn adjacency(target: usize, min_tours: usize) -> AdjacencySubGraphs {
        AdjacencySubGraphs::new(AdjacencyParams {
            target,
            min_tours,
            ..AdjacencyParams::default()
        })
        .unwrap()
    }
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric, Solution};
    use rand::SeedableRng;

    /// `rows × cols` tours of `per` customers, each a horizontal strip of a grid, so that tour
    /// `(r, c)` is linked to `(r ± 1, c)` and `(r, c ± 1)` only.
    fn strips(rows: usize, cols: usize, per: usize) -> (Problem, WorkingSolution) {
        let mut coords = vec![Point2::new(-50.0, -50.0)];
        let mut routes = Vec::new();
        for r in 0..rows {
            for c in 0..cols {
                let mut route = Vec::new();
                for j in 0..per {
                    coords.push(Point2::new((c * per + j) as f64 * 10.0, r as f64 * 10.0));
                    route.push((coords.len() - 1) as u32);
                }
                routes.push(route);
            }
        }
        let n = coords.len() - 1;
        let mut demands = vec![1; n + 1];
        demands[0] = 0;
        let inst = Instance::new("strips", coords, demands, per as u32, Metric::Euclidean).unwrap();
        let state = WorkingSolution::from_solution(&inst, &Solution::new(routes));
        (Problem::new(inst), state)
    }

    #[test]
    fn partitions_every_tour_once_with_sizes_in_bounds() {
        let (problem, state) = strips(8, 6, 10);
        let mut builder = adjacency(60, 2);
        for seed in 0..20 {
            let mut rng = SolverRng::seed_from_u64(seed);
            let sgs = builder.build(&problem, &state, &mut rng).unwrap();
            let mut seen = vec![0; state.tours().len()];
            for sg in &sgs {
                for &t in sg.tours() {
                    seen[t] += 1;
                }
                assert!(sg.num_customers() <= 70 + 10, "{}", sg.num_customers());
            }
            assert!(seen.iter().all(|&k| k == 1), "every tour in exactly one SG");
            assert!(sgs.iter().filter(|g| g.num_customers() >= 50).count() >= sgs.len() - 1);
        }
    }

    #[test]
    fn sgs_hold_linked_tours_and_change_shape() {
        let (problem, state) = strips(6, 6, 10);
        let mut builder = adjacency(40, 2);
        let adjacency = tour_links(&problem, &state, 5);
        let linked = |a: TourId, b: TourId| adjacency[a].iter().any(|&(x, _)| x == b);
        let mut shapes = std::collections::HashSet::new();
        for seed in 0..10 {
            let sgs = builder
                .build(&problem, &state, &mut SolverRng::seed_from_u64(seed))
                .unwrap();
            for sg in &sgs {
                shapes.insert(sg.key());
                // Grown along links: every tour but the first is linked to an earlier one,
                // unless the SG ran out of linked tours (not on a connected grid of 4 tours).
                let tours = sg.tours();
                if tours.len() > 1 {
                    assert!(
                        tours
                            .iter()
                            .all(|&a| tours.iter().any(|&b| b != a && linked(a, b))),
                        "{tours:?}"
                    );
                }
            }
        }
        assert!(
            shapes.len() > 20,
            "{} distinct SGs over 10 calls",
            shapes.len()
        );
    }

    #[test]
    fn deterministic_per_seed_and_empty_without_tours() {
        let (problem, state) = strips(4, 5, 8);
        let mut builder = adjacency(30, 2);
        let a = builder
            .build(&problem, &state, &mut SolverRng::seed_from_u64(3))
            .unwrap();
        let b = builder
            .build(&problem, &state, &mut SolverRng::seed_from_u64(3))
            .unwrap();
        assert_eq!(a, b);
        let empty = WorkingSolution::from_solution(problem.instance(), &Solution::new(vec![]));
        assert!(
            builder
                .build(&problem, &empty, &mut SolverRng::seed_from_u64(3))
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn one_thread_makes_one_sg_of_a_small_instance() {
        let (problem, state) = strips(6, 4, 10);
        let build = |up_to: usize, threads: usize| {
            let mut builder = AdjacencySubGraphs::new(AdjacencyParams {
                target: 20,
                min_tours: 6,
                one_thread_whole_up_to: Some(up_to),
                ..AdjacencyParams::default()
            })
            .unwrap();
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| builder.build(&problem, &state, &mut SolverRng::seed_from_u64(1)))
                .unwrap()
        };
        let whole = build(240, 1);
        assert_eq!(whole.len(), 1);
        assert_eq!(whole[0].tours(), (0..24).collect::<Vec<_>>());
        assert_eq!(build(240, 2).len(), 4, "two threads: the usual SGs");
        assert_eq!(build(239, 1).len(), 4, "more customers than the bound");
    }

    /// The customer sets of `sgs`, sorted, to compare partitions across tour renumberings.
    fn customer_sets(state: &WorkingSolution, sgs: &[SubGraph]) -> Vec<Vec<u32>> {
        let mut sets: Vec<Vec<u32>> = sgs
            .iter()
            .map(|g| {
                let mut c: Vec<u32> = g
                    .tours()
                    .iter()
                    .flat_map(|&t| state.tour(t).customers().to_vec())
                    .collect();
                c.sort_unstable();
                c
            })
            .collect();
        sets.sort();
        sets
    }

    #[test]
    fn a_kept_partition_regroups_recreated_tours_until_its_calls_are_spent() {
        let (problem, mut state) = strips(6, 6, 10);
        // 360 customers, one partition per ⌈360 / 100⌉ = 4 calls.
        let mut builder = AdjacencySubGraphs::new(AdjacencyParams {
            target: 40,
            min_tours: 2,
            keep_partition_per: Some(100),
            ..AdjacencyParams::default()
        })
        .unwrap();
        let mut rng = SolverRng::seed_from_u64(5);
        let first = builder.build(&problem, &state, &mut rng).unwrap();
        let sets = customer_sets(&state, &first);
        let after_build = rng.clone();

        // Recreate the first SG: its tours, split in halves, become its new tours.
        let old = first[0].tours().to_vec();
        let halves: Vec<Vec<u32>> = old
            .iter()
            .flat_map(|&t| {
                let c = state.tour(t).customers().to_vec();
                vec![c[..5].to_vec(), c[5..].to_vec()]
            })
            .collect();
        state.replace(problem.instance(), &old, halves);
        let second = builder.build(&problem, &state, &mut rng).unwrap();
        assert_eq!(
            customer_sets(&state, &second),
            sets,
            "the same customer sets"
        );
        assert_eq!(
            rng, after_build,
            "no random draw while the partition is kept"
        );
        let split = second.iter().find(|g| {
            g.num_customers() == first[0].num_customers() && g.tours().len() == 2 * old.len()
        });
        assert!(split.is_some(), "the halves form the recreated SG");

        for _ in 0..2 {
            builder.build(&problem, &state, &mut rng).unwrap();
        }
        assert_eq!(rng, after_build, "four calls served by one build");
        let fifth = builder.build(&problem, &state, &mut rng).unwrap();
        assert_ne!(rng, after_build, "the fifth call builds a new partition");
        assert_ne!(customer_sets(&state, &fifth), sets);
    }

    #[test]
    fn a_tour_across_two_kept_sgs_forces_a_new_partition() {
        let (problem, mut state) = strips(6, 6, 10);
        let mut builder = AdjacencySubGraphs::new(AdjacencyParams {
            target: 40,
            min_tours: 2,
            keep_partition_per: Some(10),
            ..AdjacencyParams::default()
        })
        .unwrap();
        let mut rng = SolverRng::seed_from_u64(5);
        let first = builder.build(&problem, &state, &mut rng).unwrap();
        let after_build = rng.clone();
        // Swap the first customers of a tour of SG 0 and a tour of SG 1.
        let (a, b) = (first[0].tours()[0], first[1].tours()[0]);
        let (mut ra, mut rb) = (
            state.tour(a).customers().to_vec(),
            state.tour(b).customers().to_vec(),
        );
        std::mem::swap(&mut ra[0], &mut rb[0]);
        state.replace(problem.instance(), &[a, b], vec![ra, rb]);
        let second = builder.build(&problem, &state, &mut rng).unwrap();
        assert_ne!(rng, after_build, "a new partition was drawn");
        let mut seen = vec![0; state.tours().len()];
        for g in &second {
            for &t in g.tours() {
                seen[t] += 1;
            }
        }
        assert!(seen.iter().all(|&k| k == 1), "every tour in exactly one SG");
    }

    #[test]
    fn tour_minimum_sizes_sgs_in_tours() {
        let (problem, state) = strips(6, 4, 10);
        let mut builder = adjacency(20, 6);
        let sgs = builder
            .build(&problem, &state, &mut SolverRng::seed_from_u64(1))
            .unwrap();
        assert_eq!(sgs.len(), 4);
        assert!(sgs.iter().all(|g| g.tours().len() == 6));
    }
}
