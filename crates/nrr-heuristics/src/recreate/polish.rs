//! [`LocalSearchPolish`]: the sub-solver's local search, offered on its own to improve any
//! feasible solution of a small instance (e.g. the tours a learned model constructed).

use super::local_search::LocalSearch;
use super::matrix::DistanceMatrix;
use super::plan::Plan;
use nrr_core::{Instance, Solution};

/// Local search to a local optimum: relocate, swap, 2-opt and 2-opt*, each move joining a
/// customer to one of its nearest neighbours (the same moves [`super::SisrRecreate`] ends with).
///
/// Built once per instance (dense distance matrix and neighbour lists, `O(n²)`: meant for
/// sub-instances of a few hundred customers), then applied to as many solutions as wanted.
/// Deterministic: customers are scanned in id order.
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric, Solution};
/// use nrr_heuristics::recreate::LocalSearchPolish;
///
/// // depot in the middle, two customers left, two right; the given tours criss-cross
/// let pts = [(50.0, 50.0), (0.0, 40.0), (100.0, 40.0), (0.0, 60.0), (100.0, 60.0)];
/// let inst = Instance::new(
///     "cross",
///     pts.iter().map(|&(x, y)| Point2::new(x, y)).collect(),
///     vec![0, 1, 1, 1, 1],
///     2,
///     Metric::RoundedEuclidean,
/// )?;
/// let crossed = Solution::new(vec![vec![1, 2], vec![3, 4]]);
/// let polish = LocalSearchPolish::new(&inst);
/// let (better, cost) = polish.polish(&crossed);
/// assert!(better.validate(&inst).is_ok());
/// assert_eq!(cost, better.cost(&inst));
/// assert!(cost < crossed.cost(&inst));
/// # Ok::<(), nrr_core::InstanceError>(())
/// ```
#[derive(Debug, Clone)]
pub struct LocalSearchPolish {
    matrix: DistanceMatrix,
    neighbours: Vec<Vec<u32>>,
    order: Vec<u32>,
}

impl LocalSearchPolish {
    /// Nearest neighbours per customer scanned by default (as in [`super::SisrRecreate`]).
    pub const DEFAULT_NEIGHBOURS: usize = 20;

    /// A polisher for `instance` scanning [`Self::DEFAULT_NEIGHBOURS`] neighbours per customer.
    pub fn new(instance: &Instance) -> Self {
        Self::with_neighbours(instance, Self::DEFAULT_NEIGHBOURS)
    }

    /// A polisher for `instance` scanning the `k` nearest neighbours of each customer.
    pub fn with_neighbours(instance: &Instance, k: usize) -> Self {
        let matrix = DistanceMatrix::new(instance);
        let neighbours = matrix.nearest_customers(k.max(1));
        let order = (1..=matrix.num_customers() as u32).collect();
        Self {
            matrix,
            neighbours,
            order,
        }
    }

    /// The locally optimal solution reached from `solution` (a feasible solution of the
    /// instance the polisher was built for) and its cost, recomputed from the distances;
    /// never more expensive than `solution`.
    pub fn polish(&self, solution: &Solution) -> (Solution, f64) {
        let mut plan = Plan::from_routes(&self.matrix, solution.routes());
        let before = plan.cost;
        let k = self.neighbours.first().map_or(0, Vec::len);
        let mut ls = LocalSearch::new(&self.matrix, &self.neighbours, k);
        ls.run(&mut plan, &self.order);
        plan.recompute_cost(&self.matrix);
        if plan.cost < before {
            (plan.to_solution(), plan.cost)
        } else {
            (solution.clone(), before)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::random_instance;
    use super::*;

    #[test]
    fn polished_solutions_are_feasible_and_never_worse() {
        for seed in 0..20 {
            let inst = random_instance(60, seed);
            // one customer per route in a shuffled order: feasible and bad
            let mut ids: Vec<u32> = (1..=60).collect();
            ids.rotate_left(seed as usize);
            let start = Solution::new(ids.chunks(3).map(|c| c.to_vec()).collect());
            start.validate(&inst).unwrap();
            let polish = LocalSearchPolish::new(&inst);
            let (sol, cost) = polish.polish(&start);
            sol.validate(&inst).unwrap();
            assert!((cost - sol.cost(&inst)).abs() < 1e-6);
            assert!(cost < start.cost(&inst), "seed {seed}: no improvement");
            // a local optimum stays put
            let (again, cost2) = polish.polish(&sol);
            assert_eq!(cost2, cost);
            assert_eq!(again, sol);
        }
    }
}
