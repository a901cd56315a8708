//! k-nearest-neighbour lists between customers, built with a kd-tree (no `N × N` matrix).

use crate::instance::{Instance, NodeId};
use crate::stop::Halt;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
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

/// Nodes whose lists one parallel task builds.
const QUERY_BLOCK: usize = 4096;

impl NeighbourLists {
    /// Builds the lists; `k` is capped at `n - 1` (every other customer), so a one-customer
    /// instance has empty lists.
    pub fn build(inst: &Instance, k: usize) -> Self {
        Self::build_until(inst, k, &Halt::never()).expect("never halted")
    }

    /// [`NeighbourLists::build`], or `None` once `halt` is due (looked at before each block
    /// of 4,096 nodes: long lists of a large instance take seconds).
    pub fn build_until(inst: &Instance, k: usize, halt: &Halt) -> Option<Self> {
        let n = inst.num_customers();
        let k = k.min(n.saturating_sub(1));
        let mut flat = Vec::with_capacity((n + 1) * k);
        if k == 0 {
            return Some(Self { k, flat });
        }
        if inst.has_coordinates() {
            let points: Vec<[f64; 2]> = inst.coords()[1..].iter().map(|p| [p.x, p.y]).collect();
            let tree: ImmutableKdTree<f64, 2> = ImmutableKdTree::new_from_slice(&points);
            let want = NonZero::new((k + 1).min(n)).expect("n >= 1");
            // Blocks of nodes queried in parallel and concatenated in node order: the lists
            // do not depend on the thread count.
            let nodes: Vec<NodeId> = (0..=n as NodeId).collect();
            let blocks: Option<Vec<Vec<NodeId>>> = nodes
                .par_chunks(QUERY_BLOCK)
                .map(|block| {
                    if halt.is_due() {
                        return None;
                    }
                    let mut lists = Vec::with_capacity(block.len() * k);
                    let mut found: Vec<(f64, NodeId)> = Vec::with_capacity(k + 1);
                    for &node in block {
                        let p = inst.coord(node);
                        found.clear();
                        found.extend(
                            tree.nearest_n::<SquaredEuclidean>(&[p.x, p.y], want)
                                .into_iter()
                                .map(|nn| (nn.distance, nn.item as NodeId + 1))
                                .filter(|&(_, c)| c != node),
                        );
                        // Sorted by distance then id; which of several equidistant customers
                        // make the cut at the k-th place is the tree's (deterministic) choice.
                        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                        lists.extend(found.iter().take(k).map(|&(_, c)| c));
                    }
                    Some(lists)
                })
                .collect();
            for block in blocks? {
                flat.extend(block);
            }
        } else {
            let mut found: Vec<(f64, NodeId)> = Vec::with_capacity(n);
            for node in 0..=n as NodeId {
                if (node as usize).is_multiple_of(QUERY_BLOCK) && halt.is_due() {
                    return None;
                }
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
        Some(Self { k, flat })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Metric;
    use nalgebra::Point2;

    #[test]
    fn one_customer_has_empty_lists() {
        let coords = vec![Point2::new(0.0, 0.0), Point2::new(1.0, 1.0)];
        let inst = Instance::new("one", coords, vec![0, 1], 1, Metric::Euclidean).unwrap();
        let nb = NeighbourLists::build(&inst, 10);
        assert_eq!(nb.k(), 0);
        assert!(nb.of(0).is_empty() && nb.of(1).is_empty());
    }

    #[test]
    fn kd_tree_lists_match_a_full_scan() {
        let coords: Vec<_> = (0..200u32)
            .map(|i| Point2::new(((i * 7919) % 1000) as f64, ((i * 104729) % 997) as f64))
            .collect();
        let mut demands = vec![1; 200];
        demands[0] = 0;
        let inst = Instance::new("grid", coords, demands, 5, Metric::Euclidean).unwrap();
        let nb = NeighbourLists::build(&inst, 12);
        for node in 0..200 {
            let mut all: Vec<(f64, NodeId)> = inst
                .customers()
                .filter(|&c| c != node)
                .map(|c| (inst.dist(node, c), c))
                .collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let want: Vec<f64> = all.iter().take(12).map(|p| p.0).collect();
            let got: Vec<f64> = nb.of(node).iter().map(|&c| inst.dist(node, c)).collect();
            assert_eq!(got, want, "node {node}");
        }
    }
}
