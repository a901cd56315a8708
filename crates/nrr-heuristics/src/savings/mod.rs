//! Clarke-Wright parallel savings, restricted to nearest-neighbour pairs.

mod pairs;
mod starts;

use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Halt, InitialSolution, Instance, NeighbourLists, Problem, Route, Solution, SolverRng,
    StrategyError,
};
use pairs::{Candidates, Routes};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
pub use starts::SavingsStarts;

/// Clarke-Wright parallel savings initial solution (Clarke & Wright 1964), the paper's
/// initialisation.
///
/// Every customer starts in its own route. For each pair `(i, j)` where `j` is among the `k`
/// nearest neighbours of `i` (or the reverse), the saving
/// `s(i, j) = d(0, i) + d(0, j) − λ · d(i, j) + μ · |d(0, i) − d(0, j)|` is computed; pairs with
/// `s ≥ 0` are processed in decreasing order of saving (ties: smaller `i`, then smaller `j`, so
/// runs are deterministic). A pair merges the two routes of `i` and `j` when both are route ends,
/// the routes differ and their joint load fits the capacity. Customers never merged stay in
/// single-customer routes.
///
/// Restricting to `k` neighbours keeps the pair list at about `n · k / 2` entries (a pair on
/// both lists is gathered once) instead of the `O(n²)` classic version: with the problem's 40
/// lists, 50,000 customers take 0.2 s; with 1,000 ([`SavingsParams::neighbours`]) 10.7 s on
/// one thread, a third in the kd-tree queries, and 0.75 GB (the merge takes each customer's
/// pairs from a heap of its own, see `savings/pairs.rs`; several radial weights share the
/// pairs). Each merge is `O(α(n))` (routes are undirected paths joined at their ends, route
/// identity by union-find). Few neighbours cost
/// routes where customers come in towns of hundreds and a route holds ~25: on FILO2's Molise
/// (50,000 customers) 40 neighbours give 2,091 routes and 1,000 give 2,017, 3.6 % cheaper.
/// Works on matrix-only instances (the neighbour lists then come from the matrix).
///
/// The result is deterministic: `initial` ignores the random number generator.
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{InitialSolution, Instance, Metric, Problem, SolverRng};
/// use nrr_heuristics::Savings;
/// use rand::SeedableRng;
///
/// let coords = (0..=6).map(|i| Point2::new((i % 3) as f64, (i / 3) as f64)).collect();
/// let inst = Instance::new("s", coords, vec![0, 1, 1, 1, 1, 1, 1], 3, Metric::Euclidean)?;
/// let problem = Problem::new(inst);
/// let sol = Savings::default().initial(&problem, &nrr_core::Halt::never(), &mut SolverRng::seed_from_u64(0))?;
/// sol.validate(problem.instance())?;
/// assert_eq!(sol.num_routes(), 2);
/// # Ok::<(), Box<dyn std::error::Error + Send + Sync>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Savings {
    params: SavingsParams,
}

/// Parameters of [`Savings`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SavingsParams {
    /// Candidate pairs per customer, with its `k` nearest neighbours, at least 1; the
    /// problem's whole lists (40 by default) when absent. Where `k` is longer than those,
    /// lists of `k` are built for the savings alone (a kd-tree query per customer, `n · k` ids
    /// while it runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub neighbours: Option<usize>,
    /// Most candidate pairs, `n · k`, at least 1 (default: no bound): where `neighbours` would
    /// give more, `k` is lowered to `max_pairs / n`, but never below the problem's lists.
    /// About half of them are kept (a pair on both lists once), 4 bytes each, and 16 bytes
    /// each in the heaps of a radial weight while it merges.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_pairs: Option<usize>,
    /// Route-shape weight `λ` of `s(i, j) = d(0, i) + d(0, j) − λ · d(i, j) + …`, >= 0
    /// (default 1; larger values favour merging close customers, giving more circular
    /// routes).
    pub lambda: f64,
    /// Radial weight `μ` of `s(i, j) = … + μ · |d(0, i) − d(0, j)|` (Paessens 1988), each >= 0
    /// (default 0: classic savings): a bonus for linking customers at different distances
    /// from the depot, which gives routes that run outward and back (petals) instead of
    /// compact clusters. Several weights (`mu = [0.0, 1.0, 2.0]`) build one solution each and
    /// keep the cheapest (a configuration improves each start by its local search first).
    pub mu: RadialWeights,
}

/// One radial weight of savings (`mu = 1.0`), or several to keep the cheapest start of
/// (`mu = [0.0, 1.0, 2.0]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RadialWeights {
    /// One weight.
    One(f64),
    /// Several weights; the cheapest start is kept.
    Cheapest(Vec<f64>),
}

impl RadialWeights {
    /// The weights, in order.
    pub fn values(&self) -> Vec<f64> {
        match self {
            RadialWeights::One(mu) => vec![*mu],
            RadialWeights::Cheapest(mus) => mus.clone(),
        }
    }
}

impl Default for SavingsParams {
    fn default() -> Self {
        Self {
            neighbours: None,
            max_pairs: None,
            lambda: 1.0,
            mu: RadialWeights::One(0.0),
        }
    }
}

impl Params for SavingsParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least_if_set("neighbours", self.neighbours, 1)?;
        c.at_least_if_set("max_pairs", self.max_pairs, 1)?;
        c.non_negative("lambda", self.lambda)?;
        let mus = self.mu.values();
        if mus.is_empty() {
            return Err(c.fail("mu", "must list at least one weight"));
        }
        mus.into_iter().try_for_each(|mu| c.non_negative("mu", mu))
    }
}

impl Savings {
    /// Savings with `params`, or the first value out of range.
    pub fn new(params: SavingsParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &SavingsParams {
        &self.params
    }

    /// The same savings with each of its radial weights alone, in order.
    pub fn split_weights(&self) -> Vec<Savings> {
        let each = |mu| Savings {
            params: SavingsParams {
                mu: RadialWeights::One(mu),
                ..self.params.clone()
            },
        };
        self.params.mu.values().into_iter().map(each).collect()
    }

    /// Candidate neighbours per customer on `problem`: [`SavingsParams::neighbours`] (the
    /// problem's lists where absent), lowered to [`SavingsParams::max_pairs`] over `n` but
    /// never below the problem's lists, and at most `n - 1`.
    fn candidates(&self, problem: &Problem) -> usize {
        let n = problem.instance().num_customers();
        let listed = problem.neighbours().k();
        let k = self.params.neighbours.unwrap_or(listed);
        let k = match self.params.max_pairs {
            Some(max) if n.saturating_mul(k) > max => (max / n.max(1)).max(listed).min(k),
            _ => k,
        };
        k.min(n.saturating_sub(1))
    }

    /// The routes of the savings solution of `problem` (the cheapest over the radial weights).
    pub fn routes(&self, problem: &Problem) -> Vec<Route> {
        self.routes_until(problem, &Halt::never())
    }

    /// [`Self::routes`] until `halt` is due: then the routes merged so far (every customer not
    /// yet merged alone on its route, a complete solution), the radial weights after the first
    /// left out. Pairs are gathered and merged with a look at `halt` every
    /// [`HALT_CHECK_CUSTOMERS`] customers and [`HALT_CHECK_PAIRS`] pairs.
    fn routes_until(&self, problem: &Problem, halt: &Halt) -> Vec<Route> {
        let inst = problem.instance();
        let cost = |routes: &Vec<Route>| -> f64 {
            routes.iter().map(|r| nrr_core::route_cost(inst, r)).sum()
        };
        let Some(candidates) = self.candidate_pairs(problem, halt) else {
            return Routes::singletons(inst).into_routes();
        };
        let mut best: Option<(f64, Vec<Route>)> = None;
        for mu in self.params.mu.values() {
            if best.is_some() && halt.is_due() {
                break;
            }
            let routes = self.merge_with(inst, &candidates, mu, halt);
            let c = cost(&routes);
            if best.as_ref().is_none_or(|(b, _)| c < *b) {
                best = Some((c, routes));
            }
        }
        best.map(|(_, routes)| routes).unwrap_or_default()
    }

    /// The routes of each radial weight, in order, built side by side in the rayon pool from
    /// candidate pairs gathered once: what [`SavingsStarts`] improves. Where `halt` falls due,
    /// the routes merged by then (every customer alone where it came before the merge).
    pub fn routes_per_weight(&self, problem: &Problem, halt: &Halt) -> Vec<Vec<Route>> {
        let inst = problem.instance();
        let mus = self.params.mu.values();
        match self.candidate_pairs(problem, halt) {
            Some(candidates) => mus
                .into_par_iter()
                .map(|mu| self.merge_with(inst, &candidates, mu, halt))
                .collect(),
            None => mus
                .iter()
                .map(|_| Routes::singletons(inst).into_routes())
                .collect(),
        }
    }

    /// The candidate pairs on `problem`'s lists, or on lists of [`Self::candidates`] built
    /// for them where the problem's are shorter; `None` once `halt` is due.
    fn candidate_pairs(&self, problem: &Problem, halt: &Halt) -> Option<Candidates> {
        let inst = problem.instance();
        let k = self.candidates(problem);
        if k > problem.neighbours().k() {
            let lists = NeighbourLists::build_until(inst, k, halt)?;
            Candidates::gather(inst, &lists, k, halt)
        } else {
            Candidates::gather(inst, problem.neighbours(), k, halt)
        }
    }

    /// The savings routes with radial weight `mu` over `candidates`.
    fn merge_with(
        &self,
        inst: &Instance,
        candidates: &Candidates,
        mu: f64,
        halt: &Halt,
    ) -> Vec<Route> {
        match candidates.runs(inst, self.params.lambda, mu, halt) {
            Some(runs) => pairs::merge(inst, runs, halt),
            None => Routes::singletons(inst).into_routes(),
        }
    }
}

/// Customers whose candidate pairs are gathered between two looks at the [`Halt`].
pub const HALT_CHECK_CUSTOMERS: usize = 4096;
/// Candidate pairs merged between two looks at the [`Halt`].
pub const HALT_CHECK_PAIRS: usize = 1 << 16;

impl InitialSolution for Savings {
    fn name(&self) -> &str {
        "savings"
    }

    fn initial(
        &mut self,
        problem: &Problem,
        halt: &Halt,
        _rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        Ok(Solution::new(self.routes_until(problem, halt)))
    }
}

#[cfg(test)]
mod tests {
    use super::pairs::Pair;
    use super::pairs::tests::{merge_sorted, sorted};
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{DEPOT, ExplicitMatrix, Metric, NodeId};

    #[test]
    fn two_customers_on_a_line_are_merged() {
        let coords = vec![
            Point2::new(0.0, 0.0),
            Point2::new(10.0, 0.0),
            Point2::new(11.0, 0.0),
        ];
        let inst = Instance::new("l", coords, vec![0, 1, 1], 2, Metric::Euclidean).unwrap();
        let routes = Savings::default().routes(&Problem::new(inst));
        assert_eq!(routes.len(), 1);
        assert_eq!(routes[0].len(), 2);
    }

    #[test]
    fn the_radial_weight_makes_petals() {
        // Two rays from the depot: customers 1 (10, 0) and 2 (20, 0) on one, 3 (8, 6) and
        // 4 (16, 12) on the other; two per route. Classic savings joins the far ends 2–4 across
        // the rays (saving 27.4 against 20 for 1–2); with μ = 2 each ray becomes a route (40
        // against 36.6 for the best crossing pair).
        let xy = [
            (0.0, 0.0),
            (10.0, 0.0),
            (20.0, 0.0),
            (8.0, 6.0),
            (16.0, 12.0),
        ];
        let coords = xy.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        let inst = Instance::new("p", coords, vec![0, 1, 1, 1, 1], 2, Metric::Euclidean).unwrap();
        let problem = Problem::new(inst);
        let sorted = |savings: Savings| {
            let mut routes: Vec<Vec<NodeId>> = savings
                .routes(&problem)
                .iter()
                .map(|r| {
                    let mut c = r.clone();
                    c.sort_unstable();
                    c
                })
                .collect();
            routes.sort_unstable();
            routes
        };
        assert_eq!(sorted(Savings::default()), vec![vec![1, 3], vec![2, 4]]);
        assert_eq!(
            sorted(
                Savings::new(SavingsParams {
                    mu: RadialWeights::One(2.0),
                    ..SavingsParams::default()
                })
                .unwrap()
            ),
            vec![vec![1, 2], vec![3, 4]]
        );
    }

    /// `n` customers on a jittered grid in towns of 25 (rounded distances, many ties),
    /// demands 1–3, capacity 20.
    fn towns(n: usize) -> Instance {
        let coords = std::iter::once(Point2::new(0.0, 0.0))
            .chain((0..n).map(|i| {
                let (town, k) = (i / 25, (i % 25) as f64);
                let (tx, ty) = ((town % 4) as f64 * 300.0, (town / 4) as f64 * 300.0 + 100.0);
                Point2::new(tx + (k * 7.0) % 20.0, ty + (k * 3.0) % 11.0)
            }))
            .collect();
        let demands = std::iter::once(0)
            .chain((0..n).map(|i| 1 + (i % 3) as u32))
            .collect();
        Instance::new("towns", coords, demands, 20, Metric::RoundedEuclidean).unwrap()
    }

    #[test]
    fn pairs_are_those_of_the_lists_gathered_once_and_merged_in_order() {
        for capacity in [6, 20, 60] {
            let mut inst = towns(300);
            inst = Instance::new(
                "towns",
                inst.coords().to_vec(),
                inst.demands().to_vec(),
                capacity,
                Metric::RoundedEuclidean,
            )
            .unwrap();
            let problem = Problem::new(inst);
            let savings = Savings::default();
            let lists = problem.neighbours();
            let inst = problem.instance();
            let k = savings.candidates(&problem);
            let candidates = Candidates::gather(inst, lists, k, &Halt::never()).unwrap();
            for mu in [0.0, 1.0] {
                let mut naive: Vec<Pair> = Vec::new();
                for i in inst.customers() {
                    for &j in lists.of(i) {
                        let (a, b) = (i.min(j), i.max(j));
                        let (da, db) = (inst.dist(DEPOT, a), inst.dist(DEPOT, b));
                        let s = da + db - inst.dist(a, b) + mu * (da - db).abs();
                        if s >= 0.0 {
                            naive.push(Pair { s, a, b });
                        }
                    }
                }
                naive.sort_by(|x, y| y.cmp(x));
                naive.dedup();
                let runs = || candidates.runs(inst, 1.0, mu, &Halt::never()).unwrap();
                assert_eq!(sorted(runs()), naive, "mu {mu}");
                assert!(candidates.len() < inst.num_customers() * k, "gathered once");
                // The merge over the customers' heaps takes the pairs in the sorted order.
                let merged = pairs::merge(inst, runs(), &Halt::never());
                assert_eq!(
                    merged,
                    merge_sorted(inst, &naive),
                    "mu {mu} capacity {capacity}"
                );
            }
        }
    }

    #[test]
    fn several_weights_share_their_pairs_and_give_each_its_routes() {
        let problem = Problem::new(towns(300));
        let one = |mu| {
            Savings::new(SavingsParams {
                mu: RadialWeights::One(mu),
                neighbours: Some(80),
                ..SavingsParams::default()
            })
            .unwrap()
            .routes(&problem)
        };
        let all = Savings::new(SavingsParams {
            mu: RadialWeights::Cheapest(vec![0.0, 1.0, 2.0]),
            neighbours: Some(80),
            ..SavingsParams::default()
        })
        .unwrap();
        assert_eq!(
            all.routes_per_weight(&problem, &Halt::never()),
            vec![one(0.0), one(1.0), one(2.0)]
        );
        // Halted before anything: every customer alone, once per weight.
        let due = Halt::new(
            &nrr_core::Stop::Time(std::time::Duration::ZERO),
            std::time::Instant::now(),
        );
        let halted = all.routes_per_weight(&problem, &due);
        assert_eq!(halted.len(), 3);
        assert!(halted.iter().all(|r| r.len() == 300));
    }

    #[test]
    fn longer_lists_are_built_for_the_savings_and_bounded_by_max_pairs() {
        let inst = towns(300);
        let short = Problem::new(inst.clone());
        let full = Problem::with_neighbours(inst.clone(), 299);
        let twenty = Problem::with_neighbours(inst, 20);
        let with = |neighbours, max_pairs| {
            Savings::new(SavingsParams {
                neighbours,
                max_pairs,
                ..SavingsParams::default()
            })
            .unwrap()
        };
        let all = with(Some(1000), None).routes(&short);
        assert_eq!(all, Savings::default().routes(&full));
        assert_ne!(
            all,
            Savings::default().routes(&short),
            "the 40 lists differ"
        );
        // 300 customers times 20 neighbours: the lists shrink to 20, but not below 40.
        assert_eq!(
            with(Some(1000), Some(6000)).routes(&twenty),
            Savings::default().routes(&twenty)
        );
        assert_eq!(
            with(Some(1000), Some(6000)).routes(&short),
            Savings::default().routes(&short)
        );
    }

    #[test]
    fn capacity_blocks_merges() {
        let coords = (0..=4).map(|i| Point2::new(i as f64, 1.0)).collect();
        let inst = Instance::new("c", coords, vec![0, 2, 2, 2, 2], 4, Metric::Euclidean).unwrap();
        let problem = Problem::new(inst);
        let sol = Solution::new(Savings::default().routes(&problem));
        sol.validate(problem.instance()).unwrap();
        assert_eq!(sol.num_routes(), 2);
    }

    #[test]
    fn interior_customers_are_not_merged() {
        // A chain 1-2-3 forms first; 2 then is interior and cannot take 4.
        let coords = vec![
            Point2::new(0.0, 0.0),
            Point2::new(9.0, 0.0),
            Point2::new(10.0, 0.0),
            Point2::new(11.0, 0.0),
            Point2::new(10.0, 0.5),
        ];
        let inst = Instance::new("i", coords, vec![0, 1, 1, 1, 1], 10, Metric::Euclidean).unwrap();
        let problem = Problem::new(inst);
        let sol = Solution::new(Savings::default().routes(&problem));
        sol.validate(problem.instance()).unwrap();
        assert_eq!(sol.num_routes(), 1);
        for r in sol.routes() {
            for w in r.windows(2) {
                assert!(problem.instance().dist(w[0], w[1]) < 2.0);
            }
        }
    }

    #[test]
    fn matrix_only_instances_work() {
        // 0: depot; 1 and 2 close together, 3 far on the other side.
        let m = ExplicitMatrix::from_lower_row(
            4,
            vec![10.0, 10.0, 1.0, 10.0, 20.0, 20.0], // d10 d20 d21 d30 d31 d32
        )
        .unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1, 1, 1], 5).unwrap();
        let problem = Problem::new(inst);
        let sol = Solution::new(Savings::default().routes(&problem));
        sol.validate(problem.instance()).unwrap();
        // s(1, 3) = 10 + 10 − 20 = 0: the depot lies between them, so joining 3 to the route
        // of 1 and 2 costs nothing and saves a vehicle.
        assert_eq!(sol.num_routes(), 1);
        assert_eq!(sol.cost(problem.instance()), 21.0 + 20.0);
    }

    #[test]
    fn single_customer() {
        let coords = vec![Point2::new(0.0, 0.0), Point2::new(3.0, 4.0)];
        let inst = Instance::new("one", coords, vec![0, 1], 1, Metric::Euclidean).unwrap();
        let routes = Savings::default().routes(&Problem::new(inst));
        assert_eq!(routes, vec![vec![1]]);
    }
}
