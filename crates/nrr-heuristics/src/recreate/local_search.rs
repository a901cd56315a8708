//! Neighbour-restricted (granular) local search: relocate, swap, 2-opt (intra-route) and
//! 2-opt* (inter-route), each move creating an edge between a customer and one of its nearest
//! neighbours; best move per pair, first improving pair, until a local optimum. It runs on
//! sub-instances (over a [`DistanceMatrix`](super::DistanceMatrix)) and on whole instances
//! (distances on the fly), either in passes over all customers or from a work queue that only
//! revisits the customers next to what a move changed.

use super::matrix::Distances;
use super::plan::Plan;
use nrr_core::Halt;
use std::collections::VecDeque;

/// Customers taken from the work queue between two looks at the [`Halt`] (well under a
/// millisecond of moves).
pub const HALT_CHECK_EVERY: u64 = 256;

/// Safety cap on improvement passes (a pass scans every customer's neighbours once).
const MAX_PASSES: usize = 1000;

/// One improving move for a pair `(u, v)`; see [`LocalSearch::best_move`] for their shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Move {
    /// Move `u` between `v` and its successor.
    RelocateAfter,
    /// Move `u` between `v`'s predecessor and `v`.
    RelocateBefore,
    /// Exchange `u` and `v`.
    Swap,
    /// Same route, `a < b`: reverse `a+1..=b` (new edges `(x, y)`, `(succ x, succ y)`).
    TwoOptSucc,
    /// Same route, `a < b`: reverse `a..b` (new edges `(pred x, pred y)`, `(x, y)`).
    TwoOptPred,
    /// Different routes: `r1[..=i] + rev(r2[..=j])`, `rev(r1[i+1..]) + r2[j+1..]`.
    StarHeads,
    /// Different routes: `r1[..=i] + r2[j..]`, `r2[..j] + r1[i+1..]`.
    StarUThenV,
    /// Different routes: `r2[..=j] + r1[i..]`, `r1[..i] + r2[j+1..]`.
    StarVThenU,
    /// Different routes: `r1[..i] + rev(r2[..j])`, `rev(r1[i..]) + r2[j..]`.
    StarTails,
}

/// Local search state over one [`Plan`]: positions and prefix loads of every customer.
pub(crate) struct LocalSearch<'a, D: Distances> {
    m: &'a D,
    neighbours: &'a [Vec<u32>],
    k: usize,
    eps: f64,
    pos: Vec<u32>,
    prefix: Vec<Vec<u32>>,
}

#[inline]
fn prev(route: &[u32], i: usize) -> u32 {
    if i == 0 { 0 } else { route[i - 1] }
}

#[inline]
fn next(route: &[u32], i: usize) -> u32 {
    if i + 1 < route.len() { route[i + 1] } else { 0 }
}

impl<'a, D: Distances> LocalSearch<'a, D> {
    /// A local search using the first `k` entries of each customer's neighbour list
    /// (`neighbours[c - 1]`, closest first).
    pub fn new(m: &'a D, neighbours: &'a [Vec<u32>], k: usize) -> Self {
        Self {
            m,
            neighbours,
            k,
            eps: 1e-9 * m.scale().max(1.0),
            pos: vec![0; m.num_nodes()],
            prefix: Vec::new(),
        }
    }

    /// Improves `plan` (every customer routed) until no move improves; customers are scanned
    /// in `order`. Returns whether anything changed. The plan's cost is recomputed.
    pub fn run(&mut self, plan: &mut Plan, order: &[u32]) -> bool {
        self.refresh_all(plan);
        let mut changed = false;
        for _ in 0..MAX_PASSES {
            let mut improved = false;
            for &u in order {
                let nb = &self.neighbours[u as usize - 1];
                for &v in &nb[..self.k.min(nb.len())] {
                    if let Some((mv, delta)) = self.best_move(plan, u, v)
                        && delta < -self.eps
                    {
                        self.apply(plan, u, v, mv);
                        plan.cost += delta;
                        improved = true;
                    }
                }
            }
            if !improved {
                break;
            }
            changed = true;
        }
        plan.refresh_edges(self.m);
        changed
    }

    /// Improves `plan` (every customer routed) from a work queue: customers are taken in the
    /// order of `seeds` (duplicates ignored); after every applied move the customers whose
    /// edges it changed are queued again. Ends when the queue is empty: no queued customer had
    /// an improving move when it was last scanned (a move of another customer that only became
    /// feasible through a load change elsewhere may remain), or when `halt` is due (checked
    /// every [`HALT_CHECK_EVERY`] customers taken). Returns the number of moves applied; the
    /// plan's cost is recomputed.
    pub fn run_queue(&mut self, plan: &mut Plan, seeds: &[u32], halt: &Halt) -> u64 {
        self.refresh_all(plan);
        let mut queued = vec![false; self.m.num_nodes()];
        let mut queue = VecDeque::with_capacity(seeds.len());
        let push = |queue: &mut VecDeque<u32>, queued: &mut [bool], c: u32| {
            if c != 0 && !queued[c as usize] {
                queued[c as usize] = true;
                queue.push_back(c);
            }
        };
        for &c in seeds {
            push(&mut queue, &mut queued, c);
        }
        let mut moves = 0;
        let mut taken = 0u64;
        while let Some(u) = queue.pop_front() {
            taken += 1;
            if taken.is_multiple_of(HALT_CHECK_EVERY) && halt.is_due() {
                break;
            }
            queued[u as usize] = false;
            let nb = &self.neighbours[u as usize - 1];
            for &v in &nb[..self.k.min(nb.len())] {
                if let Some((mv, delta)) = self.best_move(plan, u, v)
                    && delta < -self.eps
                {
                    let before = [self.around(plan, u), self.around(plan, v)];
                    self.apply(plan, u, v, mv);
                    plan.cost += delta;
                    moves += 1;
                    let after = [self.around(plan, u), self.around(plan, v)];
                    for c in before.into_iter().chain(after).flatten() {
                        push(&mut queue, &mut queued, c);
                    }
                }
            }
        }
        plan.refresh_edges(self.m);
        moves
    }

    /// Positions, route ids, prefix loads and loads of every route, before a search starts.
    fn refresh_all(&mut self, plan: &mut Plan) {
        self.prefix.resize(plan.routes.len(), Vec::new());
        for r in 0..plan.routes.len() {
            self.refresh(plan, r);
        }
    }

    /// `c` and its two route neighbours (0 stands for the depot).
    fn around(&self, plan: &Plan, c: u32) -> [u32; 3] {
        let route = &plan.routes[plan.route_of[c as usize] as usize];
        let i = self.pos[c as usize] as usize;
        [prev(route, i), c, next(route, i)]
    }

    /// Recomputes positions, route ids, prefix loads and load of route `r`.
    fn refresh(&mut self, plan: &mut Plan, r: usize) {
        let prefix = &mut self.prefix[r];
        prefix.clear();
        let mut load = 0;
        for (i, &c) in plan.routes[r].iter().enumerate() {
            self.pos[c as usize] = i as u32;
            plan.route_of[c as usize] = r as u32;
            load += self.m.demand(c);
            prefix.push(load);
        }
        plan.loads[r] = load;
    }

    /// The best move creating edge `(u, v)` and its cost change.
    fn best_move(&self, plan: &Plan, u: u32, v: u32) -> Option<(Move, f64)> {
        let m = self.m;
        let d = |a: u32, b: u32| m.get(a, b);
        let cap = m.capacity();
        let (r1, r2) = (
            plan.route_of[u as usize] as usize,
            plan.route_of[v as usize] as usize,
        );
        let (i, j) = (self.pos[u as usize] as usize, self.pos[v as usize] as usize);
        let (route1, route2) = (&plan.routes[r1], &plan.routes[r2]);
        let (pu, su, pv, sv) = (
            prev(route1, i),
            next(route1, i),
            prev(route2, j),
            next(route2, j),
        );
        let (du, dv) = (m.demand(u), m.demand(v));
        let mut best: Option<(Move, f64)> = None;
        let mut consider = |mv: Move, delta: f64| {
            if best.is_none_or(|(_, b)| delta < b) {
                best = Some((mv, delta));
            }
        };

        let same = r1 == r2;
        let remove_u = d(pu, su) - d(pu, u) - d(u, su);
        if same || plan.loads[r2] + du <= cap {
            if v != pu {
                consider(
                    Move::RelocateAfter,
                    remove_u + d(v, u) + d(u, sv) - d(v, sv),
                );
            }
            if v != su {
                consider(
                    Move::RelocateBefore,
                    remove_u + d(pv, u) + d(u, v) - d(pv, v),
                );
            }
        }
        let adjacent = same && (i + 1 == j || j + 1 == i);
        if !adjacent
            && (same || (plan.loads[r1] - du + dv <= cap && plan.loads[r2] - dv + du <= cap))
        {
            let delta = d(pu, v) + d(v, su) - d(pu, u) - d(u, su) + d(pv, u) + d(u, sv)
                - d(pv, v)
                - d(v, sv);
            consider(Move::Swap, delta);
        }
        if same {
            let (a, b) = if i < j { (i, j) } else { (j, i) };
            if b > a + 1 {
                let (x, y) = (route1[a], route1[b]);
                let (px, sx, py, sy) = (
                    prev(route1, a),
                    next(route1, a),
                    prev(route1, b),
                    next(route1, b),
                );
                consider(Move::TwoOptSucc, d(x, y) + d(sx, sy) - d(x, sx) - d(y, sy));
                consider(Move::TwoOptPred, d(px, py) + d(x, y) - d(px, x) - d(py, y));
            }
        } else {
            let (l1, l2) = (plan.loads[r1], plan.loads[r2]);
            let (p1, p2) = (self.prefix[r1][i], self.prefix[r2][j]);
            let duv = d(u, v);
            // Loads of the first new route for each variant; the second is the rest.
            let total = l1 + l2;
            let fits = |first: u32| first <= cap && total - first <= cap;
            if fits(p1 + p2) {
                consider(Move::StarHeads, duv + d(su, sv) - d(u, su) - d(v, sv));
            }
            if fits(p1 + l2 - p2 + dv) {
                consider(Move::StarUThenV, duv + d(pv, su) - d(u, su) - d(pv, v));
            }
            if fits(p2 + l1 - p1 + du) {
                consider(Move::StarVThenU, duv + d(pu, sv) - d(pu, u) - d(v, sv));
            }
            if fits(p1 - du + p2 - dv) {
                consider(Move::StarTails, d(pu, pv) + duv - d(pu, u) - d(pv, v));
            }
        }
        best
    }

    fn apply(&mut self, plan: &mut Plan, u: u32, v: u32, mv: Move) {
        let (r1, r2) = (
            plan.route_of[u as usize] as usize,
            plan.route_of[v as usize] as usize,
        );
        let (i, j) = (self.pos[u as usize] as usize, self.pos[v as usize] as usize);
        match mv {
            Move::RelocateAfter | Move::RelocateBefore => {
                plan.routes[r1].remove(i);
                let jj = if r1 == r2 && j > i { j - 1 } else { j };
                let at = if mv == Move::RelocateAfter {
                    jj + 1
                } else {
                    jj
                };
                plan.routes[r2].insert(at, u);
            }
            Move::Swap => {
                plan.routes[r1][i] = v;
                plan.routes[r2][j] = u;
            }
            Move::TwoOptSucc | Move::TwoOptPred => {
                let (a, b) = if i < j { (i, j) } else { (j, i) };
                let range = if mv == Move::TwoOptSucc {
                    a + 1..b + 1
                } else {
                    a..b
                };
                plan.routes[r1][range].reverse();
            }
            _ => {
                let a = std::mem::take(&mut plan.routes[r1]);
                let b = std::mem::take(&mut plan.routes[r2]);
                let (x, y): (Vec<u32>, Vec<u32>) = match mv {
                    Move::StarHeads => (
                        a[..=i]
                            .iter()
                            .chain(b[..=j].iter().rev())
                            .copied()
                            .collect(),
                        a[i + 1..]
                            .iter()
                            .rev()
                            .chain(&b[j + 1..])
                            .copied()
                            .collect(),
                    ),
                    Move::StarUThenV => (
                        a[..=i].iter().chain(&b[j..]).copied().collect(),
                        b[..j].iter().chain(&a[i + 1..]).copied().collect(),
                    ),
                    Move::StarVThenU => (
                        b[..=j].iter().chain(&a[i..]).copied().collect(),
                        a[..i].iter().chain(&b[j + 1..]).copied().collect(),
                    ),
                    _ => (
                        a[..i].iter().chain(b[..j].iter().rev()).copied().collect(),
                        a[i..].iter().rev().chain(&b[j..]).copied().collect(),
                    ),
                };
                plan.routes[r1] = x;
                plan.routes[r2] = y;
            }
        }
        self.refresh(plan, r1);
        if r2 != r1 {
            self.refresh(plan, r2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::matrix::{DistanceMatrix, InstanceDistances};
    use super::super::random_instance;
    use super::*;

    #[test]
    fn local_search_keeps_feasibility_and_tracks_cost() {
        for seed in 0..20 {
            let inst = random_instance(40, seed);
            let m = DistanceMatrix::new(&inst);
            let nb = m.nearest_customers(10);
            let routes: Vec<Vec<u32>> = (1..=40).map(|c| vec![c]).collect();
            let mut plan = Plan::from_routes(&m, &routes);
            let before = plan.cost;
            let order: Vec<u32> = (1..=40).collect();
            let mut ls = LocalSearch::new(&m, &nb, 10);
            assert!(ls.run(&mut plan, &order));
            let sol = plan.to_solution();
            sol.validate(&inst).unwrap();
            assert!((sol.cost(&inst) - plan.cost).abs() < 1e-6);
            assert!(plan.cost < before);
            // Cost tracked by deltas matches the recomputation before the final refresh.
            let mut again = plan.clone();
            assert!(!ls.run(&mut again, &order), "a local optimum stays put");
            assert_eq!(again.cost, plan.cost);
        }
    }

    #[test]
    fn queue_search_on_the_fly_distances_keeps_feasibility() {
        for seed in 0..20 {
            let inst = random_instance(60, seed);
            let d = InstanceDistances::new(&inst);
            let nb = DistanceMatrix::new(&inst).nearest_customers(10);
            let routes: Vec<Vec<u32>> = (1..=60).map(|c| vec![c]).collect();
            let mut plan = Plan::from_routes(&d, &routes);
            let before = plan.cost;
            let order: Vec<u32> = (1..=60).collect();
            let mut ls = LocalSearch::new(&d, &nb, 10);
            let moves = ls.run_queue(&mut plan, &order, &Halt::never());
            assert!(moves > 0 && plan.cost < before);
            let sol = plan.to_solution();
            sol.validate(&inst).unwrap();
            assert!((sol.cost(&inst) - plan.cost).abs() < 1e-6);
            // Passes over every customer find little or nothing left.
            let mut again = plan.clone();
            ls.run(&mut again, &order);
            assert!(again.cost <= plan.cost && again.cost > 0.97 * plan.cost);
            // A queue of nobody changes nothing.
            let mut same = plan.clone();
            assert_eq!(ls.run_queue(&mut same, &[], &Halt::never()), 0);
            assert_eq!(same.routes, plan.routes);
        }
    }
}
