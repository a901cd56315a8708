//! [`GranularSearch`]: the local search of the sub-solver run on a whole instance, restricted to
//! each customer's nearest neighbours and driven by a work queue, so that it scales to any `n`;
//! and [`Improved`], an initial solution followed by it.

use crate::recreate::{InstanceDistances, LocalSearch, Plan};
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    Halt, InitialSolution, Instance, Metric, NodeId, Problem, Solution, SolverRng, StrategyError,
};
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// Granular local search over a whole instance: relocate, swap, 2-opt and 2-opt*, each move
/// joining a customer to one of its `k` nearest neighbours (the lists of [`Problem`]), with
/// distances computed on the fly (no matrix: memory `O(n · k)`).
///
/// The customers are queued in random order; a customer is scanned against its neighbours and
/// every applied move queues the customers next to the edges it changed again, so the work is
/// proportional to the moves made, not to passes over `n` customers. Deterministic given the
/// rng; never returns a costlier solution than it was given. From 10,000 customers with
/// coordinates the search works on them renumbered along a Hilbert curve (fast_hilbert), so
/// that near customers sit near each other in memory: the same moves (unit test), but on a
/// generated 1,000,000-customer instance, numbered in no spatial order like CVRPLIB's and
/// FILO2's files, `nrr-heuristic`'s start took 89 s instead of 134 (two threads).
///
/// ```
/// use nrr_core::{Halt, Problem, SolverRng};
/// use nrr_heuristics::{GranularSearch, Sweep};
/// use nrr_core::InitialSolution;
/// use rand::SeedableRng;
///
/// let inst = nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap();
/// let problem = Problem::new(inst);
/// let mut rng = SolverRng::seed_from_u64(1);
/// let start = Sweep::default().initial(&problem, &Halt::never(), &mut rng).unwrap();
/// let better = GranularSearch::default().improve(&problem, &start, &Halt::never(), &mut rng);
/// better.validate(problem.instance()).unwrap();
/// assert!(better.cost(problem.instance()) < start.cost(problem.instance()));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct GranularSearch {
    params: GranularParams,
}

/// Parameters of [`GranularSearch`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GranularParams {
    /// Nearest neighbours per customer that moves are tried with, at least 1 (default 20, as
    /// the sub-solver's local search; capped by the lists of the [`Problem`]).
    pub neighbours: usize,
}

impl Default for GranularParams {
    fn default() -> Self {
        Self { neighbours: 20 }
    }
}

impl Params for GranularParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        c.at_least("neighbours", self.neighbours as u64, 1)
    }
}

impl GranularSearch {
    /// The local search with `params`, or the first value out of range.
    pub fn new(params: GranularParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// Its parameters.
    pub fn params(&self) -> &GranularParams {
        &self.params
    }

    /// The neighbour lists in the local search's layout (row `c - 1` for customer `c`), in
    /// the ids of `renumbering` where there is one.
    fn lists(&self, problem: &Problem, renumbering: Option<&Renumbering>) -> Vec<Vec<u32>> {
        let nb = problem.neighbours();
        let k = self.params.neighbours.min(nb.k());
        let n = problem.instance().num_customers() as NodeId;
        match renumbering {
            None => (1..=n).map(|c| nb.of(c)[..k].to_vec()).collect(),
            Some(r) => (1..=n)
                .map(|c| {
                    let old = r.old_id[c as usize];
                    nb.of(old)[..k]
                        .iter()
                        .map(|&x| r.new_id[x as usize])
                        .collect()
                })
                .collect(),
        }
    }

    /// A locally optimal solution reached from `solution` (a feasible solution of `problem`),
    /// never costlier than it; where `halt` falls due first, the solution reached by then (the
    /// search looks at it every few hundred customers).
    pub fn improve(
        &self,
        problem: &Problem,
        solution: &Solution,
        halt: &Halt,
        rng: &mut SolverRng,
    ) -> Solution {
        if halt.is_due() {
            return solution.clone();
        }
        // The search runs on the customers renumbered along a Hilbert curve, so that
        // neighbours sit near each other in memory; its moves are the same.
        let curve = Renumbering::along_hilbert_curve(problem.instance());
        self.improve_numbered(problem, solution, halt, rng, curve)
    }

    /// [`Self::improve`] on the customers renumbered by `curve` where there is one.
    fn improve_numbered(
        &self,
        problem: &Problem,
        solution: &Solution,
        halt: &Halt,
        rng: &mut SolverRng,
        curve: Option<Renumbering>,
    ) -> Solution {
        let inst = problem.instance();
        let mut order: Vec<u32> = (1..=inst.num_customers() as u32).collect();
        order.shuffle(rng);
        let local = curve.as_ref().map(|c| c.instance(inst));
        let d = InstanceDistances::new(local.as_ref().unwrap_or(inst));
        let lists = self.lists(problem, curve.as_ref());
        // Customer ids into the search's numbering and back.
        let ids = |c: &[NodeId], back: bool| -> Vec<NodeId> {
            match &curve {
                Some(r) => {
                    let by = if back { &r.old_id } else { &r.new_id };
                    c.iter().map(|&x| by[x as usize]).collect()
                }
                None => c.to_vec(),
            }
        };
        let routes: Vec<Vec<NodeId>> = solution.routes().iter().map(|r| ids(r, false)).collect();
        let mut plan = Plan::from_routes(&d, &routes);
        let before = plan.cost;
        let order = ids(&order, false);
        let mut ls = LocalSearch::new(&d, &lists, self.params.neighbours);
        // A queue round ends when no queued customer had a move left; moves that a load
        // change elsewhere made feasible are found by the next round over everybody.
        while !halt.is_due() && ls.run_queue(&mut plan, &order, halt) > 0 {}
        if plan.cost >= before {
            return solution.clone();
        }
        let found = plan.to_solution();
        Solution::new(found.routes().iter().map(|r| ids(r, true)).collect())
    }
}

/// Customers renumbered so that ids close in number are close in the plane (along a Hilbert
/// curve over the coordinates): `new_id[c]` of customer `c`, `old_id[k]` of new id `k`
/// (the depot stays 0).
struct Renumbering {
    new_id: Vec<u32>,
    old_id: Vec<u32>,
}

impl Renumbering {
    /// Instances from `RENUMBER_FROM` customers whose distances come from coordinates (a
    /// matrix would have to be copied in the new order, and a small instance fits in the cache
    /// as it is).
    fn along_hilbert_curve(inst: &Instance) -> Option<Self> {
        let planar = inst.has_coordinates() && !matches!(inst.metric(), Metric::Explicit(_));
        (planar && inst.num_customers() >= RENUMBER_FROM).then(|| Self::hilbert(inst))
    }

    /// The renumbering of `inst`'s customers (with coordinates) along a Hilbert curve.
    fn hilbert(inst: &Instance) -> Self {
        let n = inst.num_customers();
        let coords = inst.coords();
        let (mut lo, mut hi) = (coords[1], coords[1]);
        for p in &coords[1..] {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let span = (hi - lo).max().max(f64::MIN_POSITIVE);
        let cell = |v: f64, l: f64| (((v - l) / span) * CURVE_CELLS) as u32;
        let mut old_id: Vec<u32> = (0..=n as u32).collect();
        old_id[1..].sort_by_cached_key(|&c| {
            let p = coords[c as usize];
            (
                fast_hilbert::xy2h(cell(p.x, lo.x), cell(p.y, lo.y), CURVE_ORDER),
                c,
            )
        });
        let mut new_id = vec![0; n + 1];
        for (k, &c) in old_id.iter().enumerate() {
            new_id[c as usize] = k as u32;
        }
        Self { new_id, old_id }
    }

    /// `inst` with its customers in the new order.
    fn instance(&self, inst: &Instance) -> Instance {
        inst.sub_instance(inst.name(), &self.old_id[1..])
    }
}

/// Customers from which [`GranularSearch`] renumbers them along a Hilbert curve: on a
/// generated 1,000,000-customer instance, numbered in no spatial order (as CVRPLIB's Belgium
/// and FILO2's Italy files are), the search waited on memory.
const RENUMBER_FROM: usize = 10_000;
/// Bits per axis of the Hilbert curve's grid.
const CURVE_ORDER: u8 = 16;
/// Cells per axis of the Hilbert curve's grid (just under `2^CURVE_ORDER`).
const CURVE_CELLS: f64 = 65_535.0;

/// An initial solution improved by [`GranularSearch`] before the search starts (named
/// `"<init>+ls"`).
///
/// ```
/// use nrr_heuristics::{Improved, Savings};
/// use nrr_core::InitialSolution;
/// assert_eq!(Improved::new(Savings::default()).name(), "savings+ls");
/// ```
#[derive(Debug, Clone)]
pub struct Improved<I> {
    init: I,
    search: GranularSearch,
    name: String,
}

impl<I: InitialSolution> Improved<I> {
    /// `init` followed by the default [`GranularSearch`].
    pub fn new(init: I) -> Self {
        let name = format!("{}+ls", init.name());
        Self {
            init,
            search: GranularSearch::default(),
            name,
        }
    }

    /// Uses this local search instead of the default one.
    pub fn with_search(mut self, search: GranularSearch) -> Self {
        self.search = search;
        self
    }
}

impl<I: InitialSolution> InitialSolution for Improved<I> {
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
        // An infeasible start is left for the engine to report under the init's name.
        if start.validate(problem.instance()).is_err() {
            return Ok(start);
        }
        Ok(self.search.improve(problem, &start, halt, rng))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Savings;
    use rand::SeedableRng;

    #[test]
    fn improves_savings_and_is_reproducible() {
        let inst = nrr_data::read_vrp("../../data/X-n101-k25.vrp".as_ref()).unwrap();
        let problem = Problem::new(inst);
        let mut rng = SolverRng::seed_from_u64(3);
        let start = Savings::default()
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        let a = GranularSearch::default().improve(
            &problem,
            &start,
            &Halt::never(),
            &mut SolverRng::seed_from_u64(7),
        );
        let b = GranularSearch::default().improve(
            &problem,
            &start,
            &Halt::never(),
            &mut SolverRng::seed_from_u64(7),
        );
        assert_eq!(a, b);
        a.validate(problem.instance()).unwrap();
        let inst = problem.instance();
        assert!(a.cost(inst) <= start.cost(inst));
        // Its result is a local optimum: running it again changes nothing.
        let again = GranularSearch::default().improve(&problem, &a, &Halt::never(), &mut rng);
        assert_eq!(again, a);
    }

    #[test]
    fn renumbering_along_the_curve_changes_no_move() {
        // 2,400 customers in random order: towns of 40 on a 10 × 6 grid.
        let mut rng = SolverRng::seed_from_u64(5);
        let mut coords = vec![nalgebra::Point2::new(0.0, 0.0)];
        let mut towns: Vec<usize> = (0..2_400).map(|i| i / 40).collect();
        towns.shuffle(&mut rng);
        for (k, t) in towns.into_iter().enumerate() {
            let (x, y) = ((t % 10) as f64 * 500.0, (t / 10) as f64 * 500.0);
            coords.push(nalgebra::Point2::new(
                x + (k * 37 % 97) as f64,
                y + (k * 53 % 89) as f64,
            ));
        }
        let demands = std::iter::once(0)
            .chain((0..2_400).map(|i| 1 + i % 5))
            .collect();
        let inst = Instance::new(
            "grid",
            coords,
            demands,
            60,
            nrr_core::Metric::RoundedEuclidean,
        )
        .unwrap();
        let problem = Problem::new(inst);
        let start = Savings::default()
            .initial(&problem, &Halt::never(), &mut rng)
            .unwrap();
        let search = GranularSearch::default();
        assert!(Renumbering::along_hilbert_curve(problem.instance()).is_none());
        let curve = Some(Renumbering::hilbert(problem.instance()));
        let (mut r1, mut r2) = (SolverRng::seed_from_u64(9), SolverRng::seed_from_u64(9));
        let plain = search.improve_numbered(&problem, &start, &Halt::never(), &mut r1, None);
        let renumbered = search.improve_numbered(&problem, &start, &Halt::never(), &mut r2, curve);
        renumbered.validate(problem.instance()).unwrap();
        assert!(plain.cost(problem.instance()) < start.cost(problem.instance()));
        assert_eq!(renumbered, plain);
        assert_eq!(r1, r2);
    }
}
