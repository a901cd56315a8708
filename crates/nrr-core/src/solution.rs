//! Solutions (sets of routes), their cost and their feasibility check.

use crate::instance::{DEPOT, Instance, NodeId};
use serde::{Deserialize, Serialize};

/// One vehicle's tour: the customers it visits in order; the depot is implicit at both ends.
pub type Route = Vec<NodeId>;

/// What makes a [`Solution`] infeasible for an [`Instance`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SolutionError {
    /// A route names a node that is not a customer of the instance (the depot or an id > n).
    #[error("route {route} visits unknown customer {customer} (customers are 1..={n})")]
    UnknownCustomer {
        /// Index of the route (0-based).
        route: usize,
        /// The offending id.
        customer: NodeId,
        /// Number of customers of the instance.
        n: usize,
    },
    /// A customer is visited more than once.
    #[error("customer {customer} is visited twice (routes {first_route} and {second_route})")]
    DuplicateCustomer {
        /// The customer.
        customer: NodeId,
        /// Route of the first visit.
        first_route: usize,
        /// Route of the second visit.
        second_route: usize,
    },
    /// A customer is never visited.
    #[error("customer {customer} is not visited by any route")]
    MissingCustomer {
        /// The customer.
        customer: NodeId,
    },
    /// A route carries more than the vehicle capacity.
    #[error("route {route} carries {load}, over the capacity {capacity}")]
    OverCapacity {
        /// Index of the route.
        route: usize,
        /// Its total demand.
        load: u64,
        /// The capacity.
        capacity: u32,
    },
    /// A route visits no customer.
    #[error("route {route} is empty")]
    EmptyRoute {
        /// Index of the route.
        route: usize,
    },
}

/// A CVRP solution: a list of routes of customer ids.
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric, Solution};
///
/// let inst = Instance::new(
///     "tiny",
///     vec![Point2::new(0.0, 0.0), Point2::new(3.0, 4.0), Point2::new(-3.0, 4.0)],
///     vec![0, 2, 3],
///     5,
///     Metric::RoundedEuclidean,
/// )?;
/// let sol = Solution::new(vec![vec![1, 2]]);
/// sol.validate(&inst)?;
/// assert_eq!(sol.cost(&inst), 5.0 + 6.0 + 5.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Solution {
    routes: Vec<Route>,
}

impl Solution {
    /// Wraps the given routes (not checked; call [`Solution::validate`]).
    pub fn new(routes: Vec<Route>) -> Self {
        Self { routes }
    }

    /// The routes.
    pub fn routes(&self) -> &[Route] {
        &self.routes
    }

    /// Consumes the solution, giving back its routes.
    pub fn into_routes(self) -> Vec<Route> {
        self.routes
    }

    /// Number of routes (vehicles used).
    pub fn num_routes(&self) -> usize {
        self.routes.len()
    }

    /// Total travelled distance, recomputed from the instance.
    pub fn cost(&self, inst: &Instance) -> f64 {
        self.routes.iter().map(|r| route_cost(inst, r)).sum()
    }

    /// Checks that every customer is visited exactly once, only customers are visited, no
    /// route is empty and no route exceeds the capacity. Reports the first violation found.
    pub fn validate(&self, inst: &Instance) -> Result<(), SolutionError> {
        let n = inst.num_customers();
        let mut seen: Vec<Option<u32>> = vec![None; n + 1];
        for (ri, route) in self.routes.iter().enumerate() {
            if route.is_empty() {
                return Err(SolutionError::EmptyRoute { route: ri });
            }
            let mut load = 0u64;
            for &c in route {
                if c == DEPOT || c as usize > n {
                    return Err(SolutionError::UnknownCustomer {
                        route: ri,
                        customer: c,
                        n,
                    });
                }
                if let Some(first) = seen[c as usize] {
                    return Err(SolutionError::DuplicateCustomer {
                        customer: c,
                        first_route: first as usize,
                        second_route: ri,
                    });
                }
                seen[c as usize] = Some(ri as u32);
                load += inst.demand(c) as u64;
            }
            if load > inst.capacity() as u64 {
                return Err(SolutionError::OverCapacity {
                    route: ri,
                    load,
                    capacity: inst.capacity(),
                });
            }
        }
        if let Some(c) = (1..=n).find(|&c| seen[c].is_none()) {
            return Err(SolutionError::MissingCustomer {
                customer: c as NodeId,
            });
        }
        Ok(())
    }
}

/// Cost of one route, depot to depot.
pub fn route_cost(inst: &Instance, route: &[NodeId]) -> f64 {
    let Some((&first, &last)) = route.first().zip(route.last()) else {
        return 0.0;
    };
    let inner: f64 = route.windows(2).map(|w| inst.dist(w[0], w[1])).sum();
    inst.dist(DEPOT, first) + inner + inst.dist(last, DEPOT)
}

/// Total demand of one route.
pub fn route_load(inst: &Instance, route: &[NodeId]) -> u64 {
    route.iter().map(|&c| inst.demand(c) as u64).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Metric;
    use nalgebra::Point2;

    fn line(n: usize) -> Instance {
        let coords = (0..=n).map(|i| Point2::new(i as f64, 0.0)).collect();
        let mut demands = vec![1; n + 1];
        demands[0] = 0;
        Instance::new("line", coords, demands, 2, Metric::RoundedEuclidean).unwrap()
    }

    #[test]
    fn validate_reports_each_kind_of_error() {
        let inst = line(3);
        assert_eq!(
            Solution::new(vec![vec![1, 2], vec![3]]).validate(&inst),
            Ok(())
        );
        assert_eq!(
            Solution::new(vec![vec![1, 2], vec![2, 3]]).validate(&inst),
            Err(SolutionError::DuplicateCustomer {
                customer: 2,
                first_route: 0,
                second_route: 1
            })
        );
        assert_eq!(
            Solution::new(vec![vec![1, 2]]).validate(&inst),
            Err(SolutionError::MissingCustomer { customer: 3 })
        );
        assert!(matches!(
            Solution::new(vec![vec![1, 2, 3]]).validate(&inst),
            Err(SolutionError::OverCapacity { load: 3, .. })
        ));
        assert!(matches!(
            Solution::new(vec![vec![1, 4], vec![2, 3]]).validate(&inst),
            Err(SolutionError::UnknownCustomer { customer: 4, .. })
        ));
        assert!(matches!(
            Solution::new(vec![vec![0, 1]]).validate(&inst),
            Err(SolutionError::UnknownCustomer { customer: 0, .. })
        ));
        assert_eq!(
            Solution::new(vec![vec![1, 2], vec![], vec![3]]).validate(&inst),
            Err(SolutionError::EmptyRoute { route: 1 })
        );
    }

    #[test]
    fn cost_is_depot_to_depot() {
        let inst = line(3);
        let sol = Solution::new(vec![vec![1, 2], vec![3]]);
        assert_eq!(sol.cost(&inst), 4.0 + 6.0);
    }
}
