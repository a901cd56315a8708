//! [`FewerRoutes`]: an initial solution with routes removed by ejection chains, down to the
//! bound that the total demand sets, while that makes the locally optimised solution cheaper
//! (or, by choice, not much costlier).
//!
//! Savings leaves one route more than needed on some tight instances (Leuven2: 47 routes where
//! 46 hold the demand; Ghent2: 111 for 110 at 99.9 % of the capacity), and the search removes
//! it only sometimes: the sub-solver's ruins take strings of a few customers, never a route of
//! ~90, and an SG holds little spare capacity. Leuven2 at FILO2's time kept 47 routes to the end
//! with seed 2 (2.57 % gap) and reached 46 with seed 1 (1.38 %). Here a route is emptied into a pool and
//! every pooled customer goes to the cheapest feasible position among the routes of its nearest
//! neighbours; where none has room, it takes the place of a customer of such a route whose
//! demand covers the excess, and that customer joins the pool (the ejection pool of Nagata
//! & Bräysy's route minimisation, 2009). Every customer counts how often it failed to find
//! room, and the least-failed are ejected first, so the chain moves on from the hard ones
//! until it reaches spare capacity.

use crate::GranularSearch;
use crate::recreate::{Distances, InstanceDistances};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Halt, InitialSolution, NodeId, Problem, Solution, SolverRng, StrategyError, route_load,
};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Marks a customer that is in the pool, on no route.
const POOLED: u32 = u32::MAX;
/// Neighbours per customer whose routes may take it.
const CANDIDATE_NEIGHBOURS: usize = 20;
/// The lightest routes tried, one after the other, before an elimination is given up.
const ROUTES_TRIED: usize = 3;

/// An initial solution with as few routes as the ejection chains can reach while the cost
/// after a [`GranularSearch`] falls (named `"<init>+fleet"`).
///
/// While the solution has more routes than `⌈total demand / capacity⌉`, the lightest routes
/// are tried in turn: the route is emptied and its customers are placed by ejection chains
/// (see the module docs) within `steps_per_customer · n` placements. A success is followed
/// by the local search and kept if it costs less than `init`'s solution times
/// `1 + max_increase`; the first failure or costlier result ends the reduction.
/// Deterministic given the rng, which it leaves as `init` left it (the reduction draws from a
/// copy); with `max_increase = 0` never costlier than `init`'s solution.
///
/// ```
/// use nrr_core::{InitialSolution, Problem, SolverRng};
/// use nrr_heuristics::{FewerRoutes, FewerRoutesParams, Savings};
/// use rand::SeedableRng;
///
/// let problem = Problem::new(nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap());
/// let mut init = FewerRoutes::new(Savings::default(), FewerRoutesParams::default()).unwrap();
/// assert_eq!(init.name(), "savings+fleet");
/// let s = init.initial(&problem, &nrr_core::Halt::never(), &mut SolverRng::seed_from_u64(1)).unwrap();
/// s.validate(problem.instance()).unwrap();
/// assert!(s.routes().len() >= 25);
/// ```
#[derive(Debug, Clone)]
pub struct FewerRoutes<I> {
    init: I,
    search: GranularSearch,
    params: FewerRoutesParams,
    name: String,
}

/// Parameters of [`FewerRoutes`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FewerRoutesParams {
    /// Placements (insertions and ejections) allowed per customer of the instance for each
    /// route removed, >= 0 (default 20).
    pub steps_per_customer: f64,
    /// A solution with a route fewer is kept if it costs less than the start's times
    /// `1 + max_increase`, >= 0 (default 0: only if it is cheaper). A route fewer can pay
    /// later, once the search has smoothed what the chains left.
    pub max_increase: f64,
    /// Routes are removed only on instances of at most this many customers, >= 1 (default: on
    /// every instance). Above it `init`'s solution is returned as it is: each removed route
    /// costs a local search over the whole instance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_customers: Option<usize>,
    /// Routes are removed only where `init`'s routes hold at least this many customers on
    /// average, >= 0 (default 0: wherever the start has more routes than the bound). Short
    /// routes the search closes by itself.
    pub min_route_customers: f64,
}

impl Default for FewerRoutesParams {
    fn default() -> Self {
        Self {
            steps_per_customer: 20.0,
            max_increase: 0.0,
            max_customers: None,
            min_route_customers: 0.0,
        }
    }
}

impl Params for FewerRoutesParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.non_negative("steps_per_customer", self.steps_per_customer)?;
        c.non_negative("max_increase", self.max_increase)?;
        c.non_negative("min_route_customers", self.min_route_customers)?;
        c.at_least_if_set("max_customers", self.max_customers, 1)
    }
}

impl<I: InitialSolution> FewerRoutes<I> {
    /// `init` followed by the reduction with `params` and the default [`GranularSearch`], or
    /// the first value out of range.
    pub fn new(init: I, params: FewerRoutesParams) -> Result<Self, ParamError> {
        params.validate()?;
        let name = format!("{}+fleet", init.name());
        Ok(Self {
            init,
            search: GranularSearch::default(),
            params,
            name,
        })
    }

    /// Uses this local search after each removed route.
    pub fn with_search(mut self, search: GranularSearch) -> Self {
        self.search = search;
        self
    }
}

impl<I: InitialSolution> InitialSolution for FewerRoutes<I> {
    fn name(&self) -> &str {
        &self.name
    }

    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let start = self.init.initial(problem, halt, rng)?;
        let inst = problem.instance();
        // Too large an instance or too short routes keep the start; an infeasible start is
        // left for the engine to report under the init's name.
        let too_large = self
            .params
            .max_customers
            .is_some_and(|max| inst.num_customers() > max);
        let per_route = inst.num_customers() as f64 / start.routes().len().max(1) as f64;
        let too_short = per_route < self.params.min_route_customers;
        if too_large || too_short || start.validate(inst).is_err() {
            return Ok(start);
        }
        let total: u64 = (1..inst.num_nodes() as NodeId)
            .map(|c| u64::from(inst.demand(c)))
            .sum();
        let bound = total.div_ceil(u64::from(inst.capacity()).max(1)) as usize;
        let steps = (self.params.steps_per_customer * inst.num_customers() as f64).ceil() as usize;
        let limit = start.cost(inst) * (1.0 + self.params.max_increase);
        // A copy of the rng, so that the run goes on exactly as without the reduction
        // wherever the reduction keeps nothing.
        let rng = &mut rng.clone();
        let mut best = start;
        while best.routes().len() > bound && !halt.is_due() {
            let Some(fewer) = remove_a_route(problem, &best, steps, rng) else {
                break;
            };
            let fewer = self.search.improve(problem, &fewer, halt, rng);
            let cost = fewer.cost(inst);
            if cost >= limit {
                break;
            }
            best = fewer;
        }
        Ok(best)
    }
}

/// `solution` with one route fewer, placed by ejection chains, or `None` when none of the
/// [`ROUTES_TRIED`] lightest routes could be removed within `steps` placements each.
fn remove_a_route(
    problem: &Problem,
    solution: &Solution,
    steps: usize,
    rng: &mut SolverRng,
) -> Option<Solution> {
    let inst = problem.instance();
    let mut by_load: Vec<usize> = (0..solution.routes().len()).collect();
    by_load.sort_by_key(|&r| (route_load(inst, &solution.routes()[r]), r));
    by_load
        .into_iter()
        .take(ROUTES_TRIED)
        .find_map(|r| Chains::new(problem, solution).empty_route(r, steps, rng))
}

/// Routes under an ejection-chain elimination.
struct Chains<'a> {
    problem: &'a Problem,
    d: InstanceDistances<'a>,
    routes: Vec<Vec<NodeId>>,
    loads: Vec<u32>,
    /// Route of every node, [`POOLED`] while in the pool (`route_of[0]` unused).
    route_of: Vec<u32>,
    /// How often each customer found no room.
    failures: Vec<u32>,
    /// Reused list of candidate routes.
    candidates: Vec<usize>,
}

impl<'a> Chains<'a> {
    fn new(problem: &'a Problem, solution: &Solution) -> Self {
        let inst = problem.instance();
        let mut route_of = vec![POOLED; inst.num_nodes()];
        for (r, route) in solution.routes().iter().enumerate() {
            for &c in route {
                route_of[c as usize] = r as u32;
            }
        }
        Self {
            problem,
            d: InstanceDistances::new(inst),
            routes: solution.routes().to_vec(),
            // A feasible route's load is at most the (u32) capacity.
            loads: solution
                .routes()
                .iter()
                .map(|r| route_load(inst, r) as u32)
                .collect(),
            route_of,
            failures: vec![0; inst.num_nodes()],
            candidates: Vec::with_capacity(CANDIDATE_NEIGHBOURS),
        }
    }

    /// Empties route `r0` and places its customers elsewhere; the solution without it, or
    /// `None` if customers are still pooled after `steps` placements.
    fn empty_route(mut self, r0: usize, steps: usize, rng: &mut SolverRng) -> Option<Solution> {
        let mut pool = std::mem::take(&mut self.routes[r0]);
        pool.shuffle(rng);
        for &c in &pool {
            self.route_of[c as usize] = POOLED;
        }
        self.loads[r0] = 0;
        for _ in 0..steps {
            let Some(v) = pool.pop() else {
                break;
            };
            self.collect_candidates(v);
            if let Some((r, pos, _)) = self.cheapest_feasible(v) {
                self.insert(v, r, pos);
                continue;
            }
            self.failures[v as usize] += 1;
            match self.cheapest_ejection(v) {
                Some((r, at)) => {
                    let u = self.routes[r].remove(at);
                    self.loads[r] -= self.d.demand(u);
                    self.route_of[u as usize] = POOLED;
                    let (pos, _) = self.cheapest_position(v, r);
                    self.insert(v, r, pos);
                    pool.push(u);
                }
                // No single customer nearby covers the excess: try `v` again later.
                None => pool.insert(0, v),
            }
        }
        pool.is_empty().then(|| {
            // Ejections may have emptied routes too.
            self.routes.retain(|r| !r.is_empty());
            Solution::new(self.routes)
        })
    }

    /// The distinct routes of `v`'s nearest neighbours, into `self.candidates`.
    fn collect_candidates(&mut self, v: NodeId) {
        self.candidates.clear();
        let near = self.problem.neighbours().of(v);
        for &x in &near[..near.len().min(CANDIDATE_NEIGHBOURS)] {
            let r = self.route_of[x as usize];
            if r != POOLED && !self.candidates.contains(&(r as usize)) {
                self.candidates.push(r as usize);
            }
        }
    }

    /// Cheapest position of `v` in route `r` and its cost change (capacity not checked).
    fn cheapest_position(&self, v: NodeId, r: usize) -> (usize, f64) {
        let route = &self.routes[r];
        let mut best = (0, f64::INFINITY);
        let mut prev = 0;
        for (pos, &next) in route.iter().chain(std::iter::once(&0)).enumerate() {
            let delta = self.d.get(prev, v) + self.d.get(v, next) - self.d.get(prev, next);
            if delta < best.1 {
                best = (pos, delta);
            }
            prev = next;
        }
        best
    }

    /// The cheapest insertion of `v` into a candidate route with room for it.
    fn cheapest_feasible(&self, v: NodeId) -> Option<(usize, usize, f64)> {
        let room = self.d.capacity().saturating_sub(self.d.demand(v));
        self.candidates
            .iter()
            .filter(|&&r| self.loads[r] <= room)
            .map(|&r| {
                let (pos, delta) = self.cheapest_position(v, r);
                (r, pos, delta)
            })
            .min_by(|a, b| a.2.total_cmp(&b.2))
    }

    /// The candidate route and position of the customer to eject for `v`: its demand covers
    /// the route's excess with `v`; fewest failures first, then the lowest cost estimate
    /// (inserting `v`, minus what removing it saves).
    fn cheapest_ejection(&self, v: NodeId) -> Option<(usize, usize)> {
        let cap = self.d.capacity();
        let mut best: Option<((u32, f64), usize, usize)> = None;
        for &r in &self.candidates {
            let excess = self.loads[r] + self.d.demand(v) - cap;
            let (_, insert) = self.cheapest_position(v, r);
            let route = &self.routes[r];
            for (at, &u) in route.iter().enumerate() {
                if self.d.demand(u) < excess {
                    continue;
                }
                let prev = if at == 0 { 0 } else { route[at - 1] };
                let next = route.get(at + 1).copied().unwrap_or(0);
                let saved = self.d.get(prev, u) + self.d.get(u, next) - self.d.get(prev, next);
                let key = (self.failures[u as usize], insert - saved);
                if best.is_none_or(|(b, _, _)| key.0 < b.0 || (key.0 == b.0 && key.1 < b.1)) {
                    best = Some((key, r, at));
                }
            }
        }
        best.map(|(_, r, at)| (r, at))
    }

    fn insert(&mut self, v: NodeId, r: usize, pos: usize) {
        self.routes[r].insert(pos, v);
        self.loads[r] += self.d.demand(v);
        self.route_of[v as usize] = r as u32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{Instance, Metric};
    use rand::{Rng, SeedableRng};

    /// Customers on a ring around a far depot, demands 1–3, capacity 20: one route per
    /// sector of the ring, each sector a little short of a full route.
    fn ring(n: usize, seed: u64) -> Instance {
        let mut rng = SolverRng::seed_from_u64(seed);
        let mut coords = vec![Point2::new(0.0, -5000.0)];
        let mut demands = vec![0];
        for _ in 0..n {
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            let r = rng.random_range(900.0..1100.0);
            coords.push(Point2::new(r * a.cos(), r * a.sin()));
            demands.push(rng.random_range(1..=3));
        }
        Instance::new("ring", coords, demands, 20, Metric::RoundedEuclidean).unwrap()
    }

    /// One route per customer: far more routes than needed.
    struct Singletons;

    impl InitialSolution for Singletons {
        fn name(&self) -> &str {
            "singletons"
        }
        fn initial(
            &mut self,
            p: &Problem,
            _: &nrr_core::Halt,
            _: &mut SolverRng,
        ) -> Result<Solution, StrategyError> {
            let n = p.instance().num_customers() as NodeId;
            Ok(Solution::new((1..=n).map(|c| vec![c]).collect()))
        }
    }

    #[test]
    fn chains_empty_routes_feasibly() {
        for seed in 0..5 {
            let problem = Problem::new(ring(120, seed));
            let inst = problem.instance();
            // Routes of 5 customers (loads about half the capacity): room for a route's
            // customers elsewhere, though not always among their neighbours' routes.
            let ids: Vec<NodeId> = (1..=120).collect();
            let start = Solution::new(ids.chunks(5).map(<[NodeId]>::to_vec).collect());
            let mut rng = SolverRng::seed_from_u64(seed);
            let fewer = Chains::new(&problem, &start)
                .empty_route(0, 2400, &mut rng)
                .expect("route 0 emptied");
            fewer.validate(inst).unwrap();
            assert_eq!(fewer.routes().len(), start.routes().len() - 1);
        }
    }

    #[test]
    fn reaches_the_demand_bound_from_singletons_and_is_reproducible() {
        let problem = Problem::new(ring(60, 7));
        let inst = problem.instance();
        let total: u32 = (1..=60).map(|c| inst.demand(c)).sum();
        let bound = total.div_ceil(20) as usize;
        let run = |seed| {
            FewerRoutes::new(Singletons, FewerRoutesParams::default())
                .unwrap()
                .initial(
                    &problem,
                    &nrr_core::Halt::never(),
                    &mut SolverRng::seed_from_u64(seed),
                )
                .unwrap()
        };
        let s = run(3);
        s.validate(inst).unwrap();
        // The reduction draws from a copy of the rng: the caller's goes on as `init` left it.
        let mut rng = SolverRng::seed_from_u64(5);
        FewerRoutes::new(Singletons, FewerRoutesParams::default())
            .unwrap()
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        assert_eq!(
            rng.random::<u64>(),
            SolverRng::seed_from_u64(5).random::<u64>()
        );
        // Every removed route saves two legs to the far depot: the bound is reached or nearly.
        assert!(
            s.routes().len() <= bound + 1,
            "{} routes, bound {bound}",
            s.routes().len()
        );
        assert_eq!(s, run(3));
        let singletons = Singletons
            .initial(
                &problem,
                &nrr_core::Halt::never(),
                &mut SolverRng::seed_from_u64(0),
            )
            .unwrap();
        assert!(s.cost(inst) < singletons.cost(inst));
    }

    #[test]
    fn too_large_an_instance_or_too_short_routes_keep_the_start() {
        let problem = Problem::new(ring(60, 7));
        let run = |max_customers| {
            let params = FewerRoutesParams {
                max_customers,
                ..FewerRoutesParams::default()
            };
            FewerRoutes::new(Singletons, params)
                .unwrap()
                .initial(
                    &problem,
                    &nrr_core::Halt::never(),
                    &mut SolverRng::seed_from_u64(1),
                )
                .unwrap()
                .routes()
                .len()
        };
        assert_eq!(run(Some(59)), 60);
        assert!(run(Some(60)) < 60);
        // Singletons: one customer per route.
        let short = FewerRoutesParams {
            min_route_customers: 1.5,
            ..FewerRoutesParams::default()
        };
        let kept = FewerRoutes::new(Singletons, short)
            .unwrap()
            .initial(
                &problem,
                &nrr_core::Halt::never(),
                &mut SolverRng::seed_from_u64(1),
            )
            .unwrap();
        assert_eq!(kept.routes().len(), 60);
        let zero = FewerRoutesParams {
            max_customers: Some(0),
            ..FewerRoutesParams::default()
        };
        assert!(FewerRoutes::new(Singletons, zero).is_err());
    }
}
