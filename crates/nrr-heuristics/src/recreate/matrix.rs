//! A dense distance matrix of a (small) sub-instance, with its demands and nearest neighbours.

use nrr_core::Instance;

/// The full `(n + 1) × (n + 1)` distance matrix of an instance, with its demands and capacity.
///
/// Meant for sub-instances of a few hundred nodes, where looking distances up beats computing
/// them on the fly. Entries are exactly [`Instance::dist`] (rounded per edge for
/// `RoundedEuclidean`), so costs summed from the matrix match [`nrr_core::Solution::cost`].
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric};
/// use nrr_heuristics::recreate::DistanceMatrix;
///
/// let inst = Instance::new(
///     "tiny",
///     vec![Point2::new(0.0, 0.0), Point2::new(3.0, 4.0), Point2::new(0.0, 2.4)],
///     vec![0, 2, 3],
///     5,
///     Metric::RoundedEuclidean,
/// )?;
/// let m = DistanceMatrix::new(&inst);
/// assert_eq!(m.get(0, 1), 5.0);
/// assert_eq!(m.get(2, 0), 2.0);
/// assert_eq!(m.route_cost(&[1, 2]), inst.dist(0, 1) + inst.dist(1, 2) + inst.dist(2, 0));
/// # Ok::<(), nrr_core::InstanceError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMatrix {
    nodes: usize,
    dist: Vec<f64>,
    demands: Vec<u32>,
    capacity: u32,
}

impl DistanceMatrix {
    /// Builds the matrix of `inst` (`O(n²)` time and memory).
    pub fn new(inst: &Instance) -> Self {
        let nodes = inst.num_nodes();
        let mut dist = vec![0.0; nodes * nodes];
        for i in 0..nodes {
            for j in 0..i {
                let d = inst.dist(i as u32, j as u32);
                dist[i * nodes + j] = d;
                dist[j * nodes + i] = d;
            }
        }
        Self {
            nodes,
            dist,
            demands: inst.demands().to_vec(),
            capacity: inst.capacity(),
        }
    }

    /// Number of nodes, depot included.
    pub fn num_nodes(&self) -> usize {
        self.nodes
    }

    /// Number of customers.
    pub fn num_customers(&self) -> usize {
        self.nodes - 1
    }

    /// Distance between nodes `i` and `j` (`0` is the depot).
    #[inline]
    pub fn get(&self, i: u32, j: u32) -> f64 {
        self.dist[i as usize * self.nodes + j as usize]
    }

    /// The distances from node `i` to every node.
    #[inline]
    pub fn row(&self, i: u32) -> &[f64] {
        let start = i as usize * self.nodes;
        &self.dist[start..start + self.nodes]
    }

    /// Demand of a node (0 for the depot).
    #[inline]
    pub fn demand(&self, node: u32) -> u32 {
        self.demands[node as usize]
    }

    /// Vehicle capacity.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// Depot-to-depot cost of a route (0 for an empty one).
    pub fn route_cost(&self, route: &[u32]) -> f64 {
        Distances::route_cost(self, route)
    }

    /// Total demand of a route.
    pub fn route_load(&self, route: &[u32]) -> u32 {
        Distances::route_load(self, route)
    }

    /// The largest distance in the matrix (a scale for tolerances).
    pub fn max_dist(&self) -> f64 {
        self.dist.iter().copied().fold(0.0, f64::max)
    }

    /// For every customer `c`, its `k` nearest other customers, closest first (ties by id);
    /// row `c - 1` of the result. `k` is capped at `n - 1`.
    pub fn nearest_customers(&self, k: usize) -> Vec<Vec<u32>> {
        let n = self.num_customers();
        let k = k.min(n.saturating_sub(1));
        let mut out = Vec::with_capacity(n);
        let mut all: Vec<u32> = Vec::with_capacity(n);
        for c in 1..=n as u32 {
            let row = self.row(c);
            all.clear();
            all.extend((1..=n as u32).filter(|&o| o != c));
            let cmp =
                |a: &u32, b: &u32| row[*a as usize].total_cmp(&row[*b as usize]).then(a.cmp(b));
            if k < all.len() && k > 0 {
                all.select_nth_unstable_by(k - 1, cmp);
                all.truncate(k);
            }
            all.truncate(k);
            all.sort_unstable_by(cmp);
            out.push(all.clone());
        }
        out
    }
}

/// What the plan and the local search read of an instance: distances, demands and capacity,
/// from a [`DistanceMatrix`] on sub-instances or computed on the fly on whole instances.
pub(crate) trait Distances {
    /// Distance between nodes `i` and `j` (`0` is the depot).
    fn get(&self, i: u32, j: u32) -> f64;
    /// Demand of a node (0 for the depot).
    fn demand(&self, node: u32) -> u32;
    /// Vehicle capacity.
    fn capacity(&self) -> u32;
    /// Number of nodes, depot included.
    fn num_nodes(&self) -> usize;
    /// A distance scale for the tolerance of "improving" (about the largest distance).
    fn scale(&self) -> f64;

    /// Depot-to-depot cost of a route (0 for an empty one).
    fn route_cost(&self, route: &[u32]) -> f64 {
        let (Some(&first), Some(&last)) = (route.first(), route.last()) else {
            return 0.0;
        };
        let inner: f64 = route.windows(2).map(|w| self.get(w[0], w[1])).sum();
        self.get(0, first) + inner + self.get(last, 0)
    }

    /// Total demand of a route.
    fn route_load(&self, route: &[u32]) -> u32 {
        route.iter().map(|&c| self.demand(c)).sum()
    }
}

impl Distances for DistanceMatrix {
    #[inline]
    fn get(&self, i: u32, j: u32) -> f64 {
        DistanceMatrix::get(self, i, j)
    }
    #[inline]
    fn demand(&self, node: u32) -> u32 {
        DistanceMatrix::demand(self, node)
    }
    fn capacity(&self) -> u32 {
        self.capacity
    }
    fn num_nodes(&self) -> usize {
        self.nodes
    }
    fn scale(&self) -> f64 {
        self.max_dist()
    }
}

/// The distances of a whole instance, computed per lookup ([`Instance::dist`]): no matrix, so
/// it serves instances of any size.
pub(crate) struct InstanceDistances<'a> {
    inst: &'a Instance,
    scale: f64,
}

impl<'a> InstanceDistances<'a> {
    /// Wraps `inst`; the scale is twice the largest depot distance (`O(n)`).
    pub fn new(inst: &'a Instance) -> Self {
        let scale = (1..inst.num_nodes() as u32)
            .map(|c| inst.dist(0, c))
            .fold(0.0, f64::max);
        Self {
            inst,
            scale: 2.0 * scale,
        }
    }
}

impl Distances for InstanceDistances<'_> {
    #[inline]
    fn get(&self, i: u32, j: u32) -> f64 {
        self.inst.dist(i, j)
    }
    #[inline]
    fn demand(&self, node: u32) -> u32 {
        self.inst.demand(node)
    }
    fn capacity(&self) -> u32 {
        self.inst.capacity()
    }
    fn num_nodes(&self) -> usize {
        self.inst.num_nodes()
    }
    fn scale(&self) -> f64 {
        self.scale
    }
}
