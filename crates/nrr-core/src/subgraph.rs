//! Sub-graphs (groups of whole tours) and the standalone sub-instances made by ruining them.

use crate::instance::{Instance, NodeId};
use crate::solution::{Route, Solution, SolutionError};
use crate::state::{Problem, TourId, WorkingSolution};
use std::time::Duration;

/// A sub-graph (SG): a set of whole tours of the current solution.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct SubGraph {
    tours: Vec<TourId>,
    num_customers: usize,
    key: u64,
}

impl SubGraph {
    /// Groups the given tours (sorted, duplicates removed) of `state` into a sub-graph.
    pub fn new(state: &WorkingSolution, mut tours: Vec<TourId>) -> Self {
        tours.sort_unstable();
        tours.dedup();
        let num_customers = tours.iter().map(|&t| state.tour(t).len()).sum();
        let key = tours
            .iter()
            .fold(0u64, |k, &t| k.wrapping_add(state.tour(t).key()));
        Self {
            tours,
            num_customers,
            key,
        }
    }

    /// The tours, in increasing id order.
    pub fn tours(&self) -> &[TourId] {
        &self.tours
    }

    /// Number of customers in the sub-graph.
    pub fn num_customers(&self) -> usize {
        self.num_customers
    }

    /// Its cost in `state` (the sum of its tours' costs; `state` must be the solution it was
    /// cut from).
    pub fn cost(&self, state: &WorkingSolution) -> f64 {
        self.tours.iter().map(|&t| state.tour(t).cost()).sum()
    }

    /// A key identifying this set of tour sequences across iterations (tour ids change, keys
    /// do not): used for score caching and the tabu list.
    pub fn key(&self) -> u64 {
        self.key
    }

    /// Whether the two sub-graphs share a tour.
    pub fn overlaps(&self, other: &SubGraph) -> bool {
        let (mut i, mut j) = (0, 0);
        while i < self.tours.len() && j < other.tours.len() {
            match self.tours[i].cmp(&other.tours[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => return true,
            }
        }
        false
    }
}

/// A ruined sub-graph as a standalone CVRP: the depot plus the SG's customers, same capacity
/// and metric, with the mapping back to the global ids and the tours it currently has.
#[derive(Debug, Clone)]
pub struct SubProblem {
    instance: Instance,
    global_ids: Vec<NodeId>,
    current: Solution,
    current_cost: f64,
    progress: f64,
    time_budget: Option<Duration>,
    instance_customers: usize,
}

impl SubProblem {
    /// Ruins `subgraph` of `state`: node `k + 1` of the sub-instance is the `k`-th customer of
    /// the SG's tours (tour by tour, in visiting order). `O(SG size)`.
    pub fn new(problem: &Problem, state: &WorkingSolution, subgraph: &SubGraph) -> Self {
        let mut global_ids = Vec::with_capacity(subgraph.num_customers());
        let mut routes = Vec::with_capacity(subgraph.tours().len());
        let mut current_cost = 0.0;
        for &t in subgraph.tours() {
            let tour = state.tour(t);
            let start = global_ids.len() as NodeId + 1;
            global_ids.extend_from_slice(tour.customers());
            routes.push((start..start + tour.len() as NodeId).collect());
            current_cost += tour.cost();
        }
        let instance = problem
            .instance()
            .sub_instance(format!("{}-sg", problem.instance().name()), &global_ids);
        Self {
            instance,
            global_ids,
            current: Solution::new(routes),
            current_cost,
            progress: 0.0,
            time_budget: None,
            instance_customers: problem.instance().num_customers(),
        }
    }

    /// The same sub-problem, marked as cut when `progress` (clamped into [0, 1]) of the run's
    /// budget was used; the engine marks every sub-problem it hands to the recreate.
    pub fn with_progress(mut self, progress: f64) -> Self {
        self.progress = if progress.is_nan() {
            0.0
        } else {
            progress.clamp(0.0, 1.0)
        };
        self
    }

    /// Share of the run's budget used when this sub-problem was cut (0 at the start, and for a
    /// sub-problem made outside an engine run): lets a recreate adapt to the time left, e.g.
    /// cool an annealing schedule over the whole run.
    pub fn progress(&self) -> f64 {
        self.progress
    }

    /// The same sub-problem, marked as cut in a run with this wall-time budget (`None`: a run
    /// whose budget is not time, see [`Stop::time_budget`](crate::Stop::time_budget)); the
    /// engine marks every sub-problem it hands to the recreate.
    pub fn with_time_budget(mut self, budget: Option<Duration>) -> Self {
        self.time_budget = budget;
        self
    }

    /// The wall-time budget of the run this sub-problem was cut in: its time limit when it has
    /// no iteration limit; `None` for a run with an iteration limit (which stays reproducible
    /// whatever time limit stands beside it), a run without limits, and a sub-problem made
    /// outside an engine run. Lets a recreate search deeper when the run is long.
    pub fn time_budget(&self) -> Option<Duration> {
        self.time_budget
    }

    /// Customers of the whole instance this sub-problem was cut from (with
    /// [`Self::time_budget`], the time the run has per customer).
    pub fn instance_customers(&self) -> usize {
        self.instance_customers
    }

    /// The sub-instance (node 0 is the depot).
    pub fn instance(&self) -> &Instance {
        &self.instance
    }

    /// The global node id of each sub-instance customer (`global_ids()[k]` is node `k + 1`).
    pub fn global_ids(&self) -> &[NodeId] {
        &self.global_ids
    }

    /// The tours the SG had before it was ruined, in sub-instance ids: a warm start for
    /// improvement heuristics; construction methods ignore it.
    pub fn current(&self) -> &Solution {
        &self.current
    }

    /// Cost of [`SubProblem::current`].
    pub fn current_cost(&self) -> f64 {
        self.current_cost
    }

    /// Checks a recreated sub-solution and maps it to global ids.
    pub fn lift(&self, solution: &Solution) -> Result<Vec<Route>, SolutionError> {
        solution.validate(&self.instance)?;
        Ok(solution
            .routes()
            .iter()
            .map(|r| r.iter().map(|&c| self.global_ids[c as usize - 1]).collect())
            .collect())
    }
}
