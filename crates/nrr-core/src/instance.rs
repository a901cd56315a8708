//! The CVRP instance: depot, customers, demands, capacity and the distance convention.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

/// Index of a node: `0` is the depot, `1..=n` are the customers.
///
/// Customer `c` is CVRPLIB node `c + 1` and customer number `c` in a CVRPLIB `.sol` file.
pub type NodeId = u32;

/// The depot's node id.
pub const DEPOT: NodeId = 0;

/// A symmetric explicit distance matrix, stored as its strict lower triangle
/// (row `i` holds the distances to nodes `0..i`), for small `EXPLICIT` instances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExplicitMatrix {
    nodes: usize,
    lower: Vec<f64>,
}

impl ExplicitMatrix {
    /// Builds the matrix for `nodes` nodes from the row-major strict lower triangle
    /// (`nodes * (nodes - 1) / 2` entries: d(1,0), d(2,0), d(2,1), d(3,0), ...).
    pub fn from_lower_row(nodes: usize, lower: Vec<f64>) -> Result<Self, InstanceError> {
        let expected = nodes * nodes.saturating_sub(1) / 2;
        if lower.len() != expected {
            return Err(InstanceError::MatrixSize {
                expected,
                found: lower.len(),
            });
        }
        if let Some(pos) = lower.iter().position(|d| !d.is_finite() || *d < 0.0) {
            return Err(InstanceError::BadDistance { index: pos });
        }
        Ok(Self { nodes, lower })
    }

    /// Number of nodes (depot included).
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// Distance between nodes `i` and `j`.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        use std::cmp::Ordering;
        match i.cmp(&j) {
            Ordering::Equal => 0.0,
            Ordering::Greater => self.lower[i * (i - 1) / 2 + j],
            Ordering::Less => self.lower[j * (j - 1) / 2 + i],
        }
    }
}

/// How the distance between two nodes is defined.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Metric {
    /// CVRPLIB `EUC_2D`: the Euclidean distance rounded to the nearest integer per edge.
    RoundedEuclidean,
    /// Exact Euclidean distance (unit-square data held in memory, e.g. a model's input).
    Euclidean,
    /// An explicit symmetric matrix (small CVRPLIB `EXPLICIT` files).
    Explicit(ExplicitMatrix),
}

/// Why an [`Instance`] could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InstanceError {
    /// The instance has no customer.
    #[error("the instance has no customers")]
    NoCustomers,
    /// Coordinates and demands disagree on the number of nodes.
    #[error("{coords} coordinates but {demands} demands (both include the depot)")]
    LengthMismatch {
        /// Number of coordinates given.
        coords: usize,
        /// Number of demands given.
        demands: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("node {node} has a non-finite coordinate")]
    NonFiniteCoordinate {
        /// Offending node.
        node: NodeId,
    },
    /// The depot has a non-zero demand.
    #[error("the depot has demand {demand}, expected 0")]
    DepotDemand {
        /// The depot's demand.
        demand: u32,
    },
    /// A customer's demand is larger than the vehicle capacity (zero is allowed: a visit that
    /// loads nothing).
    #[error("customer {node} has demand {demand}, more than the capacity {capacity}")]
    BadDemand {
        /// Offending customer.
        node: NodeId,
        /// Its demand.
        demand: u32,
        /// The vehicle capacity.
        capacity: u32,
    },
    /// The customers' demands add up to more than `u32::MAX`, the range route loads are
    /// computed in.
    #[error(
        "the customers' demands add up to {total}, more than {} (u32)",
        u32::MAX
    )]
    DemandSum {
        /// The sum of all customer demands.
        total: u64,
    },
    /// The coordinates are so far apart that a solution's cost might not be exact: with edges
    /// up to `max_edge` long and `2 · customers` edges at most, a cost could pass 2^53, beyond
    /// which `f64` sums of integers are rounded.
    #[error(
        "node {node}'s coordinates make edges up to {max_edge:.0} long: with {customers} \
         customers a solution's cost could pass 2^53, where costs stop being exact"
    )]
    CoordinateRange {
        /// The node farthest from the middle of the coordinates' bounding box.
        node: NodeId,
        /// An upper bound on the length of an edge.
        max_edge: f64,
        /// Number of customers.
        customers: usize,
    },
    /// As [`InstanceError::CoordinateRange`], for the largest entry of an explicit matrix.
    #[error(
        "explicit matrix entry {index} is {max_edge}: with {customers} customers a \
         solution's cost could pass 2^53, where costs stop being exact"
    )]
    WeightRange {
        /// Position of the largest entry in the lower triangle.
        index: usize,
        /// Its value.
        max_edge: f64,
        /// Number of customers.
        customers: usize,
    },
    /// The capacity is zero.
    #[error("the vehicle capacity must be positive")]
    ZeroCapacity,
    /// An explicit matrix has the wrong number of entries.
    #[error("explicit matrix has {found} entries, expected {expected}")]
    MatrixSize {
        /// Entries expected for the node count.
        expected: usize,
        /// Entries found.
        found: usize,
    },
    /// An explicit matrix entry is negative or not finite.
    #[error("explicit matrix entry {index} is negative or not finite")]
    BadDistance {
        /// Position in the lower triangle.
        index: usize,
    },
    /// An explicit matrix does not cover the same number of nodes as the demands.
    #[error("explicit matrix covers {matrix} nodes but there are {nodes}")]
    MatrixNodes {
        /// Nodes covered by the matrix.
        matrix: usize,
        /// Nodes with a demand.
        nodes: usize,
    },
}

/// Costs are sums of at most `2 · customers` edges (every customer on a route of its own);
/// they are exact in `f64` as long as that bound stays within 2^53.
fn check_cost_range(
    coords: &[Point2<f64>],
    metric: &Metric,
    customers: usize,
) -> Result<(), InstanceError> {
    const EXACT: f64 = 9_007_199_254_740_992.0; // 2^53
    let edges = 2.0 * customers as f64;
    if let Metric::Explicit(m) = metric {
        let largest = m
            .lower
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((index, max_edge)) = largest
            && max_edge * edges > EXACT
        {
            return Err(InstanceError::WeightRange {
                index,
                max_edge,
                customers,
            });
        }
        return Ok(());
    }
    let (mut lo, mut hi) = (
        Point2::new(f64::MAX, f64::MAX),
        Point2::new(f64::MIN, f64::MIN),
    );
    for p in coords {
        lo = Point2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    // Rounding an edge to the nearest integer adds at most 0.5.
    let max_edge = (hi.x - lo.x).hypot(hi.y - lo.y).ceil() + 1.0;
    if max_edge * edges <= EXACT {
        return Ok(());
    }
    let middle = Point2::new(lo.x / 2.0 + hi.x / 2.0, lo.y / 2.0 + hi.y / 2.0);
    let off_centre = |p: &Point2<f64>| (p.x - middle.x).abs().max((p.y - middle.y).abs());
    let node = (0..coords.len())
        .max_by(|&a, &b| off_centre(&coords[a]).total_cmp(&off_centre(&coords[b])))
        .unwrap_or(0);
    Err(InstanceError::CoordinateRange {
        node: node as NodeId,
        max_edge,
        customers,
    })
}

/// A capacitated vehicle routing problem: one depot, `n` customers with integer demands, an
/// unlimited fleet of identical vehicles of integer capacity.
///
/// Node `0` is the depot and nodes `1..=n` the customers ([`NodeId`]). Distances are computed on
/// the fly from the coordinates (no `N × N` matrix), except for [`Metric::Explicit`].
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric};
///
/// let inst = Instance::new(
///     "tiny",
///     vec![Point2::new(0.0, 0.0), Point2::new(3.0, 4.0), Point2::new(0.0, 2.4)],
///     vec![0, 2, 3],
///     5,
///     Metric::RoundedEuclidean,
/// )?;
/// assert_eq!(inst.num_customers(), 2);
/// assert_eq!(inst.dist(0, 1), 5.0);
/// assert_eq!(inst.dist(0, 2), 2.0); // 2.4 rounds to 2
/// # Ok::<(), nrr_core::InstanceError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    name: String,
    coords: Vec<Point2<f64>>,
    has_coords: bool,
    demands: Vec<u32>,
    capacity: u32,
    metric: Metric,
}

impl Instance {
    /// Builds and checks an instance. `coords[0]` and `demands[0]` belong to the depot.
    pub fn new(
        name: impl Into<String>,
        coords: Vec<Point2<f64>>,
        demands: Vec<u32>,
        capacity: u32,
        metric: Metric,
    ) -> Result<Self, InstanceError> {
        if coords.len() != demands.len() {
            return Err(InstanceError::LengthMismatch {
                coords: coords.len(),
                demands: demands.len(),
            });
        }
        Self::build(name.into(), coords, true, demands, capacity, metric)
    }

    /// Builds an instance from an explicit distance matrix only (no coordinates known).
    ///
    /// Geometric strategies (sweep, tour centres) need coordinates and refuse such instances;
    /// [`Instance::has_coordinates`] tells which case applies.
    pub fn from_matrix(
        name: impl Into<String>,
        matrix: ExplicitMatrix,
        demands: Vec<u32>,
        capacity: u32,
    ) -> Result<Self, InstanceError> {
        if matrix.nodes() != demands.len() {
            return Err(InstanceError::MatrixNodes {
                matrix: matrix.nodes(),
                nodes: demands.len(),
            });
        }
        let coords = vec![Point2::origin(); demands.len()];
        Self::build(
            name.into(),
            coords,
            false,
            demands,
            capacity,
            Metric::Explicit(matrix),
        )
    }

    fn build(
        name: String,
        coords: Vec<Point2<f64>>,
        has_coords: bool,
        demands: Vec<u32>,
        capacity: u32,
        metric: Metric,
    ) -> Result<Self, InstanceError> {
        if demands.len() < 2 {
            return Err(InstanceError::NoCustomers);
        }
        if capacity == 0 {
            return Err(InstanceError::ZeroCapacity);
        }
        if let Some(node) = coords
            .iter()
            .position(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(InstanceError::NonFiniteCoordinate {
                node: node as NodeId,
            });
        }
        if demands[0] != 0 {
            return Err(InstanceError::DepotDemand { demand: demands[0] });
        }
        for (node, &demand) in demands.iter().enumerate().skip(1) {
            if demand > capacity {
                return Err(InstanceError::BadDemand {
                    node: node as NodeId,
                    demand,
                    capacity,
                });
            }
        }
        let total: u64 = demands.iter().map(|&d| u64::from(d)).sum();
        if total > u64::from(u32::MAX) {
            return Err(InstanceError::DemandSum { total });
        }
        if let Metric::Explicit(m) = &metric
            && m.nodes() != demands.len()
        {
            return Err(InstanceError::MatrixNodes {
                matrix: m.nodes(),
                nodes: demands.len(),
            });
        }
        check_cost_range(&coords, &metric, demands.len() - 1)?;
        Ok(Self {
            name,
            coords,
            has_coords,
            demands,
            capacity,
            metric,
        })
    }

    /// The instance's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of customers `n` (the depot not counted).
    pub fn num_customers(&self) -> usize {
        self.demands.len() - 1
    }

    /// Number of nodes `n + 1` (depot included).
    pub fn num_nodes(&self) -> usize {
        self.demands.len()
    }

    /// Iterator over the customer ids `1..=n`.
    pub fn customers(&self) -> impl Iterator<Item = NodeId> + use<> {
        1..=(self.num_customers() as NodeId)
    }

    /// Whether real coordinates are known (false only for matrix-only instances).
    pub fn has_coordinates(&self) -> bool {
        self.has_coords
    }

    /// All node coordinates, depot first (all at the origin for matrix-only instances).
    pub fn coords(&self) -> &[Point2<f64>] {
        &self.coords
    }

    /// Coordinates of one node.
    #[inline]
    pub fn coord(&self, node: NodeId) -> Point2<f64> {
        self.coords[node as usize]
    }

    /// The depot's coordinates.
    pub fn depot(&self) -> Point2<f64> {
        self.coords[0]
    }

    /// All demands, depot (0) first.
    pub fn demands(&self) -> &[u32] {
        &self.demands
    }

    /// Demand of one node (0 for the depot).
    #[inline]
    pub fn demand(&self, node: NodeId) -> u32 {
        self.demands[node as usize]
    }

    /// Total demand of all customers.
    pub fn total_demand(&self) -> u64 {
        self.demands.iter().map(|&d| d as u64).sum()
    }

    /// Vehicle capacity.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// The distance convention.
    pub fn metric(&self) -> &Metric {
        &self.metric
    }

    /// Distance between two nodes under the instance's [`Metric`].
    #[inline]
    pub fn dist(&self, a: NodeId, b: NodeId) -> f64 {
        match &self.metric {
            Metric::RoundedEuclidean => {
                let (p, q) = (self.coords[a as usize], self.coords[b as usize]);
                nint((p - q).norm())
            }
            Metric::Euclidean => {
                let (p, q) = (self.coords[a as usize], self.coords[b as usize]);
                (p - q).norm()
            }
            Metric::Explicit(m) => m.get(a as usize, b as usize),
        }
    }

    /// The sub-instance made of the depot and the given customers (same capacity and metric),
    /// with node `k + 1` of the result being `customers[k]` of `self`.
    ///
    /// This is how a ruined sub-graph becomes a standalone CVRP.
    pub fn sub_instance(&self, name: impl Into<String>, customers: &[NodeId]) -> Instance {
        let nodes: Vec<usize> = std::iter::once(0)
            .chain(customers.iter().map(|&c| c as usize))
            .collect();
        let coords = nodes.iter().map(|&i| self.coords[i]).collect();
        let demands = nodes.iter().map(|&i| self.demands[i]).collect();
        let metric = match &self.metric {
            Metric::Explicit(m) => {
                let mut lower = Vec::with_capacity(nodes.len() * (nodes.len() - 1) / 2);
                for (i, &a) in nodes.iter().enumerate() {
                    lower.extend(nodes[..i].iter().map(|&b| m.get(a, b)));
                }
                Metric::Explicit(ExplicitMatrix {
                    nodes: nodes.len(),
                    lower,
                })
            }
            other => other.clone(),
        };
        Instance {
            name: name.into(),
            coords,
            has_coords: self.has_coords,
            demands,
            capacity: self.capacity,
            metric,
        }
    }
}

/// TSPLIB's `nint(x) = (int)(x + 0.5)` of a non-negative distance, which is what `f64::round`
/// gives for it, as a conversion the compiler inlines where `round` is a library call (x86-64
/// without SSE4.1: 3–8 % of a large run's profile). Exact because [`Instance::new`] bounds the
/// coordinates, so every distance is far below `i64::MAX`. The sum `x + 0.5` is exact except
/// just below 0.5 (0.49999999999999994 + 0.5 rounds to 1), hence the first case.
#[inline]
fn nint(x: f64) -> f64 {
    if x < 0.5 {
        0.0
    } else {
        (x + 0.5) as i64 as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point2<f64>> {
        v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    #[test]
    fn rounded_distance_follows_cvrplib() {
        let inst = Instance::new(
            "t",
            pts(&[(0.0, 0.0), (1.5, 0.0), (2.49, 0.0)]),
            vec![0, 1, 1],
            2,
            Metric::RoundedEuclidean,
        )
        .unwrap();
        assert_eq!(inst.dist(0, 1), 2.0); // 1.5 rounds half up
        assert_eq!(inst.dist(0, 2), 2.0);
        assert_eq!(inst.dist(2, 2), 0.0);
    }

    #[test]
    fn rejects_bad_instances() {
        let c = pts(&[(0.0, 0.0), (1.0, 0.0)]);
        let e = Instance::new("t", c.clone(), vec![0, 3], 2, Metric::Euclidean);
        assert!(matches!(e, Err(InstanceError::BadDemand { node: 1, .. })));
        // A zero demand is a visit that loads nothing.
        let zero = Instance::new("t", c.clone(), vec![0, 0], 2, Metric::Euclidean).unwrap();
        assert_eq!(zero.total_demand(), 0);
        let e = Instance::new("t", c.clone(), vec![1, 1], 2, Metric::Euclidean);
        assert!(matches!(e, Err(InstanceError::DepotDemand { .. })));
        let e = Instance::new("t", pts(&[(0.0, 0.0)]), vec![0], 2, Metric::Euclidean);
        assert!(matches!(e, Err(InstanceError::NoCustomers)));
        let e = Instance::new(
            "t",
            pts(&[(0.0, 0.0), (f64::NAN, 0.0)]),
            vec![0, 1],
            2,
            Metric::Euclidean,
        );
        assert!(matches!(
            e,
            Err(InstanceError::NonFiniteCoordinate { node: 1 })
        ));
    }

    #[test]
    fn demand_sums_past_u32_are_refused() {
        let c = pts(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)]);
        let max = u32::MAX;
        let at_limit = Instance::new("t", c.clone(), vec![0, max - 1, 1], max, Metric::Euclidean);
        assert_eq!(at_limit.unwrap().total_demand(), u64::from(max));
        let over = Instance::new("t", c, vec![0, max, 1], max, Metric::Euclidean);
        assert_eq!(
            over.unwrap_err(),
            InstanceError::DemandSum {
                total: u64::from(max) + 1
            }
        );
    }

    #[test]
    fn costs_that_could_pass_2_pow_53_are_refused() {
        // Coordinates up to 1e9 are fine for any realistic size (1e6 customers here).
        let big = pts(&[(-1e9, -1e9), (1e9, 1e9), (0.0, 1e9)]);
        let demands = |n: usize| (0..=n).map(|i| u32::from(i > 0)).collect::<Vec<_>>();
        let many: Vec<Point2<f64>> = (0..=1_000_000).map(|i| big[i % 3]).collect();
        Instance::new("ok", many, demands(1_000_000), 9, Metric::RoundedEuclidean).unwrap();
        let huge = pts(&[(0.0, 0.0), (1e16, 0.0), (3.0, 4.0)]);
        let e = Instance::new("far", huge, demands(2), 9, Metric::RoundedEuclidean).unwrap_err();
        assert!(matches!(
            e,
            InstanceError::CoordinateRange {
                node: 1,
                customers: 2,
                ..
            }
        ));
        assert!(e.to_string().contains("node 1"), "{e}");
        let m = ExplicitMatrix::from_lower_row(3, vec![1.0, 3e15, 2.0]).unwrap();
        let e = Instance::from_matrix("m", m, vec![0, 1, 1], 2).unwrap_err();
        assert!(matches!(e, InstanceError::WeightRange { index: 1, .. }));
    }

    #[test]
    fn nint_is_round_on_distances() {
        // Halves, their neighbours one step away, and the norms of integer offsets.
        for k in 0..100_000u32 {
            let half = f64::from(k) + 0.5;
            for x in [half, half.next_down(), half.next_up(), f64::from(k)] {
                assert_eq!(nint(x), x.round(), "{x}");
            }
            let norm = f64::from(k).hypot(f64::from(k % 977));
            assert_eq!(nint(norm), norm.round(), "{norm}");
        }
        assert_eq!(nint(4.0e15 + 0.5), (4.0e15f64 + 0.5).round());
    }

    #[test]
    fn explicit_matrix_and_sub_instance() {
        // d(1,0)=3, d(2,0)=4, d(2,1)=5
        let m = ExplicitMatrix::from_lower_row(3, vec![3.0, 4.0, 5.0]).unwrap();
        let inst = Instance::from_matrix("m", m, vec![0, 1, 1], 2).unwrap();
        assert_eq!(inst.dist(1, 2), 5.0);
        assert_eq!(inst.dist(0, 2), 4.0);
        let sub = inst.sub_instance("s", &[2]);
        assert_eq!(sub.num_customers(), 1);
        assert_eq!(sub.dist(0, 1), 4.0);
    }
}
