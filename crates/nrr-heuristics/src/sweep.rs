//! The sweep initial solution (Gillett & Miller 1974).

use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{
    DEPOT, Halt, InitialSolution, Instance, NodeId, Problem, Route, Solution, SolverRng,
    StrategyError, route_cost,
};
use serde::{Deserialize, Serialize};

/// Which way the beam turns around the depot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepDirection {
    /// Counter-clockwise (increasing polar angle).
    Forward,
    /// Clockwise (decreasing polar angle).
    Backward,
    /// Both; the cheaper solution is kept (the reference's `direction="both"`).
    Both,
}

/// The sweep initial solution: customers sorted by polar angle around the depot, cut into a
/// new route whenever the next customer would exceed the capacity.
///
/// Each route is then improved by 2-opt (the reference sweep routes every cluster with a TSP
/// local search; routes longer than [`Sweep::TWO_OPT_MAX_LEN`] keep their sweep order), unless
/// disabled with [`SweepParams::two_opt`].
///
/// **Rotating start.** The first call starts the beam at the customer of smallest angle (as
/// the reference's initial solution). Every later call starts at another customer: call `c`
/// starts at position `⌊frac(c · φ⁻¹) · n⌋` of the angular order (golden-ratio stride), so that
/// restarts "from a fresh solution" get new, well spread sweeps, like the reference's restarts
/// with a rotating seed node. The random number generator is not used.
///
/// Needs coordinates: matrix-only instances get a [`StrategyError`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sweep {
    params: SweepParams,
    calls: u64,
}

/// Parameters of [`Sweep`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SweepParams {
    /// The direction of the beam (default [`SweepDirection::Both`]).
    pub direction: SweepDirection,
    /// Whether each route is improved by 2-opt, up to [`Sweep::TWO_OPT_MAX_LEN`] customers
    /// (default `true`).
    pub two_opt: bool,
}

impl Default for SweepParams {
    fn default() -> Self {
        Self {
            direction: SweepDirection::Both,
            two_opt: true,
        }
    }
}

impl Params for SweepParams {
    fn check(&self, _: &mut Check) -> Result<(), ParamError> {
        Ok(())
    }
}

impl Sweep {
    /// Routes longer than this keep their sweep order (2-opt there costs `O(len²)` per pass).
    pub const TWO_OPT_MAX_LEN: usize = 1000;

    /// The sweep with `params` (every value is in range), first start at the smallest angle.
    pub fn new(params: SweepParams) -> Self {
        Self { params, calls: 0 }
    }

    /// Its parameters.
    pub fn params(&self) -> &SweepParams {
        &self.params
    }

    /// The sweep solution starting at position `start` of the angular order (taken modulo
    /// `n`), independent of the call counter.
    pub fn routes_from(&self, inst: &Instance, start: usize) -> Result<Vec<Route>, StrategyError> {
        if !inst.has_coordinates() {
            return Err(format!(
                "sweep needs node coordinates, but instance `{}` only has a distance matrix",
                inst.name()
            )
            .into());
        }
        let order = angular_order(inst);
        let start = start % order.len();
        let forward = || order[start..].iter().chain(&order[..start]).copied();
        let candidates: Vec<Vec<Route>> = match self.params.direction {
            SweepDirection::Forward => vec![self.cut(inst, forward())],
            SweepDirection::Backward => vec![self.cut(inst, backward(&order, start))],
            SweepDirection::Both => vec![
                self.cut(inst, forward()),
                self.cut(inst, backward(&order, start)),
            ],
        };
        let cost = |routes: &Vec<Route>| routes.iter().map(|r| route_cost(inst, r)).sum::<f64>();
        Ok(candidates
            .into_iter()
            .min_by(|a, b| cost(a).total_cmp(&cost(b)))
            .expect("at least one direction"))
    }

    /// Cuts a customer sequence into capacity-feasible routes (and 2-opts them).
    fn cut(&self, inst: &Instance, seq: impl Iterator<Item = NodeId>) -> Vec<Route> {
        let capacity = inst.capacity() as u64;
        let mut routes = Vec::new();
        let mut current: Route = Vec::new();
        let mut load = 0u64;
        for c in seq {
            let d = inst.demand(c) as u64;
            if load + d > capacity && !current.is_empty() {
                routes.push(std::mem::take(&mut current));
                load = 0;
            }
            current.push(c);
            load += d;
        }
        if !current.is_empty() {
            routes.push(current);
        }
        if self.params.two_opt {
            for r in &mut routes {
                if r.len() <= Self::TWO_OPT_MAX_LEN {
                    two_opt(inst, r);
                }
            }
        }
        routes
    }
}

/// The customer sequence turning clockwise from `start` (the start customer first).
fn backward(order: &[NodeId], start: usize) -> impl Iterator<Item = NodeId> + '_ {
    order[..=start]
        .iter()
        .rev()
        .chain(order[start + 1..].iter().rev())
        .copied()
}

/// Customers sorted by polar angle around the depot in `(−π, π]` (ties by id).
fn angular_order(inst: &Instance) -> Vec<NodeId> {
    let depot = inst.depot();
    let mut keyed: Vec<(f64, NodeId)> = inst
        .customers()
        .map(|c| {
            let v = inst.coord(c) - depot;
            (v.y.atan2(v.x), c)
        })
        .collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    keyed.into_iter().map(|(_, c)| c).collect()
}

/// First-improvement 2-opt on one depot-to-depot route, in place.
pub(crate) fn two_opt(inst: &Instance, route: &mut [NodeId]) {
    let m = route.len();
    if m < 3 {
        return;
    }
    let node = |r: &[NodeId], i: usize| {
        if i == 0 || i == m + 1 {
            DEPOT
        } else {
            r[i - 1]
        }
    };
    const MAX_PASSES: usize = 50;
    for _ in 0..MAX_PASSES {
        let mut improved = false;
        // Edges (i, i+1) and (j, j+1) over positions 0..=m+1 of [0, route.., 0].
        for i in 0..m - 1 {
            for j in i + 2..=m {
                let (a, b) = (node(route, i), node(route, i + 1));
                let (c, d) = (node(route, j), node(route, j + 1));
                let delta = inst.dist(a, c) + inst.dist(b, d) - inst.dist(a, b) - inst.dist(c, d);
                if delta < -1e-9 {
                    route[i..j].reverse();
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
}

impl InitialSolution for Sweep {
    fn name(&self) -> &str {
        "sweep"
    }

    fn initial(
        &mut self,
        problem: &Problem,
        _halt: &Halt,
        _rng: &mut SolverRng,
    ) -> Result<Solution, StrategyError> {
        let n = problem.instance().num_customers();
        const INV_PHI: f64 = 0.618_033_988_749_894_8;
        let start = ((self.calls as f64 * INV_PHI).fract() * n as f64) as usize;
        let routes = self.routes_from(problem.instance(), start)?;
        self.calls += 1;
        Ok(Solution::new(routes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::{ExplicitMatrix, Metric};
    use rand::SeedableRng;

    fn circle(n: usize, capacity: u32) -> Instance {
        let mut coords = vec![Point2::new(0.0, 0.0)];
        coords.extend((0..n).map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            Point2::new(100.0 * a.cos(), 100.0 * a.sin())
        }));
        let mut demands = vec![1; n + 1];
        demands[0] = 0;
        Instance::new("circle", coords, demands, capacity, Metric::Euclidean).unwrap()
    }

    #[test]
    fn routes_are_angular_sectors() {
        let inst = circle(12, 3);
        let sweep = Sweep::new(SweepParams {
            direction: SweepDirection::Forward,
            ..SweepParams::default()
        });
        let routes = sweep.routes_from(&inst, 0).unwrap();
        assert_eq!(routes.len(), 4);
        let sol = Solution::new(routes.clone());
        sol.validate(&inst).unwrap();
        for r in &routes {
            let mut ids = r.clone();
            ids.sort_unstable();
            // Consecutive customers on the circle (ids follow the angle, wrapping at -π).
            let spread = ids[ids.len() - 1] - ids[0];
            assert!(spread == 2 || spread > 6, "{ids:?}");
        }
    }

    #[test]
    fn restarts_rotate_the_start() {
        let problem = Problem::new(circle(30, 4));
        let mut sweep = Sweep::new(SweepParams {
            direction: SweepDirection::Forward,
            ..SweepParams::default()
        });
        let mut rng = SolverRng::seed_from_u64(0);
        let a = sweep
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        let b = sweep
            .initial(&problem, &nrr_core::Halt::never(), &mut rng)
            .unwrap();
        a.validate(problem.instance()).unwrap();
        b.validate(problem.instance()).unwrap();
        assert_ne!(a, b);
    }

    #[test]
    fn two_opt_untangles() {
        let coords = vec![
            Point2::new(0.0, 0.0),
            Point2::new(0.0, 10.0),
            Point2::new(10.0, 0.0),
            Point2::new(10.0, 10.0),
        ];
        let inst = Instance::new("sq", coords, vec![0, 1, 1, 1], 3, Metric::Euclidean).unwrap();
        let mut r = vec![1, 2, 3];
        two_opt(&inst, &mut r);
        assert!((route_cost(&inst, &r) - 40.0).abs() < 1e-9, "{r:?}");
    }

    #[test]
    fn matrix_only_is_refused() {
        let m = ExplicitMatrix::from_lower_row(2, vec![1.0]).unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1], 1).unwrap();
        let err = Sweep::default()
            .initial(
                &Problem::new(inst),
                &nrr_core::Halt::never(),
                &mut SolverRng::seed_from_u64(0),
            )
            .unwrap_err();
        assert!(err.to_string().contains("coordinates"));
    }
}
