//! The working solution of the recreate heuristics: routes over a [`DistanceMatrix`] with
//! their loads, the route of every customer and the total cost, plus cheapest insertion.

use super::matrix::{DistanceMatrix, Distances, Row};
use nrr_core::{Solution, SolverRng};
use rand::Rng;

/// Marks a customer that is in no route.
pub(crate) const UNROUTED: u32 = u32::MAX;

/// Routes of a sub-instance under construction or improvement. Empty routes may stay in the
/// list (their slot is reused); [`Plan::to_solution`] drops them.
#[derive(Debug, PartialEq, Default)]
pub(crate) struct Plan {
    pub routes: Vec<Vec<u32>>,
    pub loads: Vec<u32>,
    /// Route index of every node (`route_of[0]` is unused), [`UNROUTED`] if removed.
    pub route_of: Vec<u32>,
    /// `edges[r][p]`: length of the edge entering position `p` of route `r` (depot at both
    /// ends, so `routes[r].len() + 1` entries; empty for an empty route).
    pub edges: Vec<Vec<f64>>,
    pub cost: f64,
    /// Routes changed by [`Plan::open_route`], [`Plan::insert_at`] and
    /// [`Plan::remove_positions`] since the list was last taken (for [`Plan::sync_from`]).
    pub touched: Vec<u32>,
}

impl Clone for Plan {
    fn clone(&self) -> Self {
        Self {
            routes: self.routes.clone(),
            loads: self.loads.clone(),
            route_of: self.route_of.clone(),
            edges: self.edges.clone(),
            cost: self.cost,
            touched: self.touched.clone(),
        }
    }

    /// Field by field, so that the route buffers are reused (this runs every iteration).
    fn clone_from(&mut self, source: &Self) {
        self.routes.clone_from(&source.routes);
        self.loads.clone_from(&source.loads);
        self.route_of.clone_from(&source.route_of);
        self.edges.clone_from(&source.edges);
        self.cost = source.cost;
        self.touched.clone_from(&source.touched);
    }
}

impl Plan {
    /// No routes, every customer unrouted.
    pub fn empty(m: &impl Distances) -> Self {
        Self {
            routes: Vec::new(),
            loads: Vec::new(),
            route_of: vec![UNROUTED; m.num_nodes()],
            edges: Vec::new(),
            cost: 0.0,
            touched: Vec::new(),
        }
    }

    /// The plan of a solution's routes (assumed feasible).
    pub fn from_routes(m: &impl Distances, routes: &[Vec<u32>]) -> Self {
        let mut plan = Self::empty(m);
        for r in routes.iter().filter(|r| !r.is_empty()) {
            let id = plan.routes.len() as u32;
            for &c in r {
                plan.route_of[c as usize] = id;
            }
            plan.loads.push(m.route_load(r));
            plan.routes.push(r.clone());
            plan.edges.push(Vec::new());
        }
        plan.refresh_edges(m);
        plan
    }

    /// Recomputes the edge lengths of every route and the total cost (after routes were
    /// edited directly).
    pub fn refresh_edges(&mut self, m: &impl Distances) {
        for r in 0..self.routes.len() {
            self.refresh_route_edges(m, r);
        }
        self.recompute_cost(m);
    }

    fn refresh_route_edges(&mut self, m: &impl Distances, r: usize) {
        let (route, edges) = (&self.routes[r], &mut self.edges[r]);
        edges.clear();
        if route.is_empty() {
            return;
        }
        let mut prev = 0;
        for &c in route.iter().chain(std::iter::once(&0)) {
            edges.push(m.get(prev, c));
            prev = c;
        }
    }

    /// Recomputes the total cost from the matrix (drops accumulated rounding noise).
    pub fn recompute_cost(&mut self, m: &impl Distances) {
        self.cost = self.routes.iter().map(|r| m.route_cost(r)).sum();
    }

    /// The non-empty routes as a [`Solution`].
    pub fn to_solution(&self) -> Solution {
        Solution::new(
            self.routes
                .iter()
                .filter(|r| !r.is_empty())
                .cloned()
                .collect(),
        )
    }

    /// Records that route `r` changes.
    fn touch(&mut self, r: usize) {
        if !self.touched.contains(&(r as u32)) {
            self.touched.push(r as u32);
        }
    }

    /// Makes this plan equal to `source` where the two differ only in `routes` (the routes
    /// either of them changed since they were equal): copies those routes, their loads, edges
    /// and customers' places, and the cost, in time linear in those routes only.
    pub fn sync_from(&mut self, source: &Plan, routes: &[u32]) {
        let len = source.routes.len();
        self.routes.resize_with(len, Vec::new);
        self.edges.resize_with(len, Vec::new);
        self.loads.resize(len, 0);
        for &r in routes {
            let r = r as usize;
            if r >= len {
                continue;
            }
            self.routes[r].clone_from(&source.routes[r]);
            self.edges[r].clone_from(&source.edges[r]);
            self.loads[r] = source.loads[r];
            for &c in &source.routes[r] {
                self.route_of[c as usize] = r as u32;
            }
        }
        self.cost = source.cost;
    }

    /// Number of non-empty routes.
    pub fn num_used_routes(&self) -> usize {
        self.routes.iter().filter(|r| !r.is_empty()).count()
    }

    /// Puts `c` alone on a route (reusing an empty slot if there is one).
    pub fn open_route(&mut self, m: &DistanceMatrix, c: u32) {
        let id = match self.routes.iter().position(|r| r.is_empty()) {
            Some(id) => id,
            None => {
                self.routes.push(Vec::new());
                self.loads.push(0);
                self.edges.push(Vec::new());
                self.routes.len() - 1
            }
        };
        self.touch(id);
        self.routes[id].push(c);
        self.loads[id] = m.demand(c);
        self.route_of[c as usize] = id as u32;
        let d = m.get(0, c);
        self.edges[id].clear();
        self.edges[id].extend([d, d]);
        self.cost += 2.0 * d;
    }

    /// Inserts `c` at `pos` of route `r` with known cost change `delta`.
    pub fn insert_at(&mut self, m: &DistanceMatrix, c: u32, r: usize, pos: usize, delta: f64) {
        self.touch(r);
        let route = &self.routes[r];
        let prev = if pos == 0 { 0 } else { route[pos - 1] };
        let next = route.get(pos).copied().unwrap_or(0);
        self.edges[r][pos] = m.get(prev, c);
        self.edges[r].insert(pos + 1, m.get(c, next));
        self.routes[r].insert(pos, c);
        self.loads[r] += m.demand(c);
        self.route_of[c as usize] = r as u32;
        self.cost += delta;
    }

    /// Removes the customers at the given (sorted, distinct) positions of route `r` and
    /// appends them to `removed`; the cost is updated.
    pub fn remove_positions(
        &mut self,
        m: &DistanceMatrix,
        r: usize,
        positions: std::ops::Range<usize>,
        keep: std::ops::Range<usize>,
        removed: &mut Vec<u32>,
    ) {
        self.touch(r);
        let before: f64 = self.edges[r].iter().sum();
        let route = &mut self.routes[r];
        let mut write = 0;
        for read in 0..route.len() {
            let c = route[read];
            if positions.contains(&read) && !keep.contains(&read) {
                removed.push(c);
                self.loads[r] -= m.demand(c);
                self.route_of[c as usize] = UNROUTED;
            } else {
                route[write] = c;
                write += 1;
            }
        }
        route.truncate(write);
        self.refresh_route_edges(m, r);
        self.cost += self.edges[r].iter().sum::<f64>() - before;
    }

    /// Cheapest feasible insertion of `c` over all non-empty routes, skipping each position
    /// with the blinker's probability. Returns `(route, position, delta)`.
    pub fn best_insertion(
        &self,
        m: &DistanceMatrix,
        c: u32,
        blinker: &mut Blinker,
        rng: &mut SolverRng,
    ) -> Option<(usize, usize, f64)> {
        match m.row(c) {
            Row::Short(dc) => self.best_insertion_in(m, c, dc, blinker, rng),
            Row::Single(dc) => self.best_insertion_in(m, c, dc, blinker, rng),
            Row::Double(dc) => self.best_insertion_in(m, c, dc, blinker, rng),
        }
    }

    /// [`Plan::best_insertion`] with `c`'s distance row `dc`.
    fn best_insertion_in<T: Copy + Into<f64>>(
        &self,
        m: &DistanceMatrix,
        c: u32,
        dc: &[T],
        blinker: &mut Blinker,
        rng: &mut SolverRng,
    ) -> Option<(usize, usize, f64)> {
        let demand = m.demand(c);
        let cap = m.capacity();
        let mut best: Option<(usize, usize, f64)> = None;
        let mut best_delta = f64::INFINITY;
        for (r, route) in self.routes.iter().enumerate() {
            if route.is_empty() || self.loads[r] + demand > cap {
                continue;
            }
            if let Some((pos, delta)) = cheapest_position(dc, route, &self.edges[r], blinker, rng)
                && delta < best_delta
            {
                best_delta = delta;
                best = Some((r, pos, delta));
            }
        }
        best
    }

    /// Inserts `c` at its cheapest position (see [`Plan::best_insertion`]), or on a new route
    /// when none is feasible.
    pub fn insert_cheapest(
        &mut self,
        m: &DistanceMatrix,
        c: u32,
        blinker: &mut Blinker,
        rng: &mut SolverRng,
    ) {
        match self.best_insertion(m, c, blinker, rng) {
            Some((r, pos, delta)) => self.insert_at(m, c, r, pos, delta),
            None => self.open_route(m, c),
        }
    }
}

/// The cheapest position to insert the customer whose distance row is `dc` into `route`,
/// each position skipped by the blinker. The positions between two blinks are scanned by one
/// tight loop ([`cheapest_in`]): the same positions, in the same order, as asking the blinker
/// position by position, so the same result and the same draws of `rng`.
fn cheapest_position<T: Copy + Into<f64>>(
    dc: &[T],
    route: &[u32],
    edges: &[f64],
    blinker: &mut Blinker,
    rng: &mut SolverRng,
) -> Option<(usize, f64)> {
    let positions = route.len() + 1;
    let mut best = (0, f64::INFINITY);
    let mut pos = 0;
    while pos < positions {
        let clear = blinker.take_clear(positions - pos);
        cheapest_in(dc, route, edges, pos..pos + clear, &mut best);
        pos += clear;
        if pos < positions {
            // The next position blinks (none was left clear before it): skip it.
            let blinked = blinker.blink(rng);
            debug_assert!(blinked);
            pos += 1;
        }
    }
    best.1.is_finite().then_some(best)
}

/// Lowers `best` to the cheapest of the insertion positions `span` of `route` (position `p`
/// lies between the node before it, the depot for `p = 0`, and `route[p]`, the depot for
/// `p = route.len()`), keeping the first of equal ones.
#[inline]
fn cheapest_in<T: Copy + Into<f64>>(
    dc: &[T],
    route: &[u32],
    edges: &[f64],
    span: std::ops::Range<usize>,
    best: &mut (usize, f64),
) {
    if span.is_empty() {
        return;
    }
    let len = route.len();
    let mut d_prev = match span.start {
        0 => dc[0].into(),
        p => dc[route[p - 1] as usize].into(),
    };
    let inner = span.start..span.end.min(len);
    for ((pos, &next), &edge) in inner.clone().zip(&route[inner.clone()]).zip(&edges[inner]) {
        let d_next = dc[next as usize].into();
        let delta = d_prev + d_next - edge;
        if delta < best.1 {
            *best = (pos, delta);
        }
        d_prev = d_next;
    }
    if span.end > len {
        let delta = d_prev + dc[0].into() - edges[len];
        if delta < best.1 {
            *best = (len, delta);
        }
    }
}

/// Skips insertion positions independently with a fixed probability ("blinks"), drawing the
/// gap to the next blink from a geometric law so that the rng is called once per blink.
#[derive(Debug, Clone)]
pub(crate) struct Blinker {
    log_keep: f64,
    left: u64,
}

impl Blinker {
    /// A blinker that never blinks.
    pub fn never() -> Self {
        Self {
            log_keep: 0.0,
            left: u64::MAX,
        }
    }

    /// Blinks each position with probability `rate` (`0` = never).
    pub fn new(rate: f64, rng: &mut SolverRng) -> Self {
        if rate <= 0.0 {
            return Self::never();
        }
        let mut b = Self {
            log_keep: (1.0 - rate.min(1.0 - 1e-12)).ln(),
            left: 0,
        };
        b.left = b.gap(rng);
        b
    }

    fn gap(&self, rng: &mut SolverRng) -> u64 {
        let u: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]
        let g = (u.ln() / self.log_keep).floor();
        if g.is_finite() && g < 1e18 {
            g as u64
        } else {
            u64::MAX
        }
    }

    /// Consumes the positions before the next blink, at most `positions` of them, and returns
    /// how many it consumed (the position after them, if any of the `positions`, blinks).
    #[inline]
    pub fn take_clear(&mut self, positions: usize) -> usize {
        let clear = self.left.min(positions as u64);
        self.left -= clear;
        clear as usize
    }

    /// Whether the next position is skipped.
    #[inline]
    pub fn blink(&mut self, rng: &mut SolverRng) -> bool {
        if self.left > 0 {
            self.left -= 1;
            false
        } else {
            self.left = self.gap(rng);
            true
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn blink_rate_is_about_right() {
        let mut rng = SolverRng::seed_from_u64(3);
        let mut b = Blinker::new(0.05, &mut rng);
        let blinks = (0..200_000).filter(|_| b.blink(&mut rng)).count();
        let rate = blinks as f64 / 200_000.0;
        assert!((rate - 0.05).abs() < 0.005, "rate {rate}");
        let mut never = Blinker::never();
        assert!((0..10_000).all(|_| !never.blink(&mut rng)));
    }

    /// Position by position, asking the blinker at each: what [`cheapest_position`] must equal.
    fn cheapest_position_one_by_one(
        dc: &[u16],
        route: &[u32],
        edges: &[f64],
        blinker: &mut Blinker,
        rng: &mut SolverRng,
    ) -> Option<(usize, f64)> {
        let mut best = (0, f64::INFINITY);
        let mut prev = 0u32;
        for (pos, &next) in route.iter().chain(std::iter::once(&0)).enumerate() {
            if !blinker.blink(rng) {
                let delta =
                    f64::from(dc[prev as usize]) + f64::from(dc[next as usize]) - edges[pos];
                if delta < best.1 {
                    best = (pos, delta);
                }
            }
            prev = next;
        }
        best.1.is_finite().then_some(best)
    }

    #[test]
    fn scanning_between_blinks_sees_the_positions_one_by_one_would() {
        let mut rng = SolverRng::seed_from_u64(8);
        for rate in [0.0, 0.01, 0.2, 0.9] {
            let (mut fast_rng, mut slow_rng) = (rng.clone(), rng.clone());
            let mut fast = Blinker::new(rate, &mut fast_rng);
            let mut slow = Blinker::new(rate, &mut slow_rng);
            for _ in 0..2000 {
                // Few distinct distances, so that ties occur and the first must be kept.
                let dc: Vec<u16> = (0..50).map(|_| rng.random_range(0..6)).collect();
                let len = rng.random_range(0..30);
                let route: Vec<u32> = (0..len).map(|_| rng.random_range(1..50)).collect();
                let edges: Vec<f64> = (0..=len).map(|_| rng.random_range(0..4) as f64).collect();
                let a = cheapest_position(&dc, &route, &edges, &mut fast, &mut fast_rng);
                let b = cheapest_position_one_by_one(&dc, &route, &edges, &mut slow, &mut slow_rng);
                assert_eq!(a, b, "rate {rate}, route {route:?}");
            }
            assert_eq!(fast_rng.random::<u64>(), slow_rng.random::<u64>());
        }
    }

    #[test]
    fn syncing_the_touched_routes_makes_two_plans_equal() {
        let inst = super::super::random_instance(60, 5);
        let mut rng = SolverRng::seed_from_u64(5);
        let m = DistanceMatrix::new(&inst);
        // Tours of three customers: at most 27 of the capacity of 30.
        let tours: Vec<Vec<u32>> = (0..20).map(|r| (1 + 3 * r..=3 * r + 3).collect()).collect();
        let mut plan = Plan::from_routes(&m, &tours);
        for _ in 0..200 {
            let mut moved = plan.clone();
            moved.touched.clear();
            let mut removed = Vec::new();
            for _ in 0..3 {
                let r = rng.random_range(0..moved.routes.len());
                let len = moved.routes[r].len();
                if len > 0 {
                    let first = rng.random_range(0..len);
                    let last = rng.random_range(first..len) + 1;
                    moved.remove_positions(&m, r, first..last, 0..0, &mut removed);
                }
            }
            let mut blinker = Blinker::new(0.1, &mut rng);
            for &c in &removed {
                moved.insert_cheapest(&m, c, &mut blinker, &mut rng);
            }
            let touched = std::mem::take(&mut moved.touched);
            let mut back = moved.clone();
            back.sync_from(&plan, &touched);
            let mut ahead = plan.clone();
            ahead.sync_from(&moved, &touched);
            assert_eq!(back, plan);
            assert_eq!(ahead, moved);
            plan = moved;
        }
    }
}
