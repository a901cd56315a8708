//! k-nearest-neighbour lists between customers, built with a kd-tree (no `N × N` matrix).

use crate::instance::{Instance, NodeId};
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;

/// For every node (depot included), its `k` nearest customers other than itself, closest first.
///
/// Memory is `(n + 1) · k` ids. With coordinates the lists come from a kd-tree in
/// `O(n log n)`; matrix-only instances (small by nature) use a full scan.
///
/// ```
/// use nalgebra::Point2;
/// use nrr_core::{Instance, Metric, NeighbourLists};
///
/// let coords = (0..5).map(|i| Point2::new(i as f64, 0.0)).collect();
/// let inst = Instance::new("l", coords, vec![0, 1, 1, 1, 1], 4, Metric::Euclidean)?;
/// let nb = NeighbourLists::build(&inst, 2);
/// assert_eq!(nb.of(2), &[1, 3]);
/// assert_eq!(nb.of(0), &[1, 2]);
/// # Ok::<(), nrr_core::InstanceError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NeighbourLists {
    k: usize,
    flat: Vec<NodeId>,
}

impl NeighbourLists {
    /// Builds the lists; `k` is capped at `n - 1` (every other customer).
    pub fn build(inst: &Instance, k: usize) -> Self {
        let n = inst.num_customers();
        let k = k.min(n.saturating_sub(1)).max(usize::from(n == 1));
        let mut flat = Vec::with_capacity((n + 1) * k);
        if k == 0 {
            return Self { k, flat };
        }
        if inst.has_coordinates() {
            let points: Vec<[f64; 2]> = inst.coords()[1..].iter().map(|p| [p.x, p.y]).collect();
            let tree: ImmutableKdTree<f64, 2> = ImmutableKdTree::new_from_slice(&points);
            let mut found: Vec<(f64, NodeId)> = Vec::with_capacity(k + 1);
            for node in 0..=n as NodeId {
                let p = inst.coord(node);
                let want = NonZero::new((k + 1).min(n)).expect("n >= 1");
                found.clear();
                found.extend(
                    tree.nearest_n::<SquaredEuclidean>(&[p.x, p.y], want)
                        .into_iter()
                        .map(|nn| (nn.distance, nn.item as NodeId + 1))
                        .filter(|&(_, c)| c != node),
                );
                // Ties broken by id so that the lists do not depend on the tree layout.
                found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                flat.extend(found.iter().take(k).map(|&(_, c)| c));
            }
        } else {
            let mut found: Vec<(f64, NodeId)> = Vec::with_capacity(n);
            for node in 0..=n as NodeId {
                found.clear();
                found.extend(
                    inst.customers()
                        .filter(|&c| c != node)
                        .map(|c| (inst.dist(node, c), c)),
                );
                found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                flat.extend(found.iter().take(k).map(|&(_, c)| c));
            }
        }
        Self { k, flat }
    }

    /// Neighbours per node.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The neighbours of `node`, closest first.
    #[inline]
    pub fn of(&self, node: NodeId) -> &[NodeId] {
        let start = node as usize * self.k;
        &self.flat[start..start + self.k]
    }

    /// Heap memory used by the lists, in bytes.
    pub fn memory_bytes(&self) -> usize {
        self.flat.capacity() * std::mem::size_of::<NodeId>()
    }
}
