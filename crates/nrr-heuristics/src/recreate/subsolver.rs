//! A strong heuristic sub-solver: SISR ruin-recreate under simulated annealing, warm-started
//! from the sub-problem's current tours, finished by a neighbour-restricted local search.

use super::local_search::LocalSearch;
use super::matrix::DistanceMatrix;
use super::plan::{Blinker, Plan, UNROUTED};
use super::savings::savings_routes;
use super::solve_batch;
use nrr_core::params::{Check, ParamError, Params};
use nrr_core::{Instance, Recreate, Solution, SolverRng, StrategyError, SubProblem};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// How many SISR iterations [`SisrRecreate`] runs per sub-problem: in TOML
/// `{ fixed = 1000 }` or `{ per_customer = 50.0 }`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum IterationBudget {
    /// The same number for every sub-problem.
    Fixed(u64),
    /// This many per customer of the sub-problem (rounded up).
    PerCustomer(f64),
}

impl IterationBudget {
    /// The iteration count for a sub-problem of `n` customers.
    pub fn for_customers(self, n: usize) -> u64 {
        match self {
            IterationBudget::Fixed(k) => k,
            IterationBudget::PerCustomer(f) => (f.max(0.0) * n as f64).ceil() as u64,
        }
    }
}

/// Length of the neighbour lists used to pick the strings to remove.
const RUIN_NEIGHBOURS: usize = 40;
/// Iterations between two looks at the clock.
const CLOCK_EVERY: u64 = 64;
/// Smallest share of the iteration budget under the warm-up (that of progress 0).
const WARM_UP_FLOOR: f64 = 1.0 / 16.0;

/// Slack Induction by String Removals (Christiaens & Vanden Berghe, 2020) as a sub-solver.
///
/// Per sub-problem: a dense [`DistanceMatrix`](super::DistanceMatrix) is built; the warm start
/// ([`SubProblem::current`]) and, optionally, a Clarke-Wright savings solution are improved by
/// the local search and the better one starts a simulated annealing over SISR moves (remove
/// 1..=k_s strings, or split strings, of adjacent tours around a random seed customer; reinsert
/// the removed customers one by one, in random / largest-demand / farthest / closest order with
/// weights 4/4/2/1, at their cheapest feasible position with positions skipped at the blink
/// rate). The temperature falls geometrically from `start_temperature` to `end_temperature`,
/// both multiples of the start's mean edge length. The best solution then goes through a local
/// search (relocate, swap, 2-opt, 2-opt* over the nearest neighbours) to a local optimum.
///
/// Guarantees: every result is feasible; it never costs more than a feasible warm start (the
/// warm start itself is returned when nothing better was found). Deterministic given the rng
/// and thread-count independent: one `ChaCha8Rng` per sub-problem, seeded from `rng` before the
/// parallel section. Only the deadline (checked every 64 iterations) makes runs time-dependent.
///
/// ```
/// use nrr_core::Recreate;
/// use nrr_heuristics::recreate::{IterationBudget, SisrParams, SisrRecreate};
///
/// let recreate = SisrRecreate::new(SisrParams {
///     iterations: IterationBudget::Fixed(2000),
///     blink_rate: 0.02,
///     ..SisrParams::default()
/// })?;
/// assert_eq!(recreate.name(), "sisr");
/// let e = SisrRecreate::new(SisrParams { blink_rate: 1.5, ..SisrParams::default() });
/// assert_eq!(e.unwrap_err().key, "blink_rate");
/// # Ok::<(), nrr_core::params::ParamError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct SisrRecreate {
    params: SisrParams,
    /// The anneal over the run of [`SisrParams::whole_run_anneal`], between two calls.
    carried: Option<Carried>,
}

/// Where the last whole-instance sub-solve left its anneal, in global ids: the solution it
/// returned (each route in its smaller direction, routes sorted) and its current solution.
#[derive(Debug, Clone)]
struct Carried {
    returned: Vec<Vec<u32>>,
    current: Vec<Vec<u32>>,
}

/// `routes`, each in its lexicographically smaller direction, sorted: equal for two solutions
/// with the same routes.
fn canonical(mut routes: Vec<Vec<u32>>) -> Vec<Vec<u32>> {
    routes.retain(|r| !r.is_empty());
    for r in &mut routes {
        if r.iter().rev().lt(r.iter()) {
            r.reverse();
        }
    }
    routes.sort_unstable();
    routes
}

/// Parameters of [`SisrRecreate`], each with its default and range; the ranges are checked by
/// [`SisrRecreate::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SisrParams {
    /// SISR iterations per sub-problem (default `{ per_customer = 20.0 }`; a share per
    /// customer > 0; a fixed count of 0 leaves only the local search of the starts).
    pub iterations: IterationBudget,
    /// Mean customers removed per SISR iteration, `c̄`, at least 1 (default 10).
    pub avg_removed: f64,
    /// Longest string removed from one tour, `L_max`, at least 1 (default 10).
    pub max_string_len: f64,
    /// Ruins that grow with the tours, >= 0 (default 0: off): where `L_max` is below this
    /// share of the sub-problem's mean tour length, `L_max` and `c̄` are both scaled up to it.
    /// With 0.25, tours of up to 40 customers (every X instance) keep the defaults; Leuven2's
    /// 87 get strings of up to ~22 customers and ~22 removed on average.
    pub string_share: f64,
    /// Probability of the split-string removal instead of the plain string, in [0, 1]
    /// (default 0.5).
    pub split_rate: f64,
    /// Split depth `β`, in [0, 1] (default 0.01): a split string keeps `m` customers in its
    /// middle, `m` starting at 1 and growing by one with probability `1 − β` each time, up to
    /// `|t| − l`.
    pub split_depth: f64,
    /// Probability of skipping each insertion position, in [0, 0.999] (default 0.01).
    pub blink_rate: f64,
    /// Annealing temperature at the first iteration, as a multiple of the start solution's
    /// mean edge length, >= 0 (default 1.0, tuned on 100-customer SGs; 0: a pure descent).
    pub start_temperature: f64,
    /// Annealing temperature at the last iteration, the same way, >= 0 (default 0.03; 0 cools
    /// to a thousandth of the start).
    pub end_temperature: f64,
    /// Cooling over the whole run, in [0, 1] (default 1: every sub-solve anneals from the same
    /// temperatures): both temperatures of a sub-problem cut at progress `p` of the run's
    /// budget ([`SubProblem::progress`]) are multiplied by `run_cooling^p`, so that the
    /// sub-solves of a late iteration search closer to their warm start (0 makes every
    /// sub-solve after the start a descent).
    pub run_cooling: f64,
    /// Short sub-solves at the start of the run, in [0, 1] (default 0: off): a sub-problem cut
    /// at progress `p` below it ([`SubProblem::progress`]) gets `p / warm_up` of the iteration
    /// budget, at least 1/16 of it. On instances where an engine iteration of full sub-solves
    /// takes seconds (16 SGs of ~2,000 customers), the first improvements come that much
    /// sooner.
    pub warm_up: f64,
    /// Deeper sub-solves in long runs, in seconds per thousand customers, in [0, 1e9] (default
    /// 0: off). A run with a time budget of `T` on an instance of `N` customers has
    /// `t = T / (N / 1000)` per thousand customers ([`SubProblem::time_budget`],
    /// [`SubProblem::instance_customers`]); where `t` is above `deepen_after`, every
    /// sub-problem gets `(t / deepen_after)^deepen_power` times the iteration budget, so a ten
    /// times longer run anneals each SG ten times more slowly (power 1) instead of repeating
    /// the same short anneal ten times as often. Runs whose budget is not time (no time limit,
    /// or an iteration limit beside it), and those with at most `deepen_after` per thousand
    /// customers, are unchanged.
    pub deepen_after: f64,
    /// The exponent of that growth, in [0, 4] (default 1: the iteration budget grows with the
    /// time budget; beyond 4 the budget of a long run overflows any useful size).
    pub deepen_power: f64,
    /// Also start from a savings solution of the sub-instance, keeping the better start
    /// (default off: the warm start is usually the better one).
    pub savings_start: bool,
    /// Runs the local search on the starts and on the final solution (default on).
    pub local_search: bool,
    /// Nearest neighbours per customer scanned by the local search, at least 1 (default 20).
    pub neighbours: usize,
    /// One anneal over the run where a sub-problem holds the whole instance (default off):
    /// such a sub-problem (an SG builder made one SG of every customer, e.g.
    /// [`AdjacencyParams::one_thread_whole_up_to`](crate::AdjacencyParams::one_thread_whole_up_to))
    /// is searched at one temperature, `start · (end / start)^p` at progress `p` of the run,
    /// so that the temperature falls once over the whole run; each call carries the anneal on
    /// from the current solution the last call left (not its best) when it starts from the
    /// solution that call returned (`run_cooling` does not apply to it).
    pub whole_run_anneal: bool,
}

/// Largest `deepen_after` accepted, in seconds (about 31 years: any real budget).
const MAX_DEEPEN_AFTER_S: f64 = 1e9;
/// Largest `deepen_power` accepted.
const MAX_DEEPEN_POWER: f64 = 4.0;

impl Default for SisrParams {
    fn default() -> Self {
        Self {
            iterations: IterationBudget::PerCustomer(20.0),
            avg_removed: 10.0,
            max_string_len: 10.0,
            string_share: 0.0,
            split_rate: 0.5,
            split_depth: 0.01,
            blink_rate: 0.01,
            start_temperature: 1.0,
            end_temperature: 0.03,
            run_cooling: 1.0,
            warm_up: 0.0,
            deepen_after: 0.0,
            deepen_power: 1.0,
            savings_start: false,
            local_search: true,
            neighbours: 20,
            whole_run_anneal: false,
        }
    }
}

impl Params for SisrParams {
    fn check(&self, c: &mut Check) -> Result<(), ParamError> {
        match self.iterations {
            IterationBudget::Fixed(_) => {}
            IterationBudget::PerCustomer(x) => c.positive("iterations.per_customer", x)?,
        }
        c.range("avg_removed", self.avg_removed, 1.0, f64::MAX)?;
        c.range("max_string_len", self.max_string_len, 1.0, f64::MAX)?;
        c.non_negative("string_share", self.string_share)?;
        c.range("split_rate", self.split_rate, 0.0, 1.0)?;
        c.range("split_depth", self.split_depth, 0.0, 1.0)?;
        c.range("blink_rate", self.blink_rate, 0.0, 0.999)?;
        c.non_negative("start_temperature", self.start_temperature)?;
        c.non_negative("end_temperature", self.end_temperature)?;
        c.range("run_cooling", self.run_cooling, 0.0, 1.0)?;
        c.range("warm_up", self.warm_up, 0.0, 1.0)?;
        c.range("deepen_after", self.deepen_after, 0.0, MAX_DEEPEN_AFTER_S)?;
        c.range("deepen_power", self.deepen_power, 0.0, MAX_DEEPEN_POWER)?;
        c.at_least("neighbours", self.neighbours as u64, 1)
    }
}

impl SisrRecreate {
    /// The sub-solver with `params`, or the first value out of range.
    ///
    /// ```
    /// use nrr_heuristics::{SisrParams, SisrRecreate};
    ///
    /// let longer_strings = SisrRecreate::new(SisrParams {
    ///     string_share: 0.5,
    ///     ..SisrParams::default()
    /// });
    /// assert!(longer_strings.is_ok());
    /// let bad = SisrRecreate::new(SisrParams {
    ///     split_rate: 2.0,
    ///     ..SisrParams::default()
    /// });
    /// assert_eq!(bad.unwrap_err().key, "split_rate");
    /// ```
    pub fn new(params: SisrParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            carried: None,
        })
    }

    /// Its parameters.
    pub fn params(&self) -> &SisrParams {
        &self.params
    }

    /// The share of the iteration budget of a sub-problem cut at `progress` (see
    /// [`SisrParams::warm_up`]).
    fn budget_share(&self, progress: f64) -> f64 {
        let warm_up = self.params.warm_up;
        if progress < warm_up {
            (progress / warm_up).max(WARM_UP_FLOOR)
        } else {
            1.0
        }
    }

    /// The factor on the iteration budget of `sub` (see [`SisrParams::deepen_after`]).
    fn depth_factor(&self, sub: &SubProblem) -> f64 {
        let after = self.params.deepen_after;
        let Some(budget) = sub.time_budget().filter(|_| after > 0.0) else {
            return 1.0;
        };
        let per_thousand = budget.as_secs_f64() * 1000.0 / sub.instance_customers().max(1) as f64;
        if per_thousand > after {
            (per_thousand / after).powf(self.params.deepen_power)
        } else {
            1.0
        }
    }

    /// Solves `instance`, warm-started from `start` when it is a feasible solution of it, and
    /// returns a feasible solution no worse than `start`. Stops early at `deadline`. Runs at
    /// the temperatures of progress 0 (see [`SisrParams::run_cooling`]).
    pub fn solve(
        &self,
        instance: &Instance,
        start: Option<&Solution>,
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Solution {
        let temperatures = (self.params.start_temperature, self.params.end_temperature);
        self.solve_scaled(instance, start, deadline, temperatures, 1.0, None, rng)
            .0
    }

    /// [`SisrRecreate::solve`] annealing from `temperatures.0` to `temperatures.1` (multiples
    /// of the start's mean edge length; an end of 0 is a thousandth of the start), with the
    /// iteration budget multiplied by `budget_factor` (the warm-up share times the depth
    /// factor). The anneal carries on from `carried` (a feasible solution of `instance`, the
    /// current one of an earlier anneal) where it is given. Returns the best solution and the
    /// anneal's current one.
    #[allow(clippy::too_many_arguments)]
    fn solve_scaled(
        &self,
        instance: &Instance,
        start: Option<&Solution>,
        deadline: Option<Instant>,
        temperatures: (f64, f64),
        budget_factor: f64,
        carried: Option<&[Vec<u32>]>,
        rng: &mut SolverRng,
    ) -> (Solution, Vec<Vec<u32>>) {
        let start = start.filter(|s| s.validate(instance).is_ok());
        let passed = |t: Option<Instant>| t.is_some_and(|t| Instant::now() >= t);
        if let Some(s) = start
            && passed(deadline)
        {
            let current = carried.map_or_else(|| s.routes().to_vec(), <[_]>::to_vec);
            return (s.clone(), current);
        }
        let m = DistanceMatrix::new(instance);
        let n = m.num_customers();
        let nb = m.nearest_customers(RUIN_NEIGHBOURS.max(self.params.neighbours));
        let mut order: Vec<u32> = (1..=n as u32).collect();
        order.shuffle(rng);
        let mut ls = LocalSearch::new(&m, &nb, self.params.neighbours);
        let mut polish = |plan: &mut Plan| {
            if self.params.local_search {
                ls.run(plan, &order);
            }
        };

        let start_plan = start.map(|s| Plan::from_routes(&m, s.routes()));
        let mut starts = Vec::with_capacity(2);
        if let Some(p) = &start_plan {
            starts.push(p.clone());
        }
        if self.params.savings_start || start_plan.is_none() {
            starts.push(Plan::from_routes(&m, &savings_routes(&m)));
        }
        for p in &mut starts {
            polish(p);
        }
        let mut best = starts
            .into_iter()
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .expect("at least one start");
        let mut cur = match carried {
            Some(routes) => Plan::from_routes(&m, routes),
            None => best.clone(),
        };

        let iterations =
            (self.params.iterations.for_customers(n) as f64 * budget_factor).ceil() as u64;
        if n >= 2 && iterations > 0 {
            let eps = 1e-9 * m.max_dist().max(1.0);
            let mean_edge = cur.cost / (n + cur.num_used_routes()) as f64;
            let mut temp = temperatures.0 * mean_edge;
            // An end temperature of zero cools to a thousandth of the start.
            let end = match temperatures.1 * mean_edge {
                e if e > 0.0 => e,
                _ => temp * 1e-3,
            };
            let cool = if temp > 0.0 {
                (end / temp).powf(1.0 / iterations as f64)
            } else {
                1.0
            };
            // `cand` equals `cur` at the top of every iteration: after the move, only the routes
            // it touched are copied back (from `cur`, or into the old `cur` once accepted).
            cur.touched.clear();
            let mut cand = cur.clone();
            let mut removed = Vec::with_capacity(4 * self.params.avg_removed as usize + 8);
            for it in 0..iterations {
                if it % CLOCK_EVERY == 0 && passed(deadline) {
                    break;
                }
                removed.clear();
                self.ruin(&m, &nb, &mut cand, &mut removed, rng);
                self.sort_removed(&m, &mut removed, rng);
                let mut blinker = Blinker::new(self.params.blink_rate, rng);
                for &c in &removed {
                    cand.insert_cheapest(&m, c, &mut blinker, rng);
                }
                let accept = if temp > 0.0 {
                    let u = 1.0 - rng.random::<f64>();
                    cand.cost < cur.cost - temp * u.ln()
                } else {
                    cand.cost < cur.cost - eps
                };
                let mut touched = std::mem::take(&mut cand.touched);
                if accept {
                    std::mem::swap(&mut cur, &mut cand);
                    if cur.cost < best.cost - eps {
                        best.clone_from(&cur);
                    }
                }
                cand.sync_from(&cur, &touched);
                touched.clear();
                cand.touched = touched;
                temp *= cool;
            }
            polish(&mut best);
        }
        best.recompute_cost(&m);
        let current = cur.to_solution().routes().to_vec();
        let best = match start_plan {
            Some(mut s) => {
                s.recompute_cost(&m);
                if best.cost < s.cost {
                    best.to_solution()
                } else {
                    start.expect("a start plan comes from a start").clone()
                }
            }
            None => best.to_solution(),
        };
        (best, current)
    }

    /// The sub-solve of a sub-problem holding the whole instance under
    /// [`SisrParams::whole_run_anneal`]: carries the anneal on from where the last one left it
    /// when `sub` starts from the solution that one returned.
    fn solve_whole(
        &mut self,
        sub: &SubProblem,
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Solution {
        let start = sub.lift(sub.current()).map(canonical).ok();
        let mut local = vec![u32::MAX; sub.instance_customers() + 1];
        for (k, &g) in sub.global_ids().iter().enumerate() {
            local[g as usize] = k as u32 + 1;
        }
        let carried: Option<Vec<Vec<u32>>> = self
            .carried
            .take()
            .filter(|c| Some(&c.returned) == start.as_ref())
            .map(|c| {
                c.current
                    .iter()
                    .map(|r| r.iter().map(|&g| local[g as usize]).collect())
                    .collect()
            })
            .filter(|routes: &Vec<Vec<u32>>| {
                Solution::new(routes.clone())
                    .validate(sub.instance())
                    .is_ok()
            });
        let progress = sub.progress();
        let (best, current) = self.solve_scaled(
            sub.instance(),
            Some(sub.current()),
            deadline,
            self.temperatures(progress, true),
            self.budget_share(progress) * self.depth_factor(sub),
            carried.as_deref(),
            &mut SolverRng::seed_from_u64(rng.random()),
        );
        self.carried = sub
            .lift(&best)
            .and_then(|returned| Ok((returned, sub.lift(&Solution::new(current))?)))
            .ok()
            .map(|(returned, current)| Carried {
                returned: canonical(returned),
                current,
            });
        best
    }

    /// The start and end temperatures of a sub-problem cut at `progress`, holding the whole
    /// instance or not (see [`SisrParams::run_cooling`] and [`SisrParams::whole_run_anneal`]).
    fn temperatures(&self, progress: f64, whole: bool) -> (f64, f64) {
        let (start, end) = (self.params.start_temperature, self.params.end_temperature);
        if self.params.whole_run_anneal && whole {
            let end = if end > 0.0 { end } else { start * 1e-3 };
            let t = if start > 0.0 {
                start * (end / start).powf(progress)
            } else {
                0.0
            };
            (t, t)
        } else {
            let scale = self.params.run_cooling.powf(progress);
            (start * scale, end * scale)
        }
    }

    /// SISR ruin: removes strings from up to `k_s` tours adjacent to a random seed customer.
    fn ruin(
        &self,
        m: &DistanceMatrix,
        nb: &[Vec<u32>],
        plan: &mut Plan,
        removed: &mut Vec<u32>,
        rng: &mut SolverRng,
    ) {
        let n = m.num_customers();
        let used = plan.num_used_routes().max(1);
        let avg_card = n as f64 / used as f64;
        let grow = (self.params.string_share * avg_card / self.params.max_string_len).max(1.0);
        let ls_max = (grow * self.params.max_string_len).min(avg_card);
        let ks_max = 4.0 * grow * self.params.avg_removed / (1.0 + ls_max) - 1.0;
        let ks = (rng.random::<f64>() * ks_max.max(0.0) + 1.0)
            .floor()
            .max(1.0) as usize;
        let seed = rng.random_range(1..=n as u32);
        let mut ruined: Vec<usize> = Vec::with_capacity(ks);
        for &c in std::iter::once(&seed).chain(&nb[seed as usize - 1]) {
            if ruined.len() >= ks {
                break;
            }
            let r = plan.route_of[c as usize];
            if r == UNROUTED || ruined.contains(&(r as usize)) {
                continue;
            }
            let r = r as usize;
            let route = &plan.routes[r];
            let len = route.len();
            let pos = route.iter().position(|&x| x == c).expect("c is on route r");
            let lt_max = (len as f64).min(ls_max);
            let lt = ((rng.random::<f64>() * lt_max + 1.0).floor() as usize).clamp(1, len);
            if lt < len && rng.random::<f64>() < self.params.split_rate {
                let mut keep = 1;
                while lt + keep < len && rng.random::<f64>() >= self.params.split_depth {
                    keep += 1;
                }
                let window = lt + keep;
                let first =
                    rng.random_range(pos.saturating_sub(window - 1)..=pos.min(len - window));
                let kept = first + rng.random_range(0..=lt);
                plan.remove_positions(m, r, first..first + window, kept..kept + keep, removed);
            } else {
                let first = rng.random_range(pos.saturating_sub(lt - 1)..=pos.min(len - lt));
                plan.remove_positions(m, r, first..first + lt, 0..0, removed);
            }
            ruined.push(r);
        }
    }

    /// SISR's insertion order: random, largest demand, farthest or closest to the depot
    /// first, drawn with weights 4 / 4 / 2 / 1 (ties in random order).
    fn sort_removed(&self, m: &DistanceMatrix, removed: &mut [u32], rng: &mut SolverRng) {
        removed.shuffle(rng);
        match rng.random_range(0..11u32) {
            0..4 => {}
            4..8 => removed.sort_unstable_by_key(|&c| std::cmp::Reverse(m.demand(c))),
            8..10 => removed.sort_unstable_by(|&a, &b| m.get(0, b).total_cmp(&m.get(0, a))),
            _ => removed.sort_unstable_by(|&a, &b| m.get(0, a).total_cmp(&m.get(0, b))),
        }
    }
}

impl Recreate for SisrRecreate {
    fn name(&self) -> &str {
        "sisr"
    }

    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        if let [sub] = batch
            && self.params.whole_run_anneal
            && sub.instance().num_customers() == sub.instance_customers()
        {
            return Ok(vec![self.solve_whole(sub, deadline, rng)]);
        }
        let this = &*self;
        Ok(solve_batch(batch, rng, |sub, rng| {
            let progress = sub.progress();
            let budget_factor = this.budget_share(progress) * this.depth_factor(sub);
            this.solve_scaled(
                sub.instance(),
                Some(sub.current()),
                deadline,
                this.temperatures(progress, false),
                budget_factor,
                None,
                rng,
            )
            .0
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use nrr_core::Metric;
    use rand::SeedableRng;

    /// Customers removed by `draws` ruins of a plan of `routes` tours of `len` customers
    /// each (customers on a circle, a tour per arc), one list per ruin.
    fn ruins(sisr: &SisrRecreate, routes: usize, len: usize, draws: usize) -> Vec<Vec<u32>> {
        let n = routes * len;
        let mut coords = vec![Point2::new(0.0, 0.0)];
        coords.extend((0..n).map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            Point2::new(1000.0 * a.cos(), 1000.0 * a.sin())
        }));
        let mut demands = vec![1; n + 1];
        demands[0] = 0;
        let inst = Instance::new(
            "arcs",
            coords,
            demands,
            len as u32,
            Metric::RoundedEuclidean,
        )
        .unwrap();
        let m = DistanceMatrix::new(&inst);
        let nb = m.nearest_customers(RUIN_NEIGHBOURS);
        let tours: Vec<Vec<u32>> = (0..routes)
            .map(|r| (1 + r * len..=(r + 1) * len).map(|c| c as u32).collect())
            .collect();
        let plan = Plan::from_routes(&m, &tours);
        let mut rng = SolverRng::seed_from_u64(11);
        (0..draws)
            .map(|_| {
                let mut removed = Vec::new();
                sisr.ruin(&m, &nb, &mut plan.clone(), &mut removed, &mut rng);
                removed
            })
            .collect()
    }

    #[test]
    fn string_share_grows_ruins_on_long_tours_only() {
        let plain = SisrRecreate::default();
        let grown = SisrRecreate::new(SisrParams {
            string_share: 0.25,
            ..SisrParams::default()
        })
        .unwrap();
        // Tours of 40: a quarter is 10 = L_max, nothing changes.
        assert_eq!(ruins(&plain, 6, 40, 300), ruins(&grown, 6, 40, 300));
        // Tours of 120: L_max and c̄ grow to 30.
        let mean = |r: Vec<Vec<u32>>| r.iter().map(Vec::len).sum::<usize>() as f64 / r.len() as f64;
        let (a, b) = (
            mean(ruins(&plain, 3, 120, 300)),
            mean(ruins(&grown, 3, 120, 300)),
        );
        assert!(b > 2.0 * a, "mean removed {a} without, {b} with the share");
        assert!(ruins(&grown, 3, 120, 300).iter().all(|r| r.len() <= 3 * 30));
    }
}
