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
    /// A customer's demand is zero or larger than the vehicle capacity.
    #[error("customer {node} has demand {demand}, outside 1..={capacity}")]
    BadDemand {
        /// Offending customer.
        node: NodeId,
        /// Its demand.
        demand: u32,
        /// The vehicle capacity.
        capacity: u32,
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
            if demand == 0 || demand > capacity {
                return Err(InstanceError::BadDemand {
                    node: node as NodeId,
                    demand,
                    capacity,
                });
            }
        }
        if let Metric::Explicit(m) = &metric
            && m.nodes() != demands.len()
        {
            return Err(InstanceError::MatrixNodes {
                matrix: m.nodes(),
                nodes: demands.len(),
            });
        }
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
                (p - q).norm().round()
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
