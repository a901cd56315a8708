//! A user-written `Recreate`, the main extension point: how a ruined sub-graph is rebuilt.
//!
//! `NearestNeighbour` rebuilds each sub-problem greedily: from the depot, always drive to the
//! nearest customer that still fits in the vehicle, and back to the depot when none does; then
//! each tour is shortened by 2-opt. The first customer of each tour is drawn at random (from the
//! engine's seeded generator, so runs are reproducible); the best of a few tries is returned,
//! or the sub-graph's current tours when they are cheaper. It shows the contract every
//! recreate follows:
//!
//! - a sub-problem's instance numbers its customers `1..=m` (the engine maps them back);
//! - return one complete, capacity-feasible solution per sub-problem, in order (the engine
//!   validates them and stops with an error otherwise);
//! - draw all randomness from the `SolverRng` given, and stop early once `deadline` passes.
//!
//! Run with `cargo run --release -p nrr --example custom_recreate`.

use nrr::prelude::*;
use rand::Rng as _;
use std::path::Path;
use std::time::Instant;

/// Nearest-neighbour tours with random first customers, improved by 2-opt; the best of
/// `tries`, or the current tours if they are better.
struct NearestNeighbour {
    tries: usize,
}

/// Reverses segments of `route` while that shortens it (first improvement).
fn two_opt(inst: &Instance, route: &mut [NodeId]) {
    let node = |r: &[NodeId], i: usize| {
        if i == 0 || i > r.len() {
            DEPOT
        } else {
            r[i - 1]
        }
    };
    let mut improved = true;
    while improved {
        improved = false;
        // Positions 0 and len + 1 are the depot; reverse the customers at i..=j (1-based).
        for i in 1..route.len() {
            for j in i + 1..=route.len() {
                let (a, b) = (node(route, i - 1), node(route, i));
                let (c, d) = (node(route, j), node(route, j + 1));
                let delta = inst.dist(a, c) + inst.dist(b, d) - inst.dist(a, b) - inst.dist(c, d);
                if delta < -1e-9 {
                    route[i - 1..j].reverse();
                    improved = true;
                }
            }
        }
    }
}

impl NearestNeighbour {
    fn tours(inst: &Instance, rng: &mut SolverRng) -> Solution {
        let m = inst.num_customers() as NodeId;
        let mut left: Vec<NodeId> = (1..=m).collect();
        let mut routes = Vec::new();
        while !left.is_empty() {
            let first = left.swap_remove(rng.random_range(0..left.len()));
            let (mut route, mut load) = (vec![first], inst.demand(first));
            loop {
                let here = *route.last().expect("a route has a first customer");
                let next = left
                    .iter()
                    .enumerate()
                    .filter(|&(_, &c)| load + inst.demand(c) <= inst.capacity())
                    .min_by(|a, b| inst.dist(here, *a.1).total_cmp(&inst.dist(here, *b.1)));
                let Some((at, &c)) = next else { break };
                left.swap_remove(at);
                route.push(c);
                load += inst.demand(c);
            }
            two_opt(inst, &mut route);
            routes.push(route);
        }
        Solution::new(routes)
    }
}

impl Recreate for NearestNeighbour {
    fn name(&self) -> &str {
        "nearest-neighbour"
    }

    fn recreate(
        &mut self,
        batch: &[SubProblem],
        deadline: Option<Instant>,
        rng: &mut SolverRng,
    ) -> Result<Vec<Solution>, StrategyError> {
        let mut out = Vec::with_capacity(batch.len());
        for sub in batch {
            // Past the deadline, hand back the tours as they were (always feasible).
            if deadline.is_some_and(|d| Instant::now() >= d) {
                out.push(sub.current().clone());
                continue;
            }
            let inst = sub.instance();
            let mut best = (sub.current_cost(), sub.current().clone());
            for _ in 0..self.tries {
                let built = Self::tours(inst, rng);
                let cost = built.cost(inst);
                if cost < best.0 {
                    best = (cost, built);
                }
            }
            out.push(best.1);
        }
        Ok(out)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/X-n101-k25.vrp");
    let problem = Problem::new(read_vrp(&path)?);

    // The `rr` preset (random SGs, several per iteration), with this recreate.
    let run = |seed| -> Result<RunResult, Box<dyn std::error::Error>> {
        Ok(Preset::Rr
            .config()
            .engine(&problem, &Resources::default())?
            .with_recreate(NearestNeighbour { tries: 8 }) // ← yours
            .with_stop(Stop::Iterations(300))
            .with_seed(seed)
            .run()?)
    };
    let result = run(3)?;
    result.solution.validate(problem.instance())?;
    // Same seed, same iterations: the same solution.
    assert_eq!(run(3)?.solution, result.solution);
    println!(
        "{}: initial {} -> {} after {} iterations ({} improvements)",
        problem.instance().name(),
        result.initial_cost,
        result.cost,
        result.stats.iterations,
        result.stats.improvements
    );
    assert!(result.cost <= result.initial_cost);
    Ok(())
}
