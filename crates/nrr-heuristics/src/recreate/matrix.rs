//! A dense distance matrix of a (small) sub-instance, with its demands and nearest neighbours.

use nrr_core::Instance;

/// The full `(n + 1) × (n + 1)` distance matrix of an instance, with its demands and capacity.
///
/// Meant for sub-instances of a few hundred nodes, where looking distances up beats computing
/// them on the fly. Entries are exactly [`Instance::dist`] (rounded per edge for
/// `RoundedEuclidean`), so costs summed from the matrix match [`nrr_core::Solution::cost`].
/// They are kept in the narrowest type that holds them exactly: `u16` when every distance is
/// an integer up to 65,535 (CVRPLIB's rounded metric on its usual grids), `f32` for integers
/// below 2²⁴, `f64` otherwise. A quarter or half of the memory, so that the insertion scans of
/// large sub-instances wait less for it.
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
    dist: Entries,
    demands: Vec<u32>,
    capacity: u32,
}

/// The entries of a [`DistanceMatrix`], row by row.
#[derive(Debug, Clone, PartialEq)]
enum Entries {
    /// Every entry is an integer up to `u16::MAX`.
    Short(Vec<u16>),
    /// Every entry is exactly representable in single precision.
    Single(Vec<f32>),
    Double(Vec<f64>),
}

/// One row of a [`DistanceMatrix`] in the precision it is stored in.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Row<'a> {
    Short(&'a [u16]),
    Single(&'a [f32]),
    Double(&'a [f64]),
}

/// Fills a symmetric `nodes × nodes` matrix with `dist(i, j)` converted by `entry`, or
/// returns `None` as soon as `entry` refuses one.
fn symmetric<T: Copy + Default>(
    nodes: usize,
    dist: impl Fn(u32, u32) -> f64,
    entry: impl Fn(f64) -> Option<T>,
) -> Option<Vec<T>> {
    let mut out = vec![T::default(); nodes * nodes];
    for i in 0..nodes {
        for j in 0..i {
            let d = entry(dist(i as u32, j as u32))?;
            out[i * nodes + j] = d;
            out[j * nodes + i] = d;
        }
    }
    Some(out)
}

impl DistanceMatrix {
    /// Builds the matrix of `inst` (`O(n²)` time and memory).
    pub fn new(inst: &Instance) -> Self {
        let nodes = inst.num_nodes();
        let dist = |i, j| inst.dist(i, j);
        let integer = |d: f64, max: f64| d.fract() == 0.0 && (0.0..=max).contains(&d);
        let short = |d: f64| integer(d, f64::from(u16::MAX)).then_some(d as u16);
        let single = |d: f64| integer(d, 16_777_215.0).then_some(d as f32);
        let dist = if let Some(entries) = symmetric(nodes, dist, short) {
            Entries::Short(entries)
        } else if let Some(entries) = symmetric(nodes, dist, single) {
            Entries::Single(entries)
        } else {
            Entries::Double(symmetric(nodes, dist, Some).expect("every f64 is taken"))
        };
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
        let at = i as usize * self.nodes + j as usize;
        match &self.dist {
            Entries::Short(d) => f64::from(d[at]),
            Entries::Single(d) => f64::from(d[at]),
            Entries::Double(d) => d[at],
        }
    }

    /// The distances from node `i` to every node.
    #[inline]
    pub(crate) fn row(&self, i: u32) -> Row<'_> {
        let rows = i as usize * self.nodes..(i as usize + 1) * self.nodes;
        match &self.dist {
            Entries::Short(d) => Row::Short(&d[rows]),
            Entries::Single(d) => Row::Single(&d[rows]),
            Entries::Double(d) => Row::Double(&d[rows]),
        }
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
        match &self.dist {
            Entries::Short(d) => d.iter().copied().max().unwrap_or(0).into(),
            Entries::Single(d) => d.iter().copied().fold(0.0, f32::max).into(),
            Entries::Double(d) => d.iter().copied().fold(0.0, f64::max),
        }
    }

    /// For every customer `c`, its `k` nearest other customers, closest first (ties by id);
    /// row `c - 1` of the result. `k` is capped at `n - 1`.
    pub fn nearest_customers(&self, k: usize) -> Vec<Vec<u32>> {
        let n = self.num_customers();
        let k = k.min(n.saturating_sub(1));
        let mut out = Vec::with_capacity(n);
        let mut all: Vec<u32> = Vec::with_capacity(n);
        for c in 1..=n as u32 {
            all.clear();
            all.extend((1..=n as u32).filter(|&o| o != c));
            let cmp = |a: &u32, b: &u32| self.get(c, *a).total_cmp(&self.get(c, *b)).then(a.cmp(b));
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::Metric;

    fn instance(metric: Metric, scale: f64) -> Instance {
        let coords = (0..30u32)
            .map(|i| {
                Point2::new(
                    f64::from(i * 7 % 13) * scale,
                    f64::from(i * 11 % 17) * scale,
                )
            })
            .collect();
        let mut demands = vec![1; 30];
        demands[0] = 0;
        Instance::new("m", coords, demands, 10, metric).unwrap()
    }

    #[test]
    fn entries_take_the_narrowest_exact_type() {
        for (metric, scale, kind) in [
            (Metric::RoundedEuclidean, 100.0, "short"),
            (Metric::RoundedEuclidean, 10_000.0, "single"),
            // Distances beyond 2^24 do not fit a single's mantissa.
            (Metric::RoundedEuclidean, 2e6, "double"),
            (Metric::Euclidean, 0.01, "double"),
        ] {
            let name = format!("{metric:?} x{scale}");
            let inst = instance(metric, scale);
            let m = DistanceMatrix::new(&inst);
            let stored = match m.dist {
                Entries::Short(_) => "short",
                Entries::Single(_) => "single",
                Entries::Double(_) => "double",
            };
            assert_eq!(stored, kind, "{name}");
            for i in 0..30 {
                for j in 0..30 {
                    assert_eq!(m.get(i, j), inst.dist(i, j));
                }
            }
        }
    }
}
