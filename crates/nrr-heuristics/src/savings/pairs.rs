//! The candidate pairs of [`Savings`](super::Savings) and the merge that takes them in
//! decreasing order of saving.
//!
//! The classic savings sorts all its pairs once. Here each customer's pairs are kept in a
//! max-heap of their own (built in linear time), and a heap of the customers' best pairs hands
//! out the next pair of all: the same order as the sort. A customer with two route neighbours
//! is interior for good, so its heap is dropped unsorted, and pairs whose other customer is
//! interior are skipped on the way, as the merge would refuse them. On Molise (50,000
//! customers, 1,000 neighbours, 25 million pairs, one thread) the merge takes about as long as
//! the sort did (~2.3 s against ~3 s), but nothing holds all pairs at once or a sort's buffer
//! beside them: the savings peaks at 0.75 GB instead of 1.18.

use super::{HALT_CHECK_CUSTOMERS, HALT_CHECK_PAIRS};
use nrr_core::{DEPOT, Halt, Instance, NeighbourLists, NodeId, Route};
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::collections::binary_heap::PeekMut;

/// A candidate pair `(a, b)`, `a < b`, with its saving `s`. The greatest pair is merged first:
/// the larger saving, then the smaller `a`, then the smaller `b` (so runs are deterministic).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Pair {
    pub(super) s: f64,
    pub(super) a: NodeId,
    pub(super) b: NodeId,
}

impl Eq for Pair {}

impl Ord for Pair {
    fn cmp(&self, other: &Self) -> Ordering {
        self.s
            .total_cmp(&other.s)
            .then(other.a.cmp(&self.a))
            .then(other.b.cmp(&self.b))
    }
}

impl PartialOrd for Pair {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// For each customer, the neighbours it is paired with (a pair on both lists from one of its
/// customers only), and each node's distance to the depot: what the radial weights of a
/// savings run share.
pub(super) struct Candidates {
    /// `d(0, c)` of each node (0 for the depot).
    depot: Vec<f64>,
    /// Customer `i`'s partners are `partners[offsets[i - 1]..offsets[i]]`.
    offsets: Vec<usize>,
    partners: Vec<NodeId>,
}

impl Candidates {
    /// The pairs of each customer `i` with the first `k` of its neighbours in `lists`: a pair
    /// on both lists is kept from its smaller customer (where `i` is on `j`'s list up to a tie
    /// with `j`'s `k`-th neighbour, from both). `None` once `halt` is due (looked at every
    /// [`HALT_CHECK_CUSTOMERS`] customers).
    pub(super) fn gather(
        inst: &Instance,
        lists: &NeighbourLists,
        k: usize,
        halt: &Halt,
    ) -> Option<Self> {
        let n = inst.num_customers();
        let depot: Vec<f64> = (0..=n as NodeId).map(|c| inst.dist(DEPOT, c)).collect();
        let k = k.min(lists.k());
        if n < 2 || k == 0 {
            // Nothing to pair (and nrr-core's lists for n = 1 have no entry for customer 1).
            let offsets = vec![0; n + 1];
            return Some(Self {
                depot,
                offsets,
                partners: Vec::new(),
            });
        }
        // The distance to the `k`-th neighbour: a customer closer than that is on the list.
        let radius: Vec<f64> = std::iter::once(0.0)
            .chain(inst.customers().map(|j| inst.dist(j, lists.of(j)[k - 1])))
            .collect();
        let customers: Vec<NodeId> = inst.customers().collect();
        let blocks: Option<Vec<(Vec<NodeId>, Vec<usize>)>> = customers
            .par_chunks(HALT_CHECK_CUSTOMERS)
            .map(|block| {
                if halt.is_due() {
                    return None;
                }
                let mut partners = Vec::with_capacity(block.len() * k / 2 + 1);
                let mut counts = Vec::with_capacity(block.len());
                for &i in block {
                    let before = partners.len();
                    partners.extend(lists.of(i)[..k].iter().copied().filter(|&j| {
                        j != i && j != DEPOT && !(j < i && inst.dist(j, i) < radius[j as usize])
                    }));
                    counts.push(partners.len() - before);
                }
                Some((partners, counts))
            })
            .collect();
        let blocks = blocks?;
        let total = blocks.iter().map(|(p, _)| p.len()).sum();
        let mut partners = Vec::with_capacity(total);
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        for (p, counts) in blocks {
            for c in counts {
                offsets.push(offsets[offsets.len() - 1] + c);
            }
            partners.extend(p);
        }
        Some(Self {
            depot,
            offsets,
            partners,
        })
    }

    /// Customer `i`'s partners.
    fn of(&self, i: NodeId) -> &[NodeId] {
        &self.partners[self.offsets[i as usize - 1]..self.offsets[i as usize]]
    }

    /// Number of candidate pairs.
    #[cfg(test)]
    pub(super) fn len(&self) -> usize {
        self.partners.len()
    }

    /// Each customer's pairs with a saving
    /// `s(i, j) = d(0, i) + d(0, j) − λ · d(i, j) + μ · |d(0, i) − d(0, j)|` of at least 0, in a
    /// max-heap; `None` once `halt` is due (looked at every [`HALT_CHECK_CUSTOMERS`]
    /// customers).
    pub(super) fn runs(
        &self,
        inst: &Instance,
        lambda: f64,
        mu: f64,
        halt: &Halt,
    ) -> Option<Vec<BinaryHeap<Pair>>> {
        let customers: Vec<NodeId> = inst.customers().collect();
        let blocks: Option<Vec<Vec<BinaryHeap<Pair>>>> = customers
            .par_chunks(HALT_CHECK_CUSTOMERS)
            .map(|block| {
                if halt.is_due() {
                    return None;
                }
                let run = |i: NodeId| -> BinaryHeap<Pair> {
                    let di = self.depot[i as usize];
                    let pairs: Vec<Pair> = self
                        .of(i)
                        .iter()
                        .filter_map(|&j| {
                            let dj = self.depot[j as usize];
                            let s = di + dj - lambda * inst.dist(i, j) + mu * (di - dj).abs();
                            // A merge at zero saving costs nothing and saves a route (customers
                            // on the depot, e.g. zero-demand ones, have s = 0 with every
                            // neighbour).
                            (s >= 0.0).then(|| Pair {
                                s,
                                a: i.min(j),
                                b: i.max(j),
                            })
                        })
                        .collect();
                    BinaryHeap::from(pairs)
                };
                Some(block.iter().map(|&i| run(i)).collect())
            })
            .collect();
        Some(blocks?.into_iter().flatten().collect())
    }
}

/// Union-find over customers with the load of each set at its root: the routes of a savings
/// run while it merges.
pub(super) struct Routes {
    parent: Vec<NodeId>,
    load: Vec<u64>,
    /// The two path neighbours of each customer (`DEPOT` = free end slot).
    adj: Vec<[NodeId; 2]>,
    capacity: u64,
}

impl Routes {
    /// Every customer of `inst` alone on its route.
    pub(super) fn singletons(inst: &Instance) -> Self {
        let n = inst.num_customers();
        Self {
            parent: (0..=n as NodeId).collect(),
            load: inst.demands().iter().map(|&d| d as u64).collect(),
            adj: vec![[DEPOT; 2]; n + 1],
            capacity: inst.capacity() as u64,
        }
    }

    fn find(&mut self, mut x: NodeId) -> NodeId {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    /// Whether `c` is an end of its route (a customer alone is both ends). A customer that is
    /// not stays so.
    fn is_end(&self, c: NodeId) -> bool {
        self.adj[c as usize][1] == DEPOT
    }

    /// Joins the routes of `i` and `j` at these ends where both are ends, the routes differ
    /// and their joint load fits the capacity.
    pub(super) fn try_merge(&mut self, i: NodeId, j: NodeId) {
        if !self.is_end(i) || !self.is_end(j) {
            return;
        }
        let (ri, rj) = (self.find(i), self.find(j));
        let total = self.load[ri as usize] + self.load[rj as usize];
        if ri == rj || total > self.capacity {
            return;
        }
        for (x, y) in [(i, j), (j, i)] {
            let slots = &mut self.adj[x as usize];
            if slots[0] == DEPOT {
                slots[0] = y;
            } else {
                slots[1] = y;
            }
        }
        self.parent[rj as usize] = ri;
        self.load[ri as usize] = total;
    }

    /// The routes: every path of the customer adjacency, walked from one of its ends.
    pub(super) fn into_routes(self) -> Vec<Route> {
        let adj = &self.adj;
        let n = adj.len() - 1;
        let mut seen = vec![false; n + 1];
        let mut out = Vec::new();
        for start in 1..=n as NodeId {
            if seen[start as usize] || adj[start as usize][1] != DEPOT {
                continue; // visited, or an interior node
            }
            let mut route = Vec::new();
            let (mut prev, mut cur) = (DEPOT, start);
            loop {
                seen[cur as usize] = true;
                route.push(cur);
                let [a, b] = adj[cur as usize];
                let next = if a != prev { a } else { b };
                if next == DEPOT || seen[next as usize] {
                    break;
                }
                prev = cur;
                cur = next;
            }
            out.push(route);
        }
        out
    }
}

/// The savings routes of `inst` from each customer's pairs (`runs[i - 1]` those of customer
/// `i`), taken greatest first over all customers; where `halt` falls due (looked at every
/// [`HALT_CHECK_PAIRS`] pairs), the routes merged by then.
pub(super) fn merge(inst: &Instance, mut runs: Vec<BinaryHeap<Pair>>, halt: &Halt) -> Vec<Route> {
    let mut routes = Routes::singletons(inst);
    // The best pair left of each customer, with the customer.
    let mut heads: BinaryHeap<(Pair, NodeId)> = runs
        .iter_mut()
        .zip(1..)
        .filter_map(|(run, i)| run.pop().map(|p| (p, i)))
        .collect();
    let mut taken = 0usize;
    while let Some(mut top) = heads.peek_mut() {
        if taken.is_multiple_of(HALT_CHECK_PAIRS) && halt.is_due() {
            break;
        }
        taken += 1;
        let (pair, i) = *top;
        routes.try_merge(pair.a, pair.b);
        // The customer's next pair that the merge could take: none once it is interior.
        let run = &mut runs[i as usize - 1];
        let next = if routes.is_end(i) {
            std::iter::from_fn(|| run.pop()).find(|p| routes.is_end(p.a + p.b - i))
        } else {
            None
        };
        match next {
            Some(p) => *top = (p, i),
            None => {
                PeekMut::pop(top);
                *run = BinaryHeap::new(); // its memory back
            }
        }
    }
    routes.into_routes()
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// The pairs of all runs, best first, each once: what the classic savings sorts.
    pub(in crate::savings) fn sorted(runs: Vec<BinaryHeap<Pair>>) -> Vec<Pair> {
        let mut all: Vec<Pair> = runs.into_iter().flatten().collect();
        all.sort_by(|x, y| y.cmp(x));
        all.dedup();
        all
    }

    /// The classic merge over a sorted pair list.
    pub(in crate::savings) fn merge_sorted(inst: &Instance, pairs: &[Pair]) -> Vec<Route> {
        let mut routes = Routes::singletons(inst);
        for p in pairs {
            routes.try_merge(p.a, p.b);
        }
        routes.into_routes()
    }

    #[test]
    fn pairs_are_ordered_by_saving_then_ids() {
        let p = |s, a, b| Pair { s, a, b };
        let mut v = vec![
            p(1.0, 1, 2),
            p(3.0, 2, 5),
            p(3.0, 1, 7),
            p(3.0, 1, 4),
            p(0.0, 3, 4),
        ];
        v.sort_by(|x, y| y.cmp(x));
        assert_eq!(
            v,
            vec![
                p(3.0, 1, 4),
                p(3.0, 1, 7),
                p(3.0, 2, 5),
                p(1.0, 1, 2),
                p(0.0, 3, 4)
            ]
        );
    }
}
